// SPDX-License-Identifier: BSD-3-Clause
/** @file test_slam.cpp
 * @brief End to end on MRPT's kf-slam demo against MRPT's EKF-SLAM run in-process, known
 * association, determinism, and acslam-cli's outputs and errors.
 */
#include <acslam/app/SlamApp.h>
#include <acslam/data/GroundTruth.h>
#include <acslam/evaluation/MrptBaselines.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "rawlog_fixtures.h"
#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
SlamConfig demoConfig(Algorithm a, uint32_t seed)
{
    SlamConfig c = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth + "\n"));
    c.slam.algorithm = a;
    c.run.random_seed = seed;
    return c;
}

double rmse(const std::vector<TPose2D>& est, const std::vector<TPose2D>& gt)
{
    double s = 0;
    for (size_t k = 0; k < gt.size(); k++)
        s += std::pow(est[k].x - gt[k].x, 2) + std::pow(est[k].y - gt[k].y, 2);
    return std::sqrt(s / gt.size());
}

}  // namespace

TEST_CASE("kf-slam_demo: ACSLAM and CESLAM without IDs stay near MRPT's EKF-SLAM", "[slam]")
{
    requireDemoDataset();
    const Rawlog log = readRawlog(kDemoRawlog);
    const auto gt = relativeToFirst(loadRobotPath(kDemoGroundTruth));
    EkfSlamOptions withIds;  // as MRPT's demo runs
    withIds.hide_landmark_ids = false;
    const double ekf = rmse(runMrptEkfSlam(log, withIds).path, gt);
    const double odometry = rmse(odometryPath(log), gt);
    INFO("EKF-SLAM RMSE " << ekf << " m, odometry " << odometry << " m");
    CHECK(ekf < 0.01);
    CHECK(odometry == Approx(0.68).margin(0.01));
    // Stated factors: the mean over seeds 1..5 within 10x the EKF's RMSE (0.0049 m here, IDs
    // known), every seed below a fifth of odometry's. Measured (README): ACSLAM 0.032 m mean,
    // 0.083 m worst; CESLAM 0.013 m mean.
    for (Algorithm a : {Algorithm::ACSLAM, Algorithm::CESLAM})
    {
        double sum = 0;
        const int seeds = 5;
        for (int seed = 1; seed <= seeds; seed++)
        {
            const SlamResult r = runSlam(demoConfig(a, seed), log, gt);
            INFO("algorithm " << int(a) << " seed " << seed << " RMSE " << r.position_rmse_m);
            CHECK(r.position_rmse_m < 0.2 * odometry);
            sum += r.position_rmse_m;
        }
        INFO("algorithm " << int(a) << " mean RMSE " << sum / seeds);
        CHECK(sum / seeds < 10 * ekf);
    }
}

TEST_CASE("kf-slam_demo: known association recovers exactly the 70 landmarks", "[slam]")
{
    requireDemoDataset();
    for (Algorithm a : {Algorithm::FastSLAM1, Algorithm::FastSLAM2, Algorithm::ACSLAM})
    {
        SlamConfig c = demoConfig(a, 3);
        c.slam.use_landmark_ids = true;
        const SlamResult r = runSlam(c);
        INFO("algorithm " << int(a) << " RMSE " << r.position_rmse_m);
        CHECK(r.landmarks.size() == 70);
        CHECK(r.position_rmse_m < 0.05);
    }
}

TEST_CASE(
    "kf-slam_demo with IDs: FastSLAM 2.0's innovations are consistent (mean NIS near 2), "
    "and carry_pose_covariance brings ACSLAM's towards it",
    "[slam]")
{
    requireDemoDataset();
    const auto nis = [](Algorithm a, bool carry)
    {
        SlamConfig c = demoConfig(a, 1);
        c.slam.use_landmark_ids = true;
        c.slam.carry_pose_covariance = carry;
        // The eq. 5 filter alone: a closure also relocates the pose (and lowers the NIS).
        c.slam.closure.mode = LoopClosureMode::None;
        return runSlam(c).mean_nis;
    };
    const double fs2 = nis(Algorithm::FastSLAM2, false);
    CHECK(fs2 > 1.8);
    CHECK(fs2 < 2.4);
    const double acslam = nis(Algorithm::ACSLAM, false), carried = nis(Algorithm::ACSLAM, true);
    INFO("ACSLAM mean NIS " << acslam << ", with carry_pose_covariance " << carried);
    CHECK(acslam > 3.0);  // the covariance eq. 5 leaves is dropped: overconfident
    CHECK(carried < 0.8 * acslam);
    SlamConfig ekf = demoConfig(Algorithm::FastSLAM2, 1);
    ekf.run.method = Method::MRPT_EKF;
    CHECK(std::isnan(runSlam(ekf).mean_nis));  // not a particle filter's figure
}

