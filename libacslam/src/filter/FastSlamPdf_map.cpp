// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf_map.cpp
 * @brief FastSlamPdf's map management: landmark existence scores, tentative landmarks and the
 * removal of landmarks.
 */
#include <acslam/filter/FastSlamPdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace acslam
{
void FastSlamPdf::markSeen(FastSlamParticle& p, size_t i, Scratch& scratch) const
{
    if (options.landmark_existence) updateScore(p, i, scratch);
    if (options.tentative_hits == 0) return;  // no hit counts to keep
    const uint16_t hits = p.landmarks[i].hits;
    if (hits < std::numeric_limits<uint16_t>::max())
        p.landmarks.modify(i, [](Landmark& lm) { lm.hits++; });
    if (hits + 1u == options.tentative_hits)
    {  // confirmed
        const auto it = std::find(p.tentative.begin(), p.tentative.end(), uint32_t(i));
        if (it != p.tentative.end()) p.tentative.erase(it);
    }
}

void FastSlamPdf::updateScore(FastSlamParticle& p, size_t i, Scratch& scratch) const
{
    p.landmarks.modify(i,
                       [&](Landmark& lm)
                       {
                           lm.existence = static_cast<float>(std::min(
                               options.existence_max, lm.existence + options.existence_hit));
                       });
    scratch.seen.push_back(static_cast<uint32_t>(i));
}

size_t FastSlamPdf::updateExistence(FastSlamParticle& p, const std::vector<SensorView>& views,
                                    Scratch& scratch) const
{
    std::sort(scratch.seen.begin(), scratch.seen.end());
    scratch.pruned.clear();
    for (const SensorView& v : views)
    {
        if (!(v.maxRange > 0)) continue;  // no range limit: no evidence of absence
        const TPose2D s = compose(p.pose, v.sensor);
        std::array<double, SharedLandmarkMap::kTiers> radius;
        radius.fill(v.maxRange);
        p.landmarks.candidatesNear(s.x, s.y, radius, scratch.candidates);
        // A landmark hidden behind a nearer one (an occluder of radius occluder_radius) gives
        // no evidence of its absence.
        const double occ = options.occluder_radius;
        const auto occluded = [&](const Vector2& d, double r)
        {
            for (const uint32_t k : scratch.candidates)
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
        for (const uint32_t i : scratch.candidates)
        {
            if (p.landmarks[i].born == m_steps ||
                std::binary_search(scratch.seen.begin(), scratch.seen.end(), i))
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
                i, [&](Landmark& l) { l.existence -= static_cast<float>(options.existence_miss); });
            if (p.landmarks[i].existence < options.existence_prune_below)
                scratch.pruned.push_back(i);
        }
    }
    // Descending, so that each landmark moved into a freed slot is one that stays.
    std::sort(scratch.pruned.rbegin(), scratch.pruned.rend());
    scratch.pruned.erase(std::unique(scratch.pruned.begin(), scratch.pruned.end()),
                         scratch.pruned.end());
    eraseLandmarks(p, scratch.pruned);
    return scratch.pruned.size();
}

size_t FastSlamPdf::expireTentative(FastSlamParticle& p, Scratch& scratch) const
{
    scratch.pruned.clear();
    for (const uint32_t i : p.tentative)
        if (m_steps - p.landmarks[i].born >= options.tentative_window) scratch.pruned.push_back(i);
    std::sort(scratch.pruned.rbegin(), scratch.pruned.rend());
    eraseLandmarks(p, scratch.pruned);
    return scratch.pruned.size();
}

void FastSlamPdf::eraseLandmarks(FastSlamParticle& p, const std::vector<uint32_t>& indices) const
{
    if (options.use_landmark_ids && !indices.empty())  // the one guard of m_knownIds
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

}  // namespace acslam
