// SPDX-License-Identifier: BSD-3-Clause
/** @file test_compare.cpp
 * @brief acslam-cli compare and merge on a tiny simulated dataset: every row and file, shards
 * merged equal the whole run, and bad comparison INIs.
 */
#include <acslam/evaluation/Compare.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{

/** A 12-step walled room with laser, and a comparison INI over it. */
std::string writeTinyComparison(const std::string& dir)
{
    std::ofstream(dir + "/tiny.ini") << "[Simulator]\n"
                                        "world_min_x = -4\nworld_min_y = -4\n"
                                        "world_max_x = 8\nworld_max_y = 4\n"
                                        "landmark_boxes = -3 -3 7 3 25\n"
                                        "commands = forward 0.5 x8, turn 30 x4\n"
                                        "max_range = 6\nlaser_max_range = 8\n"
                                        "[PF_options]\nsampleSize = 12\n"
                                        "[FastSLAM]\nmin_particles = 5\nmax_particles = 12\n"
                                        "[MRPT_RBPF]\nparticles = 5\n";
    std::ofstream(dir + "/compare.ini")
        << "[Compare]\n"
           "datasets = tiny\n"
           "methods = ACSLAM, FastSLAM2@ACSLAM, CESLAM@8, FastSLAM1, MRPT_EKF, MRPT_RBPF\n"
           "seeds = 1..2\nreference = FastSLAM2@ACSLAM\n"
           "[tiny]\nini = tiny.ini\nsimulate = true\n";
    return dir + "/compare.ini";
}

CompareOptions load(const std::string& path)
{
    return CompareOptions::fromIni(mrpt::config::CConfigFileMemory(slurp(path)),
                                   std::filesystem::path(path).parent_path().string());
}
}  // namespace

