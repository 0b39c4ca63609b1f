// SPDX-License-Identifier: BSD-3-Clause
/** @file Floor.cpp
 * @brief The floor: a rawlog's steps as the smoother's factors (true associations), solved
 * from dead reckoning and from growing prefixes, the best evaluated as a run is.
 */
#include <acslam/evaluation/Floor.h>
#include <acslam/filter/Measurements.h>
#include <mrpt/obs/CSensoryFrame.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "detail/errors.h"
#include "evaluation/detail/json.h"
#include "evaluation/detail/outputs.h"

namespace acslam
{
void FloorOptions::validate() const
{
    smoother.validate();
    if (prefixes < 1) throw std::invalid_argument("floor options: prefixes must be >= 1");
}

namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/** A rawlog as the smoother's factors, in step order. Variable 0 is the pose before the first
 * step (the origin, held fixed: the filter starts there); each step that moves adds one. */
struct Factors
{
    std::vector<size_t> poseOfStep;  //!< the variable of each step's pose
    std::vector<OdometryFactor> odometry;
    std::vector<RangeBearingFactor> observations;  //!< landmarks numbered as first seen
    std::vector<int32_t> ids;                      //!< landmark index -> landmarkID
    std::vector<uint32_t> seen;                    //!< landmark index -> its measurements
    size_t withoutId = 0;
};

Factors factorsOf(const Rawlog& rawlog, FastSlamOptions options)
{
    options.use_landmark_ids = false;  // measurements without an ID are counted, not an error
    Factors f;
    std::map<int32_t, size_t> index;
    size_t pose = 0;
    for (const Step& step : rawlog.steps)
    {
        try
        {
            const MotionModel motion = motionModelOf(step.action.get(), options.motion);
            if (!motion.isStill())
            {
                f.odometry.push_back({pose, pose + 1, motion.mean(), motion.cov()});
                pose++;
            }
            f.poseOfStep.push_back(pose);
            if (!step.frame) continue;
            for (const RangeBearingMeasurement& m :
                 rangeBearingMeasurementsOf(options, *step.frame))
            {
                if (m.id < 0)
                {
                    f.withoutId++;
                    continue;
                }
                const auto [it, added] = index.emplace(m.id, f.ids.size());
                if (added) f.ids.push_back(m.id), f.seen.push_back(0);
                f.seen[it->second]++;
                f.observations.push_back({pose, it->second, m.z, m.R, m.sensor});
            }
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(step.entry) + ": " +
                                     detail::innermostMessage(e));
        }
    }
    if (f.ids.empty())
        throw std::invalid_argument(
            rawlog.path + ": no measurement has a landmark ID (" + std::to_string(f.withoutId) +
            " with landmarkID -1): the floor needs the true associations (MRCLAM imported "
            "without --hide-ids, or a simulated world)");
    return f;
}

struct Estimate
{
    std::vector<TPose2D> poses;
    std::vector<Vector2> landmarks;
};

/** The problem of the first `steps` steps, starting from `start` where it has values, from
 * the odometry means composed onto its last pose for new poses, and from the first
 * measurement for new landmarks. */
SmoothingProblem prefixProblem(const Factors& f, size_t steps, const Estimate& start)
{
    const size_t lastPose = f.poseOfStep[steps - 1];
    SmoothingProblem p;
    p.poses = start.poses;
    p.poses.resize(lastPose + 1);
    for (const OdometryFactor& o : f.odometry)
    {
        if (o.to > lastPose) break;
        p.odometry.push_back(o);
        if (o.to >= start.poses.size()) p.poses[o.to] = compose(p.poses[o.from], o.increment);
    }
    p.landmarks = start.landmarks;
    for (const RangeBearingFactor& r : f.observations)
    {
        if (r.pose > lastPose) break;
        p.observations.push_back(r);
        if (r.landmark == p.landmarks.size())  // numbered as first seen: the next one
            p.landmarks.push_back(inverseMeasurement(p.poses[r.pose], r.sensor, r.z).m);
    }
    return p;
}

/** Solves the rawlog in `parts` growing prefixes, each from the last one's result (1: the whole
 * rawlog from dead reckoning); the marginals, if asked for, on the last solve only. */
