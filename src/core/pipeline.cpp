// The pipeline facade (pipeline.hpp): composes the stages in the order of
// docs/design.md's data flow and runs the block path when the block clock says so.
// Reference: the paper (types.hpp) §3–§7; the stages cite their equations.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/aircraft_table.hpp"
#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/block_clock.hpp"
#include "ssrbias/core/corrector.hpp"
#include "ssrbias/core/fixed_transponder_stage.hpp"
#include "ssrbias/core/identity_check.hpp"
#include "ssrbias/core/network_clock.hpp"
#include "ssrbias/core/network_filter_bank.hpp"
#include "ssrbias/core/pair_filter_bank.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/plot_intake.hpp"
#include "ssrbias/core/plot_screen.hpp"
#include "ssrbias/core/publication.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "ssrbias/core/transponder_delays.hpp"
#include "ssrbias/core/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssrbias {

std::int64_t Counters::plots_rejected() const {
  std::int64_t n = 0;
  for (auto v : rejected) n += v;
  return n;
}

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

const PipelineOptions& Validated(const PipelineOptions& o) {
  std::string error;
  if (!o.Validate(&error)) throw std::invalid_argument(error);
  return o;
}
}  // namespace

struct Pipeline::Impl {
  Impl(const PipelineOptions& o, std::shared_ptr<const PlaneProjection> custom)
      : options(Validated(o)),
        flat(options.network.radars),
        projection(std::move(custom)),
        ctx(options, projection ? projection.get() : &flat),
        pairs(options),
        intake(ctx),
        aircraft(ctx),
        transponders(options.transponder),
        publication(ctx),
        corrector(ctx, publication.table()),
        tally(ctx.n_radars),
        adsb(options, *ctx.projection),
        env{ctx, pairs, publication.table(), aircraft, transponders, counters, tally, &adsb},
        bank(MakeBank(env)),
        fixed(env, registry, bank.get()),
        clock(ctx),
        clock_blocks(options.estimation.block_period_s) {}

  static std::unique_ptr<BlockBank> MakeBank(const BankEnvironment& env) {
    if (env.ctx.options.estimation.UsesNetworkFilter()) return std::make_unique<NetworkFilterBank>(env);
    return std::make_unique<PairFilterBank>(env);
  }

  // ---------------------------------------------------------------- per plot
  // Every plot leaves with *out filled (the in-line guarantee): corrected and
  // estimated; corrected and kept out of estimation (the returned reason);
  // or, when its values cannot be corrected, as measured.
  Reject Process(const Plot& input, CorrectedPlot* out) {
    const Plot plot = Linked(input);
    counters.plots_in++;
    CorrectedPlot* o = out != nullptr ? out : &scratch;
    const Reject bad = intake.CheckFields(plot);
    if (bad != Reject::kNone) {
      corrector.PassThrough(plot, StatusOf(bad), o);
      return Count(bad);
    }
    switch (clock.Judge(plot.radar, plot.time_s)) {
      case NetworkClock::Verdict::kOnTime: break;
      case NetworkClock::Verdict::kJump: NewEpoch(); break;
      case NetworkClock::Verdict::kBackwards:
        CorrectOnly(plot, PlotStatus::kTimeBackwards, o);
        return Count(Reject::kTimeBackwards);
      case NetworkClock::Verdict::kOutlier:
        CorrectOnly(plot, PlotStatus::kClockOutlier, o);
        return Count(Reject::kClockOutlier);
    }
    if (intake.IsDuplicate(plot)) {
      CorrectOnly(plot, PlotStatus::kDuplicate, o);
      return Count(Reject::kDuplicate);
    }
    counters.plots_accepted++;
    AdvanceBlocks(plot.time_s);
    data_time = std::max(data_time, plot.time_s);

    const bool have_aircraft = plot.aircraft >= 0;
    if (have_aircraft) EnsureAircraft(plot.aircraft);
    const int ft = have_aircraft ? fixed.Of(plot.aircraft) : -1;
    double height = kNaN;
    Correct(plot, ft, o, &height);
    if (!have_aircraft) return Reject::kNone;

    StoredPlot cur;
    cur.radar = plot.radar;
    cur.t = plot.time_s;
    cur.range_m = plot.range_m;
    cur.azimuth_rad = plot.azimuth_rad;
    cur.height_m = height;
    if (ft >= 0) {
      fixed.AddPlot(ft, cur);
      return Reject::kNone;
    }
    if (IdentityConflict(plot, o)) return Reject::kNone;
    aircraft.Seen(plot.aircraft, plot.time_s);
    if (aircraft.TrackServes(plot.aircraft, plot.time_s)) health[plot.radar].plots_served_by_track++;
    transponders.filter().CountPlot(plot.aircraft);
    switch (screen.Judge(plot.aircraft, plot, Vec2(o->x_m, o->y_m))) {
      case PlotScreen::Verdict::kUse: break;
      case PlotScreen::Verdict::kKinematicOutlier: counters.plots_kinematic_outlier++; return Reject::kNone;
      case PlotScreen::Verdict::kSameScan: counters.plots_same_scan++; return Reject::kNone;
    }
    if (adsb_on && plot.mode_s != 0) adsb.OnPlot(plot, height);
    bank->AddPlot(plot.aircraft, cur);
    aircraft.UpdateOwnVelocity(plot.aircraft, plot, publication.table().bias[plot.radar]);
    return Reject::kNone;
  }

