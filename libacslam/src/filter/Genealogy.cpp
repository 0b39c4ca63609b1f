// SPDX-License-Identifier: BSD-3-Clause
/** @file Genealogy.cpp
 * @brief The particles' most recent common ancestor from the parent indices of the
 * resamplings.
 */
#include <acslam/filter/Genealogy.h>

#include <algorithm>

namespace acslam
{
void Genealogy::resampled(size_t step, const std::vector<size_t>& parents)
{
    if (m_events.size() == kMaxEvents) m_events.pop_front();
    m_events.push_back({step, std::vector<uint32_t>(parents.begin(), parents.end())});
}

size_t Genealogy::commonAncestorDepth(size_t step, size_t particles) const
{
    if (particles <= 1) return 0;  // one particle is its own ancestor
    // The distinct ancestors of today's particles, traced back one resampling at a time.
    m_lineages.resize(particles);
    for (size_t i = 0; i < particles; i++) m_lineages[i] = static_cast<uint32_t>(i);
    for (auto it = m_events.rbegin(); it != m_events.rend(); ++it)
    {
        m_next.clear();
        for (const uint32_t i : m_lineages)
            if (i < it->parents.size()) m_next.push_back(it->parents[i]);
        std::sort(m_next.begin(), m_next.end());
        m_next.erase(std::unique(m_next.begin(), m_next.end()), m_next.end());
        m_lineages.swap(m_next);
        // One lineage left: the ancestor is the parent, a particle of the step before.
        if (m_lineages.size() <= 1) return step + 1 - it->step;
    }
    if (m_events.size() == kMaxEvents) return step + 1 - m_events.front().step;
    return step + 1;
}

}  // namespace acslam