std::pair<SmoothingResult, FloorStart> solveGrowing(const Factors& f, size_t parts,
                                                    const SmootherOptions& options)
{
    const size_t n = f.poseOfStep.size();
    FloorStart s;
    s.name = parts == 1 ? "dead reckoning" : "prefixes";
    Estimate e{{TPose2D{0, 0, 0}}, {}};
    SmoothingResult r;
    size_t done = 0;
    for (size_t p = 1; p <= parts; p++)
    {
        const size_t steps = (n * p + parts - 1) / parts;
        if (steps == done) continue;
        done = steps;
        SmootherOptions o = options;
        o.landmark_covariances = options.landmark_covariances && steps == n;
        r = smooth(prefixProblem(f, steps, e), o);
        s.solves++, s.iterations += r.iterations, s.cpu_s += r.cpu_s;
        e = {r.poses, r.landmarks};
    }
    s.final_cost = r.final_cost;
    s.converged = r.converged;
    return {r, s};
}

/** A solve as a run: its path at every step and its map, evaluated against the inputs' truth
 * as runSlam() evaluates a filter. */
SlamResult runOf(const SlamConfig& config, const RunInputs& in, const Factors& f,
                 const SmoothingResult& s)
{
    SlamResult r;
    r.config = config;
    r.layout = toString(in.rawlog.layout);
    r.odometryPath = odometryPath(in.rawlog);
    for (size_t k = 0; k < in.rawlog.steps.size(); k++)
    {
        StepRecord rec;
        rec.time = stepTime(in.rawlog.steps[k], k);
        rec.pose = s.poses[f.poseOfStep[k]];
        rec.landmarks = f.ids.size();
        rec.particles = 1;
        r.steps.push_back(rec);
    }
    for (size_t j = 0; j < f.ids.size(); j++)
    {
        Landmark l;
        l.mean = s.landmarks[j];
        if (!s.landmark_covariances.empty()) l.cov = s.landmark_covariances[j];
        l.id = f.ids[j];
        l.observations = f.seen[j];
        r.landmarks.push_back(l);
    }
    r.invalid_measurements = in.rawlog.invalid_measurements;
    r.position_rmse_m = r.mean_position_error_m = r.max_position_error_m = kNaN;
    r.final_position_error_m = r.yaw_rmse_deg = r.odometry_position_rmse_m = kNaN;
    r.landmark_rmse_m = r.mean_nees = r.position_coverage_95 = r.median_error_over_std = kNaN;
    if (std::any_of(in.truth.begin(), in.truth.end(), [](const auto& t) { return t.has_value(); }))
    {
        r.ground_truth_format = in.truthFormat;
        evaluate(r, in.truth, in.alignment, in.truthHasYaw);
    }
    evaluateMap(r, in);
    return r;
}

/** The factors' whitened errors at the true poses and landmarks (in the estimates' frame, as
 * evaluate() and evaluateMap() put them into `r`). */
void errorsAtTruth(FloorResult& out, const Factors& f, const SlamResult& r, bool hasYaw)
{
    out.odometry_error_at_truth = out.sensor_error_at_truth = out.sensor_beyond_3_sigma = kNaN;
    if (!hasYaw || r.groundTruth.empty()) return;
    SmoothingProblem p;
    p.poses.assign(f.poseOfStep.back() + 1, TPose2D{kNaN, kNaN, kNaN});
    for (size_t k = r.groundTruth.size(); k-- > 0;)  // each variable: its first step's truth
        if (r.groundTruth[k]) p.poses[f.poseOfStep[k]] = *r.groundTruth[k];
    std::map<int64_t, Vector2> truth;
    for (const TrueLandmark& l : r.trueLandmarks) truth[l.id] = {l.x, l.y};
    for (int32_t id : f.ids)
        p.landmarks.push_back(truth.count(id) ? truth[id] : Vector2(kNaN, kNaN));
    p.odometry = f.odometry;
    p.observations = f.observations;
    const FactorErrors e = factorErrors(p);
    const auto meanOf = [](const std::vector<double>& v, size_t& n, double beyond, double* share)
    {
        double sum = 0;
        size_t over = 0;
        n = 0;
        for (double x : v)
            if (std::isfinite(x)) sum += x, n++, over += x > beyond;
        if (share) *share = n ? static_cast<double>(over) / static_cast<double>(n) : kNaN;
        return n ? sum / static_cast<double>(n) : kNaN;
    };
    constexpr double kChi2Dof2P9973 = 11.829;
    out.odometry_error_at_truth = meanOf(e.odometry, out.odometry_factors_at_truth, 0, nullptr);
    out.sensor_error_at_truth = meanOf(e.observations, out.sensor_factors_at_truth, kChi2Dof2P9973,
                                       &out.sensor_beyond_3_sigma);
}
}  // namespace

