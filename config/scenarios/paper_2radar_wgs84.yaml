# The paper's §8 scenario ("On-line Bias Estimation of Secondary Radar Networks
# for ATC") on the real earth: the same two SSRs 200 km apart, the same biases
# and the same ten aircraft, but the radars stand on the WGS-84 ellipsoid in
# central Spain (on high ground west and east of the system origin), they
# measure SLANT range, and the aircraft fly between FL 50 and FL 400,
# climbing and descending. Plots carry Mode S altitude (25 ft steps).
#
#   ssrbias-sim --scenario config/scenarios/paper_2radar_wgs84.yaml --out run/
#   ssrbias-replay --config run/config.yaml --plots run/plots.csv --tracks run/tracks.csv --summary run/summary.json
#
# Format: include/ssrbias/sim/wgs84_scenario_yaml.hpp (the flat format of
# scenario_yaml.hpp plus the wgs84 keys). Aircraft starts and legs are in the
# system plane (x east, y north, metres from the origin), as in the flat file.
name: paper_2radar_wgs84
seed: 2004
duration_s: 600
start_time_s: 0
track_period_s: 1
track_velocity_sigma_mps: 1

system:
  projection: wgs84
  # System plane: oblique stereographic (Gauss–Schreiber, k0 = 1) tangent at
  # the middle of the baseline, south of Madrid.
  origin: {lat_deg: 40.0, lon_deg: -3.5}
  default_height_m: 6000      # the service's height for a plot without Mode C
  geoid_undulation_m: 0       # the service assumes 0 (no config key): keep equal
  mode_c_resolution_fl: 0.25  # Mode S altitude, 25 ft
  radar_horizon_k: 1.3333333333333333   # 4/3-earth radio horizon

radars:
  # Sites 100 km west and east of the origin (plane x = ∓100 km, y = 0), on
  # high ground (Sierra de Gredos foothills / La Alcarria), antenna heights
  # above the ellipsoid. σ and biases as in paper_2radar.yaml.
  - id: R1
    sac: 25
    sic: 11
    position: {lat_deg: 39.99408, lon_deg: -4.67095, alt_m: 1150}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}
  - id: R2
    sac: 25
    sic: 12
    position: {lat_deg: 39.99408, lon_deg: -2.32905, alt_m: 950}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}

# The ten aircraft of paper_2radar.yaml (same starts, headings, speeds, turns),
# now with vertical profiles between FL 50 and FL 400 (rates in ft/min).
aircraft:
  - {track_id: "1001", mode_s: 3C4A21, mode_3a: "2101", flight_level: 330,
     start: {x_m: 0, y_m: -60000}, heading_deg: 0, speed_mps: 200,
     transponder_bias_m: 50}
  - {track_id: "1002", mode_s: 3C4A22, mode_3a: "2102", flight_level: 370,
     start: {x_m: -220000, y_m: 150000}, heading_deg: 120, speed_mps: 240,
     vertical: [{duration_s: 120, rate_fpm: 0}, {to_flight_level: 120, rate_fpm: -1500}]}
  - {track_id: "1003", mode_s: 3C4A23, mode_3a: "2103", flight_level: 90,
     start: {x_m: 180000, y_m: 200000}, heading_deg: 225, speed_mps: 230,
     legs: [{duration_s: 300, turn_rate_deg_s: 0}, {turn_deg: 60, turn_rate_deg_s: 1.5}],
     vertical: [{to_flight_level: 390, rate_fpm: 2500}]}
  - {track_id: "1004", mode_s: 3C4A24, mode_3a: "2104", flight_level: 310,
     start: {x_m: 250000, y_m: -120000}, heading_deg: 300, speed_mps: 210}
  - {track_id: "1005", mode_s: 3C4A25, mode_3a: "2105", flight_level: 390,
     start: {x_m: -150000, y_m: -200000}, heading_deg: 45, speed_mps: 250,
     vertical: [{duration_s: 200, rate_fpm: 0}, {to_flight_level: 250, rate_fpm: -1000}]}
  - {track_id: "1006", mode_s: 3C4A26, mode_3a: "2106", flight_level: 50,
     start: {x_m: 60000, y_m: 120000}, heading_deg: 90, speed_mps: 180,
     legs: [{duration_s: 150, turn_rate_deg_s: 0}, {turn_deg: 90, turn_rate_deg_s: 2},
            {duration_s: 150, turn_rate_deg_s: 0}, {turn_deg: -90, turn_rate_deg_s: -2}],
     vertical: [{to_flight_level: 240, rate_fpm: 2000}]}
  - {track_id: "1007", mode_s: 3C4A27, mode_3a: "2107", flight_level: 360,
     start: {x_m: -60000, y_m: 260000}, heading_deg: 170, speed_mps: 220}
  - {track_id: "1008", mode_s: 3C4A28, mode_3a: "2110", flight_level: 280,
     start: {x_m: -280000, y_m: -40000}, heading_deg: 80, speed_mps: 200,
     vertical: [{duration_s: 60, rate_fpm: 0}, {to_flight_level: 400, rate_fpm: 1000}]}
  - {track_id: "1009", mode_s: 3C4A29, mode_3a: "2111", flight_level: 180,
     start: {x_m: 120000, y_m: -250000}, heading_deg: 350, speed_mps: 160,
     vertical: [{to_flight_level: 60, rate_fpm: -1800}]}
  - {track_id: "1010", mode_s: 3C4A2A, mode_3a: "2112", flight_level: 200,
     start: {x_m: -100000, y_m: 80000}, heading_deg: 270, speed_mps: 130,
     legs: [{duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3},
            {duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3},
            {duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3}]}

service:
  estimation:
    block_period_s: 60
    estimator: mse
    scheme: 4
    combination: bayes
  transponder:
    enabled: true
