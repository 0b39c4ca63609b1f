// SPDX-License-Identifier: BSD-3-Clause
/** @file test_loop_closure.cpp
 * @brief The path's drift sums against brute force, its copy-on-write and window, the joint
 * compatibility search, each step of LoopCloser::detect on hand-made maps and paths, false
 * closures in an aliasing world, the relaxation and merging of a closure, and loop closure in
 * the filter on the bundled long-loop dataset.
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
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "filter/detail/LoopCloser.h"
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

namespace
{
constexpr double kGate2 = 3.7 * 3.7;  // the association gate's d^2

/** A one-measurement window at step `step`: range r and bearing b from a sensor at the robot's
 * centre, 0.05 m and 0.5 deg noise. */
ClosureObservation observation(size_t step, double r, double b, int32_t id = -1)
{
    const Matrix2 R = Vector2(0.05 * 0.05, mrpt::square(mrpt::DEG2RAD(0.5))).asDiagonal();
    return {step, Vector2(r, b), R, TPose2D{0, 0, 0}, id, 25.0};
}

/** A hand-made loop: 60 steps out along y = 0 (x = 0..29, 1 m a step) and back (x = 29..0),
 * each adding the same motion noise (0.2 m, 0.29 deg a step); the check runs at step 60
 * with the prior at the origin. Old landmarks: the robot drove 20 m since it last saw them. */
struct LoopWorld
{
    static constexpr size_t kStep = 60;
    SharedPath path;
    SharedLandmarkMap map;
    PoseGaussian prior;
    std::vector<ClosureObservation> window;
    ClosureSync sync;
    LoopClosureOptions options;

    LoopWorld()
    {
        const Matrix3 noise = Vector3(0.04, 0.04, 2.5e-5).asDiagonal();
        for (size_t k = 0; k < kStep; k++)
            path.push_back({k < 30 ? double(k) : double(59 - k), 0, 0}, noise, noise, 0);
        map.setCellSize(2.0);
        prior.mean = {0, 0, 0};
        prior.cov = Vector3(1e-3, 1e-3, 1e-5).asDiagonal();
        options.min_travel = 20;
    }
    /** A landmark at (x, y) created at step `born` and last seen at step `seen`. */
    uint32_t landmark(double x, double y, uint32_t born, uint32_t seen, int32_t id = -1)
    {
        Landmark lm;
        lm.mean = {x, y};
        lm.cov = 0.01 * Matrix2::Identity();
        lm.born = born;
        lm.seen = seen;
        lm.id = id;
        map.push_back(lm);
        return static_cast<uint32_t>(map.size() - 1);
    }
    /** This step's noise-free measurement of the point m from the pose `truth`. */
    void see(const TPose2D& truth, const Vector2& m)
    {
        const Vector2 z = predictMeasurement(truth, {0, 0, 0}, m).z;
        window.push_back(observation(kStep, z[0], z[1]));
    }
    LoopCloser closer() const { return LoopCloser(options, kGate2); }
    ClosureOutcome detect() const
    {
        return closer().detect(map, path, kStep, prior, window, sync, nullptr);
    }
};

/** G N G^T with G = I + L(v): a step's noise N moved by the lever v of its heading error. */
Matrix3 levered(const Matrix3& N, const Vector2& v)
{
    Matrix3 G = Matrix3::Identity();
    G(0, 2) = -v.y();
    G(1, 2) = v.x();
    return G * N * G.transpose();
}
}  // namespace