TEST_CASE("same seed gives the same trajectory, another seed another", "[slam]")
{
    requireDemoDataset();
    const Rawlog log = readRawlog(kDemoRawlog);
    for (Algorithm a : kAllAlgorithms)
    {
        const auto r1 = runSlam(demoConfig(a, 5), log, {});
        const auto r2 = runSlam(demoConfig(a, 5), log, {});
        const auto r3 = runSlam(demoConfig(a, 6), log, {});
        bool same = true, differ = false;
        for (size_t k = 0; k < r1.steps.size(); k++)
        {
            same &= r1.steps[k].pose.x == r2.steps[k].pose.x &&
                    r1.steps[k].pose.phi == r2.steps[k].pose.phi;
            differ |= r1.steps[k].pose.x != r3.steps[k].pose.x;
        }
        CHECK(same);
        CHECK(differ);
        CHECK(std::isnan(r1.position_rmse_m));  // no ground truth given
    }
}

TEST_CASE("acslam-cli run writes every output", "[cli]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_run");
    std::string err;
    REQUIRE(cli({"run", "--ini", std::string(ACSLAM_SOURCE_DIR) + "/ini/ACSLAM-kf-slam-demo.ini",
                 "--out", dir + "/out", "--seed", "2"},
                err) == 0);
    const std::string metrics = slurp(dir + "/out/metrics.json");
    for (const char* key : {"\"algorithm\": \"ACSLAM\"", "\"seed\": 2", "\"steps\": 250",
                            "\"position_rmse_m\"", "\"final_position_error_m\"", "\"yaw_rmse_deg\"",
                            "\"landmarks_estimated\"", "\"mean_particles\"", "\"filter_cpu_s\""})
        CHECK(contains(metrics, key));
    std::ifstream tum(dir + "/out/trajectory.tum");
    std::string line;
    size_t rows = 0;
    while (std::getline(tum, line))
        if (!line.empty() && line[0] != '#')
        {
            std::istringstream ss(line);
            double v[8];
            for (double& x : v) ss >> x;
            CHECK(ss);
            CHECK(v[3] == 0);
            CHECK(v[6] * v[6] + v[7] * v[7] == Approx(1.0));  // unit quaternion about z
            rows++;
        }
    CHECK(rows == 250);
    CHECK(std::count(std::istreambuf_iterator<char>(std::ifstream(dir + "/out/steps.csv").rdbuf()),
                     {}, '\n') == 251);
    CHECK(contains(slurp(dir + "/out/landmarks.txt"),
                   "% x y cov_xx cov_xy cov_yy observations seen"));
}

TEST_CASE("landmarks.txt: each landmark's observation count and the last step it was seen", "[cli]")
{
    requireDemoDataset();
    const SlamConfig c = demoConfig(Algorithm::ACSLAM, 2);
    const SlamResult r = runSlam(c);
    const std::string dir = tempDir("landmarks_txt");
    writeRunOutputs(r, dir);
    std::ifstream f(dir + "/landmarks.txt");
    std::string line;
    size_t k = 0, repeated = 0;
    while (std::getline(f, line))
    {
        if (line.empty() || line[0] == '%') continue;
        INFO("landmarks.txt row " << k << ": " << line);
        REQUIRE(k < r.landmarks.size());
        std::istringstream row(line);
        double v[5];
        uint32_t observations = 0, seen = 0;
        for (double& x : v) row >> x;
        row >> observations >> seen;
        REQUIRE(row);
        std::string rest;
        CHECK_FALSE(row >> rest);  // nothing after them
        CHECK(v[0] == Approx(r.landmarks[k].mean[0]));
        CHECK(observations == r.landmarks[k].observations);
        CHECK(seen == r.landmarks[k].seen);
        CHECK(observations >= 1);
        CHECK(seen >= r.landmarks[k].born);
        CHECK(seen < r.steps.size());
        repeated += observations > 1;
        k++;
    }
    CHECK(k == r.landmarks.size());
    CHECK(repeated > k / 2);  // kf-slam_demo sees most landmarks many times
}

TEST_CASE("acslam-cli run --set overrides INI keys, and a malformed one is an error", "[cli]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_set");
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/ACSLAM-kf-slam-demo.ini";
    std::string err;
    REQUIRE(cli({"run", "--ini", ini, "--set", "FastSLAM.algorithm FastSLAM2", "--set",
                 "PF_options.sampleSize 5", "--out", dir + "/out"},
                err) == 0);
    const std::string metrics = slurp(dir + "/out/metrics.json");
    CHECK(contains(metrics, "\"algorithm\": \"FastSLAM2\""));
    CHECK(contains(metrics, "\"mean_particles\": 5"));
    CHECK(cli({"run", "--ini", ini, "--set", "FastSLAM.algorithm", "--out", dir + "/bad"}, err) ==
          1);
    CHECK(contains(err, "--set 'FastSLAM.algorithm'"));
    CHECK(cli({"run", "--ini", ini, "--set", "FastSLAM.no_such_key 1", "--out", dir + "/bad"},
              err) == 1);
    CHECK(contains(err, "no_such_key"));
}

