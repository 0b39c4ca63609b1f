// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamRun.cpp
 * @brief A whole SLAM run: configuration, the filter loop, metrics and output files.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/evaluation/Metrics.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "detail/cpu_time.h"
#include "detail/errors.h"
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
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/** The [PF_options] keys acslam reads (MRPT's TParticleFilterOptions), in the order written. */
const std::vector<detail::Option<CParticleFilter::TParticleFilterOptions>>& pfDeclarations()
{
    using O = CParticleFilter::TParticleFilterOptions;
    using detail::option;
    static const std::vector<detail::Option<O>> all{
        option<O>(
            "PF_algorithm", &O::PF_algorithm,
            "pfStandardProposal | pfOptimalProposal: both run [FastSLAM] algorithm",
            [](CParticleFilter::TParticleFilterAlgorithm a) {
                return a == CParticleFilter::pfStandardProposal ||
                       a == CParticleFilter::pfOptimalProposal;
            },
            "must be pfStandardProposal or pfOptimalProposal ([FastSLAM] algorithm picks the "
            "algorithm)"),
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
        option<O>("method", &O::method,
                  "FastSLAM ([FastSLAM] algorithm) | MRPT_EKF (MRPT's EKF-SLAM, [MRPT_EKF])"),
        option<O>("estimate", &O::estimate,
                  "BestParticle (heaviest particle, as the paper) | WeightedMean"),
    };
    return all;
}
}  // namespace

void SlamRunOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                        const std::string& s)
{
    detail::readAll(runDeclarations(), *this, c, s);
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
    if (cfg.slam.effectiveCountRule() != CountRule::Fixed)
        detail::requireKey(cfg.pf.sampleSize >= cfg.slam.min_particles &&
                               cfg.pf.sampleSize <= cfg.slam.max_particles,
                           kPfSection, "sampleSize", cfg.pf.sampleSize,
                           "the count rule starts with sampleSize particles: must be within "
                           "[FastSLAM] min_particles..max_particles");
    return cfg;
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
    return mrpt::typemeta::TEnumType<Algorithm>::value2name(slam.algorithm);
}

std::vector<TPose2D> odometryPath(const Rawlog& rawlog)
{
    std::vector<TPose2D> out;
    TPose2D pose{0, 0, 0};
    for (const Step& s : rawlog.steps)
    {
        if (s.action)
            if (const auto odo = s.action->getBestMovementEstimation())
            {
                const auto m = odo->poseChange->getMeanVal();
                pose = compose(pose, {m.x(), m.y(), m.phi()});
            }
        out.push_back(pose);
    }
    return out;
}

namespace
{
/** Error metrics not yet computed. */
void clearMetrics(SlamResult& r)
{
    r.position_rmse_m = r.mean_position_error_m = r.max_position_error_m = kNaN;
    r.final_position_error_m = r.yaw_rmse_deg = r.odometry_position_rmse_m = kNaN;
    r.mean_nees = r.landmark_rmse_m = kNaN;
}

/** A step's time [s]: its timestamp, or its index when the rawlog has none. */
double stepTime(const Step& step, size_t k)
{
    const double t = mrpt::Clock::toDouble(step.timestamp);
    return t > 0 ? t : static_cast<double>(k);
}

/** One of MRPT's SLAM methods over every step. */
SlamResult runBaseline(const SlamConfig& config, const Rawlog& rawlog, const StepObserver& onStep)
{
    SlamResult r;
    r.config = config;
    r.layout = toString(rawlog.layout);
    r.odometryPath = odometryPath(rawlog);
    BaselineRun b;
    size_t particles = 1;
    if (config.run.method == Method::MRPT_EKF)
        b = runMrptEkfSlam(rawlog, config.ekf, onStep);
    else
    {
        RbpfSlamOptions o = config.rbpf;
        o.random_seed = config.run.random_seed;
        b = runMrptRbpfSlam(rawlog, o, onStep);
        particles = o.particles;
        if (!b.used_laser)
            r.note = "odometry only: no laser scans";  // MRPT's RBPF ignores bearing-range data
    }
    for (size_t k = 0; k < b.path.size(); k++)
    {
        StepRecord rec;
        rec.pose = b.path[k];
        rec.cpu_s = b.step_cpu_s[k];
        if (k < b.path_cov.size()) rec.pose_cov = b.path_cov[k];
        rec.time = stepTime(rawlog.steps[k], k);
        rec.particles = particles;
        rec.ess = static_cast<double>(particles);
        rec.landmarks = b.landmarks.size();
        r.steps.push_back(rec);
    }
    r.complete = b.path.size() == rawlog.steps.size();
    r.landmarks = b.landmarks;
    r.filter_cpu_s = b.filter_cpu_s;
    r.mean_particles = static_cast<double>(particles);
    r.min_particles = r.max_particles = particles;
    clearMetrics(r);
    return r;
}

/** The filter over every step: estimates, particle counts, CPU time and the final map. */
}  // namespace