TEST_CASE("closure step (a): observation poses from the path, the current one from the prior",
          "[closure][closure-steps]")
{
    SharedPath path;
    const Matrix3 N = Vector3(0.01, 0.01, 0.001).asDiagonal();
    for (size_t k = 0; k < 3; k++) path.push_back({double(k), 0, 0}, N, N, 0);
    PoseGaussian prior;
    prior.mean = {3, 0, 0.1};
    prior.cov = Vector3(0.02, 0.02, 0.002).asDiagonal();
    std::vector<ClosureObservation> window = {observation(3, 5, 0), observation(1, 4, 0.5),
                                              observation(5, 30, 0)};
    window[0].sensor = {0.3, 0.4, 0};
    const ObservationPoses poses = LoopCloser({}, kGate2).observationPoses(path, 3, prior, window);
    REQUIRE(poses.from.size() == 3);
    CHECK(poses.from[0].usable);  // this step: from the prior's mean, nothing relative
    CHECK(poses.from[0].pose.phi == 0.1);
    CHECK(poses.from[0].relative == Matrix3::Zero());
    CHECK(poses.from[1].usable);  // step 1: its path pose, the drift of step 2 and the prior
    CHECK(poses.from[1].pose.x == 1.0);
    // Step 2's noise at lever (3, 0) - (2, 0): [a 0 0; 0 a+b b; 0 b b] (a = 0.01, b = 0.001).
    Matrix3 expected;
    expected << 0.03, 0, 0, 0, 0.031, 0.001, 0, 0.001, 0.003;
    CHECK((poses.from[1].relative - expected).norm() < 1e-12);
    CHECK((levered(N, {1, 0}) + prior.cov - expected).norm() < 1e-12);
    CHECK_FALSE(poses.from[2].usable);  // step 5 is not in the path (nor before step 3)
    // Reach: step 1 is 2 m from the current position and measures 4 m: 6 m beats 5 m + 0.5 m.
    CHECK(poses.reach == Approx(6.0));
    window[1].z[0] = 3;
    CHECK(LoopCloser({}, kGate2).observationPoses(path, 3, prior, window).reach == Approx(5.5));
}

TEST_CASE("closure step (b): old landmarks are around, unseen last step and left behind",
          "[closure][closure-steps]")
{
    LoopWorld w;
    // The path has driven 58 m by step 59; travelled(k) = k up to step 29, then 29 + (k - 30).
    REQUIRE(w.path[59].travelled == Approx(58));
    w.landmark(1, 2, 0, 1);    // 0: left 57 m behind: old
    w.landmark(0, -2, 0, 45);  // 1: 14 m behind (< min_travel 20): not old
    w.landmark(2, 3, 0, 59);   // 2: seen last step: not old
    w.landmark(60, 0, 0, 1);   // 3: beyond reach + max_jump = 3 + 15 m: not around
    w.landmark(3, -1, 0, 10);  // 4: old
    w.landmark(17, 0, 0, 5);   // 5: old, 17 m away
    w.landmark(19, 0, 0, 5);   // 6: 19 m away: not around
    w.window = {observation(LoopWorld::kStep, 3, 0)};
    const LoopCloser closer = w.closer();
    const OldLandmarks around = closer.oldLandmarks(w.map, w.path, LoopWorld::kStep, w.prior,
                                                    w.window, w.sync, nullptr, 3.0);
    CHECK(around.near == std::vector<uint32_t>{0, 1, 2, 4, 5});
    REQUIRE(around.old.size() == 3);
    CHECK(around.old[0].index == 0);
    CHECK(around.old[1].index == 4);
    CHECK(around.old[2].index == 5);
    for (const OldLandmark& o : around.old)
    {
        const Matrix3 D = closer.capped(LoopCloser::driftSince(
            w.path, LoopWorld::kStep, w.prior, w.map[o.index].seen, w.sync, PathNoise::Motion));
        CHECK(o.D == D);
    }
    // Seen earlier: more drift.
    CHECK(around.old[0].D.trace() > around.old[1].D.trace());
    // Without a travel threshold (min_travel 0, unlimited range), only the last step's is new.
    LoopWorld any = w;
    any.options.min_travel = 0;
    any.window[0].maxRange = 0;
    const OldLandmarks all = any.closer().oldLandmarks(
        any.map, any.path, LoopWorld::kStep, any.prior, any.window, any.sync, nullptr, 3.0);
    REQUIRE(all.old.size() == 4);
    CHECK(all.old[1].index == 1);
    CHECK(all.old[2].index == 4);

    // Known IDs: the landmarks of the window's IDs, however far.
    w.map.modify(0, [](Landmark& lm) { lm.id = 100; });
    w.map.modify(3, [](Landmark& lm) { lm.id = 103; });
    w.window = {observation(60, 3, 0, 103), observation(60, 3, 0, 100), observation(60, 3, 0, 42)};
    const std::function<int(int32_t)> indexOfId = [](int32_t id) {
        return id == 100 ? 0 : id == 103 ? 3 : -1;
    };
    const OldLandmarks byId = closer.oldLandmarks(w.map, w.path, LoopWorld::kStep, w.prior,
                                                  w.window, w.sync, &indexOfId, 3.0);
    CHECK(byId.near == std::vector<uint32_t>{0, 3});
    REQUIRE(byId.old.size() == 2);
    CHECK(byId.old[1].index == 3);

    // The cap: position and heading deviations at most max_jump / 3 and max_turn / 3.
    Matrix3 D;
    D << 100, 0, 2, 0, 25, 0, 2, 0, 1;
    const Matrix3 C = closer.capped(D);
    const double kphi = w.options.max_turn / 3;  // sd 1 rad -> max_turn / 3
    CHECK(C(0, 0) == Approx(25));                // sd 10 m -> 5 m: factor 0.5
    CHECK(C(1, 1) == Approx(6.25));
    CHECK(C(2, 2) == Approx(kphi * kphi));
    CHECK(C(0, 2) == Approx(2 * 0.5 * kphi));
    const Matrix3 small = Vector3(0.5, 0.5, 1e-4).asDiagonal();
    CHECK(closer.capped(small) == small);  // within the caps: as it is
}

