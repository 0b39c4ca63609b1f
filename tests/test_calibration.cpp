// SPDX-License-Identifier: BSD-3-Clause
/** @file test_calibration.cpp
 * @brief Calibrations on synthetic excerpts with known answers (car geometry, tree noise,
 * odometry against GPS, range-noise growth, odometry delay), errors through the CLI, and the
 * prototype's figures on the real datasets when present.
 */
#include <acslam/app/SlamApp.h>
#include <acslam/data/Calibration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_common.h"

using namespace acslam;
using acslam::test::cli;
using acslam::test::contains;

namespace
{
const std::string kVictoriaPark = acslam::test::sharedDatasets() + "/victoria-park";
const std::string kMrclam6 = acslam::test::sharedDatasets() + "/utias-mrclam/dataset6";

/** Robust sigma estimated from n Gaussian draws: its standard error [sigma units]. */
double madStandardError(size_t n)
{
    return 1.166 / std::sqrt(static_cast<double>(n));
}

std::string fmt(const char* f, double x)
{
    char buf[64];
    std::snprintf(buf, sizeof(buf), f, x);
    return buf;
}

/** Exact unicycle pose after dt at speed v and yaw rate w (the tests' own closed form). */
TPose2D arc(double v, double w, double dt)
{
    if (w == 0) return {v * dt, 0, 0};
    return {v / w * std::sin(w * dt), v / w * (1 - std::cos(w * dt)), w * dt};
}

bool oneLine(const std::string& s)
{
    return !s.empty() && s.back() == '\n' && std::count(s.begin(), s.end(), '\n') == 1;
}

// ------------------------------------------------------------------ Victoria Park excerpt
constexpr double kH = 0.76, kL = 2.83;      //!< as the importer's defaults [m]
constexpr double kCarA = 3.0, kCarB = 0.5;  //!< the excerpt's laser position [m]
constexpr double kPieceS = 2.0;             //!< odometry held constant this long [s]
constexpr double kCarDuration = 60;         //!< [s]
/** (speed of the rear left wheel [m/s], steering [rad]) of each 2 s piece. */
const std::vector<std::pair<double, double>> kCarPieces{
    {3, 0},   {3, 0.3},  {2.5, 0}, {3, -0.35}, {2, 0.2},  {3, 0},     {3, -0.25}, {2.5, 0.35},
    {3, 0.1}, {3, -0.3}, {2, 0},   {3, 0.25},  {3, -0.1}, {2.5, 0.3}, {3, 0},     {3, -0.35}};

/** True rear-axle pose at time t [s] (pose (0, 0, 0) at t = 0). */
TPose2D axleAt(double t)
{
    TPose2D p{0, 0, 0};
    for (size_t k = 0; t > 0; k++, t -= kPieceS)
    {
        const auto& [speed, steering] = kCarPieces[k % kCarPieces.size()];
        const double vc = speed / (1 - std::tan(steering) * kH / kL);
        p = compose(p, arc(vc, vc * std::tan(steering) / kL, std::min(t, kPieceS)));
    }
    return p;
}

/** Scans listed in the excerpt: 0..298 but every ninth from 4 on. */
constexpr size_t kListedScans = 299 - 33;

/** A Victoria Park folder: the car's odometry at 40 Hz, scans at 5 Hz seeing trees of a
 * jittered 8 m grid up to 25 m in the laser's front half-plane (trunk diameter 0.3 m), range
 * and bearing noise of the given sigmas (0: exact), and GPS at 1 Hz on the laser with a 5 s
 * drop-out. */
std::string writeVictoriaPark(const std::string& name, double sigmaRange, double sigmaBearing)
{
    const std::string dir = test::tempDir(name);
    std::string odo = "time_s,speed_mps,steering_rad\n";
    for (int k = 0; 0.025 * k <= kCarDuration + 1e-9; k++)
    {
        const auto& [speed, steering] =
            kCarPieces[static_cast<size_t>(std::floor(0.025 * k / kPieceS + 1e-9)) %
                       kCarPieces.size()];
        odo += fmt("%.6f", 0.025 * k) + fmt(",%.6f", speed) + fmt(",%.6f\n", steering);
    }
    std::ofstream(dir + "/odometry.csv") << odo;

    // Trees around the path, none within 2 m of it.
    std::vector<TPose2D> path;
    for (double t = 0; t <= kCarDuration; t += 0.5) path.push_back(axleAt(t));
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const auto& p : path)
    {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-2, 2);
    std::vector<Vector2> trees;
    for (double x = x0 - 30; x < x1 + 30; x += 8)
        for (double y = y0 - 30; y < y1 + 30; y += 8)
        {
            const Vector2 t(x + jitter(rng), y + jitter(rng));
            bool clear = true;
            for (const auto& p : path) clear = clear && std::hypot(t.x() - p.x, t.y() - p.y) > 2;
            if (clear) trees.push_back(t);
        }

