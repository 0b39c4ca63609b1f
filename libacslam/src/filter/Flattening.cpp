// SPDX-License-Identifier: BSD-3-Clause
/** @file Flattening.cpp
 * @brief The conditional ESS of a flattened step and the exponent that keeps it above a floor.
 */
#include <acslam/filter/Flattening.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace acslam
{
double conditionalEssShare(const std::vector<double>& logWBefore,
                           const std::vector<double>& stepLogLik, double exponent)
{
    if (logWBefore.size() != stepLogLik.size())
        throw std::invalid_argument("conditionalEssShare: sizes differ");
    // log(W_i u_i) up to a constant; the share is invariant to offsets of either.
    const double ninf = -std::numeric_limits<double>::infinity();
    double maxW = ninf, maxA = ninf;
    for (size_t i = 0; i < stepLogLik.size(); i++)
    {
        const double a = logWBefore[i] + exponent * stepLogLik[i];
        if (std::isfinite(logWBefore[i])) maxW = std::max(maxW, logWBefore[i]);
        if (std::isfinite(a)) maxA = std::max(maxA, a);
    }
    if (!std::isfinite(maxW) || !std::isfinite(maxA)) return 0;
    double sumW = 0, s1 = 0, s2 = 0;  // sum W, sum W u, sum W u^2 (scaled)
    for (size_t i = 0; i < stepLogLik.size(); i++)
    {
        if (!std::isfinite(logWBefore[i])) continue;
        sumW += std::exp(logWBefore[i] - maxW);
        const double a = logWBefore[i] + exponent * stepLogLik[i];
        if (!std::isfinite(a)) continue;
        // W u = exp(a - maxA) and W u^2 = exp(2 a - logW - 2 maxA), up to common factors.
        s1 += std::exp(a - maxA);
        s2 += std::exp(2 * (a - maxA) - (logWBefore[i] - maxW));
    }
    if (!(s2 > 0)) return 0;
    return std::min(1.0, s1 * s1 / (s2 * sumW));
}

double flatteningExponent(const std::vector<double>& logWBefore,
                          const std::vector<double>& stepLogLik, double floor, double maxExponent)
{
    if (floor <= 0 || conditionalEssShare(logWBefore, stepLogLik, maxExponent) >= floor)
        return maxExponent;
    double lo = 0, hi = maxExponent;  // share(lo) >= floor > share(hi)
    while (hi - lo > 1e-3 * hi)
    {
        const double mid = 0.5 * (lo + hi);
        (conditionalEssShare(logWBefore, stepLogLik, mid) >= floor ? lo : hi) = mid;
    }
    // lo = 0 only when even a tiny exponent fails (a particle with likelihood 0): keep hi's.
    return lo > 0 ? lo : hi;
}

}  // namespace acslam
