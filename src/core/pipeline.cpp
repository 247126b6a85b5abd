// The per-plot pipeline and the block path (DESIGN "Data flow"); paper §3–§7.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/combination.hpp"
#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/pair_filter.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/transponder_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssrbias {

namespace {
constexpr int kMaxRadarsPerAircraft = 8;  // most recent plot kept per radar
constexpr int kMaxPairsPerAircraft = 16;
constexpr double kTrackMaxAgeS = 30.0;     // older track velocities are not used
constexpr std::int64_t kMaxEmptyBlocks = 10000;  // a larger time jump restarts block counting
constexpr double kDiffuse = 1e-6;                // filter prior information = configured × this
}  // namespace

std::int64_t Counters::plots_rejected() const {
  std::int64_t n = 0;
  for (auto v : rejected) n += v;
  return n;
}

struct Pipeline::Impl {
  struct StoredPlot {
    RadarIndex radar = -1;
    TimeS t = 0.0;
    double range_m = 0.0, azimuth_rad = 0.0, height_m = kNaN;
    std::uint64_t used = 0;  ///< bit k: already paired with radar k
  };
  struct PairSlotRef {
    int pair = -1;
    int slot = -1;
  };
  struct Aircraft {
    bool active = false;
    TimeS last_seen = -std::numeric_limits<double>::infinity();
    std::array<StoredPlot, kMaxRadarsPerAircraft> last{};
    int n_last = 0;
    // tracker velocity
    bool has_track = false;
    TimeS track_t = 0.0;
    Vec2 track_v = Vec2::Zero();
    // acceleration from successive track velocities (turns)
    bool has_accel = false;
    Vec2 track_a = Vec2::Zero();
    double track_a_var = 0.0;
    // own velocity estimate: constant-velocity Kalman filter per axis
    bool kf_init = false;
    TimeS kf_t = 0.0;
    Vec2 kf_p = Vec2::Zero(), kf_v = Vec2::Zero();
    std::array<Mat2, 2> kf_P{Mat2::Zero(), Mat2::Zero()};  // per axis [pos, vel]
    int kf_n = 0;
    std::array<PairSlotRef, kMaxPairsPerAircraft> slots{};
    int n_slots = 0;
  };
  /// A measurement pair as received, kept only during a pair's first
  /// observable block (bootstrap, see FireBlock).
  struct RawPair {
    StoredPlot a, b;  ///< plots of radar i and radar j
    Vec2 v;
    double var_v;
    int slot;
  };
  struct Pair {
    RadarIndex i, j;
    bool for_i = true, for_j = true;  ///< contributes to the combination of radar i / j
    double max_gap_s;
    PairFilter filter;
    BlockAccumulator acc;
    SequentialEkf ekf;
    int block_pairs = 0;
    bool ekf_ready = false;
    std::vector<RawPair> bootstrap;  ///< until the filter has its first estimate
    Pair(RadarIndex a, RadarIndex b, double gap, const Mat6& prior, double slot_prior, BlockAccumulator::Mode m)
        : i(a), j(b), max_gap_s(gap), filter(a, b, prior, slot_prior), acc(m) {}
  };
  struct Radar {
    TimeS last_time = -std::numeric_limits<double>::infinity();
    RadarBias bias;  ///< current correction (combined estimate)
    RadarEstimate estimate;
    bool ever_estimated = false;
  };

  explicit Impl(const PipelineOptions& o)
      : options(o), flat(o.network.radars), projection(&flat), transponder(o.transponder.prior_sigma_m) {
    std::string error;
    if (!o.Validate(&error)) throw std::invalid_argument(error);
    const auto& e = o.estimation;
    const int n = static_cast<int>(o.network.radars.size());
    radars.resize(n);
    pair_index.assign(static_cast<std::size_t>(n) * n, -1);
    // The filters start diffuse (σ ×1000 of the configured prior): the prior
    // must not pull the estimate; the configured σ sizes the χ² gate until a
    // pair has its first estimate.
    gate_prior_info = PairPriorInformation(e);
    prior_info = gate_prior_info * kDiffuse;
    InvertSpd(gate_prior_info, &gate_prior_cov);
    slot_prior_info = 1.0 / (e.transponder_prior_sigma_m * e.transponder_prior_sigma_m);
    const double ta = e.process_noise_azimuth_deg * kDegToRad;
    q_per_s << e.process_noise_range_bias_m * e.process_noise_range_bias_m,
        e.process_noise_range_gain * e.process_noise_range_gain, ta * ta,
        e.process_noise_range_bias_m * e.process_noise_range_bias_m,
        e.process_noise_range_gain * e.process_noise_range_gain, ta * ta;
    plant = EkfPlantNoise(e);
    BuildPairs();
    for (auto& r : radars) {
      r.estimate.covariance = Mat3::Zero();
      r.estimate.status = EstimateStatus::kNoEstimate;
    }
  }

