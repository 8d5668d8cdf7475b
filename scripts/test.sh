#!/usr/bin/env bash
# Installs the dependencies, builds everything (Release, -j2) and runs the whole test suite with ctest.
# Usage: bash scripts/test.sh            (build directory: build/, or $FORCESYNC_BUILD_DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build="${FORCESYNC_BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
ctest --test-dir "$build" --output-on-failure -j2 --timeout 900
