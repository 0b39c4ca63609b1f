// SPDX-License-Identifier: BSD-3-Clause
/** @file Drift.h
 * @brief A particle's drift covariance: how far its pose may lie from the world frame in ways
 * its own map cannot show, because the map was built from the same drifting path.
 *
 * A Rao-Blackwellized particle localizes against landmarks it mapped itself, so its pose
 * covariance given its map stays at a few centimetres while the map as a whole drifts; only the
 * spread between lineages shows that drift, and 10-20 particles keep about one lineage. The
 * drift covariance keeps it per particle, under a chain model of SLAM's drift:
 *  - it grows with every step's motion noise (moved by the odometry, like a pose covariance);
 *  - each landmark records (LandmarkAnchor) the pose it was mapped from and that pose's
 *    world-frame covariance then: its Gaussian's plus the step's drift as predicted by the
 *    motion, before the step's re-observations reset it (below). The reset drift would be the
 *    chain model's own value, but it leaves out the errors of the pose and of the landmark
 *    relative to each other, which hand-overs from landmark to landmark add up: anchored with
 *    it, the 95 % ellipse on paper-world (seeds 1-5) held the truth on 27-85 % of the steps
 *    (FastSLAM 2.0) and 6-64 % (ACSLAM), against 94-100 % with the predicted drift, whose one
 *    step of motion noise per hand-over stands in for them (docs/algorithms.md);
 *  - a step that re-observes landmarks sets the pose's drift to what the best-anchored of them
 *    allows: the recorded covariance moved to the current pose as a rigid error would move it
 *    (a heading error d turns the whole displacement since, adding d times its length across
 *    it), the one with the smallest position covariance, if smaller than the drift grown so far.
 *    Landmarks mapped from one drifting path share their errors, so they are never fused as if
 *    independent: a lap of exploration grows the drift, returning to landmarks mapped early
 *    shrinks it to theirs.
 */
#pragma once

#include <acslam/filter/LandmarkEKF.h>

#include <limits>

namespace acslam
{
/** The drift of a pose moved by increment `u` from `pose`: F D F^T + noise, F the Jacobian of
 * pose (+) u with respect to pose, `noise` the step's motion covariance in the world frame. */
Matrix3 predictDrift(const Matrix3& D, const TPose2D& pose, const TPose2D& u, const Matrix3& noise);

/** Records in `lm`'s anchor the pose `x` it was mapped from and that pose's world-frame
 * covariance `C` (not finite: an unknown anchor, one that never resets a drift). */
void anchorLandmark(Landmark& lm, const TPose2D& x, const Matrix3& C);

/** One particle's step of drift updates: observe() each landmark the step associated (as
 * evidence), then result(). */
class DriftUpdate
{
public:
    /** Landmark `lm`, associated from pose `x`. */
    void observe(const Landmark& lm, const TPose2D& x);
    /** D after the step's observations (D itself when none anchors it better). */
    Matrix3 result(const Matrix3& D) const;

private:
    Matrix3 m_best = Matrix3::Zero();
    double m_bestTrace = std::numeric_limits<double>::infinity();  //!< of its position block
};

}  // namespace acslam
