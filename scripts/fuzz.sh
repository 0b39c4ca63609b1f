#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (Clang, ASan + UBSan, -DACSLAM_FUZZ=ON) into
# build-fuzz/ and runs each for SECONDS (default 60) from a copy of its seed corpus in
# build-fuzz/corpus/<target> (the repository is never written). Crash, leak, timeout and
# out-of-memory reproducers go to build-fuzz/artifacts/<target>/, logs to build-fuzz/logs/.
# Prints one line per target and exits non-zero if any target found something.
# Usage: bash scripts/fuzz.sh [SECONDS]   (as root on a fresh machine: installs what is missing)
# Reproduce a finding: build-fuzz/tests/fuzz/<target> build-fuzz/artifacts/<target>/crash-...
# (with the ASAN_OPTIONS / UBSAN_OPTIONS below).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
TARGETS="fuzz_rawlog fuzz_ini fuzz_filter_step"

# The whole project is configured, so the app layer's X11 and wxWidgets headers are needed too.
bash scripts/install-packages.sh cmake ninja-build g++ clang libclang-rt-14-dev libmrpt-dev \
    libx11-dev libwxgtk3.2-dev libeigen3-dev libceres-dev libopencv-dev

CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DACSLAM_FUZZ=ON >/dev/null
cmake --build build-fuzz -j2 --target $TARGETS

# UBSan reports abort; leaks are findings. MRPT's deserializer sizes containers from the file:
# a request above max_allocation_size_mb fails, and tests/fuzz/fuzz_alloc.cpp makes that a
# std::bad_alloc (a clean error) instead of ASan's out-of-memory abort; fuzz_rawlog also caps
# the heap that reading one rawlog may use (fuzz_alloc.h: a std::deque grows in blocks no
# per-allocation cap sees). libFuzzer's -malloc_limit_mb sits above the cap, so it only sees
# what the cap lets through. The seeds huge_count_*.rawlog ask for 32 GB and more: they prove
# the set-up at the start of every run.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=256"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
mkdir -p build-fuzz/tmp
export TMPDIR="$PWD/build-fuzz/tmp"  # fuzz_rawlog's per-process input file

failed=0
summary=""
for t in $TARGETS; do
  corpus=build-fuzz/corpus/$t
  artifacts=build-fuzz/artifacts/$t
  log=build-fuzz/logs/$t.log
  rm -rf "$corpus"
  mkdir -p "$corpus" "$artifacts" build-fuzz/logs
  cp tests/fuzz/corpus/$t/* "$corpus/"
  seeds=$(ls "$corpus" | wc -l)
  dict=()
  [ -f tests/fuzz/$t.dict ] && dict=(-dict=tests/fuzz/$t.dict)
  echo "== $t: ${SECONDS_PER_TARGET} s from $seeds seeds (log: $log)"
  start=$(date +%s)
  rc=0
  build-fuzz/tests/fuzz/$t "$corpus" "${dict[@]}" -max_total_time="$SECONDS_PER_TARGET" \
      -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" >"$log" 2>&1 || rc=$?
  elapsed=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  units=$(ls "$corpus" | wc -l)
  if [ "$rc" -eq 0 ]; then
    result=ok
  else
    failed=1
    if grep -q "ERROR: libFuzzer: timeout" "$log"; then result=timeout
    elif grep -q "ERROR: LeakSanitizer" "$log"; then result=leak
    elif grep -q "acslam fuzz invariant" "$log"; then result=invariant
    elif grep -q "out-of-memory" "$log"; then result=out-of-memory
    elif grep -q "runtime error:" "$log"; then result=undefined-behaviour
    elif grep -q "ERROR: AddressSanitizer" "$log"; then result=address-error
    else result="crash (exit $rc)"; fi
    unit=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    echo "-- $t: $result; reproducer: ${unit:-none written}"
    grep -m1 -B2 -A25 -E "ERROR: |runtime error:|acslam fuzz invariant" "$log" || tail -40 "$log"
  fi
  summary+=$(printf '%-17s executions %-9s seconds %-4s corpus %4s -> %-5s result %s' \
      "$t" "${execs:-?}" "$elapsed" "$seeds" "$units" "$result")$'\n'
done
echo "== fuzz summary (${SECONDS_PER_TARGET} s per target)"
printf '%s' "$summary"
exit $failed
