#!/usr/bin/env bash
# The benchmark of axo-arm's control loop : `axo-arm --link sim` holding the arm for
# DURATION seconds (default 60) at 200 Hz, paced by CLOCK_MONOTONIC absolute deadlines, as on the
# arm's computer. Prints the tick time (measurement in -> command out) mean, median, 99th
# percentile and worst, the deadline misses (a tick later than 1.5 periods after the previous one,
# or one whose work took longer than a period), and the worst period. With --realtime it asks for
# SCHED_FIFO and mlockall first (and says when the system refuses). Figures, never assertions.
#   bash bench/arm_loop_bench.sh [DURATION] [--realtime]
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${1:-60}
shift || true
[ -x build/apps/axo-arm ] || bash scripts/build.sh >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
./build/apps/axo-arm --arm datasets/synthetic/truth.pack.json --link sim --hold \
  --duration "$duration" --log "$work/log" --quiet "$@" 2>"$work/summary.txt"
echo "axo-arm --link sim --hold, ${duration} s at 200 Hz on $(nproc) cores ($(uname -m)):"
grep -E "ticks|realtime|wake-up" "$work/summary.txt" | sed 's/^axo-arm: /  /'
# Percentiles of the per-tick time, from the log's tick_us column (column 8).
awk -F, 'NR > 2 && $1 !~ /^#/ && $4 == "none" { print $8 }' "$work/log/arm.log" | sort -g > "$work/ticks"
n=$(wc -l < "$work/ticks")
pick() { sed -n "$(( ($1 * n + 99) / 100 ))p" "$work/ticks"; }
printf '  tick time over %d ticks: median %s us, 99th percentile %s us, 99.9th %s us, worst %s us\n' \
  "$n" "$(pick 50)" "$(pick 99)" "$(sed -n "$(( (999 * n + 999) / 1000 ))p" "$work/ticks")" \
  "$(tail -1 "$work/ticks")"
