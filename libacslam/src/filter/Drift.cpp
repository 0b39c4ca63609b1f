// SPDX-License-Identifier: BSD-3-Clause
/** @file Drift.cpp
 * @brief The drift covariance's motion, landmark anchors and per-step reset.
 */
#include <acslam/filter/Drift.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace acslam
{
Matrix3 predictDrift(const Matrix3& D, const TPose2D& pose, const TPose2D& u, const Matrix3& noise)
{
    const Matrix3 F = composeJacobianPose(pose, u);
    return F * D * F.transpose() + noise;
}

void anchorLandmark(Landmark& lm, const TPose2D& x, const Matrix3& C)
{
    // Clamped: a double beyond float's range (absurd odometry) must not overflow the cast.
    const auto f = [](double v)
    {
        constexpr double kMax = std::numeric_limits<float>::max();
        return static_cast<float>(std::clamp(v, -kMax, kMax));
    };
    lm.anchor.x = f(x.x), lm.anchor.y = f(x.y);
    if (!C.allFinite())
    {  // unknown, not known exactly: it must never reset a drift
        lm.anchor.cov.fill(std::numeric_limits<float>::infinity());
        return;
    }
    lm.anchor.cov = {f(C(0, 0)), f(C(0, 1)), f(C(0, 2)), f(C(1, 1)), f(C(1, 2)), f(C(2, 2))};
}

void DriftUpdate::observe(const Landmark& lm, const TPose2D& x)
{
    const LandmarkAnchor& a = lm.anchor;
    // A rigid error of the pose the landmark was mapped from, moved to x: a heading error turns
    // the displacement since then.
    Matrix3 J = Matrix3::Identity();
    J(0, 2) = -(x.y - a.y);
    J(1, 2) = x.x - a.x;
    const Matrix3 P = J * a.covariance() * J.transpose();
    const double trace = P(0, 0) + P(1, 1);
    if (P.allFinite() && trace < m_bestTrace) m_bestTrace = trace, m_best = P;
}

Matrix3 DriftUpdate::result(const Matrix3& D) const
{
    return m_bestTrace < D(0, 0) + D(1, 1) ? m_best : D;
}

}  // namespace acslam
