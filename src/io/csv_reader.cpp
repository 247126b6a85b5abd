#include "ssrbias/io/csv_reader.hpp"

#include "ssrbias/io/text.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace ssrbias::io {

const char* ToString(LineError e) {
  switch (e) {
    case LineError::kMalformed: return "malformed";
    case LineError::kNotFinite: return "not_finite";
    case LineError::kUnknownRadar: return "unknown_radar";
    case LineError::kNegativeRange: return "negative_range";
    case LineError::kAzimuthOutOfRange: return "azimuth_out_of_range";
    case LineError::kBadModeS: return "bad_mode_s";
    case LineError::kBadMode3A: return "bad_mode_3a";
    case LineError::kMissingTrackId: return "missing_track_id";
    case LineError::kCount: break;
  }
  return "unknown";
}

std::uint64_t ReadStats::total_skipped() const {
  std::uint64_t n = 0;
  for (const auto c : skipped) n += c;
  return n;
}

// ---------------------------------------------------------------- line source

CsvLineSource CsvLineSource::OpenFile(const std::string& path) {
  CsvLineSource s;
  s.name_ = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError(path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError(path + ": cannot open: is a directory");
  s.file_.reset(std::fopen(path.c_str(), "rb"));
  if (!s.file_) throw IoError(path + ": cannot open: " + std::strerror(errno));
  // We read in large chunks ourselves: stdio's buffer would only add a copy.
  std::setvbuf(s.file_.get(), nullptr, _IONBF, 0);
  s.size_ = S_ISREG(st.st_mode) ? static_cast<std::uint64_t>(st.st_size) : 0;
  s.capacity_ = kChunkBytes + kMaxLineBytes;
  s.storage_ = std::make_unique<char[]>(s.capacity_);
  s.buffer_ = s.storage_.get();
  return s;
}

CsvLineSource CsvLineSource::FromText(std::string text, std::string name) {
  CsvLineSource s;
  s.name_ = std::move(name);
  // Own heap copy: buffer_ must stay valid when the source is moved (a short
  // std::string would move its characters).
  s.storage_ = std::make_unique<char[]>(text.size() + 1);
  std::memcpy(s.storage_.get(), text.data(), text.size());
  s.buffer_ = s.storage_.get();
  s.size_ = text.size();
  s.capacity_ = text.size();
  s.end_ = text.size();
  s.eof_ = true;
  return s;
}

// Moves the unconsumed tail to the front and reads more. false at end of
// input or on error (then error_ is set).
bool CsvLineSource::Refill() {
  if (eof_ || !file_) return false;
  const std::size_t pending = end_ - begin_;
  if (begin_ > 0 && pending > 0) std::memmove(buffer_, buffer_ + begin_, pending);
  begin_ = 0;
  end_ = pending;
  const std::size_t n = std::fread(buffer_ + end_, 1, capacity_ - end_, file_.get());
  end_ += n;
  if (n == 0) {
    eof_ = true;
    if (std::ferror(file_.get())) {
      error_ = name_ + ": read error: " + std::strerror(errno);
      return false;
    }
  }
  return n > 0;
}

CsvLineSource::Status CsvLineSource::Next(std::string_view* line) {
  for (;;) {
    const char* start = buffer_ + begin_;
    const std::size_t avail = end_ - begin_;
    const void* nl = avail ? std::memchr(start, '\n', avail) : nullptr;
    std::string_view text;
    if (nl != nullptr) {
      const auto len = static_cast<std::size_t>(static_cast<const char*>(nl) - start);
      text = std::string_view(start, len);
      begin_ += len + 1;
      consumed_ += len + 1;
    } else if (!eof_ && avail <= kMaxLineBytes) {
      if (!Refill() && !error_.empty()) return Status::kReadError;
      continue;
    } else if (avail > 0) {
      text = std::string_view(start, avail);
      begin_ = end_;
      consumed_ += avail;
      if (!eof_) {
        // No newline within kMaxLineBytes (a binary file, lost newlines): report
        // the line once and drop it up to its newline.
        if (discarding_) continue;
        discarding_ = true;
        first_line_ = false;
        ++line_number_;
        return Status::kTooLong;
      }
      // else: the last line, without a newline
    } else {
      return error_.empty() ? Status::kEnd : Status::kReadError;
    }

    if (discarding_) {  // the tail of an over-long line, already reported
      discarding_ = false;
      continue;
    }
    ++line_number_;
    if (text.size() > kMaxLineBytes) {
      first_line_ = false;
      return Status::kTooLong;
    }
    if (first_line_) {
      first_line_ = false;
      if (text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) text.remove_prefix(3);
    }
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    const std::string_view trimmed = Trim(text);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    *line = text;
    return Status::kLine;
  }
}

std::size_t SplitCsvLine(std::string_view line, std::vector<std::string_view>* fields) {
  const std::size_t max = fields->size();
  std::size_t n = 0;
  const char* p = line.data();
  const char* const end = p + line.size();
  for (;;) {
    const void* comma = std::memchr(p, ',', static_cast<std::size_t>(end - p));
    const char* stop = comma ? static_cast<const char*>(comma) : end;
    if (n < max) {
      std::string_view f = Trim(std::string_view(p, static_cast<std::size_t>(stop - p)));
      // Spreadsheets quote text fields: "R1" reads as R1 (a comma inside
      // quotes is not supported: such a line has the wrong field count).
      if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
      (*fields)[n] = f;
    }
    ++n;
    if (!comma) break;
    p = stop + 1;
  }
  return n;
}

// ---------------------------------------------------------------- header

CsvHeader::CsvHeader(std::string_view header_line, const std::string& file, std::uint64_t line) : line_(line) {
  std::size_t count = 1;
  for (const char c : header_line) count += (c == ',');
  std::vector<std::string_view> fields(count);
  SplitCsvLine(header_line, &fields);
  for (const auto f : fields) {
    if (!f.empty() && Find(f) >= 0) {
      throw IoError(file + ":" + std::to_string(line) + ": duplicate column " + QuoteForMessage(f));
    }
    names_.emplace_back(f);
  }
}

int CsvHeader::Find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void CsvHeader::Require(std::string_view name, const std::string& file) const {
  if (Find(name) >= 0) return;
  throw IoError(file + ":" + std::to_string(line_) + ": missing required column \"" + std::string(name) + "\"");
}

CsvHeader ReadCsvHeader(CsvLineSource* source, std::string_view what) {
  std::string_view line;
  for (;;) {
    switch (source->Next(&line)) {
      case CsvLineSource::Status::kLine:
        return CsvHeader(line, source->name(), source->line_number());
      case CsvLineSource::Status::kTooLong:
        throw IoError(source->name() + ":" + std::to_string(source->line_number()) +
                      ": header line longer than " + std::to_string(CsvLineSource::kMaxLineBytes) + " bytes");
      case CsvLineSource::Status::kEnd:
        throw IoError(source->name() + ": no header row (empty " + std::string(what) + " file)");
      case CsvLineSource::Status::kReadError:
        throw IoError(source->error());
    }
  }
}

namespace {

CsvHeader ReadHeader(CsvLineSource* source, std::string_view what) { return ReadCsvHeader(source, what); }

std::string LinePrefix(const std::string& file, std::uint64_t line) {
  std::string s = file;
  s += ':';
  AppendInt(&s, static_cast<std::int64_t>(line));
  s += ": ";
  return s;
}

}  // namespace

// ---------------------------------------------------------------- data lines

void SkipCsvLine(const CsvLineSource& source, ReadStats* stats, const IssueCallback& on_issue, LineError reason,
                 const std::string& what) {
  stats->skipped[static_cast<int>(reason)]++;
  if (!on_issue) return;
  LineIssue issue;
  issue.file = source.name();
  issue.line = source.line_number();
  issue.reason = ToString(reason);
  issue.message = LinePrefix(source.name(), issue.line) + what;
  on_issue(issue);
}

bool NextCsvDataLine(CsvLineSource* source, ReadStats* stats, const IssueCallback& on_issue, std::string_view* line) {
  for (;;) {
    switch (source->Next(line)) {
      case CsvLineSource::Status::kLine:
        stats->data_lines++;
        return true;
      case CsvLineSource::Status::kTooLong:
        stats->data_lines++;
        SkipCsvLine(*source, stats, on_issue, LineError::kMalformed,
                    "line longer than " + std::to_string(CsvLineSource::kMaxLineBytes) + " bytes");
        break;
      case CsvLineSource::Status::kEnd:
      case CsvLineSource::Status::kReadError:
        return false;
    }
  }
}

// ---------------------------------------------------------------- plots

const char* ColumnName(PlotColumn c) {
  switch (c) {
    case PlotColumn::kTime: return "time_s";
    case PlotColumn::kRadar: return "radar";
    case PlotColumn::kRange: return "range_m";
    case PlotColumn::kAzimuth: return "azimuth_deg";
    case PlotColumn::kTrackId: return "track_id";
    case PlotColumn::kModeS: return "mode_s";
    case PlotColumn::kMode3A: return "mode_3a";
    case PlotColumn::kFlightLevel: return "flight_level";
    case PlotColumn::kCount: break;
  }
  return "";
}

PlotCsvReader::PlotCsvReader(CsvLineSource source, const NetworkOptions& network, AircraftRegistry* aircraft)
    : source_(std::move(source)), aircraft_(aircraft) {
  const CsvHeader header = ReadHeader(&source_, "plot");
  for (int c = 0; c < kPlotColumnCount; ++c) {
    const auto col = static_cast<PlotColumn>(c);
    if (c <= static_cast<int>(PlotColumn::kAzimuth)) header.Require(ColumnName(col), source_.name());
    column_[c] = header.Find(ColumnName(col));
  }
  field_count_ = header.size();
  fields_.resize(field_count_);
  for (const RadarSite& site : network.radars) radars_.emplace(site.id, network.Find(site.id));
}

void PlotCsvReader::Skip(LineError reason, const std::string& what) {
  SkipCsvLine(source_, &stats_, on_issue_, reason, what);
}

AircraftIndex PlotCsvReader::Identity(int kind, std::string_view value) {
  IdMap& cache = identities_[kind];
  if (const auto it = cache.find(value); it != cache.end()) return it->second;
  // First sight of this text: the core decides the identity string (docs/design.md
  // precedence is applied by the caller passing only the winning column).
  const std::string id = kind == 0 ? AircraftIdentity(value, {}, {})
                         : kind == 1 ? AircraftIdentity({}, value, {})
                                     : AircraftIdentity({}, {}, value);
  const AircraftIndex a = aircraft_->Intern(id);
  cache.emplace(std::string(value), a);
  return a;
}

bool PlotCsvReader::Next(PlotRecord* out) {
  std::string_view line;
  while (NextCsvDataLine(&source_, &stats_, on_issue_, &line)) {
    if (ParseLine(line, out)) {
      if (!out->forward_only) out->plot.seq = stats_.records++;
      return true;
    }
  }
  return false;
}

namespace {

// Parses a required numeric field; on failure reports and returns false.
template <class SkipFn>
bool NumberField(std::string_view text, const char* column, double* value, SkipFn&& skip) {
  switch (ParseDouble(text, value)) {
    case NumberParse::kOk:
      return true;
    case NumberParse::kNotFinite:
      skip(LineError::kNotFinite, std::string(column) + " " + QuoteForMessage(text) + " is not finite");
      return false;
    case NumberParse::kNotANumber:
      break;
  }
  skip(LineError::kMalformed, std::string(column) + " " + QuoteForMessage(text) + " is not a number");
  return false;
}

}  // namespace

void PlotCsvReader::Refuse(LineError reason, const std::string& what, PlotRecord* out) {
  Skip(reason, what);
  if (forward_invalid_ && reason != LineError::kMalformed) {
    out->forward_only = true;
    out->reason = reason;
    out->plot.radar = -1;
    out->plot.aircraft = kNoAircraft;
  }
}

bool PlotCsvReader::ParsePosition(PlotRecord* out) {
  const auto skip = [this, out](LineError e, const std::string& what) { Refuse(e, what, out); };
  const auto& t = out->text;
  Plot& p = out->plot;
  if (!NumberField(t[static_cast<int>(PlotColumn::kTime)], "time_s", &p.time_s, skip)) return false;

  const std::string_view radar = t[static_cast<int>(PlotColumn::kRadar)];
  const auto r = radars_.find(radar);
  if (r == radars_.end()) {
    skip(LineError::kUnknownRadar, "unknown radar " + QuoteForMessage(radar));
    return false;
  }
  p.radar = r->second;

  double range = 0.0;
  if (!NumberField(t[static_cast<int>(PlotColumn::kRange)], "range_m", &range, skip)) return false;
  if (range < 0.0) {
    skip(LineError::kNegativeRange, "range_m " + FormatDouble(range) + " is negative");
    return false;
  }
  p.range_m = range;

  double azimuth_deg = 0.0;
  if (!NumberField(t[static_cast<int>(PlotColumn::kAzimuth)], "azimuth_deg", &azimuth_deg, skip)) return false;
  if (!(azimuth_deg >= 0.0 && azimuth_deg < 360.0)) {
    skip(LineError::kAzimuthOutOfRange, "azimuth_deg " + FormatDouble(azimuth_deg) + " is outside [0, 360)");
    return false;
  }
  p.azimuth_rad = azimuth_deg * kDegToRad;
  // A value just below 360 can round to 2π in radians; the core wants [0, 2π).
  if (p.azimuth_rad >= 2.0 * kPi) p.azimuth_rad = std::nextafter(2.0 * kPi, 0.0);
  return true;
}

void PlotCsvReader::AssignIdentity(std::string_view track_id, std::string_view mode_s, std::string_view mode_3a,
                                   Plot* p) {
  // docs/design.md precedence: track_id, else mode_s, else mode_3a; none → not paired.
  if (!track_id.empty()) {
    p->aircraft = Identity(0, track_id);
    p->identity_kind = IdentityKind::kTrack;
  } else if (!mode_s.empty()) {
    p->aircraft = Identity(1, mode_s);
    p->identity_kind = IdentityKind::kModeS;
  } else if (!mode_3a.empty()) {
    p->aircraft = Identity(2, mode_3a);
    p->identity_kind = IdentityKind::kMode3A;
  } else {
    p->aircraft = kNoAircraft;
    p->identity_kind = IdentityKind::kNone;
  }
}

bool PlotCsvReader::ParseLine(std::string_view line, PlotRecord* out) {
  const std::size_t n = SplitCsvLine(line, &fields_);
  if (n != field_count_) {
    Skip(LineError::kMalformed, "expected " + std::to_string(field_count_) + " fields, found " + std::to_string(n));
    return false;
  }
  out->forward_only = false;
  // A value that parsed but cannot be used: skipped, or (SetForwardInvalid)
  // delivered as a forward_only record. Malformed text is always skipped.
  const auto skip = [this, out](LineError e, const std::string& what) { Refuse(e, what, out); };
  for (int c = 0; c < kPlotColumnCount; ++c) {
    out->text[c] = column_[c] >= 0 ? fields_[column_[c]] : std::string_view();
  }
  const auto& t = out->text;
  Plot& p = out->plot;
  out->line = source_.line_number();
  if (!ParsePosition(out)) return out->forward_only;

  // The parsers check the digits (and leave the value untouched otherwise).
  const std::string_view mode_s = t[static_cast<int>(PlotColumn::kModeS)];
  p.mode_s = 0;
  if (!mode_s.empty() && !ParseModeSAddress(mode_s, &p.mode_s)) {
    skip(LineError::kBadModeS, "mode_s " + QuoteForMessage(mode_s) + " is not 6 hex digits");
    return out->forward_only;
  }
  const std::string_view mode_3a = t[static_cast<int>(PlotColumn::kMode3A)];
  p.mode_3a = kNoMode3A;
  if (!mode_3a.empty() && !ParseMode3ACode(mode_3a, &p.mode_3a)) {
    skip(LineError::kBadMode3A, "mode_3a " + QuoteForMessage(mode_3a) + " is not 4 octal digits");
    return out->forward_only;
  }
  p.flight_level = kNaN;
  const std::string_view fl = t[static_cast<int>(PlotColumn::kFlightLevel)];
  if (!fl.empty() && !NumberField(fl, "flight_level", &p.flight_level, skip)) return out->forward_only;

  AssignIdentity(t[static_cast<int>(PlotColumn::kTrackId)], mode_s, mode_3a, &p);
  return true;
}

// ---------------------------------------------------------------- tracks

TrackCsvReader::TrackCsvReader(CsvLineSource source, AircraftRegistry* aircraft)
    : source_(std::move(source)), aircraft_(aircraft) {
  const CsvHeader header = ReadHeader(&source_, "track");
  for (const char* name : {"time_s", "track_id", "vx_mps", "vy_mps"}) header.Require(name, source_.name());
  time_ = header.Find("time_s");
  track_id_ = header.Find("track_id");
  mode_s_ = header.Find("mode_s");
  mode_3a_ = header.Find("mode_3a");
  vx_ = header.Find("vx_mps");
  vy_ = header.Find("vy_mps");
  field_count_ = header.size();
  fields_.resize(field_count_);
}

void TrackCsvReader::Skip(LineError reason, const std::string& what) {
  SkipCsvLine(source_, &stats_, on_issue_, reason, what);
}

bool TrackCsvReader::Next(TrackRecord* out) {
  std::string_view line;
  while (NextCsvDataLine(&source_, &stats_, on_issue_, &line)) {
    if (ParseLine(line, out)) {
      stats_.records++;
      return true;
    }
  }
  return false;
}

bool TrackCsvReader::ParseLine(std::string_view line, TrackRecord* out) {
  const std::size_t n = SplitCsvLine(line, &fields_);
  if (n != field_count_) {
    Skip(LineError::kMalformed, "expected " + std::to_string(field_count_) + " fields, found " + std::to_string(n));
    return false;
  }
  const auto skip = [this](LineError e, const std::string& what) { Skip(e, what); };
  TrackState& s = out->track;
  out->line = source_.line_number();
  if (!NumberField(fields_[time_], "time_s", &s.time_s, skip)) return false;
  const std::string_view id = fields_[track_id_];
  if (id.empty()) {
    Skip(LineError::kMissingTrackId, "empty track_id");
    return false;
  }
  if (!NumberField(fields_[vx_], "vx_mps", &s.vx_mps, skip)) return false;
  if (!NumberField(fields_[vy_], "vy_mps", &s.vy_mps, skip)) return false;
  // The address and code the tracker gives the track: they link it to plots
  // that carry only those (core/track_links.hpp). Checked as a plot's are.
  const std::string_view mode_s = mode_s_ >= 0 ? fields_[mode_s_] : std::string_view();
  const std::string_view mode_3a = mode_3a_ >= 0 ? fields_[mode_3a_] : std::string_view();
  if (!mode_s.empty() && !IsHexDigits(mode_s, 6)) {
    Skip(LineError::kBadModeS, "mode_s " + QuoteForMessage(mode_s) + " is not 6 hex digits");
    return false;
  }
  if (!mode_3a.empty() && !IsOctalDigits(mode_3a, 4)) {
    Skip(LineError::kBadMode3A, "mode_3a " + QuoteForMessage(mode_3a) + " is not 4 octal digits");
    return false;
  }
  s.mode_s = 0;
  if (!mode_s.empty()) (void)ParseModeSAddress(mode_s, &s.mode_s);
  s.mode_3a = kNoMode3A;
  if (!mode_3a.empty()) (void)ParseMode3ACode(mode_3a, &s.mode_3a);
  if (const auto it = identities_.find(id); it != identities_.end()) {
    s.aircraft = it->second;
  } else {
    s.aircraft = aircraft_->Intern(AircraftIdentity(id, {}, {}));
    identities_.emplace(std::string(id), s.aircraft);
  }
  return true;
}

}  // namespace ssrbias::io
