// Streaming readers of the plot and track CSV files (docs/design.md "Files").
//
// A header row names the columns (order free, unknown columns ignored); '#'
// comment lines and blank lines are skipped. A bad data line never stops the
// read: it is skipped, counted by reason in ReadStats and reported through an
// IssueCallback with a "file:line: what" message. Only an unusable file
// (unreadable, no header, a required column missing) is fatal: IoError, thrown
// when the reader is opened.
//
// Speed: the file is read in 1 MiB chunks, fields are string_views into that
// buffer, numbers are parsed with std::from_chars, and aircraft identities are
// looked up by string_view first, so the steady state allocates nothing.
#pragma once

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ssrbias::io {

/// A file cannot be used at all (fatal: the application exits with code 2).
/// what() is one line naming the file.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why the reader skipped a data line. Each reason has a counter.
enum class LineError : int {
  kMalformed = 0,      ///< wrong field count, unparsable number, over-long line
  kNotFinite,          ///< NaN or inf in a numeric field
  kUnknownRadar,       ///< radar id not in the config
  kNegativeRange,
  kAzimuthOutOfRange,  ///< outside [0, 360)
  kBadModeS,           ///< not 6 hex digits
  kBadMode3A,          ///< not 4 octal digits
  kMissingTrackId,     ///< track file: empty track_id
  kCount
};
/// snake_case name, also the key in the summary's counts.
const char* ToString(LineError e);

/// One skipped or refused input line.
struct LineIssue {
  std::string file;
  std::uint64_t line = 0;  ///< 1-based physical line number
  const char* reason = "";  ///< snake_case key (ToString(LineError) or of a core Reject)
  std::string message;      ///< complete line: "plots.csv:17: unknown radar \"R9\""
};
using IssueCallback = std::function<void(const LineIssue&)>;

struct ReadStats {
  std::uint64_t data_lines = 0;  ///< lines after the header that are neither blank nor comments
  std::uint64_t records = 0;     ///< delivered to the caller
  std::array<std::uint64_t, static_cast<int>(LineError::kCount)> skipped{};
  [[nodiscard]] std::uint64_t total_skipped() const;
  [[nodiscard]] std::uint64_t count(LineError e) const { return skipped[static_cast<int>(e)]; }
};

/// Hash for unordered maps keyed by std::string and looked up by
/// std::string_view without building a string (no allocation per line).
struct TransparentStringHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

/// Line-oriented access to a CSV file or text: comment and blank lines are
/// skipped, CR of CRLF is dropped, lines are string_views valid until the next
/// call. Movable, not copyable.
class CsvLineSource {
 public:
  static constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
  /// A longer line is garbage (a real one is < 200 bytes): reported and skipped.
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 16;

  /// Throws IoError when the file cannot be opened.
  static CsvLineSource OpenFile(const std::string& path);
  /// In-memory text (tests, or a file read elsewhere); `name` is used in messages.
  static CsvLineSource FromText(std::string text, std::string name);

  enum class Status { kLine, kTooLong, kEnd, kReadError };
  /// Next data line (neither blank nor a comment). kTooLong: the line number is
  /// set, the line is dropped; kReadError: see error().
  Status Next(std::string_view* line);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::uint64_t line_number() const { return line_number_; }
  [[nodiscard]] std::uint64_t bytes_consumed() const { return consumed_; }
  /// File size (0 when unknown, e.g. a pipe).
  [[nodiscard]] std::uint64_t size_bytes() const { return size_; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  CsvLineSource() = default;
  bool Refill();

  std::string name_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::unique_ptr<char[]> storage_;  // the chunk buffer, or the whole text
  char* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t begin_ = 0;  // unconsumed bytes are [begin_, end_)
  std::size_t end_ = 0;
  bool eof_ = false;
  bool discarding_ = false;  // inside an over-long line
  bool first_line_ = true;   // strip a UTF-8 byte order mark
  std::uint64_t line_number_ = 0;
  std::uint64_t consumed_ = 0;
  std::uint64_t size_ = 0;
  std::string error_;
};

/// Splits a line at commas into at most fields->size() trimmed fields; a
/// field in double quotes loses them (no commas or quotes inside quotes).
/// Returns the number of fields in the line (may exceed fields->size(), in
/// which case only the first fields->size() are stored).
std::size_t SplitCsvLine(std::string_view line, std::vector<std::string_view>* fields);

/// The data-line loop every CSV reader shares: the next data line of `source`
/// to parse, counted in stats->data_lines; a line longer than kMaxLineBytes is
/// counted and skipped (SkipCsvLine, malformed) on the way. false at the end of
/// the input or on a read error (then source->error() is not empty).
bool NextCsvDataLine(CsvLineSource* source, ReadStats* stats, const IssueCallback& on_issue, std::string_view* line);
/// A skipped line of `source` (its current line): counted in
/// stats->skipped[reason] and reported as "<file>:<line>: <what>".
void SkipCsvLine(const CsvLineSource& source, ReadStats* stats, const IssueCallback& on_issue, LineError reason,
                 const std::string& what);

/// Column positions of a header row.
class CsvHeader {
 public:
  CsvHeader() = default;
  /// Throws IoError on a duplicate column name.
  CsvHeader(std::string_view header_line, const std::string& file, std::uint64_t line);
  /// Index of a column, -1 when absent.
  [[nodiscard]] int Find(std::string_view name) const;
  [[nodiscard]] std::size_t size() const { return names_.size(); }
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  /// Throws IoError "<file>:<line>: missing required column "<name>"".
  void Require(std::string_view name, const std::string& file) const;

 private:
  std::vector<std::string> names_;
  std::uint64_t line_ = 0;
};

/// Reads the first data line of `source` as the header. Throws IoError (no
/// header: "<file>: no header row (empty <what> file)").
CsvHeader ReadCsvHeader(CsvLineSource* source, std::string_view what);

/// The columns of the plot file that the reader knows.
enum class PlotColumn : int {
  kTime = 0, kRadar, kRange, kAzimuth, kTrackId, kModeS, kMode3A, kFlightLevel, kCount
};
inline constexpr int kPlotColumnCount = static_cast<int>(PlotColumn::kCount);
/// Header name of a column ("time_s", "radar", ...).
const char* ColumnName(PlotColumn c);

/// One accepted plot line.
struct PlotRecord {
  Plot plot;               ///< radians; seq = 0-based number of the plot delivered
  std::uint64_t line = 0;  ///< physical line in the file, for messages
  /// Text of each known column as read (empty when the column is absent or the
  /// field empty); valid until the next Next() call.
  std::array<std::string_view, kPlotColumnCount> text{};
  /// With SetForwardInvalid(true): the line parsed but a value is unusable
  /// (unknown radar, NaN, negative range, azimuth outside [0, 360), a bad
  /// Mode S or Mode 3/A): the record is delivered for the in-line output
  /// ("forwarded as measured", status = ToString(reason)) and must not reach
  /// the pipeline. Counted and reported like a skipped line.
  bool forward_only = false;
  LineError reason = LineError::kMalformed;
};

class PlotCsvReader {
 public:
  /// Reads the header. Throws IoError when the file is unusable (no header,
  /// a required column missing, duplicate column). `aircraft` must outlive the
  /// reader (normally Pipeline::aircraft()).
  PlotCsvReader(CsvLineSource source, const NetworkOptions& network, AircraftRegistry* aircraft);

  /// Called for every skipped line (no logging in the reader itself).
  void SetIssueCallback(IssueCallback callback) { on_issue_ = std::move(callback); }
  /// Deliver lines whose values are unusable as forward_only records instead
  /// of skipping them (the in-line guarantee: only an unparseable line is lost).
  void SetForwardInvalid(bool on) { forward_invalid_ = on; }

  /// Next good plot; skips (counts, reports) bad lines. false at the end of
  /// the file or on a read error (then read_error() is not empty).
  [[nodiscard]] bool Next(PlotRecord* out);

  [[nodiscard]] const ReadStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& name() const { return source_.name(); }
  [[nodiscard]] bool has_column(PlotColumn c) const { return column_[static_cast<int>(c)] >= 0; }
  [[nodiscard]] std::uint64_t bytes_consumed() const { return source_.bytes_consumed(); }
  [[nodiscard]] std::uint64_t size_bytes() const { return source_.size_bytes(); }
  [[nodiscard]] const std::string& read_error() const { return source_.error(); }

 private:
  using IdMap = std::unordered_map<std::string, std::int32_t, TransparentStringHash, std::equal_to<>>;

  bool ParseLine(std::string_view line, PlotRecord* out);
  /// time_s, radar, range_m and azimuth_deg; false when the line is refused.
  bool ParsePosition(PlotRecord* out);
  /// A value that parsed but cannot be used: skipped, or (SetForwardInvalid)
  /// out becomes a forward_only record.
  void Refuse(LineError reason, const std::string& what, PlotRecord* out);
  /// The aircraft of a plot by the docs/design.md precedence of its columns.
  void AssignIdentity(std::string_view track_id, std::string_view mode_s, std::string_view mode_3a, Plot* p);
  void Skip(LineError reason, const std::string& what);
  AircraftIndex Identity(int kind, std::string_view value);

  CsvLineSource source_;
  AircraftRegistry* aircraft_;
  std::array<int, kPlotColumnCount> column_{};
  std::size_t field_count_ = 0;
  std::vector<std::string_view> fields_;
  IdMap radars_;
  std::array<IdMap, 3> identities_;  // by track_id, mode_s, mode_3a text
  ReadStats stats_;
  IssueCallback on_issue_;
  bool forward_invalid_ = false;
};

/// One accepted track line.
struct TrackRecord {
  TrackState track;
  std::uint64_t line = 0;
};

class TrackCsvReader {
 public:
  /// Throws IoError when the file is unusable. Required columns
  /// time_s,track_id,vx_mps,vy_mps; optional mode_s, mode_3a: the address
  /// and code the tracker gives the track, which link it to plots carrying
  /// only those (core/track_links.hpp; checked as a plot's, kBadModeS /
  /// kBadMode3A); x_m,y_m are accepted and not used.
  TrackCsvReader(CsvLineSource source, AircraftRegistry* aircraft);
  void SetIssueCallback(IssueCallback callback) { on_issue_ = std::move(callback); }
  [[nodiscard]] bool Next(TrackRecord* out);
  [[nodiscard]] const ReadStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& name() const { return source_.name(); }
  [[nodiscard]] const std::string& read_error() const { return source_.error(); }

 private:
  bool ParseLine(std::string_view line, TrackRecord* out);
  void Skip(LineError reason, const std::string& what);

  CsvLineSource source_;
  AircraftRegistry* aircraft_;
  int time_ = -1, track_id_ = -1, vx_ = -1, vy_ = -1, mode_s_ = -1, mode_3a_ = -1;
  std::size_t field_count_ = 0;
  std::vector<std::string_view> fields_;
  std::unordered_map<std::string, AircraftIndex, TransparentStringHash, std::equal_to<>> identities_;
  ReadStats stats_;
  IssueCallback on_issue_;
};

}  // namespace ssrbias::io
