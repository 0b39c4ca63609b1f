// SPDX-License-Identifier: BSD-3-Clause
/** @file test_simulator.cpp
 * @brief The simulator: ray geometry against closed forms, zero-noise observations against
 * the measurement model, the written rawlog read back by MRPT's CRawlog, options and errors.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/data/RawlogReader.h>
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/evaluation/Soak.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CRawlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** A noise-free simulator of a 10 m x 10 m room centred on the start, with `extra` keys. */
SimulatorOptions noiseFree(const std::string& extra)
{
    const std::string ini =
        "[Simulator]\n"
        "world_min_x = -5\nworld_min_y = -5\nworld_max_x = 5\nworld_max_y = 5\n"
        "motion_gaussian_a1 = 0\nmotion_gaussian_a2 = 0\nmotion_gaussian_a3_deg = 0\n"
        "motion_gaussian_a4 = 0\nmotion_gaussian_min_std_xy = 0\n"
        "motion_gaussian_min_std_phi_deg = 0\n"
        "std_range = 0\nstd_bearing_deg = 0\nlaser_std_range = 0\n" +
        extra;
    SimulatorOptions o;
    o.loadFromConfigFile(mrpt::config::CConfigFileMemory(ini), "Simulator");
    return o;
}

}  // namespace

TEST_CASE("ray-circle and ray-segment intersections match closed forms", "[simulator]")
{
    const Vector2 o(0, 0);
    CHECK(*rayCircle(o, 0, {5, 0}, 1) == Approx(4));
    CHECK(*rayCircle(o, M_PI / 2, {0, 3}, 0.5) == Approx(2.5));
    // Tangent-distance miss, behind the ray, and from inside (the far side).
    CHECK_FALSE(rayCircle(o, 0, {5, 1.01}, 1).has_value());
    CHECK_FALSE(rayCircle(o, M_PI, {5, 0}, 1).has_value());
    CHECK(*rayCircle({5, 0}, 0, {5, 0}, 1) == Approx(1));
    // Oblique: circle centre (4, 3), radius 1, ray at the centre's bearing: |c| - r = 4.
    CHECK(*rayCircle(o, std::atan2(3, 4), {4, 3}, 1) == Approx(4));

    const Segment wall{{3, -1}, {3, 1}};
    CHECK(*raySegment(o, 0, wall) == Approx(3));
    CHECK(*raySegment(o, std::atan2(1, 3), wall) == Approx(std::sqrt(10.0)));
    CHECK_FALSE(raySegment(o, std::atan2(1.01, 3), wall).has_value());   // past the end
    CHECK_FALSE(raySegment(o, M_PI, wall).has_value());                  // behind
    CHECK_FALSE(raySegment(o, M_PI / 2, {{0, 1}, {0, 2}}).has_value());  // collinear
}

TEST_CASE("noise-free laser in a square room with one pole", "[simulator]")
{
    const Simulator sim(noiseFree("landmarks = 3 0\npole_radius = 0.5\ncommands = forward 1\n"));
    mrpt::random::CRandomGenerator rng(1);
    const auto scan = sim.scanLaser({0, 0, 0}, rng);
    REQUIRE(scan->getScanSize() == 181);
    CHECK(scan->aperture == Approx(M_PI));
    for (size_t i = 0; i < 181; i++)
    {
        const double a = -M_PI / 2 + M_PI * i / 180.0;
        // Walls at |x| = 5, |y| = 5: range 5 / max(|cos a|, |sin a|), within the 10 m range.
        double expected = 5.0 / std::max(std::abs(std::cos(a)), std::abs(std::sin(a)));
        // The pole of radius 0.5 at (3, 0): d = 3 sin|a| from the ray, hit at
        // 3 cos a - sqrt(0.25 - d^2).
        const double d = 3 * std::abs(std::sin(a));
        if (d <= 0.5 && std::cos(a) > 0) expected = 3 * std::cos(a) - std::sqrt(0.25 - d * d);
        INFO("beam " << i);
        REQUIRE(scan->getScanRangeValidity(i));
        CHECK(scan->getScanRange(i) == Approx(expected).epsilon(1e-6));
    }
    CHECK(scan->getScanRange(90) == Approx(2.5));
}

