// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_ini.cpp
 * @brief libFuzzer target: the input is INI text (MRPT's dialect). It is loaded as a run
 * configuration (acslam::SlamConfig::fromIni, then saved and reloaded), as simulator options
 * ([Simulator]; a short simulation is run when its size is bounded) and as a comparison
 * ([Compare]). Each must succeed or throw a std::exception.
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>

namespace
{
/** Folder against which relative paths resolve: the repository's ini/, so that the dataset
 * INIs named by the [Compare] seeds exist. Nothing here opens or writes a file but
 * CompareOptions::fromIni's existence check. */
constexpr const char* kBaseDir = ACSLAM_FUZZ_INI_DIR;

// Bounds under which a simulation is cheap enough to run for every input.
constexpr size_t kMaxLandmarks = 2000;
constexpr unsigned kMaxSimSteps = 12;
constexpr unsigned kMaxControlsPerStep = 100;
constexpr unsigned kMaxLaserBeams = 361;
constexpr size_t kMaxWalls = 200;

void loadRunConfig(const mrpt::config::CConfigFileBase& ini)
{
    try
    {
        const acslam::SlamConfig cfg = acslam::SlamConfig::fromIni(ini, kBaseDir);
        mrpt::config::CConfigFileMemory saved;
        cfg.saveToIni(saved);
        (void)cfg.methodName();
        const mrpt::config::CConfigFileMemory reparsed(saved.getContent());
        (void)acslam::SlamConfig::fromIni(reparsed, kBaseDir);
    }
    catch (const std::exception&)
    {
    }
}

/** Simulates a few steps, after capping what would make one input allocate or loop without
 * bound (a landmark box count is a plain unsigned). CSV files are never opened: the INI could
 * name any file. */
void simulate(acslam::SimulatorOptions o)
{
    if (!o.landmarks_csv.empty() || !o.waypoints_csv.empty()) return;
    size_t landmarks = o.landmarks.size();
    for (const auto& b : o.landmark_boxes) landmarks += b.count;
    if (landmarks > kMaxLandmarks || o.walls.size() > kMaxWalls) return;
    o.max_steps = o.max_steps == 0 ? kMaxSimSteps : std::min(o.max_steps, kMaxSimSteps);
    o.controls_per_step = std::min(o.controls_per_step, kMaxControlsPerStep);
    o.laser_beams = std::min(o.laser_beams, kMaxLaserBeams);
    const acslam::Simulator sim(o);
    (void)sim.run();
}

void loadSimulator(const mrpt::config::CConfigFileBase& ini)
{
    try
    {
        acslam::SimulatorOptions o;
        o.base_dir = kBaseDir;
        o.loadFromConfigFile(ini, "Simulator");
        mrpt::config::CConfigFileMemory saved;
        o.saveToConfigFile(saved, "Simulator");
        simulate(o);
    }
    catch (const std::exception&)
    {
    }
}

void loadCompare(const mrpt::config::CConfigFileBase& ini)
{
    try
    {
        (void)acslam::CompareOptions::fromIni(ini, kBaseDir);
    }
    catch (const std::exception&)
    {
    }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::unique_ptr<mrpt::config::CConfigFileMemory> ini;
    try
    {
        ini = std::make_unique<mrpt::config::CConfigFileMemory>(text);
    }
    catch (const std::exception&)
    {
        return 0;  // MRPT's parser rejected it
    }
    loadRunConfig(*ini);
    loadSimulator(*ini);
    loadCompare(*ini);
    return 0;
}