ConfiguredFilter::ConfiguredFilter(const SlamConfig& config) : pdf(config.pf.sampleSize)
{
    pdf.options = config.slam;
    pdf.setSeed(config.run.random_seed);
    pf.m_options = config.pf;
    pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
}

namespace
{
SlamResult runFilter(const SlamConfig& config, const Rawlog& rawlog, const StepObserver& onStep,
                     const StepViewer& onView)
{
    if (config.run.method != Method::FastSLAM) return runBaseline(config, rawlog, onStep);
    SlamResult r;
    r.config = config;
    r.layout = toString(rawlog.layout);
    r.odometryPath = odometryPath(rawlog);

    ConfiguredFilter filter(config);
    FastSlamPdf& pdf = filter.pdf;
    CParticleFilter& pf = filter.pf;
    if (!config.run.initial_map.empty())
    {
        std::vector<Landmark> map;
        for (const auto& t : loadLandmarks(config.run.initial_map))
        {
            Landmark l;
            l.mean = {t.x, t.y};
            l.cov = Matrix2::Identity() * mrpt::square(config.run.initial_map_std);
            l.id = t.id;
            map.push_back(l);
        }
        pdf.setMap(map, 1.0);
    }

    double sumParticles = 0;
    r.min_particles = std::numeric_limits<size_t>::max();
    for (size_t k = 0; k < rawlog.steps.size(); k++)
    {
        const Step& step = rawlog.steps[k];
        // With worker threads the step's CPU is that of every thread of the process.
        const auto cpu =
            config.slam.num_threads > 1 ? detail::processCpuSeconds : detail::threadCpuSeconds;
        const double t0 = cpu();
        try
        {
            pf.executeOn(pdf, step.action.get(), step.frame.get());
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(step.entry) + ": " +
                                     detail::innermostMessage(e));
        }
        StepRecord rec;
        rec.pose = config.run.estimate == PoseEstimate::BestParticle ? pdf.bestParticle().mean
                                                                     : pdf.weightedMeanPose();
        rec.cpu_s = cpu() - t0;
        rec.time = stepTime(step, k);
        rec.particles = pdf.particlesCount();
        rec.ess = effectiveSampleSize(pdf.logWeights());
        rec.landmarks = pdf.bestParticle().landmarks.size();
        rec.pose_cov = pdf.weightedPoseCovariance();
        rec.closures = pdf.lastStepClosures();
        r.filter_cpu_s += rec.cpu_s;
        sumParticles += rec.particles;
        r.min_particles = std::min(r.min_particles, rec.particles);
        r.max_particles = std::max(r.max_particles, rec.particles);
        r.steps.push_back(rec);
        bool goOn = !onStep || onStep(k + 1, rawlog.steps.size());
        if (goOn && onView) goOn = onView(StepView{k + 1, rawlog.steps.size(), &r.steps, &pdf});
        if (!goOn && k + 1 < rawlog.steps.size())
        {
            r.complete = false;
            break;
        }
    }
    r.mean_particles = sumParticles / static_cast<double>(r.steps.size());
    r.invalid_measurements += pdf.invalidMeasurements();
    r.underflow_steps = pdf.underflowSteps();
    r.outlier_measurements = pdf.outlierMeasurements();
    r.mean_nis = pdf.meanNis();
    r.closures = pdf.closures();
    r.landmarks = pdf.bestParticle().landmarks.toVector();
    for (const auto& p : pdf.m_particles) r.finalParticles.push_back(p.d.pose);
    clearMetrics(r);
    return r;
}

/** The configured ground truth at each step of `rawlog`, in the truth's own frame (relative to
 * the first step unless aligned by SE2). */
