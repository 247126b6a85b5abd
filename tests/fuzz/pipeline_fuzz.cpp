// libFuzzer harness of the whole per-plot pipeline (core::Pipeline), fed from
// bytes: a three-radar network fixed here (two bytes choose the estimator,
// scheme, coupling, pair selection, block period, projection flat / WGS-84,
// a fixed transponder…), then a stream of records decoded from the bytes —
// plots measured from seven simulated aircraft with biases and noise (so that
// pairs pass the gates and blocks estimate), raw plots with any value (NaN,
// ±inf, huge times, out-of-range radars, ranges, azimuths, Mode C), tracks
// with any velocity, manoeuvres, clock jumps, duplicates — through
// Process / TrackHorizon / OnTrack / TakeReports / Finish.
//
// The in-line invariant (docs/design.md "Data flow"), checked for every plot:
//  - it leaves exactly once: *out is written, with the input plot unchanged
//    and a status;
//  - its position is finite whenever its input position is (a known radar,
//    finite range ≥ 0, finite azimuth), and a plot that leaves corrected has
//    finite corrected range, azimuth and transponder delay;
// and for the estimation path: every published estimate and covariance is
// finite; the counters add up (plots_in = accepted + rejected).
#include "fuzz_util.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/geo/wgs84_projection.hpp"

#include <array>
#include <cfenv>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

