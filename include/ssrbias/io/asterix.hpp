// EUROCONTROL ASTERIX: decoded values and the data-block decoder.
//
// Editions (shared/asterix-specs): CAT001 1.4 (monoradar plots; tracks are
// recognised and stepped over), CAT021 2.7 (ADS-B target reports), CAT034
// 1.29 (monoradar service messages), CAT048 1.32 (monoradar target reports),
// CAT062 1.21 (system tracks), CAT063 1.7 (sensor status).
//
// A data block is CAT (1 byte), LEN (2 bytes, big-endian, the whole block)
// and records; a record is its FSPEC (FX-chained presence bits, FRN 1 in the
// most significant bit) followed by the items the FSPEC marks, in UAP order.
// Every item of these UAPs is stepped over by its own length rule (fixed,
// extended, repetitive, repetitive-FX, explicit, compound); only the items
// ssrbias uses are decoded into the structures below, in SI units at the edge
// (metres, degrees, seconds, m/s; flight levels stay flight levels).
//
// Bad data never crashes and never allocates without bound: a block whose
// LEN runs past its frame, a truncated FSPEC or item, an FSPEC bit for an
// undefined item — each is counted (DecodeStats) and reported once through the
// issue callback with its byte offset, and decoding resumes at the next block.
// Blocks of categories without a UAP here are stepped over by LEN, counted.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>

namespace ssrbias::io::asterix {

inline constexpr double kMetresPerNm = 1852.0;
inline constexpr double kMetresPerFoot = 0.3048;
inline constexpr double kSecondsPerDay = 86400.0;

/// Categories with a UAP in this decoder.
enum class Category : std::uint8_t {
  kCat001 = 1, kCat021 = 21, kCat034 = 34, kCat048 = 48, kCat062 = 62, kCat063 = 63
};

/// I0xx/010 (and I063/050): the data source.
struct DataSource {
  std::uint8_t sac = 0;
  std::uint8_t sic = 0;
  friend bool operator==(const DataSource&, const DataSource&) = default;
};

/// Mode 3/A code with its validity bits. `code` is the 12-bit reply: the four
/// octal digits A4A2A1 B4B2B1 C4C2C1 D4D2D1, so "7500" is 07500.
struct Mode3A {
  std::uint16_t code = 0;
  bool not_validated = false;  ///< V
  bool garbled = false;        ///< G
  bool smoothed = false;       ///< L (I048/070: not extracted this scan) / CH (I062/060: changed)
  /// Usable as an aircraft identity: validated and not garbled.
  [[nodiscard]] bool usable() const { return !not_validated && !garbled; }
  friend bool operator==(const Mode3A&, const Mode3A&) = default;
};

// ------------------------------------------------------------------ CAT048

/// I048/020 target report descriptor (first two octets; further extents are
/// stepped over).
struct Cat048Descriptor {
  /// TYP: 0 no detection, 1 PSR, 2 SSR, 3 SSR+PSR, 4 Mode S all-call,
  /// 5 Mode S roll-call, 6 all-call+PSR, 7 roll-call+PSR.
  std::uint8_t typ = 0;
  bool sim = false;  ///< simulated target report
  bool rdp = false;  ///< RDP chain 2
  bool spi = false;
  bool rab = false;  ///< report from a field monitor (fixed transponder)
  bool has_second_octet = false;
  bool tst = false;  ///< test target report
  bool err = false;
  bool xpp = false;
  bool me = false;
  bool mi = false;
  std::uint8_t foefri = 0;
  /// An SSR or Mode S detection (TYP 2..7): a range the bias model covers.
  [[nodiscard]] bool secondary() const { return typ >= 2; }
  friend bool operator==(const Cat048Descriptor&, const Cat048Descriptor&) = default;
};

struct Cat048Report {
  std::optional<DataSource> source;           ///< I048/010
  std::optional<double> time_of_day_s;        ///< I048/140, [0, 86400), LSB 1/128 s
  std::optional<Cat048Descriptor> descriptor; ///< I048/020
  std::optional<double> range_m;              ///< I048/040 RHO, LSB 1/256 NM
  std::optional<double> azimuth_deg;          ///< I048/040 THETA, LSB 360/2^16 °
  std::optional<Mode3A> mode_3a;              ///< I048/070
  std::optional<double> flight_level;         ///< I048/090, LSB 1/4 FL, signed
  bool flight_level_not_validated = false;    ///< I048/090 V
  bool flight_level_garbled = false;          ///< I048/090 G
  std::optional<std::uint32_t> aircraft_address;  ///< I048/220, 24 bits
  std::optional<std::uint16_t> track_number;  ///< I048/161, 12 bits
  std::optional<double> ground_speed_mps;     ///< I048/200 GSP, LSB 2^-14 NM/s
  std::optional<double> heading_deg;          ///< I048/200 HDG, LSB 360/2^16 °