TEST_CASE("compare: every table row and figure, merge of shards equals the whole run", "[compare]")
{
    const std::string dir = tempDir("compare");
    const CompareOptions opts = load(writeTinyComparison(dir));
    REQUIRE(opts.methods.size() == 6);
    std::ostringstream progress;
    const std::string table = runComparison(opts, Shard{}, dir + "/all", progress, false);
    CHECK(progress.str().empty());  // quiet without a terminal

    const std::string loc = slurp(dir + "/all/table_localization.md");
    CHECK(loc == table);
    for (const char* m : {"| ACSLAM |", "| FastSLAM2@ACSLAM |", "| CESLAM@8 |", "| FastSLAM1 |",
                          "| MRPT_EKF |", "| MRPT_RBPF |"})
    {
        INFO(m);
        CHECK(contains(loc, std::string("| tiny ") + m + " 2 |"));
        CHECK(contains(slurp(dir + "/all/table_runtime.md"), std::string("| tiny ") + m + " 2 |"));
    }
    CHECK(contains(loc, "| 1.00 |"));  // the reference's own ratio
    for (const char* f :
         {"table_localization.csv", "table_runtime.csv", "runs.csv", "steps.csv",
          "fig3_error_vs_step_tiny.png", "fig_particles_tiny.png", "fig_accuracy_cpu_tiny.png",
          "fig_consistency_tiny.png", "fig2_tiny_ACSLAM.png", "fig2_tiny_FastSLAM2_ACSLAM.png",
          "fig2_tiny_MRPT_EKF.png", "fig2_tiny_MRPT_RBPF.png"})
    {
        INFO(f);
        CHECK(std::filesystem::file_size(dir + "/all/" + f) > 0);
    }
    // runs.csv: 6 methods x 2 seeds; the @ACSLAM count is ACSLAM's rounded mean of that seed.
    std::istringstream runs(slurp(dir + "/all/runs.csv"));
    std::string line;
    size_t rows = 0;
    std::getline(runs, line);
    while (std::getline(runs, line)) rows++;
    CHECK(rows == 12);

    // steps.csv: the filter's own 2 sigma of its position, for every method with a covariance
    // (all six: the particle filters' weighted cloud, the EKF's).
    std::istringstream stepRows(slurp(dir + "/all/steps.csv"));
    std::getline(stepRows, line);
    CHECK(line ==
          "dataset,method,seed,step,position_error_m,particles,ess,cpu_s,"
          "position_2sigma_m");
    std::set<std::string> withSigma;
    while (std::getline(stepRows, line))
    {
        const std::string sigma = line.substr(line.rfind(',') + 1);
        const size_t m = line.find(',') + 1;  // the method, the second field
        if (sigma != "nan" && std::stod(sigma) > 0)
            withSigma.insert(line.substr(m, line.find(',', m) - m));
    }
    CHECK(withSigma.size() == 6);

    // Two one-seed shards, merged: the same tables and per-run records as the two-seed run.
    runComparison(opts, Shard::parse("1/2"), dir + "/s1", progress, false);
    runComparison(opts, Shard::parse("2/2"), dir + "/s2", progress, false);
    CHECK(slurp(dir + "/s1/runs.csv") != slurp(dir + "/s2/runs.csv"));
    const std::string merged =
        renderReport({dir + "/s1", dir + "/s2"}, dir + "/merged", opts.reference);
    // CPU times and memory differ between runs; everything else is deterministic.
    const auto withoutTimes = [](const std::string& csvPath)
    {
        std::istringstream in(slurp(csvPath));
        std::vector<std::string> lines;
        std::string l;
        std::vector<bool>
            timing;  // per column: filter_cpu_s, filter_cpu_ms_per_step, peak_memory_mib
        while (std::getline(in, l))
        {
            std::vector<std::string> f;
            std::stringstream ss(l);
            for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
            if (timing.empty())
                for (const auto& name : f)
                    timing.push_back(name == "filter_cpu_s" || name == "filter_cpu_ms_per_step" ||
                                     name == "peak_memory_mib");
            REQUIRE(f.size() <= timing.size());
            std::string kept;
            for (size_t i = 0; i < f.size(); i++)
                if (!timing[i]) kept += f[i] + ",";
            lines.push_back(kept);
        }
        std::sort(lines.begin(), lines.end());  // the same runs, in any order
        return lines;
    };
    CHECK(withoutTimes(dir + "/merged/runs.csv") == withoutTimes(dir + "/all/runs.csv"));
    CHECK(slurp(dir + "/merged/table_localization.csv") ==
          slurp(dir + "/all/table_localization.csv"));
    CHECK(merged == table);
    CHECK(std::filesystem::exists(dir + "/merged/fig2_tiny_ACSLAM.png"));
    CHECK(std::filesystem::exists(dir + "/merged/fig3_error_vs_step_tiny.png"));

    // A shard of an older version (steps.csv without position_2sigma_m) still merges: its 2
    // sigma is nan, the figure is drawn from the other shard's; from it alone, no figure.
    {
        std::istringstream in(slurp(dir + "/s1/steps.csv"));
        std::ofstream out(dir + "/s1/steps.csv");
        for (std::string l; std::getline(in, l);) out << l.substr(0, l.rfind(',')) << "\n";
    }
    CHECK(renderReport({dir + "/s1", dir + "/s2"}, dir + "/merged-old", opts.reference) == table);
    std::istringstream merged2(slurp(dir + "/merged-old/steps.csv"));
    size_t nan = 0, finite = 0;
    std::getline(merged2, line);
    while (std::getline(merged2, line))
        (line.substr(line.rfind(',') + 1) == "nan" ? nan : finite)++;
    CHECK(nan > 0);
    CHECK(finite > 0);
    CHECK(std::filesystem::exists(dir + "/merged-old/fig_consistency_tiny.png"));
    renderReport({dir + "/s1"}, dir + "/old-only", opts.reference);
    CHECK(std::filesystem::exists(dir + "/old-only/fig3_error_vs_step_tiny.png"));
    CHECK(!std::filesystem::exists(dir + "/old-only/fig_consistency_tiny.png"));

    // A shard merged twice is an error naming the run.
    CHECK_THROWS_WITH(renderReport({dir + "/s1", dir + "/s1"}, dir + "/bad", opts.reference),
                      Catch::Matchers::Contains("is also in another input"));
}

