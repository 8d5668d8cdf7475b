#!/usr/bin/env bash
# The in-process ratio of the paper loop to the hand-fused reference loop (periodic/learning 20 s,
# closed-form arm, rk4 h = 1e-4 s), measured in one run of this script: paper_loop_bench's
# FusedReference, Framework (closed_form_rk4) and the right-hand sides alone, run N times
# interleaved (default 8), and for each the fastest run and the mean. The fastest is the figure
# to compare: on a shared VM a run can only be slowed by what else runs, and the fused loop's
# time alone moved between 42 and 62 ms from one minute to the next here.
# Usage: bash bench/in_process_ratio.sh [BUILD_DIR] [N]
set -euo pipefail
build="${1:-build}"
n="${2:-8}"
bench="$build/bench/paper_loop_bench"
if [[ ! -x "$bench" ]]; then
  echo "in_process_ratio.sh: no $bench; build it first (cmake --build $build --target paper_loop_bench)" >&2
  exit 2
fi
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
  echo "in_process_ratio.sh: N = '$n' is not a positive whole number of runs" >&2
  exit 2
fi
for ((i = 0; i < n; i++)); do
  "$bench" --benchmark_filter='FusedReference|closed_form' \
    --benchmark_min_time=0.2 2> /dev/null | grep -E '^(FusedReference|Framework)' | awk '{ print $1, $2 }'
done | awk '
  { if (!($1 in best) || $2 < best[$1]) best[$1] = $2; sum[$1] += $2; runs[$1]++ }
  END {
    fused = best["FusedReference/periodic_learning"]
    for (k in best)
      printf "%-46s fastest %6.1f ms  mean %6.1f ms  fastest / fused %.2f\n", k, best[k],
             sum[k] / runs[k], best[k] / fused
  }' | sort
