#!/usr/bin/env bash
# CTest: SIGINT / SIGTERM during acslam-cli run keeps the outputs (metrics.json "complete":
# false, exit 128 + signal); SIGINT during acslam-cli compare keeps the complete jobs, and the
# same command run again resumes and ends with the records and tables of an uninterrupted run.
#
# Deterministic, without sleeps: the signal is sent while the process is blocked opening a
# FIFO that stands in for a ground-truth file (its handler installed: /proc/PID/status
# SigCgt), and the FIFO is fed afterwards. The run then stops after its first step.
# Usage: interrupt_resume.sh ACSLAM_CLI
set -euo pipefail
cli=$1
cli_exe=$(readlink -f "$cli")
data=/usr/share/mrpt/datasets
rawlog=$data/kf-slam_demo.rawlog gt=$data/kf-slam_demo_ground_truth_robot_path.txt
[ -f "$rawlog" ] || { echo "needs $rawlog (apt-get install mrpt-common)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
set -m  # job control: a background job of a non-interactive shell would ignore SIGINT

fail() { echo "FAIL: $*"; exit 1; }
# runs.csv without its CPU-time and memory columns (found by name in the header).
untimed() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i == "filter_cpu_s" || $i == "filter_cpu_ms_per_step" || $i == "peak_memory_mib") }
             { line = ""; for (i = 1; i <= NF; i++) if (!drop[i]) line = line $i ","; print line }' "$1"
}
# Waits until process $1, once it runs acslam-cli (not the shell forked to start it), catches
# signal number $2 (bit $2 - 1 of SigCgt).
wait_for_handler() {
    local mask
    for _ in $(seq 1 6000); do
        if [ "$(readlink "/proc/$1/exe" 2>/dev/null)" = "$cli_exe" ]; then
            mask=$(awk '/^SigCgt:/ {print $2}' "/proc/$1/status" 2>/dev/null || true)
            [ -n "$mask" ] && (((0x$mask >> ($2 - 1)) & 1)) && return 0
        fi
        sleep 0.01
    done
    fail "process $1 never installed a handler for signal $2"
}
# Waits until command $ready succeeds (polling), if one is set.
wait_until_ready() {
    [ -z "${ready:-}" ] && return 0
    for _ in $(seq 1 6000); do
        $ready && return 0
        sleep 0.01
    done
    fail "never ready: $ready"
}
# Runs "$@" in the background with $fifo as the ground truth still unwritten, sends signal $sig
# once it is handled (and $ready), then feeds the FIFO; the exit code is left in $rc.
interrupt() {
    "$@" >"$work/out.txt" 2>"$work/err.txt" &
    local pid=$!
    wait_for_handler "$pid" "$signum"
    wait_until_ready
    kill "-$sig" "$pid"
    # The feeder blocks until the process opens the FIFO (it may have stopped without).
    (cat "$gt" >"$fifo") &
    local feeder=$!
    rc=0
    wait "$pid" || rc=$?
    kill "$feeder" 2>/dev/null || true
    wait "$feeder" 2>/dev/null || true
}
field() { sed -n "s/^  \"$1\": \(.*\),\?$/\1/p" "$2" | tr -d ','; }

# --- run: SIGINT, then SIGTERM --------------------------------------------------------------
fifo=$work/gt-fifo.txt
for pair in INT:2:130 TERM:15:143; do
    IFS=: read -r sig signum code <<<"$pair"
    rm -f "$fifo" && mkfifo "$fifo"
    interrupt "$cli" run --rawlog "$rawlog" --ground-truth "$fifo" --out "$work/run-$sig"
    [ "$rc" -eq "$code" ] || { cat "$work/err.txt"; fail "run, SIG$sig: exit $rc, expected $code"; }
    m=$work/run-$sig/metrics.json
    [ "$(field complete "$m")" = false ] || fail "run, SIG$sig: $m: complete is not false"
    [ "$(field steps "$m")" = 1 ] || fail "run, SIG$sig: $m: $(field steps "$m") steps, expected 1"
    for f in trajectory.tum landmarks.txt steps.csv config.ini map.png map.3Dscene; do
        [ -s "$work/run-$sig/$f" ] || fail "run, SIG$sig: no $f"
    done
    grep -q "^acslam-cli: interrupted: SIG$sig after step 1 of 250: the outputs so far are in" \
        "$work/err.txt" || { cat "$work/err.txt"; fail "run, SIG$sig: message"; }
