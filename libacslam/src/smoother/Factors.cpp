// SPDX-License-Identifier: BSD-3-Clause
/** @file Factors.cpp
 * @brief The odometry and range-bearing residuals and their Jacobians.
 */
#include "smoother/detail/Factors.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace acslam::smoother
{
namespace
{
template <int Rows, int Cols>
using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Rows, Cols, Eigen::RowMajor>>;

template <int N>
Eigen::Matrix<double, N, N> sqrtInformationOf(const Eigen::Matrix<double, N, N>& cov)
{
    const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(cov);
    if (!cov.allFinite() || !cov.isApprox(cov.transpose()) || llt.info() != Eigen::Success)
        throw std::invalid_argument("a factor's covariance is not symmetric positive definite");
    Eigen::Matrix<double, N, N> L = llt.matrixL();
    return L.template triangularView<Eigen::Lower>().solve(Eigen::Matrix<double, N, N>::Identity());
}
}  // namespace

Matrix3 sqrtInformation(const Matrix3& cov)
{
    return sqrtInformationOf<3>(cov);
}
Matrix2 sqrtInformation(const Matrix2& cov)
{
    return sqrtInformationOf<2>(cov);
}

bool OdometryCost::Evaluate(double const* const* parameters, double* residuals,
                            double** jacobians) const
{
    const double* a = parameters[0];
    const double* b = parameters[1];
    const double c = std::cos(a[2]), s = std::sin(a[2]);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double x = c * dx + s * dy, y = -s * dx + c * dy;  // between(a, b)
    const Vector3 e(x - m_u.x, y - m_u.y, wrapAngle(b[2] - a[2] - m_u.phi));
    Eigen::Map<Vector3> r(residuals);
    r = m_W * e;
    if (!jacobians) return true;
    if (jacobians[0])
    {
        Matrix3 J;
        J << -c, -s, y, s, -c, -x, 0, 0, -1;
        RowMajorMap<3, 3>{jacobians[0]} = m_W * J;
    }
    if (jacobians[1])
    {
        Matrix3 J;
        J << c, s, 0, -s, c, 0, 0, 0, 1;
        RowMajorMap<3, 3>{jacobians[1]} = m_W * J;
    }
    return true;
}

bool RangeBearingCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const
{
    const double* x = parameters[0];
    const double* m = parameters[1];
    const RangeBearingPrediction p = predictMeasurement({x[0], x[1], x[2]}, m_sensor, {m[0], m[1]});
    if (!p.z.allFinite()) return false;  // the landmark on the sensor: Ceres rejects the step
    Eigen::Map<Vector2> r(residuals);
    r = m_W * innovation(p.z, m_z);
    if (!jacobians) return true;
    if (jacobians[0]) RowMajorMap<2, 3>{jacobians[0]} = m_W * p.H_x;
    if (jacobians[1]) RowMajorMap<2, 2>{jacobians[1]} = m_W * p.H_m;
    return true;
}

}  // namespace acslam::smoother