TEST_CASE("acslam-cli: bad input is a one-line error and exit code 1", "[cli][bad-input]")
{
    const std::string dir = tempDir("cli_bad");
    const std::string ini = dir + "/run.ini";
    std::ofstream(ini) << "[SLAM_App]\nrawlog = missing.rawlog\n";
    std::string err;

    CHECK(cli({"run", "--ini", dir + "/absent.ini", "--out", dir}, err) == 1);
    CHECK(contains(err, "absent.ini: no such file"));

    CHECK(cli({"run", "--ini", ini, "--out", dir}, err) == 1);
    CHECK(contains(err, dir + "/missing.rawlog: no such file"));

    CHECK(cli({"run", "--ini", ini, "--algorithm", "EKF", "--out", dir}, err) == 1);
    CHECK(contains(err, "[FastSLAM] algorithm = EKF: unknown value"));

    CHECK(cli({"frobnicate"}, err) == 1);
    CHECK(contains(err, "unknown command 'frobnicate'"));

    CHECK(cli({"run", "--ini", ini}, err) == 1);
    CHECK(contains(err, "--out DIR is required"));

    // A NaN range inside an otherwise good rawlog: skipped and counted, not an error.
    const auto act = odometry(0.1, 0, 0);
    const auto good = bearingRange({{2.0f, 0.1f}});
    const auto nan = bearingRange({{std::numeric_limits<float>::quiet_NaN(), 0.1f}});
    writeRawlog(dir + "/nan.rawlog", {act, frameOf(good), act, frameOf(nan)});
    CHECK(cli({"run", "--ini", ini, "--rawlog", dir + "/nan.rawlog", "--out", dir + "/nan"}, err) ==
          0);
    CHECK(contains(slurp(dir + "/nan/metrics.json"), "\"invalid_measurements\": 1,"));

    // Ground truth with a row count that does not match the steps.
    std::ofstream(dir + "/gt.txt") << "0 0 0 0 0 0\n";
    writeRawlog(dir + "/two.rawlog", {act, frameOf(good), act, frameOf(good)});
    CHECK(cli({"run", "--ini", ini, "--rawlog", dir + "/two.rawlog", "--ground-truth",
               dir + "/gt.txt", "--out", dir},
              err) == 1);
    CHECK(contains(err, "gt.txt: 1 ground-truth rows but"));
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);

    // A sensor without noise figures, and none given in the INI.
    auto silent = bearingRange({{2.0f, 0.1f}});
    silent->sensor_std_range = 0;
    writeRawlog(dir + "/silent.rawlog", {act, frameOf(silent)});
    CHECK(cli({"run", "--ini", ini, "--rawlog", dir + "/silent.rawlog", "--out", dir}, err) == 1);
    CHECK(contains(
        err, "silent.rawlog: entry 1: bearing-range observation without finite, positive range"));
}

TEST_CASE("acslam-cli run --dump-defaults is a loadable INI", "[cli]")
{
    std::vector<const char*> argv{"acslam-cli", "run", "--dump-defaults"};
    std::ostringstream out, err;
    REQUIRE(cliMain(3, argv.data(), out, err) == 0);
    const SlamConfig c = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(out.str()));
    CHECK(c.slam.algorithm == Algorithm::ACSLAM);
    CHECK(c.slam.min_particles == 10);
    CHECK(c.slam.max_particles == 20);
    CHECK(contains(out.str(), "association_threshold"));
}

TEST_CASE("acslam-cli run --algorithm MRPT_EKF: MRPT's EKF-SLAM through the same run", "[cli]")
{
    const std::string dir = tempDir("cli_ekf");
    std::string err;
    REQUIRE(cli({"run", "--ini", std::string(ACSLAM_SOURCE_DIR) + "/ini/paper-world.ini",
                 "--algorithm", "MRPT_EKF", "--out", dir},
                err) == 0);
    const std::string metrics = slurp(dir + "/metrics.json");
    CHECK(contains(metrics, "\"algorithm\": \"MRPT_EKF\""));
    CHECK(contains(metrics, "\"steps\": 101"));
    // The EKF (IDs hidden: its own nearest-neighbour association) beats dead reckoning.
    const auto value = [&](const std::string& key)
    {
        const auto at = metrics.find("\"" + key + "\": ");
        REQUIRE(at != std::string::npos);
        return std::stod(metrics.substr(at + key.size() + 4));
    };
    CHECK(value("position_rmse_m") < 0.5 * value("odometry_position_rmse_m"));
    CHECK(value("landmarks_estimated") >= 100);
    CHECK(contains(slurp(dir + "/config.ini"), "[MRPT_EKF]"));
}

