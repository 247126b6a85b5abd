// Aircraft kinematics and height fallback (aircraft_table.hpp).
#include "ssrbias/core/aircraft_table.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "ssrbias/core/units.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias {

namespace {
constexpr double kTrackMaxAgeS = 30.0;   // older track velocities are not used
constexpr double kHeightMaxAgeS = 60.0;  // an older Mode C is not used for a plot without one
constexpr double kMaxSpeedMps = 1500.0;  // a track velocity above this is refused
constexpr double kOwnAccel = 1.0;        // m/s², manoeuvre noise of the own CV model
constexpr double kTrackFreshS = 5.0;     // imm: the track's velocity alone up to this age
constexpr double kOnsetMax = 0.5;        // imm: onset-mode probability above which no pair
constexpr double kManoeuvreMin = 0.5;    // imm: manoeuvre probability (modes 1+2) above which…
constexpr double kManoeuvreGapS = 2.5;   // …a pair's gap is at most this
constexpr int kMinUpdates = 3;           // own estimate used from the 3rd plot
constexpr int kKinematicsFormat = 1;     // aircraft_kinematics section format
}  // namespace

void AircraftTable::Ensure(AircraftIndex a) {
  if (static_cast<std::size_t>(a) >= state_.size()) {
    state_.resize(std::max<std::size_t>(a + 1, state_.size() * 2));
    links_.Ensure(state_.size());
  }
}

double AircraftTable::Height(AircraftIndex a, TimeS t, double mode_c_height_m, HeightSource* source) const {
  double height = mode_c_height_m;
  *source = HeightSource::kModeC;
  if (a >= 0 && !std::isfinite(height)) {
    const Aircraft& ac = state_[a];
    if (std::isfinite(ac.last_height_m) && std::abs(t - ac.last_height_t) <= kHeightMaxAgeS) {
      height = ac.last_height_m;
      *source = HeightSource::kLastModeC;
    }
  }
  if (!std::isfinite(height)) *source = HeightSource::kDefault;
  return height;
}

void AircraftTable::RememberHeight(AircraftIndex a, TimeS t, double mode_c_height_m) {
  if (a < 0 || !std::isfinite(mode_c_height_m)) return;
  state_[a].last_height_m = mode_c_height_m;
  state_[a].last_height_t = t;
}

void AircraftTable::Seen(AircraftIndex a, TimeS t) {
  state_[a].active = true;
  state_[a].last_seen = t;
}

bool AircraftTable::TrackRecent(const Aircraft& ac, TimeS t) const {
  return ac.has_track && std::abs(t - ac.track_t) <= kTrackMaxAgeS;
}

bool AircraftTable::OnTrack(const TrackState& t) {
  if (t.aircraft < 0 || !std::isfinite(t.time_s) || !std::isfinite(t.vx_mps) || !std::isfinite(t.vy_mps) ||
      std::hypot(t.vx_mps, t.vy_mps) > kMaxSpeedMps)
    return false;
  Ensure(t.aircraft);
  Aircraft& ac = state_[t.aircraft];
  if (ac.has_track && t.time_s < ac.track_t) return false;  // a late state must not overwrite a newer one
  const Vec2 v(t.vx_mps, t.vy_mps);
  const double dt = t.time_s - ac.track_t;
  if (ac.has_track && dt > 0.0 && dt <= 10.0) {
    // Acceleration from successive velocities, lightly smoothed (gain 1/2);
    // its variance is that of a difference of two velocities over dt.
    const double s = ctx_.options.estimation.track_velocity_sigma_mps;
    const Vec2 acc = (v - ac.track_v) / dt;
    ac.track_a = ac.has_accel ? Vec2(ac.track_a + 0.5 * (acc - ac.track_a)) : acc;
    ac.track_a_var = (ac.has_accel ? 0.67 : 2.0) * s * s / (dt * dt);
    ac.has_accel = true;
  } else if (dt > 10.0 || dt < 0.0) {
    ac.has_accel = false;
  }
  ac.has_track = true;
  ac.track_t = t.time_s;
  ac.track_v = v;
  links_.OnTrack(t.aircraft, t.mode_s, t.mode_3a, t.time_s);
  return true;
}

bool AircraftTable::OwnVelocity(const Aircraft& ac, TimeS t_mid, Vec2* v, double* var) const {
  if (ctx_.options.estimation.own_kinematics == OwnKinematics::kCv) {
    if (!(ac.kf_init && ac.kf_n >= kMinUpdates)) return false;
    *v = ac.kf_v;
    *var = 0.5 * (ac.kf_P[0](1, 1) + ac.kf_P[1](1, 1));
    return true;
  }
  if (ac.imm.updates() < kMinUpdates) return false;
  Mat2 cov;
  ac.imm.MeanVelocity(t_mid, v, &cov);
  *var = 0.5 * cov.trace();
  return true;
}

