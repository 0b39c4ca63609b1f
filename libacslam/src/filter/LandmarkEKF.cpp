// SPDX-License-Identifier: BSD-3-Clause
/** @file LandmarkEKF.cpp
 * @brief Landmark EKF update and initialization; pose correction of eq. 5.
 */
#include <acslam/filter/LandmarkEKF.h>

#include <Eigen/LU>

namespace acslam
{
Matrix2 innovationCovariance(const Landmark& lm, const RangeBearingPrediction& pred,
                             const Matrix2& R)
{
    return pred.H_m * lm.cov * pred.H_m.transpose() + R;
}

void updateLandmark(Landmark& lm, const RangeBearingPrediction& pred, const Vector2& z,
                    const Matrix2& R)
{
    const Matrix2 S = innovationCovariance(lm, pred, R);
    const Matrix2 K = lm.cov * pred.H_m.transpose() * S.inverse();
    lm.mean += K * innovation(z, pred.z);
    const Matrix2 IKH = Matrix2::Identity() - K * pred.H_m;
    const Matrix2 P = IKH * lm.cov * IKH.transpose() + K * R * K.transpose();
    lm.cov = 0.5 * (P + P.transpose());
}

Landmark initLandmark(const TPose2D& x, const TPose2D& sensor, const Vector2& z, const Matrix2& R,
                      int32_t id)
{
    const InverseRangeBearing inv = inverseMeasurement(x, sensor, z);
    Landmark lm;
    lm.mean = inv.m;
    lm.cov = inv.G_z * R * inv.G_z.transpose();
    lm.id = id;
    return lm;
}

void correctPose(PoseGaussian& pose, const RangeBearingPrediction& pred, const Matrix2& Q,
                 const Vector2& z)
{
    // Gain form of eq. 5 (equal by the matrix inversion lemma); it also holds for a singular
    // prior covariance, e.g. after a step without odometry.
    const Matrix32 PHt = pose.cov * pred.H_x.transpose();
    const Eigen::Matrix<double, 3, 2> K = PHt * (pred.H_x * PHt + Q).inverse();
    const Vector3 dx = K * innovation(z, pred.z);
    const Matrix3 P = pose.cov - K * PHt.transpose();
    if (!dx.allFinite() || !P.allFinite()) return;  // overflow (absurd covariances): no update
    pose.mean = {pose.mean.x + dx[0], pose.mean.y + dx[1], wrapAngle(pose.mean.phi + dx[2])};
    pose.cov = 0.5 * (P + P.transpose());
}

}  // namespace acslam