std::vector<std::optional<TPose2D>> truthAtSteps(const SlamRunOptions& o, const Rawlog& rawlog,
                                                 std::string& format, TPose2D& first)
{
    const std::string& path = o.ground_truth;
    const bool tum = o.ground_truth_format == GroundTruthFormat::TUM ||
                     (o.ground_truth_format == GroundTruthFormat::Auto &&
                      mrpt::system::extractFileExtension(path) == "tum");
    format = tum ? "TUM" : "RobotPath";
    const bool relative = o.ground_truth_alignment == GroundTruthAlignment::None;
    std::vector<std::optional<TPose2D>> out;
    if (!tum)
    {
        auto gt = loadRobotPath(path);
        if (gt.size() != rawlog.steps.size())
            throw std::runtime_error(path + ": " + std::to_string(gt.size()) +
                                     " ground-truth rows but " + rawlog.path + " has " +
                                     std::to_string(rawlog.steps.size()) +
                                     " steps (one row per step expected; a timestamped file "
                                     "needs ground_truth_format = TUM)");
        first = gt.front();
        if (relative) gt = relativeToFirst(gt);
        out.assign(gt.begin(), gt.end());
        return out;
    }
    std::vector<double> times;
    for (const Step& s : rawlog.steps)
    {
        const double t = mrpt::Clock::toDouble(s.timestamp);
        if (!(t > 0))
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(s.entry) +
                                     ": no timestamp, so TUM ground truth " + path +
                                     " cannot be matched by time");
        times.push_back(t);
    }
    out = interpolateAt(loadTum(path), times, o.ground_truth_max_gap);
    if (relative)
    {
        if (!out.front())
            throw std::runtime_error(path + ": no ground truth at the first step (time " +
                                     std::to_string(times.front()) +
                                     "); use ground_truth_alignment = SE2");
        first = *out.front();
        for (auto& p : out)
            if (p) p = between(first, *p);
    }
    return out;
}
}  // namespace

void evaluate(SlamResult& r, const std::vector<std::optional<TPose2D>>& truth,
              GroundTruthAlignment alignment, bool hasYaw)
{
    if (truth.size() != r.steps.size())
        throw std::invalid_argument("evaluate: " + std::to_string(truth.size()) +
                                    " truth entries for " + std::to_string(r.steps.size()) +
                                    " steps");
    // The transform that takes a path onto the truth (identity without alignment).
    const auto fit = [&](const auto& poseOf)
    {
        if (alignment == GroundTruthAlignment::None) return TPose2D{0, 0, 0};
        std::vector<Vector2> a, b;
        for (size_t k = 0; k < truth.size(); k++)
            if (truth[k])
            {
                const TPose2D p = poseOf(k);
                a.emplace_back(p.x, p.y);
                b.emplace_back(truth[k]->x, truth[k]->y);
            }
        return fitSE2(a, b);
    };
    r.alignment = fit([&](size_t k) { return r.steps[k].pose; });
    const TPose2D odoAlignment = fit([&](size_t k) { return r.odometryPath[k]; });

    r.groundTruth.assign(truth.size(), std::nullopt);
    double sumE2 = 0, sumE = 0, sumYaw2 = 0, sumOdo2 = 0, sumNees = 0;
    size_t neesSteps = 0;
    r.evaluated_steps = 0;
    r.max_position_error_m = 0;
    for (size_t k = 0; k < truth.size(); k++)
    {
        StepRecord& rec = r.steps[k];
        rec.position_error_m.reset();
        rec.yaw_error_rad.reset();
        if (!truth[k]) continue;
        // Truth in the estimates' frame; the odometry's error in its own best frame.
        const TPose2D g = between(r.alignment, *truth[k]);
        const TPose2D go = between(odoAlignment, *truth[k]);
        r.groundTruth[k] = g;
        rec.position_error_m = std::hypot(rec.pose.x - g.x, rec.pose.y - g.y);
        sumE += *rec.position_error_m;
        sumE2 += mrpt::square(*rec.position_error_m);
        r.max_position_error_m = std::max(r.max_position_error_m, *rec.position_error_m);
        r.final_position_error_m = *rec.position_error_m;
        if (hasYaw)
        {
            rec.yaw_error_rad = wrapAngle(rec.pose.phi - g.phi);
            sumYaw2 += mrpt::square(*rec.yaw_error_rad);
        }
        if (rec.pose_cov)
        {
            const double nees = hasYaw ? poseNees(rec.pose, g, *rec.pose_cov)
                                       : positionNees({rec.pose.x, rec.pose.y}, {g.x, g.y},
                                                      rec.pose_cov->topLeftCorner<2, 2>());
            if (std::isfinite(nees)) rec.nees = nees, sumNees += nees, neesSteps++;
        }
        sumOdo2 += mrpt::square(std::hypot(r.odometryPath[k].x - go.x, r.odometryPath[k].y - go.y));
        r.evaluated_steps++;
    }
    const double n = static_cast<double>(r.evaluated_steps);
    if (r.evaluated_steps == 0)
        throw std::runtime_error("ground truth covers none of the " +
                                 std::to_string(r.steps.size()) + " steps");
    r.position_rmse_m = std::sqrt(sumE2 / n);
    r.mean_position_error_m = sumE / n;
    r.yaw_rmse_deg = hasYaw ? mrpt::RAD2DEG(std::sqrt(sumYaw2 / n)) : kNaN;
    r.odometry_position_rmse_m = std::sqrt(sumOdo2 / n);
    r.mean_nees = neesSteps > 0 ? sumNees / static_cast<double>(neesSteps) : kNaN;
}

