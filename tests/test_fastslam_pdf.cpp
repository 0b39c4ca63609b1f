// SPDX-License-Identifier: BSD-3-Clause
/** @file test_fastslam_pdf.cpp
 * @brief FastSlamPdf on hand-made frames: invalid measurements and odometry, underflow,
 * per-range noise, powFactor, exclusive association, known-ID gates, landmark existence and
 * occlusion, tentative landmarks, the carried pose covariance, absurd odometry, and options set
 * in code checked before the first step.
 */
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CObservationBearingRange.h>

#include <cmath>
#include <functional>
#include <limits>
#include <tuple>

#include "filter/detail/StepTypes.h"
#include "rawlog_fixtures.h"
#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

TEST_CASE("the filter skips and counts measurements invalid under its own sensor limits",
          "[slam][bad-input]")
{
    FastSlamPdf pdf(5);
    pdf.options.algorithm = Algorithm::CESLAM;
    pdf.options.max_range = 5;  // overrides the observation's 10 m
    mrpt::bayes::CParticleFilter pf;
    pf.m_options.adaptiveSampleSize = true;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto sf = measurementFrame({{3.0f, 0.2f, -1}, {8.0f, 0.0f, -1}, {nan, 0.0f, -1}});
    pf.executeOn(pdf, nullptr, sf.get());
    CHECK(pdf.invalidMeasurements() == 2);
    CHECK(pdf.bestParticle().landmarks.size() == 1);
    CHECK(pdf.bestParticle().landmarks[0].mean.x() == Approx(3 * std::cos(0.2)));
}

TEST_CASE("a non-finite odometry increment is an error naming the rawlog entry",
          "[slam][bad-input]")
{
    Rawlog log;
    log.path = "made.rawlog";
    for (size_t k = 0; k < 2; k++)
    {
        Step s;
        s.frame = measurementFrame({{2.0f, 0.1f, -1}});
        s.entry = 2 * k + 1;
        log.steps.push_back(s);
    }
    log.steps[1].action = odometry(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    SlamConfig c;
    try
    {
        runSlam(c, log, {});
        FAIL("no error");
    }
    catch (const std::exception& e)
    {
        CHECK(contains(e.what(), "made.rawlog: entry 3: odometry increment"));
    }
}

TEST_CASE("a step where every particle's likelihood underflows recovers and is counted", "[slam]")
{
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        FastSlamPdf pdf(10);
        pdf.options.algorithm = a;
        pdf.options.use_landmark_ids = true;  // known_id_gate 0: the far-off one is applied
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        const auto move = odometry(0.1, 0, 0);
        pf.executeOn(pdf, move.get(), measurementFrame({{2.0f, 0.0f, 7}}).get());
        pf.executeOn(pdf, move.get(), measurementFrame({{2.0f, 0.0f, 7}}).get());
        CHECK(pdf.underflowSteps() == 0);
        // Landmark 7 seen 1.2 rad away from where it was: a Mahalanobis distance of ~600
        // sigma, a likelihood of about exp(-180000) for every particle.
        pf.executeOn(pdf, move.get(), measurementFrame({{2.0f, 1.2f, 7}}).get());
        CHECK(pdf.underflowSteps() == 1);
        for (const double w : pdf.logWeights()) CHECK(std::isfinite(w));
        const TPose2D p = pdf.weightedMeanPose();
        CHECK((std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.phi)));
    }
}

TEST_CASE("std_range_per_m: the range variance grows with the measured range", "[slam]")
{
    FastSlamPdf pdf(1);
    const auto sf = measurementFrame({{1.0f, 0.0f, -1}, {5.0f, 0.0f, -1}});
    pdf.options.std_range_per_m = 0.05;  // the observation's own sigma is 0.01 m
    const auto m = step::measurementsOf(pdf.options, *sf);
    REQUIRE(m.size() == 2);
    CHECK(m[0].R(0, 0) == Approx(mrpt::square(0.01 + 0.05 * 1.0)).epsilon(1e-6));
    CHECK(m[1].R(0, 0) == Approx(mrpt::square(0.01 + 0.05 * 5.0)).epsilon(1e-6));
    pdf.options.std_range = 0.1;  // an override of the base sigma too
    CHECK(step::measurementsOf(pdf.options, *sf)[1].R(0, 0) == Approx(mrpt::square(0.1 + 0.25)));
}

