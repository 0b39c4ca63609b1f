// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamRun_config.cpp
 * @brief A run's configuration: SlamRunOptions ([SLAM_App]) and SlamConfig, loaded from and
 * saved to INI files (every section's keys declared once, as in FastSlamOptions.cpp).
 */
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <string>
#include <vector>

#include "detail/ini.h"

namespace acslam
{
using mrpt::bayes::CParticleFilter;
namespace
{
constexpr const char* kRunSection = "SLAM_App";
constexpr const char* kPfSection = "PF_options";
constexpr const char* kSlamSection = "FastSLAM";
constexpr const char* kEkfSection = "MRPT_EKF";
constexpr const char* kRbpfSection = "MRPT_RBPF";

/** The [PF_options] keys acslam reads (MRPT's TParticleFilterOptions), in the order written. */
const std::vector<detail::Option<CParticleFilter::TParticleFilterOptions>>& pfDeclarations()
{
    using O = CParticleFilter::TParticleFilterOptions;
    using detail::option;
    static const std::vector<detail::Option<O>> all{
        option<O>(
            "PF_algorithm", &O::PF_algorithm,
            "pfStandardProposal: the proposal is [FastSLAM] algorithm's (FastSLAM2 is the "
            "optimal one)",
            [](CParticleFilter::TParticleFilterAlgorithm a)
            { return a == CParticleFilter::pfStandardProposal; },
            "must be pfStandardProposal (the proposal is [FastSLAM] algorithm's: FastSLAM2 is "
            "the optimal one)"),
        option<O>("resamplingMethod", &O::resamplingMethod,
                  "prMultinomial | prStratified | prSystematic | prResidual: the draw of "
                  "[FastSLAM] resampling_selection = Proportional"),
        option<O>(
            "adaptiveSampleSize", &O::adaptiveSampleSize, "must be true: the PDF resamples itself",
            [](bool v) { return v; },
            "must be true: acslam's PDF resamples itself (MRPT 2.5.8's resampling leaves "
            "stale weights)"),
        option<O>(
            "BETA", &O::BETA,
            "[FastSLAM] resampling_schedule = WhenEssLow: resample when ESS < BETA * M",
            [](double v) { return v >= 0 && v <= 1; }, "must be in [0, 1]"),
        option<O>(
            "powFactor", &O::powFactor,
            "each step's measurement likelihood enters the weights raised to this power, "
            "in (0, 1] (1: as is)",
            [](double v) { return v > 0 && v <= 1; }, "must be in (0, 1]"),
        option<O>("sampleSize", &O::sampleSize,
                  "particles (a count rule's initial count, within min/max_particles)",
                  detail::atLeastOne, "must be >= 1"),
    };
    return all;
}

/** The [MRPT_EKF] keys. */
const std::vector<detail::Option<EkfSlamOptions>>& ekfDeclarations()
{
    using O = EkfSlamOptions;
    using detail::nonNegative;
    using detail::option;
    static const std::vector<detail::Option<O>> all{
        option<O>("hide_landmark_ids", &O::hide_landmark_ids,
                  "true: landmarkID = -1, the EKF associates by itself"),
        option<O>("use_jcbb", &O::use_jcbb,
                  "data association: JCBB (true) or nearest neighbour (false)"),
        option<O>("std_range", &O::std_range, "sensor range noise [m] (0: from the rawlog)",
                  nonNegative, "must be >= 0"),
        detail::degreesOption<O>("std_bearing_deg", &O::std_bearing,
                                 "sensor bearing noise [deg] (0: from the rawlog)", nonNegative,
                                 "must be >= 0"),
    };
    return all;
}

/** The [MRPT_RBPF] keys. */
const std::vector<detail::Option<RbpfSlamOptions>>& rbpfDeclarations()
{
    using O = RbpfSlamOptions;
    using detail::option;
    using detail::positive;
    static const std::vector<detail::Option<O>> all{
        option<O>("particles", &O::particles, "MRPT RBPF: particles (fixed)", detail::atLeastOne,
                  "must be >= 1"),
        option<O>("grid_resolution", &O::grid_resolution, "MRPT RBPF: occupancy grid cell [m]",
                  positive, "must be > 0"),
        option<O>("insertion_lin_distance", &O::insertion_lin_distance,
                  "MRPT RBPF: map update after this much motion [m]", positive, "must be > 0"),
        option<O>("max_insertion_range", &O::max_insertion_range,
                  "MRPT RBPF: scan ranges beyond are not mapped [m]", positive, "must be > 0"),
    };
    return all;
}

}  // namespace

namespace
{
/** Every [SLAM_App] key, in the order they are written (paths: relative to the INI's folder). */
const std::vector<detail::Option<SlamRunOptions>>& runDeclarations()
{
    using O = SlamRunOptions;
    using detail::option;
    using detail::positive;
    static const std::vector<detail::Option<O>> all{
        option<O>("rawlog", &O::rawlog, "input rawlog (relative paths: to this INI's folder)"),
        option<O>("ground_truth", &O::ground_truth,
                  "robot path: one row per step (x y z yaw pitch roll) or TUM (optional)"),
        option<O>("ground_truth_format", &O::ground_truth_format,
                  "Auto (TUM if the name ends in .tum) | RobotPath (a row per step) | TUM (by "
                  "time)"),
        option<O>("ground_truth_alignment", &O::ground_truth_alignment,
                  "None (truth relative to its first step) | SE2 (fit the path onto it: GPS)"),
        option<O>("ground_truth_max_gap", &O::ground_truth_max_gap,
                  "TUM: steps between samples further apart are not evaluated [s]", positive,
                  "must be > 0"),
        option<O>("landmark_gate", &O::landmark_gate,
                  "an estimated landmark farther than this from every true one is spurious [m]",
                  positive, "must be > 0"),
        option<O>("ground_truth_has_yaw", &O::ground_truth_has_yaw,
                  "false: position-only truth (GPS), no yaw metrics"),
        option<O>("ground_truth_landmarks", &O::ground_truth_landmarks,
                  "true landmarks, x y z type 0 0 ID (optional), same frame as ground_truth"),
        option<O>("reference_landmarks", &O::reference_landmarks,
                  "landmarks of a reference solution, x y [ID] rows, in the frame of the first "
                  "step (optional: compared with the map after an SE(2) fit only)"),
        option<O>("initial_map", &O::initial_map,
                  "landmarks every particle starts with, x y z type 0 0 ID, in the frame of the "
                  "first step (optional: localization in a known map)"),
        option<O>("initial_map_std", &O::initial_map_std,
                  "position sigma of each initial_map landmark [m]", positive, "must be > 0"),
        option<O>("random_seed", &O::random_seed, "seed of the filter's random stream"),
        option<O>(
            "method", &O::method,
            "FastSLAM ([FastSLAM] algorithm) | MRPT_EKF (MRPT's EKF-SLAM, [MRPT_EKF]) | "
            "MRPT_RBPF (MRPT's grid-map RBPF on the laser, [MRPT_RBPF]) | FLOOR (the smoother "
            "with the rawlog's true landmark IDs: acslam-cli floor's defaults)"),
        option<O>("estimate", &O::estimate,
                  "Auto (WeightedMean; [FastSLAM] preset = Paper: BestParticle) | BestParticle "
                  "(heaviest particle, as the paper) | WeightedMean (the particles' weighted "
                  "mean)"),
    };
    return all;
}
}  // namespace

void SlamRunOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                        const std::string& s)
{
    detail::readAll(runDeclarations(), *this, c, s);
    validate(s);
}

void SlamRunOptions::validate(const std::string& s) const
{
    detail::checkAll(runDeclarations(), *this, s);
    detail::requireKey(reference_landmarks.empty() || ground_truth_landmarks.empty(), s,
                       "reference_landmarks", reference_landmarks,
                       "give either ground_truth_landmarks or reference_landmarks, not both");
    detail::requireKey(ground_truth_has_yaw || ground_truth_alignment == GroundTruthAlignment::SE2,
                       s, "ground_truth_has_yaw", ground_truth_has_yaw,
                       "position-only truth needs ground_truth_alignment = SE2");
}

void SlamRunOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
    detail::writeAll(runDeclarations(), *this, c, s);
}

