# Throughput scenario for the replay benchmark: four radars on a 200 km square,
# 600 random aircraft manoeuvring over the network for 33 min
# = 600 aircraft × 2000 s × (1/4 + 1/4.5 + 1/4 + 1/5 scans/s) ≈ 1.1 M plots.
#
#   ssrbias-sim --scenario config/scenarios/throughput_4radar.yaml --out big/
#   ssrbias-sim --scenario config/scenarios/throughput_4radar.yaml --out big/ --plots-only 1000000
#
# Biases of the paper's order (§8), different per radar; random delays
# N(0, 10 m) on every aircraft. The traffic layout is fixed (random_aircraft.seed)
# so every run seed flies the same aircraft.
name: throughput_4radar
seed: 1
duration_s: 2000
track_period_s: 4          # one track state per aircraft per scan
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 21, position: {x_m: -100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}}
  - {id: R2, sac: 25, sic: 22, position: {x_m: 100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4.5,
     bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}}
  - {id: R3, sac: 25, sic: 23, position: {x_m: 100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.02}}
  - {id: R4, sac: 25, sic: 24, position: {x_m: -100000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 5,
     bias: {range_bias_m: -20, range_gain: 1.5e-4, azimuth_bias_deg: -0.05}}

random_aircraft:
  count: 600
  seed: 600
  area: {x_min_m: -200000, x_max_m: 200000, y_min_m: -200000, y_max_m: 200000}
  speed_mps: [100, 260]
  flight_level: [100, 400]
  transponder_sigma_m: 10
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
