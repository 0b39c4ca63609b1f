// SPDX-License-Identifier: BSD-3-Clause
/** @file test_smoother.cpp
 * @brief The smoother: its factors' Jacobians against central differences, and a hand-made
 * world where a 1 m error made on the first visit is removed when the robot comes back.
 */
#include <acslam/smoother/Smoother.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <vector>

#include "smoother/detail/Factors.h"
#include "test_common.h"

using namespace acslam;

namespace
{
constexpr double kStep = 1e-6;

/** Analytic and central-difference Jacobians of `cost` (2 parameter blocks of sizes A and B,
 * R residuals) at (a, b): the largest absolute difference over every entry. */
template <int R, int A, int B>
double jacobianError(const ceres::CostFunction& cost, const Eigen::Matrix<double, A, 1>& a,
                     const Eigen::Matrix<double, B, 1>& b)
{
    using Res = Eigen::Matrix<double, R, 1>;
    const auto residual =
        [&](const Eigen::Matrix<double, A, 1>& pa, const Eigen::Matrix<double, B, 1>& pb)
    {
        const double* params[] = {pa.data(), pb.data()};
        Res r;
        REQUIRE(cost.Evaluate(params, r.data(), nullptr));
        return r;
    };
    Eigen::Matrix<double, R, A, Eigen::RowMajor> Ja;
    Eigen::Matrix<double, R, B, Eigen::RowMajor> Jb;
    const double* params[] = {a.data(), b.data()};
    Res r;
    double* jac[] = {Ja.data(), Jb.data()};
    REQUIRE(cost.Evaluate(params, r.data(), jac));
    double worst = 0;
    for (int i = 0; i < A; i++)
    {
        auto hi = a, lo = a;
        hi[i] += kStep, lo[i] -= kStep;
        const Res d = (residual(hi, b) - residual(lo, b)) / (2 * kStep);
        worst = std::max(worst, (d - Ja.col(i)).cwiseAbs().maxCoeff());
    }
    for (int i = 0; i < B; i++)
    {
        auto hi = b, lo = b;
        hi[i] += kStep, lo[i] -= kStep;
        const Res d = (residual(a, hi) - residual(a, lo)) / (2 * kStep);
        worst = std::max(worst, (d - Jb.col(i)).cwiseAbs().maxCoeff());
    }
    return worst;
}

/** A random symmetric positive definite matrix with a correlated part. */
template <int N>
Eigen::Matrix<double, N, N> randomCovariance(std::mt19937& rng, double scale)
{
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::Matrix<double, N, N> A;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) A(i, j) = u(rng);
    return scale * scale * (A * A.transpose() + 0.5 * Eigen::Matrix<double, N, N>::Identity());
}
}  // namespace

TEST_CASE("smoother: odometry and range-bearing Jacobians match central differences", "[smoother]")
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(-20, 20), ang(-M_PI, M_PI), small(-0.05, 0.05);
    for (int trial = 0; trial < 5; trial++)
    {
        INFO("trial " << trial);
        const Vector3 a(pos(rng), pos(rng), ang(rng)), b(pos(rng), pos(rng), ang(rng));
        // The measured increment near the true one, so the wrapped error is far from +-pi.
        TPose2D u = between({a[0], a[1], a[2]}, {b[0], b[1], b[2]});
        u.x += small(rng), u.y += small(rng), u.phi += small(rng);
        const smoother::OdometryCost odometry(
            u, smoother::sqrtInformation(randomCovariance<3>(rng, 0.1)));
        CHECK(jacobianError<3, 3, 3>(odometry, a, b) < 1e-6);

        const Vector2 m(pos(rng), pos(rng));
        const TPose2D sensor{small(rng) * 10, small(rng) * 10, ang(rng)};
        Vector2 z = predictMeasurement({a[0], a[1], a[2]}, sensor, m).z;
        z += Vector2(small(rng), small(rng));
        const smoother::RangeBearingCost rb(
            z, smoother::sqrtInformation(randomCovariance<2>(rng, 0.1)), sensor);
        CHECK(jacobianError<2, 3, 2>(rb, a, m) < 1e-6);
    }
}