SlamConfig::SlamConfig()
{
    pf.adaptiveSampleSize = true;
    pf.sampleSize = 20;
    pf.resamplingMethod = CParticleFilter::prSystematic;
}

SlamConfig SlamConfig::fromIni(const mrpt::config::CConfigFileBase& ini, const std::string& baseDir)
{
    SlamConfig cfg;
    mrpt::config::CConfigFileMemory saved;
    cfg.saveToIni(saved);
    mrpt::config::CConfigFileMemory reparsed(saved.getContent());
    for (const char* s : {kRunSection, kPfSection, kSlamSection, kEkfSection, kRbpfSection})
        detail::rejectUnknownKeys(ini, reparsed, s, "see acslam-cli run --dump-defaults");

    cfg.run.loadFromConfigFile(ini, kRunSection);
    cfg.run.rawlog = detail::resolvePath(cfg.run.rawlog, baseDir);
    cfg.run.ground_truth = detail::resolvePath(cfg.run.ground_truth, baseDir);
    cfg.run.ground_truth_landmarks = detail::resolvePath(cfg.run.ground_truth_landmarks, baseDir);
    cfg.run.reference_landmarks = detail::resolvePath(cfg.run.reference_landmarks, baseDir);
    cfg.run.initial_map = detail::resolvePath(cfg.run.initial_map, baseDir);
    detail::readAll(pfDeclarations(), cfg.pf, ini, kPfSection);
    cfg.slam.loadFromConfigFile(ini, kSlamSection);
    detail::readAll(ekfDeclarations(), cfg.ekf, ini, kEkfSection);
    detail::readAll(rbpfDeclarations(), cfg.rbpf, ini, kRbpfSection);
    cfg.validate();
    return cfg;
}