namespace {

using namespace ssrbias;
using fuzz::Require;

constexpr int kRadars = 3;
constexpr int kAircraft = 7;  // simulated; index kAircraft is the fixed transponder
const char* const kFixedIdentity = "mode_s:FFFFF0";

struct Setup {
  PipelineOptions options;
  std::shared_ptr<const PlaneProjection> projection;  // null: the core's flat one
  std::shared_ptr<const PlaneProjection> measure;     // what the simulated plots are measured with
  bool fixed = false;
};

// Two bytes of configuration; false when the core refuses the combination.
bool MakeSetup(std::uint8_t a, std::uint8_t b, Setup* s) {
  PipelineOptions& o = s->options;
  const double xy[kRadars][2] = {{0.0, 0.0}, {120e3, 0.0}, {60e3, 90e3}};
  const double ll[kRadars][2] = {{40.0, -3.5}, {40.0, -2.1}, {40.8, -2.8}};
  const bool wgs84 = (a & 0x40) != 0;
  for (int r = 0; r < kRadars; ++r) {
    RadarSite site;
    site.id = "R" + std::to_string(r + 1);
    site.sac = 25;
    site.sic = r + 1;
    site.x_m = xy[r][0];
    site.y_m = xy[r][1];
    if (wgs84) {
      site.lat_deg = ll[r][0];
      site.lon_deg = ll[r][1];
      site.alt_m = 600.0 + 100.0 * r;
    }
    o.network.radars.push_back(site);
  }
  s->fixed = (a & 0x80) != 0;
  if (s->fixed) {
    FixedTransponderSite f;
    f.id = "FT1";
    f.identity = kFixedIdentity;
    f.x_m = 50e3;
    f.y_m = 30e3;
    f.height_m = 800.0;
    f.delay_m = 15.0;
    f.sigma_delay_m = 1.0;
    o.network.fixed_transponders.push_back(f);
  }
  EstimationOptions& e = o.estimation;
  constexpr Estimator kEstimators[] = {Estimator::kLse, Estimator::kMse, Estimator::kEkf, Estimator::kMse};
  e.estimator = kEstimators[a & 3];
  e.scheme = 1 + ((a >> 2) & 3);
  e.coupling = (a & 0x10) ? Coupling::kPair : Coupling::kAuto;
  o.transponder.enabled = (a & 0x20) != 0;
  constexpr double kPeriods[] = {1.0, 5.0, 10.0, 60.0};
  e.block_period_s = kPeriods[b & 3];
  constexpr int kMinPairs[] = {1, 2, 5, 10};
  e.min_pairs_per_block = kMinPairs[(b >> 2) & 3];
  constexpr PairSelection kPairs[] = {PairSelection::kAll, PairSelection::kDisjoint, PairSelection::kAdjacent,
                                      PairSelection::kAll};
  e.pairs = kPairs[(b >> 4) & 3];
  if (b & 0x40) e.fixed_transponder_mode = FixedTransponderMode::kDistributed;
  if (b & 0x80) {
    e.process_noise_range_bias_m = 0.1;
    e.process_noise_azimuth_deg = 1e-4;
    e.ekf_plant_noise_range_bias_m = 0.01;
    e.transponder_nuisance = false;
  }
  std::string error;
  if (!o.Validate(&error)) return false;
  if (wgs84) {
    geo::Wgs84Options w;
    w.origin_lat_deg = 40.3;
    w.origin_lon_deg = -2.8;
    std::vector<geo::GeodeticSite> fixed;
    if (s->fixed) fixed.push_back({40.2, -2.9});
    s->projection = geo::PrepareWgs84Network(&o.network, fixed, w);
    s->measure = s->projection;
  } else {
    s->measure = std::make_shared<const FlatProjection>(o.network.radars);
  }
  return true;
}

// The simulated traffic: true positions, velocities, Mode C, delays.
struct Traffic {
  std::array<Vec2, kAircraft + 1> p;
  std::array<Vec2, kAircraft + 1> v;
  std::array<double, kAircraft + 1> fl;
  std::array<double, kAircraft + 1> delay_m;
  explicit Traffic(const Setup& s) {
    for (int k = 0; k < kAircraft; ++k) {
      p[k] = Vec2(-20e3 + 25e3 * k, 40e3 - 8e3 * k);
      v[k] = Vec2(180.0 - 40.0 * k, 60.0 * (k % 3) - 60.0);
      fl[k] = 120.0 + 40.0 * k;
      delay_m[k] = 10.0 * (k - 3);
    }
    p[kAircraft] = s.fixed ? Vec2(s.options.network.fixed_transponders[0].x_m,
                                  s.options.network.fixed_transponders[0].y_m)
                           : Vec2(0.0, 50e3);
    v[kAircraft] = Vec2::Zero();
    fl[kAircraft] = 800.0 / 0.3048 / 100.0;
    delay_m[kAircraft] = 15.0;
  }
  void Advance(double dt) {
    if (!(std::fabs(dt) <= 3600.0)) return;  // a wild clock does not fly the aircraft
    for (int k = 0; k < kAircraft; ++k) p[k] += v[k] * dt;
  }
};

constexpr double kBiasR[kRadars] = {80.0, -40.0, 25.0};
constexpr double kBiasK[kRadars] = {2e-4, -1e-4, 5e-5};
constexpr double kBiasAz[kRadars] = {0.03 * kDegToRad, -0.02 * kDegToRad, 0.05 * kDegToRad};

class Harness {
 public:
  Harness(const Setup& s, fuzz::Bytes* in)
      : setup_(s), pipeline_(s.options, s.projection), traffic_(s), in_(*in) {
    for (int k = 0; k < kAircraft; ++k) ids_[k] = pipeline_.aircraft().Intern("mode_s:A0000" + std::to_string(k));
    ids_[kAircraft] = pipeline_.aircraft().Intern(kFixedIdentity);
  }

  void Run() {
    while (!in_.empty()) {
      const std::uint8_t tag = in_.U8();
      const int arg = tag >> 3;
      switch (tag & 7) {
        case 0:
        case 1:
        case 2: SimulatedPlot(arg); break;
        case 3: RawPlot(arg); break;
        case 4: Track(arg); break;
        case 5: Manoeuvre(arg); break;
        case 6: ClockJump(arg); break;
        case 7: if (have_last_) Process(last_); break;
      }
    }
    pipeline_.Finish();
    TakeReports();
    const Counters& c = pipeline_.counters();
    Require(static_cast<std::uint64_t>(c.plots_in) == processed_, "every plot counted in");
    Require(c.plots_in == c.plots_accepted + c.plots_rejected(), "plots_in = accepted + rejected");
  }

 private:
  AircraftIndex Aircraft(int k) const { return k < 0 ? kNoAircraft : ids_[k]; }

