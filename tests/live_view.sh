#!/usr/bin/env bash
# CTest: acslam-cli run --live.
#  - Without a display (DISPLAY unset, or naming no X server: waited for 5 s) --live is a
#    one-line error and a non-zero exit, before anything runs (no output folder).
#  - A display whose X server starts half a second after the run: waited for, the run complete.
#  - Under Xvfb: kf-slam_demo with --live --live-every 5 shows the scene: a screenshot of the
#    window (xwd, converted by netpbm) at the end of the run (held by ACSLAM_LIVE_HOLD_S) has
#    the scene's colours in enough pixels (image_colours: true path, estimated landmarks,
#    particles, sensor rays, the grid, a white background), not a blank window; SIGTERM
#    during the hold ends it, the run complete (exit 0).
#  - Closing the window (WM_DELETE_WINDOW, as a window manager sends it: x11_close_window.py)
#    stops a run like SIGINT: outputs kept, metrics.json "complete": false, exit 130.
#  - Ctrl-C in the terminal (pty_ctrl_c.py types it on a pseudo terminal) while the final map
#    waits for a key ends the process within 30 s, the run complete (exit 0).
#  - --live-pace 0.03 on kf-slam_demo (250 steps): the run takes at least 250 x 0.03 s (a lower
#    bound only) and writes its outputs; a bad --live-pace is a one-line error (exit 1).
# Skips (exit 77) only where Xvfb cannot start. The screenshot is kept as live_view.png in the
# test's working directory (the build's tests/ folder).
# Usage: live_view.sh ACSLAM_CLI IMAGE_COLOURS SOURCE_DIR
set -euo pipefail
cli=$1 colours=$2 src=$3
data=/usr/share/mrpt/datasets
rawlog=$data/kf-slam_demo.rawlog
gt=$data/kf-slam_demo_ground_truth_robot_path.txt
gtl=$data/kf-slam_demo_ground_truth.txt
[ -f "$rawlog" ] || { echo "needs $rawlog (apt-get install mrpt-common)"; exit 1; }
for tool in xwd xwdtopnm pnmtopng python3; do
    command -v "$tool" >/dev/null || { echo "FAIL: needs $tool (bash scripts/setup.sh installs it)"; exit 1; }
done
work=$(mktemp -d)
xvfb= late_xvfb=
cleanup() {
    if [ -n "$xvfb" ]; then kill "$xvfb" 2>/dev/null || true; wait "$xvfb" 2>/dev/null || true; fi
    if [ -n "$late_xvfb" ]; then kill "$late_xvfb" 2>/dev/null || true; fi
    rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
field() { sed -n "s/^  \"$1\": \(.*\),\?$/\1/p" "$2" | tr -d ','; }
# The leak checker of a sanitizer build: the GUI libraries (GTK, Mesa, fontconfig) keep
# allocations until exit by design; ours are still checked.
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$src/tests/lsan-gui.supp:print_suppressions=0"

# --- no display -----------------------------------------------------------------------------
for display in "" ":64999"; do
    if [ -z "$display" ]; then environment=(-u DISPLAY); else environment=("DISPLAY=$display"); fi
    rc=0
    env "${environment[@]}" "$cli" run --rawlog "$rawlog" --out "$work/none" --live \
        >"$work/out.txt" 2>"$work/err.txt" || rc=$?
    [ "$rc" -ne 0 ] || fail "--live without a display (DISPLAY='$display') exited 0"
    [ "$(wc -l <"$work/err.txt")" -eq 1 ] ||
        { cat "$work/err.txt"; fail "--live without a display: not a one-line error"; }
    if [ -z "$display" ]; then
        grep -q "^acslam-cli: error: --live: no display: DISPLAY is not set" "$work/err.txt" ||
            { cat "$work/err.txt"; fail "--live, DISPLAY unset: message"; }
    else
        grep -q "^acslam-cli: error: --live: cannot open display '$display'" "$work/err.txt" ||
            { cat "$work/err.txt"; fail "--live, DISPLAY=$display: message"; }
    fi
    [ ! -e "$work/none" ] || fail "--live without a display ran (it wrote $work/none)"
done
# --live-pace is checked before the display.
for pace in -1 nan inf abc 0.1s; do
    rc=0
    env -u DISPLAY "$cli" run --rawlog "$rawlog" --out "$work/none" --live --live-pace "$pace" \
        >"$work/out.txt" 2>"$work/err.txt" || rc=$?
    [ "$rc" -eq 1 ] || fail "--live-pace $pace: exit $rc, expected 1"
    [ "$(cat "$work/err.txt")" = "acslam-cli: error: --live-pace $pace: not a number of seconds >= 0" ] ||
        { cat "$work/err.txt"; fail "--live-pace $pace: message"; }
done
rc=0
"$cli" run --rawlog "$rawlog" --out "$work/none" --live-pace 0.1 >"$work/out.txt" 2>"$work/err.txt" ||
    rc=$?
[ "$rc" -eq 1 ] && [ "$(cat "$work/err.txt")" = "acslam-cli: error: --live-pace: needs --live" ] ||
    { cat "$work/err.txt"; fail "--live-pace without --live: exit $rc"; }
[ ! -e "$work/none" ] || fail "a bad --live-pace ran (it wrote $work/none)"
echo "no display: one-line errors, nothing run; bad --live-pace: one-line errors"

# --- Xvfb -----------------------------------------------------------------------------------
command -v Xvfb >/dev/null || { echo "SKIP: Xvfb is not installed (apt-get install xvfb)"; exit 77; }

# --- a display that comes late --------------------------------------------------------------
# The run starts first, its X server half a second later (a free display number, taken by
# name): --live waits for the display (up to 5 s) instead of failing on it.
late=
for n in $(seq 100 199); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] || { late=$n; break; }
done
[ -n "$late" ] || fail "no free display number in :100..:199"
rc=0
DISPLAY=:$late ACSLAM_LIVE_HOLD_S=0 "$cli" run --rawlog "$rawlog" --out "$work/late" --live \
    --live-every 50 >"$work/out.txt" 2>"$work/err.txt" &
