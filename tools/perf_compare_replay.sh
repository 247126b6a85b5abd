#!/usr/bin/env bash
# The whole offline replay of one file by several builds, same run,
# interleaved (build 1, build 2, ..., then again): median wall-clock plots/s
# and median CPU seconds (user+sys) per build and input, CSV and ASTERIX.
#   tools/perf_compare_replay.sh DATA_DIR RUNS REPLAY_BINARY...
# DATA_DIR: `ssrbias-sim --scenario config/scenarios/throughput_4radar.yaml
#   --out DATA_DIR --plots-only N --asterix DATA_DIR/plots.ast` (plots.csv,
#   plots.ast, config.yaml). Outputs as tools/bench_replay.sh: --summary and
#   --estimates, no corrected plots; CORRECTED=1 also writes the corrected-plot
#   CSV (--corrected), as tools/perf_budget.py's replay figures do. Timing is
#   for benchmarks and notes, never for CI (tools/perf_budget.py counts
#   instructions instead).
set -euo pipefail
DATA=$1
RUNS=$2
shift 2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
n=$(($(wc -l <"$DATA/plots.csv") - 1))
median() { printf "%s\n" "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }
declare -A wall cpu
corrected=()
[ "${CORRECTED:-0}" = 1 ] && corrected=(--corrected "$OUT/c.csv")
for ((i = 0; i < RUNS; i++)); do
  b=0
  for bin in "$@"; do
    for input in csv asterix; do
      if [ $input = csv ]; then src=(--plots "$DATA/plots.csv"); else src=(--asterix "$DATA/plots.ast"); fi
      start=$(date +%s.%N)
      /usr/bin/time -f "%U %S" -o "$OUT/time.txt" "$bin" --config "$DATA/config.yaml" "${src[@]}" \
        --summary "$OUT/s.json" --estimates "$OUT/e.csv" "${corrected[@]}" --quiet
      end=$(date +%s.%N)
      wall[$b,$input]+="$(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.3f", b-a}') "
      cpu[$b,$input]+="$(awk '{printf "%.2f", $1 + $2}' "$OUT/time.txt") "
    done
    b=$((b + 1))
  done
done
printf "| build | input | median wall s (%d runs) | plots/s (wall) | median CPU s | plots/s of CPU | wall s, every run |\n" "$RUNS"
printf "|---|---|---:|---:|---:|---:|---|\n"
b=0
for bin in "$@"; do
  for input in csv asterix; do
    # shellcheck disable=SC2086
    w=$(median ${wall[$b,$input]})
    # shellcheck disable=SC2086
    c=$(median ${cpu[$b,$input]})
    printf "| %s | %s | %.2f | %.0f | %.2f | %.0f | %s|\n" "$bin" "$input" "$w" "$(awk -v n="$n" -v w="$w" 'BEGIN{print n/w}')" \
      "$c" "$(awk -v n="$n" -v c="$c" 'BEGIN{print n/c}')" "${wall[$b,$input]}"
  done
  b=$((b + 1))
done
