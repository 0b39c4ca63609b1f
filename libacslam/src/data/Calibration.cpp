// SPDX-License-Identifier: BSD-3-Clause
/** @file Calibration.cpp
 * @brief Fits of the import defaults from the raw Victoria Park and MRCLAM files.
 */
#include <acslam/data/Calibration.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/detail/odometry.h"
#include "data/detail/raw_files.h"
#include "data/detail/text_rows.h"
#include "data/detail/victoria_park_files.h"

namespace acslam
{
using detail::at;
using detail::inDir;
using detail::integerIn;
using detail::number;
using detail::requireColumns;
using detail::requireCsvHeader;
using detail::requireIncreasing;

namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMadToSigma = 1.4826;  //!< robust sigma = 1.4826 x MAD (Gaussian)

/** Median of `v` (mean of the middle two for an even count); reorders v. */
double medianOf(std::vector<double>& v)
{
    if (v.empty()) return kNaN;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    double m = *mid;
    if (v.size() % 2 == 0) m = (m + *std::max_element(v.begin(), mid)) / 2;
    return m;
}

void requireOption(bool ok, const std::string& what)
{
    if (!ok) throw std::invalid_argument(what);
}

void requireFolder(const std::string& dir, const char* what)
{
    requireOption(!dir.empty(), std::string(what) + ": no folder given");
    if (!mrpt::system::directoryExists(dir)) throw std::runtime_error(dir + ": no such folder");
}

double squared(double x)
{
    return x * x;
}
}  // namespace

SampleStats describe(std::vector<double> v, double trim)
{
    SampleStats s;
    s.count = v.size();
    if (v.empty()) return s;
    const auto n = static_cast<double>(v.size());
    double sum = 0;
    for (const double x : v) sum += x;
    s.mean = sum / n;
    double ss = 0;
    for (const double x : v) ss += squared(x - s.mean);
    s.stddev = std::sqrt(ss / n);
    std::vector<double> w = v;
    s.median = medianOf(w);
    for (double& x : w) x = std::abs(x - s.median);
    s.robust_sigma = kMadToSigma * medianOf(w);
    double tSum = 0, tSs = 0;
    size_t tN = 0;
    for (const double x : v)
        if (std::abs(x - s.median) <= trim * s.robust_sigma)
        {
            tSum += x;
            tN++;
        }
    const double tMean = tSum / static_cast<double>(tN);
    for (const double x : v)
        if (std::abs(x - s.median) <= trim * s.robust_sigma) tSs += squared(x - tMean);
    s.trimmed_std = std::sqrt(tSs / static_cast<double>(tN));
    return s;
}

// ------------------------------------------------------------------ Victoria Park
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

// ------------------------------------------------------------------ UTIAS MRCLAM
namespace
{
constexpr int kRobots = 5;  //!< subjects 1..5 are robots, the rest landmarks

struct Velocity
{
    double time, v, w;
};

struct MeasurementRow
{
    double time;
    long long barcode;
    double range, bearing;
    size_t line;
};

std::map<long long, int> readBarcodes(const std::string& dir)
{
    const std::string path = inDir(dir, "Barcodes.dat");
    std::map<long long, int> subjectOf;
    detail::forEachRow(
        path,
        [&](const std::vector<double>& v, size_t line)
        {
            requireColumns(v, 2, "subject barcode", path, line);
            const long long subject = integerIn(v[0], 1, 1000000, "subject", path, line);
            const long long barcode = integerIn(v[1], 0, 1000000, "barcode", path, line);
            if (!subjectOf.emplace(barcode, static_cast<int>(subject)).second)
                throw std::runtime_error(at(path, line) + "barcode " + std::to_string(barcode) +
                                         " listed twice");
        });
    if (subjectOf.empty()) throw std::runtime_error(path + ": no rows");
    return subjectOf;
}

std::map<int, Vector2> readLandmarks(const std::string& dir)
{
    const std::string path = inDir(dir, "Landmark_Groundtruth.dat");
    std::map<int, Vector2> out;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 5, "subject x y x_std y_std", path, line);
                           const auto subject = static_cast<int>(integerIn(
                               v[0], kRobots + 1, 1000000, "landmark subject", path, line));
                           if (!out.emplace(subject, Vector2(v[1], v[2])).second)
                               throw std::runtime_error(at(path, line) + "subject " +
                                                        std::to_string(subject) + " listed twice");
                       });
    if (out.empty()) throw std::runtime_error(path + ": no rows");
    return out;
}

