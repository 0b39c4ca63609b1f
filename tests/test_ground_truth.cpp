// SPDX-License-Identifier: BSD-3-Clause
/** @file test_ground_truth.cpp
 * @brief Ground truth matched by time, SE(2) alignment, and run's use of TUM ground truth.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <cmath>
#include <fstream>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

TEST_CASE("interpolation at step times: exact, linear, shortest arc, gaps, outside",
          "[ground-truth]")
{
    const std::vector<StampedPose> ref = {
        {10.0, {0, 0, M_PI - 0.1}}, {11.0, {2, 4, -M_PI + 0.1}}, {15.0, {6, 4, 0}}};
    const auto at = interpolateAt(ref, {9.0, 10.0, 10.25, 11.0, 13.0, 15.0, 16.0}, 1.5);
    REQUIRE(at.size() == 7);
    CHECK_FALSE(at[0]);  // before the first sample
    REQUIRE(at[1]);
    CHECK(at[1]->x == 0);
    REQUIRE(at[2]);
    CHECK(at[2]->x == Approx(0.5));
    CHECK(at[2]->y == Approx(1.0));
    CHECK(at[2]->phi == Approx(M_PI - 0.05));  // through +-pi, not through 0
    REQUIRE(at[3]);
    CHECK(at[3]->y == 4);
    CHECK_FALSE(at[4]);  // 4 s gap > 1.5 s
    REQUIRE(at[5]);      // a sample itself, even after a gap
    CHECK(at[5]->x == 6);
    CHECK_FALSE(at[6]);  // after the last sample
}

TEST_CASE("SE(2) fit recovers a known rotation and translation", "[ground-truth]")
{
    const TPose2D T{3.0, -2.0, 0.7};
    std::vector<Vector2> a, b;
    for (int i = 0; i < 20; i++)
    {
        const TPose2D p{0.5 * i, std::sin(0.3 * i), 0};
        const TPose2D q = compose(T, p);
        a.emplace_back(p.x, p.y);
        b.emplace_back(q.x, q.y);
    }
    const TPose2D fit = fitSE2(a, b);
    CHECK(fit.x == Approx(3.0));
    CHECK(fit.y == Approx(-2.0));
    CHECK(fit.phi == Approx(0.7));
    CHECK_THROWS_WITH(fitSE2({a[0]}, {b[0]}), Catch::Matchers::Contains("at least 2"));
}

TEST_CASE("run: TUM truth matched by time equals the per-step truth, SE2 undoes a rigid move",
          "[ground-truth][slam]")
{
    const std::string dir = tempDir("gt_tum");
    const std::string src = ACSLAM_SOURCE_DIR;
    simulateToFiles(mrpt::config::CConfigFile(src + "/ini/paper-world.ini"), src + "/ini",
                    dir + "/pw", std::nullopt);
    const auto config = [&](const std::string& gt, const std::string& extra)
    {
        return SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
            "[SLAM_App]\nrawlog = " + dir + "/pw.rawlog\nground_truth = " + gt + "\n" + extra));
    };
    const SlamResult perStep = runSlam(config(dir + "/pw_ground_truth_robot_path.txt", ""));
    const SlamResult byTime = runSlam(config(dir + "/pw_ground_truth.tum", ""));
    CHECK(byTime.ground_truth_format == "TUM");
    CHECK(byTime.evaluated_steps == 101);
    CHECK(byTime.position_rmse_m == Approx(perStep.position_rmse_m).epsilon(1e-6));
    CHECK(byTime.yaw_rmse_deg == Approx(perStep.yaw_rmse_deg).epsilon(1e-5));

    // The truth moved by a rigid transform, every other sample dropped and yaw unknown (as
    // GPS): SE2 alignment finds the move back, errors stay at least as small as unaligned.
    const TPose2D move{100.0, -50.0, 1.0};
    {
        std::ofstream f(dir + "/gps.tum");
        const auto tum = loadTum(dir + "/pw_ground_truth.tum");
        for (size_t k = 0; k < tum.size(); k += 2)
        {
            const TPose2D p = compose(move, tum[k].pose);
            f << tum[k].time << " " << p.x << " " << p.y << " 0 0 0 0 1\n";
        }
    }
    const SlamResult gps = runSlam(config(
        dir + "/gps.tum",
        "ground_truth_alignment = SE2\nground_truth_has_yaw = false\nground_truth_max_gap = 1\n"));
    CHECK(gps.evaluated_steps == 51);  // steps 0, 2, ..., 100: the gaps of 2 s are skipped
    CHECK(std::isnan(gps.yaw_rmse_deg));
    CHECK(gps.alignment.phi == Approx(1.0).margin(0.05));
    CHECK(gps.alignment.x == Approx(100.0).margin(1.0));
    CHECK(gps.position_rmse_m <= perStep.position_rmse_m * 1.05);
    CHECK(gps.odometry_position_rmse_m < perStep.odometry_position_rmse_m);
    CHECK(contains(metricsJson(gps), "\"ground_truth_alignment\": \"SE2\""));
    CHECK(contains(metricsJson(gps), "\"evaluated_steps\": 51"));
}

TEST_CASE("bad ground truth: errors name the file and line", "[ground-truth][bad-input]")
{
    const std::string dir = tempDir("gt_bad");
    using Catch::Matchers::Contains;
    {
        std::ofstream(dir + "/back.tum") << "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n";
    }
    CHECK_THROWS_WITH(loadTum(dir + "/back.tum"), Contains("back.tum:3: time 1.5"));
    {
        std::ofstream(dir + "/short.tum") << "1 0 0 0 0 0 1\n";
    }
    CHECK_THROWS_WITH(loadTum(dir + "/short.tum"), Contains("short.tum:1: expected 8 columns"));
    CHECK_THROWS_WITH(loadTum(dir + "/missing.tum"), Contains("missing.tum: no such file"));
    CHECK_THROWS_WITH(SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
                          "[SLAM_App]\nground_truth_has_yaw = false\n")),
                      Contains("ground_truth_alignment = SE2"));
    CHECK_THROWS_WITH(SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
                          "[SLAM_App]\nground_truth_alignment = Sim3\n")),
                      Contains("[SLAM_App] ground_truth_alignment"));
}

TEST_CASE("evaluate on hand-made trajectories: known RMSE, mean, final and yaw errors, NEES",
          "[ground-truth][metrics]")
{
    SlamResult r;
    // Estimates off the truth by 3 m, 4 m and 0 m in x, yaw off by 0.1 rad at step 1.
    const std::vector<TPose2D> est = {{3, 0, 0}, {5, 0, 0.1}, {2, 0, 0}, {9, 9, 0}};
    for (const auto& p : est)
    {
        StepRecord s;
        s.pose = p;
        s.pose_cov = Matrix3(Vector3(4, 1, 1).asDiagonal());
        r.steps.push_back(s);
        r.odometryPath.push_back({0, 0, 0});
    }
    // No truth at the last step: it is not evaluated.
    const std::vector<std::optional<TPose2D>> truth = {TPose2D{0, 0, 0}, TPose2D{1, 0, 0},
                                                       TPose2D{2, 0, 0}, std::nullopt};
    evaluate(r, truth, GroundTruthAlignment::None, true);
    CHECK(r.evaluated_steps == 3);
    CHECK(r.position_rmse_m == Approx(std::sqrt((9.0 + 16.0 + 0.0) / 3)));
    CHECK(r.mean_position_error_m == Approx(7.0 / 3));
    CHECK(r.max_position_error_m == Approx(4.0));
    CHECK(r.final_position_error_m == Approx(0.0));  // the last step with truth
    CHECK(r.yaw_rmse_deg == Approx(mrpt::RAD2DEG(std::sqrt(0.01 / 3))));
    CHECK(r.odometry_position_rmse_m == Approx(std::sqrt((0.0 + 1.0 + 4.0) / 3)));
    // NEES with P = diag(4, 1, 1): 9/4, 16/4 + 0.01, 0.
    CHECK(r.mean_nees == Approx((2.25 + 4.01 + 0.0) / 3));
    CHECK_FALSE(r.steps[3].position_error_m);
    // Without yaw: position NEES (2x2 block) and no yaw metrics.
    evaluate(r, truth, GroundTruthAlignment::None, false);
    CHECK(std::isnan(r.yaw_rmse_deg));
    CHECK(r.mean_nees == Approx((2.25 + 4.0 + 0.0) / 3));
}
