// SPDX-License-Identifier: BSD-3-Clause
/** @file median.h
 * @brief Private: the median of a sample (the calibrations' robust statistics, the metrics'
 * median error over std).
 */
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace acslam::detail
{
/** Median of `v` (mean of the middle two for an even count; NaN for none); reorders v. */
inline double medianOf(std::vector<double>& v)
{
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    double m = *mid;
    if (v.size() % 2 == 0) m = (m + *std::max_element(v.begin(), mid)) / 2;
    return m;
}

}  // namespace acslam::detail
