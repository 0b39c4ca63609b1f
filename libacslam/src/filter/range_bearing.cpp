// SPDX-License-Identifier: BSD-3-Clause
/** @file range_bearing.cpp
 * @brief The range-bearing measurement model g, g^-1 and their Jacobians.
 */
#include <acslam/filter/range_bearing.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace acslam
{
double wrapAngle(double a)
{
    if (a > -M_PI && a <= M_PI) return a;
    a = std::fmod(a + M_PI, 2 * M_PI);
    if (a <= 0) a += 2 * M_PI;
    return a - M_PI;
}

TPose2D compose(const TPose2D& a, const TPose2D& b)
{
    const double c = std::cos(a.phi), s = std::sin(a.phi);
    return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.phi + b.phi)};
}

TPose2D between(const TPose2D& a, const TPose2D& b)
{
    const double c = std::cos(a.phi), s = std::sin(a.phi);
    const double dx = b.x - a.x, dy = b.y - a.y;
    return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(b.phi - a.phi)};
}

Matrix3 composeJacobianIncrement(const TPose2D& a)
{
    const double c = std::cos(a.phi), s = std::sin(a.phi);
    Matrix3 J;
    J << c, -s, 0, s, c, 0, 0, 0, 1;
    return J;
}

TPose2D weightedMeanOf(const std::vector<TPose2D>& poses, const std::vector<double>& w)
{
    double sw = 0, x = 0, y = 0, c = 0, s = 0;
    for (size_t i = 0; i < poses.size(); i++)
    {
        sw += w[i], x += w[i] * poses[i].x, y += w[i] * poses[i].y;
        c += w[i] * std::cos(poses[i].phi), s += w[i] * std::sin(poses[i].phi);
    }
    return {x / sw, y / sw, std::atan2(s, c)};
}

SensorInWorld sensorInWorld(const TPose2D& x, const TPose2D& sensor)
{
    const double c = std::cos(x.phi), s = std::sin(x.phi);
    const double ox = c * sensor.x - s * sensor.y;  // sensor offset rotated into the world
    const double oy = s * sensor.x + c * sensor.y;
    return {x.x + ox, x.y + oy, x.phi + sensor.phi, -oy, ox};
}

RangeBearingPrediction predictMeasurement(const TPose2D& x, const TPose2D& sensor, const Vector2& m)
{
    return predictMeasurement(sensorInWorld(x, sensor), m);
}

RangeBearingPrediction predictMeasurement(const SensorInWorld& sw, const Vector2& m)
{
    const double dx = m[0] - sw.px, dy = m[1] - sw.py;
    const double q = dx * dx + dy * dy, r = std::sqrt(q);

    RangeBearingPrediction p;
    p.z << r, wrapAngle(std::atan2(dy, dx) - sw.theta);
    p.H_m << dx / r, dy / r, -dy / q, dx / q;
    // d(dx, dy)/d(x, y, phi) = -[1 0 dpx_dphi; 0 1 dpy_dphi]
    p.H_x.leftCols<2>() = -p.H_m;
    p.H_x.col(2) = -(p.H_m.col(0) * sw.dpx_dphi + p.H_m.col(1) * sw.dpy_dphi);
    p.H_x(1, 2) -= 1.0;
    return p;
}

InverseRangeBearing inverseMeasurement(const TPose2D& x, const TPose2D& sensor, const Vector2& z)
{
    const SensorInWorld sw = sensorInWorld(x, sensor);
    const double a = sw.theta + z[1], c = std::cos(a), s = std::sin(a), r = z[0];
    InverseRangeBearing inv;
    inv.m << sw.px + r * c, sw.py + r * s;
    inv.G_z << c, -r * s, s, r * c;
    inv.G_x << 1, 0, sw.dpx_dphi - r * s, 0, 1, sw.dpy_dphi + r * c;
    return inv;
}

GaussianLogLik gaussianLogLik2(const Vector2& nu, const Matrix2& S)
{
    const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    // S^-1 nu for a symmetric 2x2 S, without a general inverse:
    const double a = (S(1, 1) * nu[0] - S(0, 1) * nu[1]) / det;
    const double b = (-S(1, 0) * nu[0] + S(0, 0) * nu[1]) / det;
    const double d2 = nu[0] * a + nu[1] * b;
    // Not positive definite (e.g. rounding of a huge covariance) or not finite: impossible.
    if (!(det > 0) || !(S(0, 0) > 0) || !(d2 >= 0) || !std::isfinite(det) || !std::isfinite(d2))
        return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    return {-0.5 * d2 - std::log(2 * M_PI) - 0.5 * std::log(det), d2};
}

double robustLogLik(const GaussianLogLik& g, double dof)
{
    if (!(dof > 0) || !std::isfinite(g.logLik)) return g.logLik;
    // g.logLik = -d2 / 2 - log(2 pi) - log|S| / 2, hence log|S| / 2:
    const double halfLogDet = -g.logLik - 0.5 * g.mahalanobis2 - std::log(2 * M_PI);
    return std::lgamma(0.5 * (dof + 2)) - std::lgamma(0.5 * dof) - std::log(dof * M_PI) -
           halfLogDet - 0.5 * (dof + 2) * std::log1p(g.mahalanobis2 / dof);
}

Matrix2 RangeBearingNoise::covariance(double range) const
{
    Matrix2 R = Matrix2::Zero();
    R(0, 0) = rangeSigma(range) * rangeSigma(range);
    R(1, 1) = stdBearing * stdBearing;
    return R;
}

MeasurementFault checkMeasurement(double range, double bearing, const SensorLimits& limits)
{
    if (!std::isfinite(range) || !std::isfinite(bearing)) return MeasurementFault::NotFinite;
    if (!(range > 0)) return MeasurementFault::RangeNotPositive;
    const double marginR = kLimitMarginSigma * std::max(0.0, limits.stdRange);
    if (limits.maxRange > 0 && range > limits.maxRange + marginR)
        return MeasurementFault::BeyondMaxRange;
    const double marginB = kLimitMarginSigma * std::max(0.0, limits.stdBearing);
    if (limits.halfFov < M_PI && std::abs(wrapAngle(bearing)) > limits.halfFov + marginB)
        return MeasurementFault::OutsideFieldOfView;
    return MeasurementFault::None;
}

const char* toString(MeasurementFault fault)
{
    switch (fault)
    {
        case MeasurementFault::None:
            return "valid";
        case MeasurementFault::NotFinite:
            return "not finite";
        case MeasurementFault::RangeNotPositive:
            return "range <= 0";
        case MeasurementFault::BeyondMaxRange:
            return "range beyond the sensor's maximum";
        case MeasurementFault::OutsideFieldOfView:
            return "bearing outside the field of view";
    }
    return "?";
}

}  // namespace acslam
