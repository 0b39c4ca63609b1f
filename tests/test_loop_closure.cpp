// SPDX-License-Identifier: BSD-3-Clause
/** @file test_loop_closure.cpp
 * @brief The path's drift sums against brute force, its copy-on-write and window, the joint
 * compatibility search, the relaxation and merging of a closure, and loop closure in the filter
 * on the bundled long-loop dataset.
 */
#include <acslam/data/RawlogReader.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/JointCompatibility.h>
#include <acslam/filter/LoopClosure.h>
#include <acslam/filter/SharedPath.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/random/RandomGenerators.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** A wiggly path of n steps with a different noise each step. */
struct TestPath
{
    std::vector<TPose2D> poses;
    std::vector<Matrix3> noise;
};

TestPath makePath(size_t n, uint32_t seed)
{
    mrpt::random::CRandomGenerator rng(seed);
    TestPath t;
    TPose2D x{3, -2, 0.3};
    for (size_t k = 0; k < n; k++)
    {
        x = compose(x, {0.5 + 0.1 * rng.drawUniform(0, 1), 0, 0.2 * rng.drawUniform(-1, 1)});
        t.poses.push_back(x);
        Matrix3 A = Matrix3::Random() * 0.05;
        t.noise.push_back(A * A.transpose() + 1e-4 * Matrix3::Identity());
    }
    return t;
}

/** sum over j in (a, b] of G_bj N_j G_lj^T, the lever of each step's heading error. */
Matrix3 bruteCross(const TestPath& t, size_t a, size_t b, const Vector2& atB,
                   const Vector2& atLater)
{
    Matrix3 C = Matrix3::Zero();
    for (size_t j = a + 1; j <= b; j++)
    {
        const auto G = [&](const Vector2& at)
        {
            Matrix3 g = Matrix3::Identity();
            g(0, 2) = -(at.y() - t.poses[j].y);
            g(1, 2) = at.x() - t.poses[j].x;
            return g;
        };
        C += G(atB) * t.noise[j] * G(atLater).transpose();
    }
    return C;
}

Vector2 at(const TPose2D& p)
{
    return {p.x, p.y};
}
}  // namespace

TEST_CASE("SharedPath: drift and cross-covariance equal the brute-force sums", "[closure]")
{
    const TestPath t = makePath(200, 3);
    SharedPath path;
    for (size_t k = 0; k < t.poses.size(); k++)
        path.push_back(t.poses[k], t.noise[k], 0.5 * t.noise[k], 0);
    REQUIRE(path.begin() == 0);
    REQUIRE(path.end() == 200);
    for (const auto& [a, b] : {std::pair<size_t, size_t>{0, 199}, {17, 130}, {50, 51}, {90, 90}})
    {
        const Vector2 pb = at(t.poses[b]), far(40, -7);
        const Matrix3 d = path.drift(a, b, pb), ref = bruteCross(t, a, b, pb, pb);
        CHECK((d - ref).norm() <= 1e-9 * (1 + ref.norm()));
        const Matrix3 c = path.cross(a, b, pb, far), cref = bruteCross(t, a, b, pb, far);
        CHECK((c - cref).norm() <= 1e-9 * (1 + cref.norm()));
        // The posterior sums hold the other noise (half of it here).
        const Matrix3 dp = path.drift(a, b, pb, PathNoise::Posterior);
        CHECK((dp - 0.5 * ref).norm() <= 1e-9 * (1 + ref.norm()));
    }
    // The drift grows with every step (it is a sum of covariances).
    const Vector2 p = at(t.poses[199]);
    const Eigen::SelfAdjointEigenSolver<Matrix3> e(path.drift(10, 199, p) - path.drift(60, 199, p));
    CHECK(e.eigenvalues().minCoeff() >= -1e-9);
    CHECK(path[199].travelled > 90);
    CHECK(path[199].travelled < 130);
}

