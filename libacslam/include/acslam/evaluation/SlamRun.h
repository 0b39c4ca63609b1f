// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamRun.h
 * @brief One SLAM run as a library call: INI in, per-step records and metrics out, and the
 * writer of the run's output directory. acslam-cli and the tests both drive it.
 */
#pragma once

#include <acslam/data/GroundTruth.h>
#include <acslam/data/RawlogReader.h>
#include <acslam/evaluation/MrptBaselines.h>
#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/config/CConfigFileBase.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace acslam
{
/** What a run runs. */
enum class Method
{
    FastSLAM,   //!< acslam's particle filter, algorithm from [FastSLAM] algorithm
    MRPT_EKF,   //!< MRPT's CRangeBearingKFSLAM2D, options from [MRPT_EKF]
    MRPT_RBPF,  //!< MRPT's grid-map CMetricMapBuilderRBPF on the laser, options [MRPT_RBPF]
    /** The floor (evaluation/Floor.h): the smoother over the whole rawlog with its true landmark
     * IDs, under the [FastSLAM] motion and sensor options: the best estimate the data allows. */
    FLOOR
};

/** Options of a run, INI section [SLAM_App]. Relative paths are resolved against the INI
 * file's directory (`baseDir`). */
struct SlamRunOptions : public mrpt::config::CLoadableOptions
{
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s) override;
    void saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const override;
    /** Every key's range and the rules between keys, as loading checks them (section `s`). */
    void validate(const std::string& s = "SLAM_App") const;

    std::string rawlog;        //!< input rawlog
    std::string ground_truth;  //!< robot path, per step or timestamped (optional)
    GroundTruthFormat ground_truth_format = GroundTruthFormat::Auto;
    GroundTruthAlignment ground_truth_alignment = GroundTruthAlignment::None;
    double ground_truth_max_gap = 1.0;  //!< [s] TUM: no truth between samples further apart
    double landmark_gate = 1.0;  //!< [m] an estimate farther from every true landmark is spurious
    bool ground_truth_has_yaw = true;    //!< false: position only (GPS)
    std::string ground_truth_landmarks;  //!< true landmarks (optional), ground truth's frame
    /** Landmarks of a reference solution (optional, e.g. Victoria Park's iSAM2 map; x y [ID]
     * rows), in the filter's frame: the map is compared with them only after an SE(2) fit (the
     * map_fit metrics). Not with ground_truth_landmarks. */
    std::string reference_landmarks;
    /** Landmarks every particle starts with (optional; x y z type 0 0 ID, the filter's frame:
     * that of the first step), for localization in a known map. */
    std::string initial_map;
    double initial_map_std = 0.01;     //!< [m] position sigma of each initial_map landmark
    uint32_t random_seed = 1;          //!< seed of the filter's random stream
    Method method = Method::FastSLAM;  //!< what runs
    PoseEstimate estimate = PoseEstimate::Auto;
};

/** Everything one run was configured with. */
struct SlamConfig
{
    /** Defaults: 20 particles, systematic resampling, adaptiveSampleSize = true. */
    SlamConfig();

    SlamRunOptions run;
    mrpt::bayes::CParticleFilter::TParticleFilterOptions pf;
    FastSlamPdf::TOptions slam;
    EkfSlamOptions ekf;
    RbpfSlamOptions rbpf;  //!< random_seed is taken from run.random_seed

    /** The method's name: the [FastSLAM] algorithm, MRPT_EKF, MRPT_RBPF or FLOOR. */
    std::string methodName() const;

    /** Loads [SLAM_App], [PF_options], [FastSLAM], [MRPT_EKF] and [MRPT_RBPF] from `ini`, resolving
     * relative paths against `baseDir`. A key in one of these sections that none of them knows is
     * an error.
     */
    static SlamConfig fromIni(const mrpt::config::CConfigFileBase& ini,
                              const std::string& baseDir = ".");
    /** Checks every section's keys and the rules between them (std::invalid_argument with the
     * message the INI would get); fromIni() and runSlam() call it, so a config built in code
     * fails before the run starts. */
    void validate() const;
    /** run.estimate with Auto resolved for slam.preset. */
    PoseEstimate effectiveEstimate() const { return resolveEstimate(run.estimate, slam.preset); }
    /** Writes all five sections, every key commented with its meaning and units. */
    void saveToIni(mrpt::config::CConfigFileBase& ini) const;
};

/** What one step of a run reports. */
struct StepRecord
{
    double time = 0;                  //!< timestamp [s], or the step index when the rawlog has none
    TPose2D pose;                     //!< estimate (see PoseEstimate)
    size_t particles = 0;             //!< particle count during the step
    double ess = 0;                   //!< effective sample size after weighting (eq. 9)
    size_t landmarks = 0;             //!< landmarks in the best particle
    double cpu_s = 0;                 //!< filter CPU time of the step [s]
    std::optional<Matrix3> pose_cov;  //!< the estimate's covariance, where the method has one
    std::optional<double> position_error_m;  //!< vs ground truth
    std::optional<double> yaw_error_rad;
    std::optional<double> nees;  //!< pose NEES (with yaw) or position NEES (without)
    /** Depth of the particles' most recent common ancestor [steps] (see
     * FastSlamPdf::commonAncestorDepth()); empty: not a particle filter. */
    std::optional<size_t> ancestor_depth;
    /** The exponent of the step's likelihoods in the weights (powFactor, or less with
     * flattening_ess_floor); empty: not a particle filter. */
    std::optional<double> weight_exponent;
    ClosureStats closures;  //!< the step's loop closures, over its particles
};