  /// Simulated or test report: forwarded, never used for estimation.
  [[nodiscard]] bool simulated_or_test() const {
    return descriptor && (descriptor->sim || descriptor->tst);
  }
  [[nodiscard]] bool field_monitor() const { return descriptor && descriptor->rab; }
  [[nodiscard]] bool has_position() const { return range_m.has_value(); }
};

// ------------------------------------------------------------------ CAT001

/// I001/020 target report descriptor (both octets of edition 1.4).
struct Cat001Descriptor {
  bool track = false;        ///< TYP: the record follows the track UAP
  bool sim = false;          ///< simulated plot or track
  std::uint8_t ssrpsr = 0;   ///< 0 none, 1 sole PSR, 2 sole SSR, 3 combined
  bool ant2 = false;         ///< ANT: from antenna 2
  bool spi = false;
  bool rab = false;          ///< from a fixed transponder
  bool has_second_octet = false;
  bool tst = false;          ///< test target
  std::uint8_t ds1ds2 = 0;   ///< 1 code 7500, 2 code 7600, 3 code 7700
  bool me = false;
  bool mi = false;
  /// A secondary detection (sole SSR or combined): a range the bias model covers.
  [[nodiscard]] bool secondary() const { return ssrpsr >= 2; }
  friend bool operator==(const Cat001Descriptor&, const Cat001Descriptor&) = default;
};

/// A CAT001 record. Plots (TYP 0) are decoded by the plot UAP; a track record
/// (TYP 1) is stepped over by the track UAP and only its source and
/// descriptor are filled.
struct Cat001Report {
  std::optional<DataSource> source;            ///< I001/010
  std::optional<Cat001Descriptor> descriptor;  ///< I001/020
  std::optional<double> range_m;               ///< I001/040 RHO, LSB 1/128 NM
  std::optional<double> azimuth_deg;           ///< I001/040 THETA, LSB 360/2^16 °
  std::optional<Mode3A> mode_3a;               ///< I001/070 (L: smoothed code)
  std::optional<double> flight_level;          ///< I001/090, LSB 1/4 FL, signed
  bool flight_level_not_validated = false;     ///< I001/090 V
  bool flight_level_garbled = false;           ///< I001/090 G
  /// I001/141 truncated time of day, [0, 512) s, LSB 1/128 s; expanded to a
  /// time of day by ExpandTruncatedTime.
  std::optional<double> truncated_time_s;