  void SimulatedPlot(int arg) {
    int k = arg & 7;
    if (k == kAircraft && !setup_.fixed && (arg & 8)) k = -1;  // sometimes a plot without identity
    const RadarIndex r = in_.U8() % kRadars;
    const double dt = in_.U8() * 0.02;
    traffic_.Advance(dt);
    t_ += dt;
    const int kk = k < 0 ? 0 : k;
    double range = 0.0, az = 0.0;
    const double height = traffic_.fl[kk] * 30.48;
    setup_.measure->Measure(r, traffic_.p[kk], height, &range, &az);
    Plot p;
    p.time_s = t_;
    p.radar = r;
    p.range_m = (1.0 + kBiasK[r]) * range + kBiasR[r] + traffic_.delay_m[kk] + in_.I8() * 2.0;
    p.azimuth_rad = std::remainder(az + kBiasAz[r] + in_.I8() * 1e-5, 2.0 * kPi);
    if (p.azimuth_rad < 0.0) p.azimuth_rad += 2.0 * kPi;
    if (p.azimuth_rad >= 2.0 * kPi) p.azimuth_rad = 0.0;
    p.aircraft = Aircraft(k);
    p.flight_level = (arg & 16) ? kNaN : traffic_.fl[kk];
    Process(p);
  }

  double Value(int how, double plausible) {
    switch (how & 3) {
      case 0: return plausible;
      case 1: return in_.Special();
      case 2: return in_.Raw();
      default: return plausible * (1.0 + in_.I8() * 0.01);
    }
  }

  void RawPlot(int arg) {
    const std::uint8_t how = in_.U8();
    Plot p;
    p.radar = static_cast<RadarIndex>(in_.I8() % (kRadars + 2));
    p.time_s = Value(how, t_ + in_.I16() * 0.01);
    p.range_m = Value(how >> 2, in_.U16() * 10.0);
    p.azimuth_rad = Value(how >> 4, in_.U16() * (2.0 * kPi / 65536.0));
    p.flight_level = Value(how >> 6, in_.I16() * 0.1);
    const int k = static_cast<int>(arg % (kAircraft + 2)) - 1;
    p.aircraft = Aircraft(k);
    Process(p);
  }

  void Track(int arg) {
    const int k = arg & 7;
    const std::uint8_t how = in_.U8();
    TrackState s;
    s.aircraft = Aircraft(k);
    s.time_s = Value(how, t_ + in_.I8() * 0.1);
    s.vx_mps = Value(how >> 2, traffic_.v[k].x() + in_.I8() * 0.1);
    s.vy_mps = Value(how >> 4, traffic_.v[k].y() + in_.I8() * 0.1);
    if (trace_) std::fprintf(stderr, "track t=%.17g aircraft=%d v=(%.17g, %.17g)\n", s.time_s, s.aircraft, s.vx_mps, s.vy_mps);
    (void)pipeline_.OnTrack(s);  // a refusal is counted; nothing to check but survival
  }

  void Manoeuvre(int arg) {
    const int k = arg % kAircraft;
    const double vx = in_.I8() * 2.5;  // two statements: the bytes' order is fixed
    const double vy = in_.I8() * 2.5;
    traffic_.v[k] = Vec2(vx, vy);
  }

  void ClockJump(int arg) {
    switch (arg & 3) {
      case 0: t_ += in_.I16() * 1.0; break;     // a gap or a step back, seconds to hours
      case 1: t_ = in_.Special(); break;        // the whole feed on a wild clock
      case 2: t_ = in_.Raw(); break;
      default: t_ += 86400.0 * in_.I8(); break;  // days
    }
  }

