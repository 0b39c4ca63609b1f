// SPDX-License-Identifier: BSD-3-Clause
/** @file Genealogy.h
 * @brief The particles' family tree, kept as the parent indices of each resampling, so that
 * the depth of their most recent common ancestor (how far back the cloud is one lineage) can be
 * reported at every step.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace acslam
{
/** The resamplings of a particle set: at step `step`, particle i of the new generation is a
 * copy of particle parents[i] of the last one. Steps without a resampling keep every particle
 * its own parent. Only the last kMaxEvents resamplings are kept (memory stays flat). */
class Genealogy
{
public:
    static constexpr size_t kMaxEvents = 4096;

    void clear() { m_events.clear(); }
    /** The resampling at the start of step `step` took `parents` (one per new particle). */
    void resampled(size_t step, const std::vector<size_t>& parents);
    /** After step `step` (0-based) with `particles` particles: how many steps back their most
     * recent common ancestor lies (1: all are copies of one particle of the last step; step + 1:
     * none but the initial state, when every particle was the same; one particle: 0). Where the
     * kept resamplings do not reach it, the depth to the oldest kept one (a lower bound). */
    size_t commonAncestorDepth(size_t step, size_t particles) const;

private:
    struct Event
    {
        size_t step;
        std::vector<uint32_t> parents;
    };
    std::deque<Event> m_events;  //!< oldest first
    mutable std::vector<uint32_t> m_lineages, m_next;
};

}  // namespace acslam