namespace
{
/** A 30 m square driven in 1 m steps (in-place turns at the corners), then 12 m of its first
 * side again: the revisit. Landmarks 2 m either side of the path, every 2 m, none along the
 * middle of the second side, where the sensor (range 4.5 m, all around) sees nothing for 9
 * steps. There the wheels slip: the odometry says 1.2 m for 5 of those steps, with a 0.3 m
 * sigma (it knows it is poor), so the first visit maps all that follows 1 m off, and only the
 * revisit can show it. */
struct SquareWorld
{
    std::vector<TPose2D> truth;  //!< pose 0 at the origin
    std::vector<Vector2> landmarks;
    SmoothingProblem problem;  //!< starting from dead reckoning
    size_t firstVisitEnd = 0;  //!< the last pose before the robot sees side 1 again
};

constexpr double kSide = 30, kRange = 4.5, kSigmaXY = 0.02, kSigmaPhi = 0.1 * M_PI / 180;
constexpr double kSigmaRange = 0.02, kSigmaBearing = 0.2 * M_PI / 180;
constexpr double kBias = 0.2, kSigmaSlip = 0.3;  // [m] the slip's odometry: long, and loose

std::vector<Vector2> squareLandmarks()
{
    std::vector<Vector2> out;
    for (double s = 0; s <= kSide; s += 2)
        for (double d : {-2.0, 2.0})  // outside and inside
        {
            out.emplace_back(s, d);                               // side 1
            if (s < 7 || s > 23) out.emplace_back(kSide - d, s);  // side 2: a blind stretch
            out.emplace_back(kSide - s, kSide - d);               // side 3
            out.emplace_back(d, kSide - s);                       // side 4
        }
    return out;
}

/** The observations of every landmark within range from `pose`, with noise. */
void observe(SquareWorld& w, size_t pose, std::mt19937& rng,
             std::vector<std::optional<size_t>>& firstSeen)
{
    std::normal_distribution<double> n(0, 1);
    const TPose2D sensor{0.1, 0, 0};
    const Matrix2 R =
        Vector2(kSigmaRange * kSigmaRange, kSigmaBearing * kSigmaBearing).asDiagonal();
    for (size_t j = 0; j < w.landmarks.size(); j++)
    {
        const TPose2D& x = w.truth[pose];
        if (std::hypot(w.landmarks[j][0] - x.x, w.landmarks[j][1] - x.y) > kRange) continue;
        RangeBearingFactor f;
        f.pose = pose, f.landmark = j, f.R = R, f.sensor = sensor;
        f.z = predictMeasurement(x, sensor, w.landmarks[j]).z;
        f.z += Vector2(kSigmaRange * n(rng), kSigmaBearing * n(rng));
        if (!firstSeen[j])
        {  // starts where the first sighting puts it, seen from the dead-reckoned pose
            firstSeen[j] = pose;
            w.problem.landmarks[j] = inverseMeasurement(w.problem.poses[pose], sensor, f.z).m;
        }
        w.problem.observations.push_back(f);
    }
}

SquareWorld squareWorld()
{
    SquareWorld w;
    w.landmarks = squareLandmarks();
    w.problem.landmarks.assign(w.landmarks.size(), Vector2::Zero());
    std::vector<TPose2D> increments;
    for (int side = 0; side < 4; side++)
    {
        for (int k = 0; k < kSide; k++) increments.push_back({1, 0, 0});
        increments.push_back({0, 0, M_PI / 2});
    }
    for (int k = 0; k < 12; k++) increments.push_back({1, 0, 0});

    std::mt19937 rng(3);
    std::normal_distribution<double> n(0, 1);
    std::vector<std::optional<size_t>> firstSeen(w.landmarks.size());
    w.truth = {{0, 0, 0}};
    w.problem.poses = {{0, 0, 0}};
    observe(w, 0, rng, firstSeen);
    for (const TPose2D& u : increments)
    {
        const TPose2D& from = w.truth.back();
        OdometryFactor f;
        f.from = w.truth.size() - 1, f.to = w.truth.size();
        f.cov =
            Vector3(kSigmaXY * kSigmaXY, kSigmaXY * kSigmaXY, kSigmaPhi * kSigmaPhi).asDiagonal();
        f.increment = {u.x + kSigmaXY * n(rng), u.y + kSigmaXY * n(rng),
                       u.phi + kSigmaPhi * n(rng)};
        const bool blind = std::abs(from.phi - M_PI / 2) < 0.1 && from.y >= 11 && from.y < 16;
        if (blind && u.x > 0) f.increment.x += kBias, f.cov(0, 0) = kSigmaSlip * kSigmaSlip;
        w.truth.push_back(compose(from, u));
        w.problem.poses.push_back(compose(w.problem.poses.back(), f.increment));
        w.problem.odometry.push_back(f);
        if (w.firstVisitEnd == 0 && std::abs(w.truth.back().phi + M_PI / 2) < 0.1)
            w.firstVisitEnd = w.truth.size() - 1;  // the turn onto side 4
        observe(w, w.truth.size() - 1, rng, firstSeen);
    }
    return w;
}

double maxPoseError(const std::vector<TPose2D>& estimate, const std::vector<TPose2D>& truth,
                    size_t last)
{
    double worst = 0;
    for (size_t k = 0; k <= last; k++)
        worst = std::max(worst, std::hypot(estimate[k].x - truth[k].x, estimate[k].y - truth[k].y));
    return worst;
}

/** The mean error of the landmarks of side 3 (y = 28 and 32), mapped after the slip. */
double side3Error(const std::vector<Vector2>& estimate, const std::vector<Vector2>& truth)
{
    double sum = 0;
    int n = 0;
    for (size_t j = 0; j < truth.size(); j++)
        if (truth[j][1] > kSide + 1 || (truth[j][1] > kSide - 3 && truth[j][0] < kSide - 3))
            sum += (estimate[j] - truth[j]).norm(), n++;
    return sum / n;
}

SmoothingProblem prefixOf(const SmoothingProblem& p, size_t lastPose)
{
    SmoothingProblem q = p;
    q.poses.resize(lastPose + 1);
    q.odometry.erase(std::remove_if(q.odometry.begin(), q.odometry.end(),
                                    [&](const OdometryFactor& f) { return f.to > lastPose; }),
                     q.odometry.end());
    q.observations.erase(
        std::remove_if(q.observations.begin(), q.observations.end(),
                       [&](const RangeBearingFactor& f) { return f.pose > lastPose; }),
        q.observations.end());
    return q;
}
}  // namespace

