// SPDX-License-Identifier: BSD-3-Clause
/** @file SharedPath.h
 * @brief A particle's recent path, one pose per step, as a copy-on-write chunked array with
 * the running sums that give the odometry-only covariance of any later pose relative to any
 * earlier one in O(1): what loop closure needs to know how far a particle may have drifted
 * from a landmark it last saw long ago, and to relax the path when a loop closes.
 */
#pragma once

#include <acslam/filter/range_bearing.h>

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace acslam
{
/** Running sums over a path's steps j of a per-step pose noise N_j (world frame) that give
 * the covariance of a later pose relative to an earlier one in O(1) (SharedPath::cross()). */
struct NoiseSums
{
    /** Sum of N_j (symmetric: xx, xy, xphi, yy, yphi, phiphi). */
    std::array<double, 6> n{};
    /** Sum of L(p_j) N_j: its rows 0 and 1 (row 2 is zero), with L(p) = [0 0 -p_y; 0 0 p_x;
     * 0 0 0] the lever of a heading error at the step's position p_j. */
    std::array<double, 6> ln{};
    /** Sum of L(p_j) N_j L(p_j)^T: (0,0), (0,1), (1,1) (the rest is zero). */
    std::array<double, 3> lnl{};
};

/** Which per-step noise a path's sums add up. */
enum class PathNoise
{
    Motion,    //!< the odometry's: the drift of dead reckoning, an upper bound
    Posterior  //!< the pose's uncertainty left after the step's measurements
};

/** One step of a path: the pose the step mapped from, and the running sums up to it. */
struct PathEntry
{
    TPose2D pose{0, 0, 0};
    double travelled = 0;           //!< distance driven since the path began [m]
    std::array<NoiseSums, 2> sums;  //!< indexed by PathNoise
};

/** A particle's path, one entry per step (step indices are those of the filter), keeping at
 * most the newest `window` steps.
 *
 * Storage is a list of fixed-size chunks held by shared pointers: copying a path copies about
 * size() / kChunkSize pointers, and a write clones only the chunks it touches if another
 * path shares them. Particles that descend from one ancestor share all but their newest chunk.
 */
class SharedPath
{
public:
    static constexpr size_t kChunkSize = 16;  //!< steps per chunk

    /** First step still kept. */
    size_t begin() const { return m_begin; }
    /** One past the newest step: the step the next push_back() records. */
    size_t end() const { return m_end; }
    bool empty() const { return m_end == m_begin; }
    /** Whether step k is kept. */
    bool has(size_t k) const { return k >= m_begin && k < m_end; }

    /** Entry of step k (has(k) must hold). */
    const PathEntry& operator[](size_t k) const
    {
        return m_chunks[k / kChunkSize - m_firstChunk]->items[k % kChunkSize];
    }

    /** Records step end(): the pose it mapped from, its motion noise in the world frame (the
     * covariance it added to the previous step's pose) and the covariance of the pose after
     * its measurements [m^2, rad^2]; then drops the oldest chunks beyond the newest `window`
     * steps (0: keep every step). */
    void push_back(const TPose2D& pose, const Matrix3& motion, const Matrix3& posterior,
                   size_t window);

    /** The odometry-only covariance of the pose at step b, at position `at`, relative to the
     * pose at step a (a <= b, both kept): the motion noise of steps a+1..b, each moved to `at`
     * by the lever of its heading error, sum_j (B - L(p_j)) N_j (B - L(p_j))^T with
     * B = I + L(at). With PathNoise::Motion it grows with every step (an upper bound of the
     * drift a filter that also sees landmarks can have), in O(1). */
    Matrix3 drift(size_t a, size_t b, const Vector2& at, PathNoise w = PathNoise::Motion) const
    {
        return cross(a, b, at, at, w);
    }

    /** The odometry-only cross-covariance of the pose at step b (at position `atB`) and a
     * later pose reached at position `atLater`, both relative to the pose at step a (a <= b):
     * sum over steps j in a+1..b of (I + L(atB) - L(p_j)) N_j (I + L(atLater) - L(p_j))^T. A
     * closing correction delta of the later pose (with drift covariance C) moves the pose of
     * step b by cross(a, b, p_b, p_later) C^-1 delta: the linear chain smoother. */
    Matrix3 cross(size_t a, size_t b, const Vector2& atB, const Vector2& atLater,
                  PathNoise w = PathNoise::Motion) const;

    /** Replaces the pose of each step k in (a, end()) by f(k, pose) and updates the running
     * sums from there on (the noise of each step stays). */
    template <class F>
    void rewrite(size_t a, F&& f)
    {
        for (size_t k = a + 1; k < m_end; k++) writable(k).pose = f(k, (*this)[k].pose);
        resum(a);
    }

private:
    struct Chunk
    {
        std::array<PathEntry, kChunkSize> items;
    };
    PathEntry& writable(size_t k);
    /** Recomputes the lever sums of the steps after a from their poses and noises. */
    void resum(size_t a);

    std::vector<std::shared_ptr<Chunk>> m_chunks;
    size_t m_firstChunk = 0;  //!< chunk index of m_chunks[0]
    size_t m_begin = 0, m_end = 0;
};

}  // namespace acslam
