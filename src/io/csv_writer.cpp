#include "ssrbias/io/csv_writer.hpp"

#include "ssrbias/io/text.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <utility>

namespace ssrbias::io {

namespace {

// Shortest round-trip text of v at p (32 bytes of room); "nan"/"inf" as in
// AppendDouble. Returns the end.
char* PutDouble(char* p, double v) {
  if (!std::isfinite(v)) {
    const char* t = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    const std::size_t n = std::strlen(t);
    std::memcpy(p, t, n);
    return p + n;
  }
  return ToCharsShortest(p, v);
}

char* PutText(char* p, std::string_view s) {
  if (s.empty()) return p;  // an empty view may have a null data(): memcpy's arguments must not be null
  std::memcpy(p, s.data(), s.size());
  return p + s.size();
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw IoError(path_ + ": cannot write: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IONBF, 0);  // we buffer ourselves
  buffer_ = std::make_unique<char[]>(kBufferBytes);
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) std::fclose(file_);  // error path: the caller already failed
}

void OutputFile::Append(std::string_view text) {
  while (!text.empty()) {
    if (size_ == kBufferBytes) Flush();
    const std::size_t n = std::min(text.size(), kBufferBytes - size_);
    std::memcpy(buffer_.get() + size_, text.data(), n);
    size_ += n;
    text.remove_prefix(n);
  }
}

void OutputFile::Flush() {
  if (file_ == nullptr) throw IoError(path_ + ": write after close");
  if (size_ > 0 && std::fwrite(buffer_.get(), 1, size_, file_) != size_) {
    throw IoError(path_ + ": write error: " + std::strerror(errno));
  }
  size_ = 0;
  if (std::fflush(file_) != 0) throw IoError(path_ + ": write error: " + std::strerror(errno));
}

void OutputFile::Close() {
  if (file_ == nullptr) return;
  Flush();
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw IoError(path_ + ": write error: " + std::strerror(errno));
}

// ---------------------------------------------------------------- estimates

EstimatesCsvWriter::EstimatesCsvWriter(const std::string& path, std::vector<std::string> radar_ids, bool time_bias)
    : file_(path), radar_ids_(std::move(radar_ids)), time_bias_(time_bias) {
  file_.Append(kEstimatesHeader);
  if (time_bias_) file_.Append(kEstimatesTimeBiasColumns);
  file_.Append("\n");
  file_.Flush();
}

void EstimatesCsvWriter::Write(const BlockReport& report) {
  std::string b;  // once per block: a std::string is fine here
  for (std::size_t r = 0; r < report.radars.size(); ++r) {
    const RadarEstimate& e = report.radars[r];
    const Mat3& P = e.covariance;
    const auto sigma = [&](int i) { return std::sqrt(std::max(P(i, i), 0.0)); };
    AppendInt(&b, report.block);
    b += ',';
    AppendDouble(&b, report.time_s);
    b += ',';
    b += r < radar_ids_.size() ? radar_ids_[r] : std::to_string(r);
    b += ',';
    AppendDouble(&b, e.bias.range_bias_m);
    b += ',';
    AppendDouble(&b, e.bias.range_gain);
    b += ',';
    AppendDouble(&b, e.bias.azimuth_bias_rad * kRadToDeg);
    b += ',';
    AppendDouble(&b, sigma(kRangeBias));
    b += ',';
    AppendDouble(&b, sigma(kRangeGain));
    b += ',';
    AppendDouble(&b, sigma(kAzimuthBias) * kRadToDeg);
    b += ',';
    b += ToString(e.status);
    b += ',';
    AppendInt(&b, e.pairs_in_block);
    b += ',';
    AppendDouble(&b, P(kRangeBias, kRangeGain));
    b += ',';
    AppendDouble(&b, P(kRangeBias, kAzimuthBias) * kRadToDeg);
    b += ',';
    AppendDouble(&b, P(kRangeGain, kAzimuthBias) * kRadToDeg);
    if (time_bias_) {
      b += ',';
      AppendDouble(&b, e.time_bias_s);
      b += ',';
      AppendDouble(&b, std::sqrt(std::max(e.time_bias_var, 0.0)));
      b += ',';
      AppendDouble(&b, std::sqrt(std::max(e.relative_time_bias_var, 0.0)));
    }
    b += '\n';
  }
  file_.Append(b);
  file_.Flush();
}

// ---------------------------------------------------------------- corrected

CorrectedCsvWriter::CorrectedCsvWriter(const std::string& path, const std::array<bool, kPlotColumnCount>& present,
                                       bool time_bias)
    : file_(path), present_(present), time_bias_(time_bias) {
  std::string header;
  for (int c = 0; c < kPlotColumnCount; ++c) {
    if (!present_[c]) continue;
    header += ColumnName(static_cast<PlotColumn>(c));
    header += ',';
  }
  header += "range_corrected_m,azimuth_corrected_deg,transponder_bias_m,x_m,y_m,height_source,status";
  header += time_bias_ ? kCorrectedTimeColumn : "";
  header += '\n';
  file_.Append(header);
  file_.Flush();
}

void CorrectedCsvWriter::Write(const std::array<std::string_view, kPlotColumnCount>& text,
                               const CorrectedPlot& c) {
  // Input fields are at most a line (CsvLineSource::kMaxLineBytes) in total.
  std::size_t n = 6 * 33 + 16 + 24;
  for (int i = 0; i < kPlotColumnCount; ++i) n += present_[i] ? text[i].size() + 1 : 0;
  if (n > OutputFile::kMaxRowBytes) return;  // cannot happen with the reader's limit
  char* p = file_.Reserve(n);
  for (int i = 0; i < kPlotColumnCount; ++i) {
    if (!present_[i]) continue;
    p = PutText(p, text[i]);
    *p++ = ',';
  }
  // The correction can push an azimuth just across north: keep [0, 360).
  double az_deg = c.azimuth_corrected_rad * kRadToDeg;
  if (az_deg < 0.0 || az_deg >= 360.0) {
    az_deg = std::fmod(az_deg, 360.0);
    if (az_deg < 0.0) az_deg += 360.0;
    if (az_deg >= 360.0) az_deg = 0.0;
  }
  p = PutDouble(p, c.range_corrected_m);
  *p++ = ',';
  p = PutDouble(p, az_deg);
  *p++ = ',';
  p = PutDouble(p, c.transponder_bias_m);
  *p++ = ',';
  p = PutDouble(p, c.x_m);
  *p++ = ',';
  p = PutDouble(p, c.y_m);
  *p++ = ',';
  p = PutText(p, ToString(c.height_source));
  *p++ = ',';
  p = PutText(p, ToString(c.status));
  if (time_bias_) {
    *p++ = ',';
    p = PutDouble(p, c.time_corrected_s);
  }
  *p++ = '\n';
  file_.Commit(p);
}

void CorrectedCsvWriter::WriteAsMeasured(const std::array<std::string_view, kPlotColumnCount>& text,
                                         std::string_view status) {
  std::size_t n = 64 + status.size() + text[static_cast<int>(PlotColumn::kTime)].size();
  for (int i = 0; i < kPlotColumnCount; ++i) n += present_[i] ? 2 * text[i].size() + 1 : 0;
  if (n > OutputFile::kMaxRowBytes) return;  // cannot happen with the reader's limit
  char* p = file_.Reserve(n);
  for (int i = 0; i < kPlotColumnCount; ++i) {
    if (!present_[i]) continue;
    p = PutText(p, text[i]);
    *p++ = ',';
  }
  p = PutText(p, text[static_cast<int>(PlotColumn::kRange)]);
  *p++ = ',';
  p = PutText(p, text[static_cast<int>(PlotColumn::kAzimuth)]);
  p = PutText(p, ",0,nan,nan,default,");
  p = PutText(p, status);
  if (time_bias_) {  // as measured: the time as read
    *p++ = ',';
    p = PutText(p, text[static_cast<int>(PlotColumn::kTime)]);
  }
  *p++ = '\n';
  file_.Commit(p);
}

}  // namespace ssrbias::io
