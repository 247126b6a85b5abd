// The per-plot pipeline and the block path (DESIGN "Data flow"); paper §3–§7.
//
// Block path by scheme (paper §6, options.hpp):
//   1  pair block estimates → per-radar combination of the totals (lin + δ)
//      → 3-state time filter per radar (RadarFilter);
//   2  the same with the differential corrections δ combined (equal to 1:
//      every pair of a radar is linearised at that radar's correction);
//   3  per pair, two uncoupled 3-state filters fed with the block marginals
//      → per-radar combination;
//   4  coupled time filtering: coupling network (default) = one joint filter
//      over the 3N biases and the delays, fed with plot groups
//      (network_filter.hpp, plot_group.hpp); coupling pair = the paper's
//      Fig. 5, one 6-state PairFilter per radar pair, then combination.
// Fixed transponders (fixed_transponder.hpp): centralised = samples in the
// network information; distributed = a one-radar NetworkFilter per radar,
// fused with the traffic estimate at publication.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/combination.hpp"
#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/pair_filter.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/radar_filter.hpp"
#include "ssrbias/core/transponder_filter.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ssrbias {

namespace {
constexpr int kMaxRadarsPerAircraft = 8;  // most recent plot kept per radar
// Delay slots per aircraft (pair coupling): every pair of the radars that see
// it over its life; beyond this a pair takes the delay as noise.
constexpr int kMaxPairsPerAircraft = 64;
constexpr double kTrackMaxAgeS = 30.0;
constexpr double kHeightMaxAgeS = 60.0;    // an older Mode C is not used for a plot without one     // older track velocities are not used
constexpr std::int64_t kMaxEmptyBlocks = 10000;  // a larger time jump restarts block counting
constexpr double kDiffuse = 1e-6;                // filter prior information = configured × this
constexpr int kUnresolved = -2;                  // fixed-transponder lookup not done yet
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
  /// A plot of a group, with its extrapolation to the group's first time.
  struct GroupMember {
    StoredPlot plot;
    Vec2 shift = Vec2::Zero();  ///< v·(t₀ − t)
    double q = 0.0;             ///< extrapolation variance to t₀ (per axis)
  };
  /// The aircraft's open plot group (network coupling, plot_group.hpp).
  struct Group {
    int n = 0;
    int counted = 0;  ///< members whose information is already in a block
    int slot = -1;    ///< delay slot of the group's information
    std::array<GroupMember, kMaxGroupRadars> m{};
    PlotGroup fused;          ///< the members, linearised at epoch
    std::uint64_t epoch = 0;  ///< linearisation epoch of `fused`
  };
  struct Aircraft {
    bool active = false;
    TimeS last_seen = -std::numeric_limits<double>::infinity();
    std::array<StoredPlot, kMaxRadarsPerAircraft> last{};
    int n_last = 0;
    // tracker velocity
    double last_height_m = kNaN;  ///< last Mode C height (fallback for plots without)
    TimeS last_height_t = 0.0;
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
    // network coupling
    Group group;
    int net_slot = -1;
    std::uint64_t slot_radars = 0;  ///< radars coupled with net_slot (filter + block)
    bool reslot = false;            ///< coupling full: fresh slot at the next block
    double slot_var = 0.0;          ///< cached net->slot_variance(net_slot)
    std::uint64_t slot_var_epoch = 0;
  };
  /// A measurement pair as received, kept only during a pair's first
  /// observable block (bootstrap, see FireBlock).
  struct RawPair {
    StoredPlot a, b;  ///< plots of radar i and radar j
    Vec2 v;
    double var_v;
    int slot;
  };
  /// A plot group's information as flushed during the network's first block
  /// (cold start): its members, and how many were counted before.
  struct BootGroup {
    int slot = -1;
    int counted = 0;
    std::vector<GroupMember> members;
  };
  struct Pair {
    RadarIndex i, j;
    bool for_i = true, for_j = true;  ///< contributes to the combination of radar i / j
    double max_gap_s;
    PairFilter filter;
    BlockAccumulator acc;
    SequentialEkf ekf;
    RadarFilter fi, fj;  ///< scheme 3: uncoupled filters of radar i and radar j
    int block_pairs = 0;
    bool ekf_ready = false;
    bool bootstrapped = false;       ///< schemes 1–3: first observable block done
    std::vector<RawPair> bootstrap;  ///< until the pair has its first estimate
    Pair(RadarIndex a, RadarIndex b, double gap, const Mat6& prior, double slot_prior, BlockAccumulator::Mode m)
        : i(a),
          j(b),
          max_gap_s(gap),
          filter(a, b, prior, slot_prior),
          acc(m),
          fi(prior.diagonal().head<3>()),
          fj(prior.diagonal().tail<3>()) {}
  };
  struct Radar {
    TimeS last_time = -std::numeric_limits<double>::infinity();
    RadarBias bias;  ///< current correction (combined estimate)
    RadarEstimate estimate;
    bool ever_estimated = false;
    RadarFilter filter;  ///< schemes 1–2
    int block_samples = 0;
    int block_ft_plots = 0;
    std::int64_t ft_plots = 0;  ///< fixed-transponder plots ever seen
    bool constrained = false;
  };
  struct FixedTransponderState {
    int net_slot = -1;            ///< centralised: delay slot in the network filter
    std::vector<int> radar_slot;  ///< distributed: delay slot in ft_filter[radar]
  };

