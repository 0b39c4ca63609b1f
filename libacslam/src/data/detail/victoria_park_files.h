// SPDX-License-Identifier: BSD-3-Clause
/** @file victoria_park_files.h
 * @brief Private helper: the Victoria Park files (odometry.csv, tree_detections.csv, gps.csv)
 * read and checked, with one-line errors naming file and line; shared by the importer and the
 * calibration.
 */
#pragma once

#include <acslam/data/Dataset.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "data/detail/raw_files.h"
#include "data/detail/text_rows.h"

namespace acslam::detail
{
/** One odometry sample: time [s], speed of the rear left wheel [m/s], steering [rad]. */
struct CarSample
{
    double time, speed, steering;
};

/** The rows of one scan in tree_detections.csv. */
struct ScanRows
{
    long long index = -1;
    double time = 0;
    /** (trunk-centre range = range + diameter / 2 [m], bearing - pi/2 [rad]: laser frame, 0
     * ahead, positive to the left). */
    std::vector<std::pair<double, double>> rangeBearing;
};

/** odometry.csv; steering must keep the car model (H, L [m]) finite. */
inline std::vector<CarSample> readCarOdometry(const std::string& path, double H, double L)
{
    const char* names = "time_s, speed_mps, steering_rad";
    requireCsvHeader(path, 3, names);
    std::vector<CarSample> odo;
    forEachRow(
        path,
        [&](const std::vector<double>& v, size_t line)
        {
            requireColumns(v, 3, names, path, line);
            if (!odo.empty()) requireIncreasing(odo.back().time, v[0], false, path, line);
            const double t = std::tan(v[2]);
            if (!(std::abs(v[2]) < M_PI / 2) || !(1 - t * H / L > 1e-3))
                throw std::runtime_error(at(path, line) + "steering " + number(v[2]) +
                                         " rad is out of range for the car model");
            odo.push_back({v[0], v[1], v[2]});
        },
        /*csv=*/true);
    if (odo.empty()) throw std::runtime_error(path + ": no rows");
    return odo;
}

/** tree_detections.csv, grouped by scan (indices and times increasing). */
inline std::vector<ScanRows> readTreeScans(const std::string& path)
{
    const char* names = "scan_index, time_s, range_m, bearing_laser_rad_0_to_pi, diameter_m";
    requireCsvHeader(path, 5, names);
    std::vector<ScanRows> scans;
    forEachRow(
        path,
        [&](const std::vector<double>& v, size_t line)
        {
            requireColumns(v, 5, names, path, line);
            const long long index = integerIn(v[0], 0, 100000000, "scan index", path, line);
            if (scans.empty() || index != scans.back().index)
            {
                if (!scans.empty())
                {
                    if (index < scans.back().index)
                        throw std::runtime_error(at(path, line) + "scan index " +
                                                 std::to_string(index) + " after " +
                                                 std::to_string(scans.back().index));
                    requireIncreasing(scans.back().time, v[1], true, path, line);
                }
                scans.push_back({index, v[1], {}});
            }
            else if (v[1] != scans.back().time)
                throw std::runtime_error(at(path, line) + "scan " + std::to_string(index) +
                                         " at time " + number(v[1]) + ", earlier rows say " +
                                         number(scans.back().time));
            if (!(v[2] > 0) || !(v[4] >= 0))
                throw std::runtime_error(at(path, line) + "range " + number(v[2]) +
                                         " m or diameter " + number(v[4]) + " m is not positive");
            if (!(v[3] >= -1e-9 && v[3] <= M_PI + 1e-9))
                throw std::runtime_error(at(path, line) + "bearing " + number(v[3]) +
                                         " rad is outside 0..pi");
            scans.back().rangeBearing.emplace_back(v[2] + v[4] / 2, v[3] - M_PI / 2);
        },
        /*csv=*/true);
    if (scans.empty()) throw std::runtime_error(path + ": no rows");
    return scans;
}

/** gps.csv: fixes with yaw 0 (GPS has no heading), times strictly increasing. */
inline std::vector<StampedPose> readGps(const std::string& path)
{
    const char* names = "time_s, x_Lo_m, y_La_m";
    requireCsvHeader(path, 3, names);
    std::vector<StampedPose> gps;
    forEachRow(
        path,
        [&](const std::vector<double>& v, size_t line)
        {
            requireColumns(v, 3, names, path, line);
            if (!gps.empty()) requireIncreasing(gps.back().time, v[0], true, path, line);
            gps.push_back({v[0], {v[1], v[2], 0}});
        },
        /*csv=*/true);
    if (gps.empty()) throw std::runtime_error(path + ": no rows");
    return gps;
}

}  // namespace acslam::detail
