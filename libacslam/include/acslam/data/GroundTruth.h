// SPDX-License-Identifier: BSD-3-Clause
/** @file GroundTruth.h
 * @brief Ground truth for evaluation: per-step robot paths (MRPT's simul-landmarks format),
 * timestamped references matched to step times, and rigid SE(2) alignment.
 */
#pragma once

#include <acslam/data/Dataset.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/typemeta/TEnumType.h>

#include <optional>
#include <string>
#include <vector>

namespace acslam
{
/** How a ground-truth file is read. */
enum class GroundTruthFormat
{
    Auto,       //!< TUM if the file name ends in .tum, RobotPath otherwise
    RobotPath,  //!< one row per step: `x y z yaw pitch roll` or `x y yaw`
    TUM         //!< `time x y z qx qy qz qw`, matched to the steps by time
};

/** How estimates and ground truth are brought into one frame. */
enum class GroundTruthAlignment
{
    None,  //!< ground truth re-expressed relative to its pose at the first step
    SE2    //!< least-squares rotation + translation of the estimated path onto the truth
};

/** Robot path, one row per step: `x y z yaw pitch roll` (as
 * kf-slam_demo_ground_truth_robot_path.txt) or `x y yaw`; lines starting with % or # are
 * comments. Throws std::runtime_error naming the file and line on a malformed row. */
std::vector<TPose2D> loadRobotPath(const std::string& path);

/** The path re-expressed relative to its first pose, so that it starts at (0, 0, 0) as the
 * filters do. */
std::vector<TPose2D> relativeToFirst(const std::vector<TPose2D>& path);

/** The reference interpolated at each of `times` (linear in x and y, shortest arc in yaw):
 * nothing where a time lies outside the reference or between two samples more than `maxGap`
 * seconds apart (GPS drop-outs). `ref` must be sorted by time. */
std::vector<std::optional<TPose2D>> interpolateAt(const std::vector<StampedPose>& ref,
                                                  const std::vector<double>& times, double maxGap);

/** The rigid transform T minimizing sum_i |T(a_i) - b_i|^2 (rotation and translation, no
 * scale; closed form). Throws std::invalid_argument with fewer than 2 pairs or sizes that
 * differ. */
TPose2D fitSE2(const std::vector<Vector2>& a, const std::vector<Vector2>& b);

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::GroundTruthFormat)
MRPT_FILL_ENUM_CUSTOM_NAME(GroundTruthFormat::Auto, "Auto");
MRPT_FILL_ENUM_CUSTOM_NAME(GroundTruthFormat::RobotPath, "RobotPath");
MRPT_FILL_ENUM_CUSTOM_NAME(GroundTruthFormat::TUM, "TUM");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::GroundTruthAlignment)
MRPT_FILL_ENUM_CUSTOM_NAME(GroundTruthAlignment::None, "None");
MRPT_FILL_ENUM_CUSTOM_NAME(GroundTruthAlignment::SE2, "SE2");
MRPT_ENUM_TYPE_END()
