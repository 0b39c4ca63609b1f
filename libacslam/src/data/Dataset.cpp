// SPDX-License-Identifier: BSD-3-Clause
/** @file Dataset.cpp
 * @brief Writing datasets as rawlog + ground-truth files, and reading the text formats.
 */
#include <acslam/data/Dataset.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "data/detail/text_rows.h"

namespace acslam
{
namespace
{
/** A text file opened for writing, closed on scope exit; throws naming the file. */
std::unique_ptr<FILE, int (*)(FILE*)> openText(const std::string& path)
{
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error(path + ": cannot write");
    return f;
}

void createParent(const std::string& path)
{
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
}
}  // namespace

DatasetFiles::DatasetFiles(const std::string& prefix)
    : rawlog(prefix + ".rawlog"),
      robotPath(prefix + "_ground_truth_robot_path.txt"),
      landmarks(prefix + "_ground_truth.txt"),
      stampedPath(prefix + "_ground_truth.tum")
{
}

mrpt::obs::CActionCollection::Ptr odometryAction(
    const TPose2D& increment, const mrpt::obs::CActionRobotMovement2D::TMotionModelOptions& model,
    double time)
{
    mrpt::obs::CActionRobotMovement2D move;
    move.timestamp = mrpt::Clock::fromDouble(time);
    move.computeFromOdometry(mrpt::poses::CPose2D(increment.x, increment.y, increment.phi), model);
    auto acts = mrpt::obs::CActionCollection::Create();
    acts->insert(move);
    return acts;
}

void writeTum(const std::string& path, const std::vector<StampedPose>& poses)
{
    createParent(path);
    auto f = openText(path);
    std::fprintf(f.get(), "# timestamp x y z qx qy qz qw\n");
    for (const auto& p : poses)
        std::fprintf(f.get(), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", p.time, p.pose.x, p.pose.y,
                     std::sin(p.pose.phi / 2), std::cos(p.pose.phi / 2));
}

void writeDataset(const Dataset& d, const std::string& prefix)
{
    if (d.steps.empty()) throw std::invalid_argument(prefix + ": dataset without steps");
    if (!d.truePath.empty() && d.truePath.size() != d.steps.size())
        throw std::invalid_argument(prefix + ": true path and steps differ in length");
    const DatasetFiles files(prefix);
    createParent(files.rawlog);
    {
        mrpt::io::CFileGZOutputStream f;
        if (!f.open(files.rawlog)) throw std::runtime_error(files.rawlog + ": cannot write");
        auto out = mrpt::serialization::archiveFrom(f);
        for (const auto& s : d.steps)
        {
            if (!s.action || !s.frame)
                throw std::invalid_argument(prefix + ": step without action or frame");
            out << *s.action << *s.frame;
        }
    }
    if (!d.truePath.empty())
    {
        auto f = openText(files.robotPath);
        std::fprintf(f.get(), "%% Columns are: x(m) y(m) z(m) yaw(rad) pitch(rad) roll(rad)\n");
        std::vector<StampedPose> stamped;
        for (size_t k = 0; k < d.truePath.size(); k++)
        {
            const TPose2D& p = d.truePath[k];
            std::fprintf(f.get(), "%.9f %.9f 0 %.9f 0 0\n", p.x, p.y, p.phi);
            stamped.push_back({d.steps[k].time, p});
        }
        writeTum(files.stampedPath, stamped);
    }
    if (!d.landmarks.empty())
    {
        auto f = openText(files.landmarks);
        for (const auto& l : d.landmarks)
            std::fprintf(f.get(), "%.9f %.9f 0 5 0 0 %lld\n", l.x, l.y,
                         static_cast<long long>(l.id));
    }
    for (const auto& [name, poses] : d.references) writeTum(prefix + "_" + name + ".tum", poses);
}

std::vector<StampedPose> loadTum(const std::string& path)
{
    std::vector<StampedPose> out;
    detail::forEachRow(
        path,
        [&](const std::vector<double>& v, size_t lineNo)
        {
            const std::string where = path + ":" + std::to_string(lineNo) + ": ";
            if (v.size() != 8)
                throw std::runtime_error(where +
                                         "expected 8 columns (time x y z qx qy qz qw), found " +
                                         std::to_string(v.size()));
            if (!out.empty() && !(v[0] > out.back().time))
                throw std::runtime_error(where + "time " + std::to_string(v[0]) +
                                         " does not increase");
            const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
            const double yaw = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
            out.push_back({v[0], {v[1], v[2], yaw}});
        });
    if (out.empty()) throw std::runtime_error(path + ": no poses");
    return out;
}

std::vector<TrueLandmark> loadLandmarks(const std::string& path)
{
    std::vector<TrueLandmark> out;
    detail::forEachRow(path,
                       [&](const std::vector<double>& v, size_t lineNo)
                       {
                           const auto id = static_cast<int64_t>(out.size());
                           if (v.size() == 7)
                               out.push_back({v[0], v[1], static_cast<int64_t>(v[6])});
                           else if (v.size() == 3)
                               out.push_back({v[0], v[1], static_cast<int64_t>(v[2])});
                           else if (v.size() == 2)
                               out.push_back({v[0], v[1], id});
                           else
                               throw std::runtime_error(
                                   path + ":" + std::to_string(lineNo) +
                                   ": expected 7 columns (x y z type 0 0 ID), 3 (x y ID) or 2 "
                                   "(x y), found " +
                                   std::to_string(v.size()));
                       });
    if (out.empty()) throw std::runtime_error(path + ": no landmarks");
    return out;
}

std::vector<std::vector<double>> loadCsv(const std::string& path, size_t columns)
{
    std::vector<std::vector<double>> out;
    detail::forEachRow(
        path,
        [&](const std::vector<double>& v, size_t lineNo)
        {
            if (v.size() != columns)
                throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": expected " +
                                         std::to_string(columns) + " columns, found " +
                                         std::to_string(v.size()));
            out.push_back(v);
        },
        /*csv=*/true);
    if (out.empty()) throw std::runtime_error(path + ": no rows");
    return out;
}

}  // namespace acslam