TEST_CASE("smoother: the revisit removes a 1 m error made on the first visit", "[smoother]")
{
    const SquareWorld w = squareWorld();
    const size_t last = w.truth.size() - 1;
    // Dead reckoning: 1 m off after the blind stretch.
    CHECK(maxPoseError(w.problem.poses, w.truth, last) > 0.9);

    // The first visit alone: the map of sides 3 and 4 keeps the error.
    const SmoothingResult first = smooth(prefixOf(w.problem, w.firstVisitEnd));
    INFO(first.report);
    CHECK(side3Error(first.landmarks, w.landmarks) > 0.8);

    // With the revisit: the path and the map within a few sigma of the truth.
    const SmoothingResult all = smooth(w.problem);
    INFO(all.report);
    CHECK(all.converged);
    CHECK(maxPoseError(all.poses, w.truth, last) < 0.15);
    CHECK(side3Error(all.landmarks, w.landmarks) < 0.1);
    double worstLandmark = 0;
    for (size_t j = 0; j < w.landmarks.size(); j++)
        worstLandmark = std::max(worstLandmark, (all.landmarks[j] - w.landmarks[j]).norm());
    CHECK(worstLandmark < 0.2);
    CHECK(all.final_cost < all.initial_cost);
}

TEST_CASE("smoother: both linear solvers reach the same minimum", "[smoother]")
{
    const SquareWorld w = squareWorld();
    SmootherOptions schur;
    schur.linear_solver = SmootherLinearSolver::SparseSchur;
    const SmoothingResult a = smooth(w.problem), b = smooth(w.problem, schur);
    CHECK(b.final_cost == Approx(a.final_cost).epsilon(1e-6));
    for (size_t k = 0; k < a.poses.size(); k++)
        CHECK(std::hypot(a.poses[k].x - b.poses[k].x, a.poses[k].y - b.poses[k].y) < 1e-4);
}

TEST_CASE("smoother: the whitened errors at the truth follow the noise models", "[smoother]")
{
    SquareWorld w = squareWorld();
    // The bias left out: the odometry's noise alone.
    for (auto& f : w.problem.odometry)
        if (f.increment.x > 1 + 5 * kSigmaXY) f.increment.x -= kBias;
    w.problem.poses = w.truth;
    w.problem.landmarks = w.landmarks;
    const FactorErrors e = factorErrors(w.problem);
    REQUIRE(e.odometry.size() == w.problem.odometry.size());
    REQUIRE(e.observations.size() == w.problem.observations.size());
    const auto mean = [](const std::vector<double>& v)
    {
        double s = 0;
        for (double x : v) s += x;
        return s / static_cast<double>(v.size());
    };
    // chi-square means 3 and 2, within 4 standard errors (variances 6 and 4).
    CHECK(std::abs(mean(e.odometry) - 3) < 4 * std::sqrt(6.0 / e.odometry.size()));
    CHECK(std::abs(mean(e.observations) - 2) < 4 * std::sqrt(4.0 / e.observations.size()));
}

