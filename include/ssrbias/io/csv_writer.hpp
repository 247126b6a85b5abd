// Writers of the estimates CSV and the corrected-plots CSV (docs/design.md "Files").
// Doubles are written in their shortest round-trip form (std::to_chars), so a
// reader gets back exactly the values the pipeline produced. Interface units:
// metres, degrees; covariances in the same units as their two terms.
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ssrbias::io {

/// A buffered output file. Errors (open, write, disk full) are IoError with
/// the file name; Close() must be called to see a late write error.
/// Rows are formatted straight into the buffer (Reserve/Commit): the corrected
/// plots file gets one row per plot, so this is on the per-plot path.
class OutputFile {
 public:
  /// Opens (truncates) the file. Throws IoError.
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Room for at least n more bytes (flushing first if needed); write up to n
  /// bytes at the returned pointer, then Commit(end). n <= kMaxRowBytes.
  /// Throws IoError.
  char* Reserve(std::size_t n) {
    if (n > kBufferBytes - size_) Flush();
    return buffer_.get() + size_;
  }
  void Commit(const char* end) { size_ = static_cast<std::size_t>(end - buffer_.get()); }
  /// Appends text of any length. Throws IoError.
  void Append(std::string_view text);
  /// Writes the buffer out now. Throws IoError.
  void Flush();
  /// Flushes and closes. Throws IoError on any write error. Idempotent.
  void Close();
  [[nodiscard]] const std::string& path() const { return path_; }

  static constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
  /// Larger than any row: a plot line is at most CsvLineSource::kMaxLineBytes.
  static constexpr std::size_t kMaxRowBytes = std::size_t{1} << 18;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;
  std::size_t size_ = 0;
};

/// Column order of the estimates CSV.
inline constexpr const char* kEstimatesHeader =
    "block,time_s,radar,range_bias_m,range_gain,azimuth_bias_deg,"
    "sigma_range_bias_m,sigma_range_gain,sigma_azimuth_bias_deg,status,pairs,"
    "cov_range_bias_gain,cov_range_bias_azimuth,cov_gain_azimuth";
/// Appended to the corrected plots with estimation.time_bias.
inline constexpr const char* kCorrectedTimeColumn = ",time_corrected_s";
/// Appended with estimation.time_bias (docs/design.md "Time-stamp bias").
inline constexpr const char* kEstimatesTimeBiasColumns = ",time_bias_s,sigma_time_bias_s,sigma_relative_time_bias_s";

/// One row per radar per block.
class EstimatesCsvWriter {
 public:
  /// radar_ids: by RadarIndex. time_bias: the time-bias columns too
  /// (kEstimatesTimeBiasColumns). Throws IoError.
  EstimatesCsvWriter(const std::string& path, std::vector<std::string> radar_ids, bool time_bias = false);
  /// Appends the rows of one block and flushes them (a block is rare and the
  /// file is then usable while a long run goes on).
  void Write(const BlockReport& report);
  void Close() { file_.Close(); }

 private:
  OutputFile file_;
  std::vector<std::string> radar_ids_;
  bool time_bias_ = false;
};

/// The corrected plots: the input's known plot columns (those present in the
/// input, in canonical order) as read, then
/// range_corrected_m,azimuth_corrected_deg,transponder_bias_m,x_m,y_m,height_source
/// (mode_c | last_mode_c | default: where the height that placed the plot came from),status,
/// and with estimation.time_bias a last column time_corrected_s (t = t_m − Δt;
/// absent otherwise, so the file is the 3-term model's byte for byte).
class CorrectedCsvWriter {
 public:
  /// present[c]: column c is written. time_bias: the time_corrected_s column
  /// too. Throws IoError.
  CorrectedCsvWriter(const std::string& path, const std::array<bool, kPlotColumnCount>& present,
                     bool time_bias = false);
  /// `text` holds the input text of each column (PlotRecord::text).
  void Write(const std::array<std::string_view, kPlotColumnCount>& text, const CorrectedPlot& corrected);
  /// A line whose values cannot be corrected (PlotRecord::forward_only): the
  /// measured range and azimuth as read, no position, `status` the reason.
  void WriteAsMeasured(const std::array<std::string_view, kPlotColumnCount>& text, std::string_view status);
  void Close() { file_.Close(); }

 private:
  OutputFile file_;
  std::array<bool, kPlotColumnCount> present_{};
  bool time_bias_ = false;
};

}  // namespace ssrbias::io
