#!/usr/bin/env bash
# Whole-replay throughput (CSV parsing + pipeline + writers) and peak memory
# against the number of plots.
#   tools/bench_replay.sh [BUILD_DIR] [WORK_DIR]
# Prints, for 1 M and 4 M plots of config/scenarios/throughput_4radar.yaml (4 radars, 600 manoeuvring aircraft): median
# plots/s over 3 runs and the peak RSS (should not grow with the file).
# Then the same 1 M plots as an ASTERIX recording (ssrbias-sim --asterix:
# CAT048, raw data blocks) replayed with --asterix beside the CSV replay of
# that data: median of 5 runs each, run alternately.
# BENCH_ASTERIX_ONLY=1 skips the first table.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
WORK=${2:-out/bench_replay}
mkdir -p "$WORK"
median() { printf "%s\n" "$@" | sort -n | sed -n "$(( ($# + 1) / 2 ))p"; }
rate() { awk -v n="$1" -v a="$2" -v b="$3" 'BEGIN{printf "%.0f", n/(b-a)}'; }
if [ "${BENCH_ASTERIX_ONLY:-0}" != 1 ]; then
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
fi

n=1000000
d="$WORK/asterix_n$n"
[ -f "$d/plots.ast" ] || "$BUILD/apps/ssrbias-sim" --scenario config/scenarios/throughput_4radar.yaml --out "$d" \
  --plots-only "$n" --asterix "$d/plots.ast" >/dev/null
csv=(); ast=(); csv_cpu=(); ast_cpu=()
cpu() { awk '{printf "%.2f", $1 + $2}' "$1"; }
for i in 1 2 3 4 5; do
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$d/time.txt" "$BUILD/apps/ssrbias-replay" --config "$d/config.yaml" --plots "$d/plots.csv" \
    --summary "$d/csv.json" --estimates "$d/csv_estimates.csv" --quiet
  end=$(date +%s.%N); csv+=("$(rate "$n" "$start" "$end")"); csv_cpu+=("$(cpu "$d/time.txt")")
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$d/time.txt" "$BUILD/apps/ssrbias-replay" --config "$d/config.yaml" --asterix "$d/plots.ast" \
    --summary "$d/ast.json" --estimates "$d/ast_estimates.csv" --quiet
  end=$(date +%s.%N); ast+=("$(rate "$n" "$start" "$end")"); ast_cpu+=("$(cpu "$d/time.txt")")
done
mc=$(median "${csv[@]}"); ma=$(median "${ast[@]}")
cc=$(median "${csv_cpu[@]}"); ca=$(median "${ast_cpu[@]}")
printf "\n| input (same %d plots) | file (MiB) | median plots/s, wall (5 runs) | median CPU s (user+sys) | plots/s of CPU |\n|---|---:|---:|---:|---:|\n" "$n"
printf "| --plots CSV | %d | %d | %s | %.0f |\n" "$(du -m "$d/plots.csv" | cut -f1)" "$mc" "$cc" "$(awk -v n="$n" -v c="$cc" 'BEGIN{print n/c}')"
printf "| --asterix CAT048 | %d | %d | %s | %.0f |\n" "$(du -m "$d/plots.ast" | cut -f1)" "$ma" "$ca" "$(awk -v n="$n" -v c="$ca" 'BEGIN{print n/c}')"
echo "wall plots/s: csv ${csv[*]}; asterix ${ast[*]}"
