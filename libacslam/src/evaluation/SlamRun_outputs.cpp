// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamRun_outputs.cpp
 * @brief What a run writes: metrics.json, steps.csv, trajectory.tum, landmarks.txt and
 * config.ini.
 */
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/detail/json.h"
#include "evaluation/detail/outputs.h"

namespace acslam
{
namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::json::num;
using detail::json::quoted;
}  // namespace

std::string metricsJson(const SlamResult& r)
{
    using mrpt::typemeta::TEnumType;
    detail::json::KeyValues kv = {
        {"algorithm", quoted(r.config.methodName())},
        {"seed", std::to_string(r.config.run.random_seed)},
        {"rawlog", quoted(r.config.run.rawlog)},
        {"rawlog_layout", quoted(r.layout)},
        {"ground_truth", quoted(r.config.run.ground_truth)},
        {"ground_truth_format", quoted(r.ground_truth_format)},
        {"ground_truth_alignment",
         quoted(TEnumType<GroundTruthAlignment>::value2name(r.config.run.ground_truth_alignment))},
        {"evaluated_steps", std::to_string(r.evaluated_steps)},
        {"alignment_x_m", num(r.alignment.x)},
        {"alignment_y_m", num(r.alignment.y)},
        {"alignment_yaw_deg", num(mrpt::RAD2DEG(r.alignment.phi))},
        {"estimate", quoted(TEnumType<PoseEstimate>::value2name(r.config.effectiveEstimate()))},
        {"use_landmark_ids", r.config.slam.use_landmark_ids ? "true" : "false"},
        {"steps", std::to_string(r.steps.size())},
        {"complete", r.complete ? "true" : "false"}};
    detail::append(kv, detail::pathErrorMetrics(r));
    detail::append(
        kv, {{"mean_particles", num(r.mean_particles)},
             {"min_particles", std::to_string(r.min_particles)},
             {"max_particles", std::to_string(r.max_particles)},
             {"filter_cpu_s", num(r.filter_cpu_s)},
             {"filter_cpu_ms_per_step", num(1e3 * r.filter_cpu_s / r.steps.size())},
             {"max_step_cpu_s",
              num(r.steps.empty() ? kNaN
                                  : std::max_element(r.steps.begin(), r.steps.end(),
                                                     [](const StepRecord& a, const StepRecord& b)
                                                     { return a.cpu_s < b.cpu_s; })
                                        ->cpu_s)},
             {"mean_nees", num(r.mean_nees)},
             {"position_coverage_95", num(r.position_coverage_95)},
             {"median_error_over_std", num(r.median_error_over_std)}});
    detail::append(kv, detail::mapMetrics(r));
    detail::append(
        kv,
        {
            {"map_fit_matched", std::to_string(r.map_fit_matched)},
            {"map_fit_missed", std::to_string(r.map_fit_missed)},
            {"map_fit_spurious", std::to_string(r.map_fit_spurious)},
            {"peak_memory_mib", num(r.peak_memory_mib)},
            {"invalid_measurements", std::to_string(r.invalid_measurements)},
            {"underflow_steps", std::to_string(r.underflow_steps)},
            {"outlier_measurements", num(r.outlier_measurements)},
            {"mean_nis", num(r.mean_nis)},
            {"closures_detected", std::to_string(r.closures.detected)},
            {"closures_accepted", std::to_string(r.closures.accepted)},
            {"closure_steps", std::to_string(std::count_if(r.steps.begin(), r.steps.end(),
                                                           [](const StepRecord& s)
                                                           { return s.closures.accepted > 0; }))},
            {"mean_closure_jump_m",
             num(r.closures.accepted ? r.closures.jump / static_cast<double>(r.closures.accepted)
                                     : kNaN)},
            {"landmarks_moved", std::to_string(r.closures.moved)},
            {"landmarks_merged", std::to_string(r.closures.merged)},
            {"note", quoted(r.note)},
        });
    return detail::json::object(kv);
}

void writeRunOutputs(const SlamResult& r, const std::string& dir)
{
    detail::makeOutputDir(dir);
    const auto open = [&](const std::string& name) { return detail::openOutput(dir, name); };
    char buf[256];
    {
        auto f = open("trajectory.tum");
        detail::writeTum(f, "estimate of each step", r.steps);
    }
    {
        auto f = open("landmarks.txt");
        f << "% x y cov_xx cov_xy cov_yy observations seen   (best particle's map, [m] and "
             "[m^2]; observations: measurements that created or updated it; seen: the last step "
             "it was associated in, as steps.csv counts; -1 -1: not counted, MRPT_EKF)\n";
        // MRPT's EKF-SLAM reports no counts.
        const bool counted = r.config.run.method == Method::FastSLAM;
        for (const auto& lm : r.landmarks)
        {
            std::snprintf(buf, sizeof(buf), "%.9f %.9f %.9g %.9g %.9g", lm.mean[0], lm.mean[1],
                          lm.cov(0, 0), lm.cov(0, 1), lm.cov(1, 1));
            f << buf;
            if (counted)
                f << ' ' << lm.observations << ' ' << lm.seen << '\n';
            else
                f << " -1 -1\n";
        }
    }
    {
        auto f = open("steps.csv");
        f << "step,time_s,particles,ess,landmarks,cpu_s,x,y,yaw_rad,position_error_m,std_x_m,"
             "std_y_m,std_yaw_deg,closures_detected,closures_accepted,closure_jump_m,"
             "landmarks_moved,landmarks_merged,ancestor_depth,weight_exponent\n";
        for (size_t k = 0; k < r.steps.size(); k++)
        {
            const auto& s = r.steps[k];
            std::snprintf(buf, sizeof(buf), "%zu,%.6f,%zu,%.6g,%zu,%.9f,%.9f,%.9f,%.9f,", k, s.time,
                          s.particles, s.ess, s.landmarks, s.cpu_s, s.pose.x, s.pose.y, s.pose.phi);
            f << buf << (s.position_error_m ? num(*s.position_error_m) : "");
            if (s.pose_cov)  // the estimate's standard deviations
            {
                const Matrix3& C = *s.pose_cov;
                std::snprintf(buf, sizeof(buf), ",%.6g,%.6g,%.6g", std::sqrt(C(0, 0)),
                              std::sqrt(C(1, 1)), mrpt::RAD2DEG(std::sqrt(C(2, 2))));
                f << buf;
            }
            else
                f << ",,,";
            const ClosureStats& c = s.closures;  // jump: mean over the particles that closed
            std::snprintf(buf, sizeof(buf), ",%zu,%zu,%.6g,%zu,%zu", c.detected, c.accepted,
                          c.accepted ? c.jump / static_cast<double>(c.accepted) : 0.0, c.moved,
                          c.merged);
            f << buf << ',' << (s.ancestor_depth ? std::to_string(*s.ancestor_depth) : "") << ','
              << (s.weight_exponent ? num(*s.weight_exponent) : "") << "\n";
        }
    }
    open("metrics.json") << metricsJson(r);
    {
        mrpt::config::CConfigFileMemory ini;
        r.config.saveToIni(ini);
        open("config.ini") << "# The configuration of this run, every key explicit.\n"
                           << ini.getContent();
    }
}

}  // namespace acslam
