// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamRun.cpp
 * @brief One SLAM run as a library call: the inputs loaded, the method stepped over the rawlog
 * (acslam's filter or one of MRPT's), the result evaluated against ground truth. Its
 * configuration: SlamRun_config.cpp; its output files: SlamRun_outputs.cpp.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/evaluation/Floor.h>
#include <acslam/evaluation/Metrics.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "detail/cpu_time.h"
#include "detail/errors.h"
#include "detail/median.h"

namespace acslam
{
namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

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

double stepTime(const Step& step, size_t k)
{
    const double t = mrpt::Clock::toDouble(step.timestamp);
    return t > 0 ? t : static_cast<double>(k);
}

namespace
{
/** Error metrics not yet computed. */
void clearMetrics(SlamResult& r)
{
    r.position_rmse_m = r.mean_position_error_m = r.max_position_error_m = kNaN;
    r.final_position_error_m = r.yaw_rmse_deg = r.odometry_position_rmse_m = kNaN;
    r.mean_nees = r.landmark_rmse_m = kNaN;
    r.position_coverage_95 = r.median_error_over_std = kNaN;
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

ConfiguredFilter::ConfiguredFilter(const SlamConfig& config)
    : pdf(config.pf.sampleSize),
      estimate(config.run.estimate),
      processCpu(config.slam.num_threads > 1)
{
    pdf.options = config.slam;
    pdf.setSeed(config.run.random_seed);
    pf.m_options = config.pf;
    pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
}

StepRecord ConfiguredFilter::step(const mrpt::obs::CActionCollection* action,
                                  const mrpt::obs::CSensoryFrame* sf)
{
    // With worker threads the step's CPU is that of every thread of the process.
    const auto cpu = processCpu ? detail::processCpuSeconds : detail::threadCpuSeconds;
    const double t0 = cpu();
    pf.executeOn(pdf, action, sf);
    StepRecord rec;
    rec.cpu_s = cpu() - t0;
    const FilterEstimate e = pdf.estimate(estimate);
    rec.pose = e.pose;
    rec.pose_cov = e.cov;
    rec.ancestor_depth = e.ancestorDepth;
    rec.weight_exponent = e.weightExponent;
    rec.particles = pdf.particlesCount();
    rec.ess = effectiveSampleSize(pdf.logWeights());
    rec.landmarks = pdf.bestParticle().landmarks.size();
    rec.closures = pdf.lastStepClosures();
    return rec;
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
        StepRecord rec;
        try
        {
            rec = filter.step(step.action.get(), step.frame.get());
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(step.entry) + ": " +
                                     detail::innermostMessage(e));
        }
        rec.time = stepTime(step, k);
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
    size_t neesSteps = 0, covered = 0;
    std::vector<double> errorOverStd;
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
            const Matrix2 P = rec.pose_cov->topLeftCorner<2, 2>();
            const double posNees = positionNees({rec.pose.x, rec.pose.y}, {g.x, g.y}, P);
            const double nees = hasYaw ? poseNees(rec.pose, g, *rec.pose_cov) : posNees;
            if (std::isfinite(nees)) rec.nees = nees, sumNees += nees, neesSteps++;
            if (std::isfinite(posNees))
            {
                constexpr double kChi2Dof2P95 = 5.991464547107979;
                covered += posNees <= kChi2Dof2P95;
                errorOverStd.push_back(*rec.position_error_m / std::sqrt(P.trace()));
            }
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
    r.position_coverage_95 = errorOverStd.empty() ? kNaN
                                                  : static_cast<double>(covered) /
                                                        static_cast<double>(errorOverStd.size());
    r.median_error_over_std = detail::medianOf(errorOverStd);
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

void evaluateMap(SlamResult& r, const RunInputs& in)
{
    const double gate = r.config.run.landmark_gate;
    const std::vector<TrueLandmark>& referenceLandmarks = in.reference;
    r.trueLandmarks.clear();
    if (r.evaluated_steps > 0)  // the true landmarks in the estimates' frame, as the path
        for (TrueLandmark l : in.landmarks)
        {
            const TPose2D p = between(r.alignment, TPose2D{l.x, l.y, 0});
            l.x = p.x, l.y = p.y;
            r.trueLandmarks.push_back(l);
        }
    if (!r.trueLandmarks.empty())
    {
        std::vector<Vector2> est, truth;
        for (const auto& l : r.landmarks) est.push_back(l.mean);
        for (const auto& l : r.trueLandmarks) truth.emplace_back(l.x, l.y);
        const LandmarkMatching m = matchLandmarks(est, truth, gate);
        r.landmark_rmse_m = m.rmse_m;
        r.landmarks_matched = m.pairs.size();
        r.landmarks_missed = m.missed;
        r.landmarks_spurious = m.spurious;
    }
    r.map_fit_rmse_m = kNaN;
    const auto& reference = r.trueLandmarks.empty() ? referenceLandmarks : r.trueLandmarks;
    r.referenceLandmarks = referenceLandmarks;
    if (!reference.empty())
    {
        std::vector<Vector2> est, truth;
        for (const auto& l : r.landmarks) est.push_back(l.mean);
        for (const auto& l : reference) truth.emplace_back(l.x, l.y);
        const LandmarkMatching m = matchLandmarksFitted(est, truth, gate).matching;
        r.map_fit_rmse_m = m.rmse_m;
        r.map_fit_matched = m.pairs.size();
        r.map_fit_missed = m.missed;
        r.map_fit_spurious = m.spurious;
    }
}

SlamResult runSlam(const SlamConfig& config, const RunInputs& in, const StepObserver& onStep,
                   const StepViewer& onView)
{
    config.validate();
    if (config.run.method == Method::FLOOR) return runFloor(config, in).run;  // evaluated there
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
    }
    evaluateMap(r, in);
    r.peak_memory_mib = peakMemoryMiB();
    return r;
}

SlamResult runSlam(const SlamConfig& config)
{
    config.validate();  // before reading the inputs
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

}  // namespace acslam
