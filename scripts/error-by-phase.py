#!/usr/bin/env python3
"""Mean localization error per method before and after a step, from a compare folder's
steps.csv (mean over seeds, then over steps). Usage: error-by-phase.py DIR [STEP=45]"""
import csv
import statistics as st
import sys
from collections import defaultdict

folder = sys.argv[1]
split = int(sys.argv[2]) if len(sys.argv) > 2 else 45
err = defaultdict(lambda: defaultdict(list))
for r in csv.DictReader(open(f"{folder}/steps.csv")):
    e = float(r["position_error_m"])
    if e == e:  # not NaN
        err[(r["dataset"], r["method"])][int(r["step"])].append(e)
print(f"| dataset | method | mean error, steps 0..{split} [m] | steps {split + 1}.. [m] | after / before |")
print("|---|---|---|---|---|")
for (dataset, method), steps in err.items():
    before = st.mean(st.mean(v) for k, v in steps.items() if k <= split)
    after = st.mean(st.mean(v) for k, v in steps.items() if k > split)
    print(f"| {dataset} | {method} | {before:.3f} | {after:.3f} | {after / before:.2f} |")
