// The pipeline's counters, each declared once (docs/design.md "DDS": the
// counters are implemented once, on every path):
// SSRBIAS_PIPELINE_COUNTERS is the one list. Every surface is generated from
// it — the Counters struct below, the summary JSON's "counts"
// (io/summary.cpp), the /metrics families (ops/metrics.cpp), the named
// ServiceStatus fields and their reading back by the replay
// (dds/status_counters.cpp) — so a counter added here appears everywhere, and
// a surface that cannot carry it does not compile.
//
// Columns: X(member, summary key, Prometheus name, unit, help)
//   member          the Counters field and the ServiceStatus field (IDL)
//   summary key     its key in the summary JSON's "counts" (a few keep the
//                   names the summary had before the table)
//   Prometheus name its /metrics counter family
//   unit            what one count is
//   help            one sentence, the /metrics HELP text
//
// The per-reason refusals (Counters::rejected, by Reject) are the one
// counter with a second dimension: each surface writes them by reason next to
// the table (summary "rejected" + "rejected_by_reason", ServiceStatus
// plots_rejected + rejected, /metrics per radar and reason).
#pragma once

#include "ssrbias/core/types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

// clang-format off
#define SSRBIAS_PIPELINE_COUNTERS(X)                                                                              \
  X(plots_in, "plots", "ssrbias_pipeline_plots_total", "plots",                                                   \
    "Plots given to the pipeline (summary: with the lines the plot reader skipped).")                            \
  X(pairs, "pairs", "ssrbias_pairs_total", "pairs", "Measurement pairs accumulated for estimation.")              \
  X(blocks, "blocks", "ssrbias_blocks_total", "blocks",                                                            \
    "Estimation blocks fired (every block_period_s of data time).")                                               \
  X(plots_accepted, "accepted", "ssrbias_plots_accepted_total", "plots",                                          \
    "Plots that passed the pipeline's validation.")                                                               \
  X(tracks_in, "tracks", "ssrbias_tracks_in_total", "tracks",                                                     \
    "Tracks given to the pipeline (summary: with the lines the track reader skipped).")                          \
  X(tracks_rejected, "tracks_rejected", "ssrbias_tracks_rejected_total", "tracks",                                \
    "Tracks refused (non-finite velocity, no identity).")                                                         \
  X(pairs_gated, "pairs_gated", "ssrbias_pairs_gated_total", "pairs", "Pairs refused by the chi-square gate.")    \
  X(pairs_no_velocity, "pairs_no_velocity", "ssrbias_pairs_no_velocity_total", "pairs",                           \
    "Pairs not formed: no velocity to extrapolate with yet.")                                                     \
  X(blocks_unobservable, "blocks_unobservable", "ssrbias_blocks_unobservable_total", "pair-blocks",               \
    "Pair-blocks (network: radar-blocks) refused by the observability guard.")                                    \
  X(plots_kinematic_outlier, "plots_kinematic_outlier", "ssrbias_plots_kinematic_outlier_total", "plots",         \
    "Plots kept out of estimation: far from their own aircraft's predicted position (still forwarded).")          \
  X(plots_same_scan, "plots_same_scan", "ssrbias_plots_same_scan_total", "plots",                                 \
    "Plots kept out of estimation: a second plot of the aircraft from the radar in one scan (still forwarded).")  \
  X(plots_identity_conflict, "plots_identity_conflict", "ssrbias_plots_identity_conflict_total", "plots",         \
    "Plots kept out of estimation: their identity contradicts their aircraft's (tracker swap, address under two " \
    "tracks, ambiguous Mode 3/A code; still forwarded).")                                                         \
  X(identity_swap, "identity_swap", "ssrbias_identity_swap_total", "plots",                                       \
    "Identity conflicts: the track's established Mode S address differs.")                                        \
  X(identity_address_two_tracks, "identity_address_two_tracks", "ssrbias_identity_address_two_tracks_total",      \
    "plots", "Identity conflicts: the Mode S address is established under another live track.")                   \
  X(identity_ambiguous_code, "identity_ambiguous_code", "ssrbias_identity_ambiguous_code_total", "plots",         \
    "Identity conflicts: a Mode 3/A-only identity whose code two aircraft carry.")                                \
  X(pairs_downweighted, "pairs_downweighted", "ssrbias_pairs_downweighted_total", "group innovations",            \
    "Group innovations the robust loss gave a weight below 1.")                                                   \
  X(bias_jumps, "bias_jumps", "ssrbias_bias_jumps_total", "jumps", "Radar bias jumps detected (all radars).")     \
  X(pairs_manoeuvre, "pairs_manoeuvre", "ssrbias_pairs_manoeuvre_total", "pairs",                                 \
    "Pairs (network: group members) not formed: the aircraft manoeuvres (own kinematics not trusted).")           \
  X(fixed_transponder_plots, "fixed_transponder_plots", "ssrbias_fixed_transponder_plots_total", "plots",         \
    "Plots recognised as fixed transponders.")                                                                    \
  X(mode_c_implausible, "mode_c_implausible", "ssrbias_mode_c_implausible_total", "plots",                        \
    "Plots whose Mode C was not used (flight level out of range, slant range unreachable).")                      \
  X(clock_jumps, "clock_jumps", "ssrbias_clock_jumps_total", "epoch changes",                                     \
    "Network clock epochs changed (a radar's time stamps jumped).")                                               \
  X(plots_shed, "plots_shed", "ssrbias_plots_shed_total", "plots",                                                \
    "Plots corrected and forwarded but kept out of estimation under overload.")
// clang-format on

namespace ssrbias {

/// The pipeline's counters since it was built: one field per table entry,
/// plus the refusals by reason.
struct Counters {
#define SSRBIAS_COUNTER_MEMBER(member, key, metric, unit, help) std::int64_t member = 0;
  SSRBIAS_PIPELINE_COUNTERS(SSRBIAS_COUNTER_MEMBER)
#undef SSRBIAS_COUNTER_MEMBER
  /// Plots refused by the pipeline's validation, by Reject (index 0, kNone, unused).
  std::array<std::int64_t, static_cast<int>(Reject::kCount)> rejected{};
  /// Sum of `rejected`.
  [[nodiscard]] std::int64_t plots_rejected() const;
};

/// One entry of the counter table.
struct CounterInfo {
  const char* name;         ///< Counters member and ServiceStatus field
  const char* summary_key;  ///< key in the summary JSON's "counts"
  const char* metric;       ///< Prometheus family
  const char* unit;
  const char* help;
  std::int64_t Counters::*member;
};

inline constexpr CounterInfo kCounterTable[] = {
#define SSRBIAS_COUNTER_ENTRY(member, key, metric, unit, help) {#member, key, metric, unit, help, &Counters::member},
    SSRBIAS_PIPELINE_COUNTERS(SSRBIAS_COUNTER_ENTRY)
#undef SSRBIAS_COUNTER_ENTRY
};
inline constexpr std::size_t kCounterCount = std::size(kCounterTable);

/// The table index of a member (kCounterCount for a member not in the table).
constexpr std::size_t CounterIndex(std::int64_t Counters::*member) {
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    if (kCounterTable[i].member == member) return i;
  }
  return kCounterCount;
}

}  // namespace ssrbias
