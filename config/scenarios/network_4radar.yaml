# A four-radar network (paper §5–§6): four SSRs on the corners of a 200 km
# square, all coverages overlapping, so every radar is in N − 1 = 3 pairs and
# every plot can serve three pairs. Biases of the paper's order (§8),
# different per radar; two older radars (σ 30 m / 0.05°), two Mode S radars
# (15 m / 0.035°), scan periods 4–5 s so that the antennas drift in phase.
# Twenty aircraft, drawn from the run seed (each Monte Carlo run flies new
# traffic), with transponder delays N(0, 30 m) — the fleet distribution the
# estimator assumes (estimation.transponder_prior_sigma_m).
#
# Used by tests/montecarlo/network_montecarlo_test.cpp (scheme 4 at the
# network Cramér–Rao bound, NEES) and tools/compare_schemes.sh (docs/results/network.md).
#
#   ssrbias-sim --scenario config/scenarios/network_4radar.yaml --out run4/
#   ssrbias-replay --config run4/config.yaml --plots run4/plots.csv --tracks run4/tracks.csv --summary run4/summary.json
name: network_4radar
seed: 4004
duration_s: 600
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 41, position: {x_m: -100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}}
  - {id: R2, sac: 25, sic: 42, position: {x_m: 100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4.5,
     bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}}
  - {id: R3, sac: 25, sic: 43, position: {x_m: 100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.02}}
  - {id: R4, sac: 25, sic: 44, position: {x_m: -100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 5,
     bias: {range_bias_m: -20, range_gain: 1.5e-4, azimuth_bias_deg: -0.05}}

random_aircraft:
  count: 20
  area: {x_min_m: -250000, x_max_m: 250000, y_min_m: -250000, y_max_m: 250000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