TEST_CASE("closure step (b): no closure is looked for until the robot drove half min_travel",
          "[closure][closure-steps]")
{
    LoopWorld w;
    w.window = {observation(LoopWorld::kStep, 3, 0)};
    const auto closed = [&](uint32_t step)
    {
        w.sync.closed = step;
        return w.closer().justClosed(w.path, LoopWorld::kStep, w.sync, w.window);
    };
    CHECK(closed(52));        // 7 m ago, < 20 / 2
    CHECK_FALSE(closed(45));  // 14 m ago
    CHECK_FALSE(closed(UINT32_MAX));
    w.options.min_travel = 0;  // twice the sensor's 25 m range: 25 m
    CHECK(closed(45));
    w.landmark(1, 2, 0, 1);
    w.landmark(2, 3, 0, 2);
    w.landmark(3, 1, 0, 3);
    w.window.push_back(observation(LoopWorld::kStep, 4, 0));
    w.window.push_back(observation(LoopWorld::kStep, 5, 0));
    CHECK(w.detect().verdict == ClosureVerdict::JustClosed);
}

TEST_CASE("closure step (c): the drift gate admits what only the drift explains",
          "[closure][closure-steps]")
{
    SharedLandmarkMap map;
    const auto landmark = [&](double x, double y, int32_t id)
    {
        Landmark lm;
        lm.mean = {x, y};
        lm.cov = 1e-4 * Matrix2::Identity();
        lm.id = id;
        map.push_back(lm);
    };
    landmark(10.5, 0, 5);   // 0: 0.5 m beyond the measured point (10, 0), drift sd 1 m
    landmark(10.05, 0, 5);  // 1: in the usual gate, no drift beyond the prior's: the usual one's
    landmark(20, 0, 5);     // 2: 10 m beyond: outside
    landmark(10, 2, 6);     // 3: 2 m aside, drift sd 2 m: in, and the widest
    PoseGaussian prior;
    prior.mean = {0, 0, 0};
    prior.cov = Vector3(1e-4, 1e-4, 1e-6).asDiagonal();
    const Matrix3 D1 = Vector3(1, 1, 1e-3).asDiagonal(), D4 = Vector3(4, 4, 1e-3).asDiagonal();
    const std::vector<OldLandmark> old = {{0, D1}, {1, prior.cov}, {2, D1}, {3, D4}};
    const std::vector<ClosureObservation> window = {observation(7, 10, 0, 6),
                                                    observation(7, 10, 0, 6)};
    ObservationPoses poses;
    poses.from = {{prior.mean, Matrix3::Zero(), true}, {prior.mean, Matrix3::Zero(), false}};
    const LoopCloser closer({}, kGate2);
    const DriftGate gate = closer.driftGate(map, prior, window, poses, old, false);
    CHECK(gate.withCandidates == 1);  // the second observation is unusable
    REQUIRE(gate.candidates.size() == 2);
    CHECK(gate.candidates[1].empty());
    const auto& c = gate.candidates[0];
    REQUIRE(c.size() == 2);
    // Landmark 0: range innovation -0.5 m over a range variance of about 1 m^2.
    CHECK(c[0].old == 0);
    CHECK(c[0].d2 == Approx(0.25).epsilon(0.01));
    // Landmark 3: bearing innovation -atan(0.2) over about 4 / 104 + 1e-3 rad^2.
    CHECK(c[1].old == 3);
    CHECK(c[1].d2 == Approx(mrpt::square(std::atan(0.2)) / (4.0 / 104 + 1e-3)).epsilon(0.05));
    CHECK(gate.widest == 3);
    // Known IDs: only landmark 3 has the observation's ID 6.
    const DriftGate byId = closer.driftGate(map, prior, window, poses, old, true);
    REQUIRE(byId.candidates[0].size() == 1);
    CHECK(byId.candidates[0][0].old == 3);
}

