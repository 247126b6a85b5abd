# Robustness on faulty plot streams: the paper's two radars (§8 geometry and biases) for
# 40 min, twenty random aircraft with delays N(0, 30 m) (the fleet the
# estimator assumes), and 3.5% faulty plots as real streams have them:
# 1% reflections keeping the identity (azimuth ±5–40°, range ±3 km), 2%
# carrying another aircraft's identity, 0.5% with a range 2–8 km off.
# Set the rates to 0 for the clean reference.
#
# Used by tests/montecarlo/robust_montecarlo_test.cpp and tools/robust_mc.sh.
#
#   ssrbias-sim --scenario config/scenarios/faults_2radar.yaml --out runf/
name: faults_2radar
seed: 1010
duration_s: 2400
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 11, position: {x_m: -100000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}}
  - {id: R2, sac: 25, sic: 12, position: {x_m: 100000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}}

random_aircraft:
  count: 20
  area: {x_min_m: -250000, x_max_m: 250000, y_min_m: -250000, y_max_m: 250000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

faults:
  reflection_rate: 0.01
  reflection_azimuth_deg: [5, 40]
  reflection_range_m: 3000
  misassociation_rate: 0.02
  range_garble_rate: 0.005
  range_garble_m: [2000, 8000]
  split_rate: 0

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
