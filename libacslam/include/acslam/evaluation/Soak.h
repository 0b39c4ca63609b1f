// SPDX-License-Identifier: BSD-3-Clause
/** @file Soak.h
 * @brief A long run that keeps nothing: the filter of an INI on a simulated world whose closed
 * path is driven over and over, reporting memory, map size and error as it goes.
 */
#pragma once

#include <mrpt/config/CConfigFileBase.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace acslam
{
/** What a soak reports every so many steps. */
struct SoakReport
{
    size_t step = 0;             //!< steps done
    double resident_mib = 0;     //!< resident memory of the process now [MiB]
    size_t landmarks = 0;        //!< in the best particle's map
    size_t particles = 0;        //!< particle count now
    size_t pruned = 0;           //!< landmarks pruned so far (all particles)
    size_t invalid = 0;          //!< measurements skipped as invalid so far
    size_t underflow_steps = 0;  //!< so far
    double window_rmse_m = 0;    //!< position RMSE of [SLAM_App] estimate since the last report
    double window_cpu_s = 0;     //!< filter CPU since the last report [s]
};

/** Runs the filter configured by `ini` ([SLAM_App] random_seed, [PF_options], [FastSLAM]) on
 * `steps` steps simulated from its [Simulator] (no laser), driving the simulated path over and
 * over: the path must end where it starts. Only the filter's state is kept, so memory should
 * stay flat if the map stays bounded. `seed`, if given, seeds both the simulation's noise and
 * the filter. Calls `report` after every `every` steps. Throws std::invalid_argument naming
 * the key on bad options or an open path. */
void runSoak(const mrpt::config::CConfigFileBase& ini, const std::string& iniDir, size_t steps,
             size_t every, std::optional<uint32_t> seed,
             const std::function<void(const SoakReport&)>& report);

}  // namespace acslam