TEST_CASE("compare: bad comparison INIs name the section and key", "[compare][bad-input]")
{
    const std::string dir = tempDir("compare_bad");
    std::ofstream(dir + "/run.ini") << "[SLAM_App]\n";
    const auto parse = [&](const std::string& text)
    { CompareOptions::fromIni(mrpt::config::CConfigFileMemory(text), dir); };
    using Catch::Matchers::Contains;
    const std::string ds = "[d]\nini = run.ini\n";
    CHECK_THROWS_WITH(parse("[SLAM_App]\n"), Contains("no [Compare] section"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM\nsedes = 1..3\n" + ds),
                      Contains("[Compare] sedes = 1..3: unknown key"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = e\nmethods = ACSLAM\n" + ds),
                      Contains("no section [e]"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = FastSLAM3\n" + ds),
                      Contains("'FastSLAM3': unknown method"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = FastSLAM2@ACSLAM, ACSLAM\n" + ds),
                      Contains("needs ACSLAM listed before it"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = FastSLAM2@0\n" + ds),
                      Contains("positive integer"));
    CHECK_THROWS_WITH(
        parse("[Compare]\ndatasets = d\nmethods = ACSLAM, FastSLAM2@ACSLAM:Paper\n" + ds),
        Contains("needs ACSLAM:Paper listed before it"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM:Papr\n" + ds),
                      Contains("a preset (':Paper')"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = MRPT_EKF:Paper\n" + ds),
                      Contains("a preset (':Paper')"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM, ACSLAM\n" + ds),
                      Contains("'ACSLAM' is listed twice"));
    {
        const CompareOptions o = CompareOptions::fromIni(
            mrpt::config::CConfigFileMemory(
                "[Compare]\ndatasets = d\nmethods = ACSLAM:Paper, FastSLAM2@ACSLAM:Paper\n"
                "reference = ACSLAM:Paper\n" +
                ds),
            dir);
        REQUIRE(o.methods.size() == 2);
        CHECK(o.methods[0].name == "ACSLAM");
        CHECK((o.methods[0].preset && *o.methods[0].preset == Preset::Paper));
        CHECK(o.methods[1].name == "FastSLAM2");
        CHECK(!o.methods[1].preset);
        CHECK(o.methods[1].particlesFrom == "ACSLAM:Paper");
    }
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM\nseeds = 5..2\n" + ds),
                      Contains("[Compare] seeds"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM\n[d]\nini = none.ini\n"),
                      Contains("none.ini"));
    CHECK_THROWS_WITH(
        parse("[Compare]\ndatasets = d\nmethods = ACSLAM\nreference = FastSLAM2\n" + ds),
        Contains("[Compare] reference = FastSLAM2: must be one of the methods"));
    CHECK_THROWS_WITH(
        parse("[Compare]\ndatasets = d\nmethods = ACSLAM\n" + ds + "set = FastSLAM\n"),
        Contains("[d] set = FastSLAM: items are 'Section.key value'"));
    CHECK_THROWS_WITH(parse("[Compare]\ndatasets = d\nmethods = ACSLAM\n" + ds + "simulat = 1\n"),
                      Contains("[d] simulat = 1: unknown key (ini, simulate, set)"));
    CHECK_THROWS_WITH(Shard::parse("3/2"), Contains("--shard 3/2"));
    CHECK_THROWS_WITH(Shard::parse("1/x"), Contains("K/N"));
    CHECK_THROWS_WITH(renderReport({dir + "/nothing"}, dir + "/out", "FastSLAM2"),
                      Contains("nothing/runs.csv: no such file"));
}

TEST_CASE("every ini/ comparison INI loads, with its datasets' run INIs", "[compare]")
{
    size_t n = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(ACSLAM_SOURCE_DIR) + "/ini"))
    {
        mrpt::config::CConfigFile ini(e.path().string());
        if (!ini.sectionExists("Compare")) continue;
        INFO(e.path());
        const CompareOptions o = CompareOptions::fromIni(ini, e.path().parent_path().string());
        CHECK(!o.methods.empty());
        for (const auto& d : o.datasets)
            CHECK_NOTHROW(SlamConfig::fromIni(mrpt::config::CConfigFile(d.ini), "."));
        n++;
    }
    CHECK(n >= 4);
}