bool AircraftTable::Velocity(AircraftIndex a, TimeS t_mid, Vec2* v, double* var) const {
  const Aircraft& ac = state_[a];
  if (TrackRecent(ac, t_mid)) {
    const double s = ctx_.options.estimation.track_velocity_sigma_mps;
    const double tau = t_mid - ac.track_t;
    *v = ac.track_v;
    *var = s * s;
    if (ac.has_accel) {
      *v += ac.track_a * tau;
      *var += ac.track_a_var * tau * tau;
    }
    // imm: an ageing track hands over to the own estimate linearly (weight
    // w of the track, 1 at kTrackFreshS, 0 at kTrackMaxAgeS): no jump when
    // the tracks stop. Variance of the blend: the mixture's.
    const double age = std::abs(tau);
    Vec2 vo;
    double var_o = 0.0;
    if (ctx_.options.estimation.own_kinematics == OwnKinematics::kImm && age > kTrackFreshS &&
        OwnVelocity(ac, t_mid, &vo, &var_o)) {
      const double w = (kTrackMaxAgeS - age) / (kTrackMaxAgeS - kTrackFreshS);
      const Vec2 d = *v - vo;
      *var = w * *var + (1.0 - w) * var_o + w * (1.0 - w) * 0.5 * d.squaredNorm();
      *v = w * *v + (1.0 - w) * vo;
    }
    return true;
  }
  return OwnVelocity(ac, t_mid, v, var);
}

bool AircraftTable::Predict(AircraftIndex a, TimeS t, Vec2* pos, Mat2* cov) const {
  if (a < 0 || static_cast<std::size_t>(a) >= state_.size()) return false;
  const Aircraft& ac = state_[a];
  if (ctx_.options.estimation.own_kinematics != OwnKinematics::kImm || ac.imm.updates() < kMinUpdates) return false;
  ac.imm.Predict(t, pos, cov);
  return true;
}

AircraftTable::Verdict AircraftTable::Judge(AircraftIndex a, TimeS t1, TimeS t2) const {
  const Aircraft& ac = state_[a];
  const EstimationOptions& e = ctx_.options.estimation;
  if (e.own_kinematics != OwnKinematics::kImm || !e.manoeuvre_exclusion) return Verdict::kTrusted;
  const TimeS t_mid = 0.5 * (t1 + t2);
  if (TrackRecent(ac, t_mid) && std::abs(t_mid - ac.track_t) <= kTrackFreshS) return Verdict::kTrusted;
  if (ac.imm.updates() < kMinUpdates) return Verdict::kTrusted;  // Velocity() refuses it anyway
  const double onset = ac.imm.mode_probability(2);
  if (onset > kOnsetMax) return Verdict::kManoeuvreOnset;
  if (onset + ac.imm.mode_probability(1) > kManoeuvreMin && std::abs(t2 - t1) > kManoeuvreGapS)
    return Verdict::kManoeuvreGap;
  return Verdict::kTrusted;
}

void AircraftTable::UpdateOwnVelocity(AircraftIndex a, const Plot& plot, const RadarBias& bias) {
  Aircraft& ac = state_[a];
  const bool imm = ctx_.options.estimation.own_kinematics == OwnKinematics::kImm;
  const RadarSite& site = ctx_.site(plot.radar);
  // Corrected position of this plot (radar biases only).
  double rc, ac_az;
  CorrectMeasurement(plot.range_m, plot.azimuth_rad, bias, 0.0, &rc, &ac_az);
  const Projected P = ctx_.projection->Project(plot.radar, rc, ac_az, FlightLevelToMetres(plot.flight_level));
  if (imm) {
    // Full covariance: σ_R along the line of sight, σ_θ·R across.
    const double sr = site.sigma_range_m, sa = site.sigma_azimuth_rad;
    const Mat2 R = sr * sr * P.dp_drange * P.dp_drange.transpose() +
                   sa * sa * P.dp_dazimuth * P.dp_dazimuth.transpose();
    if (P.p.allFinite() && R.allFinite()) ac.imm.Update(plot.time_s, P.p, R);
    return;
  }
  const double var_pos =
      0.5 * (site.sigma_range_m * site.sigma_range_m + rc * rc * site.sigma_azimuth_rad * site.sigma_azimuth_rad);
  if (!ac.kf_init) {
    ac.kf_init = true;
    ac.kf_t = plot.time_s;
    ac.kf_p = P.p;
    ac.kf_v.setZero();
    for (auto& m : ac.kf_P) m << var_pos, 0, 0, 300.0 * 300.0;
    ac.kf_n = 1;
    return;
  }
  const double dt = plot.time_s - ac.kf_t;
  if (dt < 0.0) return;  // a late plot (within the late tolerance): the filter does not run backwards
  ac.kf_t = plot.time_s;
  for (int ax = 0; ax < 2; ++ax) {
    double& x = ac.kf_p[ax];
    double& vx = ac.kf_v[ax];
    Mat2& Pm = ac.kf_P[ax];
    // (1) predict
    x += vx * dt;
    Mat2 F;
    F << 1, dt, 0, 1;
    Mat2 Q;
    const double q = kOwnAccel * kOwnAccel;
    Q << q * dt * dt * dt * dt / 4, q * dt * dt * dt / 2, q * dt * dt * dt / 2, q * dt * dt;
    Pm = F * Pm * F.transpose() + Q;
    // (2) update with the position
    const double S = Pm(0, 0) + var_pos;
    const double k0 = Pm(0, 0) / S, k1 = Pm(1, 0) / S;
    const double nu = P.p[ax] - x;
    x += k0 * nu;
    vx += k1 * nu;
    Mat2 Pn;
    Pn << (1 - k0) * Pm(0, 0), (1 - k0) * Pm(0, 1), Pm(1, 0) - k1 * Pm(0, 0), Pm(1, 1) - k1 * Pm(0, 1);
    Pm = 0.5 * (Pn + Pn.transpose());
  }
  ac.kf_n++;
}

