// SPDX-License-Identifier: BSD-3-Clause
/** @file test_importers.cpp
 * @brief Victoria Park and MRCLAM importers: odometry integration against closed forms, barcode
 * mapping and filtering, errors naming file and line, and the real datasets when present.
 */
#include <acslam/data/Importers.h>
#include <acslam/data/RawlogReader.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/poses/CPosePDF.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "data/detail/mrclam_files.h"  // private: the MRCLAM readers (libacslam/src)
#include "test_common.h"

using namespace acslam;
using acslam::test::contains;
using mrpt::obs::CObservationBearingRange;

namespace
{
const std::string kVictoriaPark = acslam::test::sharedDatasets() + "/victoria-park";
const std::string kMrclam6 = acslam::test::sharedDatasets() + "/utias-mrclam/dataset6";

/** A fresh, empty folder under the system's temporary directory. */
std::string freshDir(const std::string& name)
{
    const auto d = std::filesystem::temp_directory_path() /
                   ("acslam_importers_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
}

void writeText(const std::string& path, const std::string& text)
{
    std::ofstream(path) << text;
}

std::string fmt(const char* f, double a, double b, double c)
{
    char buf[128];
    std::snprintf(buf, sizeof(buf), f, a, b, c);
    return buf;
}

TPose2D meanOf(const DatasetStep& s)
{
    const auto move = s.action->getBestMovementEstimation();
    REQUIRE(move);
    const auto m = move->poseChange->getMeanVal();
    return {m.x(), m.y(), m.phi()};
}

/** Composition of every step's odometry mean up to each step (step 0 -> its own increment). */
std::vector<TPose2D> integrated(const Dataset& d)
{
    std::vector<TPose2D> out;
    TPose2D p{0, 0, 0};
    for (const auto& s : d.steps) out.push_back(p = compose(p, meanOf(s)));
    return out;
}

const CObservationBearingRange& observationOf(const DatasetStep& s)
{
    const auto o = s.frame->getObservationByClass<CObservationBearingRange>();
    REQUIRE(o);
    return *o;
}

void checkPose(const TPose2D& got, const TPose2D& want, double tol)
{
    INFO("got " << got.x << " " << got.y << " " << got.phi << ", want " << want.x << " " << want.y
                << " " << want.phi);
    CHECK(got.x == Approx(want.x).margin(tol));
    CHECK(got.y == Approx(want.y).margin(tol));
    CHECK(wrapAngle(got.phi - want.phi) == Approx(0).margin(tol));
}

// ------------------------------------------------------------------ Victoria Park excerpts
/** odometry.csv with constant (speed, steering) every 25 ms over [t0, t1]. */
void writeCarOdometry(const std::string& dir, double t0, double t1, double speed, double steer)
{
    std::string s = "time_s,speed_mps,steering_rad\n";
    for (int k = 0; t0 + 0.025 * k <= t1 + 1e-9; k++)
        s += fmt("%.6f,%.6f,%.6f\n", t0 + 0.025 * k, speed, steer);
    writeText(dir + "/odometry.csv", s);
}

/** tree_detections.csv: one detection (range 10 m, diameter 0.4 m, ahead) per listed scan. */
void writeScans(const std::string& dir, const std::vector<std::pair<int, double>>& scans)
{
    std::string s = "scan_index,time_s,range_m,bearing_laser_rad_0_to_pi,diameter_m\n";
    for (const auto& [index, time] : scans)
        s += std::to_string(index) + fmt(",%.6f,%.6f,%.6f", time, 10.0, M_PI / 2) + ",0.4\n";
    writeText(dir + "/tree_detections.csv", s);
}

VictoriaParkImportOptions vpOptions(const std::string& dir)
{
    VictoriaParkImportOptions o;
    o.dir = dir;
    o.references = false;
    return o;
}

/** The laser pose ODE of Guivant & Nebot, integrated by RK4 with 0.1 ms steps. */
TPose2D laserOde(double ve, double steer, double t, const VictoriaParkImportOptions& o)
{
    const double vc = ve / (1 - std::tan(steer) * o.H / o.L);
    const double w = vc / o.L * std::tan(steer);
    const auto f = [&](const Vector3& s)
    {
        const double phi = s[2];
        return Vector3(vc * std::cos(phi) - w * (o.a * std::sin(phi) + o.b * std::cos(phi)),
                       vc * std::sin(phi) + w * (o.a * std::cos(phi) - o.b * std::sin(phi)), w);
    };
    Vector3 s = Vector3::Zero();
    const int n = static_cast<int>(std::ceil(t / 1e-4));
    const double h = t / n;
    for (int i = 0; i < n; i++)
    {
        const Vector3 k1 = f(s), k2 = f(s + h / 2 * k1), k3 = f(s + h / 2 * k2), k4 = f(s + h * k3);
        s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return {s[0], s[1], s[2]};
}

// ------------------------------------------------------------------ MRCLAM excerpts
constexpr double kT0 = 1248444000.0;   //!< epoch seconds, as in the real files
const TPose2D kStart{1.0, -2.0, 0.5};  //!< world pose at kT0
constexpr double kV = 0.2, kW = 0.3;   //!< [m/s], [rad/s]

/** Exact unicycle pose after t from the origin. */
TPose2D arc(double v, double w, double t)
{
    return {v / w * std::sin(w * t), v / w * (1 - std::cos(w * t)), w * t};
}

const char* kBarcodes =
    "# Subject #    Barcode #\n  1 \t   5\n  2 \t  14\n  6 \t  63\n  7 \t  81\n";
const char* kLandmarks =
    "# Subject #    x [m]    y [m]    x std-dev [m]    y std-dev [m]\n"
    "  6 \t 3.0 \t 1.0 \t 0.0001 \t 0.0001\n  7 \t -1.0 \t 2.0 \t 0.0001 \t 0.0001\n";
/** Lines 5..: before the span, a landmark (63) and a robot (14) together, a landmark (81), an
 * unknown barcode (43, line 9), a landmark, after the span. */
const char* kMeasurements =
    "# UTIAS Multi-Robot Cooperative Localization and Mapping Dataset\n"
    "# produced by the acslam tests\n"
    "# Measurement Data Fomat:\n"
    "# Time [s]    Subject #    range [m]    bearing [rad]\n"
    "1248443999.800 \t 63 \t 2.000 \t 0.100\n"
    "1248444000.105 \t 63 \t 2.500 \t 0.200\n"
    "1248444000.105 \t 14 \t 1.500 \t -0.300\n"
    "1248444001.234 \t 81 \t 3.000 \t -0.100\n"
    "1248444002.500 \t 43 \t 3.300 \t -0.250\n"
    "1248444002.900 \t 63 \t 2.200 \t 0.050\n"
    "1248444003.200 \t 81 \t 2.900 \t 0.000\n";
const std::vector<double> kStepTimes{kT0 + 0.105, kT0 + 1.234, kT0 + 2.5, kT0 + 2.9};

/** Robot 1 of a small MRCLAM folder: odometry (v, w) at 100 Hz over [kT0, kT0 + 3], Vicon at
 * 60 Hz on the same arc over [kT0 - 0.5, kT0 + 3.5]. */
std::string writeMrclam(const std::string& name, const char* measurements = kMeasurements)
{
    const std::string dir = freshDir(name);
    writeText(dir + "/Barcodes.dat", kBarcodes);
    writeText(dir + "/Landmark_Groundtruth.dat", kLandmarks);
    std::string odo = "# Time [s]    forward velocity [m/s]    angular velocity[rad/s]\n";
    for (int k = 0; k <= 300; k++) odo += fmt("%.3f \t %.3f \t %.3f\n", kT0 + 0.01 * k, kV, kW);
    writeText(dir + "/Robot1_Odometry.dat", odo);
    std::string gt = "# Time [s]    x [m]    y [m]    orientation [rad]\n";
    for (int k = -30; k <= 210; k++)
    {
        const double t = k / 60.0;
        const TPose2D p = compose(kStart, arc(kV, kW, t));
        gt += fmt("%.6f \t %.9f \t %.9f", kT0 + t, p.x, p.y) + fmt(" \t %.9f\n", p.phi, 0, 0);
    }
    writeText(dir + "/Robot1_Groundtruth.dat", gt);
    writeText(dir + "/Robot1_Measurement.dat", measurements);
    return dir;
}

MrclamImportOptions mrclamOptions(const std::string& dir)
{
    MrclamImportOptions o;
    o.dir = dir;
    return o;
}

/** Distinct times of the rows of a MRCLAM measurement file. */
std::set<double> distinctTimes(const std::string& path)
{
    std::ifstream f(path);
    std::set<double> out;
    std::string line;
    while (std::getline(f, line))
    {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ss(line);
        double t;
        if (ss >> t) out.insert(t);
    }
    return out;
}
}  // namespace

TEST_CASE("Victoria Park import: a straight drive is a line at the wheel speed",
          "[importers][victoria-park]")
{
    const std::string dir = freshDir("vp_straight");
    writeCarOdometry(dir, 1.0, 3.0, 2.0, 0.0);
    // Scan 0 precedes the odometry; scan 2 has no detection (time interpolated: 2.0 s).
    writeScans(dir, {{0, 0.5}, {1, 1.5}, {3, 2.5}});
    const VictoriaParkImport vp = importVictoriaPark(vpOptions(dir));
    const Dataset& d = vp.dataset;
    REQUIRE(d.steps.size() == 4);
    CHECK(vp.scans == 4);
    CHECK(vp.scansWithoutDetections == 1);
    CHECK(vp.detections == 3);
    CHECK(d.truePath.empty());
    CHECK(d.landmarks.empty());
    CHECK(d.references.empty());
    const std::vector<double> times{0.5, 1.5, 2.0, 2.5};
    const std::vector<double> dx{0.0, 1.0, 1.0, 1.0};  // no motion before the first sample
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        INFO("step " << k);
        CHECK(d.steps[k].time == Approx(times[k]).margin(1e-12));
        checkPose(meanOf(d.steps[k]), {dx[k], 0, 0}, 1e-9);
        const auto& o = observationOf(d.steps[k]);
        CHECK(o.timestamp == mrpt::Clock::fromDouble(times[k]));
        CHECK(d.steps[k].action->getBestMovementEstimation()->timestamp ==
              mrpt::Clock::fromDouble(times[k]));
        CHECK(o.sensedData.size() == (k == 2 ? 0u : 1u));
    }
    const auto& o = observationOf(d.steps[1]);
    REQUIRE(o.sensedData.size() == 1);
    CHECK(o.sensedData[0].range == Approx(10.2f));  // to the trunk centre: range + diameter / 2
    CHECK(o.sensedData[0].yaw == Approx(0.0f).margin(1e-6));  // pi/2 (ahead) -> 0
    CHECK(o.sensedData[0].landmarkID == -1);
    CHECK(o.fieldOfView_yaw == Approx(M_PI));
    CHECK(o.maxSensorDistance == Approx(80.0f));
    CHECK(o.sensor_std_range == Approx(0.5f));
    CHECK(o.sensor_std_yaw == Approx(mrpt::DEG2RAD(1.0f)));
    CHECK(o.sensorLocationOnRobot.norm() == 0.0);
    const auto move = d.steps[1].action->getBestMovementEstimation();
    CHECK(move->motionModelConfiguration.modelSelection ==
          mrpt::obs::CActionRobotMovement2D::mmGaussian);
    CHECK(move->motionModelConfiguration.gaussianModel.a1 ==
          victoriaParkMotionModel().gaussianModel.a1);
}

TEST_CASE("Victoria Park import: constant steering moves the laser on the model's circle",
          "[importers][victoria-park]")
{
    const std::string dir = freshDir("vp_turn");
    const double ve = 3.0, steer = 0.2;
    writeCarOdometry(dir, 0.0, 4.0, ve, steer);
    // Scan times between odometry samples: integration stops part-way through a sample.
    const std::vector<double> times{0.0, 0.7123, 1.9001, 3.1117};
    writeScans(dir, {{0, times[0]}, {1, times[1]}, {2, times[2]}, {3, times[3]}});
    const auto opts = vpOptions(dir);
    const VictoriaParkImport vp = importVictoriaPark(opts);
    REQUIRE(vp.dataset.steps.size() == 4);
    const auto path = integrated(vp.dataset);

    // Closed form: the rear axle centre turns about the centre of rotation (0, R) of its initial
    // frame at rate w; the laser, at (a, b) on the axle, stays at distance sqrt(a^2 + (R-b)^2).
    const double vc = ve / (1 - std::tan(steer) * opts.H / opts.L);
    const double R = opts.L / std::tan(steer), w = vc / R;
    for (size_t k = 0; k < times.size(); k++)
    {
        INFO("step " << k);
        const double th = w * (times[k] - times[0]);
        const Vector2 laserInAxle0 = Vector2(R * std::sin(th), R * (1 - std::cos(th))) +
                                     Eigen::Rotation2Dd(th) * Vector2(opts.a, opts.b);
        const TPose2D want{laserInAxle0.x() - opts.a, laserInAxle0.y() - opts.b, th};
        checkPose(path[k], want, 1e-9);
        const Vector2 fromCentre = Vector2(path[k].x + opts.a, path[k].y + opts.b - R);
        CHECK(fromCentre.norm() == Approx(std::hypot(opts.a, R - opts.b)).epsilon(1e-12));
        // And the ODE of the model as stated (laser pose, heading phi), integrated numerically.
        checkPose(path[k], laserOde(ve, steer, times[k] - times[0], opts), 1e-7);
    }
}

TEST_CASE("Victoria Park import: references from GPS and iSAM2 files", "[importers][victoria-park]")
{
    const std::string dir = freshDir("vp_refs");
    writeCarOdometry(dir, 0.0, 1.0, 1.0, 0.0);
    writeScans(dir, {{0, 0.1}, {1, 0.3}});
    writeText(dir + "/gps.csv", "time_s,x_Lo_m,y_La_m\n0.05,-67.6,-41.7\n0.25,-67.5,-41.8\n");
    writeText(dir + "/isam2_reference_poses.txt", "0 0 0\n0.1 0 0.01\n0.2 0.01 0.02\n");
    writeText(dir + "/isam2_reference_landmarks.txt", "11.5 -3.2\n15.7 4.6\n");
    auto opts = vpOptions(dir);
    opts.references = true;
    const VictoriaParkImport vp = importVictoriaPark(opts);
    REQUIRE(vp.dataset.references.size() == 1);
    CHECK(vp.dataset.references[0].first == "gps");
    const auto& gps = vp.dataset.references[0].second;
    REQUIRE(gps.size() == 2);
    CHECK(gps[1].time == 0.25);
    checkPose(gps[1].pose, {-67.5, -41.8, 0}, 1e-12);
    REQUIRE(vp.isam2Poses.size() == 3);
    checkPose(vp.isam2Poses[2], {0.2, 0.01, 0.02}, 1e-12);
    REQUIRE(vp.isam2Landmarks.size() == 2);
    CHECK(vp.isam2Landmarks[1].id == 1);
    CHECK(vp.isam2Landmarks[1].x == 15.7);
}

TEST_CASE("MRCLAM import: constant v and w integrate to an arc, Vicon in the first frame",
          "[importers][mrclam]")
{
    const MrclamImport mr = importMrclam(mrclamOptions(writeMrclam("mrclam_arc")));
    const Dataset& d = mr.dataset;
    // Linear interpolation between 60 Hz Vicon samples cuts the arc's chord: v w dt^2 / 8 = 2e-6 m.
    const double kChord = 1e-5;
    REQUIRE(d.steps.size() == kStepTimes.size());
    CHECK(mr.measurementsOutsideSpan == 2);
    checkPose(meanOf(d.steps[0]), {0, 0, 0}, 0);
    const auto path = integrated(d);
    REQUIRE(d.truePath.size() == d.steps.size());
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        INFO("step " << k);
        CHECK(d.steps[k].time == Approx(kStepTimes[k]).margin(1e-6));
        CHECK(observationOf(d.steps[k]).timestamp == mrpt::Clock::fromDouble(kStepTimes[k]));
        const TPose2D want = arc(kV, kW, kStepTimes[k] - kStepTimes[0]);
        checkPose(path[k], want, 1e-6);
        checkPose(d.truePath[k], want, kChord);
    }
    checkPose(d.truePath[0], {0, 0, 0}, 1e-12);
    const TPose2D origin = compose(kStart, arc(kV, kW, 0.105));
    checkPose(mr.origin, origin, kChord);
    // Landmarks: world (3, 1) and (-1, 2) seen from the first step's true pose.
    REQUIRE(d.landmarks.size() == 2);
    for (const auto& [id, x, y] : {std::tuple{6, 3.0, 1.0}, std::tuple{7, -1.0, 2.0}})
    {
        const auto& l = d.landmarks[id - 6];
        CHECK(l.id == id);
        const double c = std::cos(origin.phi), s = std::sin(origin.phi);
        CHECK(l.x == Approx(c * (x - origin.x) + s * (y - origin.y)).margin(kChord));
        CHECK(l.y == Approx(-s * (x - origin.x) + c * (y - origin.y)).margin(kChord));
    }
    // The Vicon reference: every sample inside the steps' span, same frame.
    REQUIRE(d.references.size() == 1);
    CHECK(d.references[0].first == "vicon");
    const auto& vicon = d.references[0].second;
    REQUIRE(!vicon.empty());
    CHECK(vicon.front().time >= kStepTimes.front());
    CHECK(vicon.back().time <= kStepTimes.back());
    for (const auto& p : vicon) checkPose(p.pose, arc(kV, kW, p.time - kStepTimes[0]), kChord);
    const auto move = d.steps[1].action->getBestMovementEstimation();
    CHECK(move->motionModelConfiguration.gaussianModel.a4 == mrclamMotionModel().gaussianModel.a4);
}

