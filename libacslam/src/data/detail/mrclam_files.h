// SPDX-License-Identifier: BSD-3-Clause
/** @file mrclam_files.h
 * @brief Private helper: the UTIAS MRCLAM files that the importer and the calibration read
 * alike (Barcodes.dat, Landmark_Groundtruth.dat and each robot's Odometry, Groundtruth and
 * Measurement files), with one-line errors naming file and line.
 */
#pragma once

#include <acslam/data/Dataset.h>
#include <acslam/filter/range_bearing.h>

#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/detail/raw_files.h"
#include "data/detail/text_rows.h"

namespace acslam::detail
{
constexpr int kMrclamRobots = 5;  //!< subjects 1..5 are robots, the rest landmarks

/** Barcodes.dat of `dir`: barcode -> subject, each subject and each barcode listed once. */
inline std::map<long long, int> readMrclamBarcodes(const std::string& dir)
{
    const std::string path = inDir(dir, "Barcodes.dat");
    std::map<long long, int> subjectOf;
    std::set<long long> subjects;
    forEachRow(path,
               [&](const std::vector<double>& v, size_t line)
               {
                   requireColumns(v, 2, "subject barcode", path, line);
                   const long long subject = integerIn(v[0], 1, 1000000, "subject", path, line);
                   const long long barcode = integerIn(v[1], 0, 1000000, "barcode", path, line);
                   if (!subjectOf.emplace(barcode, static_cast<int>(subject)).second ||
                       !subjects.insert(subject).second)
                       throw std::runtime_error(at(path, line) + "subject " +
                                                std::to_string(subject) + " or barcode " +
                                                std::to_string(barcode) + " listed twice");
               });
    if (subjectOf.empty()) throw std::runtime_error(path + ": no rows");
    return subjectOf;
}

/** One surveyed landmark of Landmark_Groundtruth.dat. */
struct MrclamLandmark
{
    int subject;
    double x, y;  //!< [m], Vicon frame
};

/** Landmark_Groundtruth.dat of `dir` in file order, each landmark subject listed once. */
inline std::vector<MrclamLandmark> readMrclamLandmarks(const std::string& dir)
{
    const std::string path = inDir(dir, "Landmark_Groundtruth.dat");
    std::vector<MrclamLandmark> out;
    std::set<int> seen;
    forEachRow(path,
               [&](const std::vector<double>& v, size_t line)
               {
                   requireColumns(v, 5, "subject x y x_std y_std", path, line);
                   const auto subject = static_cast<int>(
                       integerIn(v[0], kMrclamRobots + 1, 1000000, "landmark subject", path, line));
                   if (!seen.insert(subject).second)
                       throw std::runtime_error(at(path, line) + "subject " +
                                                std::to_string(subject) + " listed twice");
                   out.push_back({subject, v[1], v[2]});
               });
    if (out.empty()) throw std::runtime_error(path + ": no rows");
    return out;
}

/** One row of RobotN_Odometry.dat. */
struct MrclamVelocity
{
    double time;  //!< [s], as published (no odometry delay added)
    double v, w;  //!< forward [m/s] and angular [rad/s] velocity
};

/** RobotN_Odometry.dat at `path` in file order, times not going backwards. */
inline std::vector<MrclamVelocity> readMrclamOdometry(const std::string& path)
{
    std::vector<MrclamVelocity> odo;
    forEachRow(path,
               [&](const std::vector<double>& v, size_t line)
               {
                   requireColumns(v, 3, "time v w", path, line);
                   if (!odo.empty()) requireIncreasing(odo.back().time, v[0], false, path, line);
                   odo.push_back({v[0], v[1], v[2]});
               });
    if (odo.empty()) throw std::runtime_error(path + ": no rows");
    return odo;
}

/** How readMrclamGroundtruth() gives the Vicon yaw. */
enum class MrclamYaw
{
    Wrapped,   //!< each yaw wrapped into (-pi, pi] (wrapAngle), as the importer's references
    Unwrapped  //!< continuous: the first as in the file, each next the previous one plus the
               //!< wrapped difference, so that linear interpolation turns the short way
};

/** RobotN_Groundtruth.dat (Vicon) at `path` in file order, times increasing, yaw as `yaw` says. */
inline std::vector<StampedPose> readMrclamGroundtruth(const std::string& path, MrclamYaw yaw)
{
    std::vector<StampedPose> gt;
    forEachRow(path,
               [&](const std::vector<double>& v, size_t line)
               {
                   requireColumns(v, 4, "time x y theta", path, line);
                   if (!gt.empty()) requireIncreasing(gt.back().time, v[0], true, path, line);
                   double phi = v[3];
                   if (yaw == MrclamYaw::Wrapped)
                       phi = wrapAngle(v[3]);
                   else if (!gt.empty())
                       phi = gt.back().pose.phi + wrapAngle(v[3] - gt.back().pose.phi);
                   gt.push_back({v[0], {v[1], v[2], phi}});
               });
    if (gt.empty()) throw std::runtime_error(path + ": no rows");
    return gt;
}

/** One row of RobotN_Measurement.dat. */
struct MrclamMeasurement
{
    double time;            //!< [s]
    long long barcode;      //!< of the subject seen (Barcodes.dat)
    double range, bearing;  //!< [m] (> 0), [rad] as in the file
    size_t line;            //!< in the file, for errors
};

/** RobotN_Measurement.dat at `path` in file order (possibly none), times not going backwards,
 * barcodes whole numbers, ranges positive. */
inline std::vector<MrclamMeasurement> readMrclamMeasurements(const std::string& path)
{
    std::vector<MrclamMeasurement> rows;
    double lastTime = -std::numeric_limits<double>::infinity();
    forEachRow(path,
               [&](const std::vector<double>& v, size_t line)
               {
                   requireColumns(v, 4, "time barcode range bearing", path, line);
                   requireIncreasing(lastTime, v[0], false, path, line);
                   lastTime = v[0];
                   const long long barcode = integerIn(v[1], 0, 1000000, "barcode", path, line);
                   if (!(v[2] > 0))
                       throw std::runtime_error(at(path, line) + "range " + number(v[2]) +
                                                " m is not positive");
                   rows.push_back({v[0], barcode, v[2], v[3], line});
               });
    return rows;
}
}  // namespace acslam::detail