void SlamConfig::validate() const
{
    run.validate(kRunSection);
    detail::checkAll(pfDeclarations(), pf, kPfSection);
    slam.validate(kSlamSection);
    detail::checkAll(ekfDeclarations(), ekf, kEkfSection);
    detail::checkAll(rbpfDeclarations(), rbpf, kRbpfSection);
    if (slam.effectiveCountRule() != CountRule::Fixed)
        detail::requireKey(
            pf.sampleSize >= slam.min_particles && pf.sampleSize <= slam.max_particles, kPfSection,
            "sampleSize", pf.sampleSize,
            "the count rule starts with sampleSize particles: must be within "
            "[FastSLAM] min_particles..max_particles");
}

void SlamConfig::saveToIni(mrpt::config::CConfigFileBase& ini) const
{
    run.saveToConfigFile(ini, kRunSection);
    detail::writeAll(pfDeclarations(), pf, ini, kPfSection);
    slam.saveToConfigFile(ini, kSlamSection);
    detail::writeAll(ekfDeclarations(), ekf, ini, kEkfSection);
    detail::writeAll(rbpfDeclarations(), rbpf, ini, kRbpfSection);
}

std::string SlamConfig::methodName() const
{
    if (run.method == Method::MRPT_EKF) return "MRPT_EKF";
    if (run.method == Method::MRPT_RBPF) return "MRPT_RBPF";
    if (run.method == Method::FLOOR) return "FLOOR";
    return mrpt::typemeta::TEnumType<Algorithm>::value2name(slam.algorithm);
}

}  // namespace acslam
