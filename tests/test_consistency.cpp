// SPDX-License-Identifier: BSD-3-Clause
/** @file test_consistency.cpp
 * @brief The honesty of the stated uncertainty: the coverage and error-over-std metrics, the
 * particles' genealogy (common-ancestor depth), adaptive likelihood flattening, and the drift
 * covariance (its chain model by hand, and on the paper world: the same estimates, a 95 % ellipse
 * that holds the truth).
 */
#include <acslam/data/RawlogReader.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/Drift.h>
#include <acslam/filter/Flattening.h>
#include <acslam/filter/Genealogy.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/obs/CSensoryFrame.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "rawlog_fixtures.h"
#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

TEST_CASE("coverage and median error over std of hand-made steps", "[metrics][consistency]")
{
    SlamResult r;
    // Position errors 1, 2, 3, 4 m (in x) under P = diag(1, 1): position NEES 1, 4, 9, 16, of
    // which 1 and 4 are within 5.991; error / sqrt(trace P) = e / sqrt(2).
    for (int k = 1; k <= 4; k++)
    {
        StepRecord s;
        s.pose = {static_cast<double>(k), 0, 0};
        s.pose_cov = Matrix3(Vector3(1, 1, 0.01).asDiagonal());
        r.steps.push_back(s);
        r.odometryPath.push_back({0, 0, 0});
    }
    StepRecord none;  // a step without a covariance counts in neither
    none.pose = {100, 0, 0};
    r.steps.push_back(none);
    r.odometryPath.push_back({0, 0, 0});
    const std::vector<std::optional<TPose2D>> truth(5, TPose2D{0, 0, 0});
    evaluate(r, truth, GroundTruthAlignment::None, false);
    CHECK(r.position_coverage_95 == Approx(0.5));
    CHECK(r.median_error_over_std == Approx(2.5 / std::sqrt(2.0)));  // between 2 and 3
    // The ellipse, not the circle: an error along the tight axis is outside.
    r.steps.resize(1), r.odometryPath.resize(1);
    r.steps[0].pose = {0, 1, 0};
    r.steps[0].pose_cov = Matrix3(Vector3(100, 0.01, 0.01).asDiagonal());
    evaluate(r, {TPose2D{0, 0, 0}}, GroundTruthAlignment::None, false);
    CHECK(r.position_coverage_95 == 0);
    // No covariance anywhere: NaN, not 0.
    r.steps[0].pose_cov.reset();
    evaluate(r, {TPose2D{0, 0, 0}}, GroundTruthAlignment::None, false);
    CHECK(std::isnan(r.position_coverage_95));
    CHECK(std::isnan(r.median_error_over_std));
}

TEST_CASE("genealogy: the depth of the most recent common ancestor", "[consistency]")
{
    Genealogy g;
    CHECK(g.commonAncestorDepth(0, 4) == 1);  // never resampled: the initial state, 1 step back
    g.resampled(1, {0, 0, 1, 1});             // two lineages
    CHECK(g.commonAncestorDepth(1, 4) == 2);
    g.resampled(2, {0, 1, 0, 1});  // parents 0 and 1 of step 1 are both copies of particle 0
    CHECK(g.commonAncestorDepth(2, 4) == 2);  // that particle of step 0
    CHECK(g.commonAncestorDepth(3, 4) == 3);  // a step without resampling: one deeper
    g.resampled(4, {2, 2, 2, 2});             // all copies of one particle of step 3
    CHECK(g.commonAncestorDepth(4, 4) == 1);
    CHECK(g.commonAncestorDepth(4, 1) == 0);  // one particle is its own ancestor
    // Lineages that never merge within the kept resamplings: the depth to the oldest kept.
    Genealogy h;
    std::vector<size_t> identity(3);
    std::iota(identity.begin(), identity.end(), 0);
    for (size_t s = 0; s < Genealogy::kMaxEvents + 10; s++) h.resampled(s, identity);
    CHECK(h.commonAncestorDepth(Genealogy::kMaxEvents + 9, 3) == Genealogy::kMaxEvents);
}

