// The plot screen (plot_screen.hpp).
#include "ssrbias/core/plot_screen.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <cmath>

namespace ssrbias {

void PlotScreen::Ensure(std::size_t n_aircraft) {
  const std::size_t n = n_aircraft * static_cast<std::size_t>(ctx_.n_radars);
  if (last_used_.size() < n) last_used_.resize(n, kNaN);
  if (refused_.size() < n_aircraft) refused_.resize(n_aircraft, 0);
}

PlotScreen::Verdict PlotScreen::Judge(AircraftIndex a, const Plot& plot, const Vec2& p) {
  const EstimationOptions& e = ctx_.options.estimation;
  const RadarSite& site = ctx_.site(plot.radar);
  if (e.plot_check_chi2 > 0.0) {
    Vec2 pred;
    Mat2 P;
    if (aircraft_.PredictPosition(a, plot.time_s, &pred, &P)) {
      // The plot's own noise: σ_R along the line of sight, R·σ_θ across it.
      const Vec2 u(std::sin(plot.azimuth_rad), std::cos(plot.azimuth_rad));
      const Vec2 w(u.y(), -u.x());
      const double sr = site.sigma_range_m, sa = plot.range_m * site.sigma_azimuth_rad;
      Mat2 S = P + sr * sr * u * u.transpose() + sa * sa * w * w.transpose();
      S.diagonal().array() += e.plot_check_floor_m * e.plot_check_floor_m;
      const Vec2 nu = p - pred;
      const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
      const double d2 =
          (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
      if (det > 0.0 && !(d2 <= e.plot_check_chi2)) {  // NaN refuses too
        if (++refused_[a] >= kRestartAfter) {
          aircraft_.ForgetPosition(a);
          refused_[a] = 0;
        }
        return Verdict::kKinematicOutlier;
      }
    }
    refused_[a] = 0;
  }
  if (e.one_plot_per_scan) {
    double& last = last_used_[static_cast<std::size_t>(a) * ctx_.n_radars + plot.radar];
    if (std::abs(plot.time_s - last) < 0.5 * site.scan_period_s) return Verdict::kSameScan;
    last = plot.time_s;
  }
  return Verdict::kUse;
}

void PlotScreen::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(refused_.size()));
  for (std::size_t a = 0; a < refused_.size(); ++a) {
    out->PutInt(refused_[a]);
    for (int r = 0; r < ctx_.n_radars; ++r) out->Put(last_used_[a * ctx_.n_radars + r]);
  }
}

bool PlotScreen::Load(StateIn* in) {
  const auto n = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  refused_.assign(n, 0);
  last_used_.assign(n * ctx_.n_radars, kNaN);
  for (std::size_t a = 0; a < n; ++a) {
    refused_[a] = static_cast<int>(in->GetInt(0, kRestartAfter));
    for (int r = 0; r < ctx_.n_radars; ++r) last_used_[a * ctx_.n_radars + r] = in->Get();
  }
  return in->ok();
}

}  // namespace ssrbias
