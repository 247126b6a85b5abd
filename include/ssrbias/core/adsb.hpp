// ADS-B as an absolute reference for the radar biases: the judge
// of each radar beside the joint filter (adsb_stage.hpp puts ADS-B inside it).
//
// An ADS-B report is an aircraft's own GNSS position with a stated quality
// (NACp: the 95 % horizontal accuracy bound, DO-260B §2.2.3.2.7.2.7). Matched
// to a radar plot by the Mode S address and interpolated to the plot's time,
// it gives the plot's true range R_a and azimuth θ_a (the projection's
// Measure, at the plot's own Mode C height), and the measurement model of
// docs/design.md is linear in the radar's biases and the aircraft's delay b:
//
//   R_m − R_a = ΔR + K·R_a + b + n_R + ε_R        var σ_R² + σ_a²
//   θ_m − θ_a = Δθ + n_θ + ε_θ                    var σ_θ² + σ_a²/R_a²
//
// (ε the ADS-B error projected, σ_a its per-axis σ from NACp.) The delay b
// is shared by every radar that sees the aircraft and is eliminated as a
// nuisance with the transponder prior N(0, σ_b²) (docs/design.md "What the paper
// leaves open"): for each aircraft, the radars' range normal equations are
// coupled through b and its Schur complement is subtracted exactly. What ADS-B
// cannot fix: the fleet-mean delay is confounded with ΔR (only the prior
// separates them; σ_ΔR says so) — fixed transponders of known delay remove it.
//
// AdsbReference accumulates these equations over a whole run and solves them
// per radar (range: ΔR, K jointly across radars; azimuth: Δθ per radar). It
// is an independent estimate, computed beside the radar-pair filter, not
// inside it: a radar seen by no other radar gets an estimate, and the pair
// estimate can be checked against it (z = difference over the combined σ).
//
// Bad avionics (a wrong position source, spoofing, a quality it does not
// have): an aircraft whose residuals after the fit are inconsistent with its
// stated quality (χ² per degree of freedom beyond a threshold), or whose
// delay comes out beyond any transponder's (|b̂| > 5 σ_b), is excluded and the
// fit repeated, so that it cannot pull any radar.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

/// One ADS-B position report, system plane.
struct AdsbReport {
  TimeS time_s = 0.0;          ///< time of applicability, the plots' clock
  std::uint32_t address = 0;   ///< 24-bit Mode S address
  Vec2 p = Vec2::Zero();       ///< position, system plane (m)
  int nacp = -1;               ///< 0..11, -1 = not given
  int nic = -1;                ///< 0..11, -1 = not given
};

/// Per-axis σ (m) of a position of the given NACp: EPU/2.448 (the 95 % radius
/// of a circular Gaussian is 2.448 σ). NaN for NACp 0, unknown, or out of
/// range (no stated accuracy: not a reference).
double NacpSigmaM(int nacp);

/// How much a report's variance is inflated when the aircraft's ADS-B error
/// is a first-order Gauss–Markov process of correlation time tau_s (s) and
/// the aircraft's previous report that the filter used is dt_s (s) earlier:
/// (1+ρ)/(1−ρ), ρ = exp(−dt/τ). Whitening the sequence (e_k − ρ e_{k−1} is
/// white, variance σ²(1−ρ²)) leaves each report (1−ρ)/(1+ρ) of the
/// information a white one has on anything constant over the interval — a
/// radar's biases, the aircraft's delay — and the first report (dt infinite)
/// all of it: the information of the exact (generalised) least squares. The
/// report's own position (its plot group's, one report per group) is
/// informed by its marginal σ², which is what its gate uses. τ = 0: 1 (white).
double AdsbCorrelationInflation(double dt_s, double tau_s);


/// Recent ADS-B reports per address, for interpolation to a plot's time.
class AdsbTracks {
 public:
  explicit AdsbTracks(const AdsbOptions& options) : options_(options) {}

