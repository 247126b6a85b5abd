// ssrbias core value types.
//
// Reference ("the paper"): A. Soto Jaramillo, J. A. Besada Portas, J. R. Casar
// Corredera, J. I. Portillo García, "On-line Bias Estimation of Secondary Radar
// Networks for ATC". Conventions are those of docs/design.md:
//   R_m = (1 + K)·R + ΔR + b_aircraft + n_R,   θ_m = θ + Δθ + n_θ    (eqs 1–2)
//   azimuth clockwise from north; system plane x east, y north;
//   x = D·sin(az), y = D·cos(az).
// Interfaces use metres, seconds, degrees; everything in core is radians.
//
// The core owns its time type: a plain data-time in seconds (time of day or
// epoch, one clock per stream). Adapters convert at the edge.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace ssrbias {

/// Data time in seconds on the stream's own clock (never wall-clock).
using TimeS = double;

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Index of a radar in the configured network (0..N-1).
using RadarIndex = std::int32_t;
/// Dense index of an aircraft identity, interned by AircraftRegistry.
using AircraftIndex = std::int32_t;
constexpr AircraftIndex kNoAircraft = -1;

/// Order of the three radar bias terms in every Vec3 / 3-block of a state.
/// (docs/design.md names them range_bias_m, range_gain, azimuth_bias_deg.)
enum BiasTerm : int { kRangeBias = 0, kRangeGain = 1, kAzimuthBias = 2 };

/// The three systematic errors of one radar, internal units (m, –, rad).
struct RadarBias {
  double range_bias_m = 0.0;   ///< ΔR
  double range_gain = 0.0;     ///< K
  double azimuth_bias_rad = 0.0;  ///< Δθ

  [[nodiscard]] Vec3 vec() const { return {range_bias_m, range_gain, azimuth_bias_rad}; }
  static RadarBias FromVec(const Vec3& v) { return {v[0], v[1], v[2]}; }
};

/// A radar site in the system plane (flat projection, paper eqs 9–11).
struct RadarSite {
  std::string id;
  int sac = -1;  ///< ASTERIX data source, -1 when not configured
  int sic = -1;
  double x_m = 0.0;  ///< east, system plane
  double y_m = 0.0;  ///< north, system plane
  // WGS-84 position (used when the projection is wgs84; NaN otherwise).
  double lat_deg = kNaN;
  double lon_deg = kNaN;
  double alt_m = kNaN;
  double sigma_range_m = 30.0;
  double sigma_azimuth_rad = 0.05 * kDegToRad;
  double max_range_m = 474000.0;  ///< 256 NM
  double scan_period_s = 4.0;
};

/// Which of the plot's identity columns gave Plot::aircraft (docs/design.md
/// precedence track_id > mode_s > mode_3a): the identity check
/// (identity_check.hpp) knows what a plot's identity claims.
enum class IdentityKind : std::uint8_t { kNone = 0, kTrack, kModeS, kMode3A };
/// Plot::mode_3a when the plot carries no (usable) Mode 3/A code.
constexpr std::uint16_t kNoMode3A = 0xFFFF;

/// One SSR plot as it enters the core. Units: metres, radians, seconds.
struct Plot {
  TimeS time_s = 0.0;
  RadarIndex radar = -1;
  double range_m = 0.0;        ///< measured range R_m
  double azimuth_rad = 0.0;    ///< measured azimuth θ_m, clockwise from north
  AircraftIndex aircraft = kNoAircraft;  ///< identity (track_id > mode_s > mode_3a)
  double flight_level = kNaN;  ///< Mode C, flight levels (NaN when absent)
  std::uint64_t seq = 0;       ///< position in the input stream (for output order)
  std::uint32_t mode_s = 0;    ///< 24-bit Mode S address (0: none); matches ADS-B reports
  std::uint16_t mode_3a = kNoMode3A;  ///< Mode 3/A code, 12 bits (kNoMode3A: none)
  IdentityKind identity_kind = IdentityKind::kNone;  ///< the column `aircraft` came from (kNone: not said)
};

/// Tracker state of one aircraft: velocity in the system plane. `aircraft`
/// is the track's own identity (its track number first, AircraftIdentity);
/// the address and code are what the tracker associates with the track now:
/// they link it to plots that carry only those (track_links.hpp).
struct TrackState {
  TimeS time_s = 0.0;
  AircraftIndex aircraft = kNoAircraft;
  double vx_mps = 0.0;  ///< east
  double vy_mps = 0.0;  ///< north
  std::uint32_t mode_s = 0;           ///< 24-bit Mode S address (0: none)
  std::uint16_t mode_3a = kNoMode3A;  ///< Mode 3/A code (kNoMode3A: none)
};

/// Where the height used to place a plot came from (wgs84: slant range needs
/// it; flat ignores it). docs/design.md "plots without Mode C: a documented fallback,
/// flagged in the corrected plot".
enum class HeightSource : std::uint8_t {
  kModeC = 0,      ///< the plot's own Mode C
  kLastModeC = 1,  ///< no Mode C: the aircraft's last Mode C (≤ 60 s old)
  kDefault = 2,    ///< none: the projection's configured default height
};
const char* ToString(HeightSource s);

