// SPDX-License-Identifier: BSD-3-Clause
/** @file Calibration_mrclam.cpp
 * @brief calibrateMrclam() and its tables: sensor noise against Vicon, the odometry model
 * and the odometry delay, from the raw UTIAS MRCLAM files; writeResiduals().
 */
#include <acslam/data/Calibration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/detail/calibration_internal.h"
#include "data/detail/mrclam_files.h"
#include "data/detail/odometry.h"
#include "data/detail/raw_files.h"
#include "data/detail/text_rows.h"

namespace acslam
{
using detail::at;
using detail::inDir;
using detail::integerIn;
using detail::number;
using detail::requireColumns;
using detail::requireIncreasing;
using namespace detail::calibration;  // what the calibrations share: calibration_internal.h

namespace
{
using detail::kMrclamRobots;

using Velocity = detail::MrclamVelocity;
using MeasurementRow = detail::MrclamMeasurement;

std::map<int, Vector2> readLandmarks(const std::string& dir)
{
    std::map<int, Vector2> out;
    for (const auto& l : detail::readMrclamLandmarks(dir))
        out.emplace(l.subject, Vector2(l.x, l.y));
    return out;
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

/** Throws std::invalid_argument naming the first of the options `o` out of its range. */
void checkCalibrationOptions(const MrclamCalibrationOptions& o)
{
    requireFolder(o.dir, "MRCLAM calibration");
    requireOption(!o.robots.empty(), "MRCLAM calibration: no robots given");
    for (size_t i = 0; i < o.robots.size(); i++)
    {
        requireOption(
            o.robots[i] >= 1 && o.robots[i] <= kMrclamRobots,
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
}

/** The files of robots o.robots, Vicon yaw unwrapped (viconAt interpolates it linearly). */
std::vector<RobotData> readRobots(const MrclamCalibrationOptions& o)
{
    std::vector<RobotData> robots;
    for (const int r : o.robots)
    {
        const std::string name = "Robot" + std::to_string(r);
        RobotData d;
        d.odo = detail::readMrclamOdometry(inDir(o.dir, name + "_Odometry.dat"));
        d.vicon = detail::readMrclamGroundtruth(inDir(o.dir, name + "_Groundtruth.dat"),
                                                detail::MrclamYaw::Unwrapped);
        d.measurements = detail::readMrclamMeasurements(inDir(o.dir, name + "_Measurement.dat"));
        robots.push_back(std::move(d));
    }
    return robots;
}

/** The landmark measurements' ranges and residuals (measured minus Vicon-predicted). */
struct SensorResiduals
{
    std::vector<double> range, er, eb;  //!< [m], range [m] and bearing [rad] residuals
};

/** Sensor noise against Vicon (sensor at the body origin): each landmark measurement's
 * residuals, into out.residuals too, and each robot's counts into out.counts. */
SensorResiduals sensorResiduals(const MrclamCalibrationOptions& o,
                                const std::vector<RobotData>& robots,
                                const std::map<long long, int>& subjectOf,
                                const std::map<int, Vector2>& landmarks, MrclamCalibration& out)
{
    SensorResiduals res;
    std::vector<double>& range = res.range;
    std::vector<double>& er = res.er;
    std::vector<double>& eb = res.eb;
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
            if (it->second <= kMrclamRobots)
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
    return res;
}

/** Pearson's correlation of a and b (same size); NaN below two pairs. */
double correlation(const std::vector<double>& a, const std::vector<double>& b)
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
}

/** The correlation of the residuals of consecutive measurements of one landmark by one robot,
 * at most o.correlation_lag_s apart. */
void fitLagCorrelation(const MrclamCalibrationOptions& o, MrclamCalibration& out)
{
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
    out.lag_pairs = r0.size();
    out.range_lag_correlation = correlation(r0, r1);
    out.bearing_lag_correlation = correlation(b0, b1);
}

/** The range sigma line sigma_r = a + b r: weighted least squares of robust sigma on mean range
 * over the fine bins. */
void fitRangeSigmaLine(MrclamCalibration& out)
{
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

/** The shares of bearing residuals beyond 3, 5 and 10 robust sigma of their median. */
void countBearingTails(const std::vector<double>& eb, MrclamCalibration& out)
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

/** The mean log-likelihood of bivariate Student-t (and Gaussian) fits of the normalized
 * residuals, and the best dof. */
void fitStudentT(const MrclamCalibrationOptions& o, const SensorResiduals& res,
                 MrclamCalibration& out)
{
    const std::vector<double>& range = res.range;
    const std::vector<double>& er = res.er;
    const std::vector<double>& eb = res.eb;
    if (eb.empty() || !std::isfinite(out.sigma_r_a_m)) return;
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

/** The odometry model fitted to steps as importMrclam() makes them; returns each robot's step
 * times. */
std::vector<std::vector<double>> fitOdometryModel(const MrclamCalibrationOptions& o,
                                                  const std::vector<RobotData>& robots,
                                                  MrclamCalibration& out)
{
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
    return stepTimes;
}

/** The odometry delay: heading residuals at each of o.delays_s over the steps `stepTimes`,
 * those inside the odometry span at every delay. */
void fitOdometryDelay(const MrclamCalibrationOptions& o, const std::vector<RobotData>& robots,
                      const std::vector<std::vector<double>>& stepTimes, MrclamCalibration& out)
{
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
}
}  // namespace

MrclamCalibration calibrateMrclam(const MrclamCalibrationOptions& o)
{
    checkCalibrationOptions(o);
    MrclamCalibration out;
    out.options = o;
    const auto subjectOf = detail::readMrclamBarcodes(o.dir);
    const auto landmarks = readLandmarks(o.dir);
    const std::vector<RobotData> robots = readRobots(o);

    // 1. Sensor noise against Vicon.
    const SensorResiduals res = sensorResiduals(o, robots, subjectOf, landmarks, out);
    const std::vector<double>& range = res.range;
    const std::vector<double>& er = res.er;
    const std::vector<double>& eb = res.eb;
    fitLagCorrelation(o, out);
    out.rangeAll = rangeBin(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity(), range, er, o.trim_sigmas);
    out.coarse = rangeBins(o.coarse_bins_m, range, er, o.trim_sigmas);
    out.fine = rangeBins(o.fine_bins_m, range, er, o.trim_sigmas);
    fitRangeSigmaLine(out);
    out.bearing = describe(eb, o.trim_sigmas);
    countBearingTails(eb, out);
    fitStudentT(o, res, out);

    // 2. Odometry model, 3. odometry delay.
    const std::vector<std::vector<double>> stepTimes = fitOdometryModel(o, robots, out);
    fitOdometryDelay(o, robots, stepTimes, out);
    return out;
}

namespace
{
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

/** The measurement counts per robot and in all. */
std::string countsTable(const MrclamCalibration& r)
{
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
    return counts.str();
}

/** The range residuals by range bin. */
std::string rangesTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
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
    return ranges.str();
}

/** The range sigma line fitted to the bins. */
std::string rangeLineTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
    Table line(
        "Range sigma line sigma_r = a + b r: least squares on the robust sigmas of the "
        "bins " +
            fixed(o.fine_bins_m.front(), 1) + " - " + fixed(o.fine_bins_m.back(), 1) +
            " m at their mean range, weighted by count",
        {"a [m]", "b [m/m]"});
    line.row({fixed(r.sigma_r_a_m, 4), fixed(r.sigma_r_b, 4)});
    return line.str();
}

/** The bearing residuals and their tails. */
std::string bearingTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
    const std::string trim = fixed(o.trim_sigmas, 0);
    Table bearing(
        "Bearing residual (measured minus Vicon-predicted) [deg]",
        {"count", "median bias", "robust sigma", "std", "std within " + trim + " robust sigma",
         "beyond 3 robust sigma", "beyond 5", "beyond 10"});
    bearing.row({std::to_string(r.bearing.count), fixed(mrpt::RAD2DEG(r.bearing.median), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.robust_sigma), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.stddev), 3),
                 fixed(mrpt::RAD2DEG(r.bearing.trimmed_std), 3), percent(r.beyond3, 2),
                 percent(r.beyond5, 2), percent(r.beyond10, 2)});
    return bearing.str();
}

/** The correlation of consecutive residuals. */
std::string lagTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
    Table lag(
        "Correlation of the residuals of consecutive measurements of one landmark by one "
        "robot at most " +
            fixed(o.correlation_lag_s, 2) + " s apart (0: independent errors)",
        {"pairs", "range", "bearing"});
    lag.row({std::to_string(r.lag_pairs), fixed(r.range_lag_correlation, 3),
             fixed(r.bearing_lag_correlation, 3)});
    return lag.str();
}

