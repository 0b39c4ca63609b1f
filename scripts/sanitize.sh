#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer
# included) into build-asan/ and runs the test suite there; any report fails a test.
# Usage: bash scripts/sanitize.sh   (after bash scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DACSLAM_SANITIZE=ON \
    -DACSLAM_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j2
cd build-asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest -j2 --output-on-failure
