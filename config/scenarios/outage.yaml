# A radar outage: the four-radar network of network_4radar.yaml for 30 min,
# R3 silent from t = 600 s to t = 1200 s (ten blocks). The service keeps R3's
# last estimate, its σ grows with the process noise, its status goes from
# valid to unobservable to stale (estimation.stale_after_blocks = 3), and
# when R3 comes back its estimate converges again. The other radars carry on.
#
# Used by tests/montecarlo/network_montecarlo_test.cpp.
#
#   ssrbias-sim --scenario config/scenarios/outage.yaml --out outage/
name: outage
seed: 3003
duration_s: 1800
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
     bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.02},
     outages: [{start_s: 600, end_s: 1200}]}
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
    # Slow random walk (biases "constant or slowly variant", paper §2): the σ
    # of a silent radar grows by √(q·t) — 0.3 m/√s is 7.3 m after ten minutes.
    process_noise_range_bias_m: 0.3
    process_noise_range_gain: 1.0e-7
    process_noise_azimuth_deg: 1.5e-4
    stale_after_blocks: 3
  transponder: {enabled: true}