TEST_CASE("noise-free observations equal the measurement model of the true pose", "[simulator]")
{
    SimulatorOptions o = noiseFree(
        "landmark_boxes = -4.5 -4.5 4.5 4.5 60\n"
        "commands = forward 0.5 x4, turn 30 x3, forward 0.7 x3, turn -45 x2, forward 0.3 x5\n"
        "sensor_x = 0.2\nsensor_y = -0.1\nsensor_yaw_deg = 10\nmax_range = 6\n"
        "field_of_view_deg = 120\n");
    const Simulator sim(o);
    const Dataset d = sim.run();
    REQUIRE(d.steps.size() == 1 + 4 + 3 + 3 + 2 + 5);
    REQUIRE(d.landmarks.size() == 60);
    size_t seen = 0;
    TPose2D odo{0, 0, 0};
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        const TPose2D& x = d.truePath[k];
        // Odometry without noise integrates to the true path.
        const auto move = d.steps[k].action->getActionByClass<mrpt::obs::CActionRobotMovement2D>();
        REQUIRE(move);
        const auto inc = move->poseChange->getMeanVal();
        odo = compose(odo, {inc.x(), inc.y(), inc.phi()});
        CHECK(odo.x == Approx(x.x).margin(1e-9));
        CHECK(odo.y == Approx(x.y).margin(1e-9));
        CHECK(wrapAngle(odo.phi - x.phi) == Approx(0).margin(1e-9));

        const auto obs =
            d.steps[k].frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        REQUIRE(obs);
        std::set<int32_t> ids;
        for (const auto& m : obs->sensedData)
        {
            REQUIRE(m.landmarkID >= 1);
            ids.insert(m.landmarkID);
            const Vector2 z =
                predictMeasurement(x, o.sensor_pose, sim.landmarks()[m.landmarkID - 1]).z;
            CHECK(m.range == static_cast<float>(z[0]));
            CHECK(m.yaw == static_cast<float>(z[1]));
        }
        // And every landmark in range and view was reported.
        size_t inView = 0;
        for (const auto& l : sim.landmarks())
        {
            const Vector2 z = predictMeasurement(x, o.sensor_pose, l).z;
            if (z[0] >= o.min_range && z[0] <= o.max_range && std::abs(z[1]) <= o.field_of_view / 2)
                inView++;
        }
        CHECK(ids.size() == obs->sensedData.size());
        CHECK(obs->sensedData.size() == inView);
        seen += inView;
    }
    CHECK(seen > 100);
}

TEST_CASE("walls hide poles behind them, detection probability 0 sees nothing", "[simulator]")
{
    const TPose2D start{0, 0, 0};
    mrpt::random::CRandomGenerator rng(3);
    const std::string world = "landmarks = 3 0, 1 1\ncommands = forward 1\nwalls = 2 -0.5 2 0.5\n";
    CHECK(Simulator(noiseFree(world)).observeLandmarks(start, rng)->sensedData.size() == 1);
    CHECK(Simulator(noiseFree(world + "occlusion_by_walls = false\n"))
              .observeLandmarks(start, rng)
              ->sensedData.size() == 2);
    CHECK(Simulator(noiseFree(world + "detection_probability = 0\n"))
              .observeLandmarks(start, rng)
              ->sensedData.empty());
    const auto hidden =
        Simulator(noiseFree(world + "hide_landmark_ids = true\n")).observeLandmarks(start, rng);
    REQUIRE(hidden->sensedData.size() == 1);
    CHECK(hidden->sensedData[0].landmarkID == -1);
}

