// SPDX-License-Identifier: BSD-3-Clause
/** @file Bookkeeping.cpp
 * @brief Stage 5 of a particle's step, after the map: the drift covariance's reset, the path of
 * loop closure, landmark existence scores and tentative landmarks.
 */
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "filter/detail/ParticleStep.h"

namespace acslam::step
{
void ParticleStep::bookkeeping(FastSlamParticle& p, const DriftUpdate& drift, const Matrix3& noise)
{
    if (m_opt.drift_covariance) p.drift = drift.result(p.drift);
    // The pose the step mapped from: FastSLAM 1.0 and 2.0 map from the drawn pose, CESLAM and
    // ACSLAM from the corrected mean.
    recordPath(p, m_traits.mapsFromMean ? p.mean : p.pose, noise);
    if (m_opt.landmark_existence) m_scratch.prunedTotal += updateExistence(p);
    if (m_opt.tentative_hits > 0) m_scratch.prunedTotal += expireTentative(p);
}

void ParticleStep::recordPath(FastSlamParticle& p, const TPose2D& mapped, const Matrix3& noise)
{
    const uint32_t oldest = std::exchange(m_scratch.oldestSeen, UINT32_MAX);
    if (m_opt.closure.mode == LoopClosureMode::None) return;
    if (p.path.end() != m_ctx.step) return;  // closure turned on mid-run: no path to extend
    // The odometry proposal (FastSLAM 1.0) keeps no pose covariance: its posterior is its motion
    // noise.
    p.path.push_back(mapped, noise, m_traits.keepsPosterior ? p.meanCov : noise,
                     m_opt.closure.path_window);
    // A landmark not seen last step was found again: the pose is tied to its part of the map.
    if (oldest != UINT32_MAX && size_t(oldest) + 1 < m_ctx.step)
    {
        p.sync.step = static_cast<uint32_t>(m_ctx.step);
        p.sync.seen = oldest;
    }
}

void ParticleStep::markSeen(FastSlamParticle& p, size_t i)
{
    if (m_opt.landmark_existence)
    {
        p.landmarks.modify(i,
                           [&](Landmark& lm)
                           {
                               lm.existence = static_cast<float>(std::min(
                                   m_opt.existence_max, lm.existence + m_opt.existence_hit));
                           });
        m_scratch.seen.push_back(static_cast<uint32_t>(i));
    }
    if (m_opt.tentative_hits == 0) return;  // no hit counts to keep
    const uint16_t hits = p.landmarks[i].hits;
    if (hits < std::numeric_limits<uint16_t>::max())
        p.landmarks.modify(i, [](Landmark& lm) { lm.hits++; });
    if (hits + 1u == m_opt.tentative_hits)
    {  // confirmed
        const auto it = std::find(p.tentative.begin(), p.tentative.end(), uint32_t(i));
        if (it != p.tentative.end()) p.tentative.erase(it);
    }
}

size_t ParticleStep::updateExistence(FastSlamParticle& p)
{
    std::sort(m_scratch.seen.begin(), m_scratch.seen.end());
    m_scratch.pruned.clear();
    for (const SensorView& v : m_ctx.views)
    {
        if (!(v.maxRange > 0)) continue;  // no range limit: no evidence of absence
        const TPose2D s = compose(p.pose, v.sensor);
        std::array<double, SharedLandmarkMap::kTiers> radius;
        radius.fill(v.maxRange);
        p.landmarks.candidatesNear(s.x, s.y, radius, m_scratch.candidates);
        // A landmark hidden behind a nearer one (an occluder of radius occluder_radius) gives
        // no evidence of its absence.
        const double occ = m_opt.occluder_radius;
        const auto occluded = [&](const Vector2& d, double r)
        {
            for (const uint32_t k : m_scratch.candidates)
            {
                const Vector2 e = p.landmarks[k].mean - Vector2(s.x, s.y);
                const double rk = e.norm();
                if (!(rk < r - occ) || !(rk > occ)) continue;
                // the angle between the two directions against the occluder's half-width
                const double angle = std::atan2(std::abs(e.x() * d.y() - e.y() * d.x()), e.dot(d));
                if (angle < std::asin(occ / rk)) return true;
            }
            return false;
        };
        for (const uint32_t i : m_scratch.candidates)
        {
            if (p.landmarks[i].born == m_ctx.step ||
                std::binary_search(m_scratch.seen.begin(), m_scratch.seen.end(), i))
                continue;
            const Landmark& lm = p.landmarks[i];
            const double dx = lm.mean[0] - s.x, dy = lm.mean[1] - s.y;
            const double r = std::hypot(dx, dy);
            const double spread = eigenvalueBound(lm.cov);
            const double marginR = 3 * std::sqrt(v.varRange + spread);
            if (!(r > v.minRange + marginR && r < v.maxRange - marginR)) continue;
            if (v.halfFov < M_PI)
            {
                const double marginB = 3 * std::sqrt(v.varBearing + spread / (r * r));
                if (!(std::abs(wrapAngle(std::atan2(dy, dx) - s.phi)) < v.halfFov - marginB))
                    continue;
            }
            if (occ > 0 && occluded(Vector2(dx, dy), r)) continue;
            p.landmarks.modify(
                i, [&](Landmark& l) { l.existence -= static_cast<float>(m_opt.existence_miss); });
            if (p.landmarks[i].existence < m_opt.existence_prune_below)
                m_scratch.pruned.push_back(i);
        }
    }
    // Descending, so that each landmark moved into a freed slot is one that stays.
    std::sort(m_scratch.pruned.rbegin(), m_scratch.pruned.rend());
    m_scratch.pruned.erase(std::unique(m_scratch.pruned.begin(), m_scratch.pruned.end()),
                           m_scratch.pruned.end());
    eraseLandmarks(m_opt, p, m_scratch.pruned);
    return m_scratch.pruned.size();
}

size_t ParticleStep::expireTentative(FastSlamParticle& p)
{
    m_scratch.pruned.clear();
    for (const uint32_t i : p.tentative)
        if (m_ctx.step - p.landmarks[i].born >= m_opt.tentative_window)
            m_scratch.pruned.push_back(i);
    std::sort(m_scratch.pruned.rbegin(), m_scratch.pruned.rend());
    eraseLandmarks(m_opt, p, m_scratch.pruned);
    return m_scratch.pruned.size();
}

}  // namespace acslam::step
