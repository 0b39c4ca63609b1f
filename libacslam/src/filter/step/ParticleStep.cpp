// SPDX-License-Identifier: BSD-3-Clause
/** @file ParticleStep.cpp
 * @brief One particle's step: the stages in order (ParticleStep.h), and the associate-and-
 * correct loop that all algorithms share.
 */
#include "filter/detail/ParticleStep.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace acslam::step
{
ParticleStep::ParticleStep(const StepContext& ctx, Scratch& scratch)
    : m_ctx(ctx),
      m_opt(ctx.options),
      m_scratch(scratch),
      m_traits(traitsOf(proposalOf(ctx.options.algorithm))),
      m_poseTerm(m_traits.poseTerm ||
                 (m_traits.poseTermByOption && ctx.options.pose_uncertainty_in_association)),
      m_drawsPose(m_traits.drawsPose || (m_traits.drawsPoseByOption &&
                                         ctx.options.corrected_pose == CorrectedPose::Sample))
{
}

double ParticleStep::run(FastSlamParticle& p, mrpt::random::CRandomGenerator& rng)
{
    m_scratch.seen.clear();
    m_scratch.updates.clear();
    const Matrix3 J = composeJacobianIncrement(p.pose);
    const Matrix3 noise = J * m_ctx.motion.cov() * J.transpose();  // in the world frame
    // 1. prior
    PoseGaussian pose = prior(p, noise, rng);
    if (m_opt.drift_covariance) p.drift = predictDrift(p.drift, p.pose, m_ctx.motion.mean(), noise);
    // 2. closure
    double stepLogLik = closeLoop(p, pose);
    if (!m_traits.correctsPose) p.pose = p.mean = pose.mean;  // the drawn pose is final
    // 3. associate and correct (4. map, at once)
    DriftUpdate drift;
    stepLogLik += associateAndCorrect(p, pose, drift);
    settlePose(p, pose, rng);
    // 4. map, deferred
    applyDeferred(p);
    // 5. bookkeeping
    bookkeeping(p, drift, noise);
    return stepLogLik;
}

/* Each measurement weighs the particle in the same way: an associated, confirmed landmark by
 * its likelihood (at the pose before its correction), a new or tentative one by the new-landmark
 * factor, an outlier or ambiguous one as notApplied() says. */
double ParticleStep::associateAndCorrect(FastSlamParticle& p, PoseGaussian& pose,
                                         DriftUpdate& drift)
{
    const Matrix3* poseCov = m_poseTerm ? &pose.cov : nullptr;
    const bool driftOn = m_opt.drift_covariance;
    double logLik = 0;
    planScan(p, pose.mean, poseCov);
    for (const uint32_t j : m_scratch.order)
    {
        const Measurement& m = m_ctx.measurements[j];
        const Association a = associateInScan(p, pose.mean, poseCov, m, j);
        if (notApplied(a, m, logLik)) continue;
        // A new or tentative landmark is not yet evidence about the pose.
        const bool evidence = a.index >= 0 && !isTentative(p, a.index);
        logLik += evidence ? weightOf(a) : newLandmarkLogWeight(m);
        if (evidence && driftOn) drift.observe(p.landmarks[a.index], pose.mean);
        if (evidence && m_traits.correctsPose) correctPose(pose, a.pred, a.Q, m.z);
        if (m_traits.defersMap)
            m_scratch.updates.emplace_back(a.index, &m);
        else
        {
            if (driftOn)
                m_scratch.mappedFromCov =
                    p.drift + (m_traits.correctsPose ? pose.cov : Matrix3::Zero());
            applyToMap(p, a.index, pose.mean, m);
        }
    }
    return logLik;
}

namespace
{
TPose2D sampleGaussian(const PoseGaussian& g, mrpt::random::CRandomGenerator& rng)
{
    Eigen::LLT<Matrix3> llt(g.cov);
    if (llt.info() != Eigen::Success) return g.mean;  // degenerate (e.g. no motion)
    Vector3 n;
    for (int i = 0; i < 3; i++) n[i] = rng.drawGaussian1D_normalized();
    const Vector3 d = llt.matrixL() * n;
    if (!d.allFinite()) return g.mean;  // overflow of an absurd covariance
    return {g.mean.x + d[0], g.mean.y + d[1], wrapAngle(g.mean.phi + d[2])};
}
}  // namespace

void ParticleStep::settlePose(FastSlamParticle& p, const PoseGaussian& pose,
                              mrpt::random::CRandomGenerator& rng) const
{
    if (!m_traits.correctsPose) return;
    p.pose = m_drawsPose ? sampleGaussian(pose, rng) : pose.mean;
    p.mean = pose.mean;
    p.meanCov = pose.cov;
}

}  // namespace acslam::step
