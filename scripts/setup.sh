#!/usr/bin/env bash
# Installs acslam's Debian 12 build dependencies (as root) and builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
# libceres-dev: the smoother (Ceres Solver 2.1); libx11-dev: the live view's display check;
# libwxgtk3.2-dev: wxWidgets' headers, which MRPT's WxSubsystem.h includes (the live view ends
# MRPT's GUI thread); xvfb, x11-apps (xwd), netpbm, python3: its CTest.
bash scripts/install-packages.sh cmake ninja-build g++ libmrpt-dev mrpt-common mrpt-apps \
    libeigen3-dev libceres-dev libopencv-dev catch2 parallel libx11-dev libwxgtk3.2-dev xvfb \
    x11-apps netpbm python3
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2