TEST_CASE("powFactor raises each step's likelihood to that power in the weights", "[slam]")
{
    std::vector<double> logW[2];
    for (int k = 0; k < 2; k++)
    {
        FastSlamPdf pdf(8);
        pdf.options.algorithm = Algorithm::FastSLAM2;
        pdf.setSeed(4);
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        pf.m_options.BETA = 0;  // never resample: the weights accumulate
        pf.m_options.powFactor = k == 0 ? 1.0 : 0.5;
        const auto move = odometry(0.1, 0, 0);
        pf.executeOn(pdf, move.get(),
                     measurementFrame({{2.0f, 0.1f, -1}, {3.0f, -0.4f, -1}}).get());
        pf.executeOn(pdf, move.get(),
                     measurementFrame({{1.9f, 0.1f, -1}, {2.9f, -0.4f, -1}}).get());
        logW[k] = pdf.logWeights();
    }
    REQUIRE(logW[0].size() == logW[1].size());
    for (size_t i = 0; i < logW[0].size(); i++) CHECK(logW[1][i] == Approx(0.5 * logW[0][i]));
}

TEST_CASE("exclusive_association: two measurements of one scan never update the same landmark",
          "[slam]")
{
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        for (const bool exclusive : {false, true})
        {
            INFO("exclusive_association " << exclusive);
            FastSlamPdf pdf(5);
            pdf.options.algorithm = a;
            pdf.options.exclusive_association = exclusive;
            pdf.setSeed(3);
            mrpt::bayes::CParticleFilter pf;
            pf.m_options.adaptiveSampleSize = true;
            const auto still = odometry(0, 0, 0);
            pf.executeOn(pdf, still.get(), measurementFrame({{2.0f, 0.0f, -1}}).get());
            // Both readings lie within the gate of the one landmark (the second 1 sigma off).
            pf.executeOn(pdf, still.get(),
                         measurementFrame({{2.0f, 0.0f, -1}, {2.01f, 0.0f, -1}}).get());
            for (const auto& p : pdf.m_particles)
                CHECK(p.d.landmarks.size() == (exclusive ? 2u : 1u));
        }
    }
}

TEST_CASE("known IDs: an innovation beyond known_id_gate is an outlier, weighed but not applied",
          "[slam]")
{
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        for (const double gate : {0.0, 10.0})
        {
            INFO("known_id_gate " << gate);
            FastSlamPdf pdf(10);
            pdf.options.algorithm = a;
            pdf.options.use_landmark_ids = true;
            pdf.options.known_id_gate = gate;
            pdf.setSeed(1);
            mrpt::bayes::CParticleFilter pf;
            pf.m_options.adaptiveSampleSize = true;
            const auto still = odometry(0, 0, 0);
            pf.executeOn(pdf, still.get(), measurementFrame({{2.0f, 0.0f, 7}}).get());
            std::vector<Vector2> before;
            for (const auto& p : pdf.m_particles) before.push_back(p.d.landmarks[0].mean);
            // Landmark 7 seen 0.5 rad away from where it is: ~50 sigma of the bearing noise.
            // (Equal weights after the first step: no resampling, the particles keep their
            // places.)
            pf.executeOn(pdf, still.get(), measurementFrame({{2.0f, 0.5f, 7}}).get());
            const bool gated = gate > 0;
            CHECK(pdf.outlierMeasurements() == Approx(gated ? 1.0 : 0.0));
            REQUIRE(pdf.m_particles.size() == before.size());
            for (size_t i = 0; i < before.size(); i++)
            {
                const auto& p = pdf.m_particles[i];
                // Not applied: the landmark stays put; applied: it moves towards the reading.
                CHECK(((p.d.landmarks[0].mean - before[i]).norm() < 1e-12) == gated);
                CHECK(std::isfinite(p.log_w));
            }
        }
    }
}

