# Time-stamp biases with a radar that only ADS-B sees: RA and RB overlap,
# RC stands 700 km from RB with no radar partner (their coverages are 100 km
# apart). Δt = +60, −40, +100 ms (docs/design.md, time-stamp bias: a plot
# detected at t is stamped t + Δt). With ADS-B in the joint filter every
# radar gets all four terms — RC's ΔR, K, Δθ and Δt from its plots against
# the reports alone — and the network-common Δt is observed.
#
# Used by tests/montecarlo/time_bias_isolated_test.cpp (ADS-B at 1 Hz,
# NACp 9, one aircraft NACp 6, one reporting 1 km off, no track feed) and
# docs/results/time-bias.md ("A radar only ADS-B sees").
#
#   ssrbias-sim --scenario config/scenarios/time_bias_isolated_3radar.yaml --out runiso/ --adsb runiso/adsb.csv
#   ssrbias-replay --config runiso/config.yaml --plots runiso/plots.csv --adsb runiso/adsb.csv --summary runiso/summary.json
name: time_bias_isolated_3radar
seed: 7013
duration_s: 600
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: RA, sac: 25, sic: 51, position: {x_m: -150000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 300000, scan_period_s: 4,
     bias: {range_bias_m: 80, range_gain: 2.0e-4, azimuth_bias_deg: 0.04},
     time_bias_s: 0.060}
  - {id: RB, sac: 25, sic: 52, position: {x_m: 150000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 300000, scan_period_s: 4.5,
     bias: {range_bias_m: -50, range_gain: -1.5e-4, azimuth_bias_deg: -0.03},
     time_bias_s: -0.040}
  - {id: RC, sac: 25, sic: 53, position: {x_m: 850000, y_m: 0},
     sigma_range_m: 25, sigma_azimuth_deg: 0.04, max_range_m: 300000, scan_period_s: 5,
     bias: {range_bias_m: 60, range_gain: 3.0e-4, azimuth_bias_deg: 0.05},
     time_bias_s: 0.100}

random_aircraft:
  count: 40
  area: {x_min_m: -400000, x_max_m: 1100000, y_min_m: -250000, y_max_m: 250000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes, time_bias: true}
  transponder: {enabled: true}