  Reject Shed(const Plot& input, CorrectedPlot* out) {
    const Plot plot = Linked(input);
    counters.plots_in++;
    CorrectedPlot* o = out != nullptr ? out : &scratch;
    const Reject bad = intake.CheckFields(plot);
    if (bad != Reject::kNone) {
      corrector.PassThrough(plot, StatusOf(bad), o);
      return Count(bad);
    }
    counters.plots_shed++;
    CorrectOnly(plot, PlotStatus::kShed, o);
    return Reject::kNone;
  }

  // The track that serves the plot (track_links.hpp): a plot carrying only
  // the address (or an unambiguous code) of a tracker track is that track's
  // from here on, exactly as if it carried the track number; a fixed
  // transponder's plot keeps its own identity. A linked code-only plot is
  // then judged by the identity check as its track's (rule 4's position
  // hypotheses follow the code only while it is unlinked): a second aircraft
  // squawking the code shows as a second track claiming it (TrackLinks: no
  // link for the window) or, untracked, as the track's kinematic outliers.
  Plot Linked(const Plot& in) {
    if (in.aircraft < 0 || in.identity_kind == IdentityKind::kTrack || in.identity_kind == IdentityKind::kNone)
      return in;
    // Only what the question needs: a linked plot's own identity reaches no
    // stage (their arrays, sized by the identities they saw, stay as the
    // track-number run's).
    fixed.Ensure(static_cast<std::size_t>(in.aircraft) + 1);
    if (fixed.Of(in.aircraft) >= 0) return in;
    const bool code_usable = in.identity_kind == IdentityKind::kMode3A && options.estimation.identity_check &&
                             identity.CodeUnambiguous(in.aircraft, in.mode_3a, in.time_s);
    const AircraftIndex t = aircraft.links().Serving(in, code_usable);
    if (t == in.aircraft) return in;
    Plot p = in;
    p.aircraft = t;
    p.identity_kind = IdentityKind::kTrack;
    return p;
  }

  // The identity check (identity_check.hpp): a conflicting plot leaves
  // corrected, with status identity_conflict, and goes no further.
  bool IdentityConflict(const Plot& plot, CorrectedPlot* o) {
    if (!options.estimation.identity_check) return false;
    switch (identity.Judge(plot, Vec2(o->x_m, o->y_m))) {
      case IdentityCheck::Verdict::kConsistent: return false;
      case IdentityCheck::Verdict::kSwap: counters.identity_swap++; break;
      case IdentityCheck::Verdict::kAddressTwoTracks: counters.identity_address_two_tracks++; break;
      case IdentityCheck::Verdict::kAmbiguousCode: counters.identity_ambiguous_code++; break;
    }
    counters.plots_identity_conflict++;
    o->status = PlotStatus::kIdentityConflict;
    return true;
  }

  Reject Count(Reject r) {
    counters.rejected[static_cast<int>(r)]++;
    return r;
  }