TEST_CASE("landmark existence prunes a landmark seen once and keeps those seen again", "[slam]")
{
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        FastSlamPdf pdf(10);
        pdf.options.algorithm = a;
        pdf.options.landmark_existence = true;
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        // The robot stands still (no action); the sensor sees 10 m, 180 deg.
        pf.executeOn(pdf, nullptr,
                     measurementFrame({{3.0f, 0.0f, -1}, {5.0f, 0.8f, -1}, {4.0f, -0.5f, -1}})
                         .get());  // the third is clutter, never seen again
        REQUIRE(pdf.bestParticle().landmarks.size() == 3);
        for (int k = 0; k < 5; k++)
            pf.executeOn(pdf, nullptr,
                         measurementFrame({{3.0f, 0.0f, -1}, {5.0f, 0.8f, -1}}).get());
        const auto& map = pdf.bestParticle().landmarks;
        REQUIRE(map.size() == 2);
        CHECK(map[0].mean.x() == Approx(3.0).margin(1e-6));
        CHECK(map[1].mean.norm() == Approx(5.0).margin(1e-6));
        CHECK(map[0].existence == Approx(pdf.options.existence_max));
        CHECK(pdf.prunedLandmarks() == pdf.particlesCount());  // one per particle
        // Unseen while in view: from 5 down by 1 per step, below 0.5 after the fifth.
        for (int k = 0; k < 4; k++) pf.executeOn(pdf, nullptr, measurementFrame({}).get());
        CHECK(pdf.bestParticle().landmarks.size() == 2);
        pf.executeOn(pdf, nullptr, measurementFrame({}).get());
        CHECK(pdf.bestParticle().landmarks.empty());
    }
}

TEST_CASE(
    "tentative landmarks: confirmed by re-observation, dropped when not, weightless until then",
    "[slam]")
{
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        FastSlamPdf pdf(10);
        pdf.options.algorithm = a;
        pdf.options.tentative_hits = 2;
        pdf.options.tentative_window = 3;
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        // Standing still: a landmark seen in every step, and one reading of clutter. The first
        // two steps are run without executeOn(), whose normalisation would set every weight to
        // 0 (the particles stand still, so all are alike): these weights are the raw factors.
        pdf.prediction_and_update_pfStandardProposal(
            nullptr, measurementFrame({{3.0f, 0.0f, -1}, {4.0f, -0.5f, -1}}).get(), pf.m_options);
        REQUIRE(pdf.bestParticle().landmarks.size() == 2);
        CHECK(pdf.bestParticle().tentative.size() == 2);
        // Its first re-observation, 2 sigma off, is still weighed as a new landmark: half the
        // first step's factor (two new landmarks), not the likelihood of the innovation.
        const std::vector<double> w0 = pdf.logWeights();
        pdf.prediction_and_update_pfStandardProposal(
            nullptr, measurementFrame({{3.02f, 0.0f, -1}}).get(), pf.m_options);
        const std::vector<double> w1 = pdf.logWeights();
        for (size_t i = 0; i < w1.size(); i++)
        {
            REQUIRE(std::abs(w0[i]) > 1);  // two new landmarks' factors, not a normalised 0
            CHECK(w1[i] - w0[i] == Approx(0.5 * w0[i]));
        }
        pf.executeOn(pdf, nullptr, measurementFrame({{3.0f, 0.0f, -1}}).get());
        CHECK(pdf.bestParticle().landmarks.size() == 2);  // the clutter's window is 3 steps
        pf.executeOn(pdf, nullptr, measurementFrame({{3.0f, 0.0f, -1}}).get());
        // Confirmed after two associations; the clutter, never re-observed, is gone.
        for (const auto& p : pdf.m_particles)
        {
            REQUIRE(p.d.landmarks.size() == 1);
            CHECK(p.d.landmarks[0].mean.x() == Approx(3.0).margin(0.05));
            CHECK(p.d.landmarks[0].hits == 3);
            CHECK(p.d.tentative.empty());
        }
        CHECK(pdf.prunedLandmarks() == pdf.particlesCount());
        // Once confirmed it stays, seen or not.
        for (int k = 0; k < 5; k++) pf.executeOn(pdf, nullptr, measurementFrame({}).get());
        CHECK(pdf.bestParticle().landmarks.size() == 1);
    }
}

