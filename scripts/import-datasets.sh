#!/usr/bin/env bash
# Imports Victoria Park and UTIAS MRCLAM dataset 6 (robots 1..5) from ../shared/datasets into
# out/datasets/ (generated files: never committed), as ini/victoria-park.ini and
# ini/mrclam-robotN.ini expect them.
# Usage: bash scripts/import-datasets.sh   (after bash scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/apps/acslam-cli/acslam-cli
[ -x "$cli" ] || bash scripts/setup.sh
shared=../shared/datasets
[ -d "$shared" ] || { echo "import-datasets: $shared not found beside the checkout" >&2; exit 1; }
mkdir -p out/datasets
"$cli" import victoria-park --dir "$shared/victoria-park" --out out/datasets/victoria-park
for r in 1 2 3 4 5; do
    # Odometry-only steps every 0.25 s at most: dataset 6 has gaps of up to 53 s without a
    # measurement, too long for one Gaussian odometry increment.
    "$cli" import mrclam --dir "$shared/utias-mrclam/dataset6" --robot "$r" \
        --max-step-interval 0.25 --out "out/datasets/mrclam-r$r"
done
