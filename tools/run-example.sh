#!/usr/bin/env bash
# The main job on the shipped example (the paper's §8 scenario): simulate it,
# replay it through the estimator, print each bias (true, estimated, ±σ) and
# draw the paper's Figs 6–12.
#   tools/run-example.sh [BUILD_DIR] [OUT_DIR] [SCENARIO]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
OUT=${2:-out/paper_2radar}
SCENARIO=${3:-config/scenarios/paper_2radar.yaml}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3

"$BUILD/apps/ssrbias-sim" --scenario "$SCENARIO" --out "$OUT"
"$BUILD/apps/ssrbias-replay" --config "$OUT/config.yaml" --plots "$OUT/plots.csv" --tracks "$OUT/tracks.csv" \
  --summary "$OUT/summary.json" --estimates "$OUT/estimates.csv" --corrected "$OUT/corrected.csv"
echo
"$PY" tools/compare_truth.py --summary "$OUT/summary.json" --truth "$OUT/truth.json"
if "$PY" -c "import matplotlib" 2>/dev/null; then
  "$PY" tools/plot_estimates.py --estimates "$OUT/estimates.csv" --truth "$OUT/truth.json" \
    --corrected "$OUT/corrected.csv" --out "$OUT/figures"
  echo "figures: $OUT/figures"
else
  echo "(python3-matplotlib not installed: no figures)"
fi
