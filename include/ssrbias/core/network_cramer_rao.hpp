// Cramér–Rao bound of a network's radar biases for the measurements the
// network filter uses (scheme 4, coupling network): the plot groups of
// network_filter.hpp, each group's unknown aircraft position eliminated, one
// delay nuisance per aircraft with its prior N(0, σ_b²) and one per fixed
// transponder with its calibration prior — the Bayesian bound of the model
// the estimator uses (docs/design.md "judge accuracy against the bound of the model
// you estimate").
//
// Independent of the estimator's code: the groups are formed by the same
// rule (one plot per radar, within the pair gap of the first, velocity
// available) but without the χ² gate, the Jacobians are taken at the TRUE
// biases, and each group's information is computed as a dense generalised
// least squares of the stacked plots y_k = x₀ + v·(t_k − t₀) + w_k + A_k θ +
// n_k, with the extrapolation error w_k to the first plot's time and the
// diffuse position x₀ eliminated:
//   F = Aᵀ C⁻¹ A − Aᵀ C⁻¹ E (Eᵀ C⁻¹ E)⁻¹ Eᵀ C⁻¹ A,   E = [I₂; …; I₂],
//   C = blockdiag(R_k + q_k·I₂).
//
// ADS-B (adsb, optional): a group whose first plot carries a Mode S address
// with reports bracketing its time (at most adsb.max_gap_s apart, NACp at
// least adsb.min_nacp) gets one more row block, the linearly interpolated
// report: y_a = x₀ + e_a, A_a = 0, Cov(e_a) = σ_a²·I (the larger of the two
// reports' NACp σ²) — the position is then no longer free. A group of one
// plot and a report counts too (a radar with no partner). Addresses in
// adsb_excluded (bad avionics) are left out, as the estimator's judge does.
//
// (The pair-wise bound of cramer_rao.hpp sums every pair difference as if
// independent; with more than two radars a plot is then counted once per
// partner radar, and that bound is optimistic by up to √(N/2).)
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/core/cramer_rao.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

#include <string>
#include <vector>

namespace ssrbias {

/// plots, tracks: time-ordered. aircraft_ids (optional): identity of each
/// AircraftIndex, to recognise the fixed transponders' plots. projection: the
/// plane projection the service uses (nullptr = the paper's flat one); plot
/// heights come from Mode C as in the pipeline.
CramerRaoResult NetworkCramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                                      const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                                      const std::vector<std::string>* aircraft_ids = nullptr,
                                      const PlaneProjection* projection = nullptr,
                                      const std::vector<AdsbReport>* adsb = nullptr,
                                      const std::vector<std::uint32_t>* adsb_excluded = nullptr);

}  // namespace ssrbias
