#!/bin/sh
# Terminal-area Monte Carlo at the full count (the figures of
# docs/results/terminal.md): config/scenarios/terminal_3radar.yaml, 100 noise seeds per case,
# every term's mean error/σ within ±0.3 and RMS error/σ ≤ 1.2.
#   tools/terminal_montecarlo.sh [build-dir] [runs]
set -eu
build=${1:-build}
runs=${2:-100}
cmake --build "$build" --target terminal_montecarlo_tests
SSRBIAS_TERMINAL_RUNS=$runs "$build/tests/integration/terminal_montecarlo_tests"