    std::normal_distribution<double> unit(0, 1);
    std::string det = "scan_index,time_s,range_m,bearing_laser_rad_0_to_pi,diameter_m\n";
    for (int k = 0; 0.21 + 0.2 * k < kCarDuration; k++)
    {
        if (k % 9 == 4) continue;  // scans without detections are not listed
        const std::string time = fmt("%.3f", 0.21 + 0.2 * k);
        const TPose2D laser = compose(axleAt(std::stod(time)), {kCarA, kCarB, 0});
        for (const auto& t : trees)
        {
            const TPose2D seen = between(laser, {t.x(), t.y(), 0});
            const double range = std::hypot(seen.x, seen.y);
            if (std::abs(std::atan2(seen.y, seen.x)) > 1.5 || range > 25) continue;
            const double r = range + sigmaRange * unit(rng);
            const double b = std::atan2(seen.y, seen.x) + sigmaBearing * unit(rng);
            det += std::to_string(k) + "," + time + fmt(",%.6f", r - 0.15) +
                   fmt(",%.6f", b + M_PI / 2) + ",0.3\n";
        }
    }
    std::ofstream(dir + "/tree_detections.csv") << det;

    std::string gps = "time_s,x_Lo_m,y_La_m\n";
    for (int k = 0; 0.5 + k < kCarDuration; k++)
    {
        if (k >= 30 && k < 34) continue;  // a drop-out
        const std::string time = fmt("%.3f", 0.5 + k);
        const TPose2D laser = compose(axleAt(std::stod(time)), {kCarA, kCarB, 0});
        gps += time + fmt(",%.6f", laser.x) + fmt(",%.6f\n", laser.y);
    }
    std::ofstream(dir + "/gps.csv") << gps;
    return dir;
}

VictoriaParkCalibrationOptions vpOptions(const std::string& dir)
{
    VictoriaParkCalibrationOptions o;
    o.dir = dir;
    o.a = kCarA;  // parts 2 and 3 with the excerpt's geometry
    o.b = kCarB;
    return o;
}

// ------------------------------------------------------------------ MRCLAM excerpt
constexpr double kT0 = 1248444000.0;    //!< epoch seconds, as in the real files
constexpr double kOdoDt = 0.02;         //!< odometry period [s]
constexpr double kRobotV = 0.4;         //!< [m/s]
constexpr double kDelay = 0.2;          //!< the robot executes (v, w) this much after its stamp [s]
constexpr double kRobotDuration = 101;  //!< [s]
constexpr int kMeasurementTimes = 2000;             //!< every 0.05 s
constexpr double kSigmaR0 = 0.02, kSigmaR1 = 0.05;  //!< range noise sigma = a + b r [m, m/m]
constexpr double kSigmaBearing = 0.01;              //!< [rad]

/** The true path: each odometry sample s, (kRobotV, yawRate(s)), held over [s, s + 1) x
 * kOdoDt [s after kT0]. The yaw rate wiggles and, beyond 2.5 m from the origin, steers back
 * towards it, so that the robot wanders over a disc and its ranges to the landmarks spread
 * smoothly. */
class RobotTruth
{
public:
    RobotTruth()
    {
        m_at.push_back({0.5, -0.5, 0.3});
        for (size_t s = 0; kOdoDt * s < kRobotDuration + 1; s++)
        {
            const TPose2D& p = m_at.back();
            const double t = kOdoDt * s, away = std::hypot(p.x, p.y) - 2.5;
            double w = 0.4 * std::sin(2 * M_PI * t / 7.3) + 0.2 * std::sin(2 * M_PI * t / 3.1);
            if (away > 0) w += 1.5 * away * wrapAngle(std::atan2(-p.y, -p.x) - p.phi);
            m_w.push_back(std::clamp(w, -1.0, 1.0));
            m_at.push_back(compose(p, arc(kRobotV, m_w.back(), kOdoDt)));
        }
    }
    double yawRate(size_t s) const { return m_w.at(s); }
    TPose2D operator()(double t) const
    {
        const auto s = static_cast<size_t>(std::floor(t / kOdoDt));
        return compose(m_at.at(s), arc(kRobotV, m_w.at(s), t - kOdoDt * s));
    }

private:
    std::vector<TPose2D> m_at;  //!< pose at the start of each sample
    std::vector<double> m_w;    //!< yaw rate of each sample [rad/s]
};

