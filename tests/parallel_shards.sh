#!/usr/bin/env bash
# CTest: a comparison run as three shards under GNU parallel, then merged, gives the records
# and tables of the same comparison run whole (CPU times and memory aside).
# Usage: parallel_shards.sh ACSLAM_CLI
set -euo pipefail
cli=$1
command -v parallel >/dev/null ||
    { echo "needs GNU parallel: apt-get install parallel (bash scripts/setup.sh installs it)"; exit 1; }
data=/usr/share/mrpt/datasets
rawlog=$data/kf-slam_demo.rawlog gt=$data/kf-slam_demo_ground_truth_robot_path.txt
[ -f "$rawlog" ] || { echo "needs $rawlog (apt-get install mrpt-common)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# runs.csv without its CPU-time and memory columns (found by name in the header).
untimed() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i == "filter_cpu_s" || $i == "filter_cpu_ms_per_step" || $i == "peak_memory_mib") }
             { line = ""; for (i = 1; i <= NF; i++) if (!drop[i]) line = line $i ","; print line }' "$1"
}

printf '[SLAM_App]\nrawlog = %s\nground_truth = %s\n' "$rawlog" "$gt" >"$work/demo.ini"
cat >"$work/compare.ini" <<INI
[Compare]
datasets = demo, demo_ids
methods = ACSLAM, FastSLAM2@ACSLAM, FastSLAM1@10
seeds = 1..3
reference = FastSLAM2@ACSLAM
[demo]
ini = demo.ini
[demo_ids]
ini = demo.ini
set = FastSLAM.use_landmark_ids true
INI
"$cli" compare --ini "$work/compare.ini" --out "$work/whole" >/dev/null
# Six (dataset, seed) jobs, two per shard, three shards at once.
parallel --will-cite --halt now,fail=1 \
    "$cli" compare --ini "$work/compare.ini" --shard {}/3 --out "$work/shard{}" ">/dev/null" ::: 1 2 3
"$cli" merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged" >/dev/null

for s in 1 2 3; do
    [ "$(tail -n +2 "$work/shard$s/runs.csv" | wc -l)" -eq 6 ] || fail "shard $s: not 2 jobs x 3 methods"
done
cmp "$work/whole/table_localization.csv" "$work/merged/table_localization.csv" ||
    fail "merged table_localization.csv differs from the whole run's"
# runs.csv without filter_cpu_s, filter_cpu_ms_per_step, peak_memory_mib; steps.csv without
# cpu_s; rows in any order.
cmp <(untimed "$work/whole/runs.csv" | sort) <(untimed "$work/merged/runs.csv" | sort) ||
    fail "merged runs.csv differs from the whole run's"
cmp <(cut -d, -f1-7 "$work/whole/steps.csv" | sort) <(cut -d, -f1-7 "$work/merged/steps.csv" | sort) ||
    fail "merged steps.csv differs from the whole run's"
for f in fig2_demo_ACSLAM.png fig3_error_vs_step_demo_ids.png fig_particles_demo.png; do
    [ -s "$work/merged/$f" ] || fail "merged: no $f"
done
echo "3 shards under GNU parallel, merged: the whole comparison's records and tables"
