// The fixed-transponder stage (fixed_transponder_stage.hpp); paper end of §4.
#include "ssrbias/core/fixed_transponder_stage.hpp"

#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/reports.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <cmath>

namespace ssrbias {

FixedTransponderStage::FixedTransponderStage(const BankEnvironment& env, const AircraftRegistry& registry,
                                             BlockBank* bank)
    : env_(env), registry_(registry), bank_(bank), radar_plots_(env.ctx.n_radars, 0) {
  const auto& o = env_.ctx.options;
  const auto& fts = o.network.fixed_transponders;
  const int n = env_.ctx.n_radars;
  state_.resize(fts.size());
  const bool distributed = o.estimation.fixed_transponder_mode == FixedTransponderMode::kDistributed;
  for (std::size_t f = 0; f < fts.size(); ++f) {
    // One delay slot each; prior: the calibration.
    const double info = 1.0 / (fts[f].sigma_delay_m * fts[f].sigma_delay_m);
    if (!distributed) state_[f].net_slot = bank_->AddFixedTransponderSlot(info, fts[f].delay_m);
    if (state_[f].net_slot < 0) state_[f].radar_slot.assign(n, -1);
  }
  if (distributed && !fts.empty()) {
    for (int r = 0; r < n; ++r) {
      filter_.push_back(std::make_unique<NetworkFilter>(1, env_.ctx.radar_prior_info));
      block_.emplace_back(1);
      for (std::size_t f = 0; f < fts.size(); ++f) {
        const double info = 1.0 / (fts[f].sigma_delay_m * fts[f].sigma_delay_m);
        state_[f].radar_slot[r] = filter_[r]->AddSlot(info, fts[f].delay_m);
      }
      block_[r].EnsureSlots(filter_[r]->slot_capacity());
    }
  }
}

void FixedTransponderStage::Ensure(std::size_t n) {
  if (n > of_aircraft_.size()) of_aircraft_.resize(n, kUnresolved);
}

int FixedTransponderStage::Of(AircraftIndex a) {
  if (state_.empty()) return -1;
  int& f = of_aircraft_[a];
  if (f != kUnresolved) return f;
  if (static_cast<std::size_t>(a) >= registry_.size()) return -1;  // not interned (yet): not cached
  f = -1;
  const std::string& name = registry_.Name(a);
  const auto& fts = env_.ctx.options.network.fixed_transponders;
  for (std::size_t k = 0; k < fts.size(); ++k)
    if (fts[k].identity == name) f = static_cast<int>(k);
  return f;
}

double FixedTransponderStage::Delay(int ft, RadarIndex r) const {
  const State& st = state_[ft];
  if (st.net_slot >= 0) return bank_->SlotBias(st.net_slot);
  if (!filter_.empty()) return filter_[r]->slot_bias(st.radar_slot[r]);
  return env_.ctx.options.network.fixed_transponders[ft].delay_m;
}

void FixedTransponderStage::AddPlot(int ft, const StoredPlot& cur) {
  const FixedTransponderSite& site = env_.ctx.options.network.fixed_transponders[ft];
  const RadarIndex r = cur.radar;
  env_.counters.fixed_transponder_plots++;
  env_.tally.radar_ft_plots[r]++;
  radar_plots_[r]++;
  StoredPlot p = cur;
  p.height_m = std::isfinite(cur.height_m) ? cur.height_m : site.height_m;
  if (state_[ft].net_slot >= 0) {  // centralised
    bank_->AddFixedTransponderPlot(state_[ft].net_slot, p, site);
    return;
  }
  if (filter_.empty()) return;
  // Distributed: the radar's own fixed-transponder estimator (radar index 0).
  NetworkFilter& f = *filter_[r];
  const int slot = state_[ft].radar_slot[r];
  const RadarBias& bias = env_.table.bias[r];
  const Linearised L = env_.ctx.LinearisePlot(p, bias, f.slot_bias(slot));
  NetSample s;
  FixedTransponderSample(0, L, site, slot, &s);
  // Gate against the fixed-transponder estimator's own prediction.
  const bool known = f.initialised() && env_.table.estimated[r];
  const Vec3 d = known ? Vec3(f.RadarMean(0) - bias.vec()) : Vec3::Zero();
  const Mat3 P = known ? f.RadarCovariance(0) : Mat3(env_.ctx.gate_prior_cov.topLeftCorner<3, 3>());
  const Vec2 nu = s.z - s.H[0] * d;
  Mat2 S = s.R + s.H[0] * P * s.H[0].transpose() + s.h * s.h.transpose() * f.slot_variance(slot);
  if (!env_.ctx.WithinGate(nu, S)) {
    env_.counters.pairs_gated++;
    return;
  }
  if (block_[r].Add(s)) {
    env_.tally.radar_samples[r]++;
    env_.tally.ft_samples++;
  }
}

void FixedTransponderStage::Fire(double dt, std::vector<char>* updated, std::vector<Candidate>* cand) {
  for (std::size_t r = 0; r < filter_.size(); ++r) {
    NetworkFilter& f = *filter_[r];
    f.Predict(env_.ctx.q_per_s.head<3>(), dt);
    NetworkBlock& b = block_[r];
    b.Complete();
    if (b.samples() > 0) {
      const Eigen::VectorXd lin = env_.table.bias[r].vec();
      f.Update(b, lin);
      if (b.samples() >= env_.ctx.options.estimation.min_pairs_per_block) (*updated)[r] = 1;
    }
    if (f.initialised()) (*cand)[r] = {true, f.RadarMean(0), f.RadarCovariance(0), f.RadarDataInformation(0)};
    block_[r].Clear();
  }
}

void FixedTransponderStage::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(radar_plots_.size()));
  for (std::int64_t n : radar_plots_) out->PutInt(n);
  out->PutInt(static_cast<std::int64_t>(filter_.size()));
  for (const auto& f : filter_) f->Save(out);
}

bool FixedTransponderStage::Load(StateIn* in) {
  if (in->GetInt(0, 1 << 20) != static_cast<std::int64_t>(radar_plots_.size())) return false;
  for (std::int64_t& n : radar_plots_) n = in->GetInt(0, 1ll << 52);
  if (in->GetInt(0, 1 << 20) != static_cast<std::int64_t>(filter_.size()) || !in->ok()) return false;
  for (std::size_t r = 0; r < filter_.size(); ++r) {
    if (!filter_[r]->Load(in)) return false;
    block_[r].EnsureSlots(filter_[r]->slot_capacity());
    block_[r].Clear();
  }
  return in->ok();
}

}  // namespace ssrbias
