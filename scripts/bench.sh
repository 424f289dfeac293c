#!/usr/bin/env bash
# Runs the benchmark suite at 1 and 2 OpenMP threads and prints, per benchmark and thread count,
# the median items/s over the repetitions, then the median of the per-repetition 2/1-thread ratios.
# The thread counts alternate inside each repetition, so on a machine whose speed drifts (a shared
# VM) the ratio compares runs made under the same conditions.
# Usage: scripts/bench.sh [FILTER] [REPETITIONS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
filter=${1:-.}
reps=${2:-5}
export OMP_PROC_BIND=${OMP_PROC_BIND:-spread} OMP_PLACES=${OMP_PLACES:-threads}
for r in $(seq "$reps"); do
  for t in 1 2; do
    OMP_NUM_THREADS=$t "$root/build/bench/mpcflow-bench" --benchmark_filter="$filter" --benchmark_format=csv 2>/dev/null |
      awk -F, -v t="$t" -v r="$r" 'NR > 1 { name = $1; gsub(/"/, "", name); sub(/\/manual_time$/, "", name)
                                           print name, t, r, $7 + 0, ($6 != "" ? $6 : "-") }'
  done
done | awk '
  function median(list,   a, n, i, j, x) {
    n = split(list, a, " ")
    for (i = 2; i <= n; ++i) { x = a[i]; for (j = i - 1; j >= 1 && a[j] + 0 > x + 0; --j) a[j + 1] = a[j]; a[j + 1] = x }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  { key = $1 SUBSEP $2; rate[key] = rate[key] " " $4; bytes[key] = $5; val[$1, $2, $3] = $4
    if (!($1 in seen)) { seen[$1] = 1; order[++n] = $1 } reps[$1] = $3 }
  END {
    printf "%-52s %12s %12s %8s %s\n", "benchmark", "1 thread", "2 threads", "2/1", "(medians; ratio: median of per-repetition ratios)"
    for (i = 1; i <= n; ++i) {
      b = order[i]; ratios = ""
      for (r = 1; r <= reps[b]; ++r) if (val[b, 1, r] > 0) ratios = ratios " " val[b, 2, r] / val[b, 1, r]
      printf "%-52s %12.4g %12.4g %8.2f %s\n", b, median(rate[b SUBSEP 1]), median(rate[b SUBSEP 2]), median(ratios),
             (bytes[b SUBSEP 2] != "-" ? bytes[b SUBSEP 2] " B/s (2 threads)" : "")
    }
  }'