TEST_CASE("SharedPath: copies share chunks, a write stays in its copy, the window drops steps",
          "[closure]")
{
    const TestPath t = makePath(300, 4);
    SharedPath a;
    for (size_t k = 0; k < 150; k++) a.push_back(t.poses[k], t.noise[k], t.noise[k], 0);
    SharedPath b = a;
    a.rewrite(20, [](size_t, const TPose2D& x) { return TPose2D{x.x + 1, x.y, x.phi}; });
    CHECK(a[100].pose.x == t.poses[100].x + 1);
    CHECK(b[100].pose.x == t.poses[100].x);  // the copy kept its own
    CHECK(a[20].pose.x == t.poses[20].x);    // the anchor stays
    // The sums follow the new poses.
    TestPath moved = t;
    for (size_t k = 21; k < 150; k++) moved.poses[k].x += 1;
    const Vector2 p = at(moved.poses[149]);
    const Matrix3 ref = bruteCross(moved, 5, 149, p, p);
    CHECK((a.drift(5, 149, p) - ref).norm() <= 1e-9 * (1 + ref.norm()));

    SharedPath w;
    for (size_t k = 0; k < 300; k++) w.push_back(t.poses[k], t.noise[k], t.noise[k], 100);
    CHECK(w.end() == 300);
    CHECK(w.begin() > 0);
    CHECK(w.end() - w.begin() <= 100 + SharedPath::kChunkSize);
    CHECK(w.end() - w.begin() >= 100);
    CHECK_FALSE(w.has(0));
    const size_t first = w.begin();
    const Vector2 q = at(t.poses[299]);
    const Matrix3 kept = bruteCross(t, first, 299, q, q);
    CHECK((w.drift(first, 299, q) - kept).norm() <= 1e-9 * (1 + kept.norm()));
}

namespace
{
/** Landmarks seen from a pose offset by `delta` from the assumed one, with decoys. */
struct JointScene
{
    std::vector<Vector2> landmarks;
    std::vector<Vector2> z;
    TPose2D assumed{0, 0, 0}, truth{0, 0, 0};
    Matrix2 R = Matrix2::Identity();
};

JointScene makeScene(const Vector3& delta)
{
    JointScene s;
    s.R = Vector2(0.01 * 0.01, mrpt::square(mrpt::DEG2RAD(0.5))).asDiagonal();
    s.truth = {delta[0], delta[1], delta[2]};
    s.landmarks = {{6, 1}, {8, -3}, {4, 4}, {10, 2}, {7, 6}, {12, -1}};
    for (const Vector2& m : s.landmarks) s.z.push_back(predictMeasurement(s.truth, {0, 0, 0}, m).z);
    // Decoys near where the wrong pose would put them.
    s.landmarks.push_back({6.6, 1.3});
    s.landmarks.push_back({8.4, -2.2});
    return s;
}

JointProblem problemOf(const JointScene& s, const Matrix3& prior)
{
    JointProblem p;
    p.priorCov = prior;
    for (size_t o = 0; o < s.z.size(); o++)
    {
        std::vector<uint32_t> c;
        for (uint32_t l = 0; l < s.landmarks.size(); l++) c.push_back(l);
        p.candidates.push_back(c);
    }
    p.predict = [&s](uint32_t o, uint32_t l, const Vector3& d, Vector2& nu, Matrix23& H, Matrix2& Q)
    {
        const TPose2D x{s.assumed.x + d[0], s.assumed.y + d[1], s.assumed.phi + d[2]};
        const RangeBearingPrediction pred = predictMeasurement(x, {0, 0, 0}, s.landmarks[l]);
        nu = innovation(s.z[o], pred.z);
        H = pred.H_x;
        Q = s.R;
    };
    return p;
}
}  // namespace

TEST_CASE("joint compatibility: the pairing one correction explains, not the decoys", "[closure]")
{
    const Vector3 delta(0.8, -0.5, mrpt::DEG2RAD(4));
    const JointScene s = makeScene(delta);
    Matrix3 prior = Vector3(4, 4, mrpt::square(mrpt::DEG2RAD(10))).asDiagonal();
    JointOptions o;
    o.maxNodes = 100000;
    const JointHypothesis h = jointCompatibility(problemOf(s, prior), o);
    CHECK(h.complete);
    REQUIRE(h.pairs.size() == 6);
    for (const auto& [obs, lm] : h.pairs) CHECK(obs == lm);  // observation o is of landmark o
    CHECK((h.delta - delta).norm() < 0.02);
    CHECK(h.nis < mrpt::square(3.0) * 6);
    // A budget too small to finish says so.
    o.maxNodes = 5;
    CHECK_FALSE(jointCompatibility(problemOf(s, prior), o).complete);
    // With a prior that rules the correction out, nothing is paired.
    o.maxNodes = 100000;
    const Matrix3 tight = 1e-6 * Matrix3::Identity();
    CHECK(jointCompatibility(problemOf(s, tight), o).pairs.empty());
}

