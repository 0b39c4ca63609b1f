// SPDX-License-Identifier: BSD-3-Clause
/** @file GroundTruth.cpp
 * @brief Reader for ground-truth robot paths.
 */
#include <acslam/GroundTruth.h>

#include <cmath>
#include <stdexcept>

#include "detail/text_rows.h"

namespace acslam
{

std::vector<TPose2D> loadRobotPath(const std::string& path)
{
    std::vector<TPose2D> out;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t lineNo)
                       {
                           if (v.size() == 3)
                               out.push_back({v[0], v[1], v[2]});
                           else if (v.size() == 6)
                               out.push_back({v[0], v[1], v[3]});
                           else
                               throw std::runtime_error(
                                   path + ":" + std::to_string(lineNo) + ": expected 6 columns " +
                                   "(x y z yaw pitch roll) or 3 (x y yaw), found " +
                                   std::to_string(v.size()));
                       });
    if (out.empty()) throw std::runtime_error(path + ": no ground-truth rows");
    return out;
}

std::vector<TPose2D> relativeToFirst(const std::vector<TPose2D>& path)
{
    std::vector<TPose2D> out;
    for (const auto& p : path) out.push_back(between(path.front(), p));
    return out;
}

}  // namespace acslam
