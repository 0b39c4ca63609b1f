// SPDX-License-Identifier: BSD-3-Clause
/** @file test_resume.cpp
 * @brief compare resumes: the jobs complete in its folder are kept, the rows of an unfinished
 * job and a line cut short are dropped, and the result equals an uninterrupted comparison; a
 * different comparison, --restart or an interrupt request.
 */
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Interrupt.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** A 12-step simulated room and a comparison of two methods over three seeds on it. */
CompareOptions tinyComparison(const std::string& dir, const std::string& methods)
{
    std::ofstream(dir + "/tiny.ini") << "[Simulator]\n"
                                        "world_min_x = -4\nworld_min_y = -4\n"
                                        "world_max_x = 8\nworld_max_y = 4\n"
                                        "landmark_boxes = -3 -3 7 3 25\n"
                                        "commands = forward 0.5 x8, turn 30 x4\n"
                                        "max_range = 6\n"
                                        "[PF_options]\nsampleSize = 12\n"
                                        "[FastSLAM]\nmin_particles = 5\nmax_particles = 12\n";
    return CompareOptions::fromIni(
        mrpt::config::CConfigFileMemory("[Compare]\ndatasets = tiny\nmethods = " + methods +
                                        "\nseeds = 1..3\nreference = ACSLAM\n"
                                        "[tiny]\nini = tiny.ini\nsimulate = true\n"),
        dir);
}

std::vector<std::string> lines(const std::string& path)
{
    std::istringstream in(slurp(path));
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

/** runs.csv without its CPU time and memory columns (filter_cpu_s .. peak_memory_mib). */
std::vector<std::string> withoutTimes(const std::string& path)
{
    std::vector<std::string> out;
    std::vector<bool> timing;  // per column: filter_cpu_s, filter_cpu_ms_per_step, peak_memory_mib
    for (const auto& l : lines(path))
    {
        std::stringstream ss(l);
        std::string kept, field;
        for (size_t i = 0; std::getline(ss, field, ','); i++)
        {
            if (out.empty())
                timing.push_back(field == "filter_cpu_s" || field == "filter_cpu_ms_per_step" ||
                                 field == "peak_memory_mib");
            if (i >= timing.size() || !timing[i]) kept += field + ",";
        }
        out.push_back(kept);
    }
    return out;
}

/** Whether a runs.csv or steps.csv row (dataset,method,seed,...) is of `seed`. */
bool ofSeed(const std::string& row, const std::string& seed)
{
    std::stringstream ss(row);
    std::string field;
    for (int i = 0; i < 3; i++) std::getline(ss, field, ',');
    return field == seed;
}
}  // namespace

TEST_CASE("compare resumes: complete jobs kept, an unfinished job redone, equal results",
          "[compare][resume]")
{
    clearInterrupt();
    const std::string dir = tempDir("resume");
    const CompareOptions opts = tinyComparison(dir, "ACSLAM, FastSLAM2@ACSLAM");
    std::ostringstream progress;
    runComparison(opts, Shard{}, dir + "/whole", progress, false);
    CHECK(progress.str().empty());
    const auto runs = lines(dir + "/whole/runs.csv");
    const auto steps = lines(dir + "/whole/steps.csv");
    REQUIRE(runs.size() == 7);

    // As a kill would leave it: seed 1 complete, seed 2's first method only, seed 2's steps,
    // and a line cut short.
    namespace fs = std::filesystem;
    fs::create_directories(dir + "/cut");
    fs::copy_file(dir + "/whole/compare-key.txt", dir + "/cut/compare-key.txt");
    {
        std::ofstream r(dir + "/cut/runs.csv");
        r << runs[0] << "\n" << runs[1] << "\n" << runs[2] << "\n" << runs[3] << "\n";
        r << runs[4].substr(0, 20);  // no newline
        std::ofstream s(dir + "/cut/steps.csv");
        for (const auto& l : steps)
            if (!ofSeed(l, "3")) s << l << "\n";
    }
    REQUIRE(ofSeed(runs[3], "2"));
    runComparison(opts, Shard{}, dir + "/cut", progress, false);
    CHECK(contains(progress.str(), "1 of 3 (dataset, seed) jobs already complete"));
    CHECK(withoutTimes(dir + "/cut/runs.csv") == withoutTimes(dir + "/whole/runs.csv"));
    CHECK(lines(dir + "/cut/steps.csv").size() == steps.size());
    CHECK(slurp(dir + "/cut/table_localization.csv") ==
          slurp(dir + "/whole/table_localization.csv"));

    // Run again: everything is kept, nothing is run.
    progress.str("");
    runComparison(opts, Shard{}, dir + "/cut", progress, false);
    CHECK(contains(progress.str(), "3 of 3 (dataset, seed) jobs already complete"));
    CHECK(withoutTimes(dir + "/cut/runs.csv") == withoutTimes(dir + "/whole/runs.csv"));

    // Without resume, or for another comparison, it starts afresh.
    progress.str("");
    runComparison(opts, Shard{}, dir + "/cut", progress, false, false);
    CHECK(progress.str().empty());
    runComparison(tinyComparison(dir, "ACSLAM"), Shard{}, dir + "/cut", progress, false);
    CHECK(progress.str().empty());
    CHECK(lines(dir + "/cut/runs.csv").size() == 4);
}

TEST_CASE("compare stops on an interrupt request, keeping what is complete", "[compare][resume]")
{
    const std::string dir = tempDir("resume_interrupt");
    const CompareOptions opts = tinyComparison(dir, "ACSLAM, FastSLAM2@ACSLAM");
    std::ostringstream progress;
    requestInterrupt();
    try
    {
        runComparison(opts, Shard{}, dir + "/out", progress, false);
        FAIL("no Interrupted thrown");
    }
    catch (const Interrupted& e)
    {
        CHECK(contains(e.what(), "0 of 3 (dataset, seed) jobs complete in"));
        CHECK(e.exitCode() == 1);  // no signal
    }
    clearInterrupt();
    CHECK(!std::filesystem::exists(dir + "/out/runs.csv"));
    CHECK(!std::filesystem::exists(dir + "/out/table_localization.csv"));
}