/// What happened to a plot on its way to the tracker (docs/design.md "in-line
/// guarantee": every parsed plot leaves exactly once, with this status).
enum class PlotStatus : std::uint8_t {
  kCorrected = 0,     ///< corrected, and used for estimation when it has an identity
  kModeCImplausible,  ///< corrected with the fallback height: its Mode C is impossible (FL range, slant range)
  // Corrected with the current corrections, kept out of estimation:
  kClockOutlier,   ///< time far from the network's current time (bad clock, garbled record)
  kTimeBackwards,  ///< earlier than its radar's previous plot by more than the late tolerance
  kDuplicate,      ///< the same radar, time and position as a recent plot (A/B duplicate)
  kShed,           ///< estimation shed under overload (set by the service, never by the core)
  // Forwarded as measured (no correction can be computed or trusted):
  kNotFinite,
  kUnknownRadar,
  kNegativeRange,
  kAzimuthOutOfRange,
  kBeyondMaxRange,
  // Corrected with the current corrections, kept out of estimation (after the
  // others so that the wire numbers of the older statuses stay):
  kIdentityConflict,  ///< its identity contradicts its aircraft's (identity_check.hpp)
  kCount
};
const char* ToString(PlotStatus s);
/// The plot's position was corrected (false: forwarded as measured).
[[nodiscard]] constexpr bool IsCorrected(PlotStatus s) {
  return s < PlotStatus::kNotFinite || s == PlotStatus::kIdentityConflict;
}

/// A plot after radar and transponder correction.
struct CorrectedPlot {
  Plot plot;                          ///< the input plot, unchanged
  double range_corrected_m = 0.0;     ///< R = (R_m − ΔR)/(1+K) − b
  double azimuth_corrected_rad = 0.0; ///< θ = θ_m − Δθ
  double transponder_bias_m = 0.0;    ///< b applied (0 when unknown)
  double x_m = 0.0;                   ///< corrected position, system plane
  double y_m = 0.0;
  /// The corrected detection time t = t_m − Δt (docs/design.md "Time-stamp bias"),
  /// Δt the radar's published time bias (estimation.time_bias); = plot.time_s
  /// when time_bias is off, the radar has no Δt yet, or the plot is
  /// forwarded as measured. NaN until set (the correction path always sets
  /// it; an output given NaN uses the measured time).
  double time_corrected_s = kNaN;
  HeightSource height_source = HeightSource::kDefault;
  PlotStatus status = PlotStatus::kCorrected;
};

/// Why a plot was kept out of estimation. Every reason has a counter; the
/// plot itself is still forwarded (PlotStatus says how).
enum class Reject : int {
  kNone = 0,
  kNotFinite,        ///< NaN/inf in a field
  kUnknownRadar,
  kNegativeRange,
  kAzimuthOutOfRange,  ///< outside [0, 360)
  kTimeBackwards,      ///< earlier than its radar's last plot by more than the late tolerance
  kBeyondMaxRange,
  kClockOutlier,       ///< far from the network's current time (see NetworkClock)
  kDuplicate,          ///< same radar, time and position as a recent plot
  kCount
};
const char* ToString(Reject r);

/// State of a radar's estimate after a block.
enum class EstimateStatus : int {
  kNoEstimate = 0,   ///< nothing observed yet: corrections are zero
  kValid,            ///< updated by this block
  kUnobservable,     ///< this block's information was too weak: estimate kept
  kStale,            ///< no pairs for several blocks (outage): kept, σ growing
};
const char* ToString(EstimateStatus s);

/// The published estimate of one radar (per block).
struct RadarEstimate {
  RadarBias bias;
  Mat3 covariance = Mat3::Zero();  ///< internal units (m, –, rad)
  EstimateStatus status = EstimateStatus::kNoEstimate;
  int pairs_in_block = 0;          ///< measurement pairs this radar had in the block
  int blocks_without_data = 0;
  /// Time-stamp bias Δt (estimation.time_bias; docs/design.md: t_m = t + Δt), s.
  /// time_bias_var is its marginal variance; without an absolute time
  /// reference only Δt − (network mean) is observable: its variance is
  /// relative_time_bias_var, and the network mean's (the prior's) is
  /// common_time_bias_var.
  bool has_time_bias = false;
  double time_bias_s = 0.0;
  double time_bias_var = 0.0;
  double relative_time_bias_var = 0.0;
  double common_time_bias_var = 0.0;
  [[nodiscard]] bool observable() const {
    return status != EstimateStatus::kNoEstimate;
  }
};

/// Transponder (aircraft) range-bias estimate.
struct TransponderEstimate {
  double bias_m = 0.0;
  double sigma_m = 0.0;
  std::int64_t plots = 0;  ///< plots of this aircraft seen
  std::int64_t updates = 0;  ///< pair measurements that updated it
};

}  // namespace ssrbias
