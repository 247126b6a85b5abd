# A 4-radar regional SSR network over the Iberian plateau on the WGS-84
# ellipsoid: radars near Madrid, Valencia, Zaragoza and Seville (approximate
# positions near those cities, not the real stations), 235–610 km apart, the
# farthest 345 km from the system origin. Twenty random aircraft per run,
# FL 50–400, a third climbing and a third descending, delays drawn from the
# fleet distribution N(0, 30²) the estimator assumes.
#
#   ssrbias-sim --scenario config/scenarios/regional_4radar_wgs84.yaml --out run/
#
# Format: include/ssrbias/sim/wgs84_scenario_yaml.hpp.
name: regional_4radar_wgs84
seed: 4242
duration_s: 600
start_time_s: 0
track_period_s: 1
track_velocity_sigma_mps: 1

system:
  projection: wgs84
  origin: {lat_deg: 40.0, lon_deg: -3.5}
  default_height_m: 6000
  geoid_undulation_m: 0
  mode_c_resolution_fl: 0.25
  radar_horizon_k: 1.3333333333333333

radars:
  - id: MAD
    sac: 25
    sic: 21
    position: {lat_deg: 40.45, lon_deg: -3.55, alt_m: 700}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    bias: {range_bias_m: 80, range_gain: 2.5e-4, azimuth_bias_deg: 0.04}
  - id: VLC
    sac: 25
    sic: 22
    position: {lat_deg: 39.55, lon_deg: -0.75, alt_m: 1100}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4.5
    bias: {range_bias_m: -50, range_gain: 1.5e-4, azimuth_bias_deg: -0.03}
  - id: ZAZ
    sac: 25
    sic: 23
    position: {lat_deg: 41.65, lon_deg: -1.05, alt_m: 800}
    sigma_range_m: 35
    sigma_azimuth_deg: 0.06
    max_range_m: 474000
    scan_period_s: 5
    bias: {range_bias_m: 40, range_gain: -1.0e-4, azimuth_bias_deg: 0.05}
  - id: SVQ
    sac: 25
    sic: 24
    position: {lat_deg: 37.45, lon_deg: -5.75, alt_m: 300}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    bias: {range_bias_m: -90, range_gain: 3.0e-4, azimuth_bias_deg: -0.045}

random_aircraft:
  count: 20
  # No fixed seed: every run seed draws new traffic (Monte Carlo over geometry).
  area: {x_min_m: -250000, x_max_m: 250000, y_min_m: -260000, y_max_m: 200000}
  speed_mps: [120, 250]
  flight_level: [50, 400]
  transponder_sigma_m: 30
  manoeuvres: true
  turn_rate_deg_s: [1, 3]
  vertical: {climbing: 0.33, descending: 0.33, rate_fpm: [1000, 3000]}

service:
  estimation:
    block_period_s: 60
    estimator: mse
    scheme: 4
    combination: bayes
  transponder:
    enabled: true
