// SPDX-License-Identifier: BSD-3-Clause
/** @file test_metrics.cpp
 * @brief Metrics (optimal landmark matching against hand-made cases and a brute-force oracle,
 * NEES, peak memory), particle pose covariances, and MRPT's grid-map RBPF-SLAM and EKF-SLAM
 * covariances on a small simulated room.
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/Metrics.h>
#include <acslam/evaluation/MrptBaselines.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/random/RandomGenerators.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <limits>

#include "test_common.h"

using namespace acslam;

namespace
{
/** Minimum of sum(d^2 - gate^2) over all gated one-to-one matchings, by enumeration: the
 * objective matchLandmarks() minimizes, up to a constant. */
double bruteForceCost(const std::vector<Vector2>& est, const std::vector<Vector2>& truth,
                      double gate)
{
    std::vector<bool> used(truth.size(), false);
    std::function<double(size_t)> best = [&](size_t e) -> double
    {
        if (e == est.size()) return 0.0;
        double b = best(e + 1);  // e unmatched
        for (size_t t = 0; t < truth.size(); t++)
        {
            const double d2 = (est[e] - truth[t]).squaredNorm();
            if (used[t] || d2 > gate * gate) continue;
            used[t] = true;
            b = std::min(b, d2 - gate * gate + best(e + 1));
            used[t] = false;
        }
        return b;
    };
    return best(0);
}

double matchingCost(const LandmarkMatching& m, const std::vector<Vector2>& est,
                    const std::vector<Vector2>& truth, double gate)
{
    double c = 0;
    for (const auto& [e, t] : m.pairs) c += (est[e] - truth[t]).squaredNorm() - gate * gate;
    return c;
}

bool isSymmetricPsd(const Matrix3& P)
{
    if (!P.allFinite() || (P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12) return false;
    return Eigen::SelfAdjointEigenSolver<Matrix3>(P).eigenvalues().minCoeff() >= -1e-12;
}

/** A 10 m x 10 m walled room with five poles; a 2.5 m square driven in 0.5 m and 30 deg
 * steps (29 steps); odometry noisier than the simulator's default (5 % of the distance,
 * 5 deg/m, 10 % of the turn). */
Dataset simulateRoom(bool laser)
{
    const std::string ini =
        "[Simulator]\n"
        "world_min_x = -5\nworld_min_y = -5\nworld_max_x = 5\nworld_max_y = 5\n"
        "landmarks = 3.5 -1.5, -2 3.5, -3 -3, 4 4, 1 -3.5\n"
        "commands = forward 0.5 x5, turn 30 x3, forward 0.5 x5, turn 30 x3, "
        "forward 0.5 x5, turn 30 x3, forward 0.5 x5\n"
        "motion_gaussian_a1 = 0.05\nmotion_gaussian_a3_deg = 5\nmotion_gaussian_a4 = 0.1\n"
        "random_seed = 3\n"
        "laser = " +
        std::string(laser ? "true" : "false") + "\n";
    SimulatorOptions o;
    o.loadFromConfigFile(mrpt::config::CConfigFileMemory(ini), "Simulator");
    return Simulator(o).run();
}

Rawlog toRawlog(const Dataset& d)
{
    Rawlog log;
    log.path = "simulated room";
    log.layout = RawlogLayout::ActionFirst;
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        Step s;
        s.action = d.steps[k].action;
        s.frame = d.steps[k].frame;
        s.entry = 2 * k + 1;
        log.steps.push_back(s);
    }
    return log;
}

double positionRmse(const std::vector<TPose2D>& est, const std::vector<TPose2D>& truth)
{
    double s = 0;
    for (size_t k = 0; k < truth.size(); k++)
        s += std::pow(est[k].x - truth[k].x, 2) + std::pow(est[k].y - truth[k].y, 2);
    return std::sqrt(s / truth.size());
}
}  // namespace

