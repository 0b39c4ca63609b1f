#!/usr/bin/env bash
# Regenerates the simulated datasets in datasets/ from their INI files in ini/ (fixed seeds).
# The Bailey maps are read from ../shared/datasets/bailey-maps beside the checkout.
# Usage: bash scripts/make-datasets.sh   (after bash scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/apps/acslam-cli/acslam-cli
[ -x "$cli" ] || bash scripts/setup.sh
for name in paper-world bailey-webmap bailey-densemap long-loop; do
    "$cli" simulate --ini "ini/$name.ini" --out "datasets/$name"
done
