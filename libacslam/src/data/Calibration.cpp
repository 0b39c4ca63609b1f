// SPDX-License-Identifier: BSD-3-Clause
/** @file Calibration.cpp
 * @brief What the fits of the import defaults share: robust statistics (describe()), option
 * checks and the tables' numbers. The fits: Calibration_victoria_park.cpp (Victoria Park) and
 * Calibration_mrclam.cpp (UTIAS MRCLAM).
 */
#include <acslam/data/Calibration.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/detail/calibration_internal.h"

namespace acslam
{
namespace detail::calibration
{
void requireOption(bool ok, const std::string& what)
{
    if (!ok) throw std::invalid_argument(what);
}

void requireFolder(const std::string& dir, const char* what)
{
    requireOption(!dir.empty(), std::string(what) + ": no folder given");
    if (!mrpt::system::directoryExists(dir)) throw std::runtime_error(dir + ": no such folder");
}

std::string fixed(double x, int decimals)
{
    if (std::isnan(x)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
    return buf;
}

std::string percent(double share, int decimals)
{
    return fixed(100 * share, decimals) + " %";
}
}  // namespace detail::calibration

namespace
{
constexpr double kMadToSigma = 1.4826;  //!< robust sigma = 1.4826 x MAD (Gaussian)
}  // namespace

using namespace detail::calibration;  // what the calibrations share: calibration_internal.h

SampleStats describe(std::vector<double> v, double trim)
{
    SampleStats s;
    s.count = v.size();
    if (v.empty()) return s;
    const auto n = static_cast<double>(v.size());
    double sum = 0;
    for (const double x : v) sum += x;
    s.mean = sum / n;
    double ss = 0;
    for (const double x : v) ss += squared(x - s.mean);
    s.stddev = std::sqrt(ss / n);
    std::vector<double> w = v;
    s.median = medianOf(w);
    for (double& x : w) x = std::abs(x - s.median);
    s.robust_sigma = kMadToSigma * medianOf(w);
    double tSum = 0, tSs = 0;
    size_t tN = 0;
    for (const double x : v)
        if (std::abs(x - s.median) <= trim * s.robust_sigma)
        {
            tSum += x;
            tN++;
        }
    const double tMean = tSum / static_cast<double>(tN);
    for (const double x : v)
        if (std::abs(x - s.median) <= trim * s.robust_sigma) tSs += squared(x - tMean);
    s.trimmed_std = std::sqrt(tSs / static_cast<double>(tN));
    return s;
}

}  // namespace acslam