TEST_CASE("smoother: landmark marginals, a robust loss against an outlier, bad input", "[smoother]")
{
    SquareWorld w = squareWorld();
    SmootherOptions o;
    o.landmark_covariances = true;
    const SmoothingResult r = smooth(w.problem, o);
    REQUIRE(r.landmark_covariances.size() == w.landmarks.size());
    for (const Matrix2& P : r.landmark_covariances)
    {
        REQUIRE(P.allFinite());
        CHECK(P.determinant() > 0);
        CHECK(std::sqrt(P.trace()) < 0.3);  // metres: a few sensor sigmas
    }

    // One bearing 1 rad off: Huber keeps the map, plain least squares bends it.
    w.problem.observations[w.problem.observations.size() / 2].z[1] += 1.0;
    const auto worst = [&](const SmoothingResult& s)
    {
        double e = 0;
        for (size_t j = 0; j < w.landmarks.size(); j++)
            e = std::max(e, (s.landmarks[j] - w.landmarks[j]).norm());
        return e;
    };
    SmootherOptions plain;
    plain.loss = RobustLoss::None;
    const double robust = worst(smooth(w.problem)), leastSquares = worst(smooth(w.problem, plain));
    CHECK(robust < 0.2);
    CHECK(leastSquares > robust);

    SmoothingProblem bad = w.problem;
    bad.odometry.front().cov(2, 2) = -1;
    CHECK_THROWS_AS(smooth(bad), std::invalid_argument);
    bad = w.problem;
    bad.observations.front().landmark = w.landmarks.size();
    CHECK_THROWS_AS(smooth(bad), std::invalid_argument);
    o.loss_scale = 0;
    CHECK_THROWS_AS(smooth(w.problem, o), std::invalid_argument);
}

TEST_CASE("floor: acslam-cli floor on paper-world, and its one-line errors", "[smoother][cli]")
{
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/paper-world.ini";
    const std::string dir = acslam::test::tempDir("floor");
    std::string out, err;
    REQUIRE(acslam::test::cli({"floor", "--ini", ini, "--out", dir}, out, err) == 0);
    INFO(out << err);
    CHECK(acslam::test::contains(out, "whitened odometry error at the truth: "));
    for (const char* f : {"trajectory_floor.tum", "landmarks_floor.txt", "metrics.json"})
        CHECK(mrpt::system::fileExists(dir + "/" + f));
    const std::string metrics = acslam::test::slurp(dir + "/metrics.json");
    CHECK(acslam::test::contains(metrics, "\"position_rmse_m\": 0.5"));  // 0.586 m measured

    CHECK(acslam::test::cli({"floor", "--ini", ini, "--solver", "QR"}, out, err) == 1);
    CHECK(acslam::test::contains(err, "--solver QR: not one of"));
    CHECK(
        acslam::test::cli({"floor", "--ini", ini, "--set",
                           "SLAM_App.rawlog " + std::string(ACSLAM_SOURCE_DIR) + "/nothing.rawlog"},
                          out, err) == 1);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
}

TEST_CASE("floor: a method of run and compare (FLOOR), the same as acslam-cli floor",
          "[smoother][cli][compare]")
{
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/paper-world.ini";
    const std::string dir = acslam::test::tempDir("floor-method");
    std::string out, err;
    REQUIRE(acslam::test::cli({"floor", "--ini", ini, "--out", dir + "/floor"}, out, err) == 0);
    REQUIRE(acslam::test::cli({"run", "--ini", ini, "--algorithm", "FLOOR", "--out", dir + "/run"},
                              out, err) == 0);
    INFO(out << err);
    // The same figure to the digit: run's metrics.json and the floor command's.
    const auto rmseOf = [](const std::string& json)
    {
        const size_t at = json.find("\"position_rmse_m\": ");
        return at == std::string::npos ? std::string() : json.substr(at, json.find(',', at) - at);
    };
    const std::string a = rmseOf(acslam::test::slurp(dir + "/floor/metrics.json"));
    CHECK(!a.empty());
    CHECK(a == rmseOf(acslam::test::slurp(dir + "/run/metrics.json")));
    CHECK(acslam::test::contains(acslam::test::slurp(dir + "/run/metrics.json"),
                                 "\"algorithm\": \"FLOOR\""));
    // In a comparison it is one more method; a particle count is refused.
    const std::string cmp = dir + "/compare.ini";
    std::ofstream(cmp) << "[Compare]\ndatasets = paper-world\nmethods = FastSLAM2, FLOOR\n"
                          "seeds = 1\nreference = FastSLAM2\n\n[paper-world]\nini = "
                       << ini << "\n";
    REQUIRE(acslam::test::cli({"compare", "--ini", cmp, "--out", dir + "/compare"}, out, err) == 0);
    CHECK(acslam::test::contains(acslam::test::slurp(dir + "/compare/table_localization.md"),
                                 "| paper-world | FLOOR | 1 |"));
    std::ofstream(cmp) << "[Compare]\ndatasets = paper-world\nmethods = FastSLAM2, FLOOR@20\n"
                          "seeds = 1\nreference = FastSLAM2\n\n[paper-world]\nini = "
                       << ini << "\n";
    CHECK(acslam::test::cli({"compare", "--ini", cmp, "--out", dir + "/compare2"}, out, err) == 1);
    CHECK(acslam::test::contains(err,
                                 "no particle count for ACSLAM (min/max_particles), MRPT_EKF "
                                 "or FLOOR"));
}
