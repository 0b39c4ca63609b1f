#!/usr/bin/env bash
# CTest: MRPT's own kf-slam (EKF-SLAM on the landmarks) and rbpf-slam (grid-map RBPF on the
# laser) apps process a rawlog written by acslam-cli simulate, headless.
# Usage: mrpt_apps_accept_rawlog.sh ACSLAM_CLI SOURCE_DIR
set -euo pipefail
cli=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" simulate --ini "$src/ini/paper-world.ini" --out "$work/pw" >/dev/null

sed -e 's/^SHOW_3D_LIVE.*/SHOW_3D_LIVE = false/' -e "s|^logOutput_dir=.*|logOutput_dir=$work/kf|" \
    /usr/share/mrpt/config_files/kf-slam/EKF-SLAM_test_2d.ini >"$work/kf.ini"
kf-slam "$work/kf.ini" "$work/pw.rawlog" >"$work/kf.log" 2>&1
grep -q "Step 100 - Rawlog entries processed: 202" "$work/kf.log" ||
    { echo "kf-slam did not process all 101 steps:"; tail -5 "$work/kf.log"; exit 1; }

sed -e "s|^rawlog_file=.*|rawlog_file=$work/pw.rawlog|" -e 's/^SHOW_PROGRESS_IN_WINDOW=.*/SHOW_PROGRESS_IN_WINDOW=0/' \
    -e "s|^logOutput_dir=.*|logOutput_dir=$work/rbpf|" \
    /usr/share/mrpt/config_files/rbpf-slam/gridmapping_optimal_sampling.ini >"$work/rbpf.ini"
rbpf-slam "$work/rbpf.ini" >"$work/rbpf.log" 2>&1
rows=$(wc -l <"$work/rbpf/log_estimated_path.txt")
[ "$rows" -eq 101 ] || { echo "rbpf-slam estimated $rows poses, expected 101"; exit 1; }
echo "kf-slam and rbpf-slam processed all 101 steps"