namespace
{
/** Four landmarks and two decoys seen from the pose `truth` (the prior's mean is the origin),
 * every one old with the drift D. */
struct MatchScene
{
    SharedLandmarkMap map;
    PoseGaussian prior;
    std::vector<ClosureObservation> window;
    ObservationPoses poses;
    std::vector<OldLandmark> old;

    MatchScene(const TPose2D& truth, const Matrix3& D)
    {
        prior.mean = {0, 0, 0};
        prior.cov = Vector3(1e-4, 1e-4, 1e-6).asDiagonal();
        const std::vector<Vector2> seen = {{6, 1}, {8, -3}, {4, 4}, {10, 2}};
        for (const Vector2& m : seen)
        {
            const Vector2 z = predictMeasurement(truth, {0, 0, 0}, m).z;
            window.push_back(observation(1, z[0], z[1]));
            poses.from.push_back({prior.mean, Matrix3::Zero(), true});
        }
        for (const Vector2& m : seen) add(m, D);
        add({6.6, 1.3}, D);  // decoys near where no correction would put them
        add({8.4, -2.2}, D);
    }
    void add(const Vector2& m, const Matrix3& D)
    {
        Landmark lm;
        lm.mean = m;
        lm.cov = 1e-4 * Matrix2::Identity();
        map.push_back(lm);
        old.push_back({static_cast<uint32_t>(map.size() - 1), D});
    }
};
}  // namespace

TEST_CASE("closure step (d): the joint match pairs what one correction explains",
          "[closure][closure-steps]")
{
    const Vector3 delta(0.8, -0.5, mrpt::DEG2RAD(2));
    const Matrix3 D = Vector3(1, 1, mrpt::square(mrpt::DEG2RAD(3))).asDiagonal();
    MatchScene s({delta[0], delta[1], delta[2]}, D);
    LoopClosureOptions o;
    o.max_nodes = 100000;
    const LoopCloser closer(o, kGate2);
    const DriftGate gate = closer.driftGate(s.map, s.prior, s.window, s.poses, s.old, false);
    REQUIRE(gate.withCandidates == 4);
    const JointMatch m = closer.jointMatch(s.map, s.prior, s.window, s.poses, s.old, gate);
    CHECK(m.problem.priorCov == s.old[gate.widest].D);
    for (size_t k = 0; k < 4; k++)
    {
        REQUIRE(m.problem.candidates[k].size() == gate.candidates[k].size());
        CHECK(m.problem.candidates[k][0] == gate.candidates[k][0].old);
    }
    CHECK(m.best.complete);
    REQUIRE(m.best.pairs.size() == 4);
    for (const auto& [obs, k] : m.best.pairs) CHECK(obs == k);  // observation o is landmark o
    // A sequential EKF linearized at each pairing's estimate: the truth is within its own
    // uncertainty (3 dof, 0.999), not exact.
    const Vector3 e = m.best.delta - delta;
    INFO("delta " << m.best.delta.transpose());
    CHECK(e.dot(m.best.cov.inverse() * e) < 16.27);
    CHECK(std::hypot(e[0], e[1]) < 0.1);
    CHECK(std::abs(e[2]) < mrpt::DEG2RAD(0.5));
    // The predictor: at the true correction, each pairing's innovation vanishes.
    Vector2 nu;
    Matrix23 H;
    Matrix2 Q;
    m.problem.predict(1, 1, delta, nu, H, Q);
    CHECK(nu.norm() < 1e-9);
    m.problem.predict(1, 1, Vector3::Zero(), nu, H, Q);
    CHECK(nu.norm() > 0.1);
}