  // Paper §5: which radar pairs are formed.
  void BuildPairs() {
    const auto& rs = options.network.radars;
    const int n = static_cast<int>(rs.size());
    auto overlap = [&](int a, int b) {
      const double d = std::hypot(rs[a].x_m - rs[b].x_m, rs[a].y_m - rs[b].y_m);
      return d < rs[a].max_range_m + rs[b].max_range_m;
    };
    auto add = [&](int a, int b, bool fa, bool fb) {
      if (a > b) {
        std::swap(a, b);
        std::swap(fa, fb);
      }
      int& idx = pair_index[a * n + b];
      if (idx >= 0) {
        pairs[idx]->for_i = pairs[idx]->for_i || fa;
        pairs[idx]->for_j = pairs[idx]->for_j || fb;
        return;
      }
      const double gap = options.estimation.pair_max_gap_s > 0
                             ? options.estimation.pair_max_gap_s
                             : std::max(rs[a].scan_period_s, rs[b].scan_period_s);
      const auto mode = options.estimation.estimator == Estimator::kLse ? BlockAccumulator::Mode::kUnweighted
                                                                       : BlockAccumulator::Mode::kWeighted;
      pairs.push_back(std::make_unique<Pair>(a, b, gap, prior_info, slot_prior_info, mode));
      pairs.back()->for_i = fa;
      pairs.back()->for_j = fb;
      idx = static_cast<int>(pairs.size()) - 1;
      pair_index[b * n + a] = idx;
    };
    switch (options.estimation.pairs) {
      case PairSelection::kAll:
        for (int a = 0; a < n; ++a)
          for (int b = a + 1; b < n; ++b)
            if (overlap(a, b)) add(a, b, true, true);
        break;
      case PairSelection::kDisjoint: {
        // Greedy: closest unpaired radars first (most overlapped coverage).
        std::vector<char> taken(n, 0);
        for (int a = 0; a < n; ++a) {
          if (taken[a]) continue;
          int best = -1;
          double bd = 0;
          for (int b = 0; b < n; ++b) {
            if (b == a || taken[b] || !overlap(a, b)) continue;
            const double d = std::hypot(rs[a].x_m - rs[b].x_m, rs[a].y_m - rs[b].y_m);
            if (best < 0 || d < bd) best = b, bd = d;
          }
          if (best >= 0) {
            taken[a] = taken[best] = 1;
            add(a, best, true, true);
          }
        }
        break;
      }
      case PairSelection::kAdjacent:
        // Each radar with its nearest neighbour; that pair estimates the first one.
        for (int a = 0; a < n; ++a) {
          int best = -1;
          double bd = 0;
          for (int b = 0; b < n; ++b) {
            if (b == a || !overlap(a, b)) continue;
            const double d = std::hypot(rs[a].x_m - rs[b].x_m, rs[a].y_m - rs[b].y_m);
            if (best < 0 || d < bd) best = b, bd = d;
          }
          if (best >= 0) add(a, best, true, false);
        }
        break;
    }
  }

  // ---------------------------------------------------------------- per plot
  Reject Validate(const Plot& p) const {
    if (p.radar < 0 || p.radar >= static_cast<RadarIndex>(radars.size())) return Reject::kUnknownRadar;
    if (!std::isfinite(p.time_s) || !std::isfinite(p.range_m) || !std::isfinite(p.azimuth_rad))
      return Reject::kNotFinite;
    if (p.range_m < 0.0) return Reject::kNegativeRange;
    if (p.azimuth_rad < 0.0 || p.azimuth_rad >= 2.0 * kPi) return Reject::kAzimuthOutOfRange;
    if (p.range_m > 2.0 * options.network.radars[p.radar].max_range_m) return Reject::kBeyondMaxRange;
    if (p.time_s < radars[p.radar].last_time) return Reject::kTimeBackwards;
    return Reject::kNone;
  }

