// SPDX-License-Identifier: BSD-3-Clause
/** @file Prior.cpp
 * @brief Stage 1 of a particle's step: the pose Gaussian of the motion.
 */
#include "filter/detail/ParticleStep.h"

namespace acslam::step
{
PoseGaussian ParticleStep::prior(const FastSlamParticle& p, const Matrix3& noise,
                                 mrpt::random::CRandomGenerator& rng) const
{
    const MotionModel& motion = m_ctx.motion;
    PoseGaussian pose;
    pose.cov = noise;
    pose.mean = compose(p.pose, m_traits.drawsPrior ? motion.sample(rng) : motion.mean());
    if (m_traits.carriesCovariance && m_opt.carry_pose_covariance)
    {  // the last step's eq. 5 covariance, moved by the odometry (x' = x (+) u)
        const Matrix3 F = composeJacobianPose(p.pose, motion.mean());
        pose.cov += F * p.meanCov * F.transpose();
    }
    return pose;
}

}  // namespace acslam::step
