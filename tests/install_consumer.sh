#!/usr/bin/env bash
# CTest: `cmake --install` of this build into a temporary prefix, then a project outside the
# tree (tests/consumer) that calls find_package(acslam) is configured, built and run: it
# replays MRPT's kf-slam demo through acslam::FastSlamPdf and mrpt::bayes::CParticleFilter.
# First the installed headers are checked against libacslam/include (the same layer folders).
# Usage: install_consumer.sh CMAKE BUILD_DIR SOURCE_DIR CXX_COMPILER SANITIZE(ON|OFF)
set -euo pipefail
cmake=$1 build=$2 src=$3 cxx=$4 sanitize=$5
data=/usr/share/mrpt/datasets
[ -f "$data/kf-slam_demo.rawlog" ] || { echo "needs $data/kf-slam_demo.rawlog (mrpt-common)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
for f in acslamConfig.cmake acslamConfigVersion.cmake acslamTargets.cmake; do
    find "$work/prefix" -name "$f" | grep -q . || { echo "FAIL: no $f installed"; exit 1; }
done
# The installed headers mirror the source tree's, layer folders included (acslam/filter/...).
want=$(cd "$src/libacslam/include" && find acslam -type f | LC_ALL=C sort)
got=$(cd "$work/prefix/include" 2>/dev/null && find acslam -type f | LC_ALL=C sort || true)
[ "$want" = "$got" ] || { echo "FAIL: installed headers differ from libacslam/include:";
                          diff <(echo "$want") <(echo "$got"); exit 1; }
flags=()
if [ "$sanitize" = ON ]; then  # the installed library is instrumented: so must the program be
    flags+=("-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -fno-omit-frame-pointer"
            "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
fi
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
"$cmake" -S "$src/tests/consumer" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$work/prefix" "${flags[@]}" >"$work/configure.log" 2>&1 ||
    { cat "$work/configure.log"; echo "FAIL: the consumer does not configure"; exit 1; }
"$cmake" --build "$work/build" >"$work/build.log" 2>&1 ||
    { tail -30 "$work/build.log"; echo "FAIL: the consumer does not build"; exit 1; }
"$work/build/replay_kf_slam_demo" "$data/kf-slam_demo.rawlog" \
    "$data/kf-slam_demo_ground_truth_robot_path.txt"
