#!/usr/bin/env bash
# CTest: `cmake --install` of this build into a temporary prefix, then two projects outside the
# tree are configured, built and run, each replaying MRPT's kf-slam demo through
# acslam::FastSlamPdf and mrpt::bayes::CParticleFilter:
#  - tests/consumer: find_package(acslam), links acslam::acslam (everything);
#  - tests/consumer/filter: find_package(acslam COMPONENTS filter), links acslam::filter alone
#    and reads the rawlog with MRPT's CRawlog. Its CMake cache must show no search for
#    mrpt-slam, mrpt-gui, mrpt-tclap, OpenCV, X11 or Ceres, and its program no direct (NEEDED) OpenCV,
#    X11 or mrpt-gui library, and no mrpt-gui among all it loads (ldd). MRPT's own libmrpt-obs
#    pulls OpenCV (itself and through mrpt-img) and X11 (through GL's libGLX) in: printed,
#    not failed.
# First the installed headers are checked against libacslam/include (the same layer folders).
# Usage: install_consumer.sh CMAKE BUILD_DIR SOURCE_DIR CXX_COMPILER SANITIZE(ON|OFF)
set -euo pipefail
cmake=$1 build=$2 src=$3 cxx=$4 sanitize=$5
data=/usr/share/mrpt/datasets
[ -f "$data/kf-slam_demo.rawlog" ] || { echo "needs $data/kf-slam_demo.rawlog (mrpt-common)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
for f in acslamConfig.cmake acslamConfigVersion.cmake acslam-targets.cmake \
         acslam-{filter,smoother,data,evaluation,app}-targets.cmake; do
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
# consume PROJECT_DIR BUILD_DIR: configures and builds it against the installed package.
consume() {
    "$cmake" -S "$1" -B "$2" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$work/prefix" "${flags[@]}" \
        >"$2.configure.log" 2>&1 ||
        { cat "$2.configure.log"; echo "FAIL: the consumer $1 does not configure"; exit 1; }
    "$cmake" --build "$2" >"$2.build.log" 2>&1 ||
        { tail -30 "$2.build.log"; echo "FAIL: the consumer $1 does not build"; exit 1; }
}
consume "$src/tests/consumer" "$work/build"
"$work/build/replay_kf_slam_demo" "$data/kf-slam_demo.rawlog" \
    "$data/kf-slam_demo_ground_truth_robot_path.txt"

# acslam::filter's exported link interface names none of the upper layers' dependencies.
iface=$(grep -h 'INTERFACE_LINK_LIBRARIES' $(find "$work/prefix" -name acslam-filter-targets.cmake))
upper=$(grep -oE 'mrpt::(slam|maps|gui|tclap)|opencv[a-z_]*|X11[:A-Za-z0-9_]*|[Cc]eres[:A-Za-z0-9_]*|acslam::[a-z]+' \
        <<<"$iface" || true)
[ -z "$upper" ] || { echo "FAIL: acslam::filter links" $upper; exit 1; }
consume "$src/tests/consumer/filter" "$work/build-filter"
# What find_package(acslam COMPONENTS filter) searched for: each package found leaves its
# cache entry (PACKAGE_DIR, or FindX11's X11_X11_LIB).
searched=$(grep -E '^(mrpt-slam|mrpt-maps|mrpt-gui|mrpt-tclap|OpenCV|Ceres)_DIR:|^X11_X11_LIB:' \
    "$work/build-filter/CMakeCache.txt" || true)
[ -z "$searched" ] || { echo "FAIL: find_package(acslam COMPONENTS filter) looked for more than" \
                             "the filter needs:"; echo "$searched"; exit 1; }
bin=$work/build-filter/filter_only_kf_slam_demo
"$bin" "$data/kf-slam_demo.rawlog" "$data/kf-slam_demo_ground_truth_robot_path.txt"
command -v readelf >/dev/null && command -v ldd >/dev/null ||
    { echo "FAIL: needs readelf (binutils) and ldd (libc-bin)"; exit 1; }
needed() { readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'; }
direct=$(needed "$bin" | grep -E '^lib(opencv|X11|mrpt-gui)' || true)
[ -z "$direct" ] || { echo "FAIL: the filter-only program links directly:" $direct; exit 1; }
loaded=$(ldd "$bin")
gui=$(grep -E 'libmrpt-gui' <<<"$loaded" || true)
[ -z "$gui" ] || { echo "FAIL: the filter-only program loads mrpt-gui:" $gui; exit 1; }
echo "filter only: $(needed "$bin" | wc -l) direct libraries, none of OpenCV, X11 or mrpt-gui;" \
     "$(grep -c '=>' <<<"$loaded") loaded in all, no mrpt-gui"
# Informative: which MRPT library brings OpenCV and X11 in (NEEDED, followed back from them).
declare -A needs
for lib in $(awk '$2 == "=>" && $3 ~ /^\// {print $3}' <<<"$loaded"); do
    needs[$(basename "$lib")]=" $(needed "$lib" | tr '\n' ' ')"
done
chain() {  # LIB: LIB <- a library that needs it <- ... up to an MRPT library
    local x=$1 out=$1 by i
    for i in 1 2 3 4 5 6; do
        [[ $x == libmrpt-* ]] && break
        by=$(for k in "${!needs[@]}"; do if [[ ${needs[$k]} == *" $x "* ]]; then echo "$k"; fi; done |
                 LC_ALL=C sort | awk '/^libmrpt-/ {print; found=1; exit} NR == 1 {first=$0}
                                      END {if (!found && first) print first}')
        [ -n "$by" ] || break
        out+=" <- $by" x=$by
    done
    echo "$out"
}
ocv=$(for k in "${!needs[@]}"; do
          if [[ $k == libmrpt-* && ${needs[$k]} == *" libopencv_"* ]]; then echo "$k"; fi
      done | LC_ALL=C sort)
echo "  OpenCV, needed by MRPT's" $ocv
for k in "${!needs[@]}"; do
    if [[ $k == libX11.so* ]]; then echo "  X11: $(chain "$k")"; fi
done