  [[nodiscard]] bool is_track() const { return descriptor && descriptor->track; }
  [[nodiscard]] bool simulated_or_test() const { return descriptor && (descriptor->sim || descriptor->tst); }
  [[nodiscard]] bool field_monitor() const { return descriptor && descriptor->rab; }
  [[nodiscard]] bool has_position() const { return range_m.has_value(); }
};

/// Period of I001/141's truncated time (16 bits of 1/128 s).
inline constexpr double kTruncatedTimePeriodS = 512.0;

/// The time of day of a truncated time `truncated_s` in [0, 512): of the
/// times of day whose I001/141 it is (t mod 512 within the day, the day's last
/// period being 384 s), the one nearest `reference_s` (a time of day of the
/// same clock), across midnight either way. Exact while the reference is
/// within ±256 s of the plot (±192 s across midnight).
[[nodiscard]] double ExpandTruncatedTime(double truncated_s, double reference_s);

// ------------------------------------------------------------------ CAT034

/// I034/050 common part (and which sensor parts were present).
struct Cat034Status {
  bool nogo = false, rdpc = false, rdpr = false, ovl_rdp = false, ovl_xmt = false, msc = false,
       tsv = false;
  std::optional<std::uint8_t> psr;   ///< raw PSR octet
  std::optional<std::uint8_t> ssr;   ///< raw SSR octet
  std::optional<std::uint16_t> mds;  ///< raw Mode S octets
};

struct Cat034Message {
  std::optional<DataSource> source;       ///< I034/010
  std::optional<std::uint8_t> message_type;  ///< I034/000: 1 north marker, 2 sector crossing, ...
  std::optional<double> time_of_day_s;    ///< I034/030
  std::optional<double> sector_deg;       ///< I034/020, LSB 360/2^8 °
  std::optional<double> antenna_period_s; ///< I034/041, LSB 1/128 s
  std::optional<Cat034Status> status;     ///< I034/050
  std::optional<double> height_m;         ///< I034/120 HGT (m)
  std::optional<double> lat_deg;          ///< I034/120 LAT, LSB 180/2^23 °
  std::optional<double> lon_deg;          ///< I034/120 LON
};

// ------------------------------------------------------------------ CAT062

struct Cat062Track {
  std::optional<DataSource> source;         ///< I062/010 (the SDPS)
  std::optional<std::uint8_t> service_id;   ///< I062/015
  std::optional<double> time_of_day_s;      ///< I062/070 time of track information
  std::optional<double> lat_deg;            ///< I062/105, LSB 180/2^25 °
  std::optional<double> lon_deg;
  std::optional<double> x_m;                ///< I062/100, LSB 0.5 m
  std::optional<double> y_m;
  std::optional<double> vx_mps;             ///< I062/185, LSB 0.25 m/s, east
  std::optional<double> vy_mps;             ///< north
  std::optional<Mode3A> mode_3a;            ///< I062/060 (smoothed = CH, code changed)
  std::optional<std::uint32_t> aircraft_address;  ///< I062/380 subfield ADR
  std::optional<std::uint16_t> track_number;  ///< I062/040
  std::optional<double> flight_level;       ///< I062/136 measured flight level
};

// ------------------------------------------------------------------ CAT021

/// I021/090 quality indicators (first three octets).
struct Cat021Quality {
  std::uint8_t nucr_nacv = 0;
  std::uint8_t nucp_nic = 0;
  bool has_second_octet = false;
  std::uint8_t nic_baro = 0, sil = 0, nacp = 0;
  bool has_third_octet = false;
  std::uint8_t sil_supplement = 0, sda = 0, gva = 0;
};

/// I021/040 target report descriptor (first two octets; further extents are
/// stepped over).
struct Cat021Descriptor {
  std::uint8_t atp = 0;   ///< address type: 0 ICAO 24-bit, 1 duplicate, 2 surface vehicle, 3 anonymous
  std::uint8_t arc = 0;   ///< altitude reporting capability
  bool rc = false;        ///< range check passed, CPR validation pending
  bool rab = false;       ///< report from a field monitor (fixed transponder)
  bool has_second_octet = false;
  bool dcr = false;       ///< differential correction
  bool gbs = false;       ///< ground bit set
  bool sim = false;       ///< simulated target report
  bool tst = false;       ///< test target
  bool saa = false;       ///< selected altitude not available
  std::uint8_t cl = 0;    ///< confidence level: 0 valid, 1 suspect, 2 no information
  friend bool operator==(const Cat021Descriptor&, const Cat021Descriptor&) = default;
};

/// I021/210 MOPS version.
struct Cat021Mops {
  bool vns = false;       ///< version not supported by the ground station
  std::uint8_t vn = 0;    ///< 0 DO-260 (NUCp), 1 DO-260A, 2 DO-260B, 3 DO-260C
  std::uint8_t ltt = 0;   ///< link technology: 0 other, 1 UAT, 2 1090 ES, 3 VDL 4
  friend bool operator==(const Cat021Mops&, const Cat021Mops&) = default;
};

struct Cat021Report {
  std::optional<DataSource> source;             ///< I021/010
  std::optional<Cat021Descriptor> descriptor;   ///< I021/040
  std::optional<Cat021Mops> mops;               ///< I021/210
  std::optional<double> time_of_applicability_position_s;  ///< I021/071
  std::optional<double> time_of_reception_position_s;      ///< I021/073
  std::optional<double> lat_deg;                ///< I021/131 (LSB 180/2^30 °) or /130 (180/2^23 °)
  std::optional<double> lon_deg;
  bool high_resolution_position = false;        ///< from I021/131
  std::optional<Cat021Quality> quality;         ///< I021/090
  std::optional<double> geometric_height_m;     ///< I021/140, LSB 6.25 ft
  std::optional<std::uint32_t> target_address;  ///< I021/080
  std::optional<double> ground_speed_mps;       ///< I021/160 GS, LSB 2^-14 NM/s
  std::optional<double> track_angle_deg;        ///< I021/160 TA, LSB 360/2^16 °
  bool ground_speed_range_exceeded = false;     ///< I021/160 RE
  std::optional<double> barometric_vertical_rate_mps;  ///< I021/155, LSB 6.25 ft/min
  std::optional<Mode3A> mode_3a;                ///< I021/070
  std::optional<double> flight_level;           ///< I021/145, LSB 1/4 FL
  /// Simulated or test report (I021/040 SIM/TST): not a reference.
  [[nodiscard]] bool simulated_or_test() const {
    return descriptor && (descriptor->sim || descriptor->tst);
  }
  /// Time of the position: applicability (I021/071), else reception (I021/073).
  [[nodiscard]] std::optional<double> position_time_s() const {
    return time_of_applicability_position_s ? time_of_applicability_position_s
                                            : time_of_reception_position_s;
  }
};

// ------------------------------------------------------------------ CAT063

/// I063/060 first two octets.
struct Cat063Config {
  std::uint8_t con = 0;  ///< 0 operational, 1 degraded, 2 initialisation, 3 not connected
  bool psr = false, ssr = false, mds = false, ads = false, mlt = false;  ///< 1 = not go
  bool has_second_octet = false;
  bool ops = false, odp = false, oxt = false, msc = false, tsv = false, npw = false;
  friend bool operator==(const Cat063Config&, const Cat063Config&) = default;
};

/// Sensor status of one radar as an SDPS (here: ssrbias) reports it.
///
/// CAT063's conventions are docs/design.md's measurement model:
///   I063/080 SRG = K   and SRB = ΔR:  ρ_corrected = (ρ_measured − SRB)/(1 + SRG),
///     i.e. R_m = (1 + K)·R + ΔR;
///   I063/081     = Δθ:                 θ_corrected = θ_measured − bias, i.e. θ_m = θ + Δθ;
///   I063/070     = Δt:                 plot time stamping bias, t_m = t + Δt.
struct Cat063Status {
  std::optional<DataSource> source;          ///< I063/010 (the reporting system)
  std::optional<std::uint8_t> service_id;    ///< I063/015
  std::optional<double> time_of_day_s;       ///< I063/030
  std::optional<DataSource> sensor;          ///< I063/050 (the radar)
  std::optional<Cat063Config> config;        ///< I063/060
  std::optional<double> time_bias_s;         ///< I063/070, LSB 1 ms, signed
  std::optional<double> range_gain;          ///< I063/080 SRG, LSB 1e-5, signed
  std::optional<double> range_bias_m;        ///< I063/080 SRB, LSB 1/128 NM, signed
  std::optional<double> azimuth_bias_deg;    ///< I063/081, LSB 360/2^16 °, signed
};

// ------------------------------------------------------------------ records

/// One decoded record. Only the member of `category` is filled.
struct Record {
  Category category = Category::kCat048;
  std::uint64_t offset = 0;            ///< byte offset of the record in the input
  std::span<const std::uint8_t> bytes; ///< the record (FSPEC and items); valid until the next record
  /// Time of the frame that carried it (pcap capture time, "final" recording
  /// time), seconds; NaN when the framing has none (raw data blocks).
  double frame_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The record's time of day unwrapped to one continuous clock (set by the
  /// Reader; NaN when the record carries no time or before unwrapping).
  double time_s = std::numeric_limits<double>::quiet_NaN();
  /// A whole data block handed over for pass-through (BlockDecoder::SetPassBlocks):
  /// `bytes` is the block (CAT, LEN, records), `category` its CAT (any value,
  /// decoded here or not), no member below is filled. Its records, when the
  /// category is decoded here, follow as records of their own.
  bool whole_block = false;
  Cat048Report cat048;
  Cat001Report cat001;
  Cat034Message cat034;
  Cat062Track cat062;
  Cat021Report cat021;
  Cat063Status cat063;

