// SPDX-License-Identifier: BSD-3-Clause
/** @file Map.cpp
 * @brief Stage 4 of a particle's step, the map: new landmarks (eq. 7), landmark EKF updates
 * (eq. 6), at once or deferred to the end of the scan; the removal of landmarks; the shared
 * table of known IDs.
 */
#include <algorithm>
#include <stdexcept>

#include "filter/detail/ParticleStep.h"

namespace acslam::step
{
int KnownIds::find(int32_t id) const
{
    const std::shared_lock lock(m_mutex);
    const auto it = m_index.find(id);
    return it == m_index.end() ? -1 : static_cast<int>(it->second);
}

size_t KnownIds::claim(int32_t id, size_t size)
{
    const std::unique_lock lock(m_mutex);
    const size_t index = m_index.emplace(id, size).first->second;
    if (index > size)
        throw std::logic_error(
            "known landmark IDs: the shared ID table and a particle's map "
            "diverged (a landmark was removed)");
    return index;
}

void ParticleStep::applyDeferred(FastSlamParticle& p)
{
    if (!m_traits.defersMap) return;
    if (m_opt.drift_covariance) m_scratch.mappedFromCov = p.drift + p.meanCov;
    for (const auto& [index, m] : m_scratch.updates) applyToMap(p, index, p.pose, *m);
}

void ParticleStep::updateLandmarkAt(FastSlamParticle& p, size_t index, const TPose2D& x,
                                    const Measurement& m)
{
    const auto step = static_cast<uint32_t>(m_ctx.step);
    p.landmarks.modify(index,
                       [&](Landmark& lm)
                       {
                           updateLandmark(lm, predictMeasurement(x, m.sensor, lm.mean), m.z, m.R);
                           m_scratch.oldestSeen = std::min(m_scratch.oldestSeen, lm.seen);
                           lm.seen = step;
                           lm.observations++;
                       });
    markSeen(p, index);
}

void ParticleStep::addLandmark(FastSlamParticle& p, const TPose2D& x, const Measurement& m)
{
    p.landmarks.setCellSize(m_ctx.cellSize);
    if (m_opt.use_landmark_ids)
    {
        const size_t index = m_ctx.knownIds.claim(m.id, p.landmarks.size());
        if (index < p.landmarks.size())
        {  // seen twice before the map caught up (FastSLAM 2.0 defers): update instead
            updateLandmarkAt(p, index, x, m);
            return;
        }
    }
    Landmark lm = initLandmark(x, m.sensor, m.z, m.R, m_opt.use_landmark_ids ? m.id : -1);
    if (m_opt.drift_covariance) anchorLandmark(lm, x, m_scratch.mappedFromCov);
    if (m_opt.landmark_existence) lm.existence = static_cast<float>(m_opt.existence_hit);
    const auto step = static_cast<uint32_t>(m_ctx.step);
    lm.born = lm.seen = step;
    p.newLandmarkStep = step;
    if (m_opt.tentative_hits > 0) p.tentative.push_back(static_cast<uint32_t>(p.landmarks.size()));
    p.landmarks.push_back(lm);
}

void eraseLandmarks(const FastSlamOptions& options, FastSlamParticle& p,
                    const std::vector<uint32_t>& indices)
{
    if (options.use_landmark_ids && !indices.empty())  // the one guard of KnownIds
        throw std::logic_error(
            "known landmark IDs: no landmark may be removed (one ID table "
            "serves every particle)");
    for (const uint32_t i : indices)
    {
        const auto last = static_cast<uint32_t>(p.landmarks.size() - 1);
        auto& t = p.tentative;
        t.erase(std::remove(t.begin(), t.end(), i), t.end());
        if (i != last) std::replace(t.begin(), t.end(), last, i);  // it moves into slot i
        p.landmarks.eraseByMovingLast(i);
    }
}

}  // namespace acslam::step
