// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf_TOptions.cpp
 * @brief INI loading, validation and self-documenting saving of FastSlamPdf::TOptions.
 */
#include <acslam/FastSlamPdf.h>

#include "detail/ini.h"

namespace acslam
{
void FastSlamPdf::TOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                               const std::string& s)
{
    using namespace detail;
    algorithm = readEnum(c, s, "algorithm", algorithm);
    applyPreset(readEnum(c, s, "preset", preset));
    resampling_schedule = readEnum(c, s, "resampling_schedule", resampling_schedule);
    resampling_selection = readEnum(c, s, "resampling_selection", resampling_selection);
    use_landmark_ids = readBool(c, s, "use_landmark_ids", use_landmark_ids);
    association_threshold_type =
        readEnum(c, s, "association_threshold_type", association_threshold_type);
    association_threshold = readDouble(c, s, "association_threshold", association_threshold);
    visibility_margin_sigma = readDouble(c, s, "visibility_margin_sigma", visibility_margin_sigma);
    new_landmark_threshold = readDouble(c, s, "new_landmark_threshold", new_landmark_threshold);
    requireKey(new_landmark_threshold >= 0, s, "new_landmark_threshold", new_landmark_threshold,
               "must be >= 0");
    exclusive_association = readBool(c, s, "exclusive_association", exclusive_association);
    known_id_gate = readDouble(c, s, "known_id_gate", known_id_gate);
    requireKey(known_id_gate >= 0, s, "known_id_gate", known_id_gate, "must be >= 0 (0: no gate)");
    corrected_pose = readEnum(c, s, "corrected_pose", corrected_pose);
    pose_uncertainty_in_association =
        readBool(c, s, "pose_uncertainty_in_association", pose_uncertainty_in_association);
    carry_pose_covariance = readBool(c, s, "carry_pose_covariance", carry_pose_covariance);
    count_rule = readEnum(c, s, "count_rule", count_rule);
    kld_epsilon = readDouble(c, s, "kld_epsilon", kld_epsilon);
    requireKey(kld_epsilon > 0 && kld_epsilon < 1, s, "kld_epsilon", kld_epsilon,
               "must be in (0, 1)");
    kld_z = readDouble(c, s, "kld_z", kld_z);
    requireKey(kld_z > 0 && kld_z < 10, s, "kld_z", kld_z, "must be in (0, 10)");
    kld_bin_xy = readDouble(c, s, "kld_bin_xy", kld_bin_xy);
    requireKey(kld_bin_xy > 0, s, "kld_bin_xy", kld_bin_xy, "must be > 0");
    kld_bin_yaw = readDegrees(c, s, "kld_bin_yaw_deg", kld_bin_yaw);
    requireKey(kld_bin_yaw > 0, s, "kld_bin_yaw_deg", mrpt::RAD2DEG(kld_bin_yaw), "must be > 0");
    min_particles = readUnsigned(c, s, "min_particles", min_particles);
    max_particles = readUnsigned(c, s, "max_particles", max_particles);
    tournament_size = readUnsigned(c, s, "tournament_size", tournament_size);
    num_threads = readUnsigned(c, s, "num_threads", num_threads);
    requireKey(num_threads <= 256, s, "num_threads", num_threads, "must be at most 256");
    landmark_existence = readBool(c, s, "landmark_existence", landmark_existence);
    existence_hit = readDouble(c, s, "existence_hit", existence_hit);
    existence_miss = readDouble(c, s, "existence_miss", existence_miss);
    existence_max = readDouble(c, s, "existence_max", existence_max);
    existence_prune_below = readDouble(c, s, "existence_prune_below", existence_prune_below);
    occluder_radius = readDouble(c, s, "occluder_radius", occluder_radius);
    requireKey(occluder_radius >= 0, s, "occluder_radius", occluder_radius, "must be >= 0");
    tentative_hits = readUnsigned(c, s, "tentative_hits", tentative_hits);
    tentative_window = readUnsigned(c, s, "tentative_window", tentative_window);
    likelihood_dof = readDouble(c, s, "likelihood_dof", likelihood_dof);
    std_range = readDouble(c, s, "std_range", std_range);
    std_range_per_m = readDouble(c, s, "std_range_per_m", std_range_per_m);
    std_bearing = readDegrees(c, s, "std_bearing_deg", std_bearing);
    min_range = readDouble(c, s, "min_range", min_range);
    max_range = readDouble(c, s, "max_range", max_range);
    field_of_view = readDegrees(c, s, "field_of_view_deg", field_of_view);
    sensor_pose_from_rawlog = readBool(c, s, "sensor_pose_from_rawlog", sensor_pose_from_rawlog);
    sensor_pose.x = readDouble(c, s, "sensor_x", sensor_pose.x);
    sensor_pose.y = readDouble(c, s, "sensor_y", sensor_pose.y);
    sensor_pose.phi = readDegrees(c, s, "sensor_yaw_deg", sensor_pose.phi);
    motion.loadFromConfigFile(c, s);

    if (association_threshold_type == ThresholdType::Mahalanobis)
        requireKey(association_threshold > 0, s, "association_threshold", association_threshold,
                   "must be > 0 (a Mahalanobis distance)");
    requireKey(visibility_margin_sigma >= 0, s, "visibility_margin_sigma", visibility_margin_sigma,
               "must be >= 0");
    requireKey(min_particles >= 1, s, "min_particles", min_particles, "must be >= 1");
    requireKey(max_particles >= min_particles, s, "max_particles", max_particles,
               "must be >= min_particles");
    requireKey(tournament_size >= 1, s, "tournament_size", tournament_size, "must be >= 1");
    requireKey(!(landmark_existence && use_landmark_ids), s, "landmark_existence",
               landmark_existence,
               "needs use_landmark_ids = false (known landmarks are not pruned)");
    requireKey(existence_hit > 0, s, "existence_hit", existence_hit, "must be > 0");
    requireKey(existence_miss > 0, s, "existence_miss", existence_miss, "must be > 0");
    requireKey(existence_max >= existence_hit, s, "existence_max", existence_max,
               "must be >= existence_hit");
    requireKey(existence_prune_below < existence_hit, s, "existence_prune_below",
               existence_prune_below, "must be < existence_hit (else every landmark is pruned)");
    requireKey(!(tentative_hits > 0 && use_landmark_ids), s, "tentative_hits", tentative_hits,
               "needs use_landmark_ids = false (known landmarks are confirmed)");
    requireKey(tentative_hits <= 1000, s, "tentative_hits", tentative_hits, "must be at most 1000");
    requireKey(tentative_window >= 1, s, "tentative_window", tentative_window, "must be >= 1");
    requireKey(likelihood_dof >= 0, s, "likelihood_dof", likelihood_dof,
               "must be >= 0 (0: Gaussian)");
    requireKey(std_range >= 0, s, "std_range", std_range, "must be >= 0");
    requireKey(std_range_per_m >= 0, s, "std_range_per_m", std_range_per_m, "must be >= 0");
    requireKey(std_bearing >= 0, s, "std_bearing_deg", mrpt::RAD2DEG(std_bearing), "must be >= 0");
    requireKey(max_range >= 0, s, "max_range", max_range, "must be >= 0");
    requireKey(field_of_view >= 0 && field_of_view <= 2 * M_PI, s, "field_of_view_deg",
               mrpt::RAD2DEG(field_of_view), "must be in [0, 360]");
}

