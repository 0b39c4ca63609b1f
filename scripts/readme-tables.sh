#!/usr/bin/env bash
# Regenerates the result tables of README.md and docs/*.md into out/readme/*.md, each file
# headed by the line '<!-- made by: COMMAND (commit HASH) -->'. The pages paste a table from
# there together with that line, which the CTest docs_tables (tests/docs_tables.sh) requires
# above every table. Sections that run on the real data import it first when it is missing
# (bash scripts/import-datasets.sh, from ../shared/datasets).
# Usage: bash scripts/readme-tables.sh [--quick | SECTION...]
#   no argument: every section (the long ones are datasets, maps, closure, consistency, cpu and
#   bench);
#   --quick: kf-slam and compare-kf-slam, the tables on MRPT's kf-slam_demo (no imports).
# Sections: kf-slam compare-paper compare-kf-slam compare-mrclam compare-vp clutter
#           datasets ids phases mrclam-gaps soak bench maps closure consistency cpu calibration
set -euo pipefail
cd "$(dirname "$0")/.."
ALL="kf-slam compare-paper compare-kf-slam compare-mrclam compare-vp clutter datasets ids phases mrclam-gaps soak bench maps closure consistency cpu calibration"
NODATA="kf-slam compare-paper compare-kf-slam clutter phases soak calibration"  # no import needed
[ "${1:-}" = --quick ] && set -- kf-slam compare-kf-slam
for s in "$@"; do
  case " $ALL " in *" $s "*) ;; *) echo "readme-tables: unknown section '$s' (sections: $ALL)" >&2; exit 2 ;; esac
done
CLI=build/apps/acslam-cli/acslam-cli
[ -x "$CLI" ] || bash scripts/setup.sh
needs_data=$([ $# -eq 0 ] && echo 1 || echo 0)
for s in "$@"; do case " $NODATA " in *" $s "*) ;; *) needs_data=1 ;; esac; done
if [ "$needs_data" = 1 ] && [ ! -f out/datasets/victoria-park.rawlog ]; then bash scripts/import-datasets.sh; fi
OUT=out/readme
mkdir -p "$OUT"
COMMIT=$(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo "+changes")

