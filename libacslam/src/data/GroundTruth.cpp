// SPDX-License-Identifier: BSD-3-Clause
/** @file GroundTruth.cpp
 * @brief Reader for ground-truth robot paths.
 */
#include <acslam/data/GroundTruth.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "data/detail/text_rows.h"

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

std::vector<std::optional<TPose2D>> interpolateAt(const std::vector<StampedPose>& ref,
                                                  const std::vector<double>& times, double maxGap)
{
    std::vector<std::optional<TPose2D>> out;
    out.reserve(times.size());
    const auto before = [](const StampedPose& p, double t) { return p.time < t; };
    for (const double t : times)
    {
        // First sample at or after t.
        const auto it = std::lower_bound(ref.begin(), ref.end(), t, before);
        if (it == ref.end())
            out.emplace_back();
        else if (it->time == t)
            out.emplace_back(it->pose);
        else if (it == ref.begin() || it->time - std::prev(it)->time > maxGap)
            out.emplace_back();
        else
        {
            const StampedPose& a = *std::prev(it);
            const StampedPose& b = *it;
            const double f = (t - a.time) / (b.time - a.time);
            out.emplace_back(
                TPose2D{a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
                        wrapAngle(a.pose.phi + f * wrapAngle(b.pose.phi - a.pose.phi))});
        }
    }
    return out;
}

TPose2D fitSE2(const std::vector<Vector2>& a, const std::vector<Vector2>& b)
{
    if (a.size() != b.size() || a.size() < 2)
        throw std::invalid_argument("SE(2) alignment needs at least 2 matched positions (got " +
                                    std::to_string(std::min(a.size(), b.size())) + ")");
    Vector2 ca = Vector2::Zero(), cb = Vector2::Zero();
    for (size_t i = 0; i < a.size(); i++) ca += a[i], cb += b[i];
    ca /= static_cast<double>(a.size());
    cb /= static_cast<double>(b.size());
    double dot = 0, cross = 0;
    for (size_t i = 0; i < a.size(); i++)
    {
        const Vector2 p = a[i] - ca, q = b[i] - cb;
        dot += p.dot(q);
        cross += p.x() * q.y() - p.y() * q.x();
    }
    const double th = std::atan2(cross, dot);
    const double c = std::cos(th), s = std::sin(th);
    return {cb.x() - (c * ca.x() - s * ca.y()), cb.y() - (s * ca.x() + c * ca.y()), th};
}

}  // namespace acslam
