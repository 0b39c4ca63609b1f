#!/usr/bin/env bash
# The README's kf-slam_demo table: each algorithm over seeds 1..10, landmark IDs ignored.
# Usage: scripts/kf-slam-demo-table.sh [build dir]   (after scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
CLI="${1:-build}/apps/acslam-cli/acslam-cli"
OUT=out/kf-slam-demo-seeds
echo "| algorithm | particles (mean) | position RMSE [m] mean +- std (min..max), seeds 1..10 | landmarks (mean) | filter CPU [s] (mean) |"
echo "|---|---|---|---|---|"
for a in ACSLAM CESLAM FastSLAM2 FastSLAM1; do
  for s in $(seq 1 10); do
    "$CLI" run --ini ini/$a-kf-slam-demo.ini --seed "$s" --out "$OUT/$a-$s" >/dev/null
    python3 - "$OUT/$a-$s/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print(m["position_rmse_m"], m["mean_particles"], m["landmarks_estimated"], m["filter_cpu_s"])
PY
  done | python3 -c "
import sys, statistics as st
rows = [list(map(float, l.split())) for l in sys.stdin]
r = [x[0] for x in rows]
print('| $a | %.1f | %.4f +- %.4f (%.4f..%.4f) | %.0f | %.3f |' % (
    st.mean(x[1] for x in rows), st.mean(r), st.stdev(r), min(r), max(r),
    st.mean(x[2] for x in rows), st.mean(x[3] for x in rows)))"
done
