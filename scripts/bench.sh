#!/usr/bin/env bash
# Runs the benchmark suite at 1 and 2 OpenMP threads (median of 5 repetitions) and prints one
# table: benchmark, threads, median items/s. Usage: scripts/bench.sh [FILTER] [REPETITIONS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
filter=${1:-.}
reps=${2:-5}
for t in 1 2; do
  OMP_NUM_THREADS=$t "$root/build/bench/mpcflow-bench" --benchmark_filter="$filter" \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true --benchmark_format=csv 2>/dev/null |
    awk -F, -v t="$t" 'NR > 1 && $1 ~ /_median"?$/ {
      name = $1; gsub(/"/, "", name); sub(/\/manual_time_median$/, "", name); sub(/_median$/, "", name)
      printf "%-48s %2d %12.4g %s\n", name, t, $7 + 0, ($6 != "" ? $6 " B/s" : "") }'
done