TEST_CASE("closure step (e): the expected number of chance matches", "[closure][closure-steps]")
{
    // 10 old landmarks within 10 m: density 1 / (10 pi). 6 seeds: 18 pairs of seeds. Four
    // pairings: the two smallest areas (1 and 2 m^2) each times the density, and
    // C(4 - 2, 2) = 1 way of choosing them among the other two observations.
    const double pi2 = M_PI * M_PI;
    CHECK(LoopCloser::expectedChanceMatches(10, 10, 6, 4, {3, 1, 2, 5}) ==
          Approx(18 * 2 / (100 * pi2)));
    // Five observations with candidates: C(3, 2) = 3 ways.
    CHECK(LoopCloser::expectedChanceMatches(10, 10, 6, 5, {3, 1, 2, 5}) ==
          Approx(3 * 18 * 2 / (100 * pi2)));
    // Two pairings fix a correction: only the seeds count.
    CHECK(LoopCloser::expectedChanceMatches(10, 10, 6, 4, {3, 1}) == Approx(18));
    // A gate wider than the landmarks' spacing holds one by chance for sure.
    CHECK(LoopCloser::expectedChanceMatches(10, 10, 6, 3, {1000, 2000, 5000}) == Approx(18));

    // chance(): each pairing's gate area pi gate2 r sqrt(det S), S = H cov H^T + Q.
    JointMatch m;
    m.problem.predict = [](uint32_t, uint32_t, const Vector3&, Vector2& nu, Matrix23& H, Matrix2& Q)
    {
        nu.setZero();
        H.setZero();
        Q = Vector2(0.04, 0.0004).asDiagonal();  // sqrt(det Q) = 0.004
    };
    m.best.pairs = {{0, 0}, {1, 1}, {2, 2}};
    const std::vector<ClosureObservation> window = {observation(1, 10, 0), observation(1, 5, 0),
                                                    observation(1, 20, 0)};
    DriftGate gate;
    gate.candidates = {{{0, 0}, {1, 1}}, {{0, 1}}, {{0, 2}, {1, 0}}, {}};
    gate.withCandidates = 3;
    // 8 old landmarks within reach 5 m + max_jump 15 m; the smallest area, r = 5 m.
    const double area = M_PI * kGate2 * 5 * 0.004, density = 8 / (M_PI * 400);
    CHECK(LoopCloser({}, kGate2).chance(m, gate, 8, 5, window) ==
          Approx(0.5 * 25 * density * area * 1));
}

TEST_CASE("closure step (f): acceptance, and the first test a match fails",
          "[closure][closure-steps]")
{
    const LoopCloser closer({}, kGate2);  // max_jump 15 m, max_turn 10 deg, max_chance 0.01
    JointHypothesis h;
    h.cov = Vector3(0.01, 0.01, 1e-4).asDiagonal();
    size_t calls = 0, contradicted = 0;
    const std::function<size_t()> count = [&]
    {
        calls++;
        return contradicted;
    };
    const auto judge = [&](const Vector3& delta, double chance, bool knownIds = false)
    {
        h.delta = delta;
        return closer.judge(h, chance, knownIds, count);
    };
    // chi2inv(0.999, 3) = 16.27: 0.3 m over 0.1 m sd is 9, 1 m is 100.
    CHECK(judge({0.3, 0, 0}, 0) == ClosureVerdict::Insignificant);
    CHECK(judge({16, 0, 0}, 0) == ClosureVerdict::TooLarge);
    CHECK(judge({1, 0, mrpt::DEG2RAD(11)}, 0) == ClosureVerdict::TooLarge);
    CHECK(judge({1, 0, 0}, 0.02) == ClosureVerdict::Chance);
    CHECK(calls == 0);  // contradictions are counted last, and only if needed
    CHECK(judge({1, 0, 0}, 0.02, true) == ClosureVerdict::Accepted);  // IDs: chance plays no part
    CHECK(judge({1, 0, 0}, 0.001) == ClosureVerdict::Accepted);
    CHECK(calls == 2);
    contradicted = 1;
    CHECK(judge({1, 0, 0}, 0.001) == ClosureVerdict::Accepted);
    contradicted = 2;
    CHECK(judge({1, 0, 0}, 0.001) == ClosureVerdict::Contradicted);
}