  /// The record's own time of day (I048/140, I034/030, I062/070, I021/071
  /// else /073, I063/030), when it has one.
  [[nodiscard]] std::optional<double> time_of_day_s() const;
};

/// Why bytes were skipped. Each reason has a counter.
enum class Error : int {
  kBlockTooShort = 0,   ///< fewer than 3 bytes where a data block should start
  kBlockLengthTooSmall, ///< LEN < 3 (or a block that holds no record)
  kBlockLengthPastEnd,  ///< LEN runs past the end of its frame
  kUnknownCategory,     ///< no UAP here: the block is stepped over by LEN
  kFspecTruncated,      ///< the FX chain runs past the block
  kFspecTooLong,        ///< FX set beyond the last FRN of the UAP
  kUndefinedItem,       ///< FSPEC (or compound) bit of a spare/undefined item
  kItemTruncated,       ///< an item runs past the block
  kBadExplicitLength,   ///< SP/RE length octet of 0
  kFrameTruncated,      ///< pcap / pcapng / final record cut short
  kFrameCorrupt,        ///< impossible frame header (length, trailer, link type)
  kCount
};
/// snake_case counter name.
const char* ToString(Error e);

/// One skipped piece of input, located.
struct Issue {
  Error error = Error::kCount;
  std::uint64_t offset = 0;   ///< byte offset in the input where it was detected
  int category = -1;          ///< data category when known
  std::string message;        ///< complete line: "rec.pcap: byte 1234: CAT048 record: I048/040 truncated ..."
};
using IssueCallback = std::function<void(const Issue&)>;

struct DecodeStats {
  std::uint64_t blocks = 0;   ///< data blocks seen (any category)
  std::uint64_t records = 0;  ///< records decoded (all categories here)
  std::array<std::uint64_t, 256> records_by_category{};
  std::array<std::uint64_t, 256> blocks_skipped_by_category{};  ///< kUnknownCategory, per CAT (passed through with SetPassBlocks)
  std::array<std::uint64_t, static_cast<int>(Error::kCount)> errors{};
  /// Raw framing: bytes before the first run of data blocks, skipped from
  /// byte 0 (also counted as one kFrameCorrupt); 0 when the file starts with one.
  std::uint64_t bytes_skipped_at_start = 0;
  [[nodiscard]] std::uint64_t count(Error e) const { return errors[static_cast<int>(e)]; }
  [[nodiscard]] std::uint64_t total_errors() const;
};

/// Decodes the data blocks of one frame (a datagram, a "final" record's
/// payload, or a whole file of concatenated blocks). Allocation-free after
/// construction except for issue messages.
class BlockDecoder {
 public:
  /// `name` prefixes issue messages (normally the file name).
  explicit BlockDecoder(std::string name = "asterix");

