#!/usr/bin/env bash
# The scheme comparison of docs/results/network.md (paper §6): the four schemes on the 4- and
# 12-radar scenarios, Monte Carlo with fixed seeds — RMSE / CRLB per bias term
# (CRLB: the network's joint 3N-parameter bound), mean NEES, block-solve time.
#
#   tools/compare_schemes.sh [BUILD_DIR] [RUNS_4] [RUNS_12]
#
# BUILD_DIR defaults to build/ (configured if missing); RUNS default 100 / 40.
# Timings are wall-clock on the machine that runs it: run it on a quiet one.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
runs4="${2:-100}"
runs12="${3:-40}"
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S "$here" -B "$build" -G Ninja -DSSRBIAS_BUILD_DDS=OFF >/dev/null
fi
cmake --build "$build" --target compare_schemes >/dev/null
bin="$build/tests/bench/compare_schemes"
"$bin" --scenario "$here/config/scenarios/network_4radar.yaml" --runs "$runs4" --seed 1000
"$bin" --scenario "$here/config/scenarios/network_12radar.yaml" --runs "$runs12" --seed 2000
