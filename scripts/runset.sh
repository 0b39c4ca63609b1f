#!/usr/bin/env bash
# The run set that a refactor must leave byte-identical: `run --dump-defaults`, `simulate` of
# paper-world, and `run` on paper-world, long-loop and Victoria Park with each of the four
# algorithms, at the defaults and under `preset = Paper`, seed 1. Writes each output into DIR with
# the CPU-time and memory fields removed (what differs between two runs of one binary)
# and the checkout's path written REPO (so that two checkouts compare).
# Usage: ACSLAM_CLI=path/to/acslam-cli bash scripts/runset.sh DIR   (after scripts/setup.sh and,
#        for Victoria Park, scripts/import-datasets.sh; missing datasets are named and skipped)
#        then: diff -r DIR_BEFORE DIR_AFTER
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${ACSLAM_CLI:-build/apps/acslam-cli/acslam-cli}
out=${1:?usage: runset.sh DIR}
mkdir -p "$out"
# metrics.json: drop keys naming cpu or memory; steps.csv: drop the cpu_s column.
strip() {
  local d=$1
  [ -f "$d/metrics.json" ] && grep -v -i -E '"[a-z_]*(cpu|memory)[a-z_]*"' "$d/metrics.json" >"$d/metrics.json.t" &&
    mv "$d/metrics.json.t" "$d/metrics.json"
  if [ -f "$d/steps.csv" ]; then
    awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="cpu_s") c=i} {s=""; for(i=1;i<=NF;i++) if(i!=c) s=s (s==""?"":",") $i; print s}' \
      "$d/steps.csv" >"$d/steps.csv.t" && mv "$d/steps.csv.t" "$d/steps.csv"
  fi
  rm -f "$d"/*.png "$d"/*.3Dscene  # pictures: derived from the files kept
  # the checkout's own path, which the config and metrics name
  find "$d" -maxdepth 1 -type f -exec sed -i "s|$PWD/|REPO/|g" {} +
}
"$CLI" run --dump-defaults >"$out/defaults.ini"
"$CLI" simulate --ini ini/paper-world.ini --out "$out/sim/pw" >/dev/null
for ini in ini/paper-world.ini ini/long-loop.ini ini/victoria-park.ini; do
  name=$(basename "$ini" .ini)
  if [ "$name" = victoria-park ] && [ ! -f out/datasets/victoria-park.rawlog ]; then
    echo "runset: skipped victoria-park (run scripts/import-datasets.sh)" >&2
    continue
  fi
  for a in FastSLAM1 FastSLAM2 CESLAM ACSLAM; do
    for preset in None Paper; do
      d="$out/$name/$a-$preset"
      "$CLI" run --ini "$ini" --set "FastSLAM.algorithm $a" --set "FastSLAM.preset $preset" \
        --out "$d" >/dev/null
      strip "$d"
    done
  done
done
echo "runset: wrote $out"