/** Odometry of one robot, times as published. */
std::vector<Velocity> readVelocities(const std::string& path)
{
    std::vector<Velocity> odo;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 3, "time v w", path, line);
                           if (!odo.empty())
                               requireIncreasing(odo.back().time, v[0], false, path, line);
                           odo.push_back({v[0], v[1], v[2]});
                       });
    if (odo.empty()) throw std::runtime_error(path + ": no rows");
    return odo;
}

/** Vicon poses of one robot, yaw unwrapped (continuous). */
std::vector<StampedPose> readVicon(const std::string& path)
{
    std::vector<StampedPose> gt;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 4, "time x y theta", path, line);
                           double yaw = v[3];
                           if (!gt.empty())
                           {
                               requireIncreasing(gt.back().time, v[0], true, path, line);
                               yaw = gt.back().pose.phi + wrapAngle(v[3] - gt.back().pose.phi);
                           }
                           gt.push_back({v[0], {v[1], v[2], yaw}});
                       });
    if (gt.empty()) throw std::runtime_error(path + ": no rows");
    return gt;
}

std::vector<MeasurementRow> readMeasurements(const std::string& path)
{
    std::vector<MeasurementRow> rows;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 4, "time barcode range bearing", path, line);
                           if (!rows.empty())
                               requireIncreasing(rows.back().time, v[0], false, path, line);
                           const long long barcode =
                               integerIn(v[1], 0, 1000000, "barcode", path, line);
                           if (!(v[2] > 0))
                               throw std::runtime_error(at(path, line) + "range " + number(v[2]) +
                                                        " m is not positive");
                           rows.push_back({v[0], barcode, v[2], v[3], line});
                       });
    return rows;
}

/** Vicon pose at t, linear in x, y and the unwrapped yaw; t within the samples. */
TPose2D viconAt(const std::vector<StampedPose>& gt, double t)
{
    const auto it = std::upper_bound(gt.begin(), gt.end(), t,
                                     [](double x, const StampedPose& p) { return x < p.time; });
    if (it == gt.begin()) return gt.front().pose;
    if (it == gt.end()) return gt.back().pose;
    const StampedPose& b = *it;
    const StampedPose& a = *(it - 1);
    const double f = (t - a.time) / (b.time - a.time);
    return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
            a.pose.phi + f * (b.pose.phi - a.pose.phi)};
}

/** One robot's files. */
struct RobotData
{
    std::vector<Velocity> odo;
    std::vector<StampedPose> vicon;
    std::vector<MeasurementRow> measurements;
};

/** Odometry increments between consecutive `times` (odometry times + delay), unicycle arcs. */
std::vector<TPose2D> odometryIncrements(const std::vector<Velocity>& odo, double delay,
                                        const std::vector<double>& times)
{
    std::vector<double> odoTimes;
    for (const auto& s : odo) odoTimes.push_back(s.time + delay);
    detail::PiecewiseOdometry integrator(odoTimes);
    const auto piece = [&](size_t k, double dt)
    { return detail::unicycleArc(odo[k].v, odo[k].w, dt); };
    std::vector<TPose2D> out;
    for (size_t k = 1; k < times.size(); k++)
        out.push_back(integrator.increment(times[k - 1], times[k], piece));
    return out;
}

/** Step times as importMrclam() makes them: distinct measurement times inside the span of both
 * odometry (times + delay) and Vicon. */
std::vector<double> stepTimesOf(const RobotData& r, double delay)
{
    const double start = std::max(r.odo.front().time + delay, r.vicon.front().time);
    const double end = std::min(r.odo.back().time + delay, r.vicon.back().time);
    std::vector<double> times;
    for (const auto& m : r.measurements)
        if (m.time >= start && m.time <= end && (times.empty() || m.time != times.back()))
            times.push_back(m.time);
    return times;
}

/** One step's odometry increment size and the residual Vicon minus odometry. */
struct StepResidual
{
    double dt, d, dphi;  //!< [s], [m], [rad] (absolute)
    double ex, ey, ephi;
};