  /// kOff: the ADS-B stage is off (AdsbOptions::enabled false).
  enum class Add { kAccepted, kPoorQuality, kNoQuality, kOutOfOrder, kNotFinite, kOff };
  /// Reports must come in time order per address (a late one is refused).
  Add Push(const AdsbReport& r);
  /// Position at t and its per-axis variance: linear between the two reports
  /// bracketing t, if at most max_gap_s apart. False when there are none.
  bool At(std::uint32_t address, TimeS t, Vec2* p, double* var) const;
  /// The aircraft's velocity at t from its own reports: the weighted
  /// least-squares slope of the kept reports within kVelocitySpanS of t
  /// (GNSS positions and time: independent of any radar's plots and time
  /// stamps). False with fewer than two reports there.
  bool Velocity(std::uint32_t address, TimeS t, Vec2* v) const;
  static constexpr double kVelocitySpanS = 5.0;
  /// Time of the address's newest report (-inf when none).
  [[nodiscard]] TimeS Newest(std::uint32_t address) const;
  /// Checkpoint (state_stream.hpp): the kept reports, by address.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  static constexpr int kKeep = 16;  ///< reports kept per address (a ring)
  struct Ring {
    AdsbReport r[kKeep];
    double var[kKeep];
    int n = 0, head = 0;  ///< head: next slot
  };
  AdsbOptions options_;
  std::unordered_map<std::uint32_t, Ring> rings_;
};

/// Per-radar result of the ADS-B reference.
struct AdsbRadarEstimate {
  bool observable = false;      ///< enough independent information (range and azimuth)
  RadarBias bias;               ///< ΔR, K, Δθ
  Mat3 covariance = Mat3::Zero();
  std::int64_t plots = 0;       ///< matched plots used
  std::int64_t aircraft = 0;    ///< distinct aircraft among them
};

struct AdsbStats {
  std::int64_t plots_matched = 0;      ///< plots with an ADS-B position at their time
  std::int64_t plots_unmatched = 0;    ///< with an address, but no report bracketing their time
  std::int64_t aircraft_excluded = 0;  ///< bad avionics
  std::int64_t plots_excluded = 0;     ///< plots of excluded aircraft
};

class AdsbReference {
 public:
  /// sigma_range_m/azimuth_rad: each radar's measurement noise (config).
  AdsbReference(const PlaneProjection& projection, std::vector<double> sigma_range_m,
                std::vector<double> sigma_azimuth_rad, const AdsbOptions& options);

  /// A radar plot with its Mode S address (0: none, ignored) and the height
  /// the pipeline places it at (FL × 30.48 m, NaN when none).
  void OnPlot(const Plot& plot, std::uint32_t address, double height_m, const AdsbTracks& tracks);

  /// Solve with everything so far (bad-avionics exclusion included).
  void Solve();
  [[nodiscard]] const std::vector<AdsbRadarEstimate>& estimates() const { return estimates_; }
  [[nodiscard]] const AdsbStats& stats() const { return stats_; }
  /// Addresses excluded as bad avionics by the last Solve, ascending.
  [[nodiscard]] std::vector<std::uint32_t> excluded() const;
  /// What the last Solve said of an address's avionics: not judged yet
  /// (fewer than bad_min_plots matched plots at that Solve, or none since),
  /// good, or excluded.
  enum class Verdict { kNotJudged, kGood, kExcluded };
  [[nodiscard]] Verdict Judge(std::uint32_t address) const;
  /// Checkpoint: the sums, verdicts and last solve.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  /// Sufficient statistics of one (aircraft, radar): range Σw·[1 R R² y Ry y²],
  /// azimuth Σw·[1 y y²].
  struct Sums {
    double w = 0, wr = 0, wrr = 0, wy = 0, wry = 0, wyy = 0;
    double aw = 0, awy = 0, awyy = 0;
    std::int64_t n = 0;
  };
  struct Aircraft {
    std::unordered_map<RadarIndex, Sums> by_radar;
    bool excluded = false;
    bool judged = false;  ///< had bad_min_plots plots at the last Solve
    TimeS last = -1e300;  ///< latest plot matched (judge_window_s)
  };
  void SolveOnce();

  const PlaneProjection& projection_;
  std::vector<double> sigma_range_m_, sigma_azimuth_rad_;
  AdsbOptions options_;
  std::unordered_map<std::uint32_t, Aircraft> aircraft_;
  std::vector<AdsbRadarEstimate> estimates_;
  AdsbStats stats_;
  TimeS latest_ = -1e300;  ///< latest plot matched
};

}  // namespace ssrbias