TEST_CASE(
    "closure: contradictions are this step's unpaired measurements that only the "
    "uncorrected pose explains",
    "[closure][closure-steps]")
{
    SharedLandmarkMap map;
    const auto landmark = [&](double x, double y, uint32_t born)
    {
        Landmark lm;
        lm.mean = {x, y};
        lm.cov = 0.01 * Matrix2::Identity();
        lm.born = born;
        map.push_back(lm);
    };
    landmark(5, 3, 3);   // 0: before the loop (anchor 5)
    landmark(5, -3, 3);  // 1: before the loop
    landmark(-4, 6, 7);  // 2: created on the loop: moves with it
    landmark(20, 0, 1);  // 3: paired
    PoseGaussian prior;
    prior.mean = {0, 0, 0};
    prior.cov = Vector3(1e-3, 1e-3, 1e-5).asDiagonal();
    std::vector<ClosureObservation> window;
    for (const Vector2& m : {Vector2(5, 3), Vector2(5, -3), Vector2(-4, 6), Vector2(20, 0)})
    {
        const Vector2 z = predictMeasurement(prior.mean, {0, 0, 0}, m).z;
        window.push_back(observation(10, z[0], z[1]));
    }
    window.push_back(window[0]);
    window.back().step = 9;  // an earlier step's: not counted
    ClosureOutcome out;
    out.step = 10;
    out.anchor = 5;
    out.delta = Vector3(2, 0, 0);
    out.pairs = {{3, 3}};
    const std::vector<uint32_t> near = {0, 1, 2, 3};
    const LoopCloser closer({}, kGate2);
    CHECK(closer.contradictions(map, near, out, prior, window) == 2);
    out.delta = Vector3(0.01, 0, 0);  // a correction small enough to keep them
    CHECK(closer.contradictions(map, near, out, prior, window) == 0);
    out.delta = Vector3(2, 0, 0);
    out.anchor = 2;  // both created on the loop
    CHECK(closer.contradictions(map, near, out, prior, window) == 0);
}

TEST_CASE("closure: detect closes a hand-made loop with the correction the drift hid",
          "[closure][closure-steps]")
{
    LoopWorld w;
    const std::vector<Vector2> place = {{7, 2}, {9, -3}, {12, 1}, {14, -2}, {10, 4}};
    for (const Vector2& m : place) w.landmark(m.x(), m.y(), 1, 2);
    const Vector3 delta(1.5, -1.0, mrpt::DEG2RAD(2));
    for (const Vector2& m : place) w.see({delta[0], delta[1], delta[2]}, m);
    const ClosureOutcome c = w.detect();
    INFO("verdict " << int(c.verdict) << ", chance " << c.chance);
    CHECK(c.detected);
    CHECK(c.verdict == ClosureVerdict::Accepted);
    CHECK(c.accepted);
    CHECK(c.step == LoopWorld::kStep);
    CHECK(c.anchor == 2);
    REQUIRE(c.pairs.size() == 5);
    for (const auto& [o, i] : c.pairs) CHECK(o == i);
    INFO("delta " << c.delta.transpose());
    CHECK(std::hypot(c.delta[0] - delta[0], c.delta[1] - delta[1]) < 0.15);
    CHECK(std::abs(c.delta[2] - delta[2]) < mrpt::DEG2RAD(0.5));
    CHECK(c.chance < 1e-6);
    CHECK(c.logWeight == Approx(-0.5 * c.delta.dot(c.driftCov.inverse() * c.delta)));
    // The drift since step 2, uncapped: 57 steps of 0.04 m^2 plus their heading levers.
    CHECK(c.driftCov(0, 0) > 57 * 0.04);
    CHECK(c.driftCov(0, 0) < 3.5);
    // Without closure, nothing is checked.
    w.options.mode = LoopClosureMode::None;
    CHECK(w.detect().verdict == ClosureVerdict::Off);
}