TEST_CASE("MRCLAM readers: the Vicon yaw wrapped for the import, unwrapped for the calibration",
          "[importers][mrclam]")
{
    // Yaw 4 rad (beyond pi), then -2 and -1 rad: each step turns +0.28 and +1 rad the short way.
    const std::string path = freshDir("mrclam_yaw") + "/Robot1_Groundtruth.dat";
    writeText(path,
              "# Time [s]    x [m]    y [m]    orientation [rad]\n"
              "10.0 \t 1.0 \t 2.0 \t 4.0\n"
              "10.5 \t 1.5 \t 2.5 \t -2.0\n"
              "11.0 \t 2.0 \t 3.0 \t -1.0\n");
    const auto wrapped = detail::readMrclamGroundtruth(path, detail::MrclamYaw::Wrapped);
    const auto unwrapped = detail::readMrclamGroundtruth(path, detail::MrclamYaw::Unwrapped);
    REQUIRE(wrapped.size() == 3);
    REQUIRE(unwrapped.size() == 3);
    for (size_t k = 0; k < 3; k++)
    {
        INFO("row " << k);
        CHECK(wrapped[k].time == unwrapped[k].time);
        CHECK(wrapped[k].pose.x == unwrapped[k].pose.x);
        CHECK(wrapped[k].pose.y == unwrapped[k].pose.y);
    }
    CHECK(wrapped[0].time == 10.0);
    CHECK(wrapped[2].pose.x == 2.0);
    // Wrapped (the import): each yaw on its own into (-pi, pi].
    CHECK(wrapped[0].pose.phi == Approx(4.0 - 2 * M_PI).margin(1e-12));
    CHECK(wrapped[1].pose.phi == Approx(-2.0).margin(1e-12));
    CHECK(wrapped[2].pose.phi == Approx(-1.0).margin(1e-12));
    // Unwrapped (the calibration): the first as in the file, then continuous, past 2 pi.
    CHECK(unwrapped[0].pose.phi == Approx(4.0).margin(1e-12));
    CHECK(unwrapped[1].pose.phi == Approx(2 * M_PI - 2.0).margin(1e-12));
    CHECK(unwrapped[2].pose.phi == Approx(2 * M_PI - 1.0).margin(1e-12));
}

