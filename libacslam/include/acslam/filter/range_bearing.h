// SPDX-License-Identifier: BSD-3-Clause
/** @file range_bearing.h
 * @brief The one range-bearing measurement model of acslam: z = g(x, m), its inverse and
 * Jacobians, used by the filter, the simulator and the baselines alike.
 *
 * Conventions: robot pose x = (x, y, phi) [m, m, rad] in the world frame; the sensor sits at
 * `sensor` = (sx, sy, syaw) in the robot frame; a landmark m = (mx, my) [m]; a measurement
 * z = (range [m], bearing [rad]) in the sensor frame, bearing in (-pi, pi], 0 straight ahead,
 * positive to the left, as in mrpt::obs::CObservationBearingRange.
 */
#pragma once

#include <mrpt/math/TPose2D.h>

#include <vector>

#include <Eigen/Core>
#include <cmath>

namespace acslam
{
using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix2 = Eigen::Matrix2d;
using Matrix3 = Eigen::Matrix3d;
using Matrix23 = Eigen::Matrix<double, 2, 3>;
using Matrix32 = Eigen::Matrix<double, 3, 2>;
using mrpt::math::TPose2D;

/** Angle wrapped to (-pi, pi]. */
double wrapAngle(double a);

/** Pose composition a (+) b (b expressed in a's frame), angle wrapped. */
TPose2D compose(const TPose2D& a, const TPose2D& b);

/** The pose of `b` in the frame of `a` (a^-1 (+) b): the increment from a to b. */
TPose2D between(const TPose2D& a, const TPose2D& b);

/** The weighted mean of planar poses, circular for the heading, under weights `w` of any scale
 * (e.g. relativeWeights()). */
TPose2D weightedMeanOf(const std::vector<TPose2D>& poses, const std::vector<double>& w);

/** Jacobian of compose(a, b) with respect to b (a rotation by a.phi). */
Matrix3 composeJacobianIncrement(const TPose2D& a);

/** Jacobian of compose(a, b) with respect to a: the identity but for the heading column,
 * which turns b's displacement (a pose covariance moved by an increment b: F P F^T). */
inline Matrix3 composeJacobianPose(const TPose2D& a, const TPose2D& b)
{
    const double c = std::cos(a.phi), s = std::sin(a.phi);
    Matrix3 F = Matrix3::Identity();
    F(0, 2) = -b.x * s - b.y * c;
    F(1, 2) = b.x * c - b.y * s;
    return F;
}

/** A predicted measurement and the Jacobians of g at the linearization point. */
struct RangeBearingPrediction
{
    Vector2 z;     //!< (range [m], bearing [rad])
    Matrix23 H_x;  //!< dg/dx, with respect to the robot pose (x, y, phi)
    Matrix2 H_m;   //!< dg/dm, with respect to the landmark (mx, my)
};

/** Where a sensor mounted at `sensor` on a robot at x is, with the derivative of its position
 * by the robot's heading: the part of predictMeasurement() shared by every landmark. */
struct SensorInWorld
{
    double px, py, theta;  //!< sensor position [m] and heading [rad] (not wrapped)
    double dpx_dphi, dpy_dphi;
};
SensorInWorld sensorInWorld(const TPose2D& x, const TPose2D& sensor);

/** g(x, m): the measurement of landmark m from robot pose x through a sensor mounted at
 * `sensor` on the robot, with both Jacobians. Undefined (division by zero) when the landmark
 * coincides with the sensor; callers never initialize landmarks at range 0. */
RangeBearingPrediction predictMeasurement(const TPose2D& x, const TPose2D& sensor,
                                          const Vector2& m);
/** The same from sensorInWorld(x, sensor), computed once for many landmarks (bit-identical). */
RangeBearingPrediction predictMeasurement(const SensorInWorld& sw, const Vector2& m);

/** g^-1(x, z): the landmark position seen at measurement z, with Jacobians. */
struct InverseRangeBearing
{
    Vector2 m;     //!< landmark position [m]
    Matrix2 G_z;   //!< dm/dz
    Matrix23 G_x;  //!< dm/dx
};
InverseRangeBearing inverseMeasurement(const TPose2D& x, const TPose2D& sensor, const Vector2& z);

/** Innovation z - z_hat with the bearing wrapped to (-pi, pi]. */
inline Vector2 innovation(const Vector2& z, const Vector2& zHat)
{
    return {z[0] - zHat[0], wrapAngle(z[1] - zHat[1])};
}

/** log N(nu; 0, S) for a 2-vector, and its squared Mahalanobis distance; (-inf, +inf) when S is
 * not positive definite or the result would not be finite. */
struct GaussianLogLik
{
    double logLik;        //!< [nats] for (m, rad) measurements
    double mahalanobis2;  //!< nu^T S^-1 nu
};
GaussianLogLik gaussianLogLik2(const Vector2& nu, const Matrix2& S);

/** The log-likelihood of `g` (an innovation's Gaussian log-density and squared Mahalanobis
 * distance d2 under S) under a bivariate Student-t with `dof` degrees of freedom and the same
 * scale matrix S: log Gamma((dof + 2) / 2) - log Gamma(dof / 2) - log(dof pi) - log|S| / 2 -
 * (dof + 2) / 2 log(1 + d2 / dof). Heavier-tailed than the Gaussian, so one measurement far
 * off cannot make a particle's weight vanish; dof <= 0 returns the Gaussian g.logLik. */
double robustLogLik(const GaussianLogLik& g, double dof);

/** Noise of a range-bearing sensor: range sigma stdRange + stdRangePerMetre * range, bearing
 * sigma stdBearing, uncorrelated. */
struct RangeBearingNoise
{
    double stdRange = 0;          //!< [m]
    double stdRangePerMetre = 0;  //!< growth of the range sigma with range [m/m]
    double stdBearing = 0;        //!< [rad]

    double rangeSigma(double range) const { return stdRange + stdRangePerMetre * range; }
    /** The covariance of a measurement at `range` [m]: diag(sigma_r^2, sigma_b^2). */
    Matrix2 covariance(double range) const;
};

/** Why a measurement cannot be used. */
enum class MeasurementFault
{
    None,               //!< usable
    NotFinite,          //!< NaN or infinite range or bearing
    RangeNotPositive,   //!< range <= 0
    BeyondMaxRange,     //!< range beyond the sensor's maximum
    OutsideFieldOfView  //!< bearing outside the sensor's field of view
};

/** What a sensor can report, for checkMeasurement(). */
struct SensorLimits
{
    double maxRange = 0;    //!< [m]; <= 0 or NaN: unlimited
    double halfFov = M_PI;  //!< half the field of view [rad]; >= pi or NaN: all around
    double stdRange = 0;    //!< range noise, 1-sigma [m]
    double stdBearing = 0;  //!< bearing noise, 1-sigma [rad]
};

/** Noise margin of checkMeasurement() [sigma]: a true range just inside the maximum, plus
 * noise, may be reported just beyond it; more than this many sigmas beyond is not noise. */
constexpr double kLimitMarginSigma = 5.0;

/** Checks one measurement (range [m], bearing [rad], any wrap) against a sensor's limits:
 * invalid when not finite, when the range is <= 0, when the range exceeds maxRange by more
 * than kLimitMarginSigma * stdRange, or when the wrapped bearing is outside +-halfFov by more
 * than kLimitMarginSigma * stdBearing. */
MeasurementFault checkMeasurement(double range, double bearing, const SensorLimits& limits);

/** A fault's name, for messages and metrics: "not finite", "range <= 0", ... */
const char* toString(MeasurementFault fault);

}  // namespace acslam
