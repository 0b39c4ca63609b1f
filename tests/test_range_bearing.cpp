// SPDX-License-Identifier: BSD-3-Clause
/** @file test_range_bearing.cpp
 * @brief g, g^-1 and their Jacobians against finite differences.
 */
#include <acslam/filter/range_bearing.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "test_common.h"

using namespace acslam;

namespace
{
constexpr double kStep = 1e-6, kTol = 1e-6;

/** Central differences of f (returning a 2-vector) along each coordinate of x. */
template <int N, typename F>
Eigen::Matrix<double, 2, N> numericJacobian(const Eigen::Matrix<double, N, 1>& x, F f)
{
    Eigen::Matrix<double, 2, N> J;
    for (int i = 0; i < N; i++)
    {
        Eigen::Matrix<double, N, 1> a = x, b = x;
        a[i] += kStep, b[i] -= kStep;
        Vector2 d = f(a) - f(b);
        d[1] = wrapAngle(d[1]);  // bearing differences across +-pi
        J.col(i) = d / (2 * kStep);
    }
    return J;
}

struct Case
{
    TPose2D robot, sensor;
    Vector2 landmark;
};
/** A landmark 3 m straight behind the sensor, shifted `side` metres to the sensor's left. */
Vector2 behindSensor(const TPose2D& robot, const TPose2D& sensor, double side)
{
    const TPose2D s = compose(robot, sensor);
    return {s.x - 3 * std::cos(s.phi) - side * std::sin(s.phi),
            s.y - 3 * std::sin(s.phi) + side * std::cos(s.phi)};
}
// Sensor offsets on the robot, and landmarks right behind the sensor (bearing near +-pi).
const Case kCases[] = {
    {{0, 0, 0}, {0, 0, 0}, {2, 1}},
    {{1.5, -2.0, 0.7}, {0.3, -0.1, 0.2}, {4, 3}},
    {{-1, 2, M_PI - 0.01}, {0.5, 0.2, -0.3}, {-6, 2.3}},
    {{0, 0, 0.2}, {0.4, 0.1, 0.3}, behindSensor({0, 0, 0.2}, {0.4, 0.1, 0.3}, +0.02)},
    {{0, 0, 0.2}, {0.4, 0.1, 0.3}, behindSensor({0, 0, 0.2}, {0.4, 0.1, 0.3}, -0.02)},
};
}  // namespace

TEST_CASE("wrapAngle maps every angle into -pi..pi", "[range_bearing]")
{
    CHECK(wrapAngle(M_PI) == Approx(M_PI));
    CHECK(wrapAngle(-M_PI) == Approx(M_PI));
    CHECK(wrapAngle(3 * M_PI + 0.1) == Approx(-M_PI + 0.1));
    CHECK(wrapAngle(-7.0) == Approx(-7.0 + 2 * M_PI));
    CHECK(wrapAngle(0.3) == 0.3);
}

TEST_CASE("measurement Jacobians match finite differences", "[range_bearing]")
{
    for (const Case& c : kCases)
    {
        const auto p = predictMeasurement(c.robot, c.sensor, c.landmark);
        const Vector3 x(c.robot.x, c.robot.y, c.robot.phi);
        const auto Hx = numericJacobian<3>(
            x,
            [&](const Vector3& v) {
                return predictMeasurement({v[0], v[1], v[2]}, c.sensor, c.landmark).z;
            });
        const auto Hm = numericJacobian<2>(c.landmark, [&](const Vector2& m)
                                           { return predictMeasurement(c.robot, c.sensor, m).z; });
        INFO("robot " << c.robot.asString() << " bearing " << p.z[1]);
        CHECK((p.H_x - Hx).cwiseAbs().maxCoeff() < kTol);
        CHECK((p.H_m - Hm).cwiseAbs().maxCoeff() < kTol);
        CHECK(std::abs(p.z[1]) <= M_PI);
    }
}