TEST_CASE("MRCLAM import: max_step_interval_s fills long gaps with odometry-only steps",
          "[importers][mrclam]")
{
    auto opts = mrclamOptions(writeMrclam("mrclam_fill"));
    const MrclamImport plain = importMrclam(opts);
    opts.max_step_interval_s = 0.03;
    const MrclamImport filled = importMrclam(opts);
    const auto& d = filled.dataset;
    REQUIRE(d.steps.size() == plain.dataset.steps.size() + filled.odometryOnlySteps);
    CHECK(filled.odometryOnlySteps > 0);
    size_t measurements = 0;
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        if (k > 0) CHECK(d.steps[k].time - d.steps[k - 1].time <= 0.03 + 1e-9);
        measurements += observationOf(d.steps[k]).sensedData.size();
    }
    CHECK(measurements == filled.landmarkMeasurements);
    // The same motion, in smaller pieces: the end of the integrated path does not change.
    checkPose(integrated(d).back(), integrated(plain.dataset).back(), 1e-9);
    checkPose(d.truePath.back(), plain.dataset.truePath.back(), 1e-12);
}

TEST_CASE("MRCLAM import: barcodes map to subjects, robots and unknown barcodes are filtered",
          "[importers][mrclam]")
{
    const std::string dir = writeMrclam("mrclam_barcodes");
    auto opts = mrclamOptions(dir);
    const auto ids = [](const MrclamImport& mr, size_t step)
    {
        std::vector<int> out;
        for (const auto& m : observationOf(mr.dataset.steps.at(step)).sensedData)
            out.push_back(m.landmarkID);
        return out;
    };
    SECTION("default: landmarks keep their subject, robots and unknown barcodes are dropped")
    {
        const MrclamImport mr = importMrclam(opts);
        CHECK(ids(mr, 0) == std::vector<int>{6});  // barcode 63; robot barcode 14 dropped
        CHECK(ids(mr, 1) == std::vector<int>{7});  // barcode 81
        CHECK(ids(mr, 2).empty());                 // barcode 43: unknown, the step stays
        CHECK(ids(mr, 3) == std::vector<int>{6});
        CHECK(mr.landmarkMeasurements == 3);
        CHECK(mr.robotMeasurements == 1);
        CHECK(mr.unknownBarcodes == 1);
        REQUIRE(mr.warnings.size() == 1);
        CHECK(contains(mr.warnings[0], "Robot1_Measurement.dat:9: barcode 43 is not in"));
        CHECK(contains(mr.warnings[0], "(dropped)"));
        const auto& z = observationOf(mr.dataset.steps[0]).sensedData[0];
        CHECK(z.range == Approx(2.5f));
        CHECK(z.yaw == Approx(0.2f));
        const auto& o = observationOf(mr.dataset.steps[0]);
        CHECK(o.sensor_std_range == Approx(0.17f));
        CHECK(o.fieldOfView_yaw == Approx(1.2f));
        CHECK(o.maxSensorDistance == Approx(9.0f));
    }
    SECTION("robots_as_clutter keeps robots with landmarkID -1")
    {
        opts.robots_as_clutter = true;
        CHECK(ids(importMrclam(opts), 0) == std::vector<int>{6, -1});
    }
    SECTION("hide_ids gives -1 to landmarks too")
    {
        opts.hide_ids = true;
        opts.robots_as_clutter = true;
        CHECK(ids(importMrclam(opts), 0) == std::vector<int>{-1, -1});
        CHECK(ids(importMrclam(opts), 1) == std::vector<int>{-1});
    }
    SECTION("unknown barcodes as clutter")
    {
        opts.unknown_barcodes = UnknownBarcodePolicy::Clutter;
        const MrclamImport mr = importMrclam(opts);
        CHECK(ids(mr, 2) == std::vector<int>{-1});
        REQUIRE(mr.warnings.size() == 1);
        CHECK(contains(mr.warnings[0], "(kept as clutter)"));
    }
    SECTION("unknown barcodes as errors")
    {
        opts.unknown_barcodes = UnknownBarcodePolicy::Error;
        REQUIRE_THROWS_WITH(importMrclam(opts),
                            Catch::Contains("Robot1_Measurement.dat:9: barcode 43 is not in") &&
                                Catch::Contains("Barcodes.dat"));
    }
    SECTION("measurements beyond the sensor's limits are dropped and counted")
    {
        opts.max_range_m = 2.6;        // drops the 3.0 m measurement
        opts.field_of_view_rad = 0.3;  // drops bearing 0.2
        const MrclamImport mr = importMrclam(opts);
        CHECK(ids(mr, 0).empty());
        CHECK(ids(mr, 1).empty());
        CHECK(ids(mr, 3) == std::vector<int>{6});
        CHECK(mr.outsideSensorLimits == 2);
    }
}