  void SetIssueCallback(IssueCallback callback) { on_issue_ = std::move(callback); }
  /// Hand every well-formed data block of a category other than CAT048 (the
  /// one category whose records are corrected) over first as a whole block
  /// (Record::whole_block), for the in-line output's pass-through.
  void SetPassBlocks(bool on) { pass_blocks_ = on; }

  /// Starts on a frame; `offset` is the input offset of bytes[0]. The bytes
  /// must stay valid while records are read from them.
  void Reset(std::span<const std::uint8_t> bytes, std::uint64_t offset,
             double frame_time_s = std::numeric_limits<double>::quiet_NaN());

  /// Next decoded record of the frame; false when the frame is exhausted.
  /// Skipped bytes are counted in stats() and reported.
  [[nodiscard]] bool Next(Record* out);

  [[nodiscard]] const DecodeStats& stats() const { return stats_; }
  [[nodiscard]] DecodeStats* mutable_stats() { return &stats_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Input offset where the decoder gave up the rest of the frame (a block
  /// header it cannot step over: LEN < 3, LEN past the end, < 3 bytes left);
  /// kNotStopped when it read the frame to its end.
  static constexpr std::uint64_t kNotStopped = ~std::uint64_t{0};
  [[nodiscard]] std::uint64_t stopped_at() const {
    return stopped_at_ == kNotStopped ? kNotStopped : frame_offset_ + stopped_at_;
  }

  /// Counts `e` and reports it at `offset` (also used by the framing layer).
  void Report(Error e, std::uint64_t offset, int category, const std::string& what);

 private:
  bool StartBlock();

  std::string name_;
  IssueCallback on_issue_;
  DecodeStats stats_;
  std::span<const std::uint8_t> frame_;
  std::uint64_t frame_offset_ = 0;
  double frame_time_s_ = 0.0;
  std::size_t pos_ = 0;        // next block start within frame_
  std::size_t block_end_ = 0;  // end of the current block (0: none)
  std::size_t rec_pos_ = 0;    // next record within the current block
  int category_ = -1;
  bool pass_blocks_ = false;
  std::uint64_t stopped_at_ = kNotStopped;  // within frame_
  std::size_t pass_begin_ = 0, pass_end_ = 0;  // a whole block to hand over first (pass_end_ 0: none)
  std::array<bool, 256> unknown_reported_{};
};

/// Decodes one record of `category` from `bytes` (FSPEC first). On success
/// returns true, fills *out and sets *used to the record's length. On failure
/// returns false with *error and *what (for the message) set; `what` names
/// the item ("I048/040 needs 4 bytes, 2 left").
[[nodiscard]] bool DecodeRecord(Category category, std::span<const std::uint8_t> bytes, Record* out,
                                std::size_t* used, Error* error, std::string* what);

/// True for the categories above.
[[nodiscard]] bool KnownCategory(int cat);

}  // namespace ssrbias::io::asterix
