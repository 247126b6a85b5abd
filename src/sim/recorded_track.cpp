// Recorded trajectories → the simulator's aircraft (sim/recorded_track.hpp).
#include "ssrbias/sim/recorded_track.hpp"

#include "ssrbias/sim/trajectory.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace ssrbias::sim {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kMetresPerFl = 100.0 * 0.3048;

double WrapPi(double a) { return std::remainder(a, 2.0 * kPi); }

// One axis of the nearly-constant-acceleration smoother: state (p, v, a).
struct AxisSmoother {
  double sigma;
  double q;

  static Mat3 Transition(double dt) {
    Mat3 f;
    f << 1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
    return f;
  }
  Mat3 Noise(double dt) const {
    const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
    Mat3 m;
    m << d5 / 20.0, d4 / 8.0, d3 / 6.0, d4 / 8.0, d3 / 3.0, d2 / 2.0, d3 / 6.0, d2 / 2.0, dt;
    return q * m;
  }

  // Smoothed (p, v, a) at each time; z are the measured positions, each
  // with its variance scaled by inflate[k] (empty: 1).
  std::vector<Vec3> Run(const std::vector<double>& t, const std::vector<double>& z,
                        const std::vector<double>& inflate = {}) const {
    const std::size_t n = t.size();
    std::vector<Vec3> xf(n), xp(n);
    std::vector<Mat3> pf(n), pp(n);
    Vec3 x(z[0], 0.0, 0.0);
    Mat3 p = Vec3(sigma * sigma, 1e6, 100.0).asDiagonal();
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0) {
        const Mat3 f = Transition(t[k] - t[k - 1]);
        x = f * x;
        p = f * p * f.transpose() + Noise(t[k] - t[k - 1]);
      }
      xp[k] = x;
      pp[k] = p;
      const double s = p(0, 0) + sigma * sigma * (inflate.empty() ? 1.0 : inflate[k]);
      const Vec3 gain = p.col(0) / s;
      x += gain * (z[k] - x(0));
      p -= gain * p.row(0);
      p = 0.5 * (p + p.transpose());
      xf[k] = x;
      pf[k] = p;
    }
    std::vector<Vec3> xs(n);
    xs[n - 1] = xf[n - 1];
    for (std::size_t k = n - 1; k-- > 0;) {
      const Mat3 f = Transition(t[k + 1] - t[k]);
      const Mat3 c = pf[k] * f.transpose() * pp[k + 1].inverse();
      xs[k] = xf[k] + c * (xs[k + 1] - xp[k + 1]);
    }
    return xs;
  }
};

// Flight levels where the track reports them, gaps filled linearly; all NaN
// when fewer than half of the samples carry one.
std::vector<double> FilledFlightLevels(const std::vector<TrackSample>& s) {
  std::vector<double> fl(s.size(), kNaN);
  std::vector<std::size_t> known;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (std::isfinite(s[k].flight_level)) known.push_back(k);
  if (2 * known.size() < s.size()) return fl;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto hi = std::lower_bound(known.begin(), known.end(), k);
    if (hi == known.begin()) {
      fl[k] = s[*hi].flight_level;
    } else if (hi == known.end()) {
      fl[k] = s[known.back()].flight_level;
    } else {
      const std::size_t b = *hi, a = *(hi - 1);
      const double w = (s[k].time_s - s[a].time_s) / (s[b].time_s - s[a].time_s);
      fl[k] = s[a].flight_level + w * (s[b].flight_level - s[a].flight_level);
    }
  }
  return fl;
}

// The flown state at the start of a leg, and where one candidate leg ends.
struct Flown {
  double t = 0.0;
  Vec2 p = Vec2::Zero();
  double heading = 0.0;
  double speed = 0.0;
  double fl = kNaN;
};

KinematicState FlyLeg(const Flown& from, const Leg& leg) {
  AircraftSpec one;
  one.start_s = from.t;
  one.start_m = from.p;
  one.heading_rad = from.heading;
  one.speed_mps = from.speed;
  one.flight_level = from.fl;
  one.legs = {leg};
  return Trajectory(one).At(from.t + leg.duration_s);
}

class LegFitter {
 public:
  explicit LegFitter(const TrackFitOptions& o) : o_(o) {}

