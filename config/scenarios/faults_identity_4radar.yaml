# Robustness, identity faults: faults_4radar.yaml's network and
# traffic for 40 min with 3.5% faulty plots: 1% reflections, 0.5% carrying
# another aircraft's whole identity, 0.5% garbled ranges, and the identity
# faults: 1% tracker swaps (the plot keeps its own Mode S address and Mode
# 3/A code but carries another aircraft's track number), and duplicate
# squawks: 30% of the aircraft have a Mode A/C transponder only (no
# address, no track number: their identity is the code) and each aircraft
# squawks another one's code for the whole run with probability 0.015 (a
# Mode A/C-only one then puts its plots under the other's identity: about
# 0.5% of the plots over the runs). Set the rates to 0 for the clean
# reference (the Mode A/C-only aircraft stay).
#
# Used by tests/montecarlo/robust_montecarlo_test.cpp (*WithIdentityFaults)
# and tools/robust_mc.sh.
name: faults_identity_4radar
seed: 1011
duration_s: 2400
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
  mode_ac_fraction: 0.3

faults:
  reflection_rate: 0.01
  reflection_azimuth_deg: [5, 40]
  reflection_range_m: 3000
  misassociation_rate: 0.005
  range_garble_rate: 0.005
  range_garble_m: [2000, 8000]
  split_rate: 0
  identity_swap_rate: 0.01
  duplicate_squawk_rate: 0.015

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
