#!/usr/bin/env python3
"""Position RMSE per stretch of a run, from the steps.csv of `acslam-cli run` output folders.
Usage: rmse-by-lap.py FIRST_STEPS RUN_DIR... (FIRST_STEPS: the first step of each stretch after
the first, e.g. 546,1140,1710 for long-loop's four laps). Prints one row per run and the mean."""
import csv
import math
import sys

cuts = [int(s) for s in sys.argv[1].split(",")]
rows = []
for run in sys.argv[2:]:
    err = [float(r["position_error_m"]) for r in csv.DictReader(open(f"{run}/steps.csv"))]
    bounds = [0] + cuts + [len(err)]
    stretches = [[e for e in err[a:b] if e == e] for a, b in zip(bounds, bounds[1:])]
    rows.append([math.sqrt(sum(e * e for e in s) / len(s)) for s in stretches])
    print(run, " ".join(f"{v:.2f}" for v in rows[-1]))
print("mean", " ".join(f"{sum(c) / len(c):.2f}" for c in zip(*rows)))