TEST_CASE("landmark existence: a landmark hidden behind a nearer one gets no negative evidence",
          "[slam]")
{
    for (const double occluder : {0.0, 0.3})
    {
        INFO("occluder_radius " << occluder);
        FastSlamPdf pdf(3);
        pdf.options.algorithm = Algorithm::FastSLAM1;
        pdf.options.landmark_existence = true;
        pdf.options.occluder_radius = occluder;
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        // A pole at 3 m in front of one at 6 m; then only the near one is detected.
        pf.executeOn(pdf, nullptr, measurementFrame({{3.0f, 0.0f, -1}, {6.0f, 0.0f, -1}}).get());
        for (int k = 0; k < 6; k++)
            pf.executeOn(pdf, nullptr, measurementFrame({{3.0f, 0.0f, -1}}).get());
        CHECK(pdf.bestParticle().landmarks.size() == (occluder > 0 ? 2u : 1u));
    }
}

TEST_CASE("carry_pose_covariance: without corrections the pose prior accumulates the motion's",
          "[slam]")
{
    for (const Algorithm a : {Algorithm::CESLAM, Algorithm::ACSLAM})
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        for (const bool carry : {false, true})
        {
            INFO("carry_pose_covariance " << carry);
            FastSlamPdf pdf(4);
            pdf.options.algorithm = a;
            pdf.options.carry_pose_covariance = carry;
            mrpt::bayes::CParticleFilter pf;
            pf.m_options.adaptiveSampleSize = true;
            const auto forward = odometry(1.0, 0, 0);
            std::vector<double> trace;
            for (int k = 0; k < 3; k++)
            {
                pf.executeOn(pdf, forward.get(), measurementFrame({}).get());
                trace.push_back(pdf.m_particles[0].d.meanCov.trace());
            }
            REQUIRE(trace[0] > 0);
            if (carry)
            {
                CHECK(trace[1] > 1.9 * trace[0]);
                CHECK(trace[2] > 2.8 * trace[0]);
            }
            else
            {
                CHECK(trace[1] == Approx(trace[0]));
                CHECK(trace[2] == Approx(trace[0]));
            }
        }
    }
}

TEST_CASE("an absurd but finite odometry increment never makes a particle pose non-finite",
          "[slam][bad-input]")
{
    // Found by fuzzing: FastSLAM 2.0's innovation covariance lost positive definiteness by
    // rounding under a 1e30 m increment and the log of a negative determinant became a NaN pose.
    for (const Algorithm a : kAllAlgorithms)
    {
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a));
        FastSlamPdf pdf(5);
        pdf.options.algorithm = a;
        pdf.options.std_range = 1, pdf.options.std_bearing = 0.17, pdf.options.max_range = 50;
        pdf.options.field_of_view = 2 * M_PI;
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        for (int k = 0; k < 3; k++)
        {
            const auto move = k == 2 ? odometry(-3.14, -1e30, -2.56) : odometry(1, 0, 0.1);
            const auto sf = measurementFrame({{20.0f, 0.5f, -1}, {5.0f, -1.0f, -1}});
            try
            {
                pf.executeOn(pdf, k ? move.get() : nullptr, sf.get());
            }
            catch (const std::exception&)
            {
                continue;  // a clear error is fine too
            }
            for (const auto& p : pdf.m_particles)
            {
                INFO("step " << k << " pose " << p.d.pose.x << " " << p.d.pose.y << " "
                             << p.d.pose.phi);
                CHECK((std::isfinite(p.d.pose.x) && std::isfinite(p.d.pose.y) &&
                       std::isfinite(p.d.pose.phi)));
            }
        }
    }
}