TEST_CASE("Importers: bad input gives errors naming the file and the line",
          "[importers][bad-input]")
{
    SECTION("Victoria Park: missing file")
    {
        const std::string dir = freshDir("bad_vp_missing");
        writeScans(dir, {{0, 0.1}});
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains(dir + "/odometry.csv: no such file"));
        auto opts = vpOptions(dir);
        opts.references = true;
        writeCarOdometry(dir, 0.0, 1.0, 1.0, 0.0);
        REQUIRE_THROWS_WITH(importVictoriaPark(opts), Catch::Contains("gps.csv: no such file"));
    }
    SECTION("Victoria Park: missing column in the header or in a row")
    {
        const std::string dir = freshDir("bad_vp_columns");
        writeCarOdometry(dir, 0.0, 1.0, 1.0, 0.0);
        writeText(dir + "/tree_detections.csv", "scan_index,time_s,range_m,bearing\n0,0.1,5,1\n");
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:1: header has 4 columns") &&
                                Catch::Contains("expected 5"));
        writeText(dir + "/tree_detections.csv",
                  "scan_index,time_s,range_m,bearing_laser_rad_0_to_pi,diameter_m\n"
                  "0,0.1,5,1,0.2\n1,0.3,5,1\n");
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:3: expected 5 columns"));
        writeText(dir + "/tree_detections.csv", "0,0.1,5,1,0.2\n1,0.3,5,1,0.2\n");
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:1: expected a header line"));
        writeText(dir + "/tree_detections.csv",
                  "scan_index,time_s,range_m,bearing_laser_rad_0_to_pi,diameter_m\n"
                  "0,0.1,5,1,0.2,7\n");
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:2: expected 5 columns") &&
                                Catch::Contains("found 6"));
    }
    SECTION("Victoria Park: non-finite value")
    {
        const std::string dir = freshDir("bad_vp_nan");
        writeText(dir + "/odometry.csv", "time_s,speed_mps,steering_rad\n0,1,0\n0.025,nan,0\n");
        writeScans(dir, {{0, 0.1}});
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("odometry.csv:3: 'nan' is not a finite number"));
    }
    SECTION("Victoria Park: timestamps that go backwards")
    {
        const std::string dir = freshDir("bad_vp_time");
        writeText(dir + "/odometry.csv",
                  "time_s,speed_mps,steering_rad\n0,1,0\n0.05,1,0\n0.025,1,0\n");
        writeScans(dir, {{0, 0.1}});
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("odometry.csv:4: time 0.025 goes backwards"));
        writeCarOdometry(dir, 0.0, 1.0, 1.0, 0.0);
        writeScans(dir, {{0, 0.3}, {1, 0.2}});
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:3: time 0.2 does not increase"));
        writeScans(dir, {{1, 0.1}, {0, 0.2}});
        REQUIRE_THROWS_WITH(importVictoriaPark(vpOptions(dir)),
                            Catch::Contains("tree_detections.csv:3: scan index 0 after 1"));
    }
    SECTION("MRCLAM: missing file")
    {
        const std::string dir = writeMrclam("bad_mrclam_missing");
        std::filesystem::remove(dir + "/Robot1_Groundtruth.dat");
        REQUIRE_THROWS_WITH(importMrclam(mrclamOptions(dir)),
                            Catch::Contains(dir + "/Robot1_Groundtruth.dat: no such file"));
        auto opts = mrclamOptions(dir);
        opts.robot = 2;
        REQUIRE_THROWS_WITH(importMrclam(opts), Catch::Contains("Robot2_Odometry.dat: no such"));
    }
    SECTION("MRCLAM: missing column")
    {
        const std::string dir = writeMrclam("bad_mrclam_column",
                                            "# Time Subject range bearing\n"
                                            "1248444000.105 \t 63 \t 2.500 \t 0.200\n"
                                            "1248444000.205 \t 63 \t 2.500\n");
        REQUIRE_THROWS_WITH(importMrclam(mrclamOptions(dir)),
                            Catch::Contains("Robot1_Measurement.dat:3: expected 4 columns") &&
                                Catch::Contains("found 3"));
    }
    SECTION("MRCLAM: timestamps that go backwards or repeat")
    {
        const std::string dir = writeMrclam("bad_mrclam_time",
                                            "# Time Subject range bearing\n"
                                            "1248444000.205 \t 63 \t 2.500 \t 0.200\n"
                                            "1248444000.105 \t 63 \t 2.500 \t 0.200\n");
        REQUIRE_THROWS_WITH(
            importMrclam(mrclamOptions(dir)),
            Catch::Contains("Robot1_Measurement.dat:3: time") && Catch::Contains("goes backwards"));
        writeText(dir + "/Robot1_Groundtruth.dat",
                  "# Time x y theta\n1248444000.0 0 0 0\n1248444000.5 0 0 0\n"
                  "1248444000.5 0 0 0\n");
        REQUIRE_THROWS_WITH(importMrclam(mrclamOptions(dir)),
                            Catch::Contains("Robot1_Groundtruth.dat:4: time") &&
                                Catch::Contains("does not increase"));
    }
    SECTION("MRCLAM: non-finite value and a non-integer barcode")
    {
        const std::string dir = writeMrclam("bad_mrclam_nan",
                                            "# Time Subject range bearing\n"
                                            "1248444000.105 \t 63 \t inf \t 0.200\n");
        REQUIRE_THROWS_WITH(importMrclam(mrclamOptions(dir)),
                            Catch::Contains("Robot1_Measurement.dat:2: 'inf' is not a finite"));
        writeText(dir + "/Robot1_Measurement.dat", "1248444000.105 \t 63.5 \t 2.5 \t 0.2\n");
        REQUIRE_THROWS_WITH(importMrclam(mrclamOptions(dir)),
                            Catch::Contains("Robot1_Measurement.dat:1: barcode 63.5 is not an "
                                            "integer"));
    }
    SECTION("MRCLAM: unknown barcode when asked to fail, robot outside 1..5")
    {
        auto opts = mrclamOptions(writeMrclam("bad_mrclam_barcode"));
        opts.unknown_barcodes = UnknownBarcodePolicy::Error;
        REQUIRE_THROWS_WITH(importMrclam(opts),
                            Catch::Contains("Robot1_Measurement.dat:9: barcode 43"));
        opts.robot = 6;
        REQUIRE_THROWS_AS(importMrclam(opts), std::invalid_argument);
        REQUIRE_THROWS_WITH(importMrclam(opts), Catch::Contains("robot 6 is not in 1..5"));
        opts.robot = 0;
        REQUIRE_THROWS_WITH(importMrclam(opts), Catch::Contains("robot 0 is not in 1..5"));
    }
}