  static PlotStatus StatusOf(Reject r) {
    switch (r) {
      case Reject::kNotFinite: return PlotStatus::kNotFinite;
      case Reject::kUnknownRadar: return PlotStatus::kUnknownRadar;
      case Reject::kNegativeRange: return PlotStatus::kNegativeRange;
      case Reject::kAzimuthOutOfRange: return PlotStatus::kAzimuthOutOfRange;
      case Reject::kBeyondMaxRange: return PlotStatus::kBeyondMaxRange;
      case Reject::kTimeBackwards: return PlotStatus::kTimeBackwards;
      case Reject::kClockOutlier: return PlotStatus::kClockOutlier;
      case Reject::kDuplicate: return PlotStatus::kDuplicate;
      case Reject::kNone:
      case Reject::kCount: break;
    }
    return PlotStatus::kCorrected;
  }

  // The correction of an accepted plot: the transponder delay (a fixed
  // transponder's, or the aircraft's as the transponder stage applies it),
  // the height (Mode C if plausible and reachable, else the fallback), and
  // the current table. *height: what the estimation path uses.
  void Correct(const Plot& plot, int ft, CorrectedPlot* o, double* height) {
    double mode_c_used = kNaN;
    if (!Place(plot, ft, o, height, &mode_c_used)) {
      o->status = PlotStatus::kModeCImplausible;
      counters.mode_c_implausible++;
    }
    aircraft.RememberHeight(plot.aircraft, plot.time_s, mode_c_used);  // NaN: nothing to remember
  }

  // A plot kept out of estimation still leaves corrected with the current
  // corrections (no stage's state changes).
  void CorrectOnly(const Plot& plot, PlotStatus status, CorrectedPlot* o) {
    const AircraftIndex a = plot.aircraft;
    if (a >= 0) EnsureAircraft(a);
    double height = kNaN, mode_c_used = kNaN;
    (void)Place(plot, a >= 0 ? fixed.Of(a) : -1, o, &height, &mode_c_used);
    o->status = status;
  }

  // Both: the delay and the height a plot is corrected with, and the
  // correction. False when its Mode C was not usable (outside −15…1500 FL, or
  // no point at that height has the slant range — a gross Mode C error): the
  // fallback height placed it. *mode_c_used: the Mode C height that placed
  // it, NaN when none did.
  bool Place(const Plot& plot, int ft, CorrectedPlot* o, double* height, double* mode_c_used) {
    const AircraftIndex a = plot.aircraft;
    double b_t = 0.0;
    if (ft >= 0) {
      b_t = fixed.Delay(ft, plot.radar);
    } else if (a >= 0 && options.transponder.enabled) {
      b_t = transponders.Applied(a, [&](int pair) { return bank->PairCovariance(pair); });
    }
    const bool plausible = PlotIntake::PlausibleFlightLevel(plot.flight_level);
    const double mode_c = plausible ? FlightLevelToMetres(plot.flight_level) : kNaN;
    HeightSource source = HeightSource::kDefault;
    *height = aircraft.Height(a, plot.time_s, mode_c, &source);
    if (corrector.Apply(plot, b_t, *height, source, o) || source != HeightSource::kModeC) {
      *mode_c_used = source == HeightSource::kModeC ? mode_c : kNaN;
      return plausible;
    }
    *height = aircraft.Height(a, plot.time_s, kNaN, &source);
    (void)corrector.Apply(plot, b_t, *height, source, o);
    *mode_c_used = kNaN;
    return false;
  }

  // The network moved to a new epoch (NetworkClock): the block in progress
  // closes as at the end of data, and block counting restarts at the new time.
  void NewEpoch() {
    counters.clock_jumps++;
    Finish();
    clock_blocks.Restart();
    data_time = -std::numeric_limits<double>::infinity();
    if (keep_boundary) boundary = Capture();
  }

  void EnsureAircraft(AircraftIndex a) {
    aircraft.Ensure(a);
    const std::size_t n = aircraft.size();
    transponders.Ensure(n);
    bank->EnsureAircraft(n);
    fixed.Ensure(n);
    screen.Ensure(n);
    identity.Ensure(n);
  }

  bool OnTrack(const TrackState& t) {
    counters.tracks_in++;
    if (!aircraft.OnTrack(t)) {
      counters.tracks_rejected++;
      return false;
    }
    EnsureAircraft(t.aircraft);
    return true;
  }

