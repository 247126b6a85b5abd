// The network filter's cold start (network_cold_start.hpp).
#include "ssrbias/core/network_cold_start.hpp"

#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/time_bias_shift.hpp"

#include <cmath>
#include <utility>

namespace ssrbias {

NetworkColdStart::NetworkColdStart(const PipelineContext& ctx)
    : ctx_(ctx), e_(ctx.estimation()), scratch_(ctx.n_radars, ctx.estimation().time_bias) {}

int NetworkColdStart::Replay(const Eigen::VectorXd& x, NetworkBlock* block) const {
  block->Clear();
  int out = 0;
  for (const BootGroup& bg : groups_) out += ReplayGroup(bg, x, block);
  block->Complete();
  return out;
}

// Each member's innovation against the fusion of the members before it,
// noise and delay prior only (x is the block's own solution).
int NetworkColdStart::ReplayGroup(const BootGroup& bg, const Eigen::VectorXd& x, NetworkBlock* block) const {
  PlotGroup g;
  const int n = static_cast<int>(bg.members.size());
  const bool robust = e_.robust_loss != EstimationOptions::RobustLoss::kNone;
  const double delay_var = ctx_.PriorDelayVariance();
  const int toff = 3 * ctx_.n_radars;
  // time_bias: the reference (ADS-B at member 0's stamp) moved to member 0's
  // corrected time, as the plots are.
  const Vec2 ref_y = e_.time_bias && n > 0 ? Vec2(bg.ref_y - bg.members[0].v * x[toff + bg.members[0].plot.radar]) : bg.ref_y;
  // entry: position in the recorded group (members and the ADS-B reference),
  // the unit of bg.counted; counted: the entries kept among the first bg.counted.
  int entry = 0, counted = 0, out = 0;
  const auto reference = [&] {
    g.AddReference(ref_y, bg.ref_var);
    if (entry++ < bg.counted) ++counted;
  };
  for (int k = 0; k < n; ++k) {
    if (k == bg.ref_at) reference();
    const GroupMember& m = bg.members[static_cast<std::size_t>(k)];
    const RadarIndex r = m.plot.radar;
    Vec2 ts = Vec2::Zero();
    if (e_.time_bias) ts = TimeBiasShift::Member(m.v, x[toff + r], x[toff + bg.members[0].plot.radar]);
    const Linearised L = ctx_.LinearisePlot(m.plot, RadarBias::FromVec(x.segment<3>(3 * r)), 0.0);
    double w = m.w;
    if (robust && g.size() > 0) {
      const double chi2 = g.Gate(g.Predict(L, m.shift + ts, m.q), L.J, Mat3::Zero(), Vec3::Zero(), delay_var);
      if (!(chi2 <= e_.gate_chi2)) {
        ++out;
        ++entry;
        continue;
      }
      w = ctx_.RobustWeight(chi2);
    }
    g.Add(r, WeightedNoise(L, w), m.shift + ts, m.q / w);
    if (e_.time_bias) g.SetTimeColumn(g.size() - 1, -m.v);
    if (entry++ < bg.counted) ++counted;
  }
  if (bg.ref_at == n) reference();
  // As the network filter flushes a group: the Jacobians at the fused
  // position (measurement_model.hpp MoveOf).
  if (g.size() >= 2) g.MoveDerivativesTo(g.Position());
  g.Flush(counted, bg.slot, block);
  return out;
}

bool NetworkColdStart::Solve(const std::vector<double>& sp, const Eigen::VectorXd& radar_prior_info,
                             NetworkBlock* block, Eigen::VectorXd* lin, int* regated) {
  Eigen::VectorXd delta;
  Eigen::MatrixXd cov;
  if (!SolveNetworkBlock(*block, sp, radar_prior_info, &delta, &cov)) return false;
  Eigen::VectorXd x = *lin;
  bool replayed = false;
  for (int it = 0; it < e_.bootstrap_iterations; ++it) {
    const Eigen::VectorXd step = delta;
    x += step;
    const int out = Replay(x, &scratch_);
    Eigen::VectorXd next;
    Eigen::MatrixXd next_cov;
    // An iterate that diverged can linearise a group to a singular noise:
    // its information is then infinite or NaN in the delay slots, which the
    // radar solve skips. Stop at the last good iterate, as when the solve
    // fails (fuzz: tests/fuzz/corpus/pipeline/regression_bootstrap_diverges.bin).
    if (!x.allFinite() || !scratch_.AllFinite() || !SolveNetworkBlock(scratch_, sp, radar_prior_info, &next, &next_cov)) {
      x -= step;
      break;
    }
    replayed = true;
    *regated = out;
    delta = next;
    cov = next_cov;
    if (NegligibleStep(step, cov)) break;
  }
  if (!replayed) return false;
  std::swap(*block, scratch_);
  *lin = x;
  return true;
}

void NetworkColdStart::Clear(bool release) {
  if (release) std::vector<BootGroup>().swap(groups_);
  else groups_.clear();
}

}  // namespace ssrbias
