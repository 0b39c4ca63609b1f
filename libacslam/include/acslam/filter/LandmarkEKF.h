// SPDX-License-Identifier: BSD-3-Clause
/** @file LandmarkEKF.h
 * @brief One landmark's 2x2 EKF (update, initialization from the inverse model) and the
 * EKF-style correction of a particle's pose by one measurement (the CESLAM step).
 */
#pragma once

#include <acslam/filter/range_bearing.h>

#include <array>

#include <cstdint>
#include <vector>

namespace acslam
{
/** drift_covariance: the pose a landmark was mapped from (its position) and that pose's
 * world-frame covariance then (see Drift.h), in floats (32 bytes). A zero covariance: the
 * landmark is known exactly (a given map); an infinite one: unknown, it never anchors a drift. */
struct LandmarkAnchor
{
    float x = 0, y = 0;  //!< the position it was mapped from [m]
    /** The covariance's upper triangle: xx, xy, xphi, yy, yphi, phiphi [m^2, m rad, rad^2]. */
    std::array<float, 6> cov{0, 0, 0, 0, 0, 0};
    /** The covariance as a matrix. */
    Matrix3 covariance() const
    {
        Matrix3 C;
        C << cov[0], cov[1], cov[2], cov[1], cov[3], cov[4], cov[2], cov[4], cov[5];
        return C;
    }
};

/** A landmark in one particle's map: Gaussian over its 2D position. */
struct Landmark
{
    Vector2 mean = Vector2::Zero();  //!< position [m]
    Matrix2 cov = Matrix2::Zero();   //!< covariance [m^2]
    int32_t id = -1;                 //!< observation ID when associations are known, else -1
    float existence = 0;  //!< existence log-odds score (FastSlamPdf::TOptions::landmark_existence)
    uint32_t born = 0;    //!< the step it was created in
    uint32_t seen = 0;    //!< the last step it was associated in (or created)
    /** Associations since it was created, saturating; counted only with
     * FastSlamPdf::TOptions::tentative_hits > 0. */
    uint16_t hits = 0;
    /** Measurements that created or updated it (summed when loop closure merges two). */
    uint32_t observations = 1;
    LandmarkAnchor anchor;  //!< drift_covariance: where it was mapped from
};

/** A particle's landmark map. */
using LandmarkMap = std::vector<Landmark>;

/** Innovation covariance S = H_m P H_m^T + R of a measurement of `lm` (eq. 4). */
Matrix2 innovationCovariance(const Landmark& lm, const RangeBearingPrediction& pred,
                             const Matrix2& R);

/** EKF update of `lm` with measurement z (eq. 6), with `pred` predicted from the pose used for
 * the update. Joseph form, so that the covariance stays symmetric positive definite. */
void updateLandmark(Landmark& lm, const RangeBearingPrediction& pred, const Vector2& z,
                    const Matrix2& R);

/** A new landmark from measurement z seen from pose x (eq. 7): mean g^-1(x, z), covariance
 * G_z R G_z^T = (H_m^T R^-1 H_m)^-1. */
Landmark initLandmark(const TPose2D& x, const TPose2D& sensor, const Vector2& z, const Matrix2& R,
                      int32_t id = -1);

/** Gaussian over a robot pose: mean and 3x3 covariance. */
struct PoseGaussian
{
    TPose2D mean;
    Matrix3 cov = Matrix3::Zero();
};

/** Corrects a pose Gaussian with one measurement of a known landmark (eq. 5):
 * Sigma' = [H_x^T Q^-1 H_x + Sigma^-1]^-1, mu' = mu + Sigma' H_x^T Q^-1 (z - z_hat), where
 * Q = H_m P H_m^T + R is the innovation covariance without the pose term and `pred` is
 * predicted at pose.mean. Leaves `pose` as it is if the update overflows (absurd covariances). */
void correctPose(PoseGaussian& pose, const RangeBearingPrediction& pred, const Matrix2& Q,
                 const Vector2& z);

}  // namespace acslam