RunInputs loadRunInputs(const SlamConfig& config)
{
    const SlamRunOptions& o = config.run;
    if (o.rawlog.empty())
        throw std::invalid_argument("no rawlog: give --rawlog or [SLAM_App] rawlog");
    RunInputs in;
    in.rawlog = readRawlog(o.rawlog);
    in.alignment = o.ground_truth_alignment;
    in.truthHasYaw = o.ground_truth_has_yaw;
    in.truthSource = o.ground_truth;
    TPose2D first{0, 0, 0};
    if (!o.ground_truth.empty()) in.truth = truthAtSteps(o, in.rawlog, in.truthFormat, first);
    if (!o.ground_truth_landmarks.empty())
    {
        in.landmarks = loadLandmarks(o.ground_truth_landmarks);
        // Into the truth's frame: relative to the first step's true pose, as the path.
        if (o.ground_truth_alignment == GroundTruthAlignment::None)
            for (auto& l : in.landmarks)
            {
                const TPose2D p = between(first, TPose2D{l.x, l.y, 0});
                l.x = p.x, l.y = p.y;
            }
    }
    if (!o.reference_landmarks.empty()) in.reference = loadLandmarks(o.reference_landmarks);
    return in;
}

RunInputs runInputsOf(const Dataset& d, const std::string& name)
{
    RunInputs in;
    in.rawlog.path = name;
    in.rawlog.layout = RawlogLayout::ActionFirst;
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        Step s;
        s.action = d.steps[k].action;
        s.frame = d.steps[k].frame;
        s.timestamp = mrpt::Clock::fromDouble(d.steps[k].time);
        s.entry = 2 * k + 1;
        in.rawlog.steps.push_back(s);
        if (const auto o = s.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>())
        {
            in.rawlog.invalid_measurements += removeInvalidMeasurements(*o);
            in.rawlog.measurements += o->sensedData.size();
        }
    }
    in.rawlog.entries = 2 * d.steps.size();
    in.truth.assign(d.truePath.begin(), d.truePath.end());  // starts at (0, 0, 0)
    if (!in.truth.empty()) in.truthFormat = "RobotPath";
    in.landmarks = d.landmarks;
    in.truthSource = name;
    return in;
}

SlamResult runSlam(const SlamConfig& config, const RunInputs& in, const StepObserver& onStep,
                   const StepViewer& onView)
{
    SlamResult r = runFilter(config, in.rawlog, onStep, onView);
    r.invalid_measurements += in.rawlog.invalid_measurements;
    // An incomplete run is evaluated over the steps it did, if the truth covers any of them.
    std::vector<std::optional<TPose2D>> stepTruth = in.truth;
    if (!r.complete) stepTruth.resize(std::min(stepTruth.size(), r.steps.size()));
    if (!stepTruth.empty() &&
        (r.complete || std::any_of(stepTruth.begin(), stepTruth.end(),
                                   [](const auto& t) { return t.has_value(); })))
    {
        r.ground_truth_format = in.truthFormat;
        try
        {
            evaluate(r, stepTruth, in.alignment, in.truthHasYaw);
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(in.truthSource + ": " + e.what());
        }
        r.trueLandmarks = in.landmarks;
        for (auto& l : r.trueLandmarks)
        {
            const TPose2D p = between(r.alignment, TPose2D{l.x, l.y, 0});
            l.x = p.x, l.y = p.y;
        }
    }
    if (!r.trueLandmarks.empty())
    {
        std::vector<Vector2> est, truth;
        for (const auto& l : r.landmarks) est.push_back(l.mean);
        for (const auto& l : r.trueLandmarks) truth.emplace_back(l.x, l.y);
        const LandmarkMatching m = matchLandmarks(est, truth, config.run.landmark_gate);
        r.landmark_rmse_m = m.rmse_m;
        r.landmarks_matched = m.pairs.size();
        r.landmarks_missed = m.missed;
        r.landmarks_spurious = m.spurious;
    }
    r.map_fit_rmse_m = kNaN;
    const auto& reference = r.trueLandmarks.empty() ? in.reference : r.trueLandmarks;
    r.referenceLandmarks = in.reference;
    if (!reference.empty())
    {
        std::vector<Vector2> est, truth;
        for (const auto& l : r.landmarks) est.push_back(l.mean);
        for (const auto& l : reference) truth.emplace_back(l.x, l.y);
        const LandmarkMatching m =
            matchLandmarksFitted(est, truth, config.run.landmark_gate).matching;
        r.map_fit_rmse_m = m.rmse_m;
        r.map_fit_matched = m.pairs.size();
        r.map_fit_missed = m.missed;
        r.map_fit_spurious = m.spurious;
    }
    r.peak_memory_mib = peakMemoryMiB();
    return r;
}

