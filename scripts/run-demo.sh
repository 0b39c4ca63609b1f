#!/usr/bin/env bash
# Sets up, builds and runs ACSLAM on MRPT's kf-slam demo, printing its accuracy.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/apps/acslam-cli/acslam-cli run --ini ini/ACSLAM-kf-slam-demo.ini --out out/ACSLAM-kf-slam-demo