  Reject Process(const Plot& plot, CorrectedPlot* out) {
    counters.plots_in++;
    const Reject r = Validate(plot);
    if (r != Reject::kNone) {
      counters.rejected[static_cast<int>(r)]++;
      return r;
    }
    counters.plots_accepted++;
    AdvanceBlocks(plot.time_s);
    radars[plot.radar].last_time = plot.time_s;
    data_time = std::max(data_time, plot.time_s);

    const RadarSite& site = options.network.radars[plot.radar];
    const bool have_aircraft = plot.aircraft >= 0;
    if (have_aircraft) EnsureAircraft(plot.aircraft);
    const double b_t = have_aircraft && options.transponder.enabled ? AppliedTransponder(plot.aircraft) : 0.0;
    const double height = HeightOf(plot);
    if (out != nullptr) {
      out->plot = plot;
      CorrectMeasurement(plot.range_m, plot.azimuth_rad, radars[plot.radar].bias, b_t,
                         &out->range_corrected_m, &out->azimuth_corrected_rad);
      const Projected P = projection->Project(plot.radar, out->range_corrected_m, out->azimuth_corrected_rad, height);
      out->x_m = P.p.x();
      out->y_m = P.p.y();
      out->transponder_bias_m = b_t;
    }
    if (!have_aircraft) return Reject::kNone;

    Aircraft& ac = aircraft_state[plot.aircraft];
    ac.active = true;
    ac.last_seen = plot.time_s;
    transponder.CountPlot(plot.aircraft);

    StoredPlot cur;
    cur.radar = plot.radar;
    cur.t = plot.time_s;
    cur.range_m = plot.range_m;
    cur.azimuth_rad = plot.azimuth_rad;
    cur.height_m = height;

    // Pair with the most recent plot of every other radar (DESIGN "pair builder").
    for (int k = 0; k < ac.n_last; ++k) {
      StoredPlot& q = ac.last[k];
      if (q.radar == plot.radar) continue;
      const int pi = pair_index[q.radar * static_cast<int>(radars.size()) + plot.radar];
      if (pi < 0) continue;
      Pair& pr = *pairs[pi];
      if (std::abs(plot.time_s - q.t) > pr.max_gap_s) continue;
      if (q.used & (1ull << plot.radar)) continue;  // one use per radar pair (eq. 32)
      Vec2 v = Vec2::Zero();
      double var_v = 0.0;
      if (!Velocity(ac, 0.5 * (plot.time_s + q.t), &v, &var_v)) {
        counters_pairs_no_velocity++;
        continue;
      }
      const bool cur_is_i = plot.radar == pr.i;
      const StoredPlot& pi_plot = cur_is_i ? cur : q;
      const StoredPlot& pj_plot = cur_is_i ? q : cur;
      const int slot = SlotOf(ac, plot.aircraft, pi);
      PairSample s;
      double b_lin = 0.0;
      const bool nuisance = options.estimation.transponder_nuisance && slot >= 0;
      b_lin = nuisance ? pr.filter.slot_bias(slot) : 0.0;
      BuildSample(pr, radars[pr.i].bias, radars[pr.j].bias, b_lin, pi_plot, pj_plot, v, var_v, slot, &s);
      if (!Gate(pr, s, slot)) {
        counters.pairs_gated++;
        continue;
      }
      q.used |= 1ull << plot.radar;
      cur.used |= 1ull << q.radar;
      if (!options.estimation.transponder_nuisance) s.slot = -1;
      Accumulate(pr, s);
      if (!pr.filter.initialised() && options.estimation.bootstrap_iterations > 0)
        pr.bootstrap.push_back({pi_plot, pj_plot, v, var_v, s.slot});
      counters.pairs++;
      pr.block_pairs++;
      block_pairs++;
      if (options.transponder.enabled) transponder.Update(plot.aircraft, pi, s, b_lin);
    }
    UpdateOwnVelocity(ac, plot, site);
    Store(ac, cur);
    return Reject::kNone;
  }