  explicit Impl(const PipelineOptions& o)
      : options(o), flat(o.network.radars), projection(&flat), transponder(o.transponder.prior_sigma_m) {
    std::string error;
    if (!o.Validate(&error)) throw std::invalid_argument(error);
    const auto& e = o.estimation;
    const int n = static_cast<int>(o.network.radars.size());
    n_radars = n;
    network_mode = e.UsesNetworkFilter();
    // The filters start diffuse (σ ×1000 of the configured prior): the prior
    // must not pull the estimate; the configured σ sizes the χ² gate until a
    // pair has its first estimate.
    gate_prior_info = PairPriorInformation(e);
    prior_info = gate_prior_info * kDiffuse;
    InvertSpd(gate_prior_info, &gate_prior_cov);
    radar_prior_info = prior_info.diagonal().head<3>();
    slot_prior_info = 1.0 / (e.transponder_prior_sigma_m * e.transponder_prior_sigma_m);
    const double ta = e.process_noise_azimuth_deg * kDegToRad;
    q_per_s << e.process_noise_range_bias_m * e.process_noise_range_bias_m,
        e.process_noise_range_gain * e.process_noise_range_gain, ta * ta,
        e.process_noise_range_bias_m * e.process_noise_range_bias_m,
        e.process_noise_range_gain * e.process_noise_range_gain, ta * ta;
    plant = EkfPlantNoise(e);
    radars.resize(n);
    for (auto& r : radars) {
      r.filter = RadarFilter(radar_prior_info);
      r.estimate.covariance = Mat3::Zero();
      r.estimate.status = EstimateStatus::kNoEstimate;
    }
    pair_index.assign(static_cast<std::size_t>(n) * n, -1);
    BuildPairs();
    if (network_mode) {
      net = std::make_unique<NetworkFilter>(n, radar_prior_info);
      net_block = NetworkBlock(n);
      net_ft_block = NetworkBlock(n);
      net_scratch = NetworkBlock(n);
      diffuse_diag = Eigen::VectorXd(3 * n);
      for (int r = 0; r < n; ++r) diffuse_diag.segment<3>(3 * r) = radar_prior_info;
    }
    // Fixed transponders: one delay slot each (prior: the calibration).
    const auto& fts = o.network.fixed_transponders;
    ft_state.resize(fts.size());
    const bool distributed = e.fixed_transponder_mode == FixedTransponderMode::kDistributed;
    for (std::size_t f = 0; f < fts.size(); ++f) {
      const double info = 1.0 / (fts[f].sigma_delay_m * fts[f].sigma_delay_m);
      if (!distributed && net) {
        ft_state[f].net_slot = net->AddSlot(info, fts[f].delay_m);
      } else {
        ft_state[f].radar_slot.assign(n, -1);
      }
    }
    if (network_mode) {
      net_block.EnsureSlots(net->slot_capacity());
      net_ft_block.EnsureSlots(net->slot_capacity());
      net_scratch.EnsureSlots(net->slot_capacity());
    }
    if (distributed && !fts.empty()) {
      for (int r = 0; r < n; ++r) {
        ft_filter.push_back(std::make_unique<NetworkFilter>(1, radar_prior_info));
        ft_block.emplace_back(1);
        for (std::size_t f = 0; f < fts.size(); ++f) {
          const double info = 1.0 / (fts[f].sigma_delay_m * fts[f].sigma_delay_m);
          ft_state[f].radar_slot[r] = ft_filter[r]->AddSlot(info, fts[f].delay_m);
        }
        ft_block[r].EnsureSlots(ft_filter[r]->slot_capacity());
      }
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
    const int ft = have_aircraft ? FixedTransponderOf(plot.aircraft) : -1;
    double b_t = 0.0;
    if (ft >= 0) {
      b_t = FixedTransponderDelay(ft, plot.radar);
    } else if (have_aircraft && options.transponder.enabled) {
      b_t = AppliedTransponder(plot.aircraft);
    }
    // Height: the plot's Mode C, else the aircraft's last one (≤ 60 s), else
    // NaN (the projection's configured default); flagged in the output.
    double height = HeightOf(plot);
    HeightSource height_source = HeightSource::kModeC;
    if (have_aircraft) {
      Aircraft& a = aircraft_state[plot.aircraft];
      if (std::isfinite(height)) {
        a.last_height_m = height;
        a.last_height_t = plot.time_s;
      } else if (std::isfinite(a.last_height_m) && std::abs(plot.time_s - a.last_height_t) <= kHeightMaxAgeS) {
        height = a.last_height_m;
        height_source = HeightSource::kLastModeC;
      }
    }
    if (!std::isfinite(height)) height_source = HeightSource::kDefault;
    if (out != nullptr) {
      out->height_source = height_source;
      out->plot = plot;
      CorrectMeasurement(plot.range_m, plot.azimuth_rad, radars[plot.radar].bias, b_t,
                         &out->range_corrected_m, &out->azimuth_corrected_rad);
      const Projected P = projection->Project(plot.radar, out->range_corrected_m, out->azimuth_corrected_rad, height);
      out->x_m = P.p.x();
      out->y_m = P.p.y();
      out->transponder_bias_m = b_t;
    }
    if (!have_aircraft) return Reject::kNone;

    StoredPlot cur;
    cur.radar = plot.radar;
    cur.t = plot.time_s;
    cur.range_m = plot.range_m;
    cur.azimuth_rad = plot.azimuth_rad;
    cur.height_m = height;
    if (ft >= 0) {
      ProcessFixedTransponder(ft, cur);
      return Reject::kNone;
    }

    Aircraft& ac = aircraft_state[plot.aircraft];
    ac.active = true;
    ac.last_seen = plot.time_s;
    transponder.CountPlot(plot.aircraft);
    if (network_mode) {
      ProcessGroup(ac, plot.aircraft, cur);
    } else {
      ProcessPairs(ac, plot.aircraft, cur);
      Store(ac, cur);
    }
    UpdateOwnVelocity(ac, plot, site);
    return Reject::kNone;
  }

  // Pair with the most recent plot of every other radar (DESIGN "pair builder").
  void ProcessPairs(Aircraft& ac, AircraftIndex aircraft, StoredPlot& cur) {
    for (int k = 0; k < ac.n_last; ++k) {
      StoredPlot& q = ac.last[k];
      if (q.radar == cur.radar) continue;
      const int pi = pair_index[q.radar * n_radars + cur.radar];
      if (pi < 0) continue;
      Pair& pr = *pairs[pi];
      if (std::abs(cur.t - q.t) > pr.max_gap_s) continue;
      if (q.used & (1ull << cur.radar)) continue;  // one use per radar pair (eq. 32)
      Vec2 v = Vec2::Zero();
      double var_v = 0.0;
      if (!Velocity(ac, 0.5 * (cur.t + q.t), &v, &var_v)) {
        counters.pairs_no_velocity++;
        continue;
      }
      const bool cur_is_i = cur.radar == pr.i;
      const StoredPlot& pi_plot = cur_is_i ? cur : q;
      const StoredPlot& pj_plot = cur_is_i ? q : cur;
      const int slot = SlotOf(ac, aircraft, pi);
      PairSample s;
      const bool nuisance = options.estimation.transponder_nuisance && slot >= 0;
      const double b_lin = nuisance ? pr.filter.slot_bias(slot) : 0.0;
      BuildSample(pr, radars[pr.i].bias, radars[pr.j].bias, b_lin, pi_plot, pj_plot, v, var_v, slot, &s);
      if (!Gate(pr, s, slot)) {
        counters.pairs_gated++;
        continue;
      }
      q.used |= 1ull << cur.radar;
      cur.used |= 1ull << q.radar;
      if (!options.estimation.transponder_nuisance) s.slot = -1;
      Accumulate(pr, s);
      if (!PairInitialised(pr) && options.estimation.bootstrap_iterations > 0)
        pr.bootstrap.push_back({pi_plot, pj_plot, v, var_v, s.slot});
      counters.pairs++;
      pr.block_pairs++;
      block_pairs++;
      radars[pr.i].block_samples++;
      radars[pr.j].block_samples++;
      if (options.transponder.enabled) transponder.Update(aircraft, pi, s, b_lin);
    }
  }

  // Network coupling: the plot joins the aircraft's open group or starts a
  // new one (plot_group.hpp). A plot of a radar already in the group, too
  // late for the group's first plot, without velocity, or refused by the
  // gate, closes the group and starts a new one: every plot is used once,
  // and with two radars the groups are the measurement pairs of the pair
  // builder. O(size of the group) per plot; the group's information goes to
  // the block when it closes or when the block fires (Flush).
  void ProcessGroup(Aircraft& ac, AircraftIndex aircraft, const StoredPlot& cur) {
    Group& G = ac.group;
    const RadarIndex r = cur.radar;
    const int slot = options.estimation.transponder_nuisance ? NetSlotOf(ac) : -1;
    if (slot >= 0 && (ac.reslot || std::popcount(ac.slot_radars | (1ull << r)) > kMaxSlotRadars)) {
      // The delay slot's coupling is full (an aircraft seen by more than
      // kMaxSlotRadars radars over its life): its plots wait for a fresh
      // slot, given at the next block.
      ac.reslot = true;
      FlushGroup(G);
      G.n = 0;
      return;
    }
    const double b_lin = slot >= 0 ? net->slot_bias(slot) : 0.0;
    const Linearised L = LinearisePlot(cur, radars[r].bias, b_lin);
    Vec2 v = Vec2::Zero();
    double var_v = 0.0;
    bool join = G.n > 0 && G.n < kMaxGroupRadars && !G.fused.Has(r) && G.slot == slot &&
                std::abs(cur.t - G.m[0].plot.t) <= GapOf(G.m[0].plot.radar, r);
    if (join && !Velocity(ac, 0.5 * (cur.t + G.m[0].plot.t), &v, &var_v)) {
      counters.pairs_no_velocity++;
      join = false;
    }
    const double dt = G.n > 0 ? G.m[0].plot.t - cur.t : 0.0;  // to the group's first time
    const Vec2 shift = v * dt;
    const double q = ExtrapolationVariance(var_v, dt);
    if (join) {
      if (G.epoch != lin_epoch) Relinearise(G);
      const GroupPrediction pred = G.fused.Predict(L, shift, q);
      Mat3 P;
      Vec3 d;
      GateTerms(r, &P, &d);
      const double delay_var = slot >= 0 ? SlotVariance(ac, slot) : PriorDelayVariance();
      if (G.fused.Gate(pred, L.J, P, d, delay_var) <= options.estimation.gate_chi2) {
        if (options.transponder.enabled) TransponderUpdateFromGroup(aircraft, G, r, L, pred, b_lin);
        G.fused.Add(r, L, shift, q, P, d);
        G.m[G.n++] = GroupMember{cur, shift, q};
        if (slot >= 0) ac.slot_radars |= 1ull << r;
        counters.pairs++;  // one innovation = one measurement pair's worth
        block_pairs++;
        for (int k = 0; k < G.n; ++k) radars[G.m[k].plot.radar].block_samples++;
        const int pi = pair_index[r * n_radars + G.m[0].plot.radar];
        if (pi >= 0) pairs[pi]->block_pairs++;
        return;
      }
      counters.pairs_gated++;
    }
    FlushGroup(G);
    G.n = 1;
    G.counted = 0;
    G.slot = slot;
    G.m[0] = GroupMember{cur, Vec2::Zero(), 0.0};
    G.fused.Clear();
    Mat3 P;
    Vec3 d;
    GateTerms(r, &P, &d);
    G.fused.Add(r, L, Vec2::Zero(), 0.0, P, d);
    G.epoch = lin_epoch;
    if (slot >= 0) ac.slot_radars |= 1ull << r;
  }

  // The group's information not yet in a block goes into the current one.
  void FlushGroup(Group& G) {
    if (G.n < 2 || G.counted >= G.n) return;
    if (G.epoch != lin_epoch) Relinearise(G);
    G.fused.Flush(G.counted, G.slot, &net_block);
    if (!net->initialised() && options.estimation.bootstrap_iterations > 0)
      net_boot.push_back(BootGroup{G.slot, G.counted, std::vector<GroupMember>(G.m.begin(), G.m.begin() + G.n)});
    G.counted = G.n;
  }

  double PriorDelayVariance() const {
    return options.estimation.transponder_prior_sigma_m * options.estimation.transponder_prior_sigma_m;
  }

  // The delay's marginal variance changes only when the network filter does
  // (at a block): cached per aircraft and linearisation epoch.
  double SlotVariance(Aircraft& ac, int slot) const {
    if (ac.slot_var_epoch != lin_epoch) {
      ac.slot_var = net->slot_variance(slot);
      ac.slot_var_epoch = lin_epoch;
    }
    return ac.slot_var;
  }

  // The group's members linearised again at the current corrections and
  // delay (a block changed them since).
  void Relinearise(Group& G) const {
    const double b_lin = G.slot >= 0 ? net->slot_bias(G.slot) : 0.0;
    G.fused.Clear();
    for (int k = 0; k < G.n; ++k) {
      const StoredPlot& p = G.m[k].plot;
      Mat3 P;
      Vec3 d;
      GateTerms(p.radar, &P, &d);
      G.fused.Add(p.radar, LinearisePlot(p, radars[p.radar].bias, b_lin), G.m[k].shift, G.m[k].q, P, d);
    }
    G.epoch = lin_epoch;
  }

  // A recorded group's information at biases x (3N) and delay 0 (the network
  // is not initialised yet), into *block.
  void ReplayBoot(const BootGroup& bg, const Eigen::VectorXd& x, NetworkBlock* block) const {
    PlotGroup g;
    for (const GroupMember& m : bg.members) {
      const RadarIndex r = m.plot.radar;
      g.Add(r, LinearisePlot(m.plot, RadarBias::FromVec(x.segment<3>(3 * r)), 0.0), m.shift, m.q);
    }
    g.Flush(bg.counted, bg.slot, block);
  }

  void ProcessFixedTransponder(int ft, const StoredPlot& cur) {
    const FixedTransponderSite& site = options.network.fixed_transponders[ft];
    const RadarIndex r = cur.radar;
    counters.fixed_transponder_plots++;
    Radar& rd = radars[r];
    rd.block_ft_plots++;
    rd.ft_plots++;
    const double height = std::isfinite(cur.height_m) ? cur.height_m : site.height_m;
    StoredPlot p = cur;
    p.height_m = height;
    if (network_mode && ft_state[ft].net_slot >= 0) {  // centralised
      const int slot = ft_state[ft].net_slot;
      const Linearised L = LinearisePlot(p, rd.bias, net->slot_bias(slot));
      NetSample s;
      FixedTransponderSample(r, L, site, slot, &s);
      if (!GateNetwork(s, net->slot_variance(slot))) {
        counters.pairs_gated++;
        return;
      }
      if (net_ft_block.Add(s)) {
        rd.block_samples++;
        ft_block_samples++;
      }
      return;
    }
    if (ft_filter.empty()) return;
    // Distributed: the radar's own fixed-transponder estimator (radar index 0).
    NetworkFilter& f = *ft_filter[r];
    const int slot = ft_state[ft].radar_slot[r];
    const Linearised L = LinearisePlot(p, rd.bias, f.slot_bias(slot));
    NetSample s;
    FixedTransponderSample(0, L, site, slot, &s);
    // Gate against the fixed-transponder estimator's own prediction.
    const Vec3 d = f.initialised() && rd.ever_estimated ? Vec3(f.RadarMean(0) - rd.bias.vec()) : Vec3::Zero();
    const Mat3 P = f.initialised() && rd.ever_estimated ? f.RadarCovariance(0) : Mat3(gate_prior_cov.topLeftCorner<3, 3>());
    const Vec2 nu = s.z - s.H[0] * d;
    Mat2 S = s.R + s.H[0] * P * s.H[0].transpose() + s.h * s.h.transpose() * f.slot_variance(slot);
    if (!WithinGate(nu, S)) {
      counters.pairs_gated++;
      return;
    }
    if (ft_block[r].Add(s)) {
      rd.block_samples++;
      ft_block_samples++;
    }
  }

  double HeightOf(const Plot& p) const {
    return std::isfinite(p.flight_level) ? p.flight_level * 30.48 : kNaN;  // FL → ft·100 → m (pressure height)
  }

  Linearised LinearisePlot(const StoredPlot& p, const RadarBias& bias, double b_lin) const {
    const auto& rs = options.network.radars;
    return Linearise(*projection, rs[p.radar], p.radar, p.range_m, p.azimuth_rad, p.height_m, bias, b_lin);
  }

  double GapOf(RadarIndex a, RadarIndex b) const {
    const auto& rs = options.network.radars;
    return options.estimation.pair_max_gap_s > 0 ? options.estimation.pair_max_gap_s
                                                 : std::max(rs[a].scan_period_s, rs[b].scan_period_s);
  }

  // Extrapolation error over dt: the velocity error, and the unmodelled part
  // of the acceleration (turn onsets) over dt²/2 (per axis).
  double ExtrapolationVariance(double var_v, double dt) const {
    const double am = options.estimation.manoeuvre_sigma_mps2 * 0.5 * dt * dt;
    return var_v * dt * dt + am * am;
  }

  int FixedTransponderOf(AircraftIndex a) {
    if (options.network.fixed_transponders.empty()) return -1;
    int& f = ft_of_aircraft[a];
    if (f != kUnresolved) return f;
    if (static_cast<std::size_t>(a) >= registry.size()) return -1;  // not interned (yet): not cached
    f = -1;
    const std::string& name = registry.Name(a);
    const auto& fts = options.network.fixed_transponders;
    for (std::size_t k = 0; k < fts.size(); ++k)
      if (fts[k].identity == name) f = static_cast<int>(k);
    return f;
  }

  double FixedTransponderDelay(int ft, RadarIndex r) const {
    const FixedTransponderState& st = ft_state[ft];
    if (st.net_slot >= 0) return net->slot_bias(st.net_slot);
    if (!ft_filter.empty()) return ft_filter[r]->slot_bias(st.radar_slot[r]);
    return options.network.fixed_transponders[ft].delay_m;
  }

  double AppliedTransponder(AircraftIndex a) const {
    if (transponder.updates(a) == 0 && !transponder_restarted[a]) return 0.0;
    if (options.transponder.apply_below_sigma_m < 1e9) {
      const double var = TransponderVariance(a);
      if (!(std::sqrt(var) < options.transponder.apply_below_sigma_m)) return 0.0;
    }
    return transponder.bias(a);
  }

  // Covariance of a pair's six radar biases, as the transponder filter's
  // consider parameters and the schemes 1–3 gate see it.
  Mat6 PairCovariance(int pair) const {
    const Pair& pr = *pairs[pair];
    if (network_mode) return net->PairCovariance(pr.i, pr.j);
    if (options.estimation.scheme == 4) return pr.filter.P();
    Mat6 C = gate_prior_cov;
    if (radars[pr.i].ever_estimated) {
      C.topLeftCorner<3, 3>() = radars[pr.i].estimate.covariance;
    }
    if (radars[pr.j].ever_estimated) {
      C.bottomRightCorner<3, 3>() = radars[pr.j].estimate.covariance;
    }
    return C;
  }

  double TransponderVariance(AircraftIndex a) const {
    return transponder.variance(a, [&](int pair) { return PairCovariance(pair); });
  }

  void EnsureAircraft(AircraftIndex a) {
    if (static_cast<std::size_t>(a) >= aircraft_state.size()) {
      const std::size_t n = std::max<std::size_t>(a + 1, aircraft_state.size() * 2);
      aircraft_state.resize(n);
      transponder.EnsureAircraft(n);
      transponder_restarted.resize(n, 0);
      ft_of_aircraft.resize(n, kUnresolved);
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

  int NetSlotOf(Aircraft& ac) {
    if (ac.net_slot >= 0) return ac.net_slot;
    ac.net_slot = net->AddSlot(slot_prior_info, 0.0);
    ac.slot_radars = 0;
    ac.slot_var_epoch = 0;
    const std::size_t cap = net->slot_capacity();
    net_block.EnsureSlots(cap);
    net_ft_block.EnsureSlots(cap);
    net_scratch.EnsureSlots(cap);
    return ac.net_slot;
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
    s->R.diagonal().array() += ExtrapolationVariance(var_v, dt);
    s->slot = slot;
  }

  bool WithinGate(const Vec2& nu, const Mat2& S) const {
    const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(det > 0.0)) return false;
    const double d2 = (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
    return d2 <= options.estimation.gate_chi2;
  }

  bool Gate(const Pair& pr, const PairSample& s, int slot) const {
    // Predicted covariance of the difference: noise + current bias
    // uncertainty (+ the delay's); innovation relative to the pair filter.
    const bool scheme4 = options.estimation.scheme == 4;
    const Vec6 d = scheme4 ? Vec6(pr.filter.x() - LinR(pr)) : Vec6::Zero();
    const Vec2 nu = s.z - s.H * d;
    const Mat6 P = scheme4 ? (pr.filter.initialised() ? pr.filter.P() : gate_prior_cov)
                           : PairCovariance(pair_index[pr.i * n_radars + pr.j]);
    Mat2 S = s.R + s.H * P * s.H.transpose();
    if (slot >= 0 && options.estimation.transponder_nuisance) {
      S.noalias() += s.h * s.h.transpose() * pr.filter.slot_variance(slot);
    } else {
      const double sb = options.estimation.transponder_prior_sigma_m;
      S.noalias() += s.h * s.h.transpose() * (sb * sb);
    }
    return WithinGate(nu, S);
  }

  // χ² gate of a network sample against the network's prediction: each
  // radar's marginal covariance (radars without an estimate yet: the
  // configured prior, as the pair gate). The cross-covariances between the
  // radars are left out: O(m) instead of O(m²) per plot, and once the biases
  // are known the noise dominates S anyway. Only the gate is approximate.
  bool GateNetwork(const NetSample& s, double delay_var) const {
    const Eigen::VectorXd& x = net->x();
    const Eigen::MatrixXd& P = net->P();
    Vec2 nu = s.z;
    Mat2 S = s.R + s.h * s.h.transpose() * delay_var;
    for (int k = 0; k < s.m; ++k) {
      const RadarIndex a = s.radar[k];
      if (radars[a].ever_estimated) {
        nu.noalias() -= s.H[k] * (x.segment<3>(3 * a) - radars[a].bias.vec());
        S.noalias() += s.H[k] * P.block<3, 3>(3 * a, 3 * a) * s.H[k].transpose();
      } else {
        S.noalias() += s.H[k] * gate_prior_cov.topLeftCorner<3, 3>() * s.H[k].transpose();
      }
    }
    return WithinGate(nu, S);
  }

  // A radar's terms in the gate: its marginal covariance and the filter's
  // offset from the correction; the configured prior before its first estimate.
  void GateTerms(RadarIndex r, Mat3* P, Vec3* d) const {
    if (radars[r].ever_estimated) {
      *P = net->RadarCovariance(r);
      *d = net->RadarMean(r) - radars[r].bias.vec();
    } else {
      *P = gate_prior_cov.topLeftCorner<3, 3>();
      d->setZero();
    }
  }

  void TransponderUpdateFromGroup(AircraftIndex a, const Group& G, RadarIndex r, const Linearised& L,
                                  const GroupPrediction& pred, double b_lin) {
    // The transponder EKF works per radar pair: the pair of the new plot's
    // radar and the group's first plot's (for two radars, the exact sample).
    const RadarIndex first = G.m[0].plot.radar;
    const int pi = pair_index[r * n_radars + first];
    if (pi < 0) return;
    const Pair& pr = *pairs[pi];
    PairSample ps;
    ps.z = pred.z;
    ps.h = pred.h;
    ps.R = pred.R;
    ps.slot = G.slot;
    const Mat23 Hf = -G.fused.Sensitivity(0);
    const bool new_is_i = r == pr.i;
    ps.H.leftCols<3>() = new_is_i ? L.J : Hf;
    ps.H.rightCols<3>() = new_is_i ? Hf : L.J;
    transponder.Update(a, pi, ps, b_lin);
  }

  Vec6 LinR(const Pair& pr) const {
    Vec6 c;
    c.head<3>() = radars[pr.i].bias.vec();
    c.tail<3>() = radars[pr.j].bias.vec();
    return c;
  }

  Eigen::VectorXd LinNetwork() const {
    Eigen::VectorXd lin(3 * n_radars);
    for (int r = 0; r < n_radars; ++r) lin.segment<3>(3 * r) = radars[r].bias.vec();
    return lin;
  }

  bool PairInitialised(const Pair& pr) const {
    return options.estimation.scheme == 4 ? pr.filter.initialised() : pr.bootstrapped;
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

  /// A radar's candidate estimate for publication.
  struct Candidate {
    bool have = false;
    Vec3 x = Vec3::Zero();
    Mat3 P = Mat3::Zero();
    Mat3 info = Mat3::Zero();  ///< data information (for the observability guard)
  };

  void FireBlock(TimeS close_time, double dt) {
    const auto& e = options.estimation;
    const int n = n_radars;
    BlockReport report;
    report.time_s = close_time;
    report.pairs = block_pairs;
    report.radar_reports.resize(n);
    std::vector<char> updated(n, 0);
    std::vector<Candidate> cand(n);
    if (network_mode) {
      FireNetwork(dt, &report, &updated, &cand);
    } else {
      FirePairs(dt, &report, &updated, &cand);
    }
    // Distributed fixed transponders: each radar's own estimator.
    std::vector<Candidate> ftc(n);
    if (!ft_filter.empty()) {
      for (int r = 0; r < n; ++r) {
        NetworkFilter& f = *ft_filter[r];
        f.Predict(q_per_s.head<3>(), dt);
        NetworkBlock& b = ft_block[r];
        b.Complete();
        if (b.samples() > 0) {
          const Eigen::VectorXd lin = radars[r].bias.vec();
          f.Update(b, lin);
          if (b.samples() >= e.min_pairs_per_block) updated[r] = 1;
        }
        if (f.initialised()) ftc[r] = {true, f.RadarMean(0), f.RadarCovariance(0), f.RadarDataInformation(0)};
        ft_block[r].Clear();
      }
    }
    // Publication: traffic (or network) estimate, fused with the distributed
    // fixed-transponder estimate; observability guard; single-transponder rule.
    for (int r = 0; r < n; ++r) {
      Radar& rd = radars[r];
      RadarEstimate& est = rd.estimate;
      est.pairs_in_block = rd.block_samples;
      RadarReport& rr = report.radar_reports[r];
      rr.samples = rd.block_samples;
      rr.fixed_transponder_plots = rd.block_ft_plots;
      Candidate c = cand[r];
      if (ftc[r].have) {
        if (c.have) {
          Candidate f;
          f.have = FuseIndependent(c.x, c.P, ftc[r].x, ftc[r].P, &f.x, &f.P);
          f.info = c.info + ftc[r].info;
          if (f.have) c = f;
        } else {
          c = ftc[r];
        }
      }
      bool publish = false;
      bool constrained = false;
      // First publication only in a block that passed the radar's guard.
      if (c.have && (rd.ever_estimated || updated[r])) {
        if (ScaledConditionNumber3(c.info) < e.max_condition_number && WithinPrior(c.P)) {
          publish = true;
        } else if (rd.ft_plots >= e.min_pairs_per_block) {
          Mat3 ic = c.info;
          const double sk = e.fixed_transponder_range_gain_sigma;
          ic(kRangeGain, kRangeGain) += 1.0 / (sk * sk);
          if (ScaledConditionNumber3(ic) < e.max_condition_number) {
            ConstrainRangeGain(sk, &c.x, &c.P);
            publish = constrained = WithinPrior(c.P);
          }
        }
      }
      if (publish) {
        rd.bias = RadarBias::FromVec(c.x);
        est.bias = rd.bias;
        est.covariance = c.P;
        rd.ever_estimated = true;
        rd.constrained = constrained;
      }
      rr.range_gain_constrained = rd.ever_estimated && rd.constrained;
      if (!rd.ever_estimated) {
        est.status = EstimateStatus::kNoEstimate;
      } else if (updated[r]) {
        est.status = EstimateStatus::kValid;
        est.blocks_without_data = 0;
      } else if (finishing && est.status == EstimateStatus::kValid) {
        // The partial block at the end of the data is short by construction:
        // too few pairs there is no sign of an outage, so a valid radar stays valid.
      } else {
        est.blocks_without_data++;
        est.status = est.blocks_without_data >= e.stale_after_blocks ? EstimateStatus::kStale
                                                                     : EstimateStatus::kUnobservable;
      }
      rd.block_samples = 0;
      rd.block_ft_plots = 0;
    }
    // Transponder filters restart from the joint posteriors (nuisance mode).
    if (e.transponder_nuisance && options.transponder.enabled) RestartTransponders();
    RetireAircraft(close_time);
    ++lin_epoch;  // corrections and delays changed: open groups are rebuilt
    block_pairs = 0;
    ft_block_samples = 0;
    counters.blocks++;
    report.block = counters.blocks - 1;
    report.radars.reserve(n);
    for (const auto& r : radars) report.radars.push_back(r.estimate);
    if (callback) callback(report);
  }

  // Observed at all: the posterior σ of every term below the configured
  // (weak) prior σ. A radar's marginal can be well-conditioned and still carry
  // nothing but the other radars' weak priors (one aircraft at one place).
  bool WithinPrior(const Mat3& P) const {
    for (int k = 0; k < 3; ++k)
      if (!(P(k, k) < gate_prior_cov(k, k))) return false;
    return true;
  }

  // Scheme 4, network coupling: one update of the joint filter.
  void FireNetwork(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) {
    const auto& e = options.estimation;
    const int n = n_radars;
    net->Predict(q_per_s.head<3>(), dt);
    for (auto& ac : aircraft_state)  // open groups: their information so far
      if (ac.active) FlushGroup(ac.group);
    net_block.Complete();
    net_ft_block.Complete();
    Eigen::VectorXd lin = LinNetwork();
    // Cold start (see Bootstrap): Gauss–Newton over the first block's groups.
    if (!net->initialised() && !net_boot.empty() && net_block.samples() > 0 && e.bootstrap_iterations > 0)
      BootstrapNetwork(&lin);
    if (net_ft_block.samples() > 0) {
      net_ft_block.Shift(lin - LinNetwork());
      net_block.AddBlock(net_ft_block);
    }
    // Per-radar observability guard on the block: enough measurements, and
    // a well-conditioned diagonal block of the block's information with the
    // delays eliminated (the radar's information given the others').
    // O(slots · radars per slot); the block-alone solve is not needed.
    std::vector<Mat3> reduced(n, Mat3::Zero());
    for (int r = 0; r < n; ++r) reduced[r] = net_block.Lrr.block<3, 3>(3 * r, 3 * r);
    const std::vector<double>& sp = net->slot_prior_info();
    for (int sidx : net_block.touched) {
      const NetworkBlock::Slot& sl = net_block.slots[sidx];
      const double d = sl.lbb + sp[sidx];
      if (!(d > 0.0)) continue;
      for (int k = 0; k < sl.lrb.n; ++k) reduced[sl.lrb.radar[k]].noalias() -= sl.lrb.v[k] * sl.lrb.v[k].transpose() / d;
    }
    for (int r = 0; r < n; ++r) {
      const int cnt = net_block.count(r);
      if (cnt == 0) continue;
      bool ok = cnt >= e.min_pairs_per_block;
      if (ok) {
        Mat3 D = reduced[r];
        ok = ScaledConditionNumber3(D) < e.max_condition_number;
        if (!ok && radars[r].block_ft_plots > 0) {
          const double sk = e.fixed_transponder_range_gain_sigma;
          D(kRangeGain, kRangeGain) += 1.0 / (sk * sk);
          ok = ScaledConditionNumber3(D) < e.max_condition_number;
        }
      }
      if (ok) {
        (*updated)[r] = 1;
      } else {
        counters.blocks_unobservable++;
      }
    }
    if (net_block.samples() > 0) {
      net->Update(net_block, lin);
      report->pair_filters_updated = 1;
    }
    for (auto& pp : pairs) {
      Pair& pr = *pp;
      PairReport rep;
      rep.i = pr.i;
      rep.j = pr.j;
      rep.pairs = pr.block_pairs;
      rep.observable = (*updated)[pr.i] && (*updated)[pr.j] && pr.block_pairs > 0;
      rep.reason = rep.observable ? "" : (pr.block_pairs == 0 ? "no data" : "radar not observable in this block");
      if (rep.observable) {  // network coupling: the joint filter's estimate (no pair-alone estimate)
        rep.block_estimate.head<3>() = net->RadarMean(pr.i);
        rep.block_estimate.tail<3>() = net->RadarMean(pr.j);
        rep.block_sigma = net->PairCovariance(pr.i, pr.j).diagonal().cwiseSqrt();
      }
      report->pair_reports.push_back(rep);
      pr.block_pairs = 0;
    }
    if (net->initialised()) {
      for (int r = 0; r < n; ++r)
        (*cand)[r] = {true, net->RadarMean(r), net->RadarCovariance(r), net->RadarDataInformation(r)};
    }
    net_block.Clear();
    net_ft_block.Clear();
    if (net->initialised()) std::vector<BootGroup>().swap(net_boot);
    else net_boot.clear();
    // Aircraft whose delay slot's coupling filled up get a fresh slot.
    for (auto& ac : aircraft_state) {
      if (!ac.reslot || ac.net_slot < 0) continue;
      net->RemoveSlot(ac.net_slot);
      ac.net_slot = -1;
      ac.reslot = false;
      ac.slot_radars = 0;
      ac.group.n = 0;  // flushed above; the next plot starts a group on the new slot
    }
  }

  // Gauss–Newton over the network's first block, as Bootstrap does for a pair.
  void BootstrapNetwork(Eigen::VectorXd* lin) {
    Eigen::VectorXd delta;
    Eigen::MatrixXd cov;
    const std::vector<double>& sp = net->slot_prior_info();
    if (!SolveNetworkBlock(net_block, sp, diffuse_diag, &delta, &cov)) return;
    Eigen::VectorXd x = *lin;
    bool replayed = false;
    for (int it = 0; it < options.estimation.bootstrap_iterations; ++it) {
      const Eigen::VectorXd step = delta;
      x += step;
      net_scratch.Clear();
      for (const BootGroup& bg : net_boot) ReplayBoot(bg, x, &net_scratch);
      net_scratch.Complete();
      Eigen::VectorXd next;
      Eigen::MatrixXd next_cov;
      if (!SolveNetworkBlock(net_scratch, sp, diffuse_diag, &next, &next_cov)) {
        x -= step;
        break;
      }
      replayed = true;
      delta = next;
      cov = next_cov;
      bool small = true;
      for (Eigen::Index k = 0; k < step.size(); ++k)
        small = small && std::abs(step[k]) < 1e-9 * std::sqrt(cov(k, k)) + 1e-15;
      if (small) break;
    }
    if (!replayed) return;
    std::swap(net_block, net_scratch);
    *lin = x;
  }

  // Schemes 1–3 and scheme 4 with coupling pair: the pairs' block estimates.
  void FirePairs(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) {
    const auto& e = options.estimation;
    const int n = n_radars;
    const int scheme = e.scheme;
    const Vec3 q3 = q_per_s.head<3>();
    // Schemes 1–2: per radar, the pairs' block estimates of this block.
    std::vector<std::vector<Contribution>> block_contrib(scheme <= 2 ? n : 0);
    for (auto& pp : pairs) {
      Pair& pr = *pp;
      BlockEstimate est = SolveBlock(pr);
      if (scheme == 4) pr.filter.Predict(q_per_s, dt);
      if (scheme == 3) {
        pr.fi.Predict(q3, dt);
        pr.fj.Predict(q3, dt);
      }
      Vec6 lin = LinR(pr);
      const Vec6 lin0 = lin;
      if (est.observable) {
        if (!PairInitialised(pr) && !pr.bootstrap.empty()) est = Bootstrap(pr, est, &lin);
        const Vec6 total = lin + est.delta;
        switch (scheme) {
          case 4:
            if (est.use_arrow)
              pr.filter.UpdateArrow(e.estimator == Estimator::kEkf ? pr.ekf.arrow() : pr.acc.info(), lin);
            else
              pr.filter.UpdatePseudo(est.info, est.info_vec, lin);
            break;
          case 3:
            pr.fi.Update(total.head<3>(), est.cov.topLeftCorner<3, 3>());
            pr.fj.Update(total.tail<3>(), est.cov.bottomRightCorner<3, 3>());
            break;
          default:
            // Scheme 1 combines the totals, scheme 2 the differential
            // corrections over the radar's current correction lin0.
            if (pr.for_i)
              block_contrib[pr.i].push_back({scheme == 1 ? Vec3(total.head<3>()) : Vec3(total.head<3>() - lin0.head<3>()),
                                             est.cov.topLeftCorner<3, 3>()});
            if (pr.for_j)
              block_contrib[pr.j].push_back({scheme == 1 ? Vec3(total.tail<3>()) : Vec3(total.tail<3>() - lin0.tail<3>()),
                                             est.cov.bottomRightCorner<3, 3>()});
            break;
        }
        pr.bootstrapped = true;
        report->pair_filters_updated++;
        if (pr.for_i) (*updated)[pr.i] = 1;
        if (pr.for_j) (*updated)[pr.j] = 1;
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
      report->pair_reports.push_back(rep);
      pr.acc.Clear();
      if (PairInitialised(pr)) std::vector<RawPair>().swap(pr.bootstrap);
      else pr.bootstrap.clear();
      pr.ekf_ready = false;
      if (e.estimator == Estimator::kEkf) ResetEkf(pr);
      pr.block_pairs = 0;
    }
    std::vector<Contribution> contrib;
    for (int r = 0; r < n; ++r) {
      Candidate& c = (*cand)[r];
      if (scheme <= 2) {
        // Combination of this block's estimates, then the radar's time filter.
        Radar& rd = radars[r];
        rd.filter.Predict(q3, dt);
        Vec3 m;
        Mat3 C;
        if (Combine(block_contrib[r], e.combination, &m, &C)) {
          if (scheme == 2) m += rd.bias.vec();  // measured totals = correction + combined δ
          rd.filter.Update(m, C);
        }
        if (rd.filter.initialised()) c = {true, rd.filter.x(), rd.filter.P(), Mat3::Zero()};
      } else {
        // Per-radar combination of the pair filters (paper §5–6).
        contrib.clear();
        for (auto& pp : pairs) {
          const Pair& pr = *pp;
          if (!PairInitialised(pr)) continue;
          if (scheme == 4) {
            if (pr.i == r && pr.for_i) contrib.push_back({pr.filter.x().head<3>(), pr.filter.P().topLeftCorner<3, 3>()});
            if (pr.j == r && pr.for_j)
              contrib.push_back({pr.filter.x().tail<3>(), pr.filter.P().bottomRightCorner<3, 3>()});
          } else {
            if (pr.i == r && pr.for_i && pr.fi.initialised()) contrib.push_back({pr.fi.x(), pr.fi.P()});
            if (pr.j == r && pr.for_j && pr.fj.initialised()) contrib.push_back({pr.fj.x(), pr.fj.P()});
          }
        }
        Vec3 x;
        Mat3 P;
        if (Combine(contrib, e.combination, &x, &P)) c = {true, x, P, Mat3::Zero()};
      }
      // The pairs' guard already judged observability: the combined
      // information passes the publication guard.
      if (c.have && !InvertSpd3(c.P, &c.info)) c.have = false;
    }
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
    if (network_mode) {
      for (std::size_t a = 0; a < aircraft_state.size(); ++a) {
        Aircraft& ac = aircraft_state[a];
        if (!ac.active || ac.net_slot < 0 || !net->initialised()) continue;
        if (transponder.updates(static_cast<AircraftIndex>(a)) == 0) continue;
        const double var = net->slot_variance(ac.net_slot);
        transponder.Restart(static_cast<AircraftIndex>(a), net->slot_bias(ac.net_slot), var);
        transponder_restarted[a] = 1;
        ac.slot_var = var;  // the gate's cache for the next block (FireBlock increments the epoch)
        ac.slot_var_epoch = lin_epoch + 1;
      }
      return;
    }
    if (options.estimation.scheme != 4) return;  // schemes 1–3 carry no delay across blocks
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
      if (ac.net_slot >= 0) net->RemoveSlot(ac.net_slot);
      ac = Aircraft{};  // its transponder estimate stays readable (TransponderFilter)
    }
  }

  // ------------------------------------------------------------ checkpoint
  PipelineCheckpoint Checkpoint() const {
    PipelineCheckpoint cp;
    cp.blocks = counters.blocks;
    cp.data_time = data_time;
    for (int r = 0; r < n_radars; ++r) cp.radars.push_back({options.network.radars[r].id, radars[r].estimate});
    for (std::size_t a = 0; a < registry.size(); ++a) {
      const auto ai = static_cast<AircraftIndex>(a);
      if (ai >= static_cast<AircraftIndex>(transponder.size()) || transponder.updates(ai) == 0) continue;
      TransponderEstimate t;
      t.bias_m = transponder.bias(ai);
      t.sigma_m = std::sqrt(TransponderVariance(ai));
      t.plots = transponder.plots(ai);
      t.updates = transponder.updates(ai);
      cp.transponders.push_back({registry.Name(ai), t});
    }
    return cp;
  }

  bool Resume(const PipelineCheckpoint& cp, std::string* error) {
    auto fail = [&](const std::string& m) {
      if (error) *error = m;
      return false;
    };
    if (started || counters.plots_in > 0) return fail("resume must come before the first plot");
    std::vector<char> have(n_radars, 0);
    std::vector<Mat3> info(n_radars, Mat3::Zero());
    for (const auto& cr : cp.radars) {
      const RadarIndex r = options.network.Find(cr.id);
      if (r < 0 || cr.estimate.status == EstimateStatus::kNoEstimate) continue;
      const RadarEstimate& e = cr.estimate;
      if (!e.bias.vec().allFinite() || !InvertSpd3(e.covariance, &info[r]))
        return fail("radar " + cr.id + ": estimate or covariance not finite / not positive definite");
      have[r] = 1;
    }
    for (int r = 0; r < n_radars; ++r) {
      if (!have[r]) continue;
      const RadarEstimate* e = nullptr;
      for (const auto& cr : cp.radars)
        if (cr.id == options.network.radars[r].id) e = &cr.estimate;
      Radar& rd = radars[r];
      rd.bias = e->bias;
      rd.estimate = *e;
      rd.estimate.pairs_in_block = 0;
      rd.ever_estimated = true;
      rd.filter.Resume(e->bias.vec(), e->covariance);
    }
    // Filters start from the checkpointed estimates as priors.
    auto radar_info = [&](int r) { return have[r] ? info[r] : Mat3(radar_prior_info.asDiagonal()); };
    for (auto& pp : pairs) {
      Pair& pr = *pp;
      if (!have[pr.i] && !have[pr.j]) continue;
      Vec6 x;
      x.head<3>() = radars[pr.i].bias.vec();
      x.tail<3>() = radars[pr.j].bias.vec();
      Mat6 L = Mat6::Zero();
      L.topLeftCorner<3, 3>() = radar_info(pr.i);
      L.bottomRightCorner<3, 3>() = radar_info(pr.j);
      pr.filter.Restore(x, L, {}, 1);
      if (have[pr.i]) pr.fi.Resume(radars[pr.i].estimate.bias.vec(), radars[pr.i].estimate.covariance);
      if (have[pr.j]) pr.fj.Resume(radars[pr.j].estimate.bias.vec(), radars[pr.j].estimate.covariance);
    }
    if (net) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(3 * n_radars);
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(3 * n_radars, 3 * n_radars);
      for (int r = 0; r < n_radars; ++r) {
        x.segment<3>(3 * r) = radars[r].bias.vec();
        L.block<3, 3>(3 * r, 3 * r) = radar_info(r);
      }
      net->Resume(x, L);
    }
    for (const auto& t : cp.transponders) {
      if (!std::isfinite(t.estimate.bias_m) || !(t.estimate.sigma_m > 0.0) || !std::isfinite(t.estimate.sigma_m))
        return fail("transponder " + t.aircraft + ": bias or sigma not finite / not positive");
      const AircraftIndex a = registry.Intern(t.aircraft);
      if (a < 0) continue;
      EnsureAircraft(a);
      transponder.Restart(a, t.estimate.bias_m, t.estimate.sigma_m * t.estimate.sigma_m);
      TransponderFilter::State st = transponder.state(a);
      st.plots = t.estimate.plots;
      st.updates = std::max<std::int64_t>(t.estimate.updates, 1);
      transponder.SetState(a, st);
      transponder_restarted[a] = 1;
    }
    counters.blocks = cp.blocks;
    return true;
  }

  void Finish() {
    if (!started) return;
    if (block_pairs == 0 && ft_block_samples == 0) return;
    const double T = options.estimation.block_period_s;
    // The partial block closes at the last data time.
    finishing = true;
    FireBlock(std::max(data_time, current_block * T), data_time - current_block * T);
    finishing = false;
    current_block++;
  }

  bool finishing = false;  ///< FireBlock called by Finish() for the partial last block
  PipelineOptions options;
  FlatProjection flat;
  std::shared_ptr<const PlaneProjection> custom_projection;
  const PlaneProjection* projection;
  int n_radars = 0;
  bool network_mode = false;
  std::vector<Radar> radars;
  std::vector<std::unique_ptr<Pair>> pairs;
  std::vector<int> pair_index;
  std::vector<Aircraft> aircraft_state;
  std::vector<char> transponder_restarted;
  TransponderFilter transponder;
  AircraftRegistry registry;
  Counters counters;
  Mat6 prior_info;       ///< filters' initial information (diffuse)
  Mat6 gate_prior_info;  ///< configured prior
  Mat6 gate_prior_cov;
  Vec3 radar_prior_info = Vec3::Zero();
  double slot_prior_info = 0.0;
  Vec6 q_per_s = Vec6::Zero();
  Vec6 plant = Vec6::Zero();
  bool started = false;
  std::int64_t current_block = 0;
  TimeS data_time = -std::numeric_limits<double>::infinity();
  int block_pairs = 0;
  int ft_block_samples = 0;
  // network coupling
  std::unique_ptr<NetworkFilter> net;
  NetworkBlock net_block, net_ft_block, net_scratch;
  Eigen::VectorXd diffuse_diag;
  std::vector<BootGroup> net_boot;
  std::uint64_t lin_epoch = 1;
  // fixed transponders
  std::vector<FixedTransponderState> ft_state;
  std::vector<int> ft_of_aircraft;
  std::vector<std::unique_ptr<NetworkFilter>> ft_filter;  ///< distributed, per radar
  std::vector<NetworkBlock> ft_block;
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
PipelineCheckpoint Pipeline::Checkpoint() const { return impl_->Checkpoint(); }
bool Pipeline::Resume(const PipelineCheckpoint& checkpoint, std::string* error) {
  return impl_->Resume(checkpoint, error);
}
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