pid=$!
sleep 0.5
Xvfb ":$late" -screen 0 640x480x24 -nolisten tcp >"$work/xvfb-late.log" 2>&1 &
late_xvfb=$!
wait "$pid" || rc=$?
if ! kill "$late_xvfb" 2>/dev/null; then  # it could not take the number: another server did
    cat "$work/xvfb-late.log"
    echo "note: Xvfb could not start on :$late; the late display is not checked"
else
    wait "$late_xvfb" 2>/dev/null || true
    [ "$rc" -eq 0 ] || { cat "$work/err.txt"; fail "a display that came 0.5 s late: exit $rc"; }
    [ "$(field complete "$work/late/metrics.json")" = true ] || fail "late display: run not complete"
    echo "a display that came 0.5 s after the run started was waited for (exit 0)"
fi
late_xvfb=
# -displayfd: the server picks a free display and writes its number once it accepts clients.
exec 3>"$work/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -br >"$work/xvfb.log" 2>&1 &
xvfb=$!
exec 3>&-
for _ in $(seq 1 200); do
    [ -s "$work/display" ] && break
    kill -0 "$xvfb" 2>/dev/null || break
    sleep 0.05
done
[ -s "$work/display" ] || { cat "$work/xvfb.log"; echo "SKIP: Xvfb cannot start"; exit 77; }
export DISPLAY=:$(head -1 "$work/display")

# The window (1000 x 750 at the top left, no window manager) grabbed once the outputs are
# written, while the last frame is held on screen; retried until the last frame is drawn.
# On a loaded machine MRPT has once failed to open the window (ctest -j2 beside other builds:
# "MRPT could not open its 3D window"): the run's output is then printed and the run tried
# once more.
for attempt in 1 2; do
    rm -rf "$work/run"
    ACSLAM_LIVE_HOLD_S=60 "$cli" run --rawlog "$rawlog" --ground-truth "$gt" \
        --ground-truth-landmarks "$gtl" --out "$work/run" --live --live-every 5 \
        >"$work/out.txt" 2>"$work/err.txt" &
    pid=$!
    for _ in $(seq 1 1200); do
        grep -q "^outputs in" "$work/out.txt" && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
    done
    grep -q "^outputs in" "$work/out.txt" && break
    kill "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    echo "attempt $attempt: the live run did not finish; it printed:"
    cat "$work/out.txt" "$work/err.txt"
    [ "$attempt" = 1 ] || fail "the live run did not finish"
done
checks=(0,0,1000,750 true_path=235,40,150:100 estimated_landmarks=220,20,20:300
        particles=20,160,40:5 sensor_rays=110,160,240:200 grid=200,200,200:5000
        background=255,255,255:300000)
shown=no
for _ in $(seq 1 40); do
    xwd -root -silent | xwdtopnm 2>/dev/null | pnmtopng >"$work/live_view.png"
    if "$colours" "$work/live_view.png" "${checks[@]}" >"$work/colours.txt"; then
        shown=yes
        break
    fi
    sleep 0.25
done
cp "$work/live_view.png" live_view.png 2>/dev/null || true
cat "$work/colours.txt"
[ "$shown" = yes ] || fail "the live view does not show the scene (see live_view.png)"
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/err.txt"; fail "SIGTERM during the hold: exit $rc, expected 0"; }
[ "$(field complete "$work/run/metrics.json")" = true ] || fail "the live run is not complete"
[ "$(field steps "$work/run/metrics.json")" = 250 ] || fail "the live run did not do 250 steps"