TEST_CASE("bearings near +-pi are predicted on the right side", "[range_bearing]")
{
    // The two landmarks straddle the ray straight behind the sensor: one seen at bearing just
    // below +pi (to the left), the other just above -pi (to the right).
    const auto left = predictMeasurement(kCases[3].robot, kCases[3].sensor, kCases[3].landmark);
    const auto right = predictMeasurement(kCases[4].robot, kCases[4].sensor, kCases[4].landmark);
    CHECK(left.z[1] > 3.0);
    CHECK(right.z[1] < -3.0);
    CHECK(std::abs(innovation(left.z, right.z)[1]) < 0.02);  // wrapped, not ~2 pi
}

TEST_CASE("inverse model inverts g and its Jacobians match finite differences", "[range_bearing]")
{
    for (const Case& c : kCases)
    {
        const Vector2 z = predictMeasurement(c.robot, c.sensor, c.landmark).z;
        const auto inv = inverseMeasurement(c.robot, c.sensor, z);
        CHECK((inv.m - c.landmark).norm() < 1e-9);

        const auto Gz = numericJacobian<2>(
            z, [&](const Vector2& zz) { return inverseMeasurement(c.robot, c.sensor, zz).m; });
        // The bearing wrap in numericJacobian is harmless here: position differences are tiny.
        CHECK((inv.G_z - Gz).cwiseAbs().maxCoeff() < kTol);
        const Vector3 x(c.robot.x, c.robot.y, c.robot.phi);
        const auto Gx =
            numericJacobian<3>(x,
                               [&](const Vector3& v) {
                                   return inverseMeasurement({v[0], v[1], v[2]}, c.sensor, z).m;
                               });
        CHECK((inv.G_x - Gx).cwiseAbs().maxCoeff() < kTol);
        // G_z is the inverse of H_m at the same point.
        const auto p = predictMeasurement(c.robot, c.sensor, c.landmark);
        CHECK((inv.G_z * p.H_m - Matrix2::Identity()).cwiseAbs().maxCoeff() < 1e-9);
    }
}

TEST_CASE("pose composition and its Jacobian", "[range_bearing]")
{
    const TPose2D a{1, 2, M_PI / 2}, b{1, 0, M_PI};
    const TPose2D c = compose(a, b);
    CHECK(c.x == Approx(1.0).margin(1e-12));
    CHECK(c.y == Approx(3.0));
    CHECK(c.phi == Approx(-M_PI / 2));
    const Matrix3 J = composeJacobianIncrement(a);
    CHECK(J(0, 1) == Approx(-1.0));
    CHECK(J(1, 0) == Approx(1.0));
}

TEST_CASE("Gaussian log-likelihood of a 2-vector", "[range_bearing]")
{
    Matrix2 S;
    S << 4, 1, 1, 2;
    const Vector2 nu(1, -1);
    const auto ll = gaussianLogLik2(nu, S);
    const double d2 = nu.dot(S.inverse() * nu);
    CHECK(ll.mahalanobis2 == Approx(d2));
    CHECK(ll.logLik == Approx(-0.5 * d2 - std::log(2 * M_PI) - 0.5 * std::log(7.0)));
}

TEST_CASE("Student-t log-likelihood: closed form, Gaussian limit, heavier tails", "[range_bearing]")
{
    Matrix2 S;
    S << 0.04, 0.01, 0.01, 0.09;
    const Vector2 nu(0.1, -0.2);
    const GaussianLogLik g = gaussianLogLik2(nu, S);
    const double d2 = g.mahalanobis2, dof = 4;
    // Bivariate t: Gamma((v+2)/2) / (Gamma(v/2) v pi |S|^1/2) (1 + d2/v)^-(v+2)/2; for v = 4:
    // Gamma(3) / Gamma(2) = 2.
    const double closed = std::log(2.0 / (dof * M_PI * std::sqrt(S.determinant()))) -
                          0.5 * (dof + 2) * std::log(1 + d2 / dof);
    CHECK(robustLogLik(g, dof) == Approx(closed).epsilon(1e-12));
    CHECK(robustLogLik(g, 0) == g.logLik);  // 0: the Gaussian itself
    CHECK(robustLogLik(g, 1e7) == Approx(g.logLik).epsilon(1e-5));
    // A 20-sigma innovation: the Gaussian gives ~ -200 nats, the t only a few tens less
    // than at the centre.
    const GaussianLogLik far = gaussianLogLik2(20 * Vector2(std::sqrt(S(0, 0)), 0), S);
    const GaussianLogLik centre = gaussianLogLik2(Vector2::Zero(), S);
    CHECK(centre.logLik - far.logLik > 150);
    CHECK(robustLogLik(centre, dof) - robustLogLik(far, dof) < 20);
}