double huber(double z, double k)
{
    const double a = std::abs(z);
    return a <= k ? a * a / 2 : k * a - k * k / 2;
}

/** Robust negative log-likelihood of the x, y (p = minStdXY, a1, a2) or phi (p = minStdPHI,
 * a3, a4) residuals. */
double motionCost(const std::vector<StepResidual>& steps, const double* p, bool xy, double k)
{
    double c = 0;
    for (const auto& s : steps)
    {
        const double sigma = p[0] + p[1] * s.d + p[2] * s.dphi;
        if (xy)
            c += 2 * std::log(sigma) + huber(s.ex / sigma, k) + huber(s.ey / sigma, k);
        else
            c += std::log(sigma) + huber(s.ephi / sigma, k);
    }
    return c;
}

/** Coordinate descent on a log grid (factors f^-8..f^8, f from 2 down to 1.005). */
void fitThree(const std::vector<StepResidual>& steps, double* p, bool xy, double k)
{
    constexpr double kMin = 1e-6, kMax = 10;
    double best = motionCost(steps, p, xy, k);
    for (double f = 2; f > 1.005; f = std::sqrt(f))
        for (int pass = 0; pass < 100; pass++)
        {
            bool changed = false;
            for (int i = 0; i < 3; i++)
            {
                const double start = p[i];
                double bestValue = start;
                for (int e = -8; e <= 8; e++)
                {
                    if (e == 0) continue;
                    p[i] = std::clamp(start * std::pow(f, e), kMin, kMax);
                    const double c = motionCost(steps, p, xy, k);
                    if (c < best - 1e-9 * std::abs(best))
                    {
                        best = c;
                        bestValue = p[i];
                    }
                }
                p[i] = bestValue;
                changed = changed || bestValue != start;
            }
            if (!changed) break;
        }
}

/** Shares of the normalized residuals within 2 and 3 sigma under `model`. */
void fillShares(const std::vector<StepResidual>& steps, MotionModelFit& fit)
{
    const auto& g = fit.model;
    size_t in2xy = 0, in3xy = 0, in2phi = 0, in3phi = 0;
    for (const auto& s : steps)
    {
        const double sxy = g.minStdXY + g.a1 * s.d + g.a2 * s.dphi;
        const double sphi = g.minStdPHI + g.a3 * s.d + g.a4 * s.dphi;
        for (const double e : {s.ex, s.ey})
        {
            in2xy += std::abs(e) <= 2 * sxy;
            in3xy += std::abs(e) <= 3 * sxy;
        }
        in2phi += std::abs(s.ephi) <= 2 * sphi;
        in3phi += std::abs(s.ephi) <= 3 * sphi;
    }
    const auto n = static_cast<double>(steps.size());
    fit.steps = steps.size();
    fit.within2 = static_cast<double>(in2xy + in2phi) / (3 * n);
    fit.within3 = static_cast<double>(in3xy + in3phi) / (3 * n);
    fit.within2xy = static_cast<double>(in2xy) / (2 * n);
    fit.within2phi = static_cast<double>(in2phi) / n;
    fit.max_step_s = 0;
    for (const auto& s : steps) fit.max_step_s = std::max(fit.max_step_s, s.dt);
}

MotionModelFit fitMotionModel(const std::vector<StepResidual>& steps, double k)
{
    MotionModelFit fit;
    if (steps.empty()) return fit;
    fit.model = mrclamMotionModel().gaussianModel;  // the start
    double xy[3] = {fit.model.minStdXY, fit.model.a1, fit.model.a2};
    double phi[3] = {fit.model.minStdPHI, fit.model.a3, fit.model.a4};
    fitThree(steps, xy, true, k);
    fitThree(steps, phi, false, k);
    fit.model.minStdXY = xy[0];
    fit.model.a1 = xy[1];
    fit.model.a2 = xy[2];
    fit.model.minStdPHI = phi[0];
    fit.model.a3 = phi[1];
    fit.model.a4 = phi[2];
    fillShares(steps, fit);
    return fit;
}

RangeBin rangeBin(double lo, double hi, const std::vector<double>& range,
                  const std::vector<double>& residual, double trim)
{
    RangeBin b;
    b.lo = lo;
    b.hi = hi;
    std::vector<double> in;
    double sum = 0;
    for (size_t k = 0; k < range.size(); k++)
        if (range[k] >= lo && range[k] < hi)
        {
            in.push_back(residual[k]);
            sum += range[k];
        }
    if (!in.empty()) b.mean_range_m = sum / static_cast<double>(in.size());
    b.residual = describe(in, trim);
    return b;
}

