#!/usr/bin/env python3
"""MRCLAM dataset 6: the landmark measurements whose bearing is off by more than 1 rad at the
Vicon pose (interpolated, gaps under 0.5 s), and the landmark nearest the point each one
measures. Reads the dataset's own files, nothing of acslam's.
Usage: python3 scripts/mrclam-bearing-outliers.py ROBOT [DIR]
       (DIR: ../shared/datasets/utias-mrclam/dataset6)"""
import bisect
import math
import sys

robot = int(sys.argv[1])
d = (sys.argv[2] if len(sys.argv) > 2 else "../shared/datasets/utias-mrclam/dataset6") + "/"


def rows(name):
    for line in open(d + name):
        if line.strip() and not line.startswith("#"):
            yield [float(x) for x in line.split()]


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


subject = {int(b): int(s) for s, b in rows("Barcodes.dat")}
landmark = {int(r[0]): (r[1], r[2]) for r in rows("Landmark_Groundtruth.dat")}
truth = list(rows(f"Robot{robot}_Groundtruth.dat"))
times = [g[0] for g in truth]
count, far = 0, []
for t, barcode, rng, bearing in rows(f"Robot{robot}_Measurement.dat"):
    s = subject.get(int(barcode))
    i = bisect.bisect_left(times, t)
    if s not in landmark or i == 0 or i >= len(truth) or truth[i][0] - truth[i - 1][0] > 0.5:
        continue
    g0, g1 = truth[i - 1], truth[i]
    a = (t - g0[0]) / (g1[0] - g0[0])
    x, y = g0[1] + a * (g1[1] - g0[1]), g0[2] + a * (g1[2] - g0[2])
    th = g0[3] + a * wrap(g1[3] - g0[3])
    lx, ly = landmark[s]
    count += 1
    err = wrap(bearing - wrap(math.atan2(ly - y, lx - x) - th))
    if abs(err) > 1.0:
        px, py = x + rng * math.cos(th + bearing), y + rng * math.sin(th + bearing)
        near = min(landmark, key=lambda k: math.hypot(landmark[k][0] - px, landmark[k][1] - py))
        gap = math.hypot(landmark[near][0] - px, landmark[near][1] - py)
        far.append((t, s, rng, math.hypot(lx - x, ly - y), err, near, gap))
print(f"robot {robot}: {count} landmark measurements, {len(far)} with a bearing error > 1 rad")
for t, s, rng, true_rng, err, near, gap in far:
    print(f"  t {t:.3f}: barcode of landmark {s}, range {rng:.2f} m (its true range {true_rng:.2f}),"
          f" bearing error {err:+.3f} rad; the measured point is {gap:.2f} m from landmark {near}")