  // ------------------------------------------------------------- block path
  void AdvanceBlocks(TimeS t) {
    const BlockClock::Closing c = clock_blocks.AdvanceTo(t);
    for (std::int64_t m = 0; m < c.count; ++m) FireBlock(clock_blocks.CloseTime(c.first + m), clock_blocks.period());
    // The boundary state: the closing plot has been judged by the clocks but
    // reached no other stage yet.
    if (c.count > 0 && keep_boundary) boundary = Capture();
  }

  void FireBlock(TimeS close_time, double dt) {
    const int n = ctx.n_radars;
    BlockReport report;
    report.time_s = close_time;
    report.pairs = tally.pairs;
    report.radar_reports.resize(n);
    std::vector<char> updated(n, 0);
    std::vector<Candidate> cand(n), ft_cand(n);
    adsb.Judge();  // which aircraft's ADS-B the block's groups may take
    bank->Fire(dt, &report, &updated, &cand);
    fixed.Fire(dt, &updated, &ft_cand);
    publication.Publish(cand, ft_cand, updated, tally, [&](int r) { return fixed.plots(r); }, finishing,
                        &report.radar_reports);
    // Transponder filters restart from the joint posteriors (nuisance mode).
    if (options.estimation.transponder_nuisance && options.transponder.enabled) bank->RestartTransponders(&transponders);
    aircraft.Retire(close_time, [&](AircraftIndex a) { bank->Retire(a); });
    bank->EndBlock();  // corrections and delays changed: open groups are rebuilt
    tally.Clear();
    counters.blocks++;
    report.block = counters.blocks - 1;
    report.radars = publication.table().estimate;
    for (int r = 0; r < n; ++r) {
      const RadarReport& rr = report.radar_reports[r];
      if (std::isfinite(rr.consistency)) health[r].consistency = rr.consistency;
      if (rr.jump) {
        health[r].jumps++;
        health[r].last_jump_s = close_time;
      }
    }
    reports.push_back(std::move(report));
  }

  void Finish() {
    if (!clock_blocks.started()) return;
    if (tally.pairs == 0 && tally.ft_samples == 0) return;
    // The partial block closes at the last data time.
    const TimeS start = clock_blocks.current_start();
    finishing = true;
    FireBlock(std::max(data_time, start), data_time - start);
    finishing = false;
    clock_blocks.Step();
    if (keep_boundary) boundary = Capture();
  }

  // ------------------------------------------------------------ checkpoint
  double TransponderVariance(AircraftIndex a) const {
    return transponders.filter().variance(a, [&](int pair) { return bank->PairCovariance(pair); });
  }

  // Section names; the bank's says which kind it is (a checkpoint of the
  // other kind does not fit).
  static constexpr const char* kSectionPipeline = "pipeline";
  static constexpr const char* kSectionPublication = "publication";
  static constexpr const char* kSectionAircraft = "aircraft_table";
  static constexpr const char* kSectionKinematics = "aircraft_kinematics";  // optional
  static constexpr const char* kSectionTransponders = "transponders";
  static constexpr const char* kSectionScreen = "plot_screen";
  static constexpr const char* kSectionFixed = "fixed_transponders";
  static constexpr const char* kSectionAdsb = "adsb";  // optional
  static constexpr const char* kSectionLinks = "track_links";  // optional: absent before the linking rule
  [[nodiscard]] const char* BankSection() const {
    return options.estimation.UsesNetworkFilter() ? "bank.network" : "bank.pair";
  }

