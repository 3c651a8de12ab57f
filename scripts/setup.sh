#!/usr/bin/env bash
# Installs (idempotently, quietly) the Debian 12 packages stripes needs, then configures and builds.
# Usage: scripts/setup.sh [build-dir]     (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}

packages=(cmake g++ make pkg-config git
  libpetsc-real-dev libslepc-real-dev libeigen3-dev libhdf5-openmpi-dev libopenmpi-dev openmpi-bin
  liblapack-dev libgtest-dev libgmock-dev libyaml-cpp-dev
  python3-numpy python3-scipy python3-matplotlib python3-h5py jupyter-nbconvert python3-ipykernel
  lammps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$jobs" 2>&1 | grep -E "error|warning: unused|Error" || true
test -x "$build/bin/stripes" || { echo "setup: build failed" >&2; cmake --build "$build" -j1; exit 1; }
