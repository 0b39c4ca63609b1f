#!/usr/bin/env bash
# Position RMSE of each algorithm on each INI's dataset over filter seeds 1..N (MRPT_EKF is
# deterministic: one run), as a Markdown table.
# Usage: scripts/seed-table.sh [-n SEEDS] [-a "ACSLAM MRPT_EKF ..."] INI...
#        (after scripts/setup.sh; outputs under out/seed-table/)
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=build/apps/acslam-cli/acslam-cli
SEEDS=5
ALGOS="ACSLAM MRPT_EKF"
while getopts "n:a:" opt; do
  case $opt in
    n) SEEDS=$OPTARG ;;
    a) ALGOS=$OPTARG ;;
    *) echo "usage: $0 [-n SEEDS] [-a ALGORITHMS] INI..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
echo "| dataset | algorithm | runs | position RMSE [m] mean +- std (min..max) | odometry RMSE [m] | landmarks (mean) | particles (mean) | filter CPU [s] (mean) |"
echo "|---|---|---|---|---|---|---|---|"
for ini in "$@"; do
  name=$(basename "$ini" .ini)
  for a in $ALGOS; do
    n=$SEEDS
    [ "$a" = MRPT_EKF ] && n=1
    for s in $(seq 1 "$n"); do
      out="out/seed-table/$name/$a-$s"
      "$CLI" run --ini "$ini" --algorithm "$a" --seed "$s" --out "$out" >/dev/null
      echo "$out/metrics.json"
    done | python3 -c "
import json, sys, statistics as st
m = [json.load(open(l.strip())) for l in sys.stdin]
r = [x['position_rmse_m'] for x in m]
sd = st.stdev(r) if len(r) > 1 else 0.0
print('| $name | $a | %d | %.3f +- %.3f (%.3f..%.3f) | %.3f | %.0f | %.1f | %.3f |' % (
    len(r), st.mean(r), sd, min(r), max(r), m[0]['odometry_position_rmse_m'],
    st.mean(x['landmarks_estimated'] for x in m), st.mean(x['mean_particles'] for x in m),
    st.mean(x['filter_cpu_s'] for x in m)))"
  done
done
