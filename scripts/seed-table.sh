#!/usr/bin/env bash
# Position RMSE (and the honesty of the stated uncertainty: coverage of the 95 % ellipse, median
# error over std; see docs/accuracy.md) of each method on each INI's dataset over filter seeds 1..N (MRPT_EKF is
# deterministic: one run), as a Markdown table. A method is an algorithm, NAME:PRESET (a
# [FastSLAM] preset, e.g. ACSLAM:Paper) or MRPT_EKF; -s adds 'Section.key value' settings to
# every run (acslam-cli run --set), e.g. -s "FastSLAM.use_landmark_ids true".
# Usage: scripts/seed-table.sh [-n SEEDS] [-a "ACSLAM ACSLAM:Paper MRPT_EKF ..."] [-s SETTING]...
#        [-t TAG] [-d DIGITS] INI...   (after scripts/setup.sh; outputs under out/seed-table/TAG/)
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${ACSLAM_CLI:-build/apps/acslam-cli/acslam-cli}  # ACSLAM_CLI: another build's
SEEDS=5
ALGOS="ACSLAM MRPT_EKF"
TAG=default
DIGITS=3
SETS=()
while getopts "n:a:s:t:d:" opt; do
  case $opt in
    n) SEEDS=$OPTARG ;;
    a) ALGOS=$OPTARG ;;
    s) SETS+=(--set "$OPTARG") ;;
    t) TAG=$OPTARG ;;
    d) DIGITS=$OPTARG ;;
    *) echo "usage: $0 [-n SEEDS] [-a METHODS] [-s SETTING]... [-t TAG] [-d DIGITS] INI..." >&2
       exit 2 ;;
  esac
done
shift $((OPTIND - 1))
echo "| dataset | method | runs | position RMSE [m] mean +- std (min..max) | odometry RMSE [m] | landmarks (mean) | true / reference landmarks | spurious after SE(2) map fit (mean) | map-fit landmark RMSE [m] (mean) | particles (mean) | filter CPU [s] (mean) | underflow steps (sum) | 95 % coverage (mean) | median error / std (mean) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for ini in "$@"; do
  name=$(basename "$ini" .ini)
  for a in $ALGOS; do
    n=$SEEDS
    [ "$a" = MRPT_EKF ] && n=1
    algo=${a%%:*}
    preset=()
    [ "$algo" != "$a" ] && preset=(--set "FastSLAM.preset ${a#*:}")
    for s in $(seq 1 "$n"); do
      out="out/seed-table/$TAG/$name/$a-$s"
      "$CLI" run --ini "$ini" --algorithm "$algo" --seed "$s" --out "$out" \
        ${preset[@]+"${preset[@]}"} ${SETS[@]+"${SETS[@]}"} >/dev/null
      echo "$out/metrics.json"
    done | python3 -c "
import json, sys, statistics as st
m = [json.load(open(l.strip())) for l in sys.stdin]
r = [x['position_rmse_m'] for x in m]
sd = st.stdev(r) if len(r) > 1 else 0.0
f = '%.${DIGITS}f'
nan = float('nan')
ref = m[0].get('map_fit_matched', 0) + m[0].get('map_fit_missed', 0)
fit = [x['map_fit_rmse_m'] for x in m if isinstance(x.get('map_fit_rmse_m'), float)]
opt = lambda v, fmt: fmt % v if ref else '-'
num = lambda k: [x[k] for x in m if isinstance(x.get(k), float) and x[k] == x[k]]
mean_or = lambda v, fmt: fmt % st.mean(v) if v else '-'
print(('| $name | $a | %d | ' + f + ' +- ' + f + ' (' + f + '..' + f + ') | %.3f | %.0f | %s | %s | %s | %.1f | %.3f | %d | %s | %s |') % (
    len(r), st.mean(r), sd, min(r), max(r), m[0]['odometry_position_rmse_m'],
    st.mean(x['landmarks_estimated'] for x in m), opt(ref, '%d'),
    opt(st.mean(x.get('map_fit_spurious', nan) for x in m), '%.0f'),
    opt(st.mean(fit) if fit else nan, '%.2f'), st.mean(x['mean_particles'] for x in m),
    st.mean(x['filter_cpu_s'] for x in m), sum(x['underflow_steps'] for x in m),
    mean_or(num('position_coverage_95'), '%.2f'), mean_or(num('median_error_over_std'), '%.2g')))"
  done
done
