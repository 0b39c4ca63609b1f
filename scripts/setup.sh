#!/usr/bin/env bash
# Installs acslam's Debian 12 build dependencies (as root) and builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS="cmake ninja-build g++ libmrpt-dev mrpt-common mrpt-apps libeigen3-dev libopencv-dev catch2"
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2