/** Result of a run. */
struct SlamResult
{
    SlamConfig config;
    std::string layout;
    std::vector<StepRecord> steps;
    std::vector<Landmark> landmarks;  //!< best particle's map after the last step
    /** Truth at each step in the estimates' frame (after alignment); empty if none given,
     * nothing at steps without truth. */
    std::vector<std::optional<TPose2D>> groundTruth;
    std::string ground_truth_format;          //!< RobotPath | TUM (resolved), or empty
    size_t evaluated_steps = 0;               //!< steps with truth
    TPose2D alignment{0, 0, 0};               //!< SE2: estimate frame -> truth frame
    std::vector<TrueLandmark> trueLandmarks;  //!< in the estimates' frame; empty if none given
    std::vector<TPose2D> odometryPath;        //!< dead reckoning from the odometry means

    // Metrics (NaN where ground truth is missing)
    double position_rmse_m = 0, mean_position_error_m = 0, max_position_error_m = 0;
    double final_position_error_m = 0, yaw_rmse_deg = 0, odometry_position_rmse_m = 0;
    double mean_particles = 0, filter_cpu_s = 0;
    size_t min_particles = 0, max_particles = 0;
    double mean_nees = 0;  //!< over the steps with truth and a covariance; NaN: none
    /** Honesty of the stated uncertainty, over the steps with truth and a covariance (NaN:
     * none): the share of steps whose true position lies inside the estimate's 95 % ellipse
     * (position NEES of the 2x2 block <= 5.991, the chi-square 2-dof 95 % quantile; a
     * consistent filter gives 0.95), and the median of the position error over
     * sqrt(std_x^2 + std_y^2) (a consistent filter with equal axes gives sqrt(ln 2) = 0.83). */
    double position_coverage_95 = 0, median_error_over_std = 0;
    double landmark_rmse_m = 0;  //!< after matching estimated to true landmarks; NaN: none
    size_t landmarks_matched = 0, landmarks_missed = 0, landmarks_spurious = 0;
    /** The map against the true (or reference) landmarks after an SE(2) fit of the map
     * (matchLandmarksFitted()): its shape, whatever the error of the path it was built from. */
    double map_fit_rmse_m = 0;  //!< NaN: no landmarks to compare with, or none matched
    size_t map_fit_matched = 0, map_fit_missed = 0, map_fit_spurious = 0;
    /** Reference landmarks (reference_landmarks), in the estimates' frame; empty if none. */
    std::vector<TrueLandmark> referenceLandmarks;
    double peak_memory_mib = 0;  //!< of the whole process after the run
    /** Measurements skipped as invalid: removed when the rawlog was read, plus those the
     * filter rejected under its overridden sensor limits. */
    size_t invalid_measurements = 0;
    size_t underflow_steps = 0;  //!< steps where every particle's likelihood underflowed
    /** Known-ID measurements beyond the gate (not applied), per particle on average. */
    double outlier_measurements = 0;
    /** FastSlamPdf::meanNis(): about 2 when the filter's innovation covariance is right. */
    double mean_nis = std::numeric_limits<double>::quiet_NaN();
    ClosureStats closures;                //!< every step's loop closures, over the particles
    std::vector<TPose2D> finalParticles;  //!< particle poses after the last step (filters)
    std::string note;                     //!< e.g. "odometry only" (MRPT's RBPF without laser)
    /** false: stopped early (a StepObserver said so, e.g. on SIGINT): `steps` covers the first
     * steps of the rawlog only, and the metrics those. */
    bool complete = true;
};

/** acslam's filter as `config` sets it up: the PDF with [PF_options] sampleSize particles,
 * the [FastSLAM] options and [SLAM_App] random_seed, and MRPT's particle filter that runs it
 * with the [PF_options] (logging errors only). */
struct ConfiguredFilter
{
    explicit ConfiguredFilter(const SlamConfig& config);
    /** One step of the filter and what it reports: [SLAM_App] estimate's pose with its
     * covariance (FastSlamPdf::estimate()), the particle count, ESS, landmarks, loop closures
     * and the step's CPU time (the thread's; with num_threads > 1 the process's). `time` is
     * left to the caller. */
    StepRecord step(const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf);

    FastSlamPdf pdf;
    mrpt::bayes::CParticleFilter pf;
    PoseEstimate estimate;  //!< [SLAM_App] estimate (Auto: resolved by the PDF)
    bool processCpu;        //!< num_threads > 1: a step's CPU is the process's
};