done
# Uninterrupted: complete, exit 0.
"$cli" run --rawlog "$rawlog" --ground-truth "$gt" --out "$work/run-whole" >/dev/null
[ "$(field complete "$work/run-whole/metrics.json")" = true ] || fail "whole run: complete is not true"

# --- compare: SIGINT in the second dataset, then resume -------------------------------------
printf '[SLAM_App]\nrawlog = %s\nground_truth = %s\n' "$rawlog" "$gt" >"$work/demo.ini"
printf '[SLAM_App]\nrawlog = %s\nground_truth = %s\n' "$rawlog" "$work/gt-b.txt" >"$work/demo-b.ini"
cat >"$work/compare.ini" <<INI
[Compare]
datasets = demo, demo_b
methods = ACSLAM, FastSLAM2@ACSLAM
seeds = 1..2
reference = FastSLAM2@ACSLAM
[demo]
ini = demo.ini
[demo_b]
ini = demo-b.ini
INI
cp "$gt" "$work/gt-b.txt"
"$cli" compare --ini "$work/compare.ini" --out "$work/reference" >/dev/null

# The signal once the first dataset's two jobs are in runs.csv (a header and 2 x 2 rows):
# the second dataset's ground truth (the FIFO) is then being opened, or about to be.
first_dataset_done() { [ -f "$work/resumed/runs.csv" ] && [ "$(wc -l <"$work/resumed/runs.csv")" -eq 5 ]; }
fifo=$work/gt-b.txt sig=INT signum=2 ready=first_dataset_done
rm -f "$fifo" && mkfifo "$fifo"
interrupt "$cli" compare --ini "$work/compare.ini" --out "$work/resumed"
[ "$rc" -eq 130 ] || { cat "$work/err.txt"; fail "compare, SIGINT: exit $rc, expected 130"; }
grep -q "^acslam-cli: interrupted: SIGINT: 2 of 4 (dataset, seed) jobs complete in" "$work/err.txt" ||
    { cat "$work/err.txt"; fail "compare, SIGINT: message"; }
[ "$(tail -n +2 "$work/resumed/runs.csv" | cut -d, -f1 | sort -u)" = demo ] ||
    fail "compare, SIGINT: runs.csv should hold the first dataset's runs only"
[ ! -e "$work/resumed/table_localization.csv" ] || fail "compare, SIGINT: tables written"

rm -f "$fifo" && cp "$gt" "$work/gt-b.txt"
"$cli" compare --ini "$work/compare.ini" --out "$work/resumed" >/dev/null 2>"$work/err.txt"
grep -q "resuming in .*: 2 of 4 (dataset, seed) jobs already complete" "$work/err.txt" ||
    { cat "$work/err.txt"; fail "compare resumed: no resume note"; }
# CPU times and memory (runs.csv columns 20-22, steps.csv column 8) differ between runs.
cmp "$work/reference/table_localization.csv" "$work/resumed/table_localization.csv" ||
    fail "resumed table_localization.csv differs from the uninterrupted run's"
cmp <(untimed "$work/reference/runs.csv") <(untimed "$work/resumed/runs.csv") ||
    fail "resumed runs.csv differs from the uninterrupted run's"
cmp <(cut -d, -f1-7,9- "$work/reference/steps.csv") \
    <(cut -d, -f1-7,9- "$work/resumed/steps.csv") ||
    fail "resumed steps.csv differs from the uninterrupted run's"
echo "run: SIGINT and SIGTERM kept the first step (exits 130, 143); compare resumed 2 of 4 jobs" \
    "and matches the uninterrupted run"
