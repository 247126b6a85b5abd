// A decoded ASTERIX recording as the pipeline's inputs: the same PlotRecord
// and TrackRecord the CSV readers produce (csv_reader.hpp), so that
// `ssrbias-replay --asterix FILE` is the CSV replay with another source.
//
//  - CAT048 target reports → plots. The radar is the configured radar whose
//    `sac`/`sic` match I048/010; an unconfigured SAC/SIC is counted per source
//    and reported once. Time = I048/140 unwrapped (Reader), range/azimuth =
//    I048/040. Identity (docs/design.md precedence; CAT048 carries no system track):
//    the Mode S address I048/220, else a validated, ungarbled Mode 3/A
//    (I048/070 V = G = 0), else none. Flight level I048/090 only when
//    validated and ungarbled. Records without position (no I048/040), without
//    time or source, and primary-only reports (TYP 0/1: the SSR bias model does
//    not cover them) are counted, not plots. Simulated or test reports
//    (I048/020 SIM/TST) are plots flagged `use_for_estimation = false`
//    (forwarded, never estimated); field-monitor reports (RAB) are flagged.
//  - CAT062 system tracks → tracks: time I062/070, velocity I062/185 (east,
//    north); identity the I062/040 track number (else the I062/380 address,
//    else a valid I062/060 Mode 3/A), as every path interns a track, with the
//    address and code in the TrackState: a track serves the radar plots of
//    its aircraft through the address they share (core/track_links.hpp).
//  - CAT021 ADS-B reports → AdsbRecord (docs/design.md `--adsb`; Cat021ToAdsb below):
//    the target address I021/080 (I021/040 ATP must be 0, a 24-bit ICAO
//    address), the position I021/131 else /130 (WGS-84, placed on the system
//    plane by the caller's geodetic→plane function), the time of
//    applicability for position I021/071, else the time of message reception
//    for position I021/073 (both unwrapped with the plots' clock), the
//    quality I021/090 read per the MOPS version I021/210 (Cat021Nacp,
//    Cat021Nic), the geometric height I021/140 and the ground vector
//    I021/160. SIM/TST reports (I021/040) are skipped, counted.
// The text of each plot column holds the decoded value (the corrected CSV
// writes it), valid until the next call.
#pragma once

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/asterix_reader.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <string>
#include <vector>

