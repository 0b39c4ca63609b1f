// SPDX-License-Identifier: BSD-3-Clause
/** @file Factors.h
 * @brief Private: the smoother's two residuals as Ceres cost functions with analytic
 * Jacobians (tests/test_smoother.cpp checks them against central differences). Parameter
 * blocks: a pose (x, y, phi) [m, m, rad], heading not wrapped; a landmark (x, y) [m].
 */
#pragma once

#include <acslam/filter/range_bearing.h>
#include <ceres/sized_cost_function.h>

namespace acslam::smoother
{
/** W with W^T W = cov^-1 (W = L^-1 for cov = L L^T); throws std::invalid_argument when cov
 * is not symmetric positive definite. */
Matrix3 sqrtInformation(const Matrix3& cov);
Matrix2 sqrtInformation(const Matrix2& cov);

/** Odometry between two poses: r = W (between(x_i, x_j) - u), the heading difference wrapped.
 * Blocks: pose i, pose j. */
class OdometryCost final : public ceres::SizedCostFunction<3, 3, 3>
{
public:
    OdometryCost(const TPose2D& increment, const Matrix3& sqrtInformation)
        : m_u(increment), m_W(sqrtInformation)
    {
    }
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    TPose2D m_u;
    Matrix3 m_W;
};

/** A range-bearing measurement: r = W (g(x, m) - z), the bearing wrapped, g the filter's
 * predictMeasurement(). Blocks: the pose, the landmark. */
class RangeBearingCost final : public ceres::SizedCostFunction<2, 3, 2>
{
public:
    RangeBearingCost(const Vector2& z, const Matrix2& sqrtInformation, const TPose2D& sensor)
        : m_z(z), m_W(sqrtInformation), m_sensor(sensor)
    {
    }
    bool Evaluate(double const* const* parameters, double* residuals,
                  double** jacobians) const override;

private:
    Vector2 m_z;
    Matrix2 m_W;
    TPose2D m_sensor;
};

}  // namespace acslam::smoother
