// ASTERIX output stream (docs/design.md `--asterix-out`, ssrbias-asterix-bridge):
// the corrected plots as CAT048 and, after every block, one CAT063 sensor
// status per radar, packed into data blocks.
//
// Corrected CAT048:
//  - from an ASTERIX input record: the input's bytes with I048/040 (RHO,
//    THETA) replaced by the corrected range and azimuth; every other item,
//    FSPEC included, byte-identical (SpliceCat048Position);
//  - from a CSV plot: a full CAT048 record (I048/010 of the radar's sac/sic,
//    /140, /020 TYP 5 Mode S roll-call when the plot has a Mode S address
//    else TYP 2 SSR, /040 corrected, /070, /090, /220).
//  - with estimation.time_bias, a corrected plot's I048/140 carries its
//    corrected time t = t_m − Δt (CorrectedPlot::time_corrected_s, to the
//    item's 1/128 s); without it (Δt = 0) the measured time, byte-identical;
//  - a plot that cannot be corrected (forwarded as measured, PlotStatus) keeps
//    its measured I048/040 and /140: docs/design.md's in-line guarantee holds on this output too.
// CAT063: asterix_output.hpp (SensorStatusOf); I063/070 when the service
// estimates the time-stamping bias (estimation.time_bias).
//
// Pass-through: an input data block of any other category (decoded here or
// not: CAT034, CAT021, CAT062, CAT001/002, CAT008, ...) goes out whole and
// byte-identical, in its place in the input order (PassBlock).
// Packing: consecutive records of one category share a data block of at most
// `max_block_bytes` (1400 by default: one block fits one Ethernet datagram,
// so a file written here can be sent as it is, block by block, over UDP).
// Each finished block goes to the sink. Raw data-block framing: the Reader
// detects it (asterix_reader.hpp).
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <array>
#include <cstdio>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ssrbias::io::asterix {

/// Copies the CAT048 record `record` (FSPEC first) to *out with I048/040
/// replaced by `range_m` / `azimuth_deg` (rounded to 1/256 NM and 360/2^16 °).
/// false (nothing appended) with *error set when the record has no I048/040,
/// is cut short, or the value does not fit the item (range ≥ 256 NM, NaN).
[[nodiscard]] bool SpliceCat048Position(std::span<const std::uint8_t> record, double range_m, double azimuth_deg,
                                        std::vector<std::uint8_t>* out, std::string* error);

/// Moves the I048/140 time of day of the CAT048 record `record` (FSPEC first,
/// modified in place) earlier by `shift_s` (the time-stamp bias Δt:
/// t = t_m − Δt), rounded to its LSB of 1/128 s and wrapped at midnight.
/// false with *error set when the record has no I048/140 or is cut short.
[[nodiscard]] bool ShiftCat048Time(std::span<std::uint8_t> record, double shift_s, std::string* error);

/// The CAT048 report of a plot read from CSV (see above), position `range_m`
/// / `azimuth_deg`. false when the radar has no sac/sic.
[[nodiscard]] bool ReportOfCsvPlot(const Plot& plot, const std::array<std::string_view, kPlotColumnCount>& text,
                                   const RadarSite& site, double range_m, double azimuth_deg, Cat048Report* out,
                                   std::string* error);

/// The position a corrected plot goes out with: corrected, or as measured
/// when no correction could be computed (!IsCorrected(status): kNotFinite through kBeyondMaxRange).
void OutputPosition(const CorrectedPlot& corrected, double* range_m, double* azimuth_deg);

struct OutputStats {
  std::uint64_t cat048 = 0;        ///< corrected plots written
  std::uint64_t cat048_copied = 0; ///< CAT048 records without a usable position, copied unchanged
  std::uint64_t cat063 = 0;        ///< sensor status records written
  std::uint64_t unencodable = 0;   ///< plots that could not be written (value outside its item), counted
  std::uint64_t blocks = 0;        ///< data blocks handed to the sink (passed ones included)
  std::uint64_t bytes = 0;
  std::uint64_t passed = 0;        ///< input data blocks passed through whole (PassBlock)
  /// ... per category: the one per-category count of the pass-through (the
  /// offline replay's log and summary, the bridge's counters line).
  std::array<std::uint64_t, 256> passed_by_category{};
};

/// "CAT:N" for each category with a count, space-separated ("8:3 34:12"); "-" when none.
[[nodiscard]] std::string FormatByCategory(const std::array<std::uint64_t, 256>& counts);

/// Packs records into data blocks and hands each finished block to a sink.
class OutputStream {
 public:
  using Sink = std::function<void(std::span<const std::uint8_t> block)>;
  /// `system`: I063/010, the data source ssrbias reports under.
  OutputStream(std::vector<RadarSite> radars, DataSource system, Sink sink, std::size_t max_block_bytes = 1400);

  /// A corrected plot from an ASTERIX input record (its bytes, FSPEC first).
  /// A splice failure writes the input record unchanged and counts it.
  void CorrectedFromRecord(std::span<const std::uint8_t> input_record, const CorrectedPlot& corrected);
  /// The same from the corrected values as they travel (degrees: DDS
  /// CorrectedPlot). time_shift_s: time_s − time_corrected_s (Δt; 0 leaves
  /// I048/140 as it came).
  void CorrectedFromRecord(std::span<const std::uint8_t> input_record, PlotStatus status, double range_corrected_m,
                           double azimuth_corrected_deg, double time_shift_s = 0.0);
  /// An input CAT048 record that gave no plot (forwarded unchanged).
  void CopyRecord(std::span<const std::uint8_t> input_record);
  /// An input data block not corrected here (any category but CAT048): the
  /// pending block goes out first, then this one, byte-identical.
  void PassBlock(std::span<const std::uint8_t> block);
  /// A corrected plot read from CSV: encoded fully.
  void CorrectedFromCsv(const std::array<std::string_view, kPlotColumnCount>& text, const CorrectedPlot& corrected);
  /// One CAT063 per radar of the block (radars without sac/sic are skipped).
  void Block(const BlockReport& report);
  /// One CAT063 for one radar's estimate (the bridge, from BiasEstimate).
  void SensorStatus(RadarIndex radar, const RadarEstimate& estimate, double time_s);
  /// Hands the pending block to the sink.
  void Flush();

  [[nodiscard]] const OutputStats& stats() const { return stats_; }
  /// Last problem (for a log line), empty when none.
  [[nodiscard]] const std::string& last_error() const { return error_; }

 private:
  void Add(int category, std::span<const std::uint8_t> record);

  std::vector<RadarSite> radars_;
  DataSource system_;
  Sink sink_;
  std::size_t max_block_bytes_;
  int category_ = -1;
  std::vector<std::uint8_t> records_;  // of the pending block
  std::vector<std::uint8_t> scratch_;
  std::vector<std::uint8_t> block_;
  OutputStats stats_;
  std::string error_;
};

/// An OutputStream into a file (raw data blocks). Throws IoError when the
/// file cannot be opened or written.
class OutputRecording {
 public:
  OutputRecording(const std::string& path, std::vector<RadarSite> radars, DataSource system);
  ~OutputRecording();
  OutputRecording(const OutputRecording&) = delete;
  OutputRecording& operator=(const OutputRecording&) = delete;
  [[nodiscard]] OutputStream& stream() { return stream_; }
  /// Flushes and closes; throws IoError on a write failure.
  void Close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
  OutputStream stream_;
};

/// "SAC/SIC" (each 0..255) → DataSource; false when malformed.
[[nodiscard]] bool ParseDataSource(std::string_view text, DataSource* out);

}  // namespace ssrbias::io::asterix