TEST_CASE("Victoria Park real data: one step per scan index, rawlog round trip",
          "[importers][victoria-park][real-data]")
{
    if (!acslam::test::dataPresent(std::filesystem::exists(kVictoriaPark + "/odometry.csv"),
                                   kVictoriaPark))
        return;
    // Independent counts from the detections file.
    const auto rows = loadCsv(kVictoriaPark + "/tree_detections.csv", 5);
    std::set<long> indices;
    for (const auto& r : rows) indices.insert(static_cast<long>(r[0]));
    const size_t scans = static_cast<size_t>(*indices.rbegin() - *indices.begin() + 1);

    VictoriaParkImportOptions opts;
    opts.dir = kVictoriaPark;
    const VictoriaParkImport vp = importVictoriaPark(opts);
    const Dataset& d = vp.dataset;
    CHECK(scans == 7249);
    REQUIRE(d.steps.size() == scans);
    CHECK(vp.scansWithoutDetections == scans - indices.size());
    CHECK(vp.detections == rows.size());
    CHECK(vp.detectionsBeyondMaxRange == 0);
    CHECK(vp.maxRange < opts.max_range_m);
    size_t nonEmpty = 0;
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        nonEmpty += !observationOf(d.steps[k]).sensedData.empty();
        if (k > 0 && !(d.steps[k].time > d.steps[k - 1].time)) FAIL("step " << k << " time");
    }
    CHECK(nonEmpty == indices.size());
    CHECK(d.truePath.empty());
    CHECK(d.landmarks.empty());
    REQUIRE(d.references.size() == 1);
    CHECK(d.references[0].second.size() == loadCsv(kVictoriaPark + "/gps.csv", 3).size());
    CHECK(vp.isam2Poses.size() == 6968);
    CHECK(vp.isam2Landmarks.size() == 151);

    const std::string prefix = freshDir("vp_real") + "/victoria_park";
    writeDataset(d, prefix);
    const Rawlog log = readRawlog(prefix + ".rawlog");
    CHECK(log.layout == RawlogLayout::ActionFirst);
    CHECK(log.steps.size() == d.steps.size());
    CHECK(log.measurements == rows.size());
    CHECK(std::filesystem::exists(prefix + "_gps.tum"));
}