FloorResult runFloor(const SlamConfig& config, const RunInputs& in, const FloorOptions& options)
{
    config.validate();
    options.validate();
    const Factors f = factorsOf(in.rawlog, config.slam);
    FloorResult out;
    out.poses = f.poseOfStep.empty() ? 1 : f.poseOfStep.back() + 1;
    out.odometry_factors = f.odometry.size();
    out.range_bearing_factors = f.observations.size();
    out.measurements_without_id = f.withoutId;
    using mrpt::typemeta::TEnumType;
    out.linear_solver = TEnumType<SmootherLinearSolver>::value2name(options.smoother.linear_solver);
    out.loss = TEnumType<RobustLoss>::value2name(options.smoother.loss);

    std::vector<size_t> parts;
    if (options.starts != FloorStartKind::Prefixes) parts.push_back(1);
    if (options.starts != FloorStartKind::DeadReckoning) parts.push_back(options.prefixes);
    double best = std::numeric_limits<double>::infinity();
    for (size_t n : parts)
    {
        auto [solve, start] = solveGrowing(f, n, options.smoother);
        SlamResult r = runOf(config, in, f, solve);
        start.position_rmse_m = r.evaluated_steps > 0 ? r.position_rmse_m : kNaN;
        r.filter_cpu_s = start.cpu_s;
        out.starts.push_back(start);
        if (start.final_cost < best)
        {
            best = start.final_cost;
            out.chosen = out.starts.size() - 1;
            out.run = std::move(r);
        }
    }
    errorsAtTruth(out, f, out.run, in.truthHasYaw);
    return out;
}

std::string floorMetricsJson(const FloorResult& f)
{
    using detail::json::num;
    using detail::json::quoted;
    const SlamResult& r = f.run;
    const FloorStart& s = f.starts.at(f.chosen);
    detail::json::KeyValues kv = {
        {"rawlog", quoted(r.config.run.rawlog)},
        {"ground_truth", quoted(r.config.run.ground_truth)},
        {"steps", std::to_string(r.steps.size())},
        {"evaluated_steps", std::to_string(r.evaluated_steps)},
        {"poses", std::to_string(f.poses)},
        {"odometry_factors", std::to_string(f.odometry_factors)},
        {"range_bearing_factors", std::to_string(f.range_bearing_factors)},
        {"measurements_without_id", std::to_string(f.measurements_without_id)},
        {"linear_solver", quoted(f.linear_solver)},
        {"loss", quoted(f.loss)},
        {"start", quoted(s.name)},
        {"solves", std::to_string(s.solves)},
        {"iterations", std::to_string(s.iterations)},
        {"final_cost", num(s.final_cost)},
        {"converged", s.converged ? "true" : "false"},
        {"smoother_cpu_s", num(s.cpu_s)}};
    detail::append(kv, detail::pathErrorMetrics(r));
    detail::append(kv, detail::mapMetrics(r));
    detail::append(kv, {{"odometry_error_at_truth", num(f.odometry_error_at_truth)},
                        {"sensor_error_at_truth", num(f.sensor_error_at_truth)},
                        {"sensor_beyond_3_sigma", num(f.sensor_beyond_3_sigma)}});
    for (const FloorStart& t : f.starts)
    {
        const std::string p = t.name == "prefixes" ? "start_prefixes_" : "start_dead_reckoning_";
        kv.push_back({p + "final_cost", num(t.final_cost)});
        kv.push_back({p + "position_rmse_m", num(t.position_rmse_m)});
        kv.push_back({p + "cpu_s", num(t.cpu_s)});
    }
    return detail::json::object(kv);
}

