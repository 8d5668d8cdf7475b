#!/usr/bin/env bash
# Installs forcesync's build and run dependencies from Debian 12's archive. Idempotent: installs only
# what is missing, so a second run is quick and changes nothing.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libsimbody-dev libeigen3-dev libsundials-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox
  libpng-dev zlib1g-dev libfreetype-dev libfontconfig-dev fonts-dejavu-core
  libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev
  # The live page's test: headless Chromium (driven by playwright-core from npm).
  chromium
)
# Node and npm: the build installs the live page's charting library and the live tests' clients
# from npm (live/page/package-lock.json, tests/live/package-lock.json). A machine that has them
# already (another packaging of Node) keeps its own; otherwise Debian's.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
