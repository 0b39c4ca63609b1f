// SPDX-License-Identifier: BSD-3-Clause
/** @file test_cli.cpp
 * @brief acslam-cli as a user meets it: each command's --help, `run` without an INI, and its
 * one-line errors for missing or corrupt files.
 */
#include <acslam/app/SlamApp.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

TEST_CASE("acslam-cli COMMAND --help names acslam-cli COMMAND", "[cli]")
{
    for (const std::vector<std::string>& command :
         std::vector<std::vector<std::string>>{{"run"},
                                               {"simulate"},
                                               {"import", "victoria-park"},
                                               {"import", "mrclam"},
                                               {"calibrate", "victoria-park"},
                                               {"calibrate", "mrclam"},
                                               {"compare"},
                                               {"merge"},
                                               {"soak"}})
    {
        std::string name = "acslam-cli";
        for (const auto& w : command) name += " " + w;
        INFO(name);
        std::vector<std::string> args = command;
        args.push_back("--help");
        std::string out, err;
        CHECK(cli(args, out, err) == 0);
        CHECK(err.empty());
        CHECK(contains(out, "USAGE: \n\n   " + name + "  "));
        CHECK(!contains(out, "not_set_yet"));
    }
}

TEST_CASE("acslam-cli run without an INI: the defaults and the rawlog's models", "[cli]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_no_ini");
    std::string out, err;
    REQUIRE(cli({"run", "--rawlog", kDemoRawlog, "--ground-truth", kDemoGroundTruth, "--out", dir},
                out, err) == 0);
    CHECK(err.empty());
    CHECK(contains(out, "ACSLAM on kf-slam_demo (250 steps, seed 1): position RMSE"));
    const std::string metrics = slurp(dir + "/metrics.json");
    CHECK(contains(metrics, "\"algorithm\": \"ACSLAM\""));
    CHECK(contains(metrics, "\"steps\": 250"));
    CHECK(contains(metrics, "\"use_landmark_ids\": false"));
    // The defaults the PDF needs, written out in full.
    const std::string config = slurp(dir + "/config.ini");
    const SlamConfig c = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(config));
    CHECK(c.pf.adaptiveSampleSize);
    CHECK(c.run.rawlog == kDemoRawlog);
    CHECK(c.slam.algorithm == Algorithm::ACSLAM);
    // Sensor noise from the rawlog (0.01 m, 0.1 deg): centimetre accuracy, which the
    // odometry alone (0.68 m) is far from.
    const auto at = metrics.find("\"position_rmse_m\": ");
    REQUIRE(at != std::string::npos);
    CHECK(std::stod(metrics.substr(at + 19)) < 0.1);

    // An INI given as well wins where it sets something.
    std::ofstream(dir + "/fs2.ini") << "[FastSLAM]\nalgorithm = FastSLAM2\n";
    REQUIRE(cli({"run", "--ini", dir + "/fs2.ini", "--rawlog", kDemoRawlog, "--out", dir}, out,
                err) == 0);
    CHECK(contains(slurp(dir + "/metrics.json"), "\"algorithm\": \"FastSLAM2\""));
}

TEST_CASE("acslam-cli run: missing and corrupt files are one-line errors naming them", "[cli]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_bad_files");
    std::ofstream(dir + "/text.rawlog") << "not a rawlog\n";
    std::ofstream(dir + "/bad_path.txt") << "1 2\n";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--rawlog", dir + "/none.rawlog"}, dir + "/none.rawlog: no such file"},
        {{"--rawlog", dir + "/text.rawlog"}, dir + "/text.rawlog: entry 0: not an MRPT rawlog"},
        {{"--rawlog", kDemoRawlog, "--ground-truth", dir + "/none.txt"},
         dir + "/none.txt: no such file"},
        {{"--rawlog", kDemoRawlog, "--ground-truth", dir + "/bad_path.txt"},
         dir + "/bad_path.txt:1: expected 6 columns"},
        {{"--rawlog", kDemoRawlog, "--ground-truth", kDemoGroundTruth, "--ground-truth-landmarks",
          dir + "/none.txt"},
         dir + "/none.txt: no such file"},
        {{"--ini", dir + "/none.ini"}, dir + "/none.ini: no such file"},
        {{}, "run: give --rawlog FILE, --ini FILE or both"},
    };
    for (const auto& [args, message] : cases)
    {
        INFO(message);
        std::vector<std::string> a{"run", "--out", dir + "/out"};
        a.insert(a.end(), args.begin(), args.end());
        std::string out, err;
        CHECK(cli(a, out, err) == 1);
        CHECK(contains(err, "acslam-cli: error: " + message));
        CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    }
}

TEST_CASE("acslam-cli run --live: no display, bad counts and MRPT's methods are one-line errors",
          "[cli][live]")
{
    requireDemoDataset();
    const std::string dir = tempDir("cli_live");
    // Each test case runs in a process of its own (catch_discover_tests): DISPLAY can go.
    unsetenv("DISPLAY");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--live"}, "--live: no display: DISPLAY is not set"},
        {{"--live", "--live-every", "5"}, "--live: no display: DISPLAY is not set"},
        {{"--live-every", "5"}, "--live-every: needs --live"},
        {{"--live", "--live-every", "0"}, "--live-every 0: not a positive integer"},
        {{"--live", "--live-every", "x"}, "--live-every x: not a positive integer"},
        {{"--live", "--algorithm", "MRPT_EKF"},
         "--live: draws acslam's filters (FastSLAM1, FastSLAM2, CESLAM, ACSLAM), not MRPT_EKF"},
    };
    for (const auto& [args, message] : cases)
    {
        INFO(message);
        std::vector<std::string> a{"run", "--rawlog", kDemoRawlog, "--out", dir + "/out"};
        a.insert(a.end(), args.begin(), args.end());
        std::string out, err;
        CHECK(cli(a, out, err) == 1);
        CHECK(contains(err, "acslam-cli: error: " + message));
        CHECK(std::count(err.begin(), err.end(), '\n') == 1);
        CHECK(!mrpt::system::directoryExists(dir + "/out"));  // checked before the run
    }
    setenv("DISPLAY", ":64999", 1);  // no X server there
    std::string out, err;
    CHECK(cli({"run", "--rawlog", kDemoRawlog, "--out", dir + "/out", "--live"}, out, err) == 1);
    CHECK(contains(err, "acslam-cli: error: --live: cannot open display ':64999'"));
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    setenv("DISPLAY", ":64999", 1);
    setenv("ACSLAM_LIVE_HOLD_S", "soon", 1);
    CHECK(cli({"run", "--rawlog", kDemoRawlog, "--out", dir + "/out", "--live"}, out, err) == 1);
    CHECK(contains(err, "acslam-cli: error: ACSLAM_LIVE_HOLD_S=soon: not a number of seconds"));
}