/** What a run reads, loaded once (a comparison runs many seeds on it). */
struct RunInputs
{
    Rawlog rawlog;
    /** Truth at each step in the truth's frame (relative to the first step's true pose unless
     * `alignment` is SE2); empty: none; nothing at steps without truth. */
    std::vector<std::optional<TPose2D>> truth;
    std::string truthFormat;              //!< RobotPath | TUM
    std::vector<TrueLandmark> landmarks;  //!< true landmarks in the truth's frame, or empty
    std::vector<TrueLandmark> reference;  //!< reference landmarks, the estimates' frame, or empty
    GroundTruthAlignment alignment = GroundTruthAlignment::None;
    bool truthHasYaw = true;
    std::string truthSource;  //!< names the truth in error messages
};

/** What a StepViewer sees after each step of runSlam(): the step, the records so far and
 * acslam's filter, valid only during the call. Nothing is copied for it: a viewer reads what it
 * draws (e.g. mapFigureOf(const StepView&, ...) in RunMap.h), and costs nothing when absent. */
struct StepView
{
    size_t done = 0;   //!< steps done; the step just done is done - 1
    size_t total = 0;  //!< steps in the rawlog
    /** One record per step done: estimates, particle counts, ESS (no errors yet: those come
     * from evaluate() after the run). */
    const std::vector<StepRecord>* records = nullptr;
    /** acslam's filter after the step (its particles and their maps); null for MRPT's
     * methods, which report no state while they run. */
    const FastSlamPdf* pdf = nullptr;
};

/** Called after each step with its StepView; returning false stops the run there, as a
 * StepObserver does. */
using StepViewer = std::function<bool(const StepView& view)>;

/** Loads the configured rawlog, ground truth and true landmarks. Throws naming the file. */
RunInputs loadRunInputs(const SlamConfig& config);

/** A simulated dataset as run inputs, without files (truth: its true path and landmarks).
 * Invalid measurements are removed from the dataset's (shared) observations and counted, as
 * readRawlog() does. */
RunInputs runInputsOf(const Dataset& dataset, const std::string& name);

/** Runs the configured method over loaded inputs and evaluates it against their truth.
 * `onStep` is called after each step, then `onView` (acslam's filters only: MRPT's methods
 * call only `onStep`); when either returns false the run stops there (after at least one
 * step) and is evaluated over the steps done, with `complete` false. */
SlamResult runSlam(const SlamConfig& config, const RunInputs& inputs,
                   const StepObserver& onStep = {}, const StepViewer& onView = {});

/** Runs the configured algorithm over the configured rawlog. Throws std::runtime_error or
 * std::invalid_argument with a message naming the file, entry or key on bad input. */
SlamResult runSlam(const SlamConfig& config);

/** Runs over an already loaded rawlog (ground truth one pose per step, already relative to
 * the first, or empty). */
SlamResult runSlam(const SlamConfig& config, const Rawlog& rawlog,
                   const std::vector<TPose2D>& groundTruth);

/** Fills the error metrics of `r` (and its groundTruth, evaluated_steps, alignment) against
 * `truth`, one entry per step in the truth's frame (nothing: not evaluated). With
 * GroundTruthAlignment::None the truth must already be in the filter's frame; with SE2 the
 * estimated path (and, separately, the odometry path) is fitted onto it first. Without yaw,
 * yaw metrics are NaN. */
void evaluate(SlamResult& r, const std::vector<std::optional<TPose2D>>& truth,
              GroundTruthAlignment alignment, bool hasYaw);

/** Fills the map metrics of `r` after evaluate(): r.trueLandmarks (the inputs' true landmarks
 * moved into the estimates' frame by r.alignment; none when no step was evaluated),
 * landmark_rmse_m and its counts against them, the map_fit ones against them or, where there
 * are none, against the inputs' reference landmarks (pairs within r.config.run.landmark_gate),
 * and r.referenceLandmarks. */
void evaluateMap(SlamResult& r, const RunInputs& inputs);

/** A step's time [s]: its timestamp, or its index `k` when the rawlog has none. */
double stepTime(const Step& step, size_t k);

/** Writes trajectory.tum, landmarks.txt, steps.csv, metrics.json and config.ini into `dir`
 * (created if missing). */
void writeRunOutputs(const SlamResult& result, const std::string& dir);

/** The metrics as a one-level JSON object. */
std::string metricsJson(const SlamResult& result);

/** Dead-reckoning path of a rawlog: the odometry means composed from (0, 0, 0). */
std::vector<TPose2D> odometryPath(const Rawlog& rawlog);

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::Method)
MRPT_FILL_ENUM_CUSTOM_NAME(Method::FastSLAM, "FastSLAM");
MRPT_FILL_ENUM_CUSTOM_NAME(Method::MRPT_EKF, "MRPT_EKF");
MRPT_FILL_ENUM_CUSTOM_NAME(Method::MRPT_RBPF, "MRPT_RBPF");
MRPT_FILL_ENUM_CUSTOM_NAME(Method::FLOOR, "FLOOR");
MRPT_ENUM_TYPE_END()
