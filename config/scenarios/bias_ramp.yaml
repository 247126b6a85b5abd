# Drifting biases (paper §2: "a systematic constant or slowly variant error"):
# the four-radar network of network_4radar.yaml for 30 min, with R1's range
# bias drifting by +3 m/min (100 → 190 m) and its azimuth bias by
# +0.0012°/min (0.04° → 0.076°) — a radar warming up or a propagation change.
# The service models the biases as random walks (process noise): the time
# filter then forgets old blocks and follows the ramp; with zero process noise
# it would average the ramp and lag by half of it.
#
# Used by tests/montecarlo/network_montecarlo_test.cpp (ramp followed within 3σ).
#
#   ssrbias-sim --scenario config/scenarios/bias_ramp.yaml --out ramp/
name: bias_ramp
seed: 4242
duration_s: 1800
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 41, position: {x_m: -100000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04},
     bias_rate: {range_bias_m_per_s: 0.05, azimuth_bias_deg_per_s: 2.0e-5}}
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
  estimation:
    block_period_s: 60
    estimator: mse
    scheme: 4
    combination: bayes
    # Random-walk process noise of every radar's biases, per √s (the service
    # does not know which radar drifts): ~ drift rate × √T, so that the
    # filter's memory is a few blocks (0.3 m/√s = 2.3 m per block for a
    # 3 m/min ramp; 5e-4 °/√s = 0.0039° per block for 0.0012°/min).
    process_noise_range_bias_m: 0.3
    process_noise_range_gain: 2.0e-7
    process_noise_azimuth_deg: 5.0e-4
  transponder: {enabled: true}
