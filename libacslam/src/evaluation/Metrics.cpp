// SPDX-License-Identifier: BSD-3-Clause
/** @file Metrics.cpp
 * @brief Optimal gated landmark matching (Hungarian algorithm per component), NEES and peak
 * memory.
 */
#include <acslam/evaluation/Metrics.h>

#include <acslam/data/GroundTruth.h>
#include <sys/resource.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace acslam
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** Minimum-cost assignment of every row of the rows x cols matrix `cost` (row-major,
 * rows <= cols) to a distinct column: the shortest-augmenting-path Hungarian algorithm with
 * potentials (Kuhn-Munkres as refined by Jonker and Volgenant), O(rows^2 cols). Returns the
 * column of each row. */
std::vector<size_t> solveAssignment(const std::vector<double>& cost, size_t rows, size_t cols)
{
    const double inf = std::numeric_limits<double>::infinity();
    // 1-based rows and columns; column 0 is the virtual start of each augmenting path.
    std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0), minv(cols + 1);
    std::vector<size_t> rowOf(cols + 1, 0), way(cols + 1, 0);
    std::vector<char> used(cols + 1);
    for (size_t i = 1; i <= rows; i++)
    {
        rowOf[0] = i;
        size_t j0 = 0;
        std::fill(minv.begin(), minv.end(), inf);
        std::fill(used.begin(), used.end(), 0);
        do
        {
            used[j0] = 1;
            const size_t i0 = rowOf[j0];
            const double* c = &cost[(i0 - 1) * cols];
            double delta = inf;
            size_t j1 = 0;
            for (size_t j = 1; j <= cols; j++)
            {
                if (used[j]) continue;
                const double reduced = c[j - 1] - u[i0] - v[j];
                if (reduced < minv[j]) minv[j] = reduced, way[j] = j0;
                if (minv[j] < delta) delta = minv[j], j1 = j;
            }
            for (size_t j = 0; j <= cols; j++)
            {
                if (used[j])
                    u[rowOf[j]] += delta, v[j] -= delta;
                else
                    minv[j] -= delta;
            }
            j0 = j1;
        } while (rowOf[j0] != 0);
        do
        {
            const size_t j1 = way[j0];
            rowOf[j0] = rowOf[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<size_t> colOf(rows, 0);
    for (size_t j = 1; j <= cols; j++)
        if (rowOf[j] != 0) colOf[rowOf[j] - 1] = j - 1;
    return colOf;
}

/** Union-find with path halving. */
struct DisjointSets
{
    explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    size_t find(size_t a)
    {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
    void unite(size_t a, size_t b) { parent[find(a)] = find(b); }
    std::vector<size_t> parent;
};

/** A candidate pair inside the gate. */
struct Candidate
{
    size_t estimated, truth;
    double d2;  //!< squared distance [m^2]
};

bool finite(const Vector2& p)
{
    return std::isfinite(p.x()) && std::isfinite(p.y());
}

/** Grid cell of a coordinate for cells of size `cell`, clamped so that the cast is defined. */
int64_t cellOf(double x, double cell)
{
    return static_cast<int64_t>(std::clamp(std::floor(x / cell), -1e15, 1e15));
}
}  // namespace

LandmarkMatching matchLandmarks(const std::vector<Vector2>& estimated,
                                const std::vector<Vector2>& truth, double gate_m)
{
    if (!(gate_m > 0) || !std::isfinite(gate_m))
        throw std::invalid_argument("matchLandmarks: gate_m must be finite and > 0, got " +
                                    std::to_string(gate_m));
    const double gate2 = gate_m * gate_m;
    const size_t nE = estimated.size(), nT = truth.size();

    // Candidate pairs within the gate, from a hash grid of the truths with cells of gate_m.
    const auto key = [](int64_t cx, int64_t cy)
    { return static_cast<uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(cy); };
    std::unordered_map<uint64_t, std::vector<size_t>> cells;
    for (size_t t = 0; t < nT; t++)
        if (finite(truth[t]))
            cells[key(cellOf(truth[t].x(), gate_m), cellOf(truth[t].y(), gate_m))].push_back(t);
    std::vector<Candidate> candidates;
    DisjointSets sets(nE + nT);  // estimates 0..nE-1, then truths
    for (size_t e = 0; e < nE; e++)
    {
        if (!finite(estimated[e])) continue;
        const int64_t cx = cellOf(estimated[e].x(), gate_m);
        const int64_t cy = cellOf(estimated[e].y(), gate_m);
        for (int64_t dx = -1; dx <= 1; dx++)
            for (int64_t dy = -1; dy <= 1; dy++)
            {
                const auto it = cells.find(key(cx + dx, cy + dy));
                if (it == cells.end()) continue;
                for (size_t t : it->second)
                {
                    // Distinct cells may share a hash bucket: the distance test decides.
                    const double d2 = (estimated[e] - truth[t]).squaredNorm();
                    if (d2 > gate2) continue;
                    candidates.push_back({e, t, d2});
                    sets.unite(e, nE + t);
                }
            }
    }

    // Group the candidates by connected component and solve each one exactly.
    std::unordered_map<size_t, std::vector<size_t>> byComponent;  // root -> candidate indices
    for (size_t k = 0; k < candidates.size(); k++)
        byComponent[sets.find(candidates[k].estimated)].push_back(k);
    LandmarkMatching out;
    double sumD2 = 0;
    constexpr size_t kNone = std::numeric_limits<size_t>::max();
    std::vector<size_t> localE(nE, kNone), localT(nT, kNone);  // index within the component
    for (const auto& [root, members] : byComponent)
    {
        (void)root;
        std::vector<size_t> es, ts;
        for (size_t k : members)
        {
            const Candidate& c = candidates[k];
            if (localE[c.estimated] == kNone)
                localE[c.estimated] = es.size(), es.push_back(c.estimated);
            if (localT[c.truth] == kNone) localT[c.truth] = ts.size(), ts.push_back(c.truth);
        }
        // Rows: the smaller side; columns: the other side, then one dummy per row.
        const bool rowsAreTruths = ts.size() <= es.size();
        const size_t rows = rowsAreTruths ? ts.size() : es.size();
        const size_t others = rowsAreTruths ? es.size() : ts.size();
        const size_t cols = others + rows;
        // A pair outside the gate costs more than a dummy, and a dummy is always free for a
        // row that would take it, so the optimum never uses one.
        const double forbidden = 2 * gate2 + 1;
        std::vector<double> cost(rows * cols, forbidden);
        for (size_t r = 0; r < rows; r++)
            std::fill(cost.begin() + r * cols + others, cost.begin() + (r + 1) * cols, gate2);
        std::vector<double> d2Of(rows * others, 0.0);
        for (size_t k : members)
        {
            const Candidate& c = candidates[k];
            const size_t r = rowsAreTruths ? localT[c.truth] : localE[c.estimated];
            const size_t o = rowsAreTruths ? localE[c.estimated] : localT[c.truth];
            cost[r * cols + o] = c.d2;
            d2Of[r * others + o] = c.d2;
        }
        const std::vector<size_t> colOf = solveAssignment(cost, rows, cols);
        for (size_t r = 0; r < rows; r++)
        {
            const size_t o = colOf[r];
            if (o >= others || cost[r * cols + o] > gate2) continue;
            const size_t e = rowsAreTruths ? es[o] : es[r];
            const size_t t = rowsAreTruths ? ts[r] : ts[o];
            out.pairs.emplace_back(e, t);
            sumD2 += d2Of[r * others + o];
        }
    }
    std::sort(out.pairs.begin(), out.pairs.end());
    out.missed = nT - out.pairs.size();
    out.spurious = nE - out.pairs.size();
    if (!out.pairs.empty()) out.rmse_m = std::sqrt(sumD2 / out.pairs.size());
    return out;
}

namespace
{
/** e^T P^-1 e for a symmetric positive definite P (symmetrized first), else NaN. */
template <int N>
double mahalanobis2(const Eigen::Matrix<double, N, 1>& e, const Eigen::Matrix<double, N, N>& P)
{
    if (!e.allFinite() || !P.allFinite()) return kNaN;
    const Eigen::Matrix<double, N, N> S = 0.5 * (P + P.transpose());
    const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(S);
    if (llt.info() != Eigen::Success) return kNaN;
    return llt.matrixL().solve(e).squaredNorm();
}
}  // namespace

namespace
{
constexpr int kRotations = 360;         //!< rotations tried for the starts: every 1 deg
constexpr size_t kMaxCells = 1 << 20;   //!< translation vote cells at most
constexpr size_t kPairBudget = 400000;  //!< (estimate, truth) pairs voting per rotation
constexpr size_t kStarts = 8;           //!< starts besides the identity
constexpr int kApart = 3;               //!< rotation steps between two starts, at least

/** Starting transforms for the fit (a Hough transform over SE(2)): for each of kRotations
 * rotations, the translation most (estimate, truth) pairs agree on, voted in cells of the gate
 * (best 2 x 2 cells, then the mean of their votes); the kStarts rotations with most votes,
 * kApart rotation steps apart at least. Estimates are thinned (every k-th) to at most
 * kPairBudget pairs. Deterministic. */
std::vector<TPose2D> startingFits(const std::vector<Vector2>& estimated,
                                  const std::vector<Vector2>& truth, double gate_m)
{
    std::vector<Vector2> es, ts;
    for (const Vector2& t : truth)
        if (finite(t)) ts.push_back(t);
    size_t finiteEstimates = 0;
    for (const Vector2& e : estimated) finiteEstimates += finite(e);
    if (ts.size() < 2 || finiteEstimates < 2) return {};
    const size_t stride = (finiteEstimates * ts.size()) / kPairBudget + 1;
    for (size_t i = 0, k = 0; i < estimated.size(); i++)
        if (finite(estimated[i]) && k++ % stride == 0) es.push_back(estimated[i]);
    double tMinX = ts[0].x(), tMaxX = tMinX, tMinY = ts[0].y(), tMaxY = tMinY;
    for (const Vector2& t : ts)
    {
        tMinX = std::min(tMinX, t.x()), tMaxX = std::max(tMaxX, t.x());
        tMinY = std::min(tMinY, t.y()), tMaxY = std::max(tMaxY, t.y());
    }
    /** The votes of one rotation: the translation truth - R estimate of every pair, in cells
     * of `cell` from (minX, minY); cell (ix, iy) of a pair is (tx[j] + ex[i], ty[j] + ey[i]). */
    struct Votes
    {
        double phi = 0, cell = 0, minX = 0, minY = 0;
        size_t nx = 0, ny = 0;
        std::vector<double> ex, ey, tx, ty;  //!< in cells, each >= 0
    };
    const auto votesOf = [&](double phi, Votes& v)
    {
        const double c = std::cos(phi), s = std::sin(phi);
        double eMinX = 0, eMaxX = 0, eMinY = 0, eMaxY = 0;
        std::vector<Vector2> rotated(es.size());
        for (size_t i = 0; i < es.size(); i++)
        {
            rotated[i] = {c * es[i].x() - s * es[i].y(), s * es[i].x() + c * es[i].y()};
            eMinX = i ? std::min(eMinX, rotated[i].x()) : rotated[i].x();
            eMaxX = i ? std::max(eMaxX, rotated[i].x()) : rotated[i].x();
            eMinY = i ? std::min(eMinY, rotated[i].y()) : rotated[i].y();
            eMaxY = i ? std::max(eMaxY, rotated[i].y()) : rotated[i].y();
        }
        // The translations lie in [minX, minX + w] x [minY, minY + h].
        v.phi = phi;
        v.minX = tMinX - eMaxX, v.minY = tMinY - eMaxY;
        const double w = tMaxX - eMinX - v.minX, h = tMaxY - eMinY - v.minY;
        v.cell = std::max(gate_m, std::sqrt(w * h / kMaxCells));
        if (!std::isfinite(v.cell) || w / v.cell > 4.0 * kMaxCells || h / v.cell > 4.0 * kMaxCells)
            return false;  // degenerate extent
        v.nx = static_cast<size_t>(w / v.cell) + 2, v.ny = static_cast<size_t>(h / v.cell) + 2;
        if (v.nx * v.ny > 4 * kMaxCells) return false;
        v.ex.resize(es.size()), v.ey.resize(es.size()), v.tx.resize(ts.size()),
            v.ty.resize(ts.size());
        for (size_t i = 0; i < es.size(); i++)
            v.ex[i] = (eMaxX - rotated[i].x()) / v.cell,
            v.ey[i] = (eMaxY - rotated[i].y()) / v.cell;
        for (size_t j = 0; j < ts.size(); j++)
            v.tx[j] = (ts[j].x() - tMinX) / v.cell, v.ty[j] = (ts[j].y() - tMinY) / v.cell;
        return true;
    };
    struct Peak
    {
        size_t votes = 0, ix = 0, iy = 0;
    };
    std::vector<Peak> peaks(kRotations);
    std::vector<uint32_t> grid;
    Votes v;
    for (int r = 0; r < kRotations; r++)
    {
        if (!votesOf(2 * M_PI * r / kRotations, v)) continue;
        grid.assign(v.nx * v.ny, 0);
        for (size_t i = 0; i < v.ex.size(); i++)
        {
            const double ex = v.ex[i], ey = v.ey[i];
            for (size_t j = 0; j < v.tx.size(); j++)
                grid[static_cast<size_t>(v.ty[j] + ey) * v.nx +
                     static_cast<size_t>(v.tx[j] + ex)]++;
        }
        Peak& best = peaks[r];
        for (size_t iy = 0; iy + 1 < v.ny; iy++)
            for (size_t ix = 0; ix + 1 < v.nx; ix++)
            {
                const size_t k = iy * v.nx + ix;
                const size_t sum = grid[k] + grid[k + 1] + grid[k + v.nx] + grid[k + v.nx + 1];
                if (sum > best.votes) best = {sum, ix, iy};
            }
    }
    std::vector<int> order(kRotations);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return peaks[a].votes > peaks[b].votes; });
    std::vector<TPose2D> starts;
    std::vector<int> chosen;
    for (int r : order)
    {
        if (chosen.size() == kStarts || peaks[r].votes < 2) break;
        const bool near = std::any_of(chosen.begin(), chosen.end(),
                                      [&](int c)
                                      {
                                          const int d = std::abs(c - r);
                                          return std::min(d, kRotations - d) < kApart;
                                      });
        if (near || !votesOf(2 * M_PI * r / kRotations, v)) continue;
        chosen.push_back(r);
        // The mean translation of the votes in the peak's 2 x 2 cells.
        Vector2 sum = Vector2::Zero();
        size_t n = 0;
        for (size_t i = 0; i < v.ex.size(); i++)
            for (size_t j = 0; j < v.tx.size(); j++)
            {
                const double cx = v.tx[j] + v.ex[i], cy = v.ty[j] + v.ey[i];
                if (static_cast<size_t>(cx) - peaks[r].ix <= 1 &&
                    static_cast<size_t>(cy) - peaks[r].iy <= 1)
                    sum += Vector2(cx, cy), n++;
            }
        starts.push_back(TPose2D{v.minX + v.cell * sum.x() / n, v.minY + v.cell * sum.y() / n,
                                 wrapAngle(v.phi)});
    }
    return starts;
}

/** The fit from `start`: alternating matching (at gates of `scales` x gate_m, coarse to fine)
 * and a least-squares fit of the pairs until they stop changing (at most 50 rounds a scale). */
FittedLandmarkMatching refineFit(const std::vector<Vector2>& estimated,
                                 const std::vector<Vector2>& truth, double gate_m,
                                 const TPose2D& start, const std::vector<double>& scales)
{
    FittedLandmarkMatching out;
    out.fit = start;
    std::vector<Vector2> moved = estimated;
    const auto move = [&](const TPose2D& fit)
    {
        for (size_t i = 0; i < estimated.size(); i++)
        {
            const TPose2D p = compose(fit, TPose2D{estimated[i].x(), estimated[i].y(), 0});
            moved[i] = {p.x, p.y};
        }
    };
    if (start.x != 0 || start.y != 0 || start.phi != 0) move(start);
    for (const double scale : scales)
    {
        out.matching = matchLandmarks(moved, truth, scale * gate_m);
        for (int round = 0; round < 50 && out.matching.pairs.size() >= 2; round++)
        {
            std::vector<Vector2> a, b;
            for (const auto& [e, t] : out.matching.pairs)
                a.push_back(estimated[e]), b.push_back(truth[t]);
            out.fit = fitSE2(a, b);
            move(out.fit);
            LandmarkMatching next = matchLandmarks(moved, truth, scale * gate_m);
            const bool same = next.pairs == out.matching.pairs;
            out.matching = std::move(next);
            if (same) break;
        }
    }
    return out;
}
}  // namespace