TEST_CASE("waypoint controller reaches every waypoint, loop after loop", "[simulator]")
{
    SimulatorOptions o = noiseFree("waypoints = 20 0, 20 20, 0 20, 0 0\nloops = 2\n");
    o.boundary_walls = false;
    const auto path = Simulator(o).truePath();
    REQUIRE(path.size() > 100);
    const Vector2 wps[] = {{20, 0}, {20, 20}, {0, 20}, {0, 0}};
    size_t next = 0, reached = 0;
    for (const auto& p : path)
        if ((Vector2(p.x, p.y) - wps[next]).norm() < o.waypoint_tolerance + o.speed * 0.2)
            next = (next + 1) % 4, reached++;
    CHECK(reached == 8);
    // Each step moves speed * control_dt * controls_per_step = 0.6 m along the arc.
    const double step = std::hypot(path[5].x - path[4].x, path[5].y - path[4].y);
    CHECK(step == Approx(0.6).epsilon(0.01));
}

TEST_CASE("simulate writes an action-first rawlog that MRPT's CRawlog reads", "[simulator]")
{
    const std::string dir = tempDir("sim_rawlog");
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/paper-world.ini";
    mrpt::config::CConfigFile cfg(ini);
    const Dataset d =
        simulateToFiles(cfg, std::string(ACSLAM_SOURCE_DIR) + "/ini", dir + "/pw", std::nullopt);
    REQUIRE(d.steps.size() == 101);

    mrpt::obs::CRawlog log;
    REQUIRE(log.loadFromRawLogFile(dir + "/pw.rawlog"));
    REQUIRE(log.size() == 2 * 101);
    for (size_t i = 0; i < log.size(); i++)
    {
        INFO("entry " << i);
        CHECK(log.getType(i) == (i % 2 == 0 ? mrpt::obs::CRawlog::etActionCollection
                                            : mrpt::obs::CRawlog::etSensoryFrame));
    }
    const auto sf = log.getAsObservations(1);
    CHECK(sf->getObservationByClass<mrpt::obs::CObservationBearingRange>());
    CHECK(sf->getObservationByClass<mrpt::obs::CObservation2DRangeScan>());

    // Configured landmark count (120 + 6 + 8) in the ground-truth file, path from (0, 0, 0).
    CHECK(loadLandmarks(dir + "/pw_ground_truth.txt").size() == 134);
    const auto gt = loadRobotPath(dir + "/pw_ground_truth_robot_path.txt");
    REQUIRE(gt.size() == 101);
    CHECK(gt[0].x == 0);
    CHECK(gt[0].phi == 0);
    CHECK(gt[40].x == Approx(40));
    CHECK(loadTum(dir + "/pw_ground_truth.tum").size() == 101);

    // acslam's reader agrees, and PREFIX.ini reproduces the run bit for bit.
    const Rawlog r = readRawlog(dir + "/pw.rawlog");
    CHECK(r.layout == RawlogLayout::ActionFirst);
    CHECK(r.steps.size() == 101);
    mrpt::config::CConfigFile again(dir + "/pw.ini");
    simulateToFiles(again, dir, dir + "/pw2", std::nullopt);
    CHECK(slurp(dir + "/pw2_ground_truth_robot_path.txt") ==
          slurp(dir + "/pw_ground_truth_robot_path.txt"));
    CHECK(slurp(dir + "/pw2.rawlog") == slurp(dir + "/pw.rawlog"));
    // The shipped datasets/paper-world is what ini/paper-world.ini generates.
    CHECK(slurp(dir + "/pw.rawlog") ==
          slurp(std::string(ACSLAM_SOURCE_DIR) + "/datasets/paper-world.rawlog"));
    // And PREFIX.ini replays with acslam-cli run's configuration.
    const SlamConfig run = SlamConfig::fromIni(again, dir);
    CHECK(run.run.rawlog == dir + "/pw.rawlog");
}

