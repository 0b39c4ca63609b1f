// SPDX-License-Identifier: BSD-3-Clause
/** @file test_landmark_ekf.cpp
 * @brief Landmark EKF update (eq. 6), initialization (eq. 7) and pose correction (eq. 5)
 * against hand-computed values.
 */
#include <acslam/filter/LandmarkEKF.h>

#include <mrpt/random/RandomGenerators.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "test_common.h"

using namespace acslam;

namespace
{
// Robot at the origin, landmark 2 m straight ahead: z_hat = (2, 0),
// H_m = [1 0; 0 0.5], H_x = [-1 0 0; 0 -0.5 -1].
const TPose2D kOrigin{0, 0, 0};
const Vector2 kLandmark(2, 0);
const Vector2 kZ(2.1, 0.02);
Matrix2 R()
{
    return Vector2(0.01, 0.0004).asDiagonal();
}
Landmark landmark()
{
    Landmark lm;
    lm.mean = kLandmark;
    lm.cov = 0.04 * Matrix2::Identity();
    return lm;
}
}  // namespace

TEST_CASE("landmark EKF update matches the hand computation", "[ekf]")
{
    Landmark lm = landmark();
    const auto pred = predictMeasurement(kOrigin, kOrigin, lm.mean);
    // S = diag(0.05, 0.0104), K = diag(0.8, 0.02 / 0.0104), nu = (0.1, 0.02).
    const Matrix2 S = innovationCovariance(lm, pred, R());
    CHECK(S(0, 0) == Approx(0.05));
    CHECK(S(1, 1) == Approx(0.0104));
    updateLandmark(lm, pred, kZ, R());
    CHECK(lm.mean[0] == Approx(2.08));
    CHECK(lm.mean[1] == Approx(0.02 / 0.0104 * 0.02));  // K_yy * nu_b
    CHECK(lm.cov(0, 0) == Approx(0.008));
    CHECK(lm.cov(1, 1) == Approx(0.04 * (1 - 0.5 * 0.02 / 0.0104)));
    CHECK(lm.cov(0, 1) == Approx(0.0).margin(1e-15));
}

TEST_CASE("new landmark from the inverse model (eq. 7)", "[ekf]")
{
    const Landmark lm = initLandmark(kOrigin, kOrigin, Vector2(2, M_PI / 2), R(), 7);
    CHECK(lm.mean[0] == Approx(0.0).margin(1e-12));
    CHECK(lm.mean[1] == Approx(2.0));
    // Seen to the left: range noise along y, bearing noise (r * sigma_b) along x.
    CHECK(lm.cov(1, 1) == Approx(0.01));
    CHECK(lm.cov(0, 0) == Approx(4 * 0.0004));
    CHECK(lm.id == 7);
    // Equal to (H_m^T R^-1 H_m)^-1 of eq. 7.
    const auto pred = predictMeasurement(kOrigin, kOrigin, lm.mean);
    const Matrix2 info = pred.H_m.transpose() * R().inverse() * pred.H_m;
    CHECK((info.inverse() - lm.cov).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("pose correction matches eq. 5 and the hand computation", "[ekf]")
{
    const Landmark lm = landmark();
    const auto pred = predictMeasurement(kOrigin, kOrigin, lm.mean);
    const Matrix2 Q = innovationCovariance(lm, pred, R());
    PoseGaussian pose;
    pose.mean = kOrigin;
    pose.cov = Vector3(0.01, 0.01, 0.0025).asDiagonal();
    const Matrix3 prior = pose.cov;
    correctPose(pose, pred, Q, kZ);

    // By hand, the x row decouples: info_xx = 1/0.01 + 1/0.05 = 120,
    // (H_x^T Q^-1 nu)_x = -1 * 20 * 0.1 = -2, so mu_x = -2 / 120, Sigma_xx = 1 / 120.
    CHECK(pose.mean.x == Approx(-2.0 / 120));
    CHECK(pose.cov(0, 0) == Approx(1.0 / 120));
    // The whole of eq. 5 in information form:
    const Matrix3 covEq5 =
        (pred.H_x.transpose() * Q.inverse() * pred.H_x + prior.inverse()).inverse();
    const Vector3 muEq5 = covEq5 * pred.H_x.transpose() * Q.inverse() * innovation(kZ, pred.z);
    CHECK((pose.cov - covEq5).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(pose.mean.y == Approx(muEq5[1]));
    CHECK(pose.mean.phi == Approx(muEq5[2]));
    // A positive bearing innovation turns the robot right (the landmark appears to the left).
    CHECK(pose.mean.phi < 0);
}

TEST_CASE("pose correction with a singular prior leaves the pose alone", "[ekf]")
{
    const Landmark lm = landmark();
    const auto pred = predictMeasurement(kOrigin, kOrigin, lm.mean);
    PoseGaussian pose;
    pose.mean = kOrigin;
    correctPose(pose, pred, innovationCovariance(lm, pred, R()), kZ);
    CHECK(pose.mean.x == 0);
    CHECK(pose.mean.phi == 0);
    CHECK(pose.cov.isZero());
}

TEST_CASE("100000 updates of one landmark keep its covariance symmetric positive definite", "[ekf]")
{
    mrpt::random::CRandomGenerator rng(11);
    const Vector2 truth(4.0, 1.5);
    const TPose2D sensor{0.1, 0.0, 0.0};
    Matrix2 R;
    R << 0.01 * 0.01, 0, 0, mrpt::square(mrpt::DEG2RAD(0.1));  // a precise sensor: the hard case
    Landmark lm =
        initLandmark({0, 0, 0}, sensor, predictMeasurement({0, 0, 0}, sensor, truth).z, R, -1);
    double minEig = 1e300;
    for (int i = 0; i < 100000; i++)
    {
        // Poses all around the landmark, 1..8 m away.
        const double a = rng.drawUniform(-M_PI, M_PI), d = rng.drawUniform(1.0, 8.0);
        const TPose2D x{truth.x() + d * std::cos(a), truth.y() + d * std::sin(a),
                        wrapAngle(a + M_PI + rng.drawUniform(-0.5, 0.5))};
        const auto pred = predictMeasurement(x, sensor, lm.mean);
        Vector2 z = predictMeasurement(x, sensor, truth).z;
        z[0] += 0.01 * rng.drawGaussian1D_normalized();
        z[1] += mrpt::DEG2RAD(0.1) * rng.drawGaussian1D_normalized();
        updateLandmark(lm, pred, z, R);
        REQUIRE(lm.cov(0, 1) == lm.cov(1, 0));  // exactly symmetric
        const Eigen::SelfAdjointEigenSolver<Matrix2> es(lm.cov);
        minEig = std::min(minEig, es.eigenvalues().minCoeff());
        REQUIRE(es.eigenvalues().minCoeff() > 0);
    }
    CHECK(minEig > 0);
    // Consistent: the estimate sits within a few sigma of the truth, at sub-millimetre spread.
    const Vector2 e = lm.mean - truth;
    CHECK(e.dot(lm.cov.inverse() * e) < 20.0);
    CHECK(std::sqrt(lm.cov.trace()) < 1e-3);
}