/** A MRCLAM folder and what its measurement file holds. */
struct MrclamExcerpt
{
    std::string dir;
    size_t landmarkRows = 0;  //!< measurements of landmarks
    size_t rows = 0;          //!< rows of Robot1_Measurement.dat, its header line included
};

/** Robot 1 of a MRCLAM folder: odometry stamped kDelay early, exact Vicon at 100 Hz,
 * 15 landmarks measured every 0.05 s (those beyond 0.5 m) with Gaussian noise of
 * sigma_r = 0.02 + 0.05 r and 0.01 rad, plus one measurement of robot 2 and one unknown
 * barcode. */
MrclamExcerpt writeMrclam(const std::string& name)
{
    MrclamExcerpt out;
    const std::string dir = out.dir = test::tempDir(name);
    std::string barcodes = "# Subject #    Barcode #\n";
    for (int s = 1; s <= 20; s++)
        barcodes += std::to_string(s) + " \t " + std::to_string(100 + s) + "\n";
    std::ofstream(dir + "/Barcodes.dat") << barcodes;
    std::vector<Vector2> landmarks;
    std::string lm = "# Subject #    x [m]    y [m]    x std-dev [m]    y std-dev [m]\n";
    for (int i = 0; i < 15; i++)
    {
        const double rho = 1.5 + 0.55 * i, alpha = 2.4 * i;
        landmarks.emplace_back(rho * std::cos(alpha), rho * std::sin(alpha));
        lm += std::to_string(6 + i) + fmt(" \t %.6f", landmarks.back().x()) +
              fmt(" \t %.6f \t 0.0001 \t 0.0001\n", landmarks.back().y());
    }
    std::ofstream(dir + "/Landmark_Groundtruth.dat") << lm;

    const RobotTruth truth;
    std::string odo = "# Time [s]    forward velocity [m/s]    angular velocity[rad/s]\n";
    for (size_t s = 0; kOdoDt * s <= kRobotDuration; s++)
        odo += fmt("%.6f", kT0 + kOdoDt * s - kDelay) + fmt(" \t %.6f", kRobotV) +
               fmt(" \t %.9f\n", truth.yawRate(s));
    std::ofstream(dir + "/Robot1_Odometry.dat") << odo;
    std::string gt = "# Time [s]    x [m]    y [m]    orientation [rad]\n";
    for (int k = 0; 0.005 + 0.01 * k < kRobotDuration; k++)
    {
        const std::string time = fmt("%.6f", kT0 + 0.005 + 0.01 * k);
        const TPose2D p = truth(std::stod(time) - kT0);
        gt += time + fmt(" \t %.9f", p.x) + fmt(" \t %.9f", p.y) + fmt(" \t %.9f\n", p.phi);
    }
    std::ofstream(dir + "/Robot1_Groundtruth.dat") << gt;

    std::mt19937 rng(11);
    std::normal_distribution<double> unit(0, 1);
    std::string meas = "# Time [s]    Subject #    range [m]    bearing [rad]\n";
    out.rows = 1;
    for (int k = 0; k < kMeasurementTimes; k++)
    {
        const std::string time = fmt("%.6f", kT0 + 0.0125 + 0.05 * k);
        const TPose2D p = truth(std::stod(time) - kT0);
        for (size_t i = 0; i < landmarks.size(); i++)
        {
            const TPose2D seen = between(p, {landmarks[i].x(), landmarks[i].y(), 0});
            const double r = std::hypot(seen.x, seen.y);
            if (r < 0.5) continue;
            out.landmarkRows++;
            out.rows++;
            const double range = r + (kSigmaR0 + kSigmaR1 * r) * unit(rng);
            const double bearing =
                wrapAngle(std::atan2(seen.y, seen.x) + kSigmaBearing * unit(rng));
            meas += time + " \t " + std::to_string(106 + i) + fmt(" \t %.6f", range) +
                    fmt(" \t %.6f\n", bearing);
        }
        if (k == 100) meas += time + " \t 102 \t 2.0 \t 0.1\n";  // robot 2
        if (k == 200) meas += time + " \t 43 \t 2.0 \t 0.1\n";   // not in Barcodes.dat
    }
    out.rows += 2;
    std::ofstream(dir + "/Robot1_Measurement.dat") << meas;
    return out;
}