  double HeightOf(const Plot& p) const {
    return std::isfinite(p.flight_level) ? p.flight_level * 30.48 : kNaN;  // FL → ft·100 → m (pressure height)
  }

  double AppliedTransponder(AircraftIndex a) const {
    if (transponder.updates(a) == 0 && !transponder_restarted[a]) return 0.0;
    if (options.transponder.apply_below_sigma_m < 1e9) {
      const double var = TransponderVariance(a);
      if (!(std::sqrt(var) < options.transponder.apply_below_sigma_m)) return 0.0;
    }
    return transponder.bias(a);
  }

  double TransponderVariance(AircraftIndex a) const {
    return transponder.variance(a, [&](int pair) -> const Mat6& { return pairs[pair]->filter.P(); });
  }

  void EnsureAircraft(AircraftIndex a) {
    if (static_cast<std::size_t>(a) >= aircraft_state.size()) {
      const std::size_t n = std::max<std::size_t>(a + 1, aircraft_state.size() * 2);
      aircraft_state.resize(n);
      transponder.EnsureAircraft(n);
      transponder_restarted.resize(n, 0);
    }
  }

  int SlotOf(Aircraft& ac, AircraftIndex a, int pair) {
    for (int k = 0; k < ac.n_slots; ++k)
      if (ac.slots[k].pair == pair) return ac.slots[k].slot;
    if (ac.n_slots == kMaxPairsPerAircraft) return -1;  // delay of this pair treated as noise
    Pair& pr = *pairs[pair];
    const int slot = pr.filter.AddSlot(a);
    pr.acc.EnsureSlots(pr.filter.slot_capacity());
    pr.ekf.EnsureSlots(pr.filter.slot_capacity());
    ac.slots[ac.n_slots++] = {pair, slot};
    return slot;
  }

  // One measurement pair linearised at the biases (bi, bj) and delay b_lin
  // (eqs 7–8, 22, 31, 44).
  void BuildSample(const Pair& pr, const RadarBias& bi, const RadarBias& bj, double b_lin, const StoredPlot& a,
                   const StoredPlot& b, const Vec2& v, double var_v, int slot, PairSample* s) const {
    const auto& rs = options.network.radars;
    Linearised Li = Linearise(*projection, rs[pr.i], pr.i, a.range_m, a.azimuth_rad, a.height_m, bi, b_lin);
    Linearised Lj = Linearise(*projection, rs[pr.j], pr.j, b.range_m, b.azimuth_rad, b.height_m, bj, b_lin);
    // The earlier plot is extrapolated to the later one's time (paper §4).
    const double dt = b.t - a.t;
    if (dt >= 0) Li.g += v * dt; else Lj.g -= v * dt;
    s->z = Lj.g - Li.g;
    s->H.leftCols<3>() = -Li.J;
    s->H.rightCols<3>() = Lj.J;
    s->h = Lj.jb - Li.jb;
    s->R = Li.Rn + Lj.Rn;
    // Extrapolation error: velocity error over dt, and the unmodelled part of
    // the acceleration (turn onsets) over dt²/2.
    const double am = options.estimation.manoeuvre_sigma_mps2 * 0.5 * dt * dt;
    s->R.diagonal().array() += var_v * dt * dt + am * am;
    s->slot = slot;
  }

  bool Gate(const Pair& pr, const PairSample& s, int slot) const {
    // Predicted covariance of the difference: noise + current bias
    // uncertainty (+ the delay's); innovation relative to the pair filter.
    const Vec6 d = pr.filter.x() - LinR(pr);
    const Vec2 nu = s.z - s.H * d;
    const Mat6& P = pr.filter.initialised() ? pr.filter.P() : gate_prior_cov;
    Mat2 S = s.R + s.H * P * s.H.transpose();
    if (slot >= 0 && options.estimation.transponder_nuisance) {
      S.noalias() += s.h * s.h.transpose() * pr.filter.slot_variance(slot);
    } else {
      const double sb = options.estimation.transponder_prior_sigma_m;
      S.noalias() += s.h * s.h.transpose() * (sb * sb);
    }
    const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(det > 0.0)) return false;
    const double d2 = (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
    return d2 <= options.estimation.gate_chi2;
  }