# table NAME COMMAND...: runs COMMAND, writing its stdout to $OUT/NAME.md under a provenance line.
table() {
  local name=$1; shift
  echo "== $name: $*" >&2
  { echo "<!-- made by: $* (commit $COMMIT) -->"; "$@"; } > "$OUT/$name.md"
}
# compare NAME INI: a comparison into out/NAME (two shards on the two cores, merged), then its
# tables into $OUT/NAME.md.
compare() {
  local name=$1 ini=$2
  rm -rf "out/$name" "out/$name-s1" "out/$name-s2"
  "$CLI" compare --ini "$ini" --shard 1/2 --out "out/$name-s1" >/dev/null &
  "$CLI" compare --ini "$ini" --shard 2/2 --out "out/$name-s2" >/dev/null
  wait
  "$CLI" merge "out/$name-s1" "out/$name-s2" --out "out/$name" >/dev/null
  { echo "<!-- made by: acslam-cli compare --ini $ini (as shards 1/2 and 2/2, merged) (commit $COMMIT) -->"
    cat "out/$name/table_localization.md"; echo; cat "out/$name/table_runtime.md"; } > "$OUT/$name.md"
}
want() { [ $# -eq 0 ] && return 0; for s in "$@"; do [ "$s" = "$SECTION" ] && return 0; done; return 1; }
SECTIONS=("$@")
run() { SECTION=$1; want ${SECTIONS[@]+"${SECTIONS[@]}"}; }

SIM="ini/paper-world.ini ini/bailey-webmap.ini ini/bailey-densemap.ini ini/long-loop.ini"
MRCLAM="ini/mrclam-robot1.ini ini/mrclam-robot2.ini ini/mrclam-robot3.ini ini/mrclam-robot4.ini ini/mrclam-robot5.ini"
FILTERS="ACSLAM ACSLAM:Paper CESLAM FastSLAM2 FastSLAM1"

if run kf-slam; then
  table kf-slam bash scripts/seed-table.sh -n 10 -d 4 -t kf-slam -a "$FILTERS MRPT_EKF" ini/ACSLAM-kf-slam-demo.ini
  table kf-slam-eq4 bash scripts/seed-table.sh -n 10 -d 4 -t kf-slam-eq4 -a "CESLAM ACSLAM ACSLAM:Paper" \
    -s "FastSLAM.pose_uncertainty_in_association false" ini/ACSLAM-kf-slam-demo.ini
fi
run compare-paper && compare paper-compare ini/paper-compare.ini
run compare-kf-slam && compare kf-slam-demo-compare ini/kf-slam-demo-compare.ini
run compare-mrclam && compare mrclam-compare ini/mrclam-compare.ini
run compare-vp && compare victoria-park-compare ini/victoria-park-compare.ini
run clutter && compare paper-clutter ini/paper-clutter-compare.ini
if run phases; then
  [ -f out/paper-compare/runs.csv ] || compare paper-compare ini/paper-compare.ini
  table phases python3 scripts/error-by-phase.py out/paper-compare 45
fi
if run datasets; then
  table datasets-sim bash scripts/seed-table.sh -t datasets -a "$FILTERS MRPT_EKF" $SIM
  table datasets-mrclam bash scripts/seed-table.sh -t datasets -a "$FILTERS MRPT_EKF" $MRCLAM
  table datasets-vp bash scripts/seed-table.sh -t datasets -a "$FILTERS" ini/victoria-park.ini
fi
if run ids; then
  table ids bash scripts/seed-table.sh -d 4 -t ids -a "$FILTERS MRPT_EKF" -s "FastSLAM.use_landmark_ids true" \
    -s "MRPT_EKF.hide_landmark_ids false" ini/ACSLAM-kf-slam-demo.ini $MRCLAM ini/long-loop.ini
fi
if run mrclam-gaps; then
  # One Gaussian increment across MRCLAM's long gaps against odometry-only steps every 0.25 s.
  "$CLI" import mrclam --dir ../shared/datasets/utias-mrclam/dataset6 --robot 1 \
    --out out/datasets/mrclam-r1-nogaps >/dev/null 2>&1
  sed 's|mrclam-r1\.rawlog|mrclam-r1-nogaps.rawlog|; s|mrclam-r1_ground_truth_robot_path|mrclam-r1-nogaps_ground_truth_robot_path|' \
    ini/mrclam-robot1.ini > out/datasets/mrclam-robot1-nogaps.ini
  sed -i 's|\.\./out/datasets/|./|' out/datasets/mrclam-robot1-nogaps.ini
  table mrclam-gaps bash scripts/seed-table.sh -t mrclam-gaps -a "FastSLAM2 ACSLAM" \
    ini/mrclam-robot1.ini out/datasets/mrclam-robot1-nogaps.ini
fi
if run soak; then
  table soak "$CLI" soak --ini ini/soak.ini --steps 1000000 --report-every 100000
fi
if run maps; then
  # Landmark counts, spurious after the SE(2) map fit, RMSE: shipped, and each map mechanism.
  ALL="$SIM ini/ACSLAM-kf-slam-demo.ini $MRCLAM ini/victoria-park.ini"
  IDS="ini/long-loop.ini ini/paper-world.ini ini/bailey-densemap.ini ini/ACSLAM-kf-slam-demo.ini ini/mrclam-robot1.ini ini/mrclam-robot2.ini"
  table maps-default bash scripts/seed-table.sh -t maps-default -a "FastSLAM2 ACSLAM" $ALL
  table maps-tentative bash scripts/seed-table.sh -t maps-tentative -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.tentative_hits 2" $ALL
  table maps-existence bash scripts/seed-table.sh -t maps-existence -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.landmark_existence true" -s "FastSLAM.occluder_radius 0.3" \
    -s "FastSLAM.existence_miss 0.3" -s "FastSLAM.existence_max 20" $ALL
  table maps-carry bash scripts/seed-table.sh -t maps-carry -a "ACSLAM CESLAM" \
    -s "FastSLAM.carry_pose_covariance true" $ALL
  table maps-ids bash scripts/seed-table.sh -t maps-ids -a "ACSLAM CESLAM FastSLAM2" \
    -s "FastSLAM.use_landmark_ids true" $IDS
  table maps-ids-carry bash scripts/seed-table.sh -t maps-ids-carry -a "ACSLAM CESLAM" \
    -s "FastSLAM.use_landmark_ids true" -s "FastSLAM.carry_pose_covariance true" $IDS
  compare maps-clutter ini/maps-clutter-compare.ini
  table maps-soak "$CLI" soak --ini ini/soak.ini --steps 200000 --report-every 20000
fi
if run closure; then
  # Loop closure (issue 18): without it, each prototype, and the shipped CorrectMap, on every
  # dataset; the chance test's part; with IDs; the soak.
  ALL="$SIM $MRCLAM ini/victoria-park.ini"
  IDS="$SIM $MRCLAM"
  for v in None Relocate CorrectMap; do
    table closure-kf-$v bash scripts/seed-table.sh -n 10 -d 4 -t closure-kf-$v -a "FastSLAM2 ACSLAM" \
      -s "FastSLAM.loop_closure $v" ini/ACSLAM-kf-slam-demo.ini
    table closure-kf-ids-$v bash scripts/seed-table.sh -n 10 -d 4 -t closure-kf-ids-$v \
      -a "FastSLAM2 ACSLAM" -s "FastSLAM.use_landmark_ids true" -s "FastSLAM.loop_closure $v" \
      ini/ACSLAM-kf-slam-demo.ini
  done
  table closure-none bash scripts/seed-table.sh -t closure-none -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.loop_closure None" $ALL
  table closure-relocate bash scripts/seed-table.sh -t closure-relocate -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.loop_closure Relocate" $ALL
  table closure-default bash scripts/seed-table.sh -t closure-default -a "FastSLAM2 ACSLAM" $ALL
  table closure-split bash scripts/seed-table.sh -t closure-split -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.closure_relax Split" $ALL
  table closure-nochance bash scripts/seed-table.sh -t closure-nochance -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.closure_max_chance 1e300" ini/long-loop.ini $MRCLAM ini/victoria-park.ini
  table closure-ids-none bash scripts/seed-table.sh -t closure-ids-none -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.use_landmark_ids true" -s "FastSLAM.loop_closure None" $IDS
  table closure-ids bash scripts/seed-table.sh -t closure-ids -a "FastSLAM2 ACSLAM" \
    -s "FastSLAM.use_landmark_ids true" $IDS
  table closure-soak "$CLI" soak --ini ini/soak.ini --steps 200000 --report-every 20000
fi
if run consistency; then
  # Honest uncertainty (issue 23): before (no drift covariance, the best particle), each
  # candidate alone, and the defaults (drift covariance, weighted mean), FastSLAM 2.0 and ACSLAM
  # on every dataset; MRPT's EKF-SLAM beside them (not on Victoria Park: 40 minutes).
  ALL="ini/ACSLAM-kf-slam-demo.ini $SIM $MRCLAM ini/victoria-park.ini"
  NODRIFT="FastSLAM.drift_covariance false"
  PF="FastSLAM2 ACSLAM"
  table consistency-before bash scripts/seed-table.sh -t consistency-before -a "$PF" \
    -s "$NODRIFT" -s "SLAM_App.estimate BestParticle" $ALL
  table consistency-mean bash scripts/seed-table.sh -t consistency-mean -a "$PF" -s "$NODRIFT" $ALL
  table consistency-pow01 bash scripts/seed-table.sh -t consistency-pow01 -a "$PF" -s "$NODRIFT" \
    -s "PF_options.powFactor 0.1" $ALL
  for f in 0.5 0.95; do
    table consistency-flattening-$f bash scripts/seed-table.sh -t consistency-flattening-$f -a "$PF" \
      -s "$NODRIFT" -s "FastSLAM.flattening_ess_floor $f" $ALL
  done
  table consistency-carry bash scripts/seed-table.sh -t consistency-carry -a "ACSLAM CESLAM" \
    -s "FastSLAM.carry_pose_covariance true" $ALL
  table consistency-default bash scripts/seed-table.sh -t consistency-default -a "$PF" $ALL
  table consistency-ekf bash scripts/seed-table.sh -t consistency-ekf -a MRPT_EKF \
    ini/ACSLAM-kf-slam-demo.ini $SIM $MRCLAM
fi
if run cpu; then
  # Accuracy against CPU (issue 13): FastSLAM 2.0 at 5..100 particles, the presets, KLD.
  compare cpu-paper-compare ini/cpu-paper-compare.ini
  compare cpu-victoria-park-compare ini/cpu-victoria-park-compare.ini
  compare cpu-mrclam-compare ini/cpu-mrclam-compare.ini
fi
if run bench; then
  table bench build/bench/acslam_bench --part all --repeat 1
fi
if run calibration; then
  # The fits behind the importers' defaults (docs/datasets.md, Calibration), from the raw files.
  table calibration-victoria-park "$CLI" calibrate victoria-park --dir ../shared/datasets/victoria-park
  table calibration-mrclam "$CLI" calibrate mrclam --dir ../shared/datasets/utias-mrclam/dataset6
fi
