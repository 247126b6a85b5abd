#!/bin/sh
# Robustness figures of docs/results/robustness.md:
# the Monte Carlo of tests/montecarlo/robust_montecarlo_test.cpp at the full
# run count (ctest runs fewer). Usage:
#   tools/robust_mc.sh [build dir] [runs] [seed offset]
# The seed offset (default 0) is added to every test's first seed: another
# draw of the traffic and the faults (docs/results/robustness.md quotes 0 and 100000).
set -eu
build=${1:-build}
runs=${2:-200}
offset=${3:-0}
cmake --build "$build" --target robust_montecarlo_tests
SSRBIAS_ROBUST_RUNS=$runs SSRBIAS_ROBUST_SEED_OFFSET=$offset "$build"/tests/integration/robust_montecarlo_tests
