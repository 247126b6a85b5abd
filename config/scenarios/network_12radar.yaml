# A twelve-radar network (paper §5): SSRs on a 4 × 3 grid, 150 km apart,
# each with a 250 km (135 NM) instrumented range, so a radar shares coverage
# with its neighbours but not with the far side of the network: pairs whose
# common coverage is empty bring no measurement pairs and are refused by the
# observability guard (min_pairs_per_block, max_condition_number). Biases of
# the paper's order, different for every radar; 120 aircraft over the whole
# area, drawn from the run seed, delays N(0, 30 m).
#
# Used by tools/compare_schemes.sh (docs/results/network.md) and the Monte Carlo tests.
#
#   ssrbias-sim --scenario config/scenarios/network_12radar.yaml --out run12/
name: network_12radar
seed: 1212
duration_s: 600
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 51, position: {x_m: -225000, y_m: -150000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.5,
     bias: {range_bias_m: 46.9, range_gain: 8.565e-05, azimuth_bias_deg: -0.060}}
  - {id: R2, sac: 25, sic: 52, position: {x_m: -75000, y_m: -150000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 5,
     bias: {range_bias_m: 47.4, range_gain: 2.226e-04, azimuth_bias_deg: -0.038}}
  - {id: R3, sac: 25, sic: 53, position: {x_m: 75000, y_m: -150000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.8,
     bias: {range_bias_m: -117.8, range_gain: 9.057e-05, azimuth_bias_deg: -0.013}}
  - {id: R4, sac: 25, sic: 54, position: {x_m: 225000, y_m: -150000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 4,
     bias: {range_bias_m: -27.5, range_gain: 2.204e-04, azimuth_bias_deg: -0.011}}
  - {id: R5, sac: 25, sic: 55, position: {x_m: -225000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.5,
     bias: {range_bias_m: -102.0, range_gain: -7.274e-05, azimuth_bias_deg: 0.057}}
  - {id: R6, sac: 25, sic: 56, position: {x_m: -75000, y_m: 0},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 5,
     bias: {range_bias_m: -86.1, range_gain: -1.849e-04, azimuth_bias_deg: -0.059}}
  - {id: R7, sac: 25, sic: 57, position: {x_m: 75000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.8,
     bias: {range_bias_m: -75.5, range_gain: -1.501e-04, azimuth_bias_deg: 0.043}}
  - {id: R8, sac: 25, sic: 58, position: {x_m: 225000, y_m: 0},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 4,
     bias: {range_bias_m: 67.7, range_gain: 1.853e-04, azimuth_bias_deg: -0.058}}
  - {id: R9, sac: 25, sic: 59, position: {x_m: -225000, y_m: 150000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.5,
     bias: {range_bias_m: 55.6, range_gain: 2.665e-04, azimuth_bias_deg: 0.044}}
  - {id: R10, sac: 25, sic: 60, position: {x_m: -75000, y_m: 150000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 5,
     bias: {range_bias_m: -45.2, range_gain: 1.408e-04, azimuth_bias_deg: -0.011}}
  - {id: R11, sac: 25, sic: 61, position: {x_m: 75000, y_m: 150000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 250000, scan_period_s: 4.8,
     bias: {range_bias_m: 23.3, range_gain: -1.055e-04, azimuth_bias_deg: 0.012}}
  - {id: R12, sac: 25, sic: 62, position: {x_m: 225000, y_m: 150000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 250000, scan_period_s: 4,
     bias: {range_bias_m: -97.2, range_gain: -2.383e-04, azimuth_bias_deg: -0.019}}

random_aircraft:
  count: 120
  area: {x_min_m: -300000, x_max_m: 300000, y_min_m: -220000, y_max_m: 220000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