  // The leg from `from` that best lands on `target` (position and velocity)
  // after `duration` seconds: Gauss–Newton on (turn rate, acceleration).
  Leg Fit(const Flown& from, double duration, const SmoothedSample& target) const {
    Leg leg;
    leg.duration_s = duration;
    const double target_heading = std::atan2(target.velocity_mps.x(), target.velocity_mps.y());
    leg.turn_rate_rad_s = WrapPi(target_heading - from.heading) / duration;
    leg.acceleration_mps2 = (target.velocity_mps.norm() - from.speed) / duration;
    if (std::isfinite(from.fl) && std::isfinite(target.flight_level))
      leg.climb_rate_mps = std::clamp((target.flight_level - from.fl) / duration * kMetresPerFl,
                                      -o_.max_climb_rate_mps, o_.max_climb_rate_mps);
    Clamp(from, &leg);
    for (int it = 0; it < 8; ++it) {
      const Eigen::Vector4d r = Residual(from, leg, target);
      Eigen::Matrix<double, 4, 2> j;
      const double h[2] = {1e-7, 1e-5};
      for (int c = 0; c < 2; ++c) {
        Leg plus = leg, minus = leg;
        Param(&plus, c) += h[c];
        Param(&minus, c) -= h[c];
        j.col(c) = (Residual(from, plus, target) - Residual(from, minus, target)) / (2.0 * h[c]);
      }
      const Eigen::Vector2d step = (j.transpose() * j).ldlt().solve(-j.transpose() * r);
      if (!step.allFinite()) break;
      leg.turn_rate_rad_s += step(0);
      leg.acceleration_mps2 += step(1);
      Clamp(from, &leg);
      if (std::abs(step(0)) < 1e-9 && std::abs(step(1)) < 1e-7) break;
    }
    return leg;
  }

 private:
  const TrackFitOptions& o_;

  static double& Param(Leg* leg, int c) { return c == 0 ? leg->turn_rate_rad_s : leg->acceleration_mps2; }

  void Clamp(const Flown& from, Leg* leg) const {
    const double w = o_.max_turn_rate_deg_s * kDegToRad;
    leg->turn_rate_rad_s = std::clamp(leg->turn_rate_rad_s, -w, w);
    // Never slower than half the minimum speed at the leg's end.
    const double a_min = std::max(-o_.max_acceleration_mps2, (0.5 * o_.min_speed_mps - from.speed) / leg->duration_s);
    leg->acceleration_mps2 = std::clamp(leg->acceleration_mps2, a_min, o_.max_acceleration_mps2);
  }

  Eigen::Vector4d Residual(const Flown& from, const Leg& leg, const SmoothedSample& target) const {
    const KinematicState end = FlyLeg(from, leg);
    Eigen::Vector4d r;
    r.head<2>() = (end.p - target.position_m) / o_.fit_position_m;
    r.tail<2>() = (end.v - target.velocity_mps) / o_.fit_velocity_mps;
    return r;
  }
};

// Sample indices where legs end: the first sample at least leg_s after the
// previous end, and the last sample.
std::vector<std::size_t> LegEnds(const std::vector<SmoothedSample>& s, double leg_s) {
  std::vector<std::size_t> ends;
  std::size_t from = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (s[k].time_s - s[from].time_s >= leg_s || k + 1 == s.size()) {
      ends.push_back(k);
      from = k;
    }
  }
  return ends;
}

// The recording's position noise (m, per axis), from the third
// differences of its positions: they cancel a constant acceleration, and of
// white noise their variance is 20σ². The median over both axes makes a
// manoeuvre's onset count as little as a jump of the track.
double PositionNoise(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> d;
  for (std::size_t k = 3; k < x.size(); ++k) {
    d.push_back(std::abs(x[k] - 3.0 * x[k - 1] + 3.0 * x[k - 2] - x[k - 3]));
    d.push_back(std::abs(y[k] - 3.0 * y[k - 1] + 3.0 * y[k - 2] - y[k - 3]));
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(20.0);
}

}  // namespace

std::vector<SmoothedSample> SmoothTrack(const std::vector<TrackSample>& samples, const TrackFitOptions& options) {
  const std::size_t n = samples.size();
  std::vector<double> t(n), x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = samples[k].time_s;
    x[k] = samples[k].position_m.x();
    y[k] = samples[k].position_m.y();
  }
  const double sigma = std::max(options.position_sigma_m, PositionNoise(x, y));
  const AxisSmoother horizontal{sigma, options.jerk_psd};
  std::vector<Vec3> sx = horizontal.Run(t, x);
  std::vector<Vec3> sy = horizontal.Run(t, y);
  // Recorded tracks jump now and then (a track swap, a coasted update): a
  // position far from the smoothed one is down-weighted by the square of its
  // distance in units of outlier_sigmas·σ, and the track smoothed again.
  std::vector<double> inflate(n, 1.0);
  for (int pass = 0; pass < options.robust_passes; ++pass) {
    const double limit = options.outlier_sigmas * sigma;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = std::hypot(x[k] - sx[k](0), y[k] - sy[k](0));
      inflate[k] = std::max(1.0, (d / limit) * (d / limit));
    }
    sx = horizontal.Run(t, x, inflate);
    sy = horizontal.Run(t, y, inflate);
  }
  const std::vector<double> fl = FilledFlightLevels(samples);
  std::vector<Vec3> sfl;
  // Mode C's 25 ft steps: σ 0.25 FL; vertical jerk far smaller than horizontal.
  if (std::isfinite(fl[0])) sfl = AxisSmoother{0.25, 1e-5}.Run(t, fl);
  std::vector<SmoothedSample> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].time_s = t[k];
    out[k].position_m = Vec2(sx[k](0), sy[k](0));
    out[k].velocity_mps = Vec2(sx[k](1), sy[k](1));
    out[k].flight_level = sfl.empty() ? kNaN : sfl[k](0);
  }
  return out;
}

