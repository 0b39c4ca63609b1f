// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamOptions.cpp
 * @brief INI loading, validation and self-documenting saving of FastSlamOptions.
 */
#include <acslam/filter/FastSlamOptions.h>

#include "detail/ini.h"

namespace acslam
{
namespace
{
using O = FastSlamOptions;
using detail::degreesOption;
using detail::option;

using detail::atLeastOne;
using detail::nonNegative;
using detail::positive;

/** A member of the loop-closure options, as option() takes it. */
template <typename T>
auto closure(T LoopClosureOptions::*member)
{
    return [member](auto& o) -> auto&
    {
        return o.closure.*member;
    };
}

/** Every [FastSLAM] key but the motion model's, in the order they are written. */
const std::vector<detail::Option<O>>& declarations()
{
    static const std::vector<detail::Option<O>> all = []
    {
        auto preset = option<O>(
            "preset", &O::preset,
            "None | Paper (ACSLAM as the paper has it: resampling_schedule = EveryStep, "
            "resampling_selection = Tournament, loop_closure = None, drift_covariance = false, "
            "and [SLAM_App] estimate Auto = BestParticle) | Adaptive (the best adaptive "
            "configuration "
            "measured: count_rule = Ess, 10..20, WhenEssLow, Proportional) | Kld "
            "(KLD-sampling: epsilon 0.2, bins 0.2 m x 5 deg, 5..50); applied first, the keys "
            "below override it");
        preset.read = [](O&, const mrpt::config::CConfigFileBase&, const std::string&) {};
        return std::vector<detail::Option<O>>{
            option<O>("algorithm", &O::algorithm, "FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM"),
            option<O>("use_landmark_ids", &O::use_landmark_ids,
                      "true: associate by the observations' landmarkID (known association)"),
            option<O>("association_threshold_type", &O::association_threshold_type,
                      "Mahalanobis: threshold is a distance [sigma] | LogLikelihood: threshold "
                      "is a log-likelihood [nats] (eq. 3, range in m, bearing in rad)"),
            option<O>("association_threshold", &O::association_threshold,
                      "a measurement joins its most likely landmark if within it, else starts a "
                      "new one"),
            option<O>("new_landmark_threshold", &O::new_landmark_threshold,
                      "unknown IDs: a measurement no landmark accepts starts a new one only if "
                      "its nearest is beyond this Mahalanobis distance, else it is not applied "
                      "[sigma]; <= association_threshold: always",
                      nonNegative, "must be >= 0"),
            option<O>("exclusive_association", &O::exclusive_association,
                      "unknown IDs: associate a scan's measurements jointly (most likely pair "
                      "first), no landmark taking two of them; false: each on its own"),
            option<O>("known_id_gate", &O::known_id_gate,
                      "known IDs: an innovation beyond this Mahalanobis distance is an outlier, "
                      "weighed but not applied [sigma]; 0: no gate",
                      nonNegative, "must be >= 0 (0: no gate)"),
            option<O>("visibility_margin_sigma", &O::visibility_margin_sigma,
                      "CESLAM/ACSLAM: skip landmarks predicted out of range or view by more "
                      "than this [sigma]",
                      nonNegative, "must be >= 0"),
            option<O>("corrected_pose", &O::corrected_pose,
                      "CESLAM/ACSLAM: Mean (take the corrected mean of eq. 5) | Sample (draw "
                      "from it)"),
            option<O>("pose_uncertainty_in_association", &O::pose_uncertainty_in_association,
                      "CESLAM/ACSLAM: true: S = H_x Sigma_x H_x^T + H_m P H_m^T + R for "
                      "association and weight; false: eq. 4 as printed (no pose term)"),
            option<O>("carry_pose_covariance", &O::carry_pose_covariance,
                      "CESLAM/ACSLAM: true: a step's pose prior adds the last step's eq. 5 "
                      "covariance (moved by the odometry); false: the motion's covariance alone "
                      "(the paper)"),
            preset,
            option<O>("drift_covariance", &O::drift_covariance,
                      "true: each particle keeps a drift covariance (grown by the motion, reset "
                      "by the best-anchored landmark it re-observes) that the reported pose "
                      "covariance adds; the estimates are unchanged"),
            option<O>(
                "flattening_ess_floor", &O::flattening_ess_floor,
                "adaptive likelihood flattening: each step's likelihoods are raised to the largest "
                "exponent "
                "(at most [PF_options] powFactor) that keeps the step's conditional ESS at least "
                "this share of the particle count; 0: the exponent is powFactor",
                [](double v) { return v >= 0 && v < 1; }, "must be in [0, 1)"),
            option<O>("resampling_schedule", &O::resampling_schedule,
                      "WhenEssLow (resample when ESS < [PF_options] BETA * M) | EveryStep "
                      "(after every step with measurements, as the paper's ACSLAM)"),
            option<O>("resampling_selection", &O::resampling_selection,
                      "Proportional ([PF_options] resamplingMethod) | Tournament (the heaviest "
                      "of tournament_size drawn particles, as the paper's ACSLAM)"),
            option<O>("count_rule", &O::count_rule,
                      "the next generation's particle count, at each resampling: Auto (ACSLAM: "
                      "Ess, others: Fixed) | Fixed ([PF_options] sampleSize) | Ess (ACSLAM's "
                      "rule) | Kld (KLD-sampling, Fox 2003)"),
            option<O>("min_particles", &O::min_particles, "Ess, Kld: fewest particles", atLeastOne,
                      "must be >= 1"),
            option<O>("max_particles", &O::max_particles, "Ess, Kld: most particles"),
            option<O>(
                "kld_epsilon", &O::kld_epsilon, "Kld: bound on the KL distance",
                [](double v) { return v > 0 && v < 1; }, "must be in (0, 1)"),
            option<O>(
                "kld_z", &O::kld_z, "Kld: upper 1 - delta normal quantile (2.326: delta 0.01)",
                [](double v) { return v > 0 && v < 10; }, "must be in (0, 10)"),
            option<O>("kld_bin_xy", &O::kld_bin_xy, "Kld: histogram bin in x and y [m]", positive,
                      "must be > 0"),
            degreesOption<O>("kld_bin_yaw_deg", &O::kld_bin_yaw,
                             "Kld: histogram bin in heading [deg]", positive, "must be > 0"),
            option<O>("tournament_size", &O::tournament_size,
                      "Tournament: particles per tournament (k); the heaviest of k wins",
                      atLeastOne, "must be >= 1"),
            option<O>(
                "num_threads", &O::num_threads,
                "0: one thread, one random stream (earlier versions' results); N >= 1: N "
                "threads, a stream per particle, same results for every N",
                [](unsigned v) { return v <= 256; }, "must be at most 256"),
            option<O>("landmark_existence", &O::landmark_existence,
                      "true: score each landmark (log-odds), prune those that fall below "
                      "existence_prune_below; needs use_landmark_ids = false"),
            option<O>("existence_hit", &O::existence_hit,
                      "score of a new landmark, added each time it is associated", positive,
                      "must be > 0"),
            option<O>("existence_miss", &O::existence_miss,
                      "subtracted each step it is well inside the sensor's range and view but "
                      "not seen",
                      positive, "must be > 0"),
            option<O>("existence_max", &O::existence_max, "the score's cap"),
            option<O>("existence_prune_below", &O::existence_prune_below,
                      "a landmark whose score falls below this is removed"),
            option<O>("occluder_radius", &O::occluder_radius,
                      "landmark_existence: radius of each landmark as an object that hides "
                      "those behind it (no negative evidence for them) [m]; 0: none hidden",
                      nonNegative, "must be >= 0"),
            option<O>(
                "tentative_hits", &O::tentative_hits,
                "a new landmark counts in weights and poses once associated this many "
                "times within tentative_window steps, and is removed if not; 0: no "
                "tentative landmarks; needs use_landmark_ids = false",
                [](unsigned v) { return v <= 1000; }, "must be at most 1000"),
            option<O>("tentative_window", &O::tentative_window,
                      "steps a tentative landmark has to be confirmed", atLeastOne, "must be >= 1"),
            option<O>("loop_closure", closure(&LoopClosureOptions::mode),
                      "None | Relocate (a joint match of the recent measurements with landmarks "
                      "last seen long ago, under the drift the path allows, moves the pose) | "
                      "CorrectMap (and relaxes the path since the loop began with the landmarks "
                      "mapped on it, merging those that then coincide with old ones)"),
            option<O>("closure_min_pairs", closure(&LoopClosureOptions::min_pairs),
                      "pairings of old landmarks a joint match needs to close a loop", atLeastOne,
                      "must be >= 1"),
            option<O>(
                "closure_window", closure(&LoopClosureOptions::window),
                "steps of measurements matched jointly (1: this step's), each from its pose",
                [](unsigned v) { return v >= 1 && v <= 1000; }, "must be in [1, 1000]"),
            option<O>("closure_max_jump", closure(&LoopClosureOptions::max_jump),
                      "largest correction a closure can make: old landmarks are looked for "
                      "within this distance of the measurements' reach [m]",
                      positive, "must be > 0"),
            degreesOption<O>(
                "closure_max_turn_deg", closure(&LoopClosureOptions::max_turn),
                "largest heading correction a closure can make [deg]; with closure_max_jump "
                "it caps the drift allowed at a third of each",
                [](double v) { return v > 0 && v <= 180; }, "must be in (0, 180]"),
            option<O>("closure_min_travel", closure(&LoopClosureOptions::min_travel),
                      "a landmark is old only once the robot has driven this far since it last "
                      "saw it [m]; 0: twice the sensor's maximum range",
                      nonNegative, "must be >= 0"),
            option<O>("closure_drift_ratio", closure(&LoopClosureOptions::drift_ratio),
                      "a landmark is old (searched in the drift gate) when the drift since it "
                      "was last seen widens its innovation covariance by more than this factor",
                      positive, "must be > 0"),
            option<O>(
                "closure_joint_probability", closure(&LoopClosureOptions::joint_probability),
                "chi-square quantile of the joint test and of the correction's significance",
                [](double v) { return v > 0 && v < 1; }, "must be in (0, 1)"),
            option<O>("closure_max_chance", closure(&LoopClosureOptions::max_chance),
                      "a match is applied only if chance alone would give fewer matches as "
                      "large as it (in its gates, among the old landmarks around) than this",
                      positive, "must be > 0"),
            option<O>("closure_max_nodes", closure(&LoopClosureOptions::max_nodes),
                      "joint-search nodes per particle and step", atLeastOne, "must be >= 1"),
            option<O>("closure_merge_sigma", closure(&LoopClosureOptions::merge_sigma),
                      "CorrectMap: a moved landmark merges with an old one within this "
                      "Mahalanobis distance [sigma]; 0: no merging",
                      nonNegative, "must be >= 0"),
            option<O>("closure_inflate", closure(&LoopClosureOptions::inflate),
                      "CorrectMap: a moved landmark's covariance grows by what the correction "
                      "leaves uncertain about the pose it was created from"),
            option<O>("closure_drift_noise", closure(&LoopClosureOptions::drift_noise),
                      "the per-step noise whose sum bounds the drift since a landmark was last "
                      "seen: Motion (the odometry's) | Posterior (the pose's uncertainty after "
                      "each step's measurements)"),
            option<O>("closure_relax", closure(&LoopClosureOptions::relax),
                      "CorrectMap: Chain (the linear smoother of the odometry chain) | Split "
                      "(the heading correction spread by heading noise, then the position by "
                      "position noise)"),
            option<O>("closure_relax_noise", closure(&LoopClosureOptions::relax_noise),
                      "CorrectMap: the per-step noise the correction is spread by: Motion (the "
                      "odometry's) | Posterior (the pose's uncertainty after each step's "
                      "measurements)"),
            option<O>("closure_path_window", closure(&LoopClosureOptions::path_window),
                      "steps of path each particle keeps (longer loops are relaxed from its "
                      "start); 0: all"),
            option<O>("likelihood_dof", &O::likelihood_dof,
                      "degrees of freedom of the Student-t likelihood of each associated "
                      "measurement (heavy tails: an outlier cannot erase a particle); 0: "
                      "Gaussian (eq. 3)",
                      nonNegative, "must be >= 0 (0: Gaussian)"),
            option<O>("std_range", &O::std_range,
                      "range noise, 1-sigma [m]; 0: from each observation", nonNegative,
                      "must be >= 0"),
            option<O>("std_range_per_m", &O::std_range_per_m,
                      "growth of the range sigma with range [m/m]: sigma_r = std_range (or the "
                      "observation's) + std_range_per_m * r; 0: constant (or per-measurement "
                      "covariance)",
                      nonNegative, "must be >= 0"),
            degreesOption<O>("std_bearing_deg", &O::std_bearing,
                             "bearing noise, 1-sigma [deg]; 0: from each observation", nonNegative,
                             "must be >= 0"),
            option<O>("min_range", &O::min_range, "[m]; negative: from each observation"),
            option<O>("max_range", &O::max_range,
                      "[m]; 0: from each observation (0 there: unlimited)", nonNegative,
                      "must be >= 0"),
            degreesOption<O>(
                "field_of_view_deg", &O::field_of_view, "[deg]; 0: from each observation",
                [](double v) { return v >= 0 && v <= 360; }, "must be in [0, 360]"),
            option<O>("sensor_pose_from_rawlog", &O::sensor_pose_from_rawlog,
                      "true: sensorLocationOnRobot of each observation; false: "
                      "sensor_x/y/yaw_deg"),
            option<O>(
                "sensor_x", [](auto& o) -> auto& { return o.sensor_pose.x; },
                "sensor position on the robot [m]"),
            option<O>(
                "sensor_y", [](auto& o) -> auto& { return o.sensor_pose.y; }, "[m]"),
            degreesOption<O>(
                "sensor_yaw_deg", [](auto& o) -> auto& { return o.sensor_pose.phi; }, "[deg]"),
        };
    }();
    return all;
}
}  // namespace

void FastSlamOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                         const std::string& s)
{
    using namespace detail;
    applyPreset(readEnum(c, s, "preset", preset));  // first: the other keys override it
    readAll(declarations(), *this, c, s);
    motion.loadFromConfigFile(c, s);
    validate(s);
}

