// SPDX-License-Identifier: BSD-3-Clause
/** @file Calibration_victoria_park.cpp
 * @brief calibrateVictoriaPark() and its tables: car geometry, tree repeatability and
 * odometry against GPS, from the raw Victoria Park files.
 */
#include <acslam/data/Calibration.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "data/detail/calibration_internal.h"
#include "data/detail/odometry.h"
#include "data/detail/raw_files.h"
#include "data/detail/victoria_park_files.h"

namespace acslam
{
using detail::inDir;
using namespace detail::calibration;  // what the calibrations share: calibration_internal.h

namespace
{
using detail::CarSample;
using detail::ScanRows;

/** Rear-axle-centre poses at increasing `times` [s], the first one at (0, 0, 0), integrated as
 * importVictoriaPark() does. */
std::vector<TPose2D> axlePosesAt(const std::vector<CarSample>& odo,
                                 const std::vector<double>& times, double H, double L)
{
    std::vector<double> odoTimes;
    for (const auto& s : odo) odoTimes.push_back(s.time);
    detail::PiecewiseOdometry integrator(odoTimes);
    const auto piece = [&](size_t k, double dt)
    { return detail::carAxleArc(odo[k].speed, odo[k].steering, H, L, dt); };
    std::vector<TPose2D> poses;
    for (size_t k = 0; k < times.size(); k++)
        poses.push_back(
            k == 0 ? TPose2D{0, 0, 0}
                   : compose(poses.back(), integrator.increment(times[k - 1], times[k], piece)));
    return poses;
}

/** Laser poses: each axle pose (+) (a, b, 0). */
std::vector<TPose2D> laserPoses(const std::vector<TPose2D>& axle, double a, double b)
{
    std::vector<TPose2D> out;
    for (const auto& p : axle) out.push_back(compose(p, {a, b, 0}));
    return out;
}

/** World position of a (range, bearing) detection seen from `laser`. */
Vector2 toWorld(const TPose2D& laser, const std::pair<double, double>& rangeBearing)
{
    const auto& [range, bearing] = rangeBearing;
    const double th = laser.phi + bearing;
    return {laser.x + range * std::cos(th), laser.y + range * std::sin(th)};
}

/** Index of the point of `points` [first, last) nearest to p, and the squared distance. */
std::pair<size_t, double> nearest(const std::vector<Vector2>& points, size_t first, size_t last,
                                  const Vector2& p)
{
    size_t best = last;
    double d2 = std::numeric_limits<double>::infinity();
    for (size_t k = first; k < last; k++)
    {
        const double e = (points[k] - p).squaredNorm();
        if (e < d2)
        {
            d2 = e;
            best = k;
        }
    }
    return {best, d2};
}

/** The detections within range of each listed scan, and its axle pose. */
struct GeometryData
{
    std::vector<TPose2D> axle;                                       //!< per listed scan
    std::vector<std::vector<std::pair<double, double>>> detections;  //!< per scan, in range
    std::vector<std::pair<size_t, size_t>> pairs;                    //!< turning pairs (i, j)
};

GeometryScore scoreGeometry(const GeometryData& g, double a, double b,
                            const VictoriaParkCalibrationOptions& o)
{
    std::vector<Vector2> points;
    std::vector<size_t> offset{0};
    for (size_t s = 0; s < g.axle.size(); s++)
    {
        const TPose2D laser = compose(g.axle[s], {a, b, 0});
        for (const auto& rb : g.detections[s]) points.push_back(toWorld(laser, rb));
        offset.push_back(points.size());
    }
    std::vector<double> kept;
    const double r2 = squared(o.match_radius_m);
    for (const auto& [i, j] : g.pairs)
        for (size_t k = offset[j]; k < offset[j + 1]; k++)
        {
            const double d2 = nearest(points, offset[i], offset[i + 1], points[k]).second;
            if (d2 < r2) kept.push_back(std::sqrt(d2));
        }
    GeometryScore s;
    s.a = a;
    s.b = b;
    s.matches = kept.size();
    if (kept.empty()) return s;
    s.share_close = static_cast<double>(std::count_if(
                        kept.begin(), kept.end(), [&](double d) { return d < o.close_match_m; })) /
                    static_cast<double>(kept.size());
    s.median_m = medianOf(kept);
    return s;
}

/** Values lo, lo + step, ... up to hi (inclusive, with a tolerance of step / 1000). */
std::vector<double> gridValues(double lo, double hi, double step)
{
    std::vector<double> v;
    for (long k = 0; lo + static_cast<double>(k) * step <= hi + step * 1e-3; k++)
        v.push_back(lo + static_cast<double>(k) * step);
    return v;
}

/** Scores of every (a, b) of the grid; the best (lowest median) in `best`. */
std::vector<GeometryScore> scoreGrid(const GeometryData& g, const std::vector<double>& as,
                                     const std::vector<double>& bs,
                                     const VictoriaParkCalibrationOptions& o, GeometryScore& best)
{
    std::vector<GeometryScore> out;
    for (const double a : as)
        for (const double b : bs)
        {
            out.push_back(scoreGeometry(g, a, b, o));
            if (std::isnan(best.median_m) || out.back().median_m < best.median_m) best = out.back();
        }
    return out;
}

/** Odometry against GPS over gap-free windows of `window` seconds. */
GpsWindowStats compareWithGps(const std::vector<StampedPose>& gps,
                              const std::vector<TPose2D>& laserAtGps,
                              const std::vector<double>& stepTimes,
                              const std::vector<TPose2D>& laserAtSteps, double window, double tMin,
                              double tMax, const VictoriaParkCalibrationOptions& o)
{
    // Per-step sigmas of the motion model (step k: from step k - 1 to k).
    const auto& g = o.motion.gaussianModel;
    std::vector<double> sxy(stepTimes.size(), 0), sphi(stepTimes.size(), 0);
    for (size_t k = 1; k < stepTimes.size(); k++)
    {
        const TPose2D inc = between(laserAtSteps[k - 1], laserAtSteps[k]);
        const double d = std::hypot(inc.x, inc.y), dphi = std::abs(inc.phi);
        sxy[k] = g.minStdXY + g.a1 * d + g.a2 * dphi;
        sphi[k] = g.minStdPHI + g.a3 * d + g.a4 * dphi;
    }
    const auto stepNearest = [&](double t)
    {
        const auto it = std::lower_bound(stepTimes.begin(), stepTimes.end(), t);
        size_t k = static_cast<size_t>(it - stepTimes.begin());
        if (k == stepTimes.size() || (k > 0 && t - stepTimes[k - 1] < stepTimes[k] - t)) k--;
        return k;
    };
    const auto position = [](const TPose2D& p) { return Vector2(p.x, p.y); };

    std::vector<double> ratios, pathRatios, modelRatio, headings, modelHeading, modelDrift;
    size_t i = 0;
    while (i < gps.size() && gps[i].time < tMin) i++;
    while (i < gps.size())
    {
        size_t j = i;
        bool gap = false;
        while (j + 1 < gps.size() && gps[j].time < gps[i].time + window)
        {
            if (gps[j + 1].time - gps[j].time > o.max_gps_gap_s)
            {
                gap = true;
                break;
            }
            j++;
        }
        if (gap)
        {
            i = j + 1;
            continue;
        }
        if (gps[j].time < gps[i].time + window || gps[j].time > tMax) break;
        const size_t first = i;
        i = j;  // the next window starts where this one ends
        const double t0 = gps[first].time, t1 = gps[j].time, tm = (t0 + t1) / 2;
        size_t m = first + 1;
        for (size_t k = first + 1; k < j; k++)
            if (std::abs(gps[k].time - tm) < std::abs(gps[m].time - tm)) m = k;
        if (j - first < 2) continue;

        const Vector2 oA = position(laserAtGps[m]) - position(laserAtGps[first]);
        const Vector2 oB = position(laserAtGps[j]) - position(laserAtGps[m]);
        if (!(oA.norm() >= o.min_window_speed_mps * (gps[m].time - t0)) ||
            !(oB.norm() >= o.min_window_speed_mps * (t1 - gps[m].time)))
            continue;
        double gpsPath = 0, odoPath = 0;
        for (size_t k = first; k < j; k++)
        {
            gpsPath += (position(gps[k + 1].pose) - position(gps[k].pose)).norm();
            odoPath += (position(laserAtGps[k + 1]) - position(laserAtGps[k])).norm();
        }
        const double odoDistance = (oA + oB).norm();
        const Vector2 gA = position(gps[m].pose) - position(gps[first].pose);
        const Vector2 gB = position(gps[j].pose) - position(gps[m].pose);
        ratios.push_back((gA + gB).norm() / odoDistance);
        pathRatios.push_back(gpsPath / odoPath);
        const size_t e0 = stepNearest(t0), em = stepNearest(gps[m].time), e1 = stepNearest(t1);
        double varXY = 0, varPhi = 0;
        for (size_t k = e0 + 1; k <= e1; k++)
        {
            varXY += squared(sxy[k]);
            varPhi += squared(sphi[k]);
        }
        modelRatio.push_back(std::sqrt(varXY) / odoDistance);
        const auto dir = [](const Vector2& v) { return std::atan2(v.y(), v.x()); };
        headings.push_back(wrapAngle(wrapAngle(dir(gB) - dir(gA)) - wrapAngle(dir(oB) - dir(oA))));
        // First-order effect of each step's noise (x, y in the frame before the step, phi
        // rotating everything after it) on the chord heading change, between the steps
        // nearest to the window's GPS times.
        const Vector2 pA = position(laserAtSteps[em]) - position(laserAtSteps[e0]);
        const Vector2 pB = position(laserAtSteps[e1]) - position(laserAtSteps[em]);
        double var = 0;
        for (size_t k = e0 + 1; k <= e1; k++)
        {
            const Vector2 pk = position(laserAtSteps[k]);
            if (k <= em)
                var += squared(sphi[k]) *
                           squared(1 - pA.dot(position(laserAtSteps[em]) - pk) / pA.squaredNorm()) +
                       squared(sxy[k]) / pA.squaredNorm();
            else
                var += squared(sphi[k]) *
                           squared(pB.dot(position(laserAtSteps[e1]) - pk) / pB.squaredNorm()) +
                       squared(sxy[k]) / pB.squaredNorm();
        }
        modelHeading.push_back(std::sqrt(var));
        modelDrift.push_back(std::sqrt(varPhi));
    }
    GpsWindowStats s;
    s.window_s = window;
    s.windows = ratios.size();
    const SampleStats r = describe(ratios), p = describe(pathRatios);
    s.ratio_median = r.median;
    s.ratio_robust_sigma = r.robust_sigma;
    s.path_ratio_median = p.median;
    s.path_ratio_robust_sigma = p.robust_sigma;
    s.model_ratio_sigma = medianOf(modelRatio);
    s.heading_robust_sigma_rad = describe(headings).robust_sigma;
    s.model_heading_sigma_rad = medianOf(modelHeading);
    s.model_heading_drift_rad = medianOf(modelDrift);
    return s;
}
}  // namespace

VictoriaParkCalibration calibrateVictoriaPark(const VictoriaParkCalibrationOptions& o)
{
    requireFolder(o.dir, "Victoria Park calibration");
    requireOption(std::isfinite(o.H) && std::isfinite(o.L) && o.L > 0 && std::isfinite(o.a) &&
                      std::isfinite(o.b),
                  "Victoria Park calibration: car geometry a, b, H must be finite and L > 0");
    requireOption(o.max_range_m > 0 && o.match_radius_m > 0 && o.repeat_match_m > 0 &&
                      o.close_match_m > 0 && o.max_scan_gap >= 1 && o.min_heading_change_rad >= 0,
                  "Victoria Park calibration: ranges, radii and max_scan_gap must be > 0");
    requireOption(o.grid_step_m > 0 && o.a_max_m >= o.a_min_m && o.b_max_m >= o.b_min_m &&
                      (o.a_max_m - o.a_min_m) / o.grid_step_m <= 1000 &&
                      (o.b_max_m - o.b_min_m) / o.grid_step_m <= 1000,
                  "Victoria Park calibration: grid must have min <= max and 0 < step (at most "
                  "1000 steps)");
    requireOption(o.refine_half_width_m >= 0 &&
                      (o.refine_half_width_m == 0 ||
                       (o.refine_step_m > 0 && o.refine_half_width_m / o.refine_step_m <= 1000)),
                  "Victoria Park calibration: refinement must have 0 < step, half width >= 0");
    requireOption(o.max_gps_gap_s > 0 && o.min_window_speed_mps >= 0,
                  "Victoria Park calibration: max_gps_gap_s must be > 0, min_window_speed_mps "
                  ">= 0");
    for (const double w : o.windows_s)
        requireOption(std::isfinite(w) && w > 0, "Victoria Park calibration: windows must be > 0");

    VictoriaParkCalibration out;
    out.options = o;
    const std::vector<CarSample> odo =
        detail::readCarOdometry(inDir(o.dir, "odometry.csv"), o.H, o.L);
    const std::vector<ScanRows> scans = detail::readTreeScans(inDir(o.dir, "tree_detections.csv"));
    const std::vector<StampedPose> gps = detail::readGps(inDir(o.dir, "gps.csv"));
    out.scans = scans.size();

    // One step per scan index (as the importer makes them), missing scans interpolated.
    std::vector<double> stepTimes;
    std::vector<size_t> stepOfScan;
    for (size_t s = 0; s < scans.size(); s++)
    {
        if (s > 0)
            for (long long index = scans[s - 1].index + 1; index < scans[s].index; index++)
                stepTimes.push_back(scans[s - 1].time +
                                    (scans[s].time - scans[s - 1].time) *
                                        static_cast<double>(index - scans[s - 1].index) /
                                        static_cast<double>(scans[s].index - scans[s - 1].index));
        stepOfScan.push_back(stepTimes.size());
        stepTimes.push_back(scans[s].time);
    }
    const std::vector<TPose2D> axleAtSteps = axlePosesAt(odo, stepTimes, o.H, o.L);

    // 1. Car geometry.
    GeometryData g;
    for (size_t s = 0; s < scans.size(); s++)
    {
        g.axle.push_back(axleAtSteps[stepOfScan[s]]);
        g.detections.emplace_back();
        for (const auto& rb : scans[s].rangeBearing)
            if (rb.first < o.max_range_m) g.detections.back().push_back(rb);
        out.detections += g.detections.back().size();
    }
    for (size_t i = 0; i < scans.size(); i++)
        for (size_t j = i + 1; j < scans.size() && j <= i + o.max_scan_gap; j++)
            if (std::abs(wrapAngle(g.axle[j].phi - g.axle[i].phi)) >= o.min_heading_change_rad)
                g.pairs.emplace_back(i, j);
    out.turningPairs = g.pairs.size();
    out.gridA = gridValues(o.a_min_m, o.a_max_m, o.grid_step_m);
    out.gridB = gridValues(o.b_min_m, o.b_max_m, o.grid_step_m);
    out.grid = scoreGrid(g, out.gridA, out.gridB, o, out.best);
    for (const auto& r : o.reference_geometries)
        out.references.push_back(scoreGeometry(g, r.a, r.b, o));
    out.refinedBest = out.best;
    if (o.refine_half_width_m > 0)
    {
        out.refinedA = gridValues(out.best.a - o.refine_half_width_m,
                                  out.best.a + o.refine_half_width_m, o.refine_step_m);
        out.refinedB = gridValues(out.best.b - o.refine_half_width_m,
                                  out.best.b + o.refine_half_width_m, o.refine_step_m);
        out.refined = scoreGrid(g, out.refinedA, out.refinedB, o, out.refinedBest);
    }

    // 2. Repeatability of consecutive listed scans, every detection, the importer's geometry.
    const std::vector<TPose2D> laserAtSteps = laserPoses(axleAtSteps, o.a, o.b);
    std::vector<double> dRange, dBearing;
    for (size_t j = 1; j < scans.size(); j++)
    {
        const TPose2D& li = laserAtSteps[stepOfScan[j - 1]];
        const TPose2D& lj = laserAtSteps[stepOfScan[j]];
        std::vector<Vector2> treesI;
        for (const auto& rb : scans[j - 1].rangeBearing) treesI.push_back(toWorld(li, rb));
        for (const auto& rb : scans[j].rangeBearing)
        {
            const auto [k, d2] = nearest(treesI, 0, treesI.size(), toWorld(lj, rb));
            if (!(d2 < squared(o.repeat_match_m))) continue;
            const TPose2D seen = between(lj, {treesI[k].x(), treesI[k].y(), 0});
            dRange.push_back(rb.first - std::hypot(seen.x, seen.y));
            dBearing.push_back(wrapAngle(rb.second - std::atan2(seen.y, seen.x)));
        }
    }
    out.rangeDifference = describe(dRange);
    out.bearingDifference = describe(dBearing);
    out.range_sigma_m = out.rangeDifference.robust_sigma / std::sqrt(2.0);
    out.bearing_sigma_rad = out.bearingDifference.robust_sigma / std::sqrt(2.0);

    // 3. Odometry (the laser point) against GPS; the same integration from the first scan.
    std::vector<double> gpsTimes{stepTimes.front()};
    for (const auto& p : gps)
        if (p.time > stepTimes.front()) gpsTimes.push_back(p.time);
    std::vector<TPose2D> laserAtGps = laserPoses(axlePosesAt(odo, gpsTimes, o.H, o.L), o.a, o.b);
    // Fixes before the first scan get its pose: they lie outside every window anyway.
    laserAtGps.erase(laserAtGps.begin());
    const size_t before = gps.size() - laserAtGps.size();
    laserAtGps.insert(laserAtGps.begin(), before, laserAtSteps.front());
    const double tMin = std::max(odo.front().time, stepTimes.front());
    const double tMax = std::min(odo.back().time, stepTimes.back());
    for (const double w : o.windows_s)
        out.gps.push_back(
            compareWithGps(gps, laserAtGps, stepTimes, laserAtSteps, w, tMin, tMax, o));
    return out;
}

namespace
{
/** Medians of a grid of geometries as a table, rows a, columns b. */
std::string geometryTable(const std::string& heading, const std::vector<double>& as,
                          const std::vector<double>& bs, const std::vector<GeometryScore>& s)
{
    std::vector<std::string> columns{"a \\ b [m]"};
    for (const double b : bs) columns.push_back(fixed(b, 2));
    Table t(heading, columns);
    for (size_t i = 0; i < as.size(); i++)
    {
        std::vector<std::string> cells{fixed(as[i], 2)};
        for (size_t j = 0; j < bs.size(); j++)
            cells.push_back(fixed(s[i * bs.size() + j].median_m, 3));
        t.row(cells);
    }
    return t.str();
}
}  // namespace

std::string toMarkdown(const VictoriaParkCalibration& r)
{
    const auto& o = r.options;
    std::string s = "## Victoria Park calibration: " + o.dir + "\n\n";
    s += geometryTable(
        "Car geometry: median distance [m] from each tree of scan j to the nearest of scan i "
        "(j - i <= " +
            std::to_string(o.max_scan_gap) +
            " listed scans, axle heading change >= " + fixed(o.min_heading_change_rad, 2) +
            " rad, kept < " + fixed(o.match_radius_m, 1) + " m; " + std::to_string(r.turningPairs) +
            " pairs of " + std::to_string(r.scans) + " scans, " + std::to_string(r.detections) +
            " detections < " + fixed(o.max_range_m, 0) + " m)",
        r.gridA, r.gridB, r.grid);
    Table best(
        "Car geometry: the best of the grid and of its refinement, and reference "
        "geometries",
        {"geometry", "a [m]", "b [m]", "median [m]", "matches",
         "< " + fixed(o.close_match_m, 1) + " m"});
    const auto add = [&](const std::string& name, const GeometryScore& g)
    {
        best.row({name, fixed(g.a, 2), fixed(g.b, 2), fixed(g.median_m, 4),
                  std::to_string(g.matches), percent(g.share_close)});
    };
    add("grid best (step " + fixed(o.grid_step_m, 2) + " m)", r.best);
    if (!r.refined.empty())
        add("refined best (step " + fixed(o.refine_step_m, 2) + " m)", r.refinedBest);
    for (size_t k = 0; k < r.references.size(); k++)
        add(o.reference_geometries[k].name, r.references[k]);
    s += best.str();
    if (!r.refined.empty())
        s += geometryTable("Car geometry: refinement around the grid best, median [m]", r.refinedA,
                           r.refinedB, r.refined);

    Table rep("Tree repeatability between consecutive listed scans (a = " + fixed(o.a, 2) +
                  " m, b = " + fixed(o.b, 2) + " m; nearest tree < " + fixed(o.repeat_match_m, 1) +
                  " m; difference scan j minus scan i seen from j)",
              {"quantity", "matches", "median difference", "robust sigma of difference",
               "robust sigma / sqrt 2"});
    rep.row({"range [m]", std::to_string(r.rangeDifference.count),
             fixed(r.rangeDifference.median, 4), fixed(r.rangeDifference.robust_sigma, 4),
             fixed(r.range_sigma_m, 4)});
    rep.row({"bearing [deg]", std::to_string(r.bearingDifference.count),
             fixed(mrpt::RAD2DEG(r.bearingDifference.median), 3),
             fixed(mrpt::RAD2DEG(r.bearingDifference.robust_sigma), 3),
             fixed(mrpt::RAD2DEG(r.bearing_sigma_rad), 3)});
    s += rep.str();

    const auto& g = o.motion.gaussianModel;
    Table gps("Odometry (laser point, a = " + fixed(o.a, 2) + " m, b = " + fixed(o.b, 2) +
                  " m) against GPS: windows without GPS gaps > " + fixed(o.max_gps_gap_s, 1) +
                  " s whose odometry chords moved >= " + fixed(o.min_window_speed_mps, 1) +
                  " m/s in each half; model: a1 " + fixed(g.a1, 3) + ", a2 " + fixed(g.a2, 4) +
                  ", a3 " + fixed(g.a3, 4) + ", a4 " + fixed(g.a4, 3) + ", minStdXY " +
                  fixed(g.minStdXY, 3) + ", minStdPHI " + fixed(g.minStdPHI, 4),
              {"window [s]", "windows", "distance ratio GPS / odometry, median", "robust sigma",
               "model sigma", "path-length ratio, median", "robust sigma",
               "chord heading change GPS - odometry, robust sigma [rad]", "model sigma [rad]",
               "model heading drift [rad]"});
    for (const auto& w : r.gps)
        gps.row({fixed(w.window_s, 0), std::to_string(w.windows), fixed(w.ratio_median, 4),
                 percent(w.ratio_robust_sigma), percent(w.model_ratio_sigma),
                 fixed(w.path_ratio_median, 4), percent(w.path_ratio_robust_sigma),
                 fixed(w.heading_robust_sigma_rad, 3), fixed(w.model_heading_sigma_rad, 3),
                 fixed(w.model_heading_drift_rad, 3)});
    s += gps.str();
    return s;
}

}  // namespace acslam
