// SPDX-License-Identifier: BSD-3-Clause
/** @file GroundTruth.h
 * @brief Ground-truth robot paths in the format MRPT's simul-landmarks writes.
 */
#pragma once

#include <acslam/range_bearing.h>

#include <string>
#include <vector>

namespace acslam
{
/** Robot path, one row per step: `x y z yaw pitch roll` (as
 * kf-slam_demo_ground_truth_robot_path.txt) or `x y yaw`; lines starting with % or # are
 * comments. Throws std::runtime_error naming the file and line on a malformed row. */
std::vector<TPose2D> loadRobotPath(const std::string& path);

/** The path re-expressed relative to its first pose, so that it starts at (0, 0, 0) as the
 * filters do. */
std::vector<TPose2D> relativeToFirst(const std::vector<TPose2D>& path);

}  // namespace acslam