FittedLandmarkMatching matchLandmarksFitted(const std::vector<Vector2>& estimated,
                                            const std::vector<Vector2>& truth, double gate_m)
{
    // Coarse to fine from the identity, so that a map displaced by more than the gate is still
    // found; from a voted start (already within about a gate), also at the gate alone.
    const std::vector<double> coarseToFine{4.0, 2.0, 1.0}, fine{1.0};
    FittedLandmarkMatching best =
        refineFit(estimated, truth, gate_m, TPose2D{0, 0, 0}, coarseToFine);
    for (const TPose2D& start : startingFits(estimated, truth, gate_m))
        for (const auto* scales : {&coarseToFine, &fine})
        {
            FittedLandmarkMatching f = refineFit(estimated, truth, gate_m, start, *scales);
            const size_t n = f.matching.pairs.size(), bestN = best.matching.pairs.size();
            if (n > bestN || (n == bestN && n > 0 && f.matching.rmse_m < best.matching.rmse_m))
                best = std::move(f);
        }
    return best;
}

double poseNees(const TPose2D& estimate, const TPose2D& truth, const Matrix3& P)
{
    const Vector3 e(estimate.x - truth.x, estimate.y - truth.y,
                    wrapAngle(estimate.phi - truth.phi));
    return mahalanobis2<3>(e, P);
}

double positionNees(const Vector2& estimate, const Vector2& truth, const Matrix2& P)
{
    return mahalanobis2<2>(Vector2(estimate - truth), P);
}

double peakMemoryMiB()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;  // Linux reports KiB
}

double residentMemoryMiB()
{
    std::ifstream statm("/proc/self/statm");
    size_t pages = 0, resident = 0;
    if (!(statm >> pages >> resident)) return std::numeric_limits<double>::quiet_NaN();
    return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace acslam