# --- closing the window stops the run -------------------------------------------------------
# 2000 particles of FastSLAM 2.0: seconds of work, so the window, closed half a second after it
# appears, closes mid-run.
# On a loaded machine the window has once failed to appear (seen once in CI): the run's output
# is then printed and the run tried once more, so that the check below is still made.
for attempt in 1 2; do
    rm -rf "$work/closed"
    "$cli" run --rawlog "$rawlog" --out "$work/closed" --live --algorithm FastSLAM2 \
        --set "PF_options.sampleSize 2000" >"$work/out.txt" 2>"$work/err.txt" &
    pid=$!
    if python3 "$src/tests/x11_close_window.py" "acslam: " 60 0.5 "$pid"; then break; fi
    kill "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    echo "attempt $attempt: no live view window to close; the run printed:"
    cat "$work/out.txt" "$work/err.txt"
    [ "$attempt" = 1 ] || fail "no live view window to close"
done
rc=0
wait "$pid" || rc=$?
[ "$rc" -eq 130 ] || { cat "$work/err.txt"; fail "closing the window: exit $rc, expected 130"; }
grep -q "^acslam-cli: interrupted: live view window closed after step [0-9]* of 250: the outputs so far are in" \
    "$work/err.txt" || { cat "$work/err.txt"; fail "closing the window: message"; }
m=$work/closed/metrics.json
[ "$(field complete "$m")" = false ] || fail "closing the window: $m: complete is not false"
[ "$(field steps "$m")" -lt 250 ] || fail "closing the window: $m: all 250 steps done"
for f in trajectory.tum landmarks.txt steps.csv config.ini map.png map.3Dscene; do
    [ -s "$work/closed/$f" ] || fail "closing the window: no $f"
done
echo "live view: the scene on screen, SIGTERM ends the hold, closing the window stopped the" \
    "run after step $(field steps "$m") of 250 (exit 130, complete false)"

# --- Ctrl-C in the terminal ends the held final view ----------------------------------------
# No ACSLAM_LIVE_HOLD_S: the final map waits for a key. Retried once if the view never came.
for attempt in 1 2; do
    rm -rf "$work/ctrl_c"
    rc=0
    env -u ACSLAM_LIVE_HOLD_S python3 "$src/tests/pty_ctrl_c.py" "press a key in its window" \
        120 30 "$work/ctrl_c.txt" "$cli" run --rawlog "$rawlog" --out "$work/ctrl_c" --live \
        >"$work/pty.txt" || rc=$?
    [ "$rc" -ne 2 ] && break
    echo "attempt $attempt: the final map was not held; the run printed:"
    cat "$work/pty.txt" "$work/ctrl_c.txt"
    [ "$attempt" = 1 ] || fail "Ctrl-C: the final map was never held"
done
cat "$work/pty.txt"
[ "$rc" -eq 0 ] || { cat "$work/ctrl_c.txt"; fail "Ctrl-C during the held final view: not ended"; }
grep -qx "exit: 0" "$work/pty.txt" ||
    { cat "$work/ctrl_c.txt"; fail "Ctrl-C during the held final view: expected exit 0"; }
[ "$(field complete "$work/ctrl_c/metrics.json")" = true ] || fail "Ctrl-C: the run is not complete"

# --- --live-pace: at least 250 x pace seconds -----------------------------------------------
pace=0.03
for attempt in 1 2; do
    rm -rf "$work/paced"
    rc=0
    start=$(date +%s.%N)
    ACSLAM_LIVE_HOLD_S=0 "$cli" run --rawlog "$rawlog" --out "$work/paced" --live \
        --live-pace "$pace" >"$work/out.txt" 2>"$work/err.txt" || rc=$?
    end=$(date +%s.%N)
    [ "$rc" -eq 0 ] && break
    echo "attempt $attempt: the paced run exited $rc:"
    cat "$work/out.txt" "$work/err.txt"
    [ "$attempt" = 1 ] || fail "--live-pace $pace: exit $rc"
done
elapsed=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
awk -v e="$elapsed" -v p="$pace" 'BEGIN { exit !(e >= 250 * p) }' ||
    fail "--live-pace $pace: 250 steps in $elapsed s, under 250 x $pace s"
[ "$(field complete "$work/paced/metrics.json")" = true ] || fail "the paced run is not complete"
[ "$(field steps "$work/paced/metrics.json")" = 250 ] || fail "the paced run did not do 250 steps"
for f in trajectory.tum landmarks.txt steps.csv config.ini map.png map.3Dscene; do
    [ -s "$work/paced/$f" ] || fail "--live-pace: no $f"
done
echo "live view: Ctrl-C ended the held final view (exit 0); --live-pace $pace: 250 steps in" \
    "$elapsed s (>= $(awk -v p="$pace" 'BEGIN { print 250 * p }') s), outputs written"
