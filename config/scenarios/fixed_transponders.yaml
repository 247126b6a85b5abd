# Fixed transponders (site monitors at surveyed positions, paper end of §4).
# Three SSRs share most of the traffic; a fourth, R4, stands 420 km east with
# a 300 km instrumented range and sees only the few aircraft that stray to the
# east edge of the traffic area: from traffic alone its biases are poorly
# known. Two site monitors 30 km and 80 km from R4 (different ranges, so that
# ΔR and K separate) give it absolute measurements. Each monitor has a
# calibrated delay (delay_m, σ 1 m), estimated as a nuisance shared by every
# radar that sees it.
#
# Used by tests/montecarlo/network_montecarlo_test.cpp: R4's estimate with and
# without the monitors, centralised and distributed.
#
#   ssrbias-sim --scenario config/scenarios/fixed_transponders.yaml --out ft/
name: fixed_transponders
seed: 5005
duration_s: 900
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: R1, sac: 25, sic: 61, position: {x_m: -150000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}}
  - {id: R2, sac: 25, sic: 62, position: {x_m: 50000, y_m: -100000},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 474000, scan_period_s: 4.5,
     bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}}
  - {id: R3, sac: 25, sic: 63, position: {x_m: -50000, y_m: 100000},
     sigma_range_m: 15, sigma_azimuth_deg: 0.035, max_range_m: 474000, scan_period_s: 4,
     bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.02}}
  - {id: R4, sac: 25, sic: 64, position: {x_m: 420000, y_m: 0},
     sigma_range_m: 30, sigma_azimuth_deg: 0.05, max_range_m: 300000, scan_period_s: 5,
     bias: {range_bias_m: -80, range_gain: 2.0e-4, azimuth_bias_deg: 0.05}}

# Site monitors near R4 (identities as the plots carry them: mode_s).
fixed_transponders:
  - {id: FT1, mode_s: 3CFF01, position: {x_m: 445000, y_m: 17000}, delay_m: 12, sigma_delay_m: 1}
  - {id: FT2, mode_s: 3CFF02, position: {x_m: 345000, y_m: -40000}, delay_m: -7, sigma_delay_m: 1}

random_aircraft:
  count: 20
  area: {x_min_m: -300000, x_max_m: 200000, y_min_m: -250000, y_max_m: 250000}
  speed_mps: [120, 250]
  flight_level: [150, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
