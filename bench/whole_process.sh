#!/usr/bin/env bash
# Whole-process timing of the paper's periodic/learning case (20 s), measured in one run:
#   reference : bench/reference's hand-fused loop (closed-form arm, RK4 h = 1e-4 s, no framework),
#               writing its per-tick CSV
#   framework : forcesync simulate ... --plant analytic --integrator rk4 (same step), writing
#               trajectory.csv and summary.json (no plots)
#   default   : forcesync simulate ... (Simbody arm, CVODE Adams), no plots
# Runs are interleaved, N times each (default 7); prints the median wall time of each and the
# ratios. Usage: bash bench/whole_process.sh [BUILD_DIR] [N]
set -euo pipefail
build="${1:-build}"
n="${2:-7}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
ref=("$build/bench/reference/fused_reference" --scenario periodic --controller learning --h 1e-4
     --csv "$out/reference.csv")
fw=("$build/apps/forcesync" simulate --scenario periodic --controller learning --plant analytic
    --integrator rk4 --set integrator.fixed_step=1e-4 --no-plots --quiet --out "$out/framework")
def=("$build/apps/forcesync" simulate --scenario periodic --controller learning --no-plots --quiet
     --out "$out/default")
wall() {  # prints the wall time of one run of "$@" in seconds
  local start end
  start=$(date +%s.%N)
  "$@" > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.6f", b - a }' 
}
declare -a t_ref t_fw t_def
for ((i = 0; i < n; i++)); do
  t_ref+=("$(wall "${ref[@]}")")
  t_fw+=("$(wall "${fw[@]}")")
  t_def+=("$(wall "${def[@]}")")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
m_ref=$(median "${t_ref[@]}")
m_fw=$(median "${t_fw[@]}")
m_def=$(median "${t_def[@]}")
printf 'reference (hand-fused, rk4 1e-4)      %.3f s\n' "$m_ref"
awk -v r="$m_ref" -v f="$m_fw" -v d="$m_def" 'BEGIN {
  printf "framework (analytic arm, rk4 1e-4)    %.3f s   ratio to reference %.2f\n", f, f / r
  printf "default   (Simbody arm, cvode-adams)  %.3f s   real-time factor %.1f\n", d, 20 / d }' 
