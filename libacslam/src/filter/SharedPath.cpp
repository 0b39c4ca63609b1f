// SPDX-License-Identifier: BSD-3-Clause
/** @file SharedPath.cpp
 * @brief Copy-on-write chunks and the drift sums of SharedPath.
 */
#include <acslam/filter/SharedPath.h>

#include <cmath>
#include <stdexcept>

namespace acslam
{
namespace
{
/** The lever sums of one step: L(p) N and L(p) N L(p)^T from N's heading row. */
void leverTerms(const TPose2D& p, const std::array<double, 6>& N, std::array<double, 6>& ln,
                std::array<double, 3>& lnl)
{
    const double n20 = N[2], n21 = N[4], n22 = N[5];  // row 2 of N: (xphi, yphi, phiphi)
    ln = {-p.y * n20, -p.y * n21, -p.y * n22, p.x * n20, p.x * n21, p.x * n22};
    lnl = {p.y * p.y * n22, -p.x * p.y * n22, p.x * p.x * n22};
}

/** `sum` = `prev` (or nothing) plus one step of noise N at pose p. */
void accumulate(NoiseSums& sum, const NoiseSums* prev, const TPose2D& p,
                const std::array<double, 6>& N)
{
    std::array<double, 6> ln;
    std::array<double, 3> lnl;
    leverTerms(p, N, ln, lnl);
    for (size_t i = 0; i < 6; i++)
    {
        sum.n[i] = N[i] + (prev ? prev->n[i] : 0);
        sum.ln[i] = ln[i] + (prev ? prev->ln[i] : 0);
    }
    for (size_t i = 0; i < 3; i++) sum.lnl[i] = lnl[i] + (prev ? prev->lnl[i] : 0);
}

std::array<double, 6> upper(const Matrix3& m)
{
    return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)};
}

Matrix3 lever(const Vector2& p)
{
    Matrix3 B = Matrix3::Identity();
    B(0, 2) = -p.y();
    B(1, 2) = p.x();
    return B;
}
}  // namespace

PathEntry& SharedPath::writable(size_t k)
{
    auto& ptr = m_chunks[k / kChunkSize - m_firstChunk];
    if (ptr.use_count() > 1) ptr = std::make_shared<Chunk>(*ptr);
    return ptr->items[k % kChunkSize];
}

void SharedPath::push_back(const TPose2D& pose, const Matrix3& motion, const Matrix3& posterior,
                           size_t window)
{
    const size_t k = m_end;
    if (k % kChunkSize == 0) m_chunks.push_back(std::make_shared<Chunk>());
    m_end++;
    PathEntry& e = writable(k);
    e.pose = pose;
    const PathEntry* prev = k > m_begin ? &(*this)[k - 1] : nullptr;
    e.travelled =
        prev ? prev->travelled + std::hypot(pose.x - prev->pose.x, pose.y - prev->pose.y) : 0.0;
    const Matrix3* noise[2] = {&motion, &posterior};
    for (size_t w = 0; w < 2; w++)
        accumulate(e.sums[w], prev ? &prev->sums[w] : nullptr, pose, upper(*noise[w]));
    // Whole chunks older than the window go (their sums live on in the newer entries).
    while (window > 0 && m_end - m_begin > window + kChunkSize)
    {
        m_chunks.erase(m_chunks.begin());
        m_firstChunk++;
        m_begin = m_firstChunk * kChunkSize;
    }
}

Matrix3 SharedPath::cross(size_t a, size_t b, const Vector2& atB, const Vector2& atLater,
                          PathNoise which) const
{
    if (!has(a) || !has(b) || a > b) throw std::out_of_range("SharedPath: step not kept");
    const NoiseSums &A = (*this)[a].sums[size_t(which)], &E = (*this)[b].sums[size_t(which)];
    Matrix3 S0, S1 = Matrix3::Zero(), S2 = Matrix3::Zero();
    const auto d = [&](size_t i) { return E.n[i] - A.n[i]; };
    S0 << d(0), d(1), d(2), d(1), d(3), d(4), d(2), d(4), d(5);
    for (int c = 0; c < 3; c++)
    {
        S1(0, c) = E.ln[c] - A.ln[c];
        S1(1, c) = E.ln[3 + c] - A.ln[3 + c];
    }
    S2(0, 0) = E.lnl[0] - A.lnl[0];
    S2(0, 1) = S2(1, 0) = E.lnl[1] - A.lnl[1];
    S2(1, 1) = E.lnl[2] - A.lnl[2];
    // sum (Bb - L_j) N_j (Bl - L_j)^T = Bb S0 Bl^T - Bb S1^T - S1 Bl^T + S2 (S1 = sum L_j N_j)
    const Matrix3 Bb = lever(atB), Bl = lever(atLater);
    Matrix3 C = Bb * S0 * Bl.transpose() - Bb * S1.transpose() - S1 * Bl.transpose() + S2;
    if (atB == atLater) C = 0.5 * (C + C.transpose());
    return C;
}

void SharedPath::resum(size_t a)
{
    if (a < m_begin) throw std::out_of_range("SharedPath::rewrite: step not kept");
    std::array<std::array<double, 6>, 2> prevN = {(*this)[a].sums[0].n, (*this)[a].sums[1].n};
    for (size_t k = a + 1; k < m_end; k++)
    {
        PathEntry& e = writable(k);
        const PathEntry& p = (*this)[k - 1];
        for (size_t w = 0; w < 2; w++)
        {
            std::array<double, 6> N;
            for (size_t i = 0; i < 6; i++) N[i] = e.sums[w].n[i] - prevN[w][i];
            prevN[w] = e.sums[w].n;
            accumulate(e.sums[w], &p.sums[w], e.pose, N);
        }
    }
}

}  // namespace acslam