TEST_CASE("simulator INI errors name the key", "[simulator][bad-input]")
{
    const auto load = [](const std::string& body)
    {
        simulateToFiles(mrpt::config::CConfigFileMemory("[Simulator]\n" + body), ".",
                        tempDir("sim_bad") + "/x", std::nullopt);
    };
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(load("commands = forward 1\nstd_rnage = 1\n"),
                      Contains("[Simulator] std_rnage: unknown key"));
    CHECK_THROWS_WITH(load("commands = fly 1\n"), Contains("[Simulator] commands"));
    CHECK_THROWS_WITH(load("commands = forward 1 x0\n"), Contains("repeat count"));
    CHECK_THROWS_WITH(load("commands = forward 1 x1e35\n"), Contains("repeat count"));
    CHECK_THROWS_WITH(load("landmark_boxes = 0 0 1 1 1e35\ncommands = forward 1\n"),
                      Contains("[Simulator] landmark_boxes"));
    CHECK_THROWS_WITH(load("commands = forward one\n"), Contains("'one' is not a finite number"));
    CHECK_THROWS_WITH(load("landmark_boxes = 0 0 1\ncommands = forward 1\n"),
                      Contains("[Simulator] landmark_boxes"));
    CHECK_THROWS_WITH(load("waypoints = 1 1\ncommands = forward 1\n"), Contains("not both"));
    CHECK_THROWS_WITH(load("landmarks = 1 1\n"), Contains("not both or neither"));
    CHECK_THROWS_WITH(load("commands = forward 1\nmotion_model = FromRawlog\n"),
                      Contains("[Simulator] motion_model"));
    CHECK_THROWS_WITH(load("commands = forward 1\nlandmarks_csv = /nonexistent/lm.csv\n"),
                      Contains("/nonexistent/lm.csv: no such file"));
    CHECK_THROWS_WITH(load("commands = forward 1\ndetection_probability = 2\n"),
                      Contains("[Simulator] detection_probability"));
    CHECK_THROWS_WITH(simulateToFiles(mrpt::config::CConfigFileMemory("[SLAM_App]\n"), ".",
                                      "/tmp/x", std::nullopt),
                      Contains("no [Simulator] section"));
}

TEST_CASE("every ini/ file with a [Simulator] section loads", "[simulator]")
{
    size_t n = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(ACSLAM_SOURCE_DIR) + "/ini"))
    {
        mrpt::config::CConfigFile ini(e.path().string());
        if (!ini.sectionExists("Simulator")) continue;
        INFO(e.path());
        SimulatorOptions o;
        CHECK_NOTHROW(o.loadFromConfigFile(ini, "Simulator"));
        n++;
    }
    CHECK(n >= 4);
}

TEST_CASE(
    "clutter: Poisson count per scan uniform in the field of view with true detections unchanged",
    "[simulator]")
{
    const std::string world =
        "landmark_boxes = -20 -20 60 20 150\ncommands = forward 1 x300\nmax_range = 8\n"
        "field_of_view_deg = 120\nlaser = false\n";
    const Dataset clean = Simulator(noiseFree(world)).run();
    const SimulatorOptions o = noiseFree(world + "clutter_rate = 2\n");
    const Dataset cluttered = Simulator(o).run();
    REQUIRE(clean.steps.size() == cluttered.steps.size());
    size_t clutter = 0, maxPerScan = 0;
    double sumRange2 = 0;
    for (size_t k = 0; k < clean.steps.size(); k++)
    {
        const auto a =
            clean.steps[k].frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        const auto b =
            cluttered.steps[k].frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        REQUIRE(b->sensedData.size() >= a->sensedData.size());
        for (size_t i = 0; i < a->sensedData.size(); i++)  // the true ones come first, unchanged
        {
            CHECK(b->sensedData[i].range == a->sensedData[i].range);
            CHECK(b->sensedData[i].landmarkID == a->sensedData[i].landmarkID);
        }
        const size_t n = b->sensedData.size() - a->sensedData.size();
        for (size_t i = a->sensedData.size(); i < b->sensedData.size(); i++)
        {
            const auto& m = b->sensedData[i];
            CHECK(m.landmarkID == -1);
            CHECK(m.range >= o.min_range);
            CHECK(m.range <= o.max_range);
            CHECK(std::abs(m.yaw) <= o.field_of_view / 2);
            sumRange2 += double(m.range) * m.range;
        }
        clutter += n;
        maxPerScan = std::max(maxPerScan, n);
    }
    const double perScan = double(clutter) / clean.steps.size();
    CHECK(perScan == Approx(2.0).margin(0.25));  // 301 scans: 3.1 standard errors
    CHECK(maxPerScan >= 4);                      // a Poisson count, not a constant
    // Uniform in area: E[r^2] = (min^2 + max^2) / 2.
    CHECK(sumRange2 / clutter == Approx((0.01 + 64) / 2).epsilon(0.08));
}

