// The pipeline facade (pipeline.hpp): composes the stages in the order of
// docs/design.md's data flow and runs the block path when the block clock says so.
// Reference: the paper (types.hpp) §3–§7; the stages cite their equations.
// The checkpoint (save, load, resume) is in pipeline_checkpoint.cpp.
#include "ssrbias/core/pipeline.hpp"

#include "pipeline_impl.hpp"
#include "ssrbias/core/network_filter_bank.hpp"
#include "ssrbias/core/pair_filter_bank.hpp"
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
const PipelineOptions& Validated(const PipelineOptions& o) {
  std::string error;
  if (!o.Validate(&error)) throw std::invalid_argument(error);
  return o;
}
}  // namespace

Pipeline::Impl::Impl(const PipelineOptions& o, std::shared_ptr<const PlaneProjection> custom)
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

std::unique_ptr<BlockBank> Pipeline::Impl::MakeBank(const BankEnvironment& env) {
  if (env.ctx.options.estimation.UsesNetworkFilter()) return std::make_unique<NetworkFilterBank>(env);
  return std::make_unique<PairFilterBank>(env);
}

// ---------------------------------------------------------------- per plot
// Every plot leaves with *out filled (the in-line guarantee): corrected and
// estimated; corrected and kept out of estimation (the returned reason);
// or, when its values cannot be corrected, as measured.
Reject Pipeline::Impl::Process(const Plot& input, CorrectedPlot* out) {
  const Plot plot = Linked(input);
  CorrectedPlot* o = out != nullptr ? out : &scratch;
  if (const Reject bad = Admit(plot, o); bad != Reject::kNone) return bad;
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

Reject Pipeline::Impl::Shed(const Plot& input, CorrectedPlot* out) {
  const Plot plot = Linked(input);
  CorrectedPlot* o = out != nullptr ? out : &scratch;
  if (const Reject bad = Admit(plot, o); bad != Reject::kNone) return bad;
  counters.plots_shed++;
  CorrectOnly(plot, PlotStatus::kShed, o);
  return Reject::kNone;
}

// Every plot in is counted; one whose fields the intake refuses leaves as
// measured with the reason (counted).
Reject Pipeline::Impl::Admit(const Plot& plot, CorrectedPlot* o) {
  counters.plots_in++;
  const Reject bad = intake.CheckFields(plot);
  if (bad != Reject::kNone) {
    corrector.PassThrough(plot, StatusOf(bad), o);
    return Count(bad);
  }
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
Plot Pipeline::Impl::Linked(const Plot& in) {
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
bool Pipeline::Impl::IdentityConflict(const Plot& plot, CorrectedPlot* o) {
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

Reject Pipeline::Impl::Count(Reject r) {
  counters.rejected[static_cast<int>(r)]++;
  return r;
}

PlotStatus Pipeline::Impl::StatusOf(Reject r) {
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
void Pipeline::Impl::Correct(const Plot& plot, int ft, CorrectedPlot* o, double* height) {
  double mode_c_used = kNaN;
  if (!Place(plot, ft, o, height, &mode_c_used)) {
    o->status = PlotStatus::kModeCImplausible;
    counters.mode_c_implausible++;
  }
  aircraft.RememberHeight(plot.aircraft, plot.time_s, mode_c_used);  // NaN: nothing to remember
}

// A plot kept out of estimation still leaves corrected with the current
// corrections (no stage's state changes).
void Pipeline::Impl::CorrectOnly(const Plot& plot, PlotStatus status, CorrectedPlot* o) {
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
bool Pipeline::Impl::Place(const Plot& plot, int ft, CorrectedPlot* o, double* height, double* mode_c_used) {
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
void Pipeline::Impl::NewEpoch() {
  counters.clock_jumps++;
  Finish();
  clock_blocks.Restart();
  data_time = -std::numeric_limits<double>::infinity();
  if (keep_boundary) boundary = Capture();
}

void Pipeline::Impl::EnsureAircraft(AircraftIndex a) {
  aircraft.Ensure(a);
  const std::size_t n = aircraft.size();
  transponders.Ensure(n);
  bank->EnsureAircraft(n);
  fixed.Ensure(n);
  screen.Ensure(n);
  identity.Ensure(n);
}

bool Pipeline::Impl::OnTrack(const TrackState& t) {
  counters.tracks_in++;
  if (!aircraft.OnTrack(t)) {
    counters.tracks_rejected++;
    return false;
  }
  EnsureAircraft(t.aircraft);
  return true;
}

// ------------------------------------------------------------- block path
void Pipeline::Impl::AdvanceBlocks(TimeS t) {
  const BlockClock::Closing c = clock_blocks.AdvanceTo(t);
  for (std::int64_t m = 0; m < c.count; ++m) FireBlock(clock_blocks.CloseTime(c.first + m), clock_blocks.period());
  // The boundary state: the closing plot has been judged by the clocks but
  // reached no other stage yet.
  if (c.count > 0 && keep_boundary) boundary = Capture();
}

void Pipeline::Impl::FireBlock(TimeS close_time, double dt) {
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

void Pipeline::Impl::Finish() {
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

double Pipeline::Impl::TransponderVariance(AircraftIndex a) const {
  return transponders.filter().variance(a, [&](int pair) { return bank->PairCovariance(pair); });
}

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