MrclamCalibrationOptions mrclamOptions(const std::string& dir)
{
    MrclamCalibrationOptions o;
    o.dir = dir;
    o.robots = {1};
    return o;
}

/** Standard errors of the weighted least-squares line through the bins' robust sigmas, each
 * with the standard error of a robust sigma of its count. */
std::pair<double, double> lineStandardErrors(const std::vector<RangeBin>& bins)
{
    double W = 0, mx = 0;
    for (const auto& b : bins)
    {
        W += static_cast<double>(b.residual.count);
        mx += static_cast<double>(b.residual.count) * b.mean_range_m;
    }
    mx /= W;
    double sxx = 0;
    for (const auto& b : bins)
        sxx += static_cast<double>(b.residual.count) * std::pow(b.mean_range_m - mx, 2);
    double varA = 0, varB = 0;
    for (const auto& b : bins)
    {
        const auto n = static_cast<double>(b.residual.count);
        const double var = std::pow(
            madStandardError(b.residual.count) * (kSigmaR0 + kSigmaR1 * b.mean_range_m), 2);
        const double beta = n * (b.mean_range_m - mx) / sxx, alpha = n / W - mx * beta;
        varA += alpha * alpha * var;
        varB += beta * beta * var;
    }
    return {std::sqrt(varA), std::sqrt(varB)};
}
}  // namespace

TEST_CASE("Victoria Park calibration: exact detections give the car geometry of the excerpt",
          "[calibration][victoria-park]")
{
    const std::string dir = writeVictoriaPark("calib_vp_exact", 0, 0);
    const VictoriaParkCalibration r = calibrateVictoriaPark(vpOptions(dir));
    CHECK(r.scans == kListedScans);
    REQUIRE(r.gridA.size() == 21);
    REQUIRE(r.gridB.size() == 9);
    REQUIRE(r.grid.size() == 21 * 9);
    CHECK(r.turningPairs > 100);
    INFO("best (" << r.best.a << ", " << r.best.b << "), median " << r.best.median_m << " m");
    CHECK(r.best.a == Approx(kCarA).margin(1e-9));
    CHECK(r.best.b == Approx(kCarB).margin(1e-9));
    CHECK(r.best.median_m < 1e-4);  // the files' rounding only
    CHECK(r.best.share_close == Approx(1.0));
    CHECK(r.refinedBest.a == Approx(kCarA).margin(1e-9));
    CHECK(r.refinedBest.b == Approx(kCarB).margin(1e-9));
    REQUIRE(r.references.size() == 2);
    CHECK(r.references[0].median_m > 0.05);  // info.txt's (0.95, 0.5) is wrong here

    // Exact detections through exact odometry: no scatter.
    CHECK(r.rangeDifference.count > 1000);
    CHECK(r.range_sigma_m < 1e-5);
    CHECK(r.bearing_sigma_rad < 1e-5);

    // GPS on the laser, no noise: distances and chord headings agree.
    REQUIRE(r.gps.size() == 2);
    for (const auto& w : r.gps)
    {
        INFO("window " << w.window_s << " s");
        CHECK(w.windows >= 3);
        CHECK(w.ratio_median == Approx(1).margin(1e-5));
        CHECK(w.ratio_robust_sigma < 1e-5);
        CHECK(w.path_ratio_median == Approx(1).margin(1e-5));
        CHECK(w.heading_robust_sigma_rad < 1e-5);
        CHECK(w.model_ratio_sigma > 0);
        CHECK(w.model_heading_sigma_rad > 0);
        CHECK(w.model_heading_drift_rad > 0);
    }
    // 60 s of GPS, one 5 s drop-out: at most 5 whole 10 s windows.
    CHECK(r.gps[0].windows <= 5);

    // The CLI prints the same as Markdown.
    std::string out, err;
    REQUIRE(cli({"calibrate", "victoria-park", "--dir", dir}, out, err) == 0);
    CHECK(err.empty());
    CHECK(out == toMarkdown(calibrateVictoriaPark(
                     [&]
                     {
                         VictoriaParkCalibrationOptions o;
                         o.dir = dir;
                         return o;
                     }())));
    CHECK(contains(out, "### Car geometry"));
    CHECK(contains(out, "| 3.00 | 0.50 | 0.0000 |"));
}