  Vec6 LinR(const Pair& pr) const {
    Vec6 c;
    c.head<3>() = radars[pr.i].bias.vec();
    c.tail<3>() = radars[pr.j].bias.vec();
    return c;
  }

  void Accumulate(Pair& pr, const PairSample& s) {
    if (options.estimation.estimator == Estimator::kEkf) {
      if (pr.ekf.count() == 0 && !pr.ekf_ready) ResetEkf(pr);
      pr.ekf.Add(s);
    } else {
      pr.acc.Add(s);
    }
  }

  void ResetEkf(Pair& pr) {
    // Block-level prior on the increment: the configured σ (removed again
    // when the block's information goes to the time filter).
    const double sb = options.estimation.transponder_prior_sigma_m;
    pr.ekf.Reset(gate_prior_cov, sb * sb, plant);
    pr.ekf_ready = true;
  }

  // Mean velocity over the extrapolation interval = velocity at its middle
  // t_mid: the tracker's, advanced with the acceleration seen between its last
  // two states (turns), if recent; else our own estimate.
  bool Velocity(const Aircraft& ac, TimeS t_mid, Vec2* v, double* var) const {
    if (ac.has_track && std::abs(t_mid - ac.track_t) <= kTrackMaxAgeS) {
      const double s = options.estimation.track_velocity_sigma_mps;
      const double tau = t_mid - ac.track_t;
      *v = ac.track_v;
      *var = s * s;
      if (ac.has_accel) {
        *v += ac.track_a * tau;
        *var += ac.track_a_var * tau * tau;
      }
      return true;
    }
    if (ac.kf_init && ac.kf_n >= 3) {
      *v = ac.kf_v;
      *var = 0.5 * (ac.kf_P[0](1, 1) + ac.kf_P[1](1, 1));
      return true;
    }
    return false;
  }

