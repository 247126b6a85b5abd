#!/bin/sh
# Monte Carlo on recorded trajectories (docs/results/recorded-trajectories.md):
# a recording's CAT062 tracks flown again by ssrbias-trajectories in front of
# the three radars of config/scenarios/bases/recorded_terminal.yaml, then the
# terminal Monte Carlo (tests/montecarlo/terminal_montecarlo_test.cpp) on that
# scenario: no feed, tracker velocities, a feed with 2-min outages; every
# term's mean error/σ and RMS error/σ over the noise seeds.
#   tools/recorded_montecarlo.sh [build-dir] REC.ff LAT,LON [runs]
# SSRBIAS_TRANSPONDER_SIGMA_M=30 draws each aircraft's delay once (default 0:
# a fixed draw's mean moves every ΔR by the same amount in every run).
set -eu
build=${1:-build}
rec=$2
origin=$3
runs=${4:-8}
sigma=${SSRBIAS_TRANSPONDER_SIGMA_M:-0}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --build "$build" --target ssrbias-trajectories terminal_montecarlo_tests
"$build/apps/ssrbias-trajectories" --asterix "$rec" --origin "$origin" --transponder-sigma-m "$sigma" \
    --scenario "$(dirname "$0")/../config/scenarios/bases/recorded_terminal.yaml" --out "$work/scenario.yaml"
SSRBIAS_TERMINAL_SCENARIO="$work/scenario.yaml" SSRBIAS_TERMINAL_RUNS=$runs \
    "$build/tests/integration/terminal_montecarlo_tests" \
    --gtest_filter='TerminalMonteCarlo.NoTrackFeedIsUnbiased:TerminalMonteCarlo.TrackerVelocitiesAreUnbiased:TerminalMonteCarlo.TrackFeedDroppingOutIsUnbiased'
