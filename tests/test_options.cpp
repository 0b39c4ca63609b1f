// SPDX-License-Identifier: BSD-3-Clause
/** @file test_options.cpp
 * @brief INI options: round trip, every ini/ file loads, misspelled keys and impossible values
 * are errors that name the key.
 */
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/system/filesystem.h>

#include <filesystem>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
std::string errorOf(const std::string& ini)
{
    try
    {
        SlamConfig::fromIni(mrpt::config::CConfigFileMemory(ini));
    }
    catch (const std::exception& e)
    {
        return e.what();
    }
    return "";
}
std::string dumped(const SlamConfig& c)
{
    mrpt::config::CConfigFileMemory m;
    c.saveToIni(m);
    return m.getContent();
}
}  // namespace

TEST_CASE("options: save, re-parse, load gives the same options", "[options]")
{
    SlamConfig c;
    c.pf.adaptiveSampleSize = true;
    c.pf.sampleSize = 13;
    c.slam.algorithm = Algorithm::FastSLAM2;
    c.slam.std_bearing = mrpt::DEG2RAD(0.7);
    c.slam.association_threshold_type = ThresholdType::LogLikelihood;
    c.slam.association_threshold = -7.5;
    c.slam.motion.motion_model = MotionModelType::Thrun;
    c.slam.sensor_pose = {0.2, -0.1, mrpt::DEG2RAD(10)};
    c.run.random_seed = 77;
    c.run.estimate = PoseEstimate::WeightedMean;
    const std::string text = dumped(c);
    const SlamConfig back = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(text));
    CHECK(back.pf.sampleSize == 13);
    CHECK(back.slam.algorithm == Algorithm::FastSLAM2);
    CHECK(back.slam.std_bearing == Approx(mrpt::DEG2RAD(0.7)));
    CHECK(back.slam.association_threshold_type == ThresholdType::LogLikelihood);
    CHECK(back.slam.association_threshold == -7.5);
    CHECK(back.slam.motion.motion_model == MotionModelType::Thrun);
    CHECK(back.slam.sensor_pose.phi == Approx(mrpt::DEG2RAD(10)));
    CHECK(back.run.random_seed == 77);
    CHECK(back.run.estimate == PoseEstimate::WeightedMean);
    CHECK(dumped(back) == text);
}

TEST_CASE("every ini/ file loads", "[options]")
{
    size_t n = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(ACSLAM_SOURCE_DIR) + "/ini"))
    {
        if (e.path().extension() != ".ini") continue;
        INFO(e.path());
        mrpt::config::CConfigFile ini(e.path().string());
        if (ini.sectionExists("Compare")) continue;  // comparison INIs: test_compare.cpp
        const SlamConfig c = SlamConfig::fromIni(ini, e.path().parent_path().string());
        if (e.path().filename() != "soak.ini")  // the soak simulates its input
            CHECK(!c.run.rawlog.empty());
        n++;
    }
    CHECK(n >= 4);
}

TEST_CASE("INI errors name the section and key", "[options][bad-input]")
{
    const std::string pf = "[PF_options]\nadaptiveSampleSize=true\nsampleSize=20\n";
    CHECK(
        contains(errorOf(pf + "[FastSLAM]\nstd_rnge = 0.1\n"), "[FastSLAM] std_rnge: unknown key"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nalgorithm = FastSLAM3\n"),
                   "[FastSLAM] algorithm = FastSLAM3: unknown value (valid: "));
    CHECK(
        contains(errorOf(pf + "[FastSLAM]\nmin_particles = 0\n"), "[FastSLAM] min_particles = 0"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nmin_particles = 30\n"),
                   "max_particles = 20: must be >= min_particles"));
    CHECK(
        contains(errorOf(pf + "[FastSLAM]\nstd_range = -0.5\n"), "std_range = -0.5: must be >= 0"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nstd_range = abc\n"),
                   "std_range = abc: not a finite number"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nkld_epsilon = 1.5\n"),
                   "[FastSLAM] kld_epsilon = 1.5: must be in (0, 1)"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\ncount_rule = Kld\nmax_particles = 15\n"),
                   "[PF_options] sampleSize = 20: the count rule starts with"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nmotion_gaussian_a3_deg = -2\n"),
                   "motion_gaussian_a3_deg = -2: must be >= 0"));  // in degrees, as written
    CHECK(
        SlamConfig::fromIni(mrpt::config::CConfigFileMemory(pf + "resamplingMethod = prResidual\n"))
            .pf.resamplingMethod == mrpt::bayes::CParticleFilter::prResidual);
    CHECK(
        contains(errorOf(pf + "[FastSLAM]\nfield_of_view_deg = 400\n"), "field_of_view_deg = 400"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nuse_landmark_ids = maybe\n"), "not a boolean"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nmotion_gaussian_a1 = -1\n"), "motion_gaussian_a1"));
    CHECK(contains(errorOf("[PF_options]\nadaptiveSampleSize=false\n"),
                   "[PF_options] adaptiveSampleSize = false: must be true"));
    CHECK(contains(errorOf("[PF_options]\nPF_algorithm=pfOptimalProposal\n"),
                   "PF_algorithm = pfOptimalProposal: must be pfStandardProposal"));
    CHECK(contains(errorOf("[PF_options]\nsampleSize=100\n"),
                   "[PF_options] sampleSize = 100: the count rule starts with"));
    CHECK(contains(errorOf("[PF_options]\nBETA=2\n"), "BETA = 2: must be in [0, 1]"));
    CHECK(contains(errorOf("[SLAM_App]\nrandom_seed=-3\n"), "random_seed = -3"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nlandmark_existence = true\nuse_landmark_ids = true\n"),
                   "[FastSLAM] landmark_existence = true: needs use_landmark_ids = false"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nexistence_prune_below = 1\n"),
                   "[FastSLAM] existence_prune_below = 1: must be < existence_hit"));
    CHECK(contains(errorOf(pf + "[FastSLAM]\nexistence_miss = 0\n"),
                   "[FastSLAM] existence_miss = 0: must be > 0"));
    CHECK(errorOf(pf) == "");
}