namespace
{
/** An aliasing world on the hand-made loop: a place A of five landmarks (last seen at step 2),
 * and B, a copy of three of them 6 m further along x, last seen at step 20. The robot is at A
 * (4 m behind its prior: the drift), so that B's copy is 2 m ahead: a smaller correction, the
 * one the joint match prefers when it sees only the three A shares with B. Two landmarks the
 * robot tracks now (created at step 10, seen last step) fit its prior pose. */
struct AliasWorld : LoopWorld
{
    const std::vector<Vector2> shared = {{8, 1}, {9.5, -1.5}, {11, 0.5}};  //!< in A and in B
    const std::vector<Vector2> onlyA = {{6, -5}, {10, 6}};
    const std::vector<Vector2> tracked = {{-3, 8}, {-3, -8}};
    const Vector2 shift{6, 0};      //!< from A to B
    const TPose2D truth{-4, 0, 0};  //!< the robot is at A
    std::vector<uint32_t> a, b;     //!< landmark indices of A and B

    AliasWorld()
    {
        for (const Vector2& m : shared) a.push_back(landmark(m.x(), m.y(), 1, 2));
        for (const Vector2& m : onlyA) a.push_back(landmark(m.x(), m.y(), 1, 2));
        for (const Vector2& m : shared) b.push_back(landmark(m.x() + shift.x(), m.y(), 15, 20));
        for (const Vector2& m : tracked) landmark(m.x(), m.y(), 10, 59);
    }
    /** The robot's measurements: of A's shared landmarks (and with `all`, of the rest of A)
     * from where it is, and (with `tracking`) of the tracked ones, which fit its prior. */
    void measure(bool all, bool tracking)
    {
        window.clear();
        for (const Vector2& m : shared) see(truth, m);
        if (all)
            for (const Vector2& m : onlyA) see(truth, m);
        if (tracking)
            for (const Vector2& m : tracked) see(prior.mean, m);
    }
};

/** Whether every pairing of `c` is with a landmark of `set`. */
bool pairsWith(const ClosureOutcome& c, const std::vector<uint32_t>& set)
{
    return !c.pairs.empty() &&
           std::all_of(c.pairs.begin(), c.pairs.end(),
                       [&](const auto& q)
                       { return std::find(set.begin(), set.end(), q.second) != set.end(); });
}
}  // namespace

TEST_CASE("false closure: in an aliasing world the wrong joint match is found and rejected",
          "[closure][closure-false]")
{
    AliasWorld w;
    w.measure(false, true);  // A's three shared landmarks, and the two tracked ones
    const ClosureOutcome c = w.detect();
    INFO("verdict " << int(c.verdict) << ", chance " << c.chance << ", delta "
                    << c.delta.transpose());
    // The joint match pairs the three measurements with B's copy: 2 m ahead, not A's 4 m back.
    REQUIRE(c.detected);
    CHECK(c.pairs.size() == 3);
    CHECK(pairsWith(c, w.b));
    CHECK(c.delta[0] == Approx(2).margin(0.15));
    CHECK(c.anchor == 20);
    // Three pairings among eight old landmarks in the drift gates are what chance gives.
    CHECK(c.chance > w.options.max_chance);
    CHECK(c.verdict == ClosureVerdict::Chance);
    CHECK_FALSE(c.accepted);
    // The tracked landmarks, created before B was last seen, fit only the uncorrected pose.
    const std::vector<uint32_t> all = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    CHECK(w.closer().contradictions(w.map, all, c, w.prior, w.window) == 2);
    // With the chance test off, the contradictions alone reject it.
    w.options.max_chance = 1e9;
    const ClosureOutcome d = w.detect();
    CHECK(pairsWith(d, w.b));
    CHECK(d.verdict == ClosureVerdict::Contradicted);
    CHECK_FALSE(d.accepted);
    // Without them (and without the chance test) the wrong match would be applied.
    w.measure(false, false);
    const ClosureOutcome e = w.detect();
    CHECK(pairsWith(e, w.b));
    CHECK(e.verdict == ClosureVerdict::Accepted);
}