TEST_CASE("range noise that grows with range", "[range_bearing]")
{
    const RangeBearingNoise noise{0.02, 0.05, mrpt::DEG2RAD(0.5)};
    CHECK(noise.rangeSigma(0) == Approx(0.02));
    CHECK(noise.rangeSigma(4) == Approx(0.22));
    const Matrix2 R = noise.covariance(4);
    CHECK(R(0, 0) == Approx(0.22 * 0.22));
    CHECK(R(1, 1) == Approx(mrpt::square(mrpt::DEG2RAD(0.5))));
    CHECK(R(0, 1) == 0);
    CHECK(R(1, 0) == 0);
}

TEST_CASE("checkMeasurement rejects each kind of invalid measurement")
{
    SensorLimits l;
    l.maxRange = 10, l.halfFov = M_PI / 2, l.stdRange = 0.1, l.stdBearing = 0.01;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(checkMeasurement(5, 0.3, l) == MeasurementFault::None);
    CHECK(checkMeasurement(nan, 0.3, l) == MeasurementFault::NotFinite);
    CHECK(checkMeasurement(inf, 0.3, l) == MeasurementFault::NotFinite);
    CHECK(checkMeasurement(5, -inf, l) == MeasurementFault::NotFinite);
    CHECK(checkMeasurement(0, 0.3, l) == MeasurementFault::RangeNotPositive);
    CHECK(checkMeasurement(-2, 0.3, l) == MeasurementFault::RangeNotPositive);
    CHECK(checkMeasurement(10.49, 0, l) == MeasurementFault::None);  // within 5 sigma
    CHECK(checkMeasurement(10.51, 0, l) == MeasurementFault::BeyondMaxRange);
    CHECK(checkMeasurement(1e30, 0, l) == MeasurementFault::BeyondMaxRange);
    CHECK(checkMeasurement(5, M_PI / 2 + 0.049, l) == MeasurementFault::None);
    CHECK(checkMeasurement(5, -M_PI / 2 - 0.051, l) == MeasurementFault::OutsideFieldOfView);
    CHECK(checkMeasurement(5, 2 * M_PI + 0.3, l) == MeasurementFault::None);  // wrapped
    l.maxRange = 0, l.halfFov = M_PI;                                         // unlimited
    CHECK(checkMeasurement(1e30, M_PI, l) == MeasurementFault::None);
    CHECK(toString(MeasurementFault::BeyondMaxRange) ==
          std::string("range beyond the sensor's maximum"));
}

TEST_CASE("gaussianLogLik2 of a covariance that is not positive definite is impossible and not NaN")
{
    Matrix2 S;
    S << 1, 2, 2, 1;  // det -3
    GaussianLogLik ll = gaussianLogLik2({0.1, 0.1}, S);
    CHECK(ll.logLik == -std::numeric_limits<double>::infinity());
    CHECK(ll.mahalanobis2 == std::numeric_limits<double>::infinity());
    S << 1e76, 1e76, 1e76, 1e76;  // singular by rounding
    CHECK(gaussianLogLik2({1, 0}, S).logLik == -std::numeric_limits<double>::infinity());
    S << 1, 0, 0, 1;
    CHECK(gaussianLogLik2({std::nan(""), 0}, S).logLik == -std::numeric_limits<double>::infinity());
    CHECK(gaussianLogLik2({0, 0}, S).logLik == Approx(-std::log(2 * M_PI)));
}