/** The Student-t fits' log-likelihoods. */
std::string studentTTable(const MrclamCalibration& r)
{
    Table t(
        "Bivariate Student-t of the residuals normalized by (sigma_r(r), robust bearing "
        "sigma), scale diag(1, 1): mean log-likelihood per measurement",
        {"dof", "log-likelihood", "minus the best"});
    double bestLogLik = -std::numeric_limits<double>::infinity();
    for (const auto& [dof, ll] : r.tLogLikelihood) bestLogLik = std::max(bestLogLik, ll);
    for (const auto& [dof, ll] : r.tLogLikelihood)
        t.row({dofName(dof) + (dof == r.best_dof ? " (best)" : ""), fixed(ll, 4),
               fixed(ll - bestLogLik, 4)});
    return t.str();
}

/** The fitted and the importer's odometry models. */
std::string motionTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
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
    return motion.str();
}

/** The heading residuals at each odometry delay, and the best delays. */
std::string delayTable(const MrclamCalibration& r)
{
    const auto& o = r.options;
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
    return delay.str();
}
}  // namespace

std::string toMarkdown(const MrclamCalibration& r)
{
    const auto& o = r.options;
    std::string robots;
    for (const int k : o.robots) robots += (robots.empty() ? "" : ",") + std::to_string(k);
    std::string s = "## UTIAS MRCLAM calibration: " + o.dir + ", robots " + robots + "\n\n";
    return s + countsTable(r) + rangesTable(r) + rangeLineTable(r) + bearingTable(r) + lagTable(r) +
           studentTTable(r) + motionTable(r) + delayTable(r);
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
