// SPDX-License-Identifier: BSD-3-Clause
/** @file test_progress.cpp
 * @brief The progress line (quiet off a terminal and during the first second, then an ETA),
 * and a run stopped by its step observer: incomplete, evaluated over the steps it did.
 */
#include <acslam/app/ProgressLine.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <sstream>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

TEST_CASE("progress line: nothing off a terminal or before a second, then step and ETA",
          "[progress]")
{
    std::ostringstream off;
    {
        ProgressLine p(off, false);
        p.update(50, 100, 5.0);
    }
    CHECK(off.str().empty());

    std::ostringstream out;
    ProgressLine p(out, true);
    p.update(1, 100, 0.5);  // the first second: quiet
    CHECK(out.str().empty());
    CHECK(!p.drawn());
    p.update(20, 100, 2.0);  // 20 % in 2 s: 8 s to go
    CHECK(out.str() ==
          "\r[######........................] step 20/100, 0m02s elapsed, ETA 0m08s   ");
    p.update(21, 100, 2.05);  // redrawn at most every 0.1 s
    CHECK(!contains(out.str(), "21/100"));
    p.update(100, 100, 10.0);
    CHECK(contains(out.str(),
                   "\r[##############################] step 100/100, 0m10s elapsed, "
                   "ETA 0m00s"));
    p.finish();
    CHECK(out.str().back() == '\n');
    CHECK(ProgressLine::duration(3725) == "1h02m");
    CHECK(ProgressLine::duration(59.6) == "1m00s");
}

TEST_CASE("a run its observer stops: the steps done, evaluated, complete = false", "[progress]")
{
    requireDemoDataset();
    const SlamConfig cfg = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth + "\n"));
    const RunInputs in = loadRunInputs(cfg);
    std::vector<size_t> seen;
    const SlamResult r = runSlam(cfg, in,
                                 [&](size_t done, size_t total)
                                 {
                                     CHECK(total == 250);
                                     seen.push_back(done);
                                     return done < 40;
                                 });
    CHECK(!r.complete);
    CHECK(r.steps.size() == 40);
    CHECK(seen.size() == 40);
    CHECK(seen.back() == 40);
    CHECK(r.evaluated_steps == 40);
    CHECK(r.position_rmse_m < 0.1);
    CHECK(contains(metricsJson(r), "\"complete\": false"));

    // The same first 40 steps as a whole run, which is complete.
    const SlamResult whole = runSlam(cfg, in);
    CHECK(whole.complete);
    CHECK(whole.steps.size() == 250);
    CHECK(whole.steps[39].pose.x == r.steps[39].pose.x);
    CHECK(contains(metricsJson(whole), "\"complete\": true"));

    // MRPT's EKF stops as well.
    SlamConfig ekf = cfg;
    ekf.run.method = Method::MRPT_EKF;
    const SlamResult e = runSlam(ekf, in, [](size_t done, size_t) { return done < 10; });
    CHECK(!e.complete);
    CHECK(e.steps.size() == 10);
}

TEST_CASE("a StepViewer sees every step with the filter and the records, and can stop the run",
          "[progress][live]")
{
    requireDemoDataset();
    const SlamConfig cfg = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth + "\n"));
    const RunInputs in = loadRunInputs(cfg);
    size_t views = 0, observed = 0;
    const SlamResult r = runSlam(
        cfg, in, [&](size_t, size_t) { return ++observed > 0; },
        [&](const StepView& v)
        {
            views++;
            CHECK(v.done == views);
            CHECK(v.total == 250);
            REQUIRE(v.records);
            CHECK(v.records->size() == v.done);
            REQUIRE(v.pdf);
            CHECK(v.pdf->particlesCount() == v.records->back().particles);
            CHECK(v.pdf->bestParticle().landmarks.size() == v.records->back().landmarks);
            return v.done < 30;
        });
    CHECK(views == 30);
    CHECK(observed == 30);  // the StepObserver first, then the viewer, each step
    CHECK(!r.complete);
    CHECK(r.steps.size() == 30);

    // A viewer that never stops: the same run as without one.
    const SlamResult whole = runSlam(cfg, in, {}, [](const StepView&) { return true; });
    const SlamResult plain = runSlam(cfg, in);
    CHECK(whole.complete);
    CHECK(whole.steps.back().pose.x == plain.steps.back().pose.x);
    CHECK(whole.landmarks.size() == plain.landmarks.size());

    // MRPT's methods have no state to show: the viewer is not called.
    SlamConfig ekf = cfg;
    ekf.run.method = Method::MRPT_EKF;
    size_t ekfViews = 0;
    const SlamResult e = runSlam(ekf, in, {}, [&](const StepView&) { return ++ekfViews > 0; });
    CHECK(e.complete);
    CHECK(ekfViews == 0);
}
