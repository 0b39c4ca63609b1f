// SPDX-License-Identifier: BSD-3-Clause
/** @file Closure.cpp
 * @brief Stage 2 of a particle's step, loop closure (LoopCloser): the per-particle check
 * before association and its correction; the window of measurements it checks.
 */
#include <mrpt/math/distributions.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "filter/detail/ParticleStep.h"

namespace acslam::step
{
void updateClosureWindow(const FastSlamOptions& options, size_t step,
                         const std::vector<Measurement>& measurements,
                         std::vector<ClosureObservation>& win)
{
    if (options.closure.mode == LoopClosureMode::None) return;
    const size_t w = std::max(1u, options.closure.window);
    win.erase(std::remove_if(win.begin(), win.end(),
                             [&](const ClosureObservation& o) { return o.step + w <= step; }),
              win.end());
    for (const Measurement& m : measurements)
        win.push_back({step, m.z, m.R, m.sensor, m.id, m.maxRange});
}

LoopCloser loopCloserFor(const FastSlamOptions& options)
{
    const double T = options.association_threshold;
    // A single pairing's gate: the association gate, or (LogLikelihood, whose gate depends on
    // S) the chi-square quantile of the joint test.
    const double gate2 = options.association_threshold_type == ThresholdType::Mahalanobis
                             ? T * T
                             : mrpt::math::chi2inv(options.closure.joint_probability, 2);
    return LoopCloser(options.closure, gate2);
}

ClosureOutcome detectClosure(const StepContext& ctx, const FastSlamParticle& p,
                             const PoseGaussian& pose)
{
    const FastSlamOptions& options = ctx.options;
    const size_t step = ctx.step;
    const LoopClosureOptions& o = options.closure;
    // Unknown IDs: only after a measurement of the window's steps started a landmark, which
    // is what a measurement of an old landmark outside the usual gate does.
    if (o.mode == LoopClosureMode::None ||
        (!options.use_landmark_ids &&
         !(p.newLandmarkStep != UINT32_MAX && step - p.newLandmarkStep <= std::max(1u, o.window))))
        return {};
    const std::function<int(int32_t)> indexOfId = [&](int32_t id) { return ctx.knownIds.find(id); };
    return loopCloserFor(options).detect(p.landmarks, p.path, step, pose, ctx.closureWindow, p.sync,
                                         options.use_landmark_ids ? &indexOfId : nullptr);
}

double ParticleStep::closeLoop(FastSlamParticle& p, PoseGaussian& pose)
{
    if (!m_ctx.closureScreen) return 0;
    const LoopCloser closer = loopCloserFor(m_opt);
    ClosureOutcome c = detectClosure(m_ctx, p, pose);
    m_scratch.closures.detected += c.detected;
    if (!c.accepted) return 0;
    closer.apply(c, p.landmarks, p.path, m_ctx.step, pose, m_opt.use_landmark_ids);
    eraseLandmarks(m_opt, p, c.merged);
    p.sync.closed = static_cast<uint32_t>(m_ctx.step);
    m_scratch.closures.accepted++;
    m_scratch.closures.jump += std::hypot(c.delta[0], c.delta[1]);
    m_scratch.closures.moved += c.moved;
    m_scratch.closures.merged += c.merged.size();
    return c.logWeight;
}

}  // namespace acslam::step
