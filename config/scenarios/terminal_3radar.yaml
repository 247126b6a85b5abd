# Terminal-area traffic without a track feed: three terminal SSRs
# around one airport, 20 min of departures accelerating 1–2 m/s² from the
# runway and turning at standard rate (3°/s) while climbing, arrivals
# decelerating, descending and turning onto the final approach, and aircraft
# in a holding stack — the traffic on which a constant-velocity extrapolation
# lags (accelerating and turning aircraft) and biases the radars. No tracker
# feed: the pair builder extrapolates with the service's own kinematics.
#
#   ssrbias-sim --scenario config/scenarios/terminal_3radar.yaml --out run/
#   ssrbias-replay --config run/config.yaml --plots run/plots.csv --summary run/summary.json
#   tools/terminal_montecarlo.sh build     # the Monte Carlo figures of docs/results/terminal.md
#
# The traffic layout is fixed (terminal_area.seed): every run seed flies the
# same trajectories with new noise, so an error that does not average out
# over seeds is a bias of the method (as the constant-velocity filter showed).
# Format: include/ssrbias/sim/scenario_yaml.hpp. Units: m, s, degrees, m/s.
name: terminal_3radar
seed: 1501
duration_s: 1200
generate_tracks: false     # no tracker feed (set true to compare)
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  # Terminal Mode S radars (σ 20 m / 0.04°), 4–5 s scans, 150 km coverage,
  # 15–35 km from the runway.
  - {id: T1, sac: 25, sic: 51, position: {x_m: -20000, y_m: -8000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 150000, scan_period_s: 4,
     bias: {range_bias_m: 60, range_gain: 4.0e-4, azimuth_bias_deg: 0.05}}
  - {id: T2, sac: 25, sic: 52, position: {x_m: 25000, y_m: 6000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 150000, scan_period_s: 4.8,
     bias: {range_bias_m: -40, range_gain: -2.5e-4, azimuth_bias_deg: -0.04}}
  - {id: T3, sac: 25, sic: 53, position: {x_m: 3000, y_m: 32000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 150000, scan_period_s: 4,
     bias: {range_bias_m: 25, range_gain: 1.5e-4, azimuth_bias_deg: 0.03}}

terminal_area:
  seed: 15                 # fixed traffic: same trajectories for every run seed
  departures: 13           # one every interval_s
  arrivals: 13
  holding: 3
  interval_s: 90
  runway: {x_m: 0, y_m: 0, heading_deg: 80}
  hold_fix: {x_m: -5000, y_m: 40000}
  acceleration_mps2: [1, 2]
  turn_rate_deg_s: 3       # standard rate
  arrival_radius_m: 70000

# A few en-route aircraft crossing the area, straight and level.
random_aircraft:
  count: 6
  seed: 16
  area: {x_min_m: -90000, x_max_m: 90000, y_min_m: -90000, y_max_m: 90000}
  speed_mps: [200, 250]
  flight_level: [250, 380]
  manoeuvres: false

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