namespace ssrbias::io {

/// Why a decoded record gave no plot or track. Each reason has a counter.
enum class AsterixSkip : int {
  kNoPosition = 0,      ///< CAT048 without I048/040
  kNoTime,              ///< CAT048 without I048/140, CAT062 without I062/070
  kNoSource,            ///< CAT048 without I048/010
  kUnconfiguredSource,  ///< SAC/SIC of no configured radar
  kPrimaryOnly,         ///< I048/020 TYP 0 or 1
  kNoVelocity,          ///< CAT062 without I062/185
  kNoTrackIdentity,     ///< CAT062 with no address, valid Mode 3/A or track number
  kAdsbNoPosition,      ///< CAT021 without I021/130 or /131
  kAdsbNoAddress,       ///< CAT021 without I021/080, or not a 24-bit ICAO address (I021/040 ATP)
  kAdsbSimulated,       ///< CAT021 SIM or TST report
  kAdsbNotPlaced,       ///< CAT021 position out of range, or no geodetic→plane function (flat without origin)
  kCount
};
const char* ToString(AsterixSkip s);

struct AsterixFeedStats {
  std::array<std::uint64_t, static_cast<int>(AsterixSkip::kCount)> skipped{};
  std::uint64_t plots = 0;
  std::uint64_t tracks = 0;
  std::uint64_t adsb = 0;               ///< ADS-B reports handed over (CAT021 records made into AdsbRecord)
  std::uint64_t cat021 = 0;             ///< CAT021 records seen (handed over or skipped)
  std::uint64_t service_messages = 0;   ///< CAT034
  std::uint64_t sensor_status = 0;      ///< CAT063 (not an input of the estimator)
  std::uint64_t without_address = 0;    ///< plots without I048/220
  std::uint64_t mode_3a_not_used = 0;   ///< garbled or not validated: not an identity
  std::uint64_t flight_level_not_used = 0;  ///< garbled or not validated
  std::uint64_t simulated_or_test = 0;  ///< plots kept out of estimation
  std::uint64_t field_monitor = 0;      ///< plots from fixed transponders (RAB)
  /// Records per unconfigured source, key SAC·256 + SIC.
  std::map<int, std::uint64_t> unconfigured_sources;
  [[nodiscard]] std::uint64_t count(AsterixSkip s) const { return skipped[static_cast<int>(s)]; }
};

struct AsterixPlot {
  PlotRecord record;               ///< as PlotCsvReader gives it (line = 0)
  std::uint64_t offset = 0;        ///< byte offset of the record in the recording
  bool use_for_estimation = true;  ///< false: SIM/TST report, forward only
  bool field_monitor = false;      ///< I048/020 RAB
};

struct AsterixTrack {
  TrackRecord record;
  std::uint64_t offset = 0;
};

/// NACp of a CAT021 report (-1: none stated). MOPS version 1 or 2 (I021/210
/// VN ≥ 1), or no I021/210 but the second octet of I021/090 present: NACp is
/// that octet's. Version 0 (DO-260), whose I021/090 primary subfield is NUCp:
/// the NACp of equal-or-wider 95 % horizontal accuracy bound than the NUCp's
/// (DO-260 NUCp table: 9 → 3 m → NACp 11; 8 → 10 m → 10; 7 → 0.05 NM → 8;
/// 6 → 0.1 NM → 7; 5 → 0.25 NM → 6; 4 → 0.5 NM → 5; 3 → 1 NM → 4;
/// 2 → 5 NM → 1; 1 → 10 NM → 1; 0 → none). No I021/210 and only the primary
/// subfield: ambiguous (NUCp or NIC), -1.
[[nodiscard]] int Cat021Nacp(const asterix::Cat021Report& r);
/// NIC (-1: none): the I021/090 primary subfield for version ≥ 1 (or no
/// I021/210 with the second octet present); version 0: the NIC whose
/// containment radius bounds the NUCp's HPL (9 → 11, 8 → 10, 7 → 8, 6 → 7,
/// 5 → 6, 4 → 5, 3 → 4, 2 → 1, 1 → 1, 0 → none). The position integrity
/// category (PIC, fourth octet of I021/090) is not read.
[[nodiscard]] int Cat021Nic(const asterix::Cat021Report& r);

/// Time of day of a CAT021 record → its position's time, the address, the
/// quality and the extras into *out (time from record.time_s, the unwrapped
/// clock). `to_plane` places lat/lon on the system plane; empty: report.p is
/// left NaN (a geodetic-only consumer, the DDS bridge). false with *why set
/// when the record is no usable report.
[[nodiscard]] bool Cat021ToAdsb(const asterix::Record& record, const GeodeticToPlane& to_plane, AdsbRecord* out,
                                AsterixSkip* why);

class AsterixFeed {
 public:
  /// kForward: a CAT048 record that is no plot (an AsterixSkip reason), handed
  /// over only with SetForwardUnusable(true) so that the in-line output can
  /// still carry it as measured (docs/design.md "in-line guarantee").
  /// kPassBlock: a whole data block (Record::whole_block, from a reader or
  /// decoder in pass-block mode) for the in-line output to pass through.
  enum class Kind { kPlot, kTrack, kAdsb, kForward, kPassBlock, kEnd };

  /// `reader` and `aircraft` must outlive the feed.
  AsterixFeed(asterix::Reader* reader, const NetworkOptions& network, AircraftRegistry* aircraft);
  /// A feed without a reader, for records decoded elsewhere (a live UDP
  /// stream): hand each record to Take(). `name` prefixes issue messages.
  AsterixFeed(std::string name, const NetworkOptions& network, AircraftRegistry* aircraft);

