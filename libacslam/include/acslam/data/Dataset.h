// SPDX-License-Identifier: BSD-3-Clause
/** @file Dataset.h
 * @brief A landmark-SLAM dataset in memory (odometry + bearing-range steps, ground truth) and
 * its files: an action-first MRPT rawlog plus ground truth in the formats MRPT's
 * simul-landmarks writes. The simulator and the importers produce it; `run` reads its files.
 */
#pragma once

#include <acslam/filter/range_bearing.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>

#include <cstdint>
#include <string>
#include <vector>

namespace acslam
{
/** A true landmark position. */
struct TrueLandmark
{
    double x = 0, y = 0;
    int64_t id = -1;
};

/** A timestamped pose (ground truth or a reference solution). */
struct StampedPose
{
    double time = 0;  //!< [s]
    TPose2D pose;
};

/** One step: the odometry since the previous step, then what was observed. */
struct DatasetStep
{
    double time = 0;                           //!< [s]
    mrpt::obs::CActionCollection::Ptr action;  //!< never null (zero motion at step 0)
    mrpt::obs::CSensoryFrame::Ptr frame;       //!< never null
};

/** Everything one dataset holds. */
struct Dataset
{
    std::vector<DatasetStep> steps;
    /** True robot pose at each step (one per step), or empty. */
    std::vector<TPose2D> truePath;
    /** True landmarks (may be empty). */
    std::vector<TrueLandmark> landmarks;
    /** Timestamped reference poses not aligned to steps (GPS, a smoother's solution), each
     * written as a TUM file PREFIX_<name>.tum; may be empty. */
    std::vector<std::pair<std::string, std::vector<StampedPose>>> references;
};

/** Files written by writeDataset for a prefix. */
struct DatasetFiles
{
    explicit DatasetFiles(const std::string& prefix);
    std::string rawlog;       //!< PREFIX.rawlog (gzip)
    std::string robotPath;    //!< PREFIX_ground_truth_robot_path.txt (x y z yaw pitch roll)
    std::string landmarks;    //!< PREFIX_ground_truth.txt (x y z type 0 0 ID)
    std::string stampedPath;  //!< PREFIX_ground_truth.tum (time x y z qx qy qz qw)
};

/** Writes PREFIX.rawlog action-first (ACT0, SF0, ACT1, SF1, ...: MRPT's readers see every
 * frame), and, when the dataset has them, PREFIX_ground_truth_robot_path.txt,
 * PREFIX_ground_truth.tum (the true path with step times), PREFIX_ground_truth.txt and one
 * PREFIX_<name>.tum per reference. Creates missing folders; throws std::runtime_error naming
 * the file on failure. */
void writeDataset(const Dataset& dataset, const std::string& prefix);

/** An action collection holding one CActionRobotMovement2D: the odometry `increment` (robot
 * frame) with MRPT's motion model `model` (Gaussian or Thrun), stamped `time` [s]. */
mrpt::obs::CActionCollection::Ptr odometryAction(
    const TPose2D& increment, const mrpt::obs::CActionRobotMovement2D::TMotionModelOptions& model,
    double time);

/** Writes poses as TUM rows `time x y 0 qx qy qz qw` (yaw as a quaternion about z). */
void writeTum(const std::string& path, const std::vector<StampedPose>& poses);

/** Reads a TUM trajectory (`time x y z qx qy qz qw`, # comments); yaw from the quaternion.
 * Throws std::runtime_error naming the file and line on a malformed row, or when times do not
 * increase. */
std::vector<StampedPose> loadTum(const std::string& path);

/** Reads true landmarks: rows `x y z type 0 0 ID` (MRPT's simul-landmarks), `x y ID` or `x y`
 * (IDs then count from 0); % and # start comments. Throws naming the file and line. */
std::vector<TrueLandmark> loadLandmarks(const std::string& path);

/** A CSV of numbers with one header line (e.g. Bailey's `x_m,y_m` maps): the rows, each with
 * exactly `columns` values. Throws naming the file and line. */
std::vector<std::vector<double>> loadCsv(const std::string& path, size_t columns);

}  // namespace acslam
