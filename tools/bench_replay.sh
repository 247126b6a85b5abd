#!/usr/bin/env bash
# Whole-replay throughput (CSV parsing + pipeline + writers) and peak memory
# against the number of plots.
#   tools/bench_replay.sh [BUILD_DIR] [WORK_DIR]
# Prints, for 1 M and 4 M plots of config/scenarios/throughput_4radar.yaml (4 radars, 600 manoeuvring aircraft): median
# plots/s over 3 runs and the peak RSS (should not grow with the file).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
WORK=${2:-out/bench_replay}
mkdir -p "$WORK"
printf "| plots | median plots/s (3 runs) | peak RSS (MiB) | file (MiB) |\n|---:|---:|---:|---:|\n"
for n in 1000000 4000000; do
  d="$WORK/n$n"
  [ -f "$d/plots.csv" ] || "$BUILD/apps/ssrbias-sim" --scenario config/scenarios/throughput_4radar.yaml --out "$d" --plots-only "$n" >/dev/null
  rates=()
  rss=0
  for i in 1 2 3; do
    start=$(date +%s.%N)
    /usr/bin/time -f "%M" -o "$d/time.txt" "$BUILD/apps/ssrbias-replay" --config "$d/config.yaml" --plots "$d/plots.csv" \
      --summary "$d/summary.json" --estimates "$d/estimates.csv" --quiet
    end=$(date +%s.%N)
    rates+=("$(awk -v n="$n" -v a="$start" -v b="$end" 'BEGIN{printf "%.0f", n/(b-a)}')")
    r=$(cat "$d/time.txt"); [ "$r" -gt "$rss" ] && rss=$r
  done
  med=$(printf "%s\n" "${rates[@]}" | sort -n | sed -n 2p)
  size=$(du -m "$d/plots.csv" | cut -f1)
  printf "| %d | %d | %.1f | %d |\n" "$n" "$med" "$(awk -v k="$rss" 'BEGIN{print k/1024}')" "$size"
done
