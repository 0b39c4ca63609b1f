// SPDX-License-Identifier: BSD-3-Clause
/** @file outputs.h
 * @brief Private: what a run's and the floor's output files share (the folder, opening a file
 * with a one-line error, the TUM trajectory).
 */
#pragma once

#include <acslam/evaluation/SlamRun.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "evaluation/detail/json.h"

namespace acslam::detail
{
/** metrics.json's path-error keys, position_rmse_m .. landmarks_estimated. */
inline json::KeyValues pathErrorMetrics(const SlamResult& r)
{
    using json::num;
    return {{"position_rmse_m", num(r.position_rmse_m)},
            {"mean_position_error_m", num(r.mean_position_error_m)},
            {"max_position_error_m", num(r.max_position_error_m)},
            {"final_position_error_m", num(r.final_position_error_m)},
            {"yaw_rmse_deg", num(r.yaw_rmse_deg)},
            {"odometry_position_rmse_m", num(r.odometry_position_rmse_m)},
            {"landmarks_estimated", std::to_string(r.landmarks.size())}};
}

/** metrics.json's map keys against the true landmarks, landmark_rmse_m .. map_fit_rmse_m. */
inline json::KeyValues mapMetrics(const SlamResult& r)
{
    using json::num;
    return {{"landmark_rmse_m", num(r.landmark_rmse_m)},
            {"landmarks_matched", std::to_string(r.landmarks_matched)},
            {"landmarks_missed", std::to_string(r.landmarks_missed)},
            {"landmarks_spurious", std::to_string(r.landmarks_spurious)},
            {"map_fit_rmse_m", num(r.map_fit_rmse_m)}};
}

/** `more` appended to `kv`. */
inline void append(json::KeyValues& kv, const json::KeyValues& more)
{
    kv.insert(kv.end(), more.begin(), more.end());
}
/** Creates `dir` (and its parents) if missing; std::runtime_error naming it if it cannot. */
inline void makeOutputDir(const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir))
        throw std::runtime_error(dir + ": cannot create output directory");
}

/** `dir`/`name` open for writing; std::runtime_error naming it if it cannot be. */
inline std::ofstream openOutput(const std::string& dir, const std::string& name)
{
    std::ofstream f(dir + "/" + name);
    if (!f) throw std::runtime_error(dir + "/" + name + ": cannot write");
    return f;
}

/** One TUM line (t x y z qx qy qz qw) per step, after the comment line `header`. */
inline void writeTum(std::ostream& out, const std::string& header,
                     const std::vector<StepRecord>& steps)
{
    out << "# t x y z qx qy qz qw (TUM); " << header << "\n";
    char buf[256];
    for (const auto& s : steps)
    {
        std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f 0 0 0 %.9f %.9f\n", s.time, s.pose.x,
                      s.pose.y, std::sin(0.5 * s.pose.phi), std::cos(0.5 * s.pose.phi));
        out << buf;
    }
}

}  // namespace acslam::detail