TEST_CASE("MRCLAM real data: robot 1 of dataset 6", "[importers][mrclam][real-data]")
{
    if (!acslam::test::dataPresent(std::filesystem::exists(kMrclam6 + "/Robot1_Measurement.dat"),
                                   kMrclam6))
        return;
    MrclamImportOptions opts;
    opts.dir = kMrclam6;
    const MrclamImport mr = importMrclam(opts);
    const Dataset& d = mr.dataset;
    // Every measurement of robot 1 lies inside the odometry and Vicon span.
    CHECK(mr.measurementsOutsideSpan == 0);
    CHECK(d.steps.size() == distinctTimes(kMrclam6 + "/Robot1_Measurement.dat").size());
    CHECK(d.steps.size() == 1234);
    REQUIRE(d.truePath.size() == d.steps.size());
    checkPose(d.truePath[0], {0, 0, 0}, 1e-12);
    REQUIRE(d.landmarks.size() == 15);
    for (size_t i = 0; i < d.landmarks.size(); i++) CHECK(d.landmarks[i].id == int64_t(i + 6));
    CHECK(mr.unknownBarcodes == 1);
    REQUIRE(mr.warnings.size() == 1);
    CHECK(contains(mr.warnings[0], "Robot1_Measurement.dat:1098: barcode 43"));

    // Measurements agree with Vicon and the survey: robust spread of the residuals.
    std::map<int64_t, TrueLandmark> byId;
    for (const auto& l : d.landmarks) byId[l.id] = l;
    std::vector<double> er, eb;
    for (size_t k = 0; k < d.steps.size(); k++)
        for (const auto& m : observationOf(d.steps[k]).sensedData)
        {
            const TrueLandmark& l = byId.at(m.landmarkID);
            const TPose2D& x = d.truePath[k];
            er.push_back(m.range - std::hypot(l.x - x.x, l.y - x.y));
            eb.push_back(wrapAngle(m.yaw - std::atan2(l.y - x.y, l.x - x.x) + x.phi));
        }
    REQUIRE(er.size() == mr.landmarkMeasurements);
    const auto robustSigma = [](std::vector<double> v)
    {
        std::sort(v.begin(), v.end());
        const double med = v[v.size() / 2];
        for (double& x : v) x = std::abs(x - med);
        std::sort(v.begin(), v.end());
        return 1.4826 * v[v.size() / 2];
    };
    CHECK(robustSigma(er) < 0.1);    // measured 0.079 m
    CHECK(robustSigma(eb) < 0.015);  // measured 0.011 rad

    const std::string prefix = freshDir("mrclam_real") + "/mrclam6_robot1";
    writeDataset(d, prefix);
    const Rawlog log = readRawlog(prefix + ".rawlog");
    CHECK(log.steps.size() == d.steps.size());
    CHECK(log.measurements == mr.landmarkMeasurements);
}