std::vector<RecordedTrack> SplitTrack(RecordedTrack track, const TrackFitOptions& options) {
  std::vector<TrackSample>& s = track.samples;
  std::stable_sort(s.begin(), s.end(), [](const TrackSample& a, const TrackSample& b) { return a.time_s < b.time_s; });
  s.erase(std::unique(s.begin(), s.end(), [](const TrackSample& a, const TrackSample& b) { return a.time_s == b.time_s; }),
          s.end());
  std::vector<RecordedTrack> pieces;
  std::size_t first = 0;
  for (std::size_t k = 1; k <= s.size(); ++k) {
    if (k < s.size() && s[k].time_s - s[k - 1].time_s <= options.max_gap_s) continue;
    const double duration = s[k - 1].time_s - s[first].time_s;
    double path = 0.0;
    for (std::size_t i = first + 1; i < k; ++i) path += (s[i].position_m - s[i - 1].position_m).norm();
    if (k - first >= 3 && duration >= options.min_duration_s && path / duration >= options.min_speed_mps) {
      RecordedTrack piece{track.track_id, track.mode_s, track.mode_3a, {}};
      piece.samples.assign(s.begin() + static_cast<std::ptrdiff_t>(first), s.begin() + static_cast<std::ptrdiff_t>(k));
      pieces.push_back(std::move(piece));
    }
    first = k;
  }
  return pieces;
}

TrackFit FitTrack(const RecordedTrack& track, const TrackFitOptions& options) {
  const std::vector<SmoothedSample> s = SmoothTrack(track.samples, options);
  TrackFit fit;
  AircraftSpec& a = fit.aircraft;
  a.track_id = track.track_id;
  a.mode_s = track.mode_s;
  a.mode_3a = track.mode_3a;
  a.start_s = s.front().time_s;
  a.end_s = s.back().time_s;
  a.start_m = s.front().position_m;
  a.heading_rad = std::atan2(s.front().velocity_mps.x(), s.front().velocity_mps.y());
  a.speed_mps = s.front().velocity_mps.norm();
  a.flight_level = s.front().flight_level;
  Flown at{a.start_s, a.start_m, a.heading_rad, a.speed_mps, a.flight_level};
  const LegFitter fitter(options);
  for (const std::size_t end : LegEnds(s, options.leg_s)) {
    const Leg leg = fitter.Fit(at, s[end].time_s - at.t, s[end]);
    const KinematicState k = FlyLeg(at, leg);
    a.legs.push_back(leg);
    at = Flown{at.t + leg.duration_s, k.p, k.heading_rad, k.speed_mps, k.flight_level};
  }
  const Trajectory flown(a);
  double sum2 = 0.0, fit2 = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec2 p = flown.At(s[k].time_s).p;
    const double e = (p - track.samples[k].position_m).norm();
    const double f = (p - s[k].position_m).norm();
    sum2 += e * e;
    fit2 += f * f;
    fit.max_error_m = std::max(fit.max_error_m, e);
    fit.max_fit_m = std::max(fit.max_fit_m, f);
  }
  fit.samples = static_cast<int>(s.size());
  fit.rms_error_m = std::sqrt(sum2 / fit.samples);
  fit.rms_fit_m = std::sqrt(fit2 / fit.samples);
  return fit;
}

void MakeIdentitiesUnique(std::vector<AircraftSpec>* aircraft) {
  std::map<std::string, int> repeats;
  std::set<std::string> recorded, used;
  for (const AircraftSpec& a : *aircraft)
    if (!a.mode_s.empty()) recorded.insert(a.mode_s);
  unsigned next = 0xF00000u;
  for (AircraftSpec& a : *aircraft) {
    if (!a.track_id.empty()) {
      const int k = repeats[a.track_id]++;
      if (k > 0) a.track_id = std::to_string(std::stoll(a.track_id) + 100000LL * k);
    }
    if (a.mode_s.empty() || !used.insert(a.mode_s).second) {
      char buf[16];
      do {
        std::snprintf(buf, sizeof buf, "%06X", next++ & 0xFFFFFFu);
      } while (recorded.count(buf) > 0 || !used.insert(buf).second);
      a.mode_s = buf;
    }
  }
}

}  // namespace ssrbias::sim