SlamResult runSlam(const SlamConfig& config)
{
    return runSlam(config, loadRunInputs(config));
}

SlamResult runSlam(const SlamConfig& config, const Rawlog& rawlog,
                   const std::vector<TPose2D>& groundTruth)
{
    RunInputs in;
    in.rawlog = rawlog;
    in.truth.assign(groundTruth.begin(), groundTruth.end());
    if (!in.truth.empty()) in.truthFormat = "RobotPath";
    in.truthSource = "ground truth";
    return runSlam(config, in);
}

namespace
{
std::string num(double x)
{
    if (!std::isfinite(x)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return buf;
}
std::string quoted(const std::string& s)
{
    std::string o = "\"";
    for (char ch : s)
    {
        if (ch == '"' || ch == '\\') o += '\\';
        o += ch;
    }
    return o + "\"";
}
}  // namespace

std::string metricsJson(const SlamResult& r)
{
    using mrpt::typemeta::TEnumType;
    const std::vector<std::pair<std::string, std::string>> kv = {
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
        {"estimate", quoted(TEnumType<PoseEstimate>::value2name(r.config.run.estimate))},
        {"use_landmark_ids", r.config.slam.use_landmark_ids ? "true" : "false"},
        {"steps", std::to_string(r.steps.size())},
        {"complete", r.complete ? "true" : "false"},
        {"position_rmse_m", num(r.position_rmse_m)},
        {"mean_position_error_m", num(r.mean_position_error_m)},
        {"max_position_error_m", num(r.max_position_error_m)},
        {"final_position_error_m", num(r.final_position_error_m)},
        {"yaw_rmse_deg", num(r.yaw_rmse_deg)},
        {"odometry_position_rmse_m", num(r.odometry_position_rmse_m)},
        {"landmarks_estimated", std::to_string(r.landmarks.size())},
        {"mean_particles", num(r.mean_particles)},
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
        {"landmark_rmse_m", num(r.landmark_rmse_m)},
        {"landmarks_matched", std::to_string(r.landmarks_matched)},
        {"landmarks_missed", std::to_string(r.landmarks_missed)},
        {"landmarks_spurious", std::to_string(r.landmarks_spurious)},
        {"map_fit_rmse_m", num(r.map_fit_rmse_m)},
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
    };
    std::string out = "{\n";
    for (size_t i = 0; i < kv.size(); i++)
        out +=
            "  " + quoted(kv[i].first) + ": " + kv[i].second + (i + 1 < kv.size() ? ",\n" : "\n");
    return out + "}\n";
}

void writeRunOutputs(const SlamResult& r, const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir))
        throw std::runtime_error(dir + ": cannot create output directory");
    const auto open = [&](const std::string& name)
    {
        std::ofstream f(dir + "/" + name);
        if (!f) throw std::runtime_error(dir + "/" + name + ": cannot write");
        return f;
    };
    char buf[256];
    {
        auto f = open("trajectory.tum");
        f << "# t x y z qx qy qz qw (TUM); estimate of each step\n";
        for (const auto& s : r.steps)
        {
            std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f 0 0 0 %.9f %.9f\n", s.time, s.pose.x,
                          s.pose.y, std::sin(0.5 * s.pose.phi), std::cos(0.5 * s.pose.phi));
            f << buf;
        }
    }
    {
        auto f = open("landmarks.txt");
        f << "% x y cov_xx cov_xy cov_yy   (best particle's map, [m] and [m^2])\n";
        for (const auto& lm : r.landmarks)
        {
            std::snprintf(buf, sizeof(buf), "%.9f %.9f %.9g %.9g %.9g\n", lm.mean[0], lm.mean[1],
                          lm.cov(0, 0), lm.cov(0, 1), lm.cov(1, 1));
            f << buf;
        }
    }
    {
        auto f = open("steps.csv");
        f << "step,time_s,particles,ess,landmarks,cpu_s,x,y,yaw_rad,position_error_m,std_x_m,"
             "std_y_m,std_yaw_deg,closures_detected,closures_accepted,closure_jump_m,"
             "landmarks_moved,landmarks_merged\n";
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
            f << buf << "\n";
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