  /// Skips (unconfigured sources, once each) are reported here as LineIssue
  /// with line 0 and the byte offset in the message.
  void SetIssueCallback(IssueCallback callback) { on_issue_ = std::move(callback); }
  /// Hand CAT048 records that give no plot over as Kind::kForward (counted as
  /// skipped all the same) instead of dropping them.
  void SetForwardUnusable(bool on) { forward_unusable_ = on; }
  /// false: leave the numeric text columns (time, range, azimuth, flight
  /// level) empty — formatting them costs ~0.2 µs a plot, and only the
  /// corrected CSV and the DDS replay read them. Identity columns are always set.
  void SetNumberText(bool on) { number_text_ = on; }

  /// CAT021 positions → system plane. Without one (and without
  /// SetAdsbGeodeticOnly), CAT021 reports are skipped as kAdsbNotPlaced and
  /// reported once: `why_not` says why there is no plane (e.g. flat mode
  /// without system.origin).
  void SetGeodeticToPlane(GeodeticToPlane to_plane) { to_plane_ = std::move(to_plane); }
  void SetAdsbUnplacedReason(std::string why_not) { adsb_not_placed_reason_ = std::move(why_not); }
  /// Hand CAT021 reports over with their geodetic position only (report.p NaN).
  void SetAdsbGeodeticOnly(bool on) { adsb_geodetic_only_ = on; }

  /// Next plot, track or ADS-B report; kEnd at the end of the recording.
  [[nodiscard]] Kind Next();
  /// One record decoded elsewhere (time already unwrapped: Record::time_s):
  /// what it gives, kEnd when nothing (counted as Next() counts it).
  [[nodiscard]] Kind Take(const asterix::Record& record);
  [[nodiscard]] const AsterixPlot& plot() const { return plot_; }
  [[nodiscard]] const AsterixTrack& track() const { return track_; }
  /// The ADS-B report of the last kAdsb (line = 0; offset in adsb_offset()).
  [[nodiscard]] const AdsbRecord& adsb() const { return adsb_; }
  /// The decoded record of the last item (the CAT021 report for kAdsb, the
  /// CAT048 record for kForward), time unwrapped.
  [[nodiscard]] const asterix::Record& record() const { return record_; }
  /// Why the last kForward record is no plot.
  [[nodiscard]] AsterixSkip forward_reason() const { return forward_reason_; }

  [[nodiscard]] const AsterixFeedStats& stats() const { return stats_; }

 private:
  /// kPlot, kForward, or kEnd meaning "nothing to hand over".
  Kind MakePlot();
  bool MakeTrack();
  bool MakeAdsb();
  AircraftIndex Identity(int kind, std::uint32_t value);
  Kind Skip(AsterixSkip reason);
  Kind Classify();

  asterix::Reader* reader_;
  std::string name_;
  AircraftRegistry* aircraft_;
  std::vector<std::string> radar_ids_;
  std::vector<RadarIndex> radar_of_source_;  // SAC·256 + SIC → radar, -1
  // Value → interned aircraft, per kind (track, mode_s, mode_3a): looked up for
  // every plot, so hashed (a std::map here was 10 % of a whole --asterix replay).
  std::array<std::unordered_map<std::uint32_t, AircraftIndex>, 3> identities_;
  asterix::Record record_;
  AsterixPlot plot_;
  AsterixTrack track_;
  AdsbRecord adsb_;
  GeodeticToPlane to_plane_;
  std::string adsb_not_placed_reason_;
  bool adsb_geodetic_only_ = false;
  bool adsb_not_placed_reported_ = false;
  std::array<char, 128> text_{};
  AsterixFeedStats stats_;
  IssueCallback on_issue_;
  bool forward_unusable_ = false;
  bool number_text_ = true;
  AsterixSkip forward_reason_ = AsterixSkip::kCount;
};

}  // namespace ssrbias::io
