// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf_closure.cpp
 * @brief FastSlamPdf's use of loop closure (LoopCloser): the window of measurements, the
 * per-particle check before association, and the path each particle records.
 */
#include <acslam/filter/FastSlamPdf.h>

#include <mrpt/math/distributions.h>

#include <algorithm>
#include <utility>

namespace acslam
{
void FastSlamPdf::updateClosureWindow(const std::vector<Measurement>& measurements)
{
    if (options.closure.mode == LoopClosureMode::None) return;
    const size_t w = std::max(1u, options.closure.window);
    auto& win = m_closureWindow;
    win.erase(std::remove_if(win.begin(), win.end(),
                             [&](const ClosureObservation& o) { return o.step + w <= m_steps; }),
              win.end());
    for (const Measurement& m : measurements)
        win.push_back({m_steps, m.z, m.R, m.sensor, m.id, m.maxRange});
}

LoopCloser FastSlamPdf::loopCloser() const
{
    const double T = options.association_threshold;
    // A single pairing's gate: the association gate, or (LogLikelihood, whose gate depends on
    // S) the chi-square quantile of the joint test.
    const double gate2 = options.association_threshold_type == ThresholdType::Mahalanobis
                             ? T * T
                             : mrpt::math::chi2inv(options.closure.joint_probability, 2);
    return LoopCloser(options.closure, gate2);
}

ClosureOutcome FastSlamPdf::detectClosure(const FastSlamParticle& p, const PoseGaussian& pose) const
{
    const LoopClosureOptions& o = options.closure;
    // Unknown IDs: only after a measurement of the window's steps started a landmark, which
    // is what a measurement of an old landmark outside the usual gate does.
    if (o.mode == LoopClosureMode::None ||
        (!options.use_landmark_ids && !(p.newLandmarkStep != UINT32_MAX &&
                                        m_steps - p.newLandmarkStep <= std::max(1u, o.window))))
        return {};
    const std::function<int(int32_t)> indexOfId = [&](int32_t id) { return m_knownIds.find(id); };
    return loopCloser().detect(p.landmarks, p.path, m_steps, pose, m_closureWindow, p.sync,
                               options.use_landmark_ids ? &indexOfId : nullptr);
}

void FastSlamPdf::screenClosures(const MotionModel& motion)
{
    m_closureScreen = false;
    if (options.closure.mode == LoopClosureMode::None || m_particles.empty()) return;
    // The heaviest particle at its odometry prediction stands for all: the others look only
    // when it finds a closure (their maps share its ancestors'; this saves the search on
    // every other step).
    const FastSlamParticle& p = getMostLikelyParticle()->d;
    const Matrix3 J = composeJacobianIncrement(p.pose);
    PoseGaussian pose;
    pose.mean = compose(p.pose, motion.mean());
    pose.cov = J * motion.cov() * J.transpose();
    m_closureScreen = detectClosure(p, pose).accepted;
}

double FastSlamPdf::closeLoop(FastSlamParticle& p, PoseGaussian& pose, Scratch& scratch) const
{
    if (!m_closureScreen) return 0;
    const LoopCloser closer = loopCloser();
    ClosureOutcome c = detectClosure(p, pose);
    scratch.closures.detected += c.detected;
    if (!c.accepted) return 0;
    closer.apply(c, p.landmarks, p.path, m_steps, pose, options.use_landmark_ids);
    eraseLandmarks(p, c.merged);
    p.sync.closed = static_cast<uint32_t>(m_steps);
    scratch.closures.accepted++;
    scratch.closures.jump += std::hypot(c.delta[0], c.delta[1]);
    scratch.closures.moved += c.moved;
    scratch.closures.merged += c.merged.size();
    return c.logWeight;
}

void FastSlamPdf::recordStep(FastSlamParticle& p, const TPose2D& mapped, const Matrix3& noise,
                             Scratch& scratch) const
{
    const uint32_t oldest = std::exchange(scratch.oldestSeen, UINT32_MAX);
    if (options.closure.mode == LoopClosureMode::None) return;
    if (p.path.end() != m_steps) return;  // closure turned on mid-run: no path to extend
    // The odometry proposal (FastSLAM 1.0) keeps no pose covariance: its posterior is its motion
    // noise.
    const bool none = proposalOf(options.algorithm) == Proposal::Odometry;
    p.path.push_back(mapped, noise, none ? noise : p.meanCov, options.closure.path_window);
    // A landmark not seen last step was found again: the pose is tied to its part of the map.
    if (oldest != UINT32_MAX && size_t(oldest) + 1 < m_steps)
    {
        p.sync.step = static_cast<uint32_t>(m_steps);
        p.sync.seen = oldest;
    }
}

}  // namespace acslam