TEST_CASE(
    "relaxation: the loop's path and landmarks move with the closing correction, the anchor "
    "stays, coinciding landmarks merge",
    "[closure]")
{
    // A straight path along x, 0.5 m a step, with heading and position noise each step.
    SharedPath path;
    Matrix3 noise = Vector3(1e-4, 1e-4, 1e-5).asDiagonal();
    for (size_t k = 0; k < 100; k++) path.push_back({0.5 * double(k), 0, 0}, noise, noise, 0);
    SharedLandmarkMap map;
    map.setCellSize(2.0);
    const auto landmark = [&](double x, double y, uint32_t born)
    {
        Landmark lm;
        lm.mean = {x, y};
        lm.cov = 0.01 * Matrix2::Identity();
        lm.born = lm.seen = born;
        map.push_back(lm);
    };
    landmark(5, 3, 2);       // 0: before the loop (anchor 10): stays
    landmark(25, 3, 50);     // 1: mid-loop
    landmark(49, 3, 99);     // 2: at the loop's end
    landmark(49.8, 2.4, 3);  // 3: old, where landmark 2 will land: merges

    LoopClosureOptions o;
    o.mode = LoopClosureMode::CorrectMap;
    o.merge_sigma = 3;
    const LoopCloser closer(o, mrpt::square(3.7));
    ClosureOutcome c;
    c.accepted = true;
    c.anchor = 10;
    c.delta = Vector3(0.8, -0.6, 0);
    PoseGaussian prior;
    prior.mean = {50, 0, 0};
    prior.cov = noise;
    closer.apply(c, map, path, 100, prior, false);
    CHECK(prior.mean.x == Approx(50.8));
    CHECK(prior.mean.y == Approx(-0.6));
    CHECK(path[10].pose.x == 5.0);  // the anchor
    CHECK(path[10].pose.y == 0.0);
    // The loop's poses move monotonically towards the correction.
    CHECK(path[50].pose.y < 0);
    CHECK(path[50].pose.y > path[99].pose.y);
    CHECK(path[99].pose.y == Approx(-0.6).margin(0.02));
    CHECK(c.moved == 2);
    CHECK(map[0].mean.x() == 5.0);
    REQUIRE(c.merged.size() == 1);
    CHECK(c.merged[0] == 2);        // the young copy goes into the old one
    CHECK(map[3].mean.x() > 49.5);  // fused
    CHECK(map[3].cov.trace() < 0.02);
    // Relocate only: the pose moves, nothing else.
    SharedPath path2;
    for (size_t k = 0; k < 100; k++) path2.push_back({0.5 * double(k), 0, 0}, noise, noise, 0);
    o.mode = LoopClosureMode::Relocate;
    ClosureOutcome c2 = c;
    c2.moved = 0;
    c2.merged.clear();
    PoseGaussian prior2;
    prior2.mean = {50, 0, 0};
    LoopCloser(o, 13.7).apply(c2, map, path2, 100, prior2, false);
    CHECK(prior2.mean.y == Approx(-0.6));
    CHECK(path2[50].pose.y == 0.0);
    CHECK(c2.moved == 0);
}

TEST_CASE("long-loop: loop closure joins the map where the filter without it duplicates it",
          "[closure][slam]")
{
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/long-loop.ini";
    const SlamConfig base = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(slurp(ini)),
                                                std::string(ACSLAM_SOURCE_DIR) + "/ini");
    const RunInputs in = loadRunInputs(base);
    const auto run = [&](LoopClosureMode mode)
    {
        SlamConfig c = base;
        c.slam.algorithm = Algorithm::FastSLAM2;
        c.slam.closure.mode = mode;
        c.run.random_seed = 1;
        return runSlam(c, in);
    };
    const SlamResult off = run(LoopClosureMode::None), on = run(LoopClosureMode::CorrectMap);
    INFO("landmarks " << off.landmarks.size() << " -> " << on.landmarks.size() << ", RMSE "
                      << off.position_rmse_m << " -> " << on.position_rmse_m);
    CHECK(off.closures.accepted == 0);
    CHECK(on.closures.accepted > 0);
    CHECK(on.closures.merged > 0);
    // 239 poles are ever seen: the map without closure holds them about 2.5 times.
    CHECK(off.landmarks.size() > 500);
    CHECK(on.landmarks.size() < 320);
    CHECK(on.position_rmse_m < 0.5 * off.position_rmse_m);
}