TEST_CASE("Victoria Park calibration: tree repeatability recovers the detections' noise",
          "[calibration][victoria-park]")
{
    const double sr = 0.02, sb = 0.002;  // [m], [rad]
    const VictoriaParkCalibration r =
        calibrateVictoriaPark(vpOptions(writeVictoriaPark("calib_vp_noisy", sr, sb)));
    const size_t n = r.rangeDifference.count;
    REQUIRE(n > 1000);
    // Differences of two independent detections, divided by sqrt 2; 5 % for the projection of
    // scan i's noise into scan j's frame.
    CHECK(r.range_sigma_m == Approx(sr).margin(4 * sr * madStandardError(n) + 0.05 * sr));
    CHECK(r.bearing_sigma_rad == Approx(sb).margin(4 * sb * madStandardError(n) + 0.05 * sb));
    CHECK(r.rangeDifference.median == Approx(0).margin(4 * 1.25 * sr * std::sqrt(2.0 / n)));
    // Still the right geometry at the grid's resolution.
    CHECK(r.best.a == Approx(kCarA).margin(0.25 + 1e-9));
    CHECK(r.best.b == Approx(kCarB).margin(0.25 + 1e-9));
}

TEST_CASE("MRCLAM calibration: range-noise growth and bearing noise and odometry delay",
          "[calibration][mrclam]")
{
    const MrclamExcerpt excerpt = writeMrclam("calib_mrclam");
    const std::string& dir = excerpt.dir;
    const MrclamCalibration r = calibrateMrclam(mrclamOptions(dir));
    REQUIRE(r.counts.size() == 1);
    CHECK(r.counts[0].landmark == excerpt.landmarkRows);
    CHECK(excerpt.landmarkRows > 14 * kMeasurementTimes);
    CHECK(r.counts[0].robots == 1);
    CHECK(r.counts[0].unknown == 1);
    CHECK(r.counts[0].outsideSpan == 0);
    CHECK(r.rangeAll.residual.count == excerpt.landmarkRows);

    // sigma_r = a + b r from the 1 m bins, within 4 standard errors of the sample.
    for (const auto& b : r.fine) REQUIRE(b.residual.count > 1000);
    const auto [seA, seB] = lineStandardErrors(r.fine);
    INFO("a " << r.sigma_r_a_m << " m (se " << seA << "), b " << r.sigma_r_b << " (se " << seB
              << ")");
    CHECK(r.sigma_r_a_m == Approx(kSigmaR0).margin(4 * seA));
    CHECK(r.sigma_r_b == Approx(kSigmaR1).margin(4 * seB));
    const size_t n = r.bearing.count;
    CHECK(r.bearing.robust_sigma ==
          Approx(kSigmaBearing).margin(4 * kSigmaBearing * madStandardError(n)));
    CHECK(r.bearing.median == Approx(0).margin(4 * 1.25 * kSigmaBearing / std::sqrt(n)));
    CHECK(r.beyond5 < 1e-3);  // Gaussian: 6e-7
    // Normalized Gaussian residuals: the likelihood prefers many degrees of freedom.
    CHECK(r.best_dof >= 20);

    // One step per measurement time; the odometry is kDelay late.
    CHECK(r.motion.steps == kMeasurementTimes - 1);
    CHECK(r.motionShort.steps == kMeasurementTimes - 1);
    size_t best = 0;
    for (size_t i = 0; i < r.delays.size(); i++)
        if (r.delays[i].all.stddev < r.delays[best].all.stddev) best = i;
    CHECK(r.delays[best].delay_s == Approx(kDelay));
    CHECK(r.delays[best].all.stddev < 1e-4);  // Vicon's linear interpolation only
    CHECK(r.delays.front().all.stddev > 5e-4);
    CHECK(r.delaySteps > kMeasurementTimes - 20);

    // At the right delay the odometry is exact: the fit runs into its floor.
    MrclamCalibrationOptions o = mrclamOptions(dir);
    o.odometry_delay_s = kDelay;
    o.delays_s = {kDelay};
    const MrclamCalibration exact = calibrateMrclam(o);
    CHECK(exact.motion.model.minStdXY < 1e-4);
    CHECK(exact.motion.model.minStdPHI < 1e-4);

    // The excerpt's errors are drawn independently: the lag correlation is 0 within 4
    // standard errors (1 / sqrt(pairs)); every measurement has its residual.
    REQUIRE(r.residuals.size() == excerpt.landmarkRows);
    REQUIRE(r.lag_pairs > 100);
    CHECK(std::abs(r.range_lag_correlation) < 4 / std::sqrt(double(r.lag_pairs)));
    CHECK(std::abs(r.bearing_lag_correlation) < 4 / std::sqrt(double(r.lag_pairs)));

    std::string out, err;
    const std::string csv = dir + "/residuals.csv";
    REQUIRE(cli({"calibrate", "mrclam", "--dir", dir, "--robots", "1", "--residuals", csv}, out,
                err) == 0);
    CHECK(out == toMarkdown(r));
    std::ifstream f(csv);
    std::string line;
    size_t lines = 0;
    while (std::getline(f, line)) lines++;
    CHECK(lines == excerpt.landmarkRows + 1);  // a header, then one row each
}

