// SPDX-License-Identifier: BSD-3-Clause
/** @file SharedLandmarkMap.cpp
 * @brief Copy-on-write chunks and the copy-on-write hashed grids of SharedLandmarkMap.
 */
#include <acslam/filter/SharedLandmarkMap.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace acslam
{
namespace
{
constexpr double kCellLimit = 1 << 30;  //!< cell coordinates are clamped to +-2^30

template <class T>
T& unshared(std::shared_ptr<T>& ptr)
{
    if (ptr.use_count() > 1) ptr = std::make_shared<T>(*ptr);
    return *ptr;
}
}  // namespace

SharedLandmarkMap& SharedLandmarkMap::operator=(SharedLandmarkMap&& other) noexcept
{
    if (this == &other) return *this;
    m_chunks = std::move(other.m_chunks);
    m_grid.chunks = std::move(other.m_grid.chunks);
    m_grid.count = std::exchange(other.m_grid.count, 0);
    m_size = std::exchange(other.m_size, 0);
    m_cellSize = std::exchange(other.m_cellSize, 0.0);
    m_topBound = std::exchange(other.m_topBound, -1.0);
    m_tierCount = std::exchange(other.m_tierCount, {});
    other.m_chunks.clear();
    other.m_grid.chunks.clear();
    return *this;
}

int SharedLandmarkMap::tierOf(const Matrix2& cov)
{
    const double b = eigenvalueBound(cov) / kTier0;
    if (!(b > 1)) return std::isnan(b) ? kTiers - 1 : 0;
    int e = 0;
    std::frexp(b, &e);  // b <= 2^e <= 4^ceil(e/2)
    return std::min((e + 1) / 2, kTiers - 1);
}

int32_t SharedLandmarkMap::cellCoordinate(double v) const
{
    const double c = std::floor(v / m_cellSize);
    if (!(c > -kCellLimit)) return static_cast<int32_t>(-kCellLimit);  // also NaN
    if (c > kCellLimit) return static_cast<int32_t>(kCellLimit);
    return static_cast<int32_t>(c);
}

size_t SharedLandmarkMap::bucketOf(const Grid& g, int32_t cx, int32_t cy) const
{
    uint32_t h = static_cast<uint32_t>(cx) * 73856093u ^ static_cast<uint32_t>(cy) * 19349663u;
    h ^= h >> 15;
    return h & (g.chunks.size() * kBucketsPerChunk - 1);
}

void SharedLandmarkMap::insert(Grid& g, const Entry& e)
{
    if (g.chunks.empty()) rebuild(g, 1);
    if (g.count + 1 > g.chunks.size() * kBucketsPerChunk * kBucketLoad)
        rebuild(g, 2 * g.chunks.size());
    const size_t b = bucketOf(g, e.cx, e.cy);
    BucketChunk& c = unshared(g.chunks[b / kBucketsPerChunk]);
    const size_t local = b % kBucketsPerChunk;
    c.entries.insert(c.entries.begin() + c.start[local + 1], e);
    for (size_t k = local + 1; k <= kBucketsPerChunk; k++) c.start[k]++;
    g.count++;
    m_tierCount[e.tier]++;
}

const SharedLandmarkMap::Entry& SharedLandmarkMap::entryOf(const Grid& g, uint32_t index,
                                                           int32_t cx, int32_t cy) const
{
    const size_t b = bucketOf(g, cx, cy);
    const BucketChunk& c = *g.chunks[b / kBucketsPerChunk];
    const size_t local = b % kBucketsPerChunk;
    for (uint32_t k = c.start[local]; k < c.start[local + 1]; k++)
        if (c.entries[k].index == index) return c.entries[k];
    throw std::logic_error("SharedLandmarkMap: landmark missing from its grid cell");
}

void SharedLandmarkMap::remove(Grid& g, uint32_t index, int32_t cx, int32_t cy)
{
    const size_t b = bucketOf(g, cx, cy);
    BucketChunk& c = unshared(g.chunks[b / kBucketsPerChunk]);
    const size_t local = b % kBucketsPerChunk;
    for (uint32_t k = c.start[local]; k < c.start[local + 1]; k++)
        if (c.entries[k].index == index)
        {
            m_tierCount[c.entries[k].tier]--;
            c.entries.erase(c.entries.begin() + k);
            for (size_t j = local + 1; j <= kBucketsPerChunk; j++) c.start[j]--;
            g.count--;
            return;
        }
    throw std::logic_error("SharedLandmarkMap: landmark missing from its grid cell");
}

void SharedLandmarkMap::rebuild(Grid& g, size_t chunks)
{
    std::vector<Entry> all;
    all.reserve(g.count);
    for (const auto& c : g.chunks) all.insert(all.end(), c->entries.begin(), c->entries.end());
    std::sort(all.begin(), all.end(),
              [](const Entry& a, const Entry& b) { return a.index < b.index; });
    g.chunks.assign(chunks, nullptr);
    std::vector<std::vector<Entry>> buckets(chunks * kBucketsPerChunk);
    for (const Entry& e : all) buckets[bucketOf(g, e.cx, e.cy)].push_back(e);
    for (size_t k = 0; k < chunks; k++)
    {
        auto c = std::make_shared<BucketChunk>();
        for (size_t l = 0; l < kBucketsPerChunk; l++)
        {
            const auto& src = buckets[k * kBucketsPerChunk + l];
            c->entries.insert(c->entries.end(), src.begin(), src.end());
            c->start[l + 1] = static_cast<uint32_t>(c->entries.size());
        }
        g.chunks[k] = std::move(c);
    }
}

void SharedLandmarkMap::file(uint32_t index, const Landmark& lm)
{
    const int t = tierOf(lm.cov);
    if (t == kTiers - 1) m_topBound = std::max(m_topBound, eigenvalueBound(lm.cov));
    insert(m_grid, {cellCoordinate(lm.mean[0]), cellCoordinate(lm.mean[1]), index, t, lm.mean[0],
                    lm.mean[1]});
}

void SharedLandmarkMap::fileAll()
{
    m_grid = {};
    m_tierCount = {};
    m_topBound = -1;
    for (size_t i = 0; i < m_size; i++) file(static_cast<uint32_t>(i), (*this)[i]);
}

void SharedLandmarkMap::setCellSize(double cellSize)
{
    if (!(cellSize > 0)) throw std::invalid_argument("SharedLandmarkMap: cell size must be > 0");
    if (cellSize == m_cellSize) return;
    m_cellSize = cellSize;
    fileAll();
}

void SharedLandmarkMap::push_back(const Landmark& lm)
{
    if (m_size >= std::numeric_limits<uint32_t>::max())
        throw std::length_error("SharedLandmarkMap: too many landmarks");
    if (m_size % kChunkSize == 0) m_chunks.push_back(std::make_shared<Chunk>());
    const size_t i = m_size++;
    writable(i) = lm;
    if (m_cellSize > 0) file(static_cast<uint32_t>(i), lm);
}

void SharedLandmarkMap::eraseByMovingLast(size_t i)
{
    if (i >= m_size) throw std::out_of_range("SharedLandmarkMap: erase index out of range");
    const size_t last = m_size - 1;
    const auto unfile = [&](size_t k)
    {
        const Vector2& m = (*this)[k].mean;
        remove(m_grid, static_cast<uint32_t>(k), cellCoordinate(m[0]), cellCoordinate(m[1]));
    };
    if (m_cellSize > 0)
    {
        unfile(i);
        if (i != last) unfile(last);
    }
    if (i != last)
    {
        const Landmark moved = (*this)[last];
        writable(i) = moved;
        if (m_cellSize > 0) file(static_cast<uint32_t>(i), moved);
    }
    m_size--;
    if (m_size % kChunkSize == 0) m_chunks.pop_back();
}

Landmark& SharedLandmarkMap::writable(size_t i)
{
    return unshared(m_chunks[i / kChunkSize]).items[i % kChunkSize];
}

void SharedLandmarkMap::afterWrite(size_t i, const Vector2& mean, int tier, const Landmark& lm)
{
    if (m_cellSize <= 0) return;
    const int t = tierOf(lm.cov);
    if (t == kTiers - 1) m_topBound = std::max(m_topBound, eigenvalueBound(lm.cov));
    const int32_t ox = cellCoordinate(mean[0]), oy = cellCoordinate(mean[1]);
    const int32_t nx = cellCoordinate(lm.mean[0]), ny = cellCoordinate(lm.mean[1]);
    const auto index = static_cast<uint32_t>(i);
    if (t == tier && ox == nx && oy == ny)
    {  // same cell and tier: re-filed only once the mean has left its entry's slack
        const Entry& e = entryOf(m_grid, index, ox, oy);
        const double dx = lm.mean[0] - e.x, dy = lm.mean[1] - e.y;
        if (dx * dx + dy * dy <= slack() * slack()) return;
    }
    remove(m_grid, index, ox, oy);
    insert(m_grid, {nx, ny, index, t, lm.mean[0], lm.mean[1]});
}

void SharedLandmarkMap::candidatesNear(double cx, double cy,
                                       const std::array<double, kTiers>& radius,
                                       std::vector<uint32_t>& out) const
{
    out.clear();
    if (m_cellSize <= 0 || m_size == 0)
    {
        for (size_t i = 0; i < m_size; i++) out.push_back(static_cast<uint32_t>(i));
        return;
    }
    const double inf = std::numeric_limits<double>::infinity();
    // Per tier: an entry whose filed position lies within `in` of (cx, cy) is within the
    // radius (its mean is at most slack() from that position), one beyond `out` is not, and
    // only those in between are decided on the landmark's mean. The margin covers rounding.
    struct Ring
    {
        double in2 = -1, out2 = -1, r2 = -1;
    };
    std::array<Ring, kTiers> rings;
    const double s = slack() * (1 + 1e-9);
    double rMax = 0;
    bool unbounded = false;
    for (int t = 0; t < kTiers; t++)
    {
        if (m_tierCount[t] == 0) continue;
        const double r = radius[t];
        if (!(r < inf))
        {
            unbounded = true;
            rings[t] = {inf, inf, inf};
            continue;
        }
        rings[t] = {r > s ? (r - s) * (r - s) : -1, (r + s) * (r + s), r * r};
        rMax = std::max(rMax, r + s);
    }
    const auto consider = [&](const Entry& e)
    {
        const Ring& g = rings[e.tier];
        const double ex = e.x - cx, ey = e.y - cy, d2 = ex * ex + ey * ey;
        if (d2 > g.out2) return;
        if (d2 > g.in2)
        {  // near the edge: the landmark's own mean decides, exactly as without the slack
            const Vector2& m = (*this)[e.index].mean;
            const double dx = m[0] - cx, dy = m[1] - cy;
            if (!(dx * dx + dy * dy <= g.r2 || g.r2 == inf)) return;
        }
        out.push_back(e.index);
    };
    const int32_t x0 = cellCoordinate(cx - rMax), x1 = cellCoordinate(cx + rMax);
    const int32_t y0 = cellCoordinate(cy - rMax), y1 = cellCoordinate(cy + rMax);
    const double cells = (double(x1) - x0 + 1) * (double(y1) - y0 + 1);
    if (unbounded || !(cells <= m_grid.count))
    {  // scanning every entry is cheaper (or some radius is unbounded)
        for (const auto& c : m_grid.chunks)
            for (const Entry& e : c->entries) consider(e);
    }
    else
    {
        for (int32_t x = x0; x <= x1; x++)
            for (int32_t y = y0; y <= y1; y++)
            {
                const size_t b = bucketOf(m_grid, x, y);
                const BucketChunk& c = *m_grid.chunks[b / kBucketsPerChunk];
                const size_t local = b % kBucketsPerChunk;
                for (uint32_t k = c.start[local]; k < c.start[local + 1]; k++)
                    if (c.entries[k].cx == x && c.entries[k].cy == y) consider(c.entries[k]);
            }
    }
    std::sort(out.begin(), out.end());
}

std::vector<Landmark> SharedLandmarkMap::toVector() const
{
    std::vector<Landmark> v;
    v.reserve(m_size);
    for (size_t i = 0; i < m_size; i++) v.push_back((*this)[i]);
    return v;
}

}  // namespace acslam
