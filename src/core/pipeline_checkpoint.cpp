// The pipeline's checkpoint (pipeline.hpp: PipelineCheckpoint, Checkpoint,
// Resume; docs/design.md `state.checkpoint`): the state at a block boundary
// written one section per stage, loaded whole into a fresh pipeline or not
// at all, and the conservative resume from the published estimates.
#include "ssrbias/core/pipeline.hpp"

#include "pipeline_impl.hpp"
#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <cmath>

namespace ssrbias {

namespace {
// What a resumed estimate may be (a checkpoint is read from disk, where a
// torn write or an editor may have left anything). Beyond these a radar's
// correction R = (R_m − ΔR)/(1 + K) − b of a finite plot is no longer finite
// (K = −1 divides by zero) or no longer a correction: |ΔR| and |b| at most
// the largest configurable coverage (limits::kMaxRangeM, 1000 km), |K| ≤ 0.5,
// |Δθ| ≤ 2π, and a delay σ whose square (the filter's variance) is finite. Inside them the
// correction of any plot the intake accepts is finite (fuzz:
// tests/fuzz/corpus/checkpoint/regression_range_gain_minus_one.txt).
bool PlausibleEstimate(const RadarBias& b) {
  const double max_m = limits::kMaxRangeM.hi;
  return std::abs(b.range_bias_m) <= max_m && std::abs(b.range_gain) <= 0.5 &&
         std::abs(b.azimuth_bias_rad) <= 2.0 * kPi;
}
bool PlausibleDelay(double bias_m, double sigma_m) {
  const double max_m = limits::kMaxRangeM.hi;
  return std::abs(bias_m) <= max_m && sigma_m > 0.0 && std::isfinite(sigma_m * sigma_m);
}

// Section names; the bank's says which kind it is (a checkpoint of the
// other kind does not fit).
constexpr const char* kSectionPipeline = "pipeline";
constexpr const char* kSectionPublication = "publication";
constexpr const char* kSectionAircraft = "aircraft_table";
constexpr const char* kSectionKinematics = "aircraft_kinematics";  // optional
constexpr const char* kSectionTransponders = "transponders";
constexpr const char* kSectionScreen = "plot_screen";
constexpr const char* kSectionFixed = "fixed_transponders";
constexpr const char* kSectionAdsb = "adsb";  // optional
constexpr const char* kSectionLinks = "track_links";  // optional: absent before the linking rule
}  // namespace

const char* Pipeline::Impl::BankSection() const {
  return options.estimation.UsesNetworkFilter() ? "bank.network" : "bank.pair";
}

// What the state's numbers depend on besides the radars (checked on load).
void Pipeline::Impl::PutConfiguration(StateOut* out) const {
  const EstimationOptions& e = options.estimation;
  out->PutInt(ctx.n_radars);
  out->PutInt(e.scheme);
  out->PutInt(static_cast<int>(e.estimator));
  out->PutInt(e.UsesNetworkFilter() ? 1 : 0);
  out->PutInt(e.transponder_nuisance ? 1 : 0);
  out->PutInt(options.transponder.enabled ? 1 : 0);
  out->PutInt(static_cast<std::int64_t>(options.network.fixed_transponders.size()));
  out->PutInt(static_cast<int>(e.fixed_transponder_mode));
}

PipelineCheckpoint Pipeline::Impl::Capture() const {
  PipelineCheckpoint cp;
  cp.blocks = counters.blocks;
  cp.data_time = data_time;
  for (int r = 0; r < ctx.n_radars; ++r) cp.radars.push_back({options.network.radars[r].id, publication.table().estimate[r]});
  const TransponderFilter& tf = transponders.filter();
  for (std::size_t a = 0; a < registry.size(); ++a) {
    const auto ai = static_cast<AircraftIndex>(a);
    cp.aircraft.push_back(registry.Name(ai));
    if (ai >= static_cast<AircraftIndex>(tf.size()) || tf.updates(ai) == 0) continue;
    TransponderEstimate t;
    t.bias_m = tf.bias(ai);
    t.sigma_m = std::sqrt(TransponderVariance(ai));
    t.plots = tf.plots(ai);
    t.updates = tf.updates(ai);
    cp.transponders.push_back({registry.Name(ai), t});
  }
  auto section = [&](const char* name) -> StateOut {
    cp.state.push_back({name, {}});
    return StateOut(&cp.state.back().values, ctx.n_radars);
  };
  {
    StateOut o = section(kSectionPipeline);
    PutConfiguration(&o);
    clock_blocks.Save(&o);
    clock.Save(&o);
    o.Put(data_time);
  }
  {
    StateOut o = section(kSectionPublication);
    publication.Save(&o);
  }
  {
    StateOut o = section(kSectionAircraft);
    aircraft.Save(&o);
  }
  {
    StateOut o = section(kSectionKinematics);
    aircraft.SaveKinematics(&o);
  }
  {
    StateOut o = section(kSectionLinks);
    aircraft.links().Save(&o);
  }
  {
    StateOut o = section(kSectionScreen);
    screen.Save(&o);
  }
  {
    StateOut o = section(kSectionTransponders);
    transponders.Save(&o);
  }
  {
    StateOut o = section(BankSection());
    bank->Save(&o);
  }
  {
    StateOut o = section(kSectionFixed);
    fixed.Save(&o);
  }
  if (adsb.any()) {
    StateOut o = section(kSectionAdsb);
    adsb.Save(&o);
  }
  return cp;
}

PipelineCheckpoint Pipeline::Impl::Checkpoint() const {
  if (!keep_boundary) {
    keep_boundary = true;
    return Capture();
  }
  return have_boundary() ? boundary : Capture();
}

// The full state into this (fresh) pipeline; false with *why when it
// does not fit (this pipeline is then discarded).
bool Pipeline::Impl::LoadState(const PipelineCheckpoint& cp, std::string* why) {
  auto fail = [&](const std::string& m) {
    *why = m;
    return false;
  };
  const int n = ctx.n_radars;
  if (cp.radars.size() != static_cast<std::size_t>(n)) return fail("the radars differ from the configuration's");
  for (int r = 0; r < n; ++r)
    if (cp.radars[r].id != options.network.radars[r].id) return fail("the radars differ from the configuration's");
  for (std::size_t a = 0; a < cp.aircraft.size(); ++a)
    if (registry.Intern(cp.aircraft[a]) != static_cast<AircraftIndex>(a))
      return fail("aircraft numbering differs (identities already interned in another order)");
  auto find = [&](const char* name) -> const std::vector<double>* {
    for (const auto& s : cp.state)
      if (s.name == name) return &s.values;
    return nullptr;
  };
  auto load = [&](const char* name, auto&& loader) {
    const std::vector<double>* v = find(name);
    if (v == nullptr) return fail(std::string("no ") + name + " section");
    StateIn in(*v, n);
    if (!loader(&in) || !in.done()) return fail(std::string(name) + " section does not fit this configuration");
    return true;
  };
  std::vector<double> config;
  StateOut co(&config);
  PutConfiguration(&co);
  const bool ok =
      load(kSectionPipeline,
           [&](StateIn* in) {
             for (double c : config)
               if (in->Get() != c) return false;
             if (!clock_blocks.Load(in) || !clock.Load(in)) return false;
             data_time = in->Get();
             return in->ok() && !std::isnan(data_time);
           }) &&
      load(kSectionPublication, [&](StateIn* in) { return publication.Load(in); }) &&
      load(kSectionAircraft, [&](StateIn* in) { return aircraft.Load(in); }) &&
      (find(kSectionKinematics) == nullptr
           ? (aircraft.SeedKinematicsFromCv(), true)  // an older checkpoint: from its cv state
           : load(kSectionKinematics, [&](StateIn* in) { return aircraft.LoadKinematics(in); })) &&
      // Absent from checkpoints before the linking rule: the links are learnt from the next track states.
      (find(kSectionLinks) == nullptr || load(kSectionLinks, [&](StateIn* in) { return aircraft.links().Load(in); })) &&
      // Absent from checkpoints written before the screen: it starts empty.
      (find(kSectionScreen) == nullptr || load(kSectionScreen, [&](StateIn* in) { return screen.Load(in); })) &&
      load(kSectionTransponders, [&](StateIn* in) { return transponders.Load(in, pairs.size()); }) &&
      load(BankSection(), [&](StateIn* in) { return bank->Load(in); }) &&
      load(kSectionFixed, [&](StateIn* in) { return fixed.Load(in); }) &&
      // Absent when the run had no ADS-B, and in checkpoints written before ADS-B existed: the stage starts empty.
      (find(kSectionAdsb) == nullptr || load(kSectionAdsb, [&](StateIn* in) { return adsb.Load(in); }));
  if (!ok) return false;
  if (registry.size() > 0) EnsureAircraft(static_cast<AircraftIndex>(registry.size() - 1));
  counters.blocks = cp.blocks;
  return true;
}

// Conservative resume from the published estimates alone (no full state).
bool Pipeline::Impl::ResumeEstimates(const PipelineCheckpoint& cp, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const int n = ctx.n_radars;
  std::vector<char> have(n, 0);
  std::vector<const RadarEstimate*> found(n, nullptr);
  for (const auto& cr : cp.radars) {
    const RadarIndex r = options.network.Find(cr.id);
    if (r < 0 || cr.estimate.status == EstimateStatus::kNoEstimate) continue;
    const RadarEstimate& e = cr.estimate;
    Mat3 info;
    if (!e.bias.vec().allFinite() || !InvertSpd3(e.covariance, &info))
      return fail("radar " + cr.id + ": estimate or covariance not finite / not positive definite");
    if (!PlausibleEstimate(e.bias))
      return fail("radar " + cr.id + ": estimate outside |range bias| <= 1e6 m, |range gain| <= 0.5, "
                  "|azimuth bias| <= 2 pi");
    have[r] = 1;
    found[r] = &cr.estimate;  // the last entry of a radar wins
  }
  // The corrections apply at once; the filters start afresh, as at a first
  // start (linearised at the restored corrections). The file has no joint
  // state, and a prior made from the per-radar marginals is not
  // conservative: besides the dropped correlations, each live aircraft's
  // delay prior is already inside those marginals and would be counted
  // again by its new delay slot (measured: σ_ΔR 0.79× the uninterrupted
  // run's even with the information divided by the number of radars).
  // Starting afresh only loses information: no σ smaller. The published
  // estimates stay until the filters publish their own.
  for (int r = 0; r < n; ++r)
    if (have[r]) publication.Restore(r, *found[r]);
  counters.blocks = cp.blocks;
  return true;
}

PipelineCheckpoint Pipeline::Checkpoint() const { return impl_->Checkpoint(); }
bool Pipeline::Resume(const PipelineCheckpoint& checkpoint, std::string* error) {
  Impl& cur = *impl_;
  if (cur.clock_blocks.started() || cur.counters.plots_in > 0) {
    if (error) *error = "resume must come before the first plot";
    return false;
  }
  // A checkpoint whose published corrections no plot could use (a range
  // gain of -1 makes every corrected position NaN: a fuzz finding) is
  // refused whole, whichever way it would be resumed.
  for (const auto& cr : checkpoint.radars) {
    if (cr.estimate.status != EstimateStatus::kNoEstimate && !PlausibleEstimate(cr.estimate.bias)) {
      if (error) *error = "radar " + cr.id + ": estimate outside |range bias| <= 1e6 m, |range gain| <= 0.5, |azimuth bias| <= 2 pi";
      return false;
    }
  }
  for (const auto& t : checkpoint.transponders) {
    if (!PlausibleDelay(t.estimate.bias_m, t.estimate.sigma_m)) {
      if (error) *error = "transponder " + t.aircraft + ": |bias| above 1e6 m, or sigma not positive or its square not finite";
      return false;
    }
  }
  const bool keep = cur.keep_boundary;
  std::string why = "no full state in the checkpoint (an older version)";
  if (!checkpoint.state.empty()) {
    // Loaded into a fresh pipeline, kept only when all of it fits: a
    // checkpoint is resumed whole or not at all.
    auto fresh = std::make_unique<Impl>(cur.options, cur.projection);
    for (std::size_t a = 0; a < cur.registry.size(); ++a)
      (void)fresh->registry.Intern(cur.registry.Name(static_cast<AircraftIndex>(a)));
    if (fresh->LoadState(checkpoint, &why)) {
      fresh->keep_boundary = keep;
      fresh->full_state = true;
      impl_ = std::move(fresh);
      return true;
    }
  }
  auto fresh = std::make_unique<Impl>(cur.options, cur.projection);
  for (std::size_t a = 0; a < cur.registry.size(); ++a)
    (void)fresh->registry.Intern(cur.registry.Name(static_cast<AircraftIndex>(a)));
  if (!fresh->ResumeEstimates(checkpoint, error)) return false;
  fresh->keep_boundary = keep;
  fresh->resume_note = why;
  impl_ = std::move(fresh);
  return true;
}
bool Pipeline::resumed_full_state() const { return impl_->full_state; }
const std::string& Pipeline::resume_note() const { return impl_->resume_note; }

}  // namespace ssrbias