TEST_CASE("num_threads 1, 2 and 3 give bit-identical runs, with and without IDs", "[slam][threads]")
{
    requireDemoDataset();
    const Rawlog log = readRawlog(kDemoRawlog);
    for (const Algorithm a : kAllAlgorithms)
        for (const bool ids : {false, true})
        {
            INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a) << (ids ? " with IDs" : ""));
            std::vector<SlamResult> runs;
            for (const unsigned threads : {1u, 2u, 3u})
            {
                SlamConfig c = demoConfig(a, 3);
                c.slam.use_landmark_ids = ids;
                c.slam.num_threads = threads;
                runs.push_back(runSlam(c, log, {}));
            }
            for (size_t r = 1; r < runs.size(); r++)
            {
                REQUIRE(runs[r].steps.size() == runs[0].steps.size());
                for (size_t k = 0; k < runs[0].steps.size(); k++)
                {
                    REQUIRE(runs[r].steps[k].pose.x == runs[0].steps[k].pose.x);
                    REQUIRE(runs[r].steps[k].pose.y == runs[0].steps[k].pose.y);
                    REQUIRE(runs[r].steps[k].pose.phi == runs[0].steps[k].pose.phi);
                    REQUIRE(runs[r].steps[k].particles == runs[0].steps[k].particles);
                }
                REQUIRE(runs[r].landmarks.size() == runs[0].landmarks.size());
                for (size_t i = 0; i < runs[0].landmarks.size(); i++)
                    REQUIRE(runs[r].landmarks[i].mean == runs[0].landmarks[i].mean);
            }
            // Still a working filter: well below dead reckoning's 0.68 m.
            const auto gt = relativeToFirst(loadRobotPath(kDemoGroundTruth));
            CHECK(rmse(
                      [&]
                      {
                          std::vector<TPose2D> p;
                          for (const auto& s : runs[0].steps) p.push_back(s.pose);
                          return p;
                      }(),
                      gt) < 0.2);
        }
}

TEST_CASE("the same INI and seed twice give bit-identical trajectory.tum and landmarks.txt",
          "[cli][determinism]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_determinism");
    for (const char* threads : {"0", "2"})
    {
        INFO("num_threads = " << threads);
        const std::string ini = dir + "/run" + threads + ".ini";
        std::ofstream(ini) << "[SLAM_App]\nrawlog = " << kDemoRawlog
                           << "\nrandom_seed = 4\n[FastSLAM]\nalgorithm = ACSLAM\nnum_threads = "
                           << threads << "\n";
        std::string err;
        for (const char* out : {"/a", "/b"})
            REQUIRE(cli({"run", "--ini", ini, "--out", dir + threads + out}, err) == 0);
        for (const char* file : {"/trajectory.tum", "/landmarks.txt"})
        {
            const std::string a = slurp(dir + threads + "/a" + file);
            CHECK(a.size() > 1000);
            CHECK(a == slurp(dir + threads + "/b" + file));
        }
    }
}

TEST_CASE("a SlamConfig set in code fails before step 1 with the message its INI gets", "[slam]")
{
    // FastSLAM 2.0 on kf-slam_demo, seed 3, with known IDs and tentative landmarks: the filter
    // once ran 16 entries before the shared ID table broke.
    SlamConfig c = demoConfig(Algorithm::FastSLAM2, 3);
    c.slam.use_landmark_ids = true;
    c.slam.tentative_hits = 3;
    std::string expected;
    try
    {
        SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
            "[SLAM_App]\nrawlog=" + kDemoRawlog +
            "\n[FastSLAM]\nuse_landmark_ids = true\ntentative_hits = 3\n"));
    }
    catch (const std::invalid_argument& e)
    {
        expected = e.what();
    }
    REQUIRE(contains(expected, "tentative_hits = 3"));
    const RunInputs in = loadRunInputs(c);
    size_t steps = 0;
    const auto count = [&](size_t, size_t) { return ++steps, true; };
    REQUIRE_THROWS_WITH(runSlam(c, in, count), expected);
    CHECK(steps == 0);
    // A config that only the rules between sections reject: the count rule's start.
    c = demoConfig(Algorithm::ACSLAM, 3);
    c.pf.sampleSize = 50;
    REQUIRE_THROWS_WITH(runSlam(c, in), Catch::Contains("INI [PF_options] sampleSize = 50"));
}