std::vector<RangeBin> rangeBins(const std::vector<double>& edges, const std::vector<double>& range,
                                const std::vector<double>& residual, double trim)
{
    std::vector<RangeBin> out;
    for (size_t k = 0; k + 1 < edges.size(); k++)
        out.push_back(rangeBin(edges[k], edges[k + 1], range, residual, trim));
    return out;
}
}  // namespace

MrclamCalibration calibrateMrclam(const MrclamCalibrationOptions& o)
{
    requireFolder(o.dir, "MRCLAM calibration");
    requireOption(!o.robots.empty(), "MRCLAM calibration: no robots given");
    for (size_t i = 0; i < o.robots.size(); i++)
    {
        requireOption(
            o.robots[i] >= 1 && o.robots[i] <= kRobots,
            "MRCLAM calibration: robot " + std::to_string(o.robots[i]) + " is not in 1..5");
        for (size_t j = 0; j < i; j++)
            requireOption(
                o.robots[j] != o.robots[i],
                "MRCLAM calibration: robot " + std::to_string(o.robots[i]) + " given twice");
    }
    for (const auto* edges : {&o.coarse_bins_m, &o.fine_bins_m})
    {
        requireOption(edges->size() >= 2, "MRCLAM calibration: range bins need >= 2 edges");
        for (size_t k = 1; k < edges->size(); k++)
            requireOption((*edges)[k] > (*edges)[k - 1],
                          "MRCLAM calibration: range bin edges must increase");
    }
    for (const double dof : o.t_dofs)
        requireOption(dof > 0, "MRCLAM calibration: Student-t dofs must be > 0");
    requireOption(!o.delays_s.empty(), "MRCLAM calibration: no delays given");
    for (const double d : o.delays_s)
        requireOption(std::isfinite(d), "MRCLAM calibration: delays must be finite");
    requireOption(std::isfinite(o.odometry_delay_s),
                  "MRCLAM calibration: odometry_delay_s must be finite");
    requireOption(o.trim_sigmas > 0 && o.huber_sigmas > 0 && o.short_step_s > 0,
                  "MRCLAM calibration: trim_sigmas, huber_sigmas and short_step_s must be > 0");

    MrclamCalibration out;
    out.options = o;
    const auto subjectOf = readBarcodes(o.dir);
    const auto landmarks = readLandmarks(o.dir);
    std::vector<RobotData> robots;
    for (const int r : o.robots)
    {
        const std::string name = "Robot" + std::to_string(r);
        RobotData d;
        d.odo = readVelocities(inDir(o.dir, name + "_Odometry.dat"));
        d.vicon = readVicon(inDir(o.dir, name + "_Groundtruth.dat"));
        d.measurements = readMeasurements(inDir(o.dir, name + "_Measurement.dat"));
        robots.push_back(std::move(d));
    }

    // 1. Sensor noise against Vicon (sensor at the body origin).
    std::vector<double> range, er, eb;
    for (size_t i = 0; i < robots.size(); i++)
    {
        const RobotData& d = robots[i];
        const std::string path =
            inDir(o.dir, "Robot" + std::to_string(o.robots[i]) + "_Measurement.dat");
        MrclamRobotCounts c;
        c.robot = o.robots[i];
        for (const auto& m : d.measurements)
        {
            const auto it = subjectOf.find(m.barcode);
            if (it == subjectOf.end())
            {
                c.unknown++;
                continue;
            }
            if (it->second <= kRobots)
            {
                c.robots++;
                continue;
            }
            const auto lm = landmarks.find(it->second);
            if (lm == landmarks.end())
                throw std::runtime_error(at(path, m.line) + "subject " +
                                         std::to_string(it->second) +
                                         " has no surveyed position in Landmark_Groundtruth.dat");
            if (m.time < d.vicon.front().time || m.time > d.vicon.back().time)
            {
                c.outsideSpan++;
                continue;
            }
            const TPose2D x = viconAt(d.vicon, m.time);
            const Vector2 delta = lm->second - Vector2(x.x, x.y);
            range.push_back(m.range);
            er.push_back(m.range - delta.norm());
            eb.push_back(wrapAngle(m.bearing - std::atan2(delta.y(), delta.x()) + x.phi));
            out.residuals.push_back({c.robot, it->second, m.time, m.range, er.back(), eb.back()});
            c.landmark++;
        }
        out.counts.push_back(c);
    }
    {
        // Consecutive measurements of one landmark by one robot, at most the lag apart.
        std::map<std::pair<int, int>, const MrclamResidual*> last;
        std::vector<double> r0, r1, b0, b1;
        for (const MrclamResidual& e : out.residuals)
        {
            const MrclamResidual*& prev = last[{e.robot, e.subject}];
            if (prev && e.time - prev->time <= o.correlation_lag_s && e.time > prev->time)
            {
                r0.push_back(prev->range_error), r1.push_back(e.range_error);
                b0.push_back(prev->bearing_error), b1.push_back(e.bearing_error);
            }
            prev = &e;
        }
        const auto corr = [](const std::vector<double>& a, const std::vector<double>& b)
        {
            const double n = static_cast<double>(a.size());
            if (a.size() < 2) return kNaN;
            double ma = 0, mb = 0;
            for (size_t i = 0; i < a.size(); i++) ma += a[i] / n, mb += b[i] / n;
            double sab = 0, saa = 0, sbb = 0;
            for (size_t i = 0; i < a.size(); i++)
            {
                sab += (a[i] - ma) * (b[i] - mb);
                saa += (a[i] - ma) * (a[i] - ma);
                sbb += (b[i] - mb) * (b[i] - mb);
            }
            return sab / std::sqrt(saa * sbb);
        };
        out.lag_pairs = r0.size();
        out.range_lag_correlation = corr(r0, r1);
        out.bearing_lag_correlation = corr(b0, b1);
    }
    out.rangeAll = rangeBin(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity(), range, er, o.trim_sigmas);
    out.coarse = rangeBins(o.coarse_bins_m, range, er, o.trim_sigmas);
    out.fine = rangeBins(o.fine_bins_m, range, er, o.trim_sigmas);
    {
        // Weighted least squares of robust sigma on mean range over the fine bins.
        double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (const auto& b : out.fine)
            if (b.residual.count > 0)
            {
                const auto w = static_cast<double>(b.residual.count);
                sw += w;
                sx += w * b.mean_range_m;
                sy += w * b.residual.robust_sigma;
                sxx += w * b.mean_range_m * b.mean_range_m;
                sxy += w * b.mean_range_m * b.residual.robust_sigma;
            }
        const double det = sw * sxx - sx * sx;
        out.sigma_r_b = det > 0 ? (sw * sxy - sx * sy) / det : kNaN;
        out.sigma_r_a_m = det > 0 ? (sy - out.sigma_r_b * sx) / sw : kNaN;
    }
    out.bearing = describe(eb, o.trim_sigmas);
    {
        size_t n3 = 0, n5 = 0, n10 = 0;
        for (const double e : eb)
        {
            const double z = std::abs(e - out.bearing.median) / out.bearing.robust_sigma;
            n3 += z > 3;
            n5 += z > 5;
            n10 += z > 10;
        }
        const auto n = static_cast<double>(std::max<size_t>(eb.size(), 1));
        out.beyond3 = static_cast<double>(n3) / n;
        out.beyond5 = static_cast<double>(n5) / n;
        out.beyond10 = static_cast<double>(n10) / n;
    }
    if (!eb.empty() && std::isfinite(out.sigma_r_a_m))
    {
        // Bivariate Student-t, scale diag(1, 1), of the normalized residuals; the Jacobian of
        // the normalization keeps it a log-likelihood of the residuals themselves.
        std::vector<double> dofs = o.t_dofs;
        dofs.push_back(std::numeric_limits<double>::infinity());
        const double sb = std::max(out.bearing.robust_sigma, 1e-9);
        double bestLogLik = -std::numeric_limits<double>::infinity();
        for (const double dof : dofs)
        {
            double sum = 0;
            for (size_t k = 0; k < er.size(); k++)
            {
                const double sr = std::max(out.sigma_r_a_m + out.sigma_r_b * range[k], 1e-3);
                const double q = squared(er[k] / sr) + squared(eb[k] / sb);
                sum += -std::log(2 * M_PI * sr * sb) -
                       (std::isinf(dof) ? q / 2 : (dof + 2) / 2 * std::log1p(q / dof));
            }
            const double mean = sum / static_cast<double>(er.size());
            out.tLogLikelihood.emplace_back(dof, mean);
            if (mean > bestLogLik)
            {
                bestLogLik = mean;
                out.best_dof = dof;
            }
        }
    }

    // 2. Odometry model: steps as importMrclam() makes them.
    std::vector<StepResidual> steps, shortSteps;
    std::vector<std::vector<double>> stepTimes;
    for (const RobotData& d : robots)
    {
        stepTimes.push_back(stepTimesOf(d, o.odometry_delay_s));
        const std::vector<double>& times = stepTimes.back();
        const std::vector<TPose2D> inc = odometryIncrements(d.odo, o.odometry_delay_s, times);
        for (size_t k = 1; k < times.size(); k++)
        {
            const TPose2D& u = inc[k - 1];
            const TPose2D v = between(viconAt(d.vicon, times[k - 1]), viconAt(d.vicon, times[k]));
            StepResidual s{times[k] - times[k - 1],
                           std::hypot(u.x, u.y),
                           std::abs(u.phi),
                           v.x - u.x,
                           v.y - u.y,
                           wrapAngle(v.phi - u.phi)};
            steps.push_back(s);
            if (s.dt <= o.short_step_s) shortSteps.push_back(s);
        }
    }
    out.motion = fitMotionModel(steps, o.huber_sigmas);
    out.motionShort = fitMotionModel(shortSteps, o.huber_sigmas);
    out.importer.model = mrclamMotionModel().gaussianModel;
    if (!steps.empty()) fillShares(steps, out.importer);

    // 3. Odometry delay: heading residuals over the same steps, those inside the odometry span
    // at every delay.
    const double minDelay = *std::min_element(o.delays_s.begin(), o.delays_s.end());
    const double maxDelay = *std::max_element(o.delays_s.begin(), o.delays_s.end());
    std::vector<std::vector<double>> delayTimes;
    for (size_t i = 0; i < robots.size(); i++)
    {
        std::vector<double> times;
        for (const double t : stepTimes[i])
            if (t >= robots[i].odo.front().time + maxDelay &&
                t <= robots[i].odo.back().time + minDelay)
                times.push_back(t);
        out.delaySteps += times.empty() ? 0 : times.size() - 1;
        delayTimes.push_back(std::move(times));
    }
    for (const double delay : o.delays_s)
    {
        DelayRow row;
        row.delay_s = delay;
        std::vector<double> all;
        for (size_t i = 0; i < robots.size(); i++)
        {
            const std::vector<double>& times = delayTimes[i];
            const std::vector<TPose2D> inc = odometryIncrements(robots[i].odo, delay, times);
            std::vector<double> e;
            for (size_t k = 1; k < times.size(); k++)
            {
                const double vicon = viconAt(robots[i].vicon, times[k]).phi -
                                     viconAt(robots[i].vicon, times[k - 1]).phi;
                e.push_back(wrapAngle(inc[k - 1].phi - vicon));
            }
            all.insert(all.end(), e.begin(), e.end());
            row.perRobot.push_back(describe(e));
        }
        row.all = describe(all);
        out.delays.push_back(std::move(row));
    }
    return out;
}