bool AircraftTable::PredictPosition(AircraftIndex a, TimeS t, Vec2* p, Mat2* P) const {
  if (a < 0 || static_cast<std::size_t>(a) >= state_.size()) return false;
  const Aircraft& ac = state_[a];
  if (ctx_.options.estimation.own_kinematics == OwnKinematics::kImm) {
    if (!(std::abs(t - ac.imm.time()) <= kTrackMaxAgeS)) return false;
    return Predict(a, t, p, P);
  }
  if (!ac.kf_init || ac.kf_n < 2) return false;
  const double dt = t - ac.kf_t;
  if (!(std::abs(dt) <= kTrackMaxAgeS)) return false;
  Vec2 v;
  double var_v = 0.0;
  if (!Velocity(a, ac.kf_t + 0.5 * dt, &v, &var_v)) {
    v = ac.kf_v;
    var_v = 0.5 * (ac.kf_P[0](1, 1) + ac.kf_P[1](1, 1));
  }
  *p = ac.kf_p + v * dt;
  const double am = 0.5 * kOwnAccel * dt * dt;
  P->setZero();
  (*P)(0, 0) = ac.kf_P[0](0, 0);
  (*P)(1, 1) = ac.kf_P[1](0, 0);
  P->diagonal().array() += var_v * dt * dt + am * am;
  return true;
}

void AircraftTable::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(state_.size()));
  for (const Aircraft& ac : state_) {
    out->PutInt(ac.active ? 1 : 0);
    out->Put(ac.last_seen);
    out->Put(ac.last_height_m);
    out->Put(ac.last_height_t);
    out->PutInt(ac.has_track ? 1 : 0);
    out->Put(ac.track_t);
    out->PutMatrix(ac.track_v);
    out->PutInt(ac.has_accel ? 1 : 0);
    out->PutMatrix(ac.track_a);
    out->Put(ac.track_a_var);
    out->PutInt(ac.kf_init ? 1 : 0);
    out->Put(ac.kf_t);
    out->PutMatrix(ac.kf_p);
    out->PutMatrix(ac.kf_v);
    out->PutMatrix(ac.kf_P[0]);
    out->PutMatrix(ac.kf_P[1]);
    out->PutInt(ac.kf_n);
  }
}

void AircraftTable::SaveKinematics(StateOut* out) const {
  out->PutInt(kKinematicsFormat);
  out->PutInt(static_cast<std::int64_t>(state_.size()));
  for (const Aircraft& ac : state_) ac.imm.Save(out);
}

bool AircraftTable::LoadKinematics(StateIn* in) {
  if (in->GetInt(1, kKinematicsFormat) != kKinematicsFormat) return false;
  const auto n = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok() || n != state_.size()) return false;
  for (Aircraft& ac : state_)
    if (!ac.imm.Load(in)) return false;
  return true;
}

void AircraftTable::SeedKinematicsFromCv() {
  for (Aircraft& ac : state_) {
    ac.imm = ManoeuvreImm{};
    if (!ac.kf_init) continue;
    Mat2 var_p = Mat2::Zero(), var_v = Mat2::Zero();
    for (int ax = 0; ax < 2; ++ax) {
      var_p(ax, ax) = ac.kf_P[ax](0, 0);
      var_v(ax, ax) = ac.kf_P[ax](1, 1);
    }
    ac.imm.Seed(ac.kf_t, ac.kf_p, ac.kf_v, var_p, var_v, ac.kf_n);
  }
}

bool AircraftTable::Load(StateIn* in) {
  const auto n = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  std::vector<Aircraft> state(n);
  for (Aircraft& ac : state) {
    ac.active = in->GetBool();
    ac.last_seen = in->Get();
    ac.last_height_m = in->Get();  // NaN: none
    ac.last_height_t = in->Get();
    ac.has_track = in->GetBool();
    ac.track_t = in->Get();
    in->GetMatrix(ac.track_v);
    ac.has_accel = in->GetBool();
    in->GetMatrix(ac.track_a);
    ac.track_a_var = in->Get();
    ac.kf_init = in->GetBool();
    ac.kf_t = in->Get();
    in->GetMatrix(ac.kf_p);
    in->GetMatrix(ac.kf_v);
    in->GetMatrix(ac.kf_P[0]);
    in->GetMatrix(ac.kf_P[1]);
    ac.kf_n = static_cast<int>(in->GetInt(0, 1ll << 31));
    if (!in->ok()) return false;
  }
  state_ = std::move(state);
  return true;
}

}  // namespace ssrbias