TEST_CASE("Calibration: bad kinds or options or folders or files are one-line errors",
          "[calibration]")
{
    std::string out, err;
    CHECK(cli({"calibrate", "kitti", "--dir", "x"}, out, err) == 1);
    CHECK(oneLine(err));
    CHECK(contains(err, "give victoria-park or mrclam"));
    CHECK(cli({"calibrate"}, out, err) == 1);
    CHECK(oneLine(err));

    const std::string missing = test::tempDir("calib_missing") + "/absent";
    CHECK(cli({"calibrate", "victoria-park", "--dir", missing}, out, err) == 1);
    CHECK(oneLine(err));
    CHECK(contains(err, missing + ": no such folder"));
    CHECK(cli({"calibrate", "mrclam", "--dir", missing}, out, err) == 1);
    CHECK(contains(err, missing + ": no such folder"));
    CHECK(cli({"calibrate", "mrclam"}, out, err) == 1);  // no --dir
    CHECK(oneLine(err));
    CHECK(contains(err, "required arguments missing"));

    for (const std::string robots : {"0..5", "3..2", "1,x", "6", ""})
    {
        INFO("--robots '" << robots << "'");
        CHECK(cli({"calibrate", "mrclam", "--dir", missing, "--robots", robots}, out, err) == 1);
        CHECK(oneLine(err));
        CHECK(contains(err, "--robots"));
    }
    CHECK(cli({"calibrate", "victoria-park", "--dir", missing, "--robots", "1"}, out, err) == 1);
    CHECK(contains(err, "only for calibrate mrclam"));

    MrclamCalibrationOptions bad;
    bad.dir = test::tempDir("calib_bad_options");
    bad.robots = {1, 1};
    CHECK_THROWS_AS(calibrateMrclam(bad), std::invalid_argument);
    VictoriaParkCalibrationOptions badVp;
    badVp.dir = bad.dir;
    badVp.grid_step_m = 0;
    CHECK_THROWS_AS(calibrateVictoriaPark(badVp), std::invalid_argument);

    // A missing file and a corrupt row name the file (and the line).
    const std::string vp = writeVictoriaPark("calib_vp_corrupt", 0, 0);
    std::filesystem::remove(vp + "/gps.csv");
    try
    {
        calibrateVictoriaPark(vpOptions(vp));
        FAIL("no error");
    }
    catch (const std::runtime_error& e)
    {
        CHECK(std::string(e.what()) == vp + "/gps.csv: no such file");
    }
    std::ofstream(vp + "/tree_detections.csv", std::ios::app) << "2000,999.0,nan,1.0,0.3\n";
    CHECK(cli({"calibrate", "victoria-park", "--dir", vp}, out, err) == 1);
    CHECK(oneLine(err));
    CHECK(contains(err, "tree_detections.csv:"));
    CHECK(contains(err, "'nan' is not a finite number"));

    const MrclamExcerpt corrupt = writeMrclam("calib_mrclam_corrupt");
    const std::string& mr = corrupt.dir;
    CHECK(cli({"calibrate", "mrclam", "--dir", mr, "--robots", "1..2"}, out, err) == 1);
    CHECK(oneLine(err));
    CHECK(contains(err, mr + "/Robot2_Odometry.dat: no such file"));
    std::ofstream(mr + "/Robot1_Measurement.dat", std::ios::app) << "1248444200.0 \t 107 \t 2.0\n";
    CHECK(cli({"calibrate", "mrclam", "--dir", mr, "--robots", "1"}, out, err) == 1);
    CHECK(oneLine(err));
    CHECK(contains(err, "Robot1_Measurement.dat:" + std::to_string(corrupt.rows + 1) +
                            ": expected 4 columns"));
}

