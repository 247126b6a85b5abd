# The four-radar network of network_4radar.yaml with time-stamp biases
# (docs/design.md, time-stamp bias: a plot detected at t is stamped t + Δt):
# R1 +40 ms, R2 −25 ms, R3 0, R4 +10 ms — a front-end clock off by tens of
# milliseconds moves a 250 m/s aircraft by up to 10 m along its track.
# The service estimates them (estimation.time_bias: true); radar pairs see
# only their differences, the network-common Δt (here +6.25 ms) stays at
# its prior.
#
# Used by tests/montecarlo/time_bias_montecarlo_test.cpp (the bound, NEES,
# and what the 3-term model makes of such data) and docs/results/time-bias.md.
#
#   ssrbias-sim --scenario config/scenarios/time_bias_4radar.yaml --out runtb/
#   ssrbias-replay --config runtb/config.yaml --plots runtb/plots.csv --tracks runtb/tracks.csv --summary runtb/summary.json
name: time_bias_4radar
seed: 4013
duration_s: 600
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 41, position: {x_m: -100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04},
     time_bias_s: 0.040}
  - {id: R2, sac: 25, sic: 42, position: {x_m: 100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4.5,
     bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03},
     time_bias_s: -0.025}
  - {id: R3, sac: 25, sic: 43, position: {x_m: 100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.02},
     time_bias_s: 0.0}
  - {id: R4, sac: 25, sic: 44, position: {x_m: -100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 5,
     bias: {range_bias_m: -20, range_gain: 1.5e-4, azimuth_bias_deg: -0.05},
     time_bias_s: 0.010}

random_aircraft:
  count: 20
  area: {x_min_m: -250000, x_max_m: 250000, y_min_m: -250000, y_max_m: 250000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes, time_bias: true}
  transponder: {enabled: true}
