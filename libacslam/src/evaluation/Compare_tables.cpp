// SPDX-License-Identifier: BSD-3-Clause
/** @file Compare_tables.cpp
 * @brief The tables of a comparison's report: Table 1 (localization) and Table 2 (runtime), as
 * Markdown and CSV.
 */
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "evaluation/detail/compare_internal.h"

namespace acslam::detail::compare
{
namespace
{
std::string pm(const Stat& s, const char* fmt = "%.4f")
{
    if (s.v.empty()) return "-";
    char a[32], b[32];
    std::snprintf(a, sizeof(a), fmt, s.mean());
    std::snprintf(b, sizeof(b), fmt, s.stdev());
    return std::string(a) + " +- " + b;
}

std::string fixed(double x, const char* fmt = "%.3f")
{
    if (!std::isfinite(x)) return "-";
    char a[32];
    std::snprintf(a, sizeof(a), fmt, x);
    return a;
}
}  // namespace

std::string writeTables(Stats& stats, const std::vector<std::string>& datasets,
                        const std::vector<std::string>& methods,
                        std::map<std::string, std::string>& notes, const std::string& reference,
                        const std::string& outDir)
{
    std::ostringstream loc, locCsv, rt, rtCsv;
    loc << "| dataset | method | seeds | mean localization error [m] | localization RMSE [m] | "
           "RMSE / "
        << reference
        << " | final error [m] | yaw RMSE [deg] | landmark RMSE [m] | missed | spurious | "
           "spurious after map fit | pose NEES | 95 % coverage | median error / std "
           "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    locCsv << "dataset,method,seeds,mean_error_m,mean_error_std_m,rmse_m,rmse_std_m,rmse_ratio,"
              "final_error_m,yaw_rmse_deg,landmark_rmse_m,missed,spurious,nees,coverage_95,"
              "median_error_over_std\n";
    rt << "| dataset | method | seeds | particles mean (min..max) | filter CPU [s] | per step [ms] "
          "| CPU / "
       << reference << " | peak memory [MiB] |\n|---|---|---|---|---|---|---|---|\n";
    rtCsv << "dataset,method,seeds,mean_particles,min_particles,max_particles,cpu_s,cpu_std_s,"
             "ms_per_step,cpu_ratio,peak_memory_mib\n";
    for (const auto& d : datasets)
        for (const auto& m : methods)
        {
            if (!stats[d].count(m)) continue;
            auto& s = stats[d][m];
            auto& ref = stats[d][reference];
            const size_t n = s["steps"].v.size();
            const double rmseRatio = stats[d].count(reference) ? s["position_rmse_m"].mean() /
                                                                     ref["position_rmse_m"].mean()
                                                               : kNaN;
            const double cpuRatio = stats[d].count(reference)
                                        ? s["filter_cpu_s"].mean() / ref["filter_cpu_s"].mean()
                                        : kNaN;
            const std::string note =
                notes.count(d + "|" + m) ? " (" + notes[d + "|" + m] + ")" : "";
            loc << "| " << d << " | " << m << note << " | " << n << " | "
                << pm(s["mean_position_error_m"]) << " | " << pm(s["position_rmse_m"]) << " | "
                << fixed(rmseRatio, "%.2f") << " | " << pm(s["final_position_error_m"]) << " | "
                << pm(s["yaw_rmse_deg"], "%.2f") << " | " << pm(s["landmark_rmse_m"]) << " | "
                << fixed(s["landmarks_missed"].mean(), "%.1f") << " | "
                << fixed(s["landmarks_spurious"].mean(), "%.1f") << " | "
                << fixed(s["map_fit_spurious"].mean(), "%.1f") << " | "
                << fixed(s["mean_nees"].mean(), "%.3g") << " | "
                << fixed(s["position_coverage_95"].mean(), "%.2f") << " | "
                << fixed(s["median_error_over_std"].mean(), "%.2g") << " |\n";
            locCsv << d << "," << m << "," << n << "," << num(s["mean_position_error_m"].mean())
                   << "," << num(s["mean_position_error_m"].stdev()) << ","
                   << num(s["position_rmse_m"].mean()) << "," << num(s["position_rmse_m"].stdev())
                   << "," << num(rmseRatio) << "," << num(s["final_position_error_m"].mean()) << ","
                   << num(s["yaw_rmse_deg"].mean()) << "," << num(s["landmark_rmse_m"].mean())
                   << "," << num(s["landmarks_missed"].mean()) << ","
                   << num(s["landmarks_spurious"].mean()) << "," << num(s["mean_nees"].mean())
                   << "," << num(s["position_coverage_95"].mean()) << ","
                   << num(s["median_error_over_std"].mean()) << "\n";
            rt << "| " << d << " | " << m << " | " << n << " | "
               << fixed(s["mean_particles"].mean(), "%.1f") << " ("
               << fixed(s["min_particles"].min(), "%.0f") << ".."
               << fixed(s["max_particles"].max(), "%.0f") << ") | " << pm(s["filter_cpu_s"], "%.3f")
               << " | " << fixed(s["filter_cpu_ms_per_step"].mean(), "%.3f") << " | "
               << fixed(cpuRatio, "%.2f") << " | " << fixed(s["peak_memory_mib"].max(), "%.0f")
               << " |\n";
            rtCsv << d << "," << m << "," << n << "," << num(s["mean_particles"].mean()) << ","
                  << num(s["min_particles"].min()) << "," << num(s["max_particles"].max()) << ","
                  << num(s["filter_cpu_s"].mean()) << "," << num(s["filter_cpu_s"].stdev()) << ","
                  << num(s["filter_cpu_ms_per_step"].mean()) << "," << num(cpuRatio) << ","
                  << num(s["peak_memory_mib"].max()) << "\n";
        }
    writeFile(outDir + "/table_localization.md", loc.str());
    writeFile(outDir + "/table_localization.csv", locCsv.str());
    writeFile(outDir + "/table_runtime.md", rt.str());
    writeFile(outDir + "/table_runtime.csv", rtCsv.str());
    return loc.str();
}

}  // namespace acslam::detail::compare
