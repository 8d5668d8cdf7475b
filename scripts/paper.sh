#!/usr/bin/env bash
# Installs the dependencies, builds forcesync (Release, -j2) and reproduces the paper's simulation
# study: every case with both methods, figures and a Markdown report in out/paper/.
# Usage: bash scripts/paper.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build="${FORCESYNC_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target forcesync
out="${1:-out/paper}"
"$build/apps/forcesync" paper --out "$out"
echo "report: $out/report.md"
