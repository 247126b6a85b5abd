# The simulated scenario of the paper's §8 ("On-line Bias Estimation of
# Secondary Radar Networks for ATC"): two SSRs 200 km apart, 4 s scans,
# ΔR = 100 m, K = 150 m / max range, Δθ = 0.04°, ten aircraft spread over the
# common coverage, one of them crossing the baseline between the radars with a
# 50 m transponder delay (the others 0), 10 min, MSE estimator, T = 60 s.
#
#   ssrbias-sim --scenario config/scenarios/paper_2radar.yaml --out run/
#   ssrbias-replay --config run/config.yaml --plots run/plots.csv --tracks run/tracks.csv \
#       --summary run/summary.json --estimates run/estimates.csv --corrected run/corrected.csv
#   /usr/bin/python3 tools/plot_estimates.py --estimates run/estimates.csv \
#       --truth run/truth.json --corrected run/corrected.csv --out run/figures
#
# Format: include/ssrbias/sim/scenario_yaml.hpp. Units: m, s, degrees, m/s.
# System plane: x east, y north, origin at the middle of the baseline.
name: paper_2radar
seed: 2004
duration_s: 600            # 10 min = 150 scans per radar
start_time_s: 0
track_period_s: 1          # tracker feed, one state per aircraft per second
track_velocity_sigma_mps: 1

radars:
  # Noise: the paper gives none. σ_R = 30 m, σ_θ = 0.05° are those of a
  # conventional monopulse en-route SSR (the paper's era; the Eurocontrol
  # radar surveillance standard allows up to 70 m / 0.08°) and the values of
  # the reference measurements of docs/design.md (ΔR ≈ 11 m RMS with delays as
  # nuisance parameters), so the Monte Carlo results are comparable with them.
  # A modern Mode S radar is better (≈ 15 m, 0.03–0.04°): set those here to
  # study it; the bias estimates' σ then shrink roughly in proportion.
  #
  # Max range 474 km = 256 NM (the en-route instrumented range) gives
  # K = 150 m / 474 km = 3.1646e-4, i.e. 150 m of propagation error at the
  # edge of coverage.
  - id: R1
    sac: 25
    sic: 11
    position: {x_m: -100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    # The paper's biases, as printed.
    bias: {range_bias_m: 100, range_gain: 3.1645569620253164e-4, azimuth_bias_deg: 0.04}
  - id: R2
    sac: 25
    sic: 12
    position: {x_m: 100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
    # The paper gives one set for both radars. R2 gets different values (other
    # signs, K = 100 m / 474 km) so that the figures show the estimator
    # separating the two radars instead of splitting one common value: with
    # equal biases an estimator that attributed the sum ΔR1 + ΔR2 half to each
    # radar would look right by accident.
    bias: {range_bias_m: -60, range_gain: 2.1097046413502110e-4, azimuth_bias_deg: -0.03}

# Ten aircraft "uniformly distributed in the space": start points spread over
# a 560 km × 520 km box around the baseline (all inside both radars' 474 km
# coverage for the whole run), headings in every quadrant, speeds 130–250 m/s,
# flight levels 180–390, a few turning. The antenna phases of the two radars
# are drawn from the seed, so the plots of the two radars are not simultaneous.
aircraft:
  # The aircraft of Fig. 12: flies north across the middle of the baseline at
  # t = 300 s, where the difference of the two radars' ranges measures
  # ΔR1 + ΔR2 + 2·b directly.
  - {track_id: "1001", mode_s: 3C4A21, mode_3a: "2101", flight_level: 330,
     start: {x_m: 0, y_m: -60000}, heading_deg: 0, speed_mps: 200,
     transponder_bias_m: 50}
  - {track_id: "1002", mode_s: 3C4A22, mode_3a: "2102", flight_level: 370,
     start: {x_m: -220000, y_m: 150000}, heading_deg: 120, speed_mps: 240}
  - {track_id: "1003", mode_s: 3C4A23, mode_3a: "2103", flight_level: 350,
     start: {x_m: 180000, y_m: 200000}, heading_deg: 225, speed_mps: 230,
     legs: [{duration_s: 300, turn_rate_deg_s: 0}, {turn_deg: 60, turn_rate_deg_s: 1.5}]}
  - {track_id: "1004", mode_s: 3C4A24, mode_3a: "2104", flight_level: 310,
     start: {x_m: 250000, y_m: -120000}, heading_deg: 300, speed_mps: 210}
  - {track_id: "1005", mode_s: 3C4A25, mode_3a: "2105", flight_level: 390,
     start: {x_m: -150000, y_m: -200000}, heading_deg: 45, speed_mps: 250}
  - {track_id: "1006", mode_s: 3C4A26, mode_3a: "2106", flight_level: 240,
     start: {x_m: 60000, y_m: 120000}, heading_deg: 90, speed_mps: 180,
     legs: [{duration_s: 150, turn_rate_deg_s: 0}, {turn_deg: 90, turn_rate_deg_s: 2},
            {duration_s: 150, turn_rate_deg_s: 0}, {turn_deg: -90, turn_rate_deg_s: -2}]}
  - {track_id: "1007", mode_s: 3C4A27, mode_3a: "2107", flight_level: 360,
     start: {x_m: -60000, y_m: 260000}, heading_deg: 170, speed_mps: 220}
  - {track_id: "1008", mode_s: 3C4A28, mode_3a: "2110", flight_level: 280,
     start: {x_m: -280000, y_m: -40000}, heading_deg: 80, speed_mps: 200}
  - {track_id: "1009", mode_s: 3C4A29, mode_3a: "2111", flight_level: 180,
     start: {x_m: 120000, y_m: -250000}, heading_deg: 350, speed_mps: 160}
  # A racetrack hold north-west of R1 (two 180° turns at standard rate).
  - {track_id: "1010", mode_s: 3C4A2A, mode_3a: "2112", flight_level: 200,
     start: {x_m: -100000, y_m: 80000}, heading_deg: 270, speed_mps: 130,
     legs: [{duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3},
            {duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3},
            {duration_s: 120, turn_rate_deg_s: 0}, {turn_deg: 180, turn_rate_deg_s: 3}]}

service:
  estimation:
    block_period_s: 60      # T of the paper's §3
    estimator: mse          # the paper's choice (§8)
    scheme: 4               # coupled per-pair time filter, then combination (§6)
    combination: bayes
  transponder:
    enabled: true           # per-aircraft delay EKF (§7), Fig. 12