std::string floorSummary(const FloorResult& f)
{
    const SlamResult& r = f.run;
    std::string o;
    char line[320];
    const auto add = [&](int n)
    {
        if (n > 0) o += std::string(line, std::min<size_t>(n, sizeof(line) - 1)) + "\n";
    };
    add(std::snprintf(line, sizeof(line),
                      "floor: %s, %zu steps: %zu poses, %zu landmarks, %zu odometry and %zu "
                      "range-bearing factors (%zu measurements without ID skipped); %s, %s loss",
                      r.config.run.rawlog.c_str(), r.steps.size(), f.poses, r.landmarks.size(),
                      f.odometry_factors, f.range_bearing_factors, f.measurements_without_id,
                      f.linear_solver.c_str(), f.loss.c_str()));
    for (size_t i = 0; i < f.starts.size(); i++)
    {
        const FloorStart& s = f.starts[i];
        add(std::snprintf(line, sizeof(line),
                          "  start %-14s cost %.6g, %zu iterations in %zu solve(s), %.3f s CPU, "
                          "position RMSE %.4f m%s%s",
                          (s.name + ":").c_str(), s.final_cost, s.iterations, s.solves, s.cpu_s,
                          s.position_rmse_m, s.converged ? "" : " (not converged)",
                          i == f.chosen ? "  <- lowest cost" : ""));
    }
    add(std::snprintf(line, sizeof(line),
                      "position RMSE %.4f m (mean %.4f, max %.4f, final %.4f m), yaw RMSE %.3f deg "
                      "over %zu steps; dead reckoning %.3f m",
                      r.position_rmse_m, r.mean_position_error_m, r.max_position_error_m,
                      r.final_position_error_m, r.yaw_rmse_deg, r.evaluated_steps,
                      r.odometry_position_rmse_m));
    add(std::snprintf(line, sizeof(line),
                      "landmarks: %zu, RMSE %.4f m (%zu matched, %zu missed, %zu spurious), map "
                      "fit %.4f m",
                      r.landmarks.size(), r.landmark_rmse_m, r.landmarks_matched,
                      r.landmarks_missed, r.landmarks_spurious, r.map_fit_rmse_m));
    add(std::snprintf(line, sizeof(line),
                      "whitened odometry error at the truth: %.2f per step (3 expected), over %zu "
                      "steps",
                      f.odometry_error_at_truth, f.odometry_factors_at_truth));
    add(std::snprintf(line, sizeof(line),
                      "whitened range-bearing error at the truth: %.2f per measurement (2 "
                      "expected), over %zu; %.2f %% beyond the 3-sigma chi-square bound (0.27 %% "
                      "expected)",
                      f.sensor_error_at_truth, f.sensor_factors_at_truth,
                      100 * f.sensor_beyond_3_sigma));
    return o;
}

void writeFloorOutputs(const FloorResult& f, const std::string& dir)
{
    detail::makeOutputDir(dir);
    const auto open = [&](const std::string& name) { return detail::openOutput(dir, name); };
    auto t = open("trajectory_floor.tum");
    detail::writeTum(t, "the floor's smoothed pose of each step", f.run.steps);
    char buf[256];
    auto l = open("landmarks_floor.txt");
    l << "% x y cov_xx cov_xy cov_yy observations id   (the floor's map, [m] and [m^2]; the "
         "marginal covariance with --covariances, else 0)\n";
    for (const auto& lm : f.run.landmarks)
    {
        std::snprintf(buf, sizeof(buf), "%.9f %.9f %.9g %.9g %.9g %u %d\n", lm.mean[0], lm.mean[1],
                      lm.cov(0, 0), lm.cov(0, 1), lm.cov(1, 1), lm.observations, lm.id);
        l << buf;
    }
    open("metrics.json") << floorMetricsJson(f);
}

}  // namespace acslam