  void Process(const Plot& in) {
    Plot p = in;
    p.seq = processed_;
    last_ = p;
    have_last_ = true;
    const TimeS horizon = pipeline_.TrackHorizon(p);
    Require(!std::isnan(horizon), "the track horizon is a time");
    if (trace_)
      std::fprintf(stderr, "plot %llu t=%.17g radar=%d range=%.17g az=%.17g fl=%.17g aircraft=%d\n",
                   static_cast<unsigned long long>(p.seq), p.time_s, p.radar, p.range_m, p.azimuth_rad,
                   p.flight_level, p.aircraft);
    CorrectedPlot c;
    c.plot.seq = ~std::uint64_t{0};
    c.status = PlotStatus::kCount;
    (void)pipeline_.Process(p, &c);
    ++processed_;
    if (trace_) {
      for (RadarIndex r = 0; r < kRadars; ++r) {
        const RadarEstimate& e = pipeline_.radar_estimate(r);
        std::fprintf(stderr, "  radar %d: %s %.6g %.6g %.6g\n", r, ToString(e.status), e.bias.range_bias_m,
                     e.bias.range_gain, e.bias.azimuth_bias_rad);
      }
      for (int k = 0; k <= kAircraft; ++k)
        std::fprintf(stderr, "  delay %d: %.6g sigma %.6g\n", k, pipeline_.transponder(ids_[k]).bias_m,
                     pipeline_.transponder(ids_[k]).sigma_m);
    }
    Require(c.status < PlotStatus::kCount, "the plot leaves with a status");
    Require(std::memcmp(&c.plot.time_s, &p.time_s, sizeof p.time_s) == 0 && c.plot.seq == p.seq &&
                c.plot.radar == p.radar && c.plot.aircraft == p.aircraft &&
                std::memcmp(&c.plot.range_m, &p.range_m, sizeof p.range_m) == 0 &&
                std::memcmp(&c.plot.azimuth_rad, &p.azimuth_rad, sizeof p.azimuth_rad) == 0,
            "the plot leaves unchanged, once");
    const bool placeable = p.radar >= 0 && p.radar < kRadars && std::isfinite(p.range_m) && p.range_m >= 0.0 &&
                           std::isfinite(p.azimuth_rad);
    if (placeable || IsCorrected(c.status)) {
      if (!(std::isfinite(c.x_m) && std::isfinite(c.y_m)))
        std::fprintf(stderr,
                     "plot %llu t=%.17g radar=%d range=%.17g az=%.17g fl=%.17g aircraft=%d -> status %s "
                     "range=%.17g az=%.17g b=%.17g height=%s x=%g y=%g\n",
                     static_cast<unsigned long long>(p.seq), p.time_s, p.radar, p.range_m, p.azimuth_rad,
                     p.flight_level, p.aircraft, ToString(c.status), c.range_corrected_m, c.azimuth_corrected_rad,
                     c.transponder_bias_m, ToString(c.height_source), c.x_m, c.y_m);
      Require(std::isfinite(c.x_m) && std::isfinite(c.y_m), "a finite plot leaves with a finite position");
    }
    if (IsCorrected(c.status))
      Require(std::isfinite(c.range_corrected_m) && std::isfinite(c.azimuth_corrected_rad) &&
                  std::isfinite(c.transponder_bias_m),
              "a corrected plot is finite");
    TakeReports();
  }

  void TakeReports() {
    for (const BlockReport& b : pipeline_.TakeReports()) {
      Require(b.radars.size() == kRadars, "a report per radar");
      if (trace_)
        for (const RadarEstimate& e : b.radars)
          std::fprintf(stderr, "block %lld: %s %.17g %.17g %.17g\n", static_cast<long long>(b.block),
                       ToString(e.status), e.bias.range_bias_m, e.bias.range_gain, e.bias.azimuth_bias_rad);
      for (const RadarEstimate& e : b.radars)
        Require(e.bias.vec().allFinite() && e.covariance.allFinite(), "published estimates are finite");
    }
  }

  const Setup& setup_;
  Pipeline pipeline_;
  Traffic traffic_;
  fuzz::Bytes& in_;
  std::array<AircraftIndex, kAircraft + 1> ids_{};
  double t_ = 36000.0;
  std::uint64_t processed_ = 0;
  Plot last_;
  bool have_last_ = false;
  const bool trace_ = std::getenv("SSRBIAS_FUZZ_TRACE") != nullptr;  // every record on stderr
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const std::uint8_t a = in.U8();
  const std::uint8_t b = in.U8();
  Setup setup;
  if (!MakeSetup(a, b, &setup)) return 0;
  // Debugging a finding: SSRBIAS_FUZZ_FPE=1 traps the first NaN or division by zero.
  if (std::getenv("SSRBIAS_FUZZ_FPE") != nullptr) feenableexcept(FE_INVALID | FE_DIVBYZERO);
  Harness h(setup, &in);
  h.Run();
  return 0;
}