// ------------------------------------------------------------------ Markdown
namespace
{
std::string fixed(double x, int decimals)
{
    if (std::isnan(x)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
    return buf;
}

std::string percent(double share, int decimals = 1)
{
    return fixed(100 * share, decimals) + " %";
}

/** A Markdown table under a one-line heading. */
class Table
{
public:
    Table(std::string heading, std::vector<std::string> columns)
        : m_heading(std::move(heading)), m_columns(std::move(columns))
    {
    }
    void row(std::vector<std::string> cells) { m_rows.push_back(std::move(cells)); }
    std::string str() const
    {
        std::string s = "### " + m_heading + "\n\n" + line(m_columns) + "|";
        for (size_t k = 0; k < m_columns.size(); k++) s += k == 0 ? "---|" : "---:|";
        s += "\n";
        for (const auto& r : m_rows) s += line(r);
        return s + "\n";
    }

private:
    static std::string line(const std::vector<std::string>& cells)
    {
        std::string s = "|";
        for (const auto& c : cells) s += " " + c + " |";
        return s + "\n";
    }
    std::string m_heading;
    std::vector<std::string> m_columns;
    std::vector<std::vector<std::string>> m_rows;
};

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

std::string dofName(double dof)
{
    return std::isinf(dof) ? "Gaussian" : fixed(dof, 0);
}

std::vector<std::string> motionRow(const std::string& name, const MotionModelFit& f)
{
    const auto& g = f.model;
    return {name,
            std::to_string(f.steps),
            fixed(f.max_step_s, 2),
            fixed(g.a1, 4),
            fixed(g.a2, 4),
            fixed(g.a3, 4),
            fixed(g.a4, 4),
            fixed(g.minStdXY, 4),
            fixed(g.minStdPHI, 4),
            percent(f.within2),
            percent(f.within3),
            percent(f.within2xy),
            percent(f.within2phi)};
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

std::string toMarkdown(const MrclamCalibration& r)
{
    const auto& o = r.options;
    std::string robots;
    for (const int k : o.robots) robots += (robots.empty() ? "" : ",") + std::to_string(k);
    std::string s = "## UTIAS MRCLAM calibration: " + o.dir + ", robots " + robots + "\n\n";

    Table counts(
        "Measurements: landmark ones used; other robots, unknown barcodes and times "
        "outside the Vicon span skipped",
        {"robot", "landmarks", "robots", "unknown barcodes", "outside Vicon span"});
    MrclamRobotCounts total;
    for (const auto& c : r.counts)
    {
        counts.row({std::to_string(c.robot), std::to_string(c.landmark), std::to_string(c.robots),
                    std::to_string(c.unknown), std::to_string(c.outsideSpan)});
        total.landmark += c.landmark;
        total.robots += c.robots;
        total.unknown += c.unknown;
        total.outsideSpan += c.outsideSpan;
    }
    counts.row({"all", std::to_string(total.landmark), std::to_string(total.robots),
                std::to_string(total.unknown), std::to_string(total.outsideSpan)});
    s += counts.str();

    const std::string trim = fixed(o.trim_sigmas, 0);
    Table ranges("Range residual (measured minus Vicon-predicted) [m] by measured range",
                 {"range bin [m]", "count", "mean range [m]", "median bias", "robust sigma", "std",
                  "std within " + trim + " robust sigma"});
    const auto addBin = [&](const std::string& name, const RangeBin& b)
    {
        ranges.row({name, std::to_string(b.residual.count), fixed(b.mean_range_m, 2),
                    fixed(b.residual.median, 4), fixed(b.residual.robust_sigma, 4),
                    fixed(b.residual.stddev, 4), fixed(b.residual.trimmed_std, 4)});
    };
    addBin("all", r.rangeAll);
    for (const auto* bins : {&r.coarse, &r.fine})
        for (const auto& b : *bins) addBin(fixed(b.lo, 1) + " - " + fixed(b.hi, 1), b);
    s += ranges.str();

    Table line(
        "Range sigma line sigma_r = a + b r: least squares on the robust sigmas of the "
        "bins " +
            fixed(o.fine_bins_m.front(), 1) + " - " + fixed(o.fine_bins_m.back(), 1) +
            " m at their mean range, weighted by count",
        {"a [m]", "b [m/m]"});
    line.row({fixed(r.sigma_r_a_m, 4), fixed(r.sigma_r_b, 4)});
    s += line.str();

    Table bearing(
        "Bearing residual (measured minus Vicon-predicted) [deg]",
        {"count", "median bias", "robust sigma", "std", "std within " + trim + " robust sigma",
         "beyond 3 robust sigma", "beyond 5", "beyond 10"});
    bearing.row({std::to_string(r.bearing.count), fixed(mrpt::RAD2DEG(r.bearing.median), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.robust_sigma), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.stddev), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.trimmed_std), 3), percent(r.beyond3, 2),
                 percent(r.beyond5, 2), percent(r.beyond10, 2)});
    s += bearing.str();