TEST_CASE("matchLandmarks: the optimum where greedy nearest neighbour goes wrong", "[metrics]")
{
    // Greedy takes the closest pair (P, B) = 0.9 m first and then cannot match Q within the
    // gate; the optimum is P-A (1.1 m) and Q-B (1.5 m).
    const std::vector<Vector2> truth{{0, 0}, {2, 0}};
    const std::vector<Vector2> est{{1.1, 0}, {3.5, 0}};
    const LandmarkMatching m = matchLandmarks(est, truth, 2.0);
    REQUIRE(m.pairs.size() == 2);
    CHECK(m.pairs[0] == std::make_pair(size_t(0), size_t(0)));
    CHECK(m.pairs[1] == std::make_pair(size_t(1), size_t(1)));
    CHECK(m.missed == 0);
    CHECK(m.spurious == 0);
    CHECK(m.rmse_m == Approx(std::sqrt((1.21 + 2.25) / 2)).epsilon(1e-12));
}

TEST_CASE("matchLandmarks: one spurious, one missed, one pair just outside the gate", "[metrics]")
{
    const std::vector<Vector2> truth{{0, 0}, {10, 0}, {20, 0}, {30, 0}};
    const std::vector<Vector2> est{{50, 50}, {10.6, 0.8}, {0.3, 0.4}, {31.2, 0}};
    const LandmarkMatching m = matchLandmarks(est, truth, 1.0);
    REQUIRE(m.pairs.size() == 2);
    CHECK(m.pairs[0] == std::make_pair(size_t(1), size_t(1)));  // 1.0 m: on the gate
    CHECK(m.pairs[1] == std::make_pair(size_t(2), size_t(0)));  // 0.5 m
    CHECK(m.missed == 2);    // (20, 0) and (30, 0), whose estimate is 1.2 m away
    CHECK(m.spurious == 2);  // (50, 50) and (31.2, 0)
    CHECK(m.rmse_m == Approx(std::sqrt((0.25 + 1.0) / 2)).epsilon(1e-12));

    const LandmarkMatching none = matchLandmarks({}, truth, 1.0);
    CHECK(none.pairs.empty());
    CHECK(none.missed == 4);
    CHECK(std::isnan(none.rmse_m));
    CHECK(matchLandmarks(est, {}, 1.0).spurious == 4);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(matchLandmarks({{nan, 0}}, {{0, 0}}, 1.0).missed == 1);
    CHECK_THROWS_AS(matchLandmarks(est, truth, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(matchLandmarks(est, truth, std::numeric_limits<double>::infinity()),
                    std::invalid_argument);
}

TEST_CASE("matchLandmarks: same cost as brute force on random small cases", "[metrics]")
{
    mrpt::random::CRandomGenerator rng(7);
    for (int trial = 0; trial < 300; trial++)
    {
        const size_t nE = rng.drawUniform32bit() % 7, nT = rng.drawUniform32bit() % 7;
        std::vector<Vector2> est(nE), truth(nT);
        for (auto& p : est) p = {rng.drawUniform(0.0, 3.0), rng.drawUniform(0.0, 3.0)};
        for (auto& p : truth) p = {rng.drawUniform(0.0, 3.0), rng.drawUniform(0.0, 3.0)};
        const double gate = rng.drawUniform(0.3, 2.0);
        const LandmarkMatching m = matchLandmarks(est, truth, gate);
        INFO("trial " << trial << ": " << nE << " x " << nT << ", gate " << gate);
        CHECK(matchingCost(m, est, truth, gate) ==
              Approx(bruteForceCost(est, truth, gate)).margin(1e-9));
        CHECK(m.missed == nT - m.pairs.size());
        CHECK(m.spurious == nE - m.pairs.size());
        for (const auto& [e, t] : m.pairs) CHECK((est[e] - truth[t]).norm() <= gate);
    }
}

TEST_CASE("matchLandmarks: 2000 estimates x 200 true landmarks", "[metrics]")
{
    // 200 poles 10 m apart; each has its own estimate within 0.3 m and nine clutter estimates
    // 1.0-1.8 m away, so the optimum matches every pole with its own estimate, whatever the
    // gate (each pole's nearest estimate is its own, and distinct).
    std::vector<Vector2> truth, est;
    double sum2 = 0;
    for (int i = 0; i < 20; i++)
        for (int j = 0; j < 10; j++)
        {
            const Vector2 t(10.0 * i, 10.0 * j);
            const Vector2 own(0.1 + 0.001 * truth.size(), -0.2);
            truth.push_back(t);
            est.push_back(t + own);
            sum2 += own.squaredNorm();
            for (int k = 0; k < 9; k++)
            {
                const double a = mrpt::DEG2RAD(40.0 * k), r = 1.0 + 0.1 * k;
                est.push_back(t + Vector2(r * std::cos(a), r * std::sin(a)));
            }
        }
    for (double gate : {2.0, 1000.0})  // small components; one 200 x 2000 component
    {
        INFO("gate " << gate);
        const LandmarkMatching m = matchLandmarks(est, truth, gate);
        REQUIRE(m.pairs.size() == 200);
        bool own = true;
        for (const auto& [e, t] : m.pairs) own &= e == 10 * t;
        CHECK(own);
        CHECK(m.missed == 0);
        CHECK(m.spurious == 1800);
        CHECK(m.rmse_m == Approx(std::sqrt(sum2 / 200)).epsilon(1e-12));
    }
}

TEST_CASE("matchLandmarksFitted: a displaced map matches whole, its duplicates stay spurious",
          "[metrics]")
{
    std::vector<Vector2> truth;
    for (int i = 0; i < 40; i++) truth.emplace_back(7.0 * (i % 8), 9.0 * (i / 8) + 0.5 * (i % 3));
    // The map as a filter whose path went wrong would leave it: turned by 3 deg about a far
    // point and shifted by 2.5 m (more than the gate), with two duplicates 1.5 m off.
    const TPose2D wrong{2.5, -1.0, 3.0 * M_PI / 180};
    std::vector<Vector2> est;
    for (const auto& t : truth)
    {
        const TPose2D p = compose(wrong, TPose2D{t.x(), t.y(), 0});
        est.emplace_back(p.x, p.y);
    }
    est.push_back(est[5] + Vector2(1.5, 0));
    est.push_back(est[17] + Vector2(0, -1.5));
    const LandmarkMatching inPlace = matchLandmarks(est, truth, 1.0);
    CHECK(inPlace.pairs.size() < 10);
    const FittedLandmarkMatching f = matchLandmarksFitted(est, truth, 1.0);
    CHECK(f.matching.pairs.size() == 40);
    CHECK(f.matching.missed == 0);
    CHECK(f.matching.spurious == 2);
    CHECK(f.matching.rmse_m < 1e-9);
    const TPose2D back = compose(f.fit, wrong);  // the fit undoes the displacement
    CHECK(std::hypot(back.x, back.y) < 1e-9);
    CHECK(std::abs(back.phi) < 1e-12);
}

TEST_CASE("matchLandmarksFitted: a map turned far and shifted by many gates is found whole",
          "[metrics]")
{
    // 60 landmarks scattered irregularly over 80 m x 60 m (a low-discrepancy sequence).
    std::vector<Vector2> truth;
    for (int i = 0; i < 60; i++)
        truth.emplace_back(80.0 * std::fmod(0.5 + i * 0.6180339887, 1.0),
                           60.0 * std::fmod(0.25 + i * 0.4142135624, 1.0));
    const double gate = 1.0;  // [m]
    for (const double turn_deg : {30.0, 75.0, -90.0, 170.0})
    {
        INFO("turned by " << turn_deg << " deg");
        // Turned about the origin and shifted by 7 gates; small errors, three spurious estimates.
        const TPose2D wrong{7.0, -4.0, turn_deg * M_PI / 180};
        std::vector<Vector2> est;
        for (size_t i = 0; i < truth.size(); i++)
        {
            const Vector2 noise(0.05 * std::sin(3.0 * i), 0.05 * std::cos(5.0 * i));  // [m]
            const TPose2D p =
                compose(wrong, TPose2D{truth[i].x() + noise.x(), truth[i].y() + noise.y(), 0});
            est.emplace_back(p.x, p.y);
        }
        est.emplace_back(200, 200);
        est.emplace_back(-50, 10);
        est.emplace_back(est[3] + Vector2(0, 0.6));
        const FittedLandmarkMatching f = matchLandmarksFitted(est, truth, gate);
        CHECK(f.matching.pairs.size() == 60);
        CHECK(f.matching.spurious == 3);
        CHECK(f.matching.rmse_m < 0.1);
        for (const auto& [e, t] : f.matching.pairs) CHECK(e == t);
        const TPose2D back = compose(f.fit, wrong);  // the fit undoes the displacement
        CHECK(std::hypot(back.x, back.y) < 0.1);
        CHECK(std::abs(back.phi) < 0.01);
        // Deterministic: the same fit again.
        const FittedLandmarkMatching again = matchLandmarksFitted(est, truth, gate);
        CHECK(again.fit.x == f.fit.x);
        CHECK(again.fit.phi == f.fit.phi);
        CHECK(again.matching.pairs == f.matching.pairs);
    }
}

TEST_CASE("NEES of known Gaussian cases, wrapped heading, non-PD covariance", "[metrics]")
{
    const Matrix3 P = Vector3(4, 1, 1).asDiagonal();
    CHECK(poseNees({1, 0, 0}, {0, 0, 0}, P) == Approx(0.25));
    CHECK(poseNees({3, 5, 0.5}, {2, 5, 0.5}, P) == Approx(0.25));
    // Heading error across +-pi: (pi - 0.05) - (-pi + 0.05) wraps to -0.1 rad.
    const Matrix3 Pphi = Vector3(1, 1, 0.01).asDiagonal();
    CHECK(poseNees({0, 0, M_PI - 0.05}, {0, 0, -M_PI + 0.05}, Pphi) == Approx(1.0));
    // Correlated: e = (1, 1), P = [[2, 1], [1, 2]]: e^T P^-1 e = 2/3.
    Matrix2 P2;
    P2 << 2, 1, 1, 2;
    CHECK(positionNees({1, 1}, {0, 0}, P2) == Approx(2.0 / 3.0));
    CHECK(positionNees({1, 0}, {0, 0}, Vector2(4, 1).asDiagonal()) == Approx(0.25));

    CHECK(std::isnan(poseNees({1, 0, 0}, {0, 0, 0}, Vector3(1, 1, 0).asDiagonal())));
    CHECK(std::isnan(poseNees({1, 0, 0}, {0, 0, 0}, Vector3(1, -1, 1).asDiagonal())));
    CHECK(std::isnan(poseNees({1, 0, 0}, {0, 0, 0}, Matrix3::Zero())));
    Matrix2 indefinite;
    indefinite << 1, 2, 2, 1;
    CHECK(std::isnan(positionNees({1, 0}, {0, 0}, indefinite)));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(std::isnan(poseNees({nan, 0, 0}, {0, 0, 0}, P)));
}

TEST_CASE("NEES averaged over N(0, P) samples is 3 for poses and 2 for positions", "[metrics]")
{
    Matrix3 P;
    P << 0.5, 0.1, 0.01, 0.1, 0.3, -0.02, 0.01, -0.02, 0.01;  // heading std 0.1 rad
    const Matrix3 L = P.llt().matrixL();
    mrpt::random::CRandomGenerator rng(1);
    const int N = 20000;
    double sumPose = 0, sumPosition = 0;
    for (int i = 0; i < N; i++)
    {
        const Vector3 n(rng.drawGaussian1D_normalized(), rng.drawGaussian1D_normalized(),
                        rng.drawGaussian1D_normalized());
        const Vector3 e = L * n;
        const TPose2D truth{1.0, -2.0, M_PI - 0.05};  // the heading error wraps often
        const TPose2D est{truth.x + e[0], truth.y + e[1], wrapAngle(truth.phi + e[2])};
        sumPose += poseNees(est, truth, P);
        sumPosition += positionNees({est.x, est.y}, {truth.x, truth.y}, P.topLeftCorner<2, 2>());
    }
    // Standard deviations of the means: sqrt(6 / N) = 0.017 and sqrt(4 / N) = 0.014.
    CHECK(sumPose / N == Approx(3.0).margin(0.1));
    CHECK(sumPosition / N == Approx(2.0).margin(0.1));
}

TEST_CASE("peak memory is positive and covers a touched 64 MiB buffer", "[metrics]")
{
    CHECK(peakMemoryMiB() > 0);
    std::vector<char> buffer(64 << 20);
    // Volatile writes: the compiler may not drop the buffer or leave its pages untouched.
    volatile char* pages = buffer.data();
    for (size_t i = 0; i < buffer.size(); i += 4096) pages[i] = static_cast<char>(i);
    CHECK(peakMemoryMiB() >= 64);
}

TEST_CASE("FastSlamPdf pose covariance of hand-placed particle estimates", "[metrics]")
{
    FastSlamPdf pdf(5);
    CHECK(pdf.weightedPoseCovariance() == Matrix3::Zero());  // all at the origin

    // Equal weights (log_w far from 0 to exercise the normalization), headings across +-pi:
    // mean (1, 2, pi), deviations -/+(1, 2, 0.1).
    pdf.reset(2);
    pdf.m_particles[0].d.mean = {0, 0, M_PI - 0.1};
    pdf.m_particles[1].d.mean = {2, 4, -M_PI + 0.1};
    pdf.m_particles[0].log_w = pdf.m_particles[1].log_w = -1000;
    Matrix3 expected;
    expected << 1, 2, 0.1, 2, 4, 0.2, 0.1, 0.2, 0.01;
    CHECK((pdf.weightedPoseCovariance() - expected).cwiseAbs().maxCoeff() < 1e-12);

    // Weights 1/4 and 3/4: mean x = 3, var x = 1/4 * 9 + 3/4 * 1 = 3.
    pdf.m_particles[0].d.mean = {0, 1, 0.2};
    pdf.m_particles[1].d.mean = {4, 1, 0.2};
    pdf.m_particles[0].log_w = 5 + std::log(1.0);
    pdf.m_particles[1].log_w = 5 + std::log(3.0);
    const Matrix3 C = pdf.weightedPoseCovariance();
    CHECK(C(0, 0) == Approx(3.0));
    CHECK(C.cwiseAbs().sum() == Approx(3.0));

    // Each particle's own Gaussian and drift add, weighted: 1/4 A + 3/4 B on top of the spread.
    Matrix3 A, B;
    A << 0.4, 0.1, 0, 0.1, 0.2, 0.01, 0, 0.01, 0.04;
    B << 0.8, -0.2, 0.02, -0.2, 0.6, 0, 0.02, 0, 0.08;
    pdf.m_particles[0].d.meanCov = A;
    pdf.m_particles[1].d.drift = B;
    Matrix3 spread = Matrix3::Zero();
    spread(0, 0) = 3.0;
    CHECK((pdf.weightedPoseCovariance() - (spread + 0.25 * A + 0.75 * B)).cwiseAbs().maxCoeff() <
          1e-12);
    // About another point (the best particle, x = 4): the offsets are 4 and 0, so the spread is
    // 1/4 * 16 = 4 in x; the estimate object states that covariance with the best particle.
    spread(0, 0) = 4.0;
    const Matrix3 aboutBest = spread + 0.25 * A + 0.75 * B;
    CHECK((pdf.poseCovarianceAbout({4, 1, 0.2}) - aboutBest).cwiseAbs().maxCoeff() < 1e-12);
    const FilterEstimate best = pdf.estimate(PoseEstimate::BestParticle);
    CHECK(best.pose.x == 4.0);
    CHECK((best.cov - aboutBest).cwiseAbs().maxCoeff() < 1e-12);
    const FilterEstimate mean = pdf.estimate(PoseEstimate::WeightedMean);
    CHECK(mean.pose.x == Approx(3.0));
    CHECK((mean.cov - pdf.weightedPoseCovariance()).cwiseAbs().maxCoeff() == 0.0);
    pdf.options.preset = Preset::Paper;  // Auto: the best particle under Paper
    CHECK(pdf.estimate().kind == PoseEstimate::BestParticle);
}

TEST_CASE("MRPT grid-map RBPF-SLAM with laser beats odometry in a small room", "[baselines]")
{
    const Dataset d = simulateRoom(true);
    const Rawlog log = toRawlog(d);
    RbpfSlamOptions o;
    o.particles = 10;
    const BaselineRun run = runMrptRbpfSlam(log, o);
    REQUIRE(run.path.size() == log.steps.size());
    REQUIRE(run.path_cov.size() == log.steps.size());
    REQUIRE(run.step_cpu_s.size() == log.steps.size());
    CHECK(run.used_laser);
    CHECK(run.landmarks.empty());
    for (const Matrix3& P : run.path_cov) CHECK(isSymmetricPsd(P));

    const double rbpf = positionRmse(run.path, d.truePath);
    const double odometry = positionRmse(odometryPath(log), d.truePath);
    INFO("RBPF RMSE " << rbpf << " m, odometry " << odometry << " m, filter CPU "
                      << run.filter_cpu_s << " s");
    CHECK(rbpf < odometry);

    // Same seed, same run.
    const BaselineRun again = runMrptRbpfSlam(log, o);
    bool same = true;
    for (size_t k = 0; k < run.path.size(); k++)
        same &= run.path[k].x == again.path[k].x && run.path[k].phi == again.path[k].phi;
    CHECK(same);
}

TEST_CASE("MRPT grid-map RBPF-SLAM on the paper world's laser log: RMSE within its seeds' bound",
          "[baselines]")
{
    // The bound, from `acslam-cli run --ini ini/paper-world.ini --algorithm MRPT_RBPF --seed S`
    // for S = 1..10 (commit 5271cec; position_rmse_m of metrics.json): 5.017, 4.914, 4.689,
    // 4.325, 4.884, 4.475, 4.017, 5.082, 4.389, 4.435 m; the worst, 5.08 m, plus 25 % for
    // another platform's normal draws. The grid-map RBPF is worse than dead reckoning on this
    // log (odometry 3.197 m; without the scans, 20 particles sampling the odometry give 2.07 to
    // 3.99 m on seeds 1..3), so a bound cannot tell it from odometry: used_laser (the note) does.
    // Broken filters it catches: no particles (an error), scans withheld from MRPT's optimal
    // proposal (the estimate stays at the start: 33.0 m).
    const double bound_m = 1.25 * 5.082;
    const std::string src = ACSLAM_SOURCE_DIR;
    SlamConfig c =
        SlamConfig::fromIni(mrpt::config::CConfigFile(src + "/ini/paper-world.ini"), src + "/ini");
    c.run.method = Method::MRPT_RBPF;
    c.run.random_seed = 1;
    const SlamResult r = runSlam(c);
    INFO("RBPF RMSE " << r.position_rmse_m << " m, odometry " << r.odometry_position_rmse_m
                      << " m, filter CPU " << r.filter_cpu_s << " s");
    REQUIRE(r.complete);
    REQUIRE(r.steps.size() == 101);
    CHECK(r.note.empty());  // the laser was used
    CHECK(r.position_rmse_m < bound_m);
}

TEST_CASE("MRPT RBPF-SLAM without laser reports used_laser = false and follows odometry",
          "[baselines]")
{
    const Dataset d = simulateRoom(false);
    const Rawlog log = toRawlog(d);
    const std::vector<TPose2D> odometry = odometryPath(log);
    RbpfSlamOptions o;
    const BaselineRun run = runMrptRbpfSlam(log, o);  // runs pfStandardProposal
    REQUIRE(run.path.size() == log.steps.size());
    CHECK_FALSE(run.used_laser);
    const double fromOdometry = positionRmse(run.path, odometry);
    const double odometryError = positionRmse(odometry, d.truePath);
    INFO("RBPF - odometry RMSE " << fromOdometry << " m, odometry error " << odometryError << " m");
    CHECK(fromOdometry < 0.5 * odometryError);
    CHECK(run.path_cov.back().trace() > run.path_cov[1].trace());  // the cloud spreads

    // What the option avoids: MRPT's optimal sampling never applies the odometry.
    o.standard_proposal_without_laser = false;
    const BaselineRun stuck = runMrptRbpfSlam(log, o);
    CHECK(std::hypot(stuck.path.back().x, stuck.path.back().y) < 1e-9);
}

TEST_CASE("MRPT EKF-SLAM reports one symmetric PSD pose covariance per step", "[baselines]")
{
    const Dataset d = simulateRoom(false);
    const Rawlog log = toRawlog(d);
    const BaselineRun run = runMrptEkfSlam(log);
    REQUIRE(run.path_cov.size() == log.steps.size());
    for (const Matrix3& P : run.path_cov) CHECK(isSymmetricPsd(P));
    CHECK(run.path_cov.back().trace() > 0);
}