namespace
{
/** The message loading `ini` gives (empty: none). */
std::string iniError(const std::string& ini)
{
    try
    {
        FastSlamPdf::TOptions o;
        o.loadFromConfigFile(mrpt::config::CConfigFileMemory(ini), "FastSLAM");
    }
    catch (const std::invalid_argument& e)
    {
        return e.what();
    }
    return {};
}
}  // namespace

TEST_CASE("options set in code fail before the first step, with the message an INI gets",
          "[slam][options]")
{
    const auto check = [](const std::string& ini, const std::function<void(FastSlamPdf&)>& set)
    {
        INFO(ini);
        const std::string expected = iniError(ini);
        REQUIRE_FALSE(expected.empty());
        FastSlamPdf pdf(5);
        set(pdf);
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.adaptiveSampleSize = true;
        // The step executeOn() runs (which wraps the message in MRPT's exception text).
        REQUIRE_THROWS_WITH(pdf.prediction_and_update_pfStandardProposal(
                                nullptr, measurementFrame({{3.0f, 0.0f, 1}}).get(), pf.m_options),
                            expected);
        CHECK(pdf.stepCount() == 0);
        CHECK(pdf.bestParticle().landmarks.empty());
    };
    // Rules between keys (the known-ID table cannot follow removed landmarks) ...
    check("[FastSLAM]\nuse_landmark_ids = true\ntentative_hits = 3\n",
          [](FastSlamPdf& p)
          {
              p.options.use_landmark_ids = true;
              p.options.tentative_hits = 3;
          });
    check("[FastSLAM]\nuse_landmark_ids = true\nlandmark_existence = true\n",
          [](FastSlamPdf& p)
          {
              p.options.use_landmark_ids = true;
              p.options.landmark_existence = true;
          });
    check("[FastSLAM]\nmin_particles = 30\n", [](FastSlamPdf& p) { p.options.min_particles = 30; });
    // ... and one key's own range, in degrees where the INI has degrees.
    check("[FastSLAM]\nfield_of_view_deg = 400\n",
          [](FastSlamPdf& p) { p.options.field_of_view = mrpt::DEG2RAD(400.0); });
    check("[FastSLAM]\nmotion_gaussian_a1 = -1\n",
          [](FastSlamPdf& p) { p.options.motion.gaussian_a1 = -1; });
    // Valid options pass (the defaults, and the same keys with IDs hidden).
    FastSlamPdf ok(5);
    ok.options.tentative_hits = 3;
    CHECK_NOTHROW(ok.options.validate());
}

TEST_CASE("kAllAlgorithms lists every registered algorithm once, in declaration order",
          "[slam][options]")
{
    const auto& names = mrpt::typemeta::TEnumType<Algorithm>::getBimap().m_v2k;
    CHECK(names.size() == kAllAlgorithms.size());
    for (size_t i = 0; i < kAllAlgorithms.size(); i++)
    {
        CHECK(static_cast<size_t>(kAllAlgorithms[i]) == i);
        Algorithm back{};
        CHECK(mrpt::typemeta::TEnumType<Algorithm>::getBimap().inverse(
            mrpt::typemeta::TEnumType<Algorithm>::value2name(kAllAlgorithms[i]), back));
        CHECK(back == kAllAlgorithms[i]);
    }
    CHECK(proposalOf(Algorithm::FastSLAM1) == Proposal::Odometry);
    CHECK(proposalOf(Algorithm::FastSLAM2) == Proposal::Sequential);
    CHECK(proposalOf(Algorithm::CESLAM) == Proposal::Correction);
    CHECK(proposalOf(Algorithm::ACSLAM) == Proposal::Correction);
}
