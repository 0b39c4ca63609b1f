// SPDX-License-Identifier: BSD-3-Clause
/** @file SharedLandmarkMap.h
 * @brief A particle's landmark map as a copy-on-write chunked array with copy-on-write spatial
 * hash grids, so that resampling copies pointers rather than landmarks and data association
 * looks only near the measurement.
 */
#pragma once

#include <acslam/filter/LandmarkEKF.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace acslam
{
/** Gershgorin upper bound of the largest eigenvalue of a (nearly) symmetric 2x2 matrix. */
inline double eigenvalueBound(const Matrix2& P)
{
    const double d = std::max(std::abs(P(0, 0)), std::abs(P(1, 1)));
    return d + std::max(std::abs(P(0, 1)), std::abs(P(1, 0)));
}

/** A particle's landmarks, indexed 0..size()-1 in insertion order.
 *
 * Storage is a persistent array of fixed-size chunks held by shared pointers: copying a map
 * copies about size() / kChunkSize + size() / 32 pointers, and a write clones only the chunks
 * it touches if another map shares them.
 *
 * Landmarks are filed in a uniform grid of square cells of side cellSize() [m], hashed into
 * buckets that are shared the same way, and tagged with their covariance tier (tier t holds
 * covariances whose eigenvalueBound() is at most tierBound(t)). candidatesNear() returns, in
 * increasing index order, the landmarks whose mean lies within a per-tier radius of a point,
 * which is how data association finds every landmark its gate could accept.
 *
 * Copies may be used from different threads, each copy by one thread at a time (the reference
 * counts are atomic).
 */
class SharedLandmarkMap
{
public:
    static constexpr size_t kChunkSize = 32;  //!< landmarks per chunk
    static constexpr int kTiers = 14;         //!< covariance tiers, a factor 4 apart
    static constexpr double kTier0 = 1e-6;    //!< covariance bound of tier 0 [m^2]
    /** kTier0 4^t, the bound of tier t (but the last, whose bound is what it holds). */
    static constexpr std::array<double, kTiers> kTierBounds = []
    {
        std::array<double, kTiers> b{};
        for (int t = 0; t < kTiers; t++) b[t] = t == 0 ? kTier0 : 4 * b[t - 1];
        return b;
    }();

    SharedLandmarkMap() = default;
    SharedLandmarkMap(const SharedLandmarkMap&) = default;  //!< shares every chunk
    SharedLandmarkMap& operator=(const SharedLandmarkMap&) = default;
    /** Leaves `other` empty (without a grid). */
    SharedLandmarkMap(SharedLandmarkMap&& other) noexcept { *this = std::move(other); }
    SharedLandmarkMap& operator=(SharedLandmarkMap&& other) noexcept;

    size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }

    /** Read access (never copies). */
    const Landmark& operator[](size_t i) const
    {
        return m_chunks[i / kChunkSize]->items[i % kChunkSize];
    }

    /** Appends a landmark (index size() before the call). */
    void push_back(const Landmark& lm);

    /** Calls f(Landmark&) on landmark i after unsharing its chunk, then re-files it if its
     * mean changed cell or its covariance changed tier. */
    template <class F>
    void modify(size_t i, F&& f)
    {
        Landmark& lm = writable(i);
        const Vector2 mean = lm.mean;
        const int tier = tierOf(lm.cov);
        f(lm);
        afterWrite(i, mean, tier, lm);
    }

    /** Removes landmark i by moving the last landmark into its place (so the last index
     * changes to i; the others keep theirs). */
    void eraseByMovingLast(size_t i);

    /** The landmarks as a plain vector (e.g. for SlamResult::landmarks). */
    std::vector<Landmark> toVector() const;
    /** Implicit conversion to a plain vector, so that `std::vector<Landmark> v = map;` keeps
     * compiling; prefer toVector(). */
    operator std::vector<Landmark>() const { return toVector(); }

    /** Upper bound of the largest eigenvalue of every covariance in tier t [m^2]; negative
     * when the tier is empty. The last tier's bound is the largest eigenvalueBound() stored
     * in it so far. */
    double tierBound(int t) const
    {
        if (m_tierCount[t] == 0) return -1;
        if (t == kTiers - 1) return m_topBound;
        return kTierBounds[t];
    }

    /** Side of the grid cells [m]; 0: no grid yet (candidatesNear() returns every index). */
    double cellSize() const { return m_cellSize; }
    /** Sets the grid's cell side [m] (> 0), refiling every landmark if it changes. */
    void setCellSize(double cellSize);

    /** Replaces `out` with the indices, ascending, of every landmark of each tier t whose mean
     * lies within radius[t] [m] of (cx, cy) (radius ignored for empty tiers; infinite: the
     * whole tier). Without a grid: every index. */
    void candidatesNear(double cx, double cy, const std::array<double, kTiers>& radius,
                        std::vector<uint32_t>& out) const;

    /** Tier of a covariance. */
    static int tierOf(const Matrix2& cov);

private:
    static constexpr size_t kBucketsPerChunk = 16;
    static constexpr size_t kBucketLoad = 2;  //!< a tier's buckets double above this mean load
    struct Chunk
    {
        std::array<Landmark, kChunkSize> items;
    };
    struct Entry
    {
        int32_t cx, cy;  //!< cell
        uint32_t index;  //!< landmark index
        int32_t tier;
        /** The landmark's mean when filed, within slack() of its mean now: candidatesNear()
         * decides most entries from it without reading the landmark. */
        double x, y;
    };
    /** How far a landmark's mean may move from the position its entry holds before it is
     * re-filed [m]: 1/64 of a cell. */
    double slack() const { return m_cellSize / 64; }
    /** kBucketsPerChunk buckets, stored back to back: bucket b is entries[start[b], start[b+1]). */
    struct BucketChunk
    {
        std::vector<Entry> entries;
        std::array<uint32_t, kBucketsPerChunk + 1> start{};
    };
    /** The hashed grid. */
    struct Grid
    {
        std::vector<std::shared_ptr<BucketChunk>> chunks;  //!< a power of 2 of them, or none
        uint32_t count = 0;                                //!< landmarks filed
    };

    /** The entry of landmark `index` filed in cell (cx, cy) (throws if there is none). */
    const Entry& entryOf(const Grid& g, uint32_t index, int32_t cx, int32_t cy) const;
    Landmark& writable(size_t i);
    void afterWrite(size_t i, const Vector2& mean, int tier, const Landmark& lm);
    int32_t cellCoordinate(double v) const;
    size_t bucketOf(const Grid& g, int32_t cx, int32_t cy) const;
    void insert(Grid& g, const Entry& e);
    void remove(Grid& g, uint32_t index, int32_t cx, int32_t cy);
    void file(uint32_t index, const Landmark& lm);
    void rebuild(Grid& g, size_t chunks);
    void fileAll();

    std::vector<std::shared_ptr<Chunk>> m_chunks;
    size_t m_size = 0;
    double m_cellSize = 0;
    double m_topBound = -1;  //!< largest eigenvalueBound() filed in the last tier, or -1
    Grid m_grid;
    std::array<uint32_t, kTiers> m_tierCount{};  //!< landmarks filed per tier
};

}  // namespace acslam