TEST_CASE("adaptive likelihood flattening keeps the step's conditional ESS at the floor",
          "[consistency]")
{
    const std::vector<double> before(4, 0.0), step = {0, -10, -10, -10};
    CHECK(conditionalEssShare(before, {1, 1, 1, 1}, 1.0) == Approx(1.0));
    const double full = conditionalEssShare(before, step, 1.0);
    CHECK(full < 0.3);  // one particle takes nearly all the weight
    CHECK(flatteningExponent(before, step, 0.0, 1.0) == 1.0);  // off
    CHECK(flatteningExponent(before, step, 0.2, 1.0) == 1.0);  // already above the floor
    CHECK(flatteningExponent(before, step, 0.5, 0.1) <= 0.1);  // never above powFactor
    // By hand: with q = exp(-10 e), the share is (1 + 3q)^2 / (4 (1 + 3 q^2)); at 0.8,
    // 0.6 q^2 - 6 q + 2.2 = 0, so q = (6 - sqrt(30.72)) / 1.2 and e = -ln(q) / 10 = 0.0964.
    const double q = (6 - std::sqrt(30.72)) / 1.2;
    CHECK(conditionalEssShare(before, step, -std::log(q) / 10) == Approx(0.8));
    const double e = flatteningExponent(before, step, 0.8, 1.0);
    CHECK(e == Approx(-std::log(q) / 10).epsilon(2e-3));  // bisection to a relative 1e-3
    CHECK(e <= -std::log(q) / 10);                        // from below: the share holds
    // Offsets of either log-weight vector change nothing.
    const std::vector<double> shifted = {5, 5, 5, 5}, stepShifted = {-3, -13, -13, -13};
    CHECK(flatteningExponent(shifted, stepShifted, 0.8, 1.0) == Approx(e));
    // The weights before the step count: a particle already negligible does not hold it back.
    const std::vector<double> uneven = {0, -50, -50, -50};
    CHECK(conditionalEssShare(uneven, step, 1.0) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("drift covariance: grown by motion, reset by the best-anchored landmark, never fused",
          "[consistency]")
{
    // Straight ahead 10 m with a heading variance v: the lateral variance grows by 100 v.
    const double v = 1e-4;
    Matrix3 D = Matrix3::Zero();
    D(2, 2) = v;
    const Matrix3 moved = predictDrift(D, {0, 0, 0}, {10, 0, 0}, Matrix3::Zero());
    CHECK(moved(1, 1) == Approx(100 * v));
    CHECK(moved(0, 0) == Approx(0).margin(1e-15));
    CHECK(moved(2, 2) == Approx(v));
    // A landmark mapped from the origin with that covariance, seen again from (10, 0): its
    // heading error turns the 10 m since, as the motion did.
    Landmark early, late;
    anchorLandmark(early, {0, 0, 0}, D);
    Matrix3 big = Matrix3(Vector3(1, 1, 1e-2).asDiagonal());
    anchorLandmark(late, {9, 0, 0}, big);
    {
        DriftUpdate u;
        u.observe(early, {10, 0, 0});
        const Matrix3 after = u.result(big);
        CHECK(after(1, 1) == Approx(100 * v));
        CHECK(after(2, 2) == Approx(v));
    }
    {  // Of two landmarks the better anchored sets it, alone: no fusion below it.
        DriftUpdate u;
        u.observe(late, {10, 0, 0});
        u.observe(early, {10, 0, 0});
        CHECK(u.result(big)(1, 1) == Approx(100 * v));
    }
    {  // A landmark anchored worse than the drift grown so far leaves it.
        DriftUpdate u;
        u.observe(late, {10, 0, 0});
        CHECK(u.result(moved) == moved);
    }
}

TEST_CASE("paper world: the drift covariance keeps every estimate and holds the truth",
          "[consistency][slam]")
{
    const Rawlog log = readRawlog(std::string(ACSLAM_SOURCE_DIR) + "/datasets/paper-world.rawlog");
    const auto truth = loadRobotPath(std::string(ACSLAM_SOURCE_DIR) +
                                     "/datasets/paper-world_ground_truth_robot_path.txt");
    for (Algorithm a : {Algorithm::FastSLAM2, Algorithm::ACSLAM})
    {
        SlamConfig c;
        c.slam.algorithm = a;
        c.run.random_seed = 1;
        c.slam.drift_covariance = false;
        const SlamResult off = runSlam(c, log, relativeToFirst(truth));
        c.slam.drift_covariance = true;
        const SlamResult on = runSlam(c, log, relativeToFirst(truth));
        INFO(mrpt::typemeta::TEnumType<Algorithm>::value2name(a)
             << ": coverage " << off.position_coverage_95 << " -> " << on.position_coverage_95
             << ", median error/std " << off.median_error_over_std << " -> "
             << on.median_error_over_std);
        REQUIRE(on.steps.size() == off.steps.size());
        for (size_t k = 0; k < on.steps.size(); k++)
        {
            CHECK(on.steps[k].pose.x == off.steps[k].pose.x);
            CHECK(on.steps[k].pose.y == off.steps[k].pose.y);
        }
        CHECK(on.landmarks.size() == off.landmarks.size());
        CHECK(off.position_coverage_95 < 0.5);  // the collapsed cloud: overconfident
        CHECK(on.position_coverage_95 >= 0.85);
        CHECK(on.median_error_over_std < 1.5);
        // The genealogy is reported at every step, within its bounds.
        for (size_t k = 0; k < on.steps.size(); k++)
        {
            REQUIRE(on.steps[k].ancestor_depth);
            CHECK(*on.steps[k].ancestor_depth >= 1);
            CHECK(*on.steps[k].ancestor_depth <= k + 1);
        }
    }
}

TEST_CASE(
    "paper world: adaptive likelihood flattening lowers the exponent on some steps, keeps lineages",
    "[consistency][slam]")
{
    const Rawlog log = readRawlog(std::string(ACSLAM_SOURCE_DIR) + "/datasets/paper-world.rawlog");
    SlamConfig c;
    c.slam.algorithm = Algorithm::FastSLAM2;
    c.run.random_seed = 1;
    const auto meanDepth = [](const SlamResult& r)
    {
        double sum = 0;
        for (const StepRecord& s : r.steps) sum += static_cast<double>(*s.ancestor_depth);
        return sum / static_cast<double>(r.steps.size());
    };
    const SlamResult plain = runSlam(c, log, {});
    for (const StepRecord& s : plain.steps) CHECK(*s.weight_exponent == 1.0);
    c.slam.flattening_ess_floor = 0.95;
    const SlamResult flattened = runSlam(c, log, {});
    size_t lowered = 0;
    for (const StepRecord& s : flattened.steps)
    {
        CHECK(*s.weight_exponent > 0);
        CHECK(*s.weight_exponent <= 1.0);
        lowered += *s.weight_exponent < 1.0;
    }
    INFO("steps flattened " << lowered << ", mean ancestor depth " << meanDepth(plain) << " -> "
                            << meanDepth(flattened));
    CHECK(lowered > 10);
    CHECK(meanDepth(flattened) > 1.5 * meanDepth(plain));
}

TEST_CASE("Tournament resampling: the ancestor depth of a run, traced by hand", "[consistency]")
{
    // Each particle carries a tag (newLandmarkStep, untouched without measurements): set to its
    // index before a step, it names after the step the parent each particle was copied from.
    FastSlamPdf pdf(6);
    pdf.options.algorithm = Algorithm::FastSLAM1;
    pdf.options.resampling_schedule = ResamplingSchedule::EveryStep;
    pdf.options.resampling_selection = ResamplingSelection::Tournament;
    pdf.options.drift_covariance = false;
    pdf.setSeed(3);
    mrpt::bayes::CParticleFilter pf;
    pf.m_options.adaptiveSampleSize = true;
    mrpt::random::CRandomGenerator rng(5);
    const auto empty = mrpt::obs::CSensoryFrame::Create();
    std::vector<std::vector<uint32_t>> parents(1);  // parents[k]: of the resampling at step k
    size_t unsortedDraws = 0;
    for (size_t k = 0; k < 12; k++)
    {
        for (size_t i = 0; i < pdf.m_particles.size(); i++)
        {
            pdf.m_particles[i].d.newLandmarkStep = static_cast<uint32_t>(i);
            pdf.m_particles[i].log_w = rng.drawUniform(-3.0, 0.0);
        }
        const std::vector<double> logW = pdf.logWeights();
        pf.executeOn(pdf, nullptr, empty.get());
        if (k == 0) continue;
        std::vector<uint32_t> tags;
        for (const auto& p : pdf.m_particles) tags.push_back(p.d.newLandmarkStep);
        parents.push_back(tags);
        // What a tournament of these weights draws comes unsorted most of the time: the case.
        mrpt::random::CRandomGenerator probe(k);
        const auto drawn = tournamentSelection(logW, 6, 2, probe);
        unsortedDraws += !std::is_sorted(drawn.begin(), drawn.end());
        // By hand: the distinct ancestors of today's particles, one resampling back at a time.
        std::vector<uint32_t> lineages(pdf.m_particles.size());
        std::iota(lineages.begin(), lineages.end(), 0u);
        size_t depth = k + 1;
        for (size_t j = k; j >= 1; j--)
        {
            std::vector<uint32_t> next;
            for (const uint32_t i : lineages) next.push_back(parents[j][i]);
            std::sort(next.begin(), next.end());
            next.erase(std::unique(next.begin(), next.end()), next.end());
            lineages = next;
            if (lineages.size() == 1)
            {
                depth = k + 1 - j;
                break;
            }
        }
        INFO("step " << k);
        CHECK(pdf.commonAncestorDepth() == depth);
    }
    CHECK(unsortedDraws > 5);
}

TEST_CASE("drift covariance: an anchor whose covariance is not finite never resets the drift",
          "[consistency]")
{
    Landmark lm;
    Matrix3 C = Matrix3::Identity();
    C(0, 0) = std::numeric_limits<double>::quiet_NaN();
    anchorLandmark(lm, {1, 2, 0}, C);
    CHECK(lm.anchor.x == 1.0f);
    CHECK_FALSE(lm.anchor.covariance().allFinite());  // unknown, not zero (known exactly)
    DriftUpdate u;
    u.observe(lm, {5, 2, 0});
    const Matrix3 D = Matrix3(Vector3(4, 4, 0.1).asDiagonal());
    CHECK(u.result(D) == D);
    // A finite anchor does (the landmark was mapped with no drift).
    Landmark known;
    anchorLandmark(known, {1, 2, 0}, Matrix3::Zero());
    DriftUpdate v;
    v.observe(known, {5, 2, 0});
    CHECK(v.result(D) == Matrix3::Zero());
}

TEST_CASE(
    "drift covariance: a landmark created in a re-observing step records the drift "
    "predicted before the reset (Drift.h: measured)",
    "[consistency]")
{
    FastSlamPdf pdf(1);
    pdf.options.algorithm = Algorithm::FastSLAM1;  // maps from the drawn pose: no Gaussian term
    pdf.options.use_landmark_ids = true;
    mrpt::bayes::CParticleFilter pf;
    pf.m_options.adaptiveSampleSize = true;
    pf.executeOn(pdf, nullptr,
                 measurementFrame({{2.0f, 0.0f, 1}}).get());  // landmark 1, no drift yet
    const auto empty = mrpt::obs::CSensoryFrame::Create();
    for (int k = 0; k < 5; k++) pf.executeOn(pdf, odometry(0.3, 0, 0).get(), empty.get());
    const Matrix3 grown = pdf.bestParticle().drift;
    REQUIRE(grown.trace() > 0);
    // Back at landmark 1 (which resets the drift) while landmark 2 is seen for the first time,
    // measured before it in the scan.
    pf.executeOn(pdf, odometry(0, 0, 0).get(),
                 measurementFrame({{2.0f, 0.5f, 2}, {1.0f, 0.0f, 1}}).get());
    const FastSlamParticle& p = pdf.bestParticle();
    REQUIRE(p.landmarks.size() == 2);
    CHECK(p.drift.trace() < 1e-3 * grown.trace());  // reset by landmark 1's anchor
    // Landmark 2 records the drift grown up to this step and its motion (no less than `grown`),
    // not the reset one: the reset one made the paper world's ellipses overconfident.
    const Matrix3 anchored = p.landmarks[1].anchor.covariance();
    CHECK(anchored.trace() >= grown.trace());
    CHECK(anchored.trace() < 1.5 * grown.trace());
}

TEST_CASE("the filter checks its options before every step, not only the first",
          "[consistency][options]")
{
    FastSlamPdf pdf(2);
    mrpt::bayes::CParticleFilter pf;
    pf.m_options.adaptiveSampleSize = true;
    const auto sf = measurementFrame({{2.0f, 0.0f, -1}});
    pf.executeOn(pdf, nullptr, sf.get());
    pdf.options.association_threshold = -1;  // changed in code after the first step
    CHECK_THROWS_WITH(pf.executeOn(pdf, nullptr, sf.get()),
                      Catch::Contains("association_threshold = -1: must be > 0"));
    pdf.options.association_threshold = 3.7;
    pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfOptimalProposal;
    CHECK_THROWS_WITH(pf.executeOn(pdf, nullptr, sf.get()),
                      Catch::Contains("set PF_algorithm = pfStandardProposal"));
}

TEST_CASE("estimate BestParticle: each step's covariance is about the best particle",
          "[consistency][slam]")
{
    const Rawlog log = readRawlog(std::string(ACSLAM_SOURCE_DIR) + "/datasets/paper-world.rawlog");
    SlamConfig c;
    c.slam.algorithm = Algorithm::FastSLAM2;
    c.run.estimate = PoseEstimate::BestParticle;
    RunInputs in;
    in.rawlog = log;
    size_t checked = 0, apart = 0;
    const SlamResult r = runSlam(
        c, in, {},
        [&](const StepView& v)
        {
            const StepRecord& rec = v.records->back();
            const TPose2D best = v.pdf->bestParticle().mean;
            CHECK(rec.pose.x == best.x);
            const Matrix3 want = v.pdf->poseCovarianceAbout(best);
            CHECK((*rec.pose_cov - want).cwiseAbs().maxCoeff() <= 1e-12 * want.norm());
            // Where the best particle is off the weighted mean, that is not the mean's.
            apart += (*rec.pose_cov - v.pdf->weightedPoseCovariance()).norm() > 1e-9 * want.norm();
            checked++;
            return true;
        });
    CHECK(checked == r.steps.size());
    CHECK(apart > checked / 2);
}