  void UpdateOwnVelocity(Aircraft& ac, const Plot& plot, const RadarSite& site) {
    if (ac.has_track && std::abs(plot.time_s - ac.track_t) <= kTrackMaxAgeS) return;
    // Corrected position of this plot (radar biases only).
    double rc, ac_az;
    CorrectMeasurement(plot.range_m, plot.azimuth_rad, radars[plot.radar].bias, 0.0, &rc, &ac_az);
    const Projected P = projection->Project(plot.radar, rc, ac_az, HeightOf(plot));
    const double var_pos = 0.5 * (site.sigma_range_m * site.sigma_range_m +
                                  rc * rc * site.sigma_azimuth_rad * site.sigma_azimuth_rad);
    constexpr double kAccel = 1.0;  // m/s², manoeuvre noise of the CV model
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
    ac.kf_t = plot.time_s;
    for (int ax = 0; ax < 2; ++ax) {
      double& x = ac.kf_p[ax];
      double& vx = ac.kf_v[ax];
      Mat2& Pm = ac.kf_P[ax];
      // predict
      x += vx * dt;
      Mat2 F;
      F << 1, dt, 0, 1;
      Mat2 Q;
      const double q = kAccel * kAccel;
      Q << q * dt * dt * dt * dt / 4, q * dt * dt * dt / 2, q * dt * dt * dt / 2, q * dt * dt;
      Pm = F * Pm * F.transpose() + Q;
      // update with the position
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

  void Store(Aircraft& ac, const StoredPlot& p) {
    int k = 0;
    while (k < ac.n_last && ac.last[k].radar != p.radar) ++k;
    if (k == ac.n_last) {
      if (ac.n_last < kMaxRadarsPerAircraft) {
        ++ac.n_last;
      } else {  // replace the oldest
        k = 0;
        for (int m = 1; m < ac.n_last; ++m)
          if (ac.last[m].t < ac.last[k].t) k = m;
      }
    }
    ac.last[k] = p;
  }

  bool OnTrack(const TrackState& t) {
    counters.tracks_in++;
    if (t.aircraft < 0 || !std::isfinite(t.time_s) || !std::isfinite(t.vx_mps) || !std::isfinite(t.vy_mps) ||
        std::hypot(t.vx_mps, t.vy_mps) > 1500.0) {
      counters.tracks_rejected++;
      return false;
    }
    EnsureAircraft(t.aircraft);
    Aircraft& ac = aircraft_state[t.aircraft];
    const Vec2 v(t.vx_mps, t.vy_mps);
    const double dt = t.time_s - ac.track_t;
    if (ac.has_track && dt > 0.0 && dt <= 10.0) {
      // Acceleration from successive velocities, lightly smoothed (gain 1/2);
      // its variance is that of a difference of two velocities over dt.
      const double s = options.estimation.track_velocity_sigma_mps;
      const Vec2 a = (v - ac.track_v) / dt;
      ac.track_a = ac.has_accel ? Vec2(ac.track_a + 0.5 * (a - ac.track_a)) : a;
      ac.track_a_var = (ac.has_accel ? 0.67 : 2.0) * s * s / (dt * dt);
      ac.has_accel = true;
    } else if (dt > 10.0 || dt < 0.0) {
      ac.has_accel = false;
    }
    ac.has_track = true;
    ac.track_t = t.time_s;
    ac.track_v = v;
    return true;
  }

  // ------------------------------------------------------------- block path
  void AdvanceBlocks(TimeS t) {
    const double T = options.estimation.block_period_s;
    const auto k = static_cast<std::int64_t>(std::floor(t / T));
    if (!started) {
      started = true;
      current_block = k;
      return;
    }
    if (k <= current_block) return;
    const std::int64_t n = k - current_block;
    const std::int64_t fire = std::min(n, kMaxEmptyBlocks);
    for (std::int64_t m = 0; m < fire; ++m) FireBlock((current_block + 1 + m) * T, T);
    current_block = k;
  }

  void FireBlock(TimeS close_time, double dt) {
    const auto& e = options.estimation;
    BlockReport report;
    report.time_s = close_time;
    report.pairs = block_pairs;
    const int n = static_cast<int>(radars.size());
    std::vector<int> radar_pairs(n, 0);
    std::vector<char> updated(n, 0);
    for (auto& pp : pairs) {
      Pair& pr = *pp;
      BlockEstimate est = SolveBlock(pr);
      radar_pairs[pr.i] += pr.block_pairs;
      radar_pairs[pr.j] += pr.block_pairs;
      pr.filter.Predict(q_per_s, dt);
      Vec6 lin = LinR(pr);
      if (est.observable) {
        if (!pr.filter.initialised() && !pr.bootstrap.empty()) est = Bootstrap(pr, est, &lin);
        if (est.use_arrow)
          pr.filter.UpdateArrow(e.estimator == Estimator::kEkf ? pr.ekf.arrow() : pr.acc.info(), lin);
        else
          pr.filter.UpdatePseudo(est.info, est.info_vec, lin);
        report.pair_filters_updated++;
        if (pr.for_i) updated[pr.i] = 1;
        if (pr.for_j) updated[pr.j] = 1;
      } else if (pr.block_pairs > 0) {
        counters.blocks_unobservable++;
      }
      PairReport rep;
      rep.i = pr.i;
      rep.j = pr.j;
      rep.pairs = pr.block_pairs;
      rep.observable = est.observable;
      rep.reason = est.reason;
      rep.condition = est.condition;
      if (est.observable) {
        rep.block_estimate = lin + est.delta;
        rep.block_sigma = est.cov.diagonal().cwiseSqrt();
      }
      report.pair_reports.push_back(rep);
      pr.acc.Clear();
      if (pr.filter.initialised()) std::vector<RawPair>().swap(pr.bootstrap);
      else pr.bootstrap.clear();
      pr.ekf_ready = false;
      if (e.estimator == Estimator::kEkf) ResetEkf(pr);
      pr.block_pairs = 0;
    }
    // Per-radar combination (paper §5–6, scheme 4: filter per pair, then combine).
    std::vector<Contribution> contrib;
    for (int r = 0; r < n; ++r) {
      contrib.clear();
      for (auto& pp : pairs) {
        const Pair& pr = *pp;
        if (!pr.filter.initialised()) continue;
        if (pr.i == r && pr.for_i) contrib.push_back({pr.filter.x().head<3>(), pr.filter.P().topLeftCorner<3, 3>()});
        if (pr.j == r && pr.for_j) contrib.push_back({pr.filter.x().tail<3>(), pr.filter.P().bottomRightCorner<3, 3>()});
      }
      Radar& rd = radars[r];
      RadarEstimate& est = rd.estimate;
      est.pairs_in_block = radar_pairs[r];
      Vec3 x;
      Mat3 P;
      if (Combine(contrib, e.combination, &x, &P)) {
        rd.bias = RadarBias::FromVec(x);
        est.bias = rd.bias;
        est.covariance = P;
        rd.ever_estimated = true;
      }
      if (!rd.ever_estimated) {
        est.status = EstimateStatus::kNoEstimate;
      } else if (updated[r]) {
        est.status = EstimateStatus::kValid;
        est.blocks_without_data = 0;
      } else {
        est.blocks_without_data++;
        est.status = est.blocks_without_data >= e.stale_after_blocks ? EstimateStatus::kStale
                                                                     : EstimateStatus::kUnobservable;
      }
    }
    // Transponder filters restart from the pairs' joint posteriors (nuisance mode).
    if (e.transponder_nuisance && options.transponder.enabled) RestartTransponders();
    RetireAircraft(close_time);
    block_pairs = 0;
    counters.blocks++;
    report.block = counters.blocks - 1;
    report.radars.reserve(n);
    for (const auto& r : radars) report.radars.push_back(r.estimate);
    if (callback) callback(report);
  }

  BlockEstimate SolveBlock(Pair& pr) {
    const auto& e = options.estimation;
    switch (e.estimator) {
      case Estimator::kMse: return SolveMse(pr.acc, Mat6::Zero(), slot_prior_info, e);
      case Estimator::kLse: return SolveLse(pr.acc, slot_prior_info, e);
      case Estimator::kEkf: return pr.ekf.Result(e);
    }
    return {};
  }

  // Cold start: the first block of a pair is linearised at zero biases, where
  // the second-order terms of eqs (5)–(6) are largest (R·Δθ²/2 is 7.6 m at
  // 250 km for Δθ = 0.5°), and a time filter would keep that error with weight
  // Λ₁/Λ_total for ever. So the first observable block is solved by
  // Gauss–Newton iterations over its own measurement pairs (kept for that one
  // block only), relinearised at each iterate; later blocks are differential
  // (paper, end of §4.3) and linearised near the truth already.
  // Returns the block estimate at the final linearisation point *lin, with
  // pr.acc / pr.ekf refilled there.
  BlockEstimate Bootstrap(Pair& pr, BlockEstimate est, Vec6* lin) {
    Vec6 x = *lin;
    for (int it = 0; it < options.estimation.bootstrap_iterations; ++it) {
      const Vec6 step = est.delta;
      x += step;
      pr.acc.Clear();
      if (options.estimation.estimator == Estimator::kEkf) ResetEkf(pr);
      const RadarBias bi = RadarBias::FromVec(x.head<3>()), bj = RadarBias::FromVec(x.tail<3>());
      for (const RawPair& r : pr.bootstrap) {
        PairSample s;
        BuildSample(pr, bi, bj, 0.0, r.a, r.b, r.v, r.var_v, r.slot, &s);
        s.slot = r.slot;
        Accumulate(pr, s);
      }
      const BlockEstimate next = SolveBlock(pr);
      if (!next.observable) break;
      est = next;
      // Converged when the step is negligible against the block's own σ.
      bool small = true;
      for (int k = 0; k < 6; ++k) small = small && std::abs(step[k]) < 1e-9 * std::sqrt(est.cov(k, k)) + 1e-15;
      if (small) break;
    }
    *lin = x;
    return est;
  }

  void RestartTransponders() {
    // Best (smallest σ) joint posterior of each aircraft over its pairs.
    for (std::size_t a = 0; a < aircraft_state.size(); ++a) {
      const Aircraft& ac = aircraft_state[a];
      if (!ac.active || ac.n_slots == 0) continue;
      double best_var = std::numeric_limits<double>::infinity(), best_b = 0.0;
      for (int k = 0; k < ac.n_slots; ++k) {
        const Pair& pr = *pairs[ac.slots[k].pair];
        if (!pr.filter.initialised()) continue;
        const double var = pr.filter.slot_variance(ac.slots[k].slot);
        if (var < best_var) best_var = var, best_b = pr.filter.slot_bias(ac.slots[k].slot);
      }
      if (std::isfinite(best_var) && transponder.updates(static_cast<AircraftIndex>(a)) > 0) {
        transponder.Restart(static_cast<AircraftIndex>(a), best_b, best_var);
        transponder_restarted[a] = 1;
      }
    }
  }

  void RetireAircraft(TimeS now) {
    const double timeout = options.estimation.aircraft_timeout_s;
    for (std::size_t a = 0; a < aircraft_state.size(); ++a) {
      Aircraft& ac = aircraft_state[a];
      if (!ac.active || now - ac.last_seen <= timeout) continue;
      for (int k = 0; k < ac.n_slots; ++k) pairs[ac.slots[k].pair]->filter.RemoveSlot(ac.slots[k].slot);
      ac = Aircraft{};  // its transponder estimate stays readable (TransponderFilter)
    }
  }

  void Finish() {
    if (!started) return;
    bool any = false;
    for (auto& p : pairs) any = any || p->block_pairs > 0;
    if (!any) return;
    const double T = options.estimation.block_period_s;
    // The partial block closes at the last data time.
    FireBlock(std::max(data_time, current_block * T), data_time - current_block * T);
    current_block++;
  }

  PipelineOptions options;
  FlatProjection flat;
  std::shared_ptr<const PlaneProjection> custom_projection;
  const PlaneProjection* projection;
  std::vector<Radar> radars;
  std::vector<std::unique_ptr<Pair>> pairs;
  std::vector<int> pair_index;
  std::vector<Aircraft> aircraft_state;
  std::vector<char> transponder_restarted;
  TransponderFilter transponder;
  AircraftRegistry registry;
  Counters counters;
  std::int64_t counters_pairs_no_velocity = 0;
  Mat6 prior_info;       ///< filters' initial information (diffuse)
  Mat6 gate_prior_info;  ///< configured prior
  Mat6 gate_prior_cov;
  double slot_prior_info = 0.0;
  Vec6 q_per_s = Vec6::Zero();
  Vec6 plant = Vec6::Zero();
  bool started = false;
  std::int64_t current_block = 0;
  TimeS data_time = -std::numeric_limits<double>::infinity();
  int block_pairs = 0;
  std::function<void(const BlockReport&)> callback;
};

Pipeline::Pipeline(const PipelineOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Pipeline::Pipeline(const PipelineOptions& options, std::shared_ptr<const PlaneProjection> projection)
    : impl_(std::make_unique<Impl>(options)) {
  if (projection) {
    impl_->custom_projection = std::move(projection);
    impl_->projection = impl_->custom_projection.get();
  }
}
Pipeline::~Pipeline() = default;

Reject Pipeline::Process(const Plot& plot, CorrectedPlot* out) { return impl_->Process(plot, out); }
bool Pipeline::OnTrack(const TrackState& track) { return impl_->OnTrack(track); }
void Pipeline::Finish() { impl_->Finish(); }
void Pipeline::SetBlockCallback(std::function<void(const BlockReport&)> callback) {
  impl_->callback = std::move(callback);
}
const PipelineOptions& Pipeline::options() const { return impl_->options; }
AircraftRegistry& Pipeline::aircraft() { return impl_->registry; }
const AircraftRegistry& Pipeline::aircraft() const { return impl_->registry; }
const Counters& Pipeline::counters() const { return impl_->counters; }
const RadarEstimate& Pipeline::radar_estimate(RadarIndex r) const { return impl_->radars[r].estimate; }
std::int64_t Pipeline::blocks_fired() const { return impl_->counters.blocks; }

TransponderEstimate Pipeline::transponder(AircraftIndex a) const {
  TransponderEstimate t;
  if (a < 0 || static_cast<std::size_t>(a) >= impl_->transponder.size()) return t;
  t.plots = impl_->transponder.plots(a);
  t.updates = impl_->transponder.updates(a);
  if (t.updates == 0) return t;
  t.bias_m = impl_->transponder.bias(a);
  t.sigma_m = std::sqrt(impl_->TransponderVariance(a));
  return t;
}

}  // namespace ssrbias