    Table lag(
        "Correlation of the residuals of consecutive measurements of one landmark by one "
        "robot at most " +
            fixed(o.correlation_lag_s, 2) + " s apart (0: independent errors)",
        {"pairs", "range", "bearing"});
    lag.row({std::to_string(r.lag_pairs), fixed(r.range_lag_correlation, 3),
             fixed(r.bearing_lag_correlation, 3)});
    s += lag.str();

    Table t(
        "Bivariate Student-t of the residuals normalized by (sigma_r(r), robust bearing "
        "sigma), scale diag(1, 1): mean log-likelihood per measurement",
        {"dof", "log-likelihood", "minus the best"});
    double bestLogLik = -std::numeric_limits<double>::infinity();
    for (const auto& [dof, ll] : r.tLogLikelihood) bestLogLik = std::max(bestLogLik, ll);
    for (const auto& [dof, ll] : r.tLogLikelihood)
        t.row({dofName(dof) + (dof == r.best_dof ? " (best)" : ""), fixed(ll, 4),
               fixed(ll - bestLogLik, 4)});
    s += t.str();

    Table motion(
        "Odometry model (MRPT Gaussian) fitted to Vicon minus odometry increments "
        "between step times (odometry delay " +
            fixed(o.odometry_delay_s, 2) + " s; robust ML, Huber at " + fixed(o.huber_sigmas, 0) +
            " sigma); shares within k sigma of x, y and phi residuals",
        {"steps", "count", "longest [s]", "a1 [m/m]", "a2 [m/rad]", "a3 [rad/m]", "a4 [rad/rad]",
         "minStdXY [m]", "minStdPHI [rad]", "within 2 sigma", "within 3 sigma", "x, y within 2",
         "phi within 2"});
    motion.row(motionRow("all, fitted", r.motion));
    motion.row(motionRow("<= " + fixed(o.short_step_s, 2) + " s, fitted", r.motionShort));
    motion.row(motionRow("all, mrclamMotionModel()", r.importer));
    s += motion.str();