TEST_CASE("range noise grows with range as std_range + std_range_per_m * r", "[simulator]")
{
    // Poles at every range the sensor covers; the noise-free run gives the true ranges.
    const std::string world =
        "landmark_boxes = 1 -3 9 3 60\ncommands = forward 0.05 x200\nmax_range = 10\n"
        "field_of_view_deg = 180\nlaser = false\nboundary_walls = false\n";
    const Dataset truth = Simulator(noiseFree(world)).run();
    const SimulatorOptions o =
        noiseFree(world + "std_range = 0.01\nstd_range_per_m = 0.04\nrandom_seed = 3\n");
    const Dataset noisy = Simulator(o).run();
    REQUIRE(truth.steps.size() == noisy.steps.size());
    // Normalized errors (z - r) / (0.01 + 0.04 r): unit variance at near and far ranges alike.
    double near2 = 0, far2 = 0;
    size_t nNear = 0, nFar = 0;
    for (size_t k = 0; k < truth.steps.size(); k++)
    {
        const auto a =
            truth.steps[k].frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        const auto b =
            noisy.steps[k].frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        REQUIRE(a->sensedData.size() == b->sensedData.size());
        CHECK(b->validCovariances);
        for (size_t i = 0; i < a->sensedData.size(); i++)
        {
            const double r = a->sensedData[i].range, sigma = 0.01 + 0.04 * r;
            const double e = (b->sensedData[i].range - r) / sigma;
            CHECK(b->sensedData[i].covariance(0, 0) == Approx(sigma * sigma));
            (r < 4 ? near2 : far2) += e * e;
            (r < 4 ? nNear : nFar)++;
        }
    }
    REQUIRE(nNear > 500);
    REQUIRE(nFar > 500);
    // The variance of n unit normals has a standard error of sqrt(2 / n): 4 of them.
    CHECK(near2 / nNear == Approx(1.0).margin(4 * std::sqrt(2.0 / nNear)));
    CHECK(far2 / nFar == Approx(1.0).margin(4 * std::sqrt(2.0 / nFar)));
}

TEST_CASE("soak: reports at the given period with a bounded map and an open path is an error",
          "[simulator][soak]")
{
    const std::string sim =
        "[Simulator]\nlandmark_boxes = -2 -7 36 7 60\ncommands = forward 1 x10, turn 30 x6, "
        "forward 1 x10, turn 30 x6\nlaser = false\nclutter_rate = 2\nhide_landmark_ids = true\n";
    const std::string filter =
        "[PF_options]\nadaptiveSampleSize = true\n[FastSLAM]\nlandmark_existence = true\n";
    std::vector<SoakReport> reports;
    runSoak(mrpt::config::CConfigFileMemory(sim + filter), ".", 1000, 250, 3u,
            [&](const SoakReport& r) { reports.push_back(r); });
    REQUIRE(reports.size() == 4);
    for (size_t i = 0; i < reports.size(); i++)
    {
        CHECK(reports[i].step == 250 * (i + 1));
        CHECK(reports[i].resident_mib > 0);
        CHECK(reports[i].landmarks < 200);  // 60 poles; 2000 clutter detections, pruned
        CHECK((reports[i].particles >= 10 && reports[i].particles <= 20));
    }
    CHECK(reports.back().pruned > 1000);
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(
        runSoak(mrpt::config::CConfigFileMemory("[Simulator]\ncommands = forward 1 x10\n" + filter),
                ".", 100, 10, std::nullopt, [](const SoakReport&) {}),
        Contains("must end where it starts (it ends 10.000000 m away)"));
}
