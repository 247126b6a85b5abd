#!/bin/sh
# Robustness figures of the README ("Robustness on faulty plot streams"):
# the Monte Carlo of tests/montecarlo/robust_montecarlo_test.cpp at the full
# run count (ctest runs 30). Usage: tools/robust_mc.sh [build dir] [runs]
set -eu
build=${1:-build}
runs=${2:-200}
cmake --build "$build" --target robust_montecarlo_tests
SSRBIAS_ROBUST_RUNS=$runs "$build"/tests/integration/robust_montecarlo_tests
