# Three simulated terminal radars for recorded trajectories: the base that
# ssrbias-trajectories puts a recording's aircraft into (it appends the
# `aircraft:` list). The radars stand around the system plane's origin, which
# the tool sets (--origin) at the airport of the recording:
#
#   ssrbias-trajectories --asterix REC.ff --origin 41.80,12.25 \
#       --scenario config/scenarios/bases/recorded_terminal.yaml --out run/scenario.yaml
#   ssrbias-sim --scenario run/scenario.yaml --out run/
#   ssrbias-replay --config run/config.yaml --plots run/plots.csv --summary run/summary.json
#   tools/recorded_montecarlo.sh build REC.ff 41.80,12.25   # the Monte Carlo figures
#
# The radars are those of terminal_3radar.yaml (σ 20 m / 0.04°, 4–4.8 s
# scans) with a 200 km coverage. No tracker feed unless generate_tracks.
# Format: include/ssrbias/sim/scenario_yaml.hpp. Units: m, s, degrees, m/s.
name: recorded_terminal
seed: 2401
duration_s: 1800
generate_tracks: false     # no tracker feed (set true to compare)
track_period_s: 1
track_velocity_sigma_mps: 1

radars:
  - {id: T1, sac: 25, sic: 61, position: {x_m: -20000, y_m: -8000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 200000, scan_period_s: 4,
     bias: {range_bias_m: 60, range_gain: 4.0e-4, azimuth_bias_deg: 0.05}}
  - {id: T2, sac: 25, sic: 62, position: {x_m: 25000, y_m: 6000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 200000, scan_period_s: 4.8,
     bias: {range_bias_m: -40, range_gain: -2.5e-4, azimuth_bias_deg: -0.04}}
  - {id: T3, sac: 25, sic: 63, position: {x_m: 3000, y_m: 32000},
     sigma_range_m: 20, sigma_azimuth_deg: 0.04, max_range_m: 200000, scan_period_s: 4,
     bias: {range_bias_m: 25, range_gain: 1.5e-4, azimuth_bias_deg: 0.03}}

service:
  estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes}
  transponder: {enabled: true}