    std::vector<std::string> columns{"delay [s]"};
    for (const int k : o.robots) columns.push_back("robot " + std::to_string(k));
    columns.push_back("all");
    Table delay(
        "Odometry delay: per-step heading residual (odometry minus Vicon) [rad], std / "
        "robust sigma, over " +
            std::to_string(r.delaySteps) + " steps",
        columns);
    const size_t nCols = o.robots.size() + 1;
    std::vector<size_t> bestStd(nCols, 0), bestRobust(nCols, 0);
    for (size_t i = 0; i < r.delays.size(); i++)
    {
        const auto& d = r.delays[i];
        std::vector<std::string> cells{fixed(d.delay_s, 2)};
        for (size_t c = 0; c < nCols; c++)
        {
            const SampleStats& x = c < d.perRobot.size() ? d.perRobot[c] : d.all;
            cells.push_back(fixed(x.stddev, 4) + " / " + fixed(x.robust_sigma, 4));
            const auto value = [&](size_t row, bool robust)
            {
                const SampleStats& y =
                    c < d.perRobot.size() ? r.delays[row].perRobot[c] : r.delays[row].all;
                return robust ? y.robust_sigma : y.stddev;
            };
            if (value(i, false) < value(bestStd[c], false)) bestStd[c] = i;
            if (value(i, true) < value(bestRobust[c], true)) bestRobust[c] = i;
        }
        delay.row(cells);
    }
    std::vector<std::string> best{"best delay [s]"};
    for (size_t c = 0; c < nCols; c++)
        best.push_back(fixed(r.delays[bestStd[c]].delay_s, 2) + " / " +
                       fixed(r.delays[bestRobust[c]].delay_s, 2));
    delay.row(best);
    s += delay.str();
    return s;
}

void writeResiduals(const MrclamCalibration& c, const std::string& path)
{
    std::ofstream f(path);
    f << "robot,time_s,subject,range_m,range_error_m,bearing_error_deg\n";
    char line[160];
    for (const MrclamResidual& e : c.residuals)
    {
        std::snprintf(line, sizeof(line), "%d,%.3f,%d,%.3f,%.4f,%.4f\n", e.robot, e.time, e.subject,
                      e.range, e.range_error, mrpt::RAD2DEG(e.bearing_error));
        f << line;
    }
    if (!f) throw std::runtime_error(path + ": cannot write");
}

}  // namespace acslam
