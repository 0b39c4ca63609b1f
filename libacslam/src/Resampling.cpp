// SPDX-License-Identifier: BSD-3-Clause
/** @file Resampling.cpp
 * @brief ESS, particle-count rule, tournament and proportional resampling.
 */
#include <acslam/Resampling.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace acslam
{
namespace
{
/** Linear weights normalized to sum 1. */
std::vector<double> normalizedWeights(const std::vector<double>& logW)
{
    const double maxLogW = *std::max_element(logW.begin(), logW.end());
    std::vector<double> w(logW.size());
    for (size_t i = 0; i < w.size(); i++) w[i] = std::exp(logW[i] - maxLogW);
    const double sum = std::accumulate(w.begin(), w.end(), 0.0);
    for (double& x : w) x /= sum;
    return w;
}
}  // namespace

double effectiveSampleSize(const std::vector<double>& logW)
{
    if (logW.empty()) return 0;
    const auto w = normalizedWeights(logW);
    const double M = static_cast<double>(w.size());
    double cv2 = 0;
    for (double wi : w) cv2 += (M * wi - 1) * (M * wi - 1);
    cv2 /= M;
    return M / (1 + cv2);
}

size_t particleCountFromEss(double ess, size_t M, size_t minCount, size_t maxCount)
{
    if (M <= 1) return maxCount;
    const double fullness = std::clamp((ess - 1.0) / (M - 1.0), 0.0, 1.0);  // 0: degenerate
    const double n = maxCount - (double(maxCount) - double(minCount)) * fullness;
    return std::clamp<size_t>(static_cast<size_t>(std::lround(n)), minCount, maxCount);
}

std::vector<size_t> tournamentSelection(const std::vector<double>& logW, size_t count, size_t k,
                                        mrpt::random::CRandomGenerator& rng)
{
    const size_t M = logW.size();
    if (M == 0) throw std::invalid_argument("tournamentSelection: no particles");
    k = std::clamp<size_t>(k, 1, M);
    std::vector<size_t> pool(M), out(count);
    std::iota(pool.begin(), pool.end(), 0);
    for (size_t n = 0; n < count; n++)
    {
        // Partial Fisher-Yates: pool[0..k) becomes a uniform random k-subset.
        size_t best = M;
        for (size_t j = 0; j < k; j++)
        {
            const size_t r = j + rng.drawUniform32bit() % (M - j);
            std::swap(pool[j], pool[r]);
            if (best == M || logW[pool[j]] > logW[best]) best = pool[j];
        }
        out[n] = best;
    }
    return out;
}

std::vector<size_t> proportionalResampling(
    mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm method,
    const std::vector<double>& logW, size_t count, mrpt::random::CRandomGenerator& rng)
{
    using mrpt::bayes::CParticleFilter;
    if (logW.empty()) throw std::invalid_argument("proportionalResampling: no particles");
    const auto w = normalizedWeights(logW);
    std::vector<double> cdf(w.size());
    std::partial_sum(w.begin(), w.end(), cdf.begin());
    cdf.back() = 1.0;
    std::vector<double> u(count);
    switch (method)
    {
        case CParticleFilter::prMultinomial:
            for (double& x : u) x = rng.drawUniform(0.0, 1.0);
            std::sort(u.begin(), u.end());
            break;
        case CParticleFilter::prStratified:
            for (size_t i = 0; i < count; i++) u[i] = (i + rng.drawUniform(0.0, 1.0)) / count;
            break;
        case CParticleFilter::prSystematic:
        {
            const double u0 = rng.drawUniform(0.0, 1.0);
            for (size_t i = 0; i < count; i++) u[i] = (i + u0) / count;
            break;
        }
        default:
            throw std::invalid_argument(
                "resamplingMethod: only prMultinomial, prStratified and prSystematic are "
                "supported");
    }
    std::vector<size_t> out(count);
    size_t j = 0;
    for (size_t i = 0; i < count; i++)
    {
        while (j + 1 < cdf.size() && cdf[j] < u[i]) j++;
        out[i] = j;
    }
    return out;
}

}  // namespace acslam