void FastSlamOptions::validate(const std::string& s) const
{
    using namespace detail;
    checkAll(declarations(), *this, s);
    motion.validate(s);
    // What one key's own range cannot say:
    if (association_threshold_type == ThresholdType::Mahalanobis)
        requireKey(association_threshold > 0, s, "association_threshold", association_threshold,
                   "must be > 0 (a Mahalanobis distance)");
    requireKey(max_particles >= min_particles, s, "max_particles", max_particles,
               "must be >= min_particles");
    requireKey(!(landmark_existence && use_landmark_ids), s, "landmark_existence",
               landmark_existence,
               "needs use_landmark_ids = false (known landmarks are not pruned)");
    requireKey(existence_max >= existence_hit, s, "existence_max", existence_max,
               "must be >= existence_hit");
    requireKey(existence_prune_below < existence_hit, s, "existence_prune_below",
               existence_prune_below, "must be < existence_hit (else every landmark is pruned)");
    requireKey(!(tentative_hits > 0 && use_landmark_ids), s, "tentative_hits", tentative_hits,
               "needs use_landmark_ids = false (known landmarks are confirmed)");
}

void FastSlamOptions::applyPreset(Preset p)
{
    preset = p;
    if (p == Preset::Paper)
    {
        resampling_schedule = ResamplingSchedule::EveryStep;
        resampling_selection = ResamplingSelection::Tournament;
        closure.mode = LoopClosureMode::None;
        drift_covariance = false;
    }
    if (p != Preset::Adaptive && p != Preset::Kld) return;
    resampling_schedule = ResamplingSchedule::WhenEssLow;
    resampling_selection = ResamplingSelection::Proportional;
    if (p == Preset::Adaptive)
    {
        count_rule = CountRule::Ess;
        min_particles = 10;
        max_particles = 20;
        return;
    }
    count_rule = CountRule::Kld;
    kld_epsilon = 0.2;
    kld_bin_xy = 0.2;
    kld_bin_yaw = mrpt::DEG2RAD(5.0);
    min_particles = 5;
    max_particles = 50;
}

void FastSlamOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const
{
    detail::writeAll(declarations(), *this, c, s);
    motion.saveToConfigFile(c, s);
}

}  // namespace acslam
