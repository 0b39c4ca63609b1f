// SPDX-License-Identifier: BSD-3-Clause
/** @file Resampling.cpp
 * @brief ESS, particle-count rule, tournament and proportional resampling.
 */
#include <acslam/filter/Resampling.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace acslam
{
std::vector<double> relativeWeights(const std::vector<double>& logW)
{
    double maxLogW = -std::numeric_limits<double>::infinity();
    for (const double lw : logW) maxLogW = std::max(maxLogW, lw);
    std::vector<double> w(logW.size());
    for (size_t i = 0; i < w.size(); i++) w[i] = std::exp(logW[i] - maxLogW);
    return w;
}

std::vector<double> normalizedWeights(const std::vector<double>& logW)
{
    std::vector<double> w = relativeWeights(logW);
    const double sum = std::accumulate(w.begin(), w.end(), 0.0);
    for (double& x : w) x /= sum;
    return w;
}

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
    auto w = normalizedWeights(logW);
    std::vector<size_t> out;
    out.reserve(count);
    if (method == CParticleFilter::prResidual)
    {  // floor(count w_i) copies of each, the rest multinomial on the remainders
        double rest = 0;
        for (size_t i = 0; i < w.size(); i++)
        {
            const auto copies = static_cast<size_t>(std::floor(count * w[i]));
            out.insert(out.end(), copies, i);
            w[i] = count * w[i] - static_cast<double>(copies);
            rest += w[i];
        }
        if (out.size() >= count || !(rest > 0))
        {
            out.resize(count, out.empty() ? 0 : out.back());
            std::sort(out.begin(), out.end());
            return out;
        }
        for (double& x : w) x /= rest;
        method = CParticleFilter::prMultinomial;
    }
    const size_t drawn = out.size();
    count -= drawn;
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
            throw std::invalid_argument("resamplingMethod: unknown method");
    }
    size_t j = 0;
    for (size_t i = 0; i < count; i++)
    {
        while (j + 1 < cdf.size() && cdf[j] < u[i]) j++;
        out.push_back(j);
    }
    if (drawn > 0) std::sort(out.begin(), out.end());
    return out;
}

size_t particleCountFromKld(size_t bins, double epsilon, double z, size_t minCount, size_t maxCount)
{
    if (bins <= 1) return minCount;
    const double k1 = static_cast<double>(bins - 1), a = 2.0 / (9.0 * k1);
    const double n = k1 / (2.0 * epsilon) * std::pow(1.0 - a + std::sqrt(a) * z, 3);
    if (!(n < static_cast<double>(maxCount))) return maxCount;
    return std::clamp<size_t>(static_cast<size_t>(std::ceil(n)), minCount, maxCount);
}

}  // namespace acslam