TEST_CASE("Calibration real data: the prototype's figures", "[calibration][real-data]")
{
    if (!acslam::test::dataPresent(
            std::filesystem::exists(kVictoriaPark + "/odometry.csv") &&
                std::filesystem::exists(kMrclam6 + "/Robot1_Measurement.dat"),
            kVictoriaPark + " and " + kMrclam6))
        return;
    // Victoria Park: a few geometries only (the whole grid is the CLI's).
    VictoriaParkCalibrationOptions v;
    v.dir = kVictoriaPark;
    v.a_min_m = v.a_max_m = 4.0;
    v.b_min_m = v.b_max_m = 0.5;
    v.refine_half_width_m = 0;
    v.reference_geometries = {{"info.txt", 0.95, 0.5}, {"", 0.5, 0.5}, {"", 3.75, 0.5}, {"", 0, 0}};
    v.a = 0.95;  // the figures of the importer's doc comments
    v.b = 0.5;
    const VictoriaParkCalibration vp = calibrateVictoriaPark(v);
    REQUIRE(vp.grid.size() == 1);
    const double at40 = vp.grid[0].median_m;
    CHECK(at40 == Approx(0.186).margin(0.001));
    CHECK(vp.references[1].median_m == Approx(0.419).margin(0.001));
    CHECK(vp.references[2].median_m == Approx(0.189).margin(0.001));
    CHECK(vp.references[3].median_m == Approx(0.463).margin(0.001));
    CHECK(at40 < vp.references[0].median_m - 0.1);
    CHECK(vp.range_sigma_m == Approx(0.055).margin(0.002));
    CHECK(mrpt::RAD2DEG(vp.bearing_sigma_rad) == Approx(0.17).margin(0.01));
    REQUIRE(vp.gps.size() == 2);
    CHECK(vp.gps[0].ratio_median == Approx(0.998).margin(0.005));

    MrclamCalibrationOptions m;
    m.dir = kMrclam6;
    m.fine_bins_m = {1, 1.5, 2, 3, 4, 5, 6, 8};  // the prototype's bins
    const MrclamCalibration mr = calibrateMrclam(m);
    CHECK(mr.rangeAll.residual.count == 15383);
    CHECK(mr.rangeAll.residual.robust_sigma == Approx(0.131).margin(0.001));
    CHECK(mr.rangeAll.residual.stddev == Approx(0.184).margin(0.001));
    const std::vector<double> perBin{0.076, 0.063, 0.109, 0.155, 0.206, 0.135, 0.156};
    REQUIRE(mr.fine.size() == perBin.size());
    for (size_t k = 0; k < perBin.size(); k++)
    {
        INFO("bin " << mr.fine[k].lo << " - " << mr.fine[k].hi << " m");
        CHECK(mr.fine[k].residual.robust_sigma == Approx(perBin[k]).margin(0.001));
    }
    CHECK(mrpt::RAD2DEG(mr.bearing.robust_sigma) == Approx(0.48).margin(0.005));
    CHECK(mrpt::RAD2DEG(mr.bearing.stddev) == Approx(4.04).margin(0.005));
    CHECK(mr.beyond3 == Approx(0.062).margin(0.0005));
    CHECK(mr.beyond5 == Approx(0.010).margin(0.0005));
    CHECK(mr.beyond10 == Approx(0.0008).margin(0.00005));
    CHECK(mr.motion.steps == 10577);
    // Range errors of one landmark persist from one measurement to the next.
    CHECK(mr.lag_pairs == 12639);
    CHECK(mr.range_lag_correlation == Approx(0.956).margin(0.001));
    for (const auto& d : mr.delays)
        if (d.delay_s != Approx(0.2)) CHECK(d.all.stddev > mr.delays[4].all.stddev);
}