void FastSlamPdf::TOptions::applyPreset(Preset p)
{
    preset = p;
    if (p == Preset::Paper)
    {
        resampling_schedule = ResamplingSchedule::EveryStep;
        resampling_selection = ResamplingSelection::Tournament;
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

void FastSlamPdf::TOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c,
                                             const std::string& s) const
{
    using namespace detail;
    writeKey(c, s, "algorithm", algorithm, "FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM");
    writeKey(c, s, "use_landmark_ids", use_landmark_ids,
             "true: associate by the observations' landmarkID (known association)");
    writeKey(c, s, "association_threshold_type", association_threshold_type,
             "Mahalanobis: threshold is a distance [sigma] | LogLikelihood: threshold is a "
             "log-likelihood [nats] (eq. 3, range in m, bearing in rad)");
    writeKey(c, s, "association_threshold", association_threshold,
             "a measurement joins its most likely landmark if within it, else starts a new one");
    writeKey(c, s, "new_landmark_threshold", new_landmark_threshold,
             "unknown IDs: a measurement no landmark accepts starts a new one only if its nearest "
             "is beyond this Mahalanobis distance, else it is not applied [sigma]; <= "
             "association_threshold: always");
    writeKey(c, s, "exclusive_association", exclusive_association,
             "unknown IDs: associate a scan's measurements jointly (most likely pair first), "
             "no landmark taking two of them; false: each on its own");
    writeKey(c, s, "known_id_gate", known_id_gate,
             "known IDs: an innovation beyond this Mahalanobis distance is an outlier, weighed "
             "but not applied [sigma]; 0: no gate");
    writeKey(c, s, "visibility_margin_sigma", visibility_margin_sigma,
             "CESLAM/ACSLAM: skip landmarks predicted out of range or view by more than this "
             "[sigma]");
    writeKey(c, s, "corrected_pose", corrected_pose,
             "CESLAM/ACSLAM: Mean (take the corrected mean of eq. 5) | Sample (draw from it)");
    writeKey(c, s, "pose_uncertainty_in_association", pose_uncertainty_in_association,
             "CESLAM/ACSLAM: true: S = H_x Sigma_x H_x^T + H_m P H_m^T + R for association and "
             "weight; false: eq. 4 as printed (no pose term)");
    writeKey(c, s, "carry_pose_covariance", carry_pose_covariance,
             "CESLAM/ACSLAM: true: a step's pose prior adds the last step's eq. 5 covariance "
             "(moved by the odometry); false: the motion's covariance alone (the paper)");
    writeKey(c, s, "preset", preset,
             "None | Paper (ACSLAM as the paper has it: resampling_schedule = EveryStep, "
             "resampling_selection = Tournament) | Adaptive (the best adaptive configuration "
             "measured: count_rule = Ess, 10..20, WhenEssLow, Proportional) | Kld "
             "(KLD-sampling: epsilon 0.2, bins 0.2 m x 5 deg, 5..50); applied first, the keys "
             "below override it");
    writeKey(c, s, "resampling_schedule", resampling_schedule,
             "WhenEssLow (resample when ESS < [PF_options] BETA * M) | EveryStep (after every "
             "step with measurements, as the paper's ACSLAM)");
    writeKey(c, s, "resampling_selection", resampling_selection,
             "Proportional ([PF_options] resamplingMethod) | Tournament (the heaviest of "
             "tournament_size drawn particles, as the paper's ACSLAM)");
    writeKey(c, s, "count_rule", count_rule,
             "the next generation's particle count, at each resampling: Auto (ACSLAM: Ess, "
             "others: Fixed) | Fixed ([PF_options] sampleSize) | Ess (ACSLAM's rule) | Kld "
             "(KLD-sampling, Fox 2003)");
    writeKey(c, s, "min_particles", min_particles, "Ess, Kld: fewest particles");
    writeKey(c, s, "max_particles", max_particles, "Ess, Kld: most particles");
    writeKey(c, s, "kld_epsilon", kld_epsilon, "Kld: bound on the KL distance");
    writeKey(c, s, "kld_z", kld_z, "Kld: upper 1 - delta normal quantile (2.326: delta 0.01)");
    writeKey(c, s, "kld_bin_xy", kld_bin_xy, "Kld: histogram bin in x and y [m]");
    writeDegrees(c, s, "kld_bin_yaw_deg", kld_bin_yaw, "Kld: histogram bin in heading [deg]");
    writeKey(c, s, "tournament_size", tournament_size,
             "Tournament: particles per tournament (k); the heaviest of k wins");
    writeKey(c, s, "num_threads", num_threads,
             "0: one thread, one random stream (earlier versions' results); N >= 1: N threads, "
             "a stream per particle, same results for every N");
    writeKey(c, s, "landmark_existence", landmark_existence,
             "true: score each landmark (log-odds), prune those that fall below "
             "existence_prune_below; needs use_landmark_ids = false");
    writeKey(c, s, "existence_hit", existence_hit,
             "score of a new landmark, added each time it is associated");
    writeKey(c, s, "existence_miss", existence_miss,
             "subtracted each step it is well inside the sensor's range and view but not seen");
    writeKey(c, s, "existence_max", existence_max, "the score's cap");
    writeKey(c, s, "existence_prune_below", existence_prune_below,
             "a landmark whose score falls below this is removed");
    writeKey(c, s, "occluder_radius", occluder_radius,
             "landmark_existence: radius of each landmark as an object that hides those behind "
             "it (no negative evidence for them) [m]; 0: none hidden");
    writeKey(c, s, "tentative_hits", tentative_hits,
             "a new landmark counts in weights and poses once associated this many times within "
             "tentative_window steps, and is removed if not; 0: no tentative landmarks; needs "
             "use_landmark_ids = false");
    writeKey(c, s, "tentative_window", tentative_window,
             "steps a tentative landmark has to be confirmed");
    writeKey(c, s, "likelihood_dof", likelihood_dof,
             "degrees of freedom of the Student-t likelihood of each associated measurement "
             "(heavy tails: an outlier cannot erase a particle); 0: Gaussian (eq. 3)");
    writeKey(c, s, "std_range", std_range, "range noise, 1-sigma [m]; 0: from each observation");
    writeKey(c, s, "std_range_per_m", std_range_per_m,
             "growth of the range sigma with range [m/m]: sigma_r = std_range (or the "
             "observation's) + std_range_per_m * r; 0: constant (or per-measurement covariance)");
    writeDegrees(c, s, "std_bearing_deg", std_bearing,
                 "bearing noise, 1-sigma [deg]; 0: from each observation");
    writeKey(c, s, "min_range", min_range, "[m]; negative: from each observation");
    writeKey(c, s, "max_range", max_range, "[m]; 0: from each observation (0 there: unlimited)");
    writeDegrees(c, s, "field_of_view_deg", field_of_view, "[deg]; 0: from each observation");
    writeKey(c, s, "sensor_pose_from_rawlog", sensor_pose_from_rawlog,
             "true: sensorLocationOnRobot of each observation; false: sensor_x/y/yaw_deg");
    writeKey(c, s, "sensor_x", sensor_pose.x, "sensor position on the robot [m]");
    writeKey(c, s, "sensor_y", sensor_pose.y, "[m]");
    writeDegrees(c, s, "sensor_yaw_deg", sensor_pose.phi, "[deg]");
    motion.saveToConfigFile(c, s);
}

}  // namespace acslam
