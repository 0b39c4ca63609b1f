// SPDX-License-Identifier: BSD-3-Clause
/** @file mrclam_files.h
 * @brief Private helper: the UTIAS MRCLAM files that the importer and the calibration read
 * alike (Barcodes.dat, Landmark_Groundtruth.dat), with one-line errors naming file and line.
 */
#pragma once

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
}  // namespace acslam::detail
