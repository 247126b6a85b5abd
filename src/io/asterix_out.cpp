// ASTERIX output stream (see ssrbias/io/asterix_out.hpp).
#include "ssrbias/io/asterix_out.hpp"

#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_output.hpp"

#include <charconv>
#include <cmath>

namespace ssrbias::io::asterix {
namespace {

constexpr double kRhoLsb = kMetresPerNm / 256.0;
constexpr double kAngle16Lsb = 360.0 / 65536.0;

bool Fail(std::string* error, std::string what) {
  if (error != nullptr) *error = std::move(what);
  return false;
}

// Hex / octal text of a fixed number of digits (the CSV columns' forms).
bool ParseDigits(std::string_view s, int base, std::uint32_t* out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out, base);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Offset in a CAT048 record of item FRN 1–4 (I048/010 2 octets, /140 3,
// /020 FX-extended, /040 4): all four sit in the first FSPEC octet, so the
// offset needs nothing of the record beyond the items before it. False (and
// *error) when the FSPEC or the item is cut short or the item is absent.
bool FirstOctetItem(std::span<const std::uint8_t> record, int frn, std::size_t size, const char* name,
                    std::size_t* at, std::string* error) {
  std::size_t fspec = 0;
  while (fspec < record.size() && (record[fspec] & 1U) != 0) ++fspec;
  if (fspec >= record.size()) return Fail(error, "CAT048 record: FSPEC cut short");
  const std::uint8_t first = record[0];
  if ((first & (0x80U >> (frn - 1))) == 0) return Fail(error, std::string("CAT048 record without ") + name);
  std::size_t a = fspec + 1;
  if (frn > 1 && (first & 0x80U)) a += 2;
  if (frn > 2 && (first & 0x40U)) a += 3;
  if (frn > 3 && (first & 0x20U)) {
    while (a < record.size() && (record[a] & 1U) != 0) ++a;
    ++a;
  }
  if (a + size > record.size()) return Fail(error, std::string("CAT048 record: ") + name + " cut short");
  *at = a;
  return true;
}

}  // namespace

bool SpliceCat048Position(std::span<const std::uint8_t> record, double range_m, double azimuth_deg,
                          std::vector<std::uint8_t>* out, std::string* error) {
  std::size_t at = 0;  // I048/040: FRN 4, 4 octets
  if (!FirstOctetItem(record, 4, 4, "I048/040", &at, error)) return false;
  if (!std::isfinite(range_m) || !std::isfinite(azimuth_deg)) return Fail(error, "I048/040: position not finite");
  const double rho = std::nearbyint(range_m / kRhoLsb);
  if (rho < 0.0 || rho > 65535.0) return Fail(error, "I048/040: corrected range outside [0, 256) NM");
  const double q = std::nearbyint(azimuth_deg / kAngle16Lsb);
  const auto theta = static_cast<std::uint32_t>(q - 65536.0 * std::floor(q / 65536.0)) & 0xFFFFU;
  const auto r = static_cast<std::uint32_t>(rho);
  const std::size_t base = out->size();
  out->insert(out->end(), record.begin(), record.end());
  (*out)[base + at] = static_cast<std::uint8_t>(r >> 8);
  (*out)[base + at + 1] = static_cast<std::uint8_t>(r);
  (*out)[base + at + 2] = static_cast<std::uint8_t>(theta >> 8);
  (*out)[base + at + 3] = static_cast<std::uint8_t>(theta);
  return true;
}

bool ShiftCat048Time(std::span<std::uint8_t> record, double shift_s, std::string* error) {
  std::size_t at = 0;  // I048/140: FRN 2, 3 octets
  if (!FirstOctetItem(record, 2, 3, "I048/140", &at, error)) return false;
  if (!std::isfinite(shift_s)) return Fail(error, "I048/140: time shift not finite");
  constexpr double kDay = kSecondsPerDay * 128.0;
  const double count = static_cast<double>((std::uint32_t{record[at]} << 16) | (std::uint32_t{record[at + 1]} << 8) |
                                           record[at + 2]);
  double q = std::nearbyint(count - shift_s * 128.0);
  q -= kDay * std::floor(q / kDay);
  const auto c = static_cast<std::uint32_t>(q) & 0xFFFFFFU;
  record[at] = static_cast<std::uint8_t>(c >> 16);
  record[at + 1] = static_cast<std::uint8_t>(c >> 8);
  record[at + 2] = static_cast<std::uint8_t>(c);
  return true;
}

bool ReportOfCsvPlot(const Plot& plot, const std::array<std::string_view, kPlotColumnCount>& text,
                     const RadarSite& site, double range_m, double azimuth_deg, Cat048Report* out,
                     std::string* error) {
  if (site.sac < 0 || site.sac > 255 || site.sic < 0 || site.sic > 255) {
    return Fail(error, "radar " + site.id + " has no sac/sic: its plots cannot be written as CAT048");
  }
  *out = Cat048Report{};
  out->source = DataSource{static_cast<std::uint8_t>(site.sac), static_cast<std::uint8_t>(site.sic)};
  if (std::isfinite(plot.time_s)) out->time_of_day_s = plot.time_s - kSecondsPerDay * std::floor(plot.time_s / kSecondsPerDay);
  Cat048Descriptor d;
  std::uint32_t address = 0;
  const bool has_address = ParseDigits(text[static_cast<int>(PlotColumn::kModeS)], 16, &address) && address <= 0xFFFFFFU;
  d.typ = has_address ? 5 : 2;  // Mode S roll-call, else SSR
  out->descriptor = d;
  out->range_m = range_m;
  out->azimuth_deg = azimuth_deg - 360.0 * std::floor(azimuth_deg / 360.0);
  std::uint32_t code = 0;
  if (ParseDigits(text[static_cast<int>(PlotColumn::kMode3A)], 8, &code) && code <= 07777) {
    out->mode_3a = Mode3A{static_cast<std::uint16_t>(code)};
  }
  if (std::isfinite(plot.flight_level)) out->flight_level = plot.flight_level;
  if (has_address) out->aircraft_address = address;
  return true;
}

void OutputPosition(const CorrectedPlot& c, double* range_m, double* azimuth_deg) {
  if (!IsCorrected(c.status)) {
    *range_m = c.plot.range_m;
    *azimuth_deg = c.plot.azimuth_rad * kRadToDeg;
  } else {
    *range_m = c.range_corrected_m;
    *azimuth_deg = c.azimuth_corrected_rad * kRadToDeg;
  }
}

OutputStream::OutputStream(std::vector<RadarSite> radars, DataSource system, Sink sink, std::size_t max_block_bytes)
    : radars_(std::move(radars)), system_(system), sink_(std::move(sink)),
      max_block_bytes_(std::max<std::size_t>(max_block_bytes, 64)) {
  records_.reserve(max_block_bytes_);
  scratch_.reserve(512);
  block_.reserve(max_block_bytes_ + 3);
}

void OutputStream::Add(int category, std::span<const std::uint8_t> record) {
  if (category != category_ || records_.size() + record.size() + 3 > max_block_bytes_) Flush();
  category_ = category;
  records_.insert(records_.end(), record.begin(), record.end());
}

void OutputStream::Flush() {
  if (records_.empty()) return;
  block_.clear();
  if (AppendDataBlock(category_, records_, &block_)) {
    ++stats_.blocks;
    stats_.bytes += block_.size();
    sink_(block_);
  }
  records_.clear();
}

void OutputStream::PassBlock(std::span<const std::uint8_t> block) {
  if (block.size() < 3) return;
  Flush();  // what came before it leaves before it
  ++stats_.passed;
  ++stats_.passed_by_category[block[0]];
  ++stats_.blocks;
  stats_.bytes += block.size();
  sink_(block);
}

void OutputStream::CopyRecord(std::span<const std::uint8_t> input_record) {
  ++stats_.cat048_copied;
  Add(48, input_record);
}

void OutputStream::CorrectedFromRecord(std::span<const std::uint8_t> input_record, const CorrectedPlot& corrected) {
  CorrectedFromRecord(input_record, corrected.status, corrected.range_corrected_m,
                      corrected.azimuth_corrected_rad * kRadToDeg, corrected.plot.time_s - corrected.time_corrected_s);
}

void OutputStream::CorrectedFromRecord(std::span<const std::uint8_t> input_record, PlotStatus status,
                                       double range_corrected_m, double azimuth_corrected_deg, double time_shift_s) {
  if (!IsCorrected(status)) {  // forwarded as measured: the input as it came
    Add(48, input_record);
    ++stats_.cat048;
    return;
  }
  scratch_.clear();
  if (!SpliceCat048Position(input_record, range_corrected_m, azimuth_corrected_deg, &scratch_, &error_)) {
    ++stats_.unencodable;
    Add(48, input_record);  // still forwarded (as measured)
    return;
  }
  // time_bias: the corrected time (a record without I048/140 keeps none).
  if (time_shift_s != 0.0 && std::isfinite(time_shift_s)) (void)ShiftCat048Time(scratch_, time_shift_s, nullptr);
  ++stats_.cat048;
  Add(48, scratch_);
}

void OutputStream::CorrectedFromCsv(const std::array<std::string_view, kPlotColumnCount>& text,
                                    const CorrectedPlot& corrected) {
  const RadarIndex r = corrected.plot.radar;
  if (r < 0 || static_cast<std::size_t>(r) >= radars_.size()) {
    ++stats_.unencodable;
    error_ = "plot of an unknown radar";
    return;
  }
  double range_m = 0.0, azimuth_deg = 0.0;
  OutputPosition(corrected, &range_m, &azimuth_deg);
  Cat048Report report;
  scratch_.clear();
  if (!ReportOfCsvPlot(corrected.plot, text, radars_[static_cast<std::size_t>(r)], range_m, azimuth_deg, &report,
                       &error_)) {
    ++stats_.unencodable;
    return;
  }
  // time_bias: a corrected plot carries its corrected time (= time_s otherwise).
  const double t = corrected.time_corrected_s;
  if (IsCorrected(corrected.status) && t != corrected.plot.time_s && std::isfinite(t)) {
    double tod = t - kSecondsPerDay * std::floor(t / kSecondsPerDay);
    if (std::nearbyint(tod * 128.0) >= kSecondsPerDay * 128.0) tod = 0.0;  // rounds to midnight
    report.time_of_day_s = tod;
  }
  if (!EncodeCat048(report, &scratch_, &error_)) {
    ++stats_.unencodable;
    return;
  }
  ++stats_.cat048;
  Add(48, scratch_);
}

void OutputStream::SensorStatus(RadarIndex radar, const RadarEstimate& estimate, double time_s) {
  if (radar < 0 || static_cast<std::size_t>(radar) >= radars_.size()) return;
  Cat063Status status;
  // I063/070 with estimation.time_bias (the estimate's Δt: t_m = t + Δt, CAT063's sign).
  const double time_bias_s = estimate.has_time_bias ? estimate.time_bias_s : kNaN;
  if (!SensorStatusOf(radars_[static_cast<std::size_t>(radar)], estimate, time_s, system_, time_bias_s, &status,
                      &error_))
    return;
  scratch_.clear();
  if (!EncodeCat063(status, &scratch_, &error_)) {
    ++stats_.unencodable;
    return;
  }
  ++stats_.cat063;
  Add(63, scratch_);
}

void OutputStream::Block(const BlockReport& report) {
  for (std::size_t r = 0; r < report.radars.size(); ++r) {
    SensorStatus(static_cast<RadarIndex>(r), report.radars[r], report.time_s);
  }
  Flush();  // the block's status leaves together, before the next plots
}

OutputRecording::OutputRecording(const std::string& path, std::vector<RadarSite> radars, DataSource system)
    : path_(path), f_(std::fopen(path.c_str(), "wb")),
      stream_(std::move(radars), system, [this](std::span<const std::uint8_t> b) {
        if (f_ != nullptr && std::fwrite(b.data(), 1, b.size(), f_) != b.size()) failed_ = true;
      }) {
  if (f_ == nullptr) throw IoError(path + ": cannot open for writing");
}

OutputRecording::~OutputRecording() {
  if (f_ != nullptr) std::fclose(f_);
}

void OutputRecording::Close() {
  stream_.Flush();
  if (f_ == nullptr) return;
  const bool ok = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || failed_) throw IoError(path_ + ": write failed");
}

bool ParseDataSource(std::string_view text, DataSource* out) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) return false;
  unsigned sac = 0, sic = 0;
  const auto a = std::from_chars(text.data(), text.data() + slash, sac);
  const auto b = std::from_chars(text.data() + slash + 1, text.data() + text.size(), sic);
  if (a.ec != std::errc() || a.ptr != text.data() + slash || b.ec != std::errc() ||
      b.ptr != text.data() + text.size() || sac > 255 || sic > 255) {
    return false;
  }
  *out = DataSource{static_cast<std::uint8_t>(sac), static_cast<std::uint8_t>(sic)};
  return true;
}

std::string FormatByCategory(const std::array<std::uint64_t, 256>& counts) {
  std::string s;
  for (std::size_t c = 0; c < counts.size(); ++c) {
    if (counts[c] == 0) continue;
    if (!s.empty()) s += ' ';
    s += std::to_string(c);
    s += ':';
    s += std::to_string(counts[c]);
  }
  return s.empty() ? "-" : s;
}

}  // namespace ssrbias::io::asterix