  // What the state's numbers depend on besides the radars (checked on load).
  void PutConfiguration(StateOut* out) const {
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

  PipelineCheckpoint Capture() const {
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

  PipelineCheckpoint Checkpoint() const {
    if (!keep_boundary) {
      keep_boundary = true;
      return Capture();
    }
    return have_boundary() ? boundary : Capture();
  }
  [[nodiscard]] bool have_boundary() const { return !boundary.state.empty(); }

  // The full state into this (fresh) pipeline; false with *why when it
  // does not fit (this pipeline is then discarded).
  bool LoadState(const PipelineCheckpoint& cp, std::string* why) {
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
  bool ResumeEstimates(const PipelineCheckpoint& cp, std::string* error) {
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

  // Declaration order is construction order: each stage after what it reads.
  PipelineOptions options;
  FlatProjection flat;
  std::shared_ptr<const PlaneProjection> projection;  ///< null: the flat one
  PipelineContext ctx;
  RadarPairs pairs;
  AircraftRegistry registry;
  Counters counters;
  PlotIntake intake;
  AircraftTable aircraft;
  PlotScreen screen{ctx, aircraft};
  IdentityCheck identity{options.estimation.identity_window_s};
  TransponderDelays transponders;
  Publication publication;
  Corrector corrector;
  BlockTally tally;
  AdsbStage adsb;
  const bool adsb_on = options.adsb.enabled;  ///< the run's switch (AdsbOptions::enabled), never the data
  BankEnvironment env;
  std::unique_ptr<BlockBank> bank;
  FixedTransponderStage fixed;
  NetworkClock clock;
  BlockClock clock_blocks;
  TimeS data_time = -std::numeric_limits<double>::infinity();  ///< latest accepted plot time (segment)
  bool finishing = false;  ///< FireBlock called by Finish() for the partial last block
  std::vector<BlockReport> reports;  ///< fired, not yet taken
  std::vector<RadarHealth> health = std::vector<RadarHealth>(static_cast<std::size_t>(ctx.n_radars));
  mutable bool keep_boundary = false;  ///< Checkpoint() was called: keep the boundary state
  PipelineCheckpoint boundary;         ///< the state at the last block boundary
  bool full_state = false;             ///< the last Resume restored the full state
  std::string resume_note;             ///< why it did not
  CorrectedPlot scratch;             ///< the corrected plot when the caller wants none
};

Pipeline::Pipeline(const PipelineOptions& options) : impl_(std::make_unique<Impl>(options, nullptr)) {}
Pipeline::Pipeline(const PipelineOptions& options, std::shared_ptr<const PlaneProjection> projection)
    : impl_(std::make_unique<Impl>(options, std::move(projection))) {}
Pipeline::~Pipeline() = default;

Reject Pipeline::Process(const Plot& plot, CorrectedPlot* out) { return impl_->Process(plot, out); }
Reject Pipeline::Shed(const Plot& plot, CorrectedPlot* out) { return impl_->Shed(plot, out); }
AdsbTracks::Add Pipeline::OnAdsb(const AdsbReport& report) { return impl_->adsb.OnReport(report); }
const AdsbStage& Pipeline::adsb() const { return impl_->adsb; }
void Pipeline::JudgeAdsb() {
  impl_->adsb.DrainAll();
  impl_->adsb.Judge();
}
bool Pipeline::OnTrack(const TrackState& track) { return impl_->OnTrack(track); }
TimeS Pipeline::TrackHorizon(const Plot& plot) const { return impl_->clock.TrackHorizon(plot.time_s); }
void Pipeline::Finish() { impl_->Finish(); }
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
std::vector<BlockReport> Pipeline::TakeReports() {
  std::vector<BlockReport> out;
  if (!impl_->reports.empty()) out.swap(impl_->reports);
  return out;
}
bool Pipeline::has_reports() const { return !impl_->reports.empty(); }
const PipelineOptions& Pipeline::options() const { return impl_->options; }
AircraftRegistry& Pipeline::aircraft() { return impl_->registry; }
const AircraftRegistry& Pipeline::aircraft() const { return impl_->registry; }
const Counters& Pipeline::counters() const { return impl_->counters; }
const RadarEstimate& Pipeline::radar_estimate(RadarIndex r) const { return impl_->publication.table().estimate[r]; }
const std::vector<RadarHealth>& Pipeline::radar_health() const { return impl_->health; }
std::int64_t Pipeline::blocks_fired() const { return impl_->counters.blocks; }

TransponderEstimate Pipeline::transponder(AircraftIndex a) const {
  TransponderEstimate t;
  const TransponderFilter& tf = impl_->transponders.filter();
  if (a < 0 || static_cast<std::size_t>(a) >= tf.size()) return t;
  t.plots = tf.plots(a);
  t.updates = tf.updates(a);
  if (t.updates == 0) return t;
  t.bias_m = tf.bias(a);
  t.sigma_m = std::sqrt(impl_->TransponderVariance(a));
  return t;
}

}  // namespace ssrbias
