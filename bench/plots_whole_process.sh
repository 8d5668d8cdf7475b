#!/usr/bin/env bash
# Whole-process cost of the figures of `forcesync simulate`, measured in one run: the same run with
# its PNGs drawn in process (plots.renderer=builtin, the default), drawn by gnuplot
# (plots.renderer=gnuplot) and with --no-plots, interleaved N times (default 7); median wall times
# and the ratios to the run without plots, for a short run (0.2 s, where start-up costs dominate)
# and the default periodic/learning run (20 s). Usage: bash bench/plots_whole_process.sh [BUILD_DIR] [N]
set -euo pipefail
build="${1:-build}"
n="${2:-7}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
wall() {
  local start end
  start=$(date +%s.%N)
  "$@" > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.6f", b - a }'
}
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() {  # label, then the simulate arguments
  local label="$1"
  shift
  local -a builtin gnuplot without
  for ((i = 0; i < n; i++)); do
    builtin+=("$(wall "$build/apps/forcesync" simulate "$@" --quiet --set plots.renderer=builtin \
      --out "$out/builtin")")
    gnuplot+=("$(wall "$build/apps/forcesync" simulate "$@" --quiet --set plots.renderer=gnuplot \
      --out "$out/gnuplot")")
    without+=("$(wall "$build/apps/forcesync" simulate "$@" --quiet --no-plots --out "$out/without")")
  done
  awk -v l="$label" -v b="$(median "${builtin[@]}")" -v g="$(median "${gnuplot[@]}")" \
    -v o="$(median "${without[@]}")" 'BEGIN {
    printf "%-32s without plots %.3f s; builtin %.3f s (%.2fx); gnuplot %.3f s (%.2fx)\n",
      l, o, b, b / o, g, g / o }'
}
measure "point-to-point adaptive, 0.2 s" --duration 0.2
measure "periodic learning, 20 s" --scenario periodic --controller learning