TEST_CASE("false closure control: the true closure of the aliasing world is accepted",
          "[closure][closure-false]")
{
    AliasWorld w;
    w.measure(true, true);  // all five of A, and the two tracked ones
    const ClosureOutcome c = w.detect();
    INFO("verdict " << int(c.verdict) << ", chance " << c.chance << ", delta "
                    << c.delta.transpose());
    REQUIRE(c.detected);
    CHECK(c.pairs.size() == 5);
    CHECK(pairsWith(c, w.a));
    CHECK(c.delta[0] == Approx(-4).margin(0.15));
    CHECK(std::abs(c.delta[1]) < 0.15);
    CHECK(c.anchor == 2);  // the tracked landmarks were created on the loop: they move with it
    CHECK(c.chance < w.options.max_chance);
    const std::vector<uint32_t> all = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    CHECK(w.closer().contradictions(w.map, all, c, w.prior, w.window) == 0);
    CHECK(c.verdict == ClosureVerdict::Accepted);
    CHECK(c.accepted);
}

TEST_CASE("closure: the joint match's prior is the widest drift of a landmark in a drift gate",
          "[closure][closure-steps]")
{
    // The drift gate: landmark 0, the oldest and widest, is in no gate.
    SharedLandmarkMap map;
    for (const Vector2& m : {Vector2(-10, -10), Vector2(10.5, 0), Vector2(10, 2)})
    {
        Landmark lm;
        lm.mean = m;
        lm.cov = 1e-4 * Matrix2::Identity();
        map.push_back(lm);
    }
    PoseGaussian prior;
    prior.mean = {0, 0, 0};
    prior.cov = Vector3(1e-4, 1e-4, 1e-6).asDiagonal();
    const Matrix3 D1 = Vector3(1, 1, 1e-3).asDiagonal(), D2 = Vector3(2, 2, 1e-3).asDiagonal();
    const std::vector<OldLandmark> old = {{0, 9 * D1}, {1, D1}, {2, D2}};
    const std::vector<ClosureObservation> window = {observation(7, 10, 0)};
    ObservationPoses poses;
    poses.from = {{prior.mean, Matrix3::Zero(), true}};
    const LoopCloser closer({}, kGate2);
    const DriftGate gate = closer.driftGate(map, prior, window, poses, old, false);
    REQUIRE(gate.candidates[0].size() == 2);
    CHECK(gate.widest == 2);  // not 0, which no measurement can pair with
    CHECK(closer.jointMatch(map, prior, window, poses, old, gate).problem.priorCov == D2);

    // In detect: the loop of the hand-made world, with a landmark last seen at step 0 (more
    // drift than those of step 2) that no measurement points at.
    LoopWorld w;
    w.landmark(-10, -12, 0, 0);
    const std::vector<Vector2> place = {{7, 2}, {9, -3}, {12, 1}, {14, -2}, {10, 4}};
    for (const Vector2& m : place) w.landmark(m.x(), m.y(), 1, 2);
    const Vector3 delta(1.5, -1.0, mrpt::DEG2RAD(2));
    for (const Vector2& m : place) w.see({delta[0], delta[1], delta[2]}, m);
    const ClosureOutcome c = w.detect();
    REQUIRE(c.accepted);
    CHECK(pairsWith(c, {1, 2, 3, 4, 5}));
    const Matrix3 paired = w.closer().capped(
        LoopCloser::driftSince(w.path, LoopWorld::kStep, w.prior, 2, w.sync, PathNoise::Motion));
    const Matrix3 unpaired = w.closer().capped(
        LoopCloser::driftSince(w.path, LoopWorld::kStep, w.prior, 0, w.sync, PathNoise::Motion));
    REQUIRE(unpaired.trace() > paired.trace());
    CHECK(c.driftCov == paired);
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
