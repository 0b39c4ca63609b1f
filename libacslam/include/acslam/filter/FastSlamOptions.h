// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamOptions.h
 * @brief The algorithms of the FastSlamPdf family and their options (INI section [FastSLAM]).
 */
#pragma once

#include <acslam/filter/LoopClosure.h>
#include <acslam/filter/MotionModel.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/typemeta/TEnumType.h>

#include <array>
#include <cmath>
#include <string>

namespace acslam
{
/** The four algorithms of the family. */
enum class Algorithm
{
    FastSLAM1,  //!< odometry proposal, ML association, landmark EKF, likelihood weight
    FastSLAM2,  //!< proposal from odometry and the measurements (Montemerlo 2003)
    CESLAM,     //!< odometry proposal, then pose correction by the ML landmark (eq. 5)
    ACSLAM      //!< CESLAM + ESS-driven particle count + tournament selection
};

/** Every algorithm, in declaration order: what a list of algorithms iterates (each is
 * registered under its name with MRPT_ENUM_TYPE below). */
inline constexpr std::array<Algorithm, 4> kAllAlgorithms{Algorithm::FastSLAM1, Algorithm::FastSLAM2,
                                                         Algorithm::CESLAM, Algorithm::ACSLAM};

/** How an algorithm moves a particle through a step: the one parameter of the update loop
 * that all algorithms share (FastSlamPdf::updateParticle()). */
enum class Proposal
{
    /** FastSLAM 1.0: the pose drawn from the odometry; the measurements only weigh it. */
    Odometry,
    /** FastSLAM 2.0: the odometry's mean corrected by each associated measurement in turn,
     * the pose drawn from the result, the map updated from the drawn pose afterwards. */
    Sequential,
    /** CESLAM and ACSLAM: the pose drawn from the odometry, then corrected by each associated
     * landmark in turn (eq. 5), each landmark updated from the pose as corrected so far. */
    Correction
};

/** The proposal of algorithm `a`. */
constexpr Proposal proposalOf(Algorithm a)
{
    switch (a)
    {
        case Algorithm::FastSLAM1:
            return Proposal::Odometry;
        case Algorithm::FastSLAM2:
            return Proposal::Sequential;
        default:
            return Proposal::Correction;
    }
}

/** Units of the association threshold. */
enum class ThresholdType
{
    Mahalanobis,   //!< accept a landmark whose Mahalanobis distance is <= threshold [sigma]
    LogLikelihood  //!< accept a landmark whose log-likelihood (eq. 3) is >= threshold [nats]
};

/** What CESLAM / ACSLAM do with the pose corrected by eq. 5. */
enum class CorrectedPose
{
    Mean,   //!< the particle takes the corrected mean
    Sample  //!< the particle draws its pose from the corrected Gaussian
};

/** When a step's weights lead to resampling (at the start of the next step). */
enum class ResamplingSchedule
{
    WhenEssLow,  //!< when ESS < [PF_options] BETA * M
    EveryStep    //!< after every step (the paper's ACSLAM)
};

/** How the particles of the next generation are drawn. */
enum class ResamplingSelection
{
    Proportional,  //!< in proportion to the weights, by [PF_options] resamplingMethod
    Tournament     //!< the heaviest of tournament_size uniformly drawn particles, each time
};

/** How the next generation's particle count is chosen (at each resampling). */
enum class CountRule
{
    Auto,   //!< ACSLAM: Ess; the others: Fixed
    Fixed,  //!< the count stays ([PF_options] sampleSize)
    Ess,    //!< ACSLAM's rule: linear in the ESS, max_particles at ESS 1, min_particles at M
    /** KLD-sampling (Fox 2003): from the number of (x, y, heading) bins the particles occupy,
     * kld_epsilon and kld_z, within [min_particles, max_particles]. */
    Kld
};

/** Named sets of defaults, applied before the other [FastSLAM] keys (which override them). */
enum class Preset
{
    None,  //!< acslam's defaults
    /** ACSLAM as the paper describes it (and as acslam ran it before the accuracy work):
     * resampling_schedule = EveryStep, resampling_selection = Tournament, no loop closure, no
     * drift covariance (and [SLAM_App] estimate = Auto reports the best particle). */
    Paper,
    /** The best adaptive configuration measured (issue 13, the same on every dataset): the
     * ESS rule within 10..20, resampling when ESS < BETA M, in proportion to the weights. */
    Adaptive,
    /** KLD-sampling as measured against it: count_rule = Kld, kld_epsilon 0.2, bins 0.2 m x
     * 5 deg, 5..50 particles, resampling when ESS < BETA M, in proportion to the weights. */
    Kld
};

/** Options of FastSlamPdf (FastSlamPdf::TOptions), INI section [FastSLAM] by convention. */
struct FastSlamOptions : public mrpt::config::CLoadableOptions
{
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s) override;
    void saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const override;
    /** Checks every key's own range and every rule between keys (the ones the INI path
     * checks), throwing std::invalid_argument with the one-line message an INI gets, naming
     * `section`. loadFromConfigFile() calls it, and so does the PDF before its first step,
     * so options set in code fail before anything runs. */
    void validate(const std::string& section = "FastSLAM") const;
    /** Sets `preset` and the defaults it names (loadFromConfigFile() applies the INI's
     * preset first, then the other keys). */
    void applyPreset(Preset p);
    /** count_rule with Auto resolved for the algorithm. */
    CountRule effectiveCountRule() const
    {
        if (count_rule != CountRule::Auto) return count_rule;
        return algorithm == Algorithm::ACSLAM ? CountRule::Ess : CountRule::Fixed;
    }

    Algorithm algorithm = Algorithm::ACSLAM;

    // Data association
    bool use_landmark_ids = false;  //!< true: associate by the observation's landmarkID
    ThresholdType association_threshold_type = ThresholdType::Mahalanobis;
    /** Mahalanobis: largest accepted distance [sigma]; LogLikelihood: smallest accepted
     * log-likelihood [nats]. Also sets a new landmark's weight factor p0. */
    double association_threshold = 3.7;  // chi-square, 2 dof, 99.9 %
    /** Unknown IDs: a measurement that no landmark accepts starts a new one only if its
     * nearest landmark is beyond this Mahalanobis distance; in between it is ambiguous
     * and not applied (Bailey's FastSLAM uses 2 and 5) [sigma]; <= association_threshold:
     * no such band. */
    double new_landmark_threshold = 0;
    /** Unknown IDs: the measurements of one scan are associated jointly, most likely pair
     * first, so that two of them never update the same landmark (false: each on its own,
     * as eq. 3 reads). */
    bool exclusive_association = false;
    /** Known IDs: a measurement whose innovation lies beyond this Mahalanobis distance
     * (under the algorithm's S) is an outlier: weighed, but neither corrects the pose nor
     * updates the landmark [sigma]; 0: no gate. */
    double known_id_gate = 0;
    /** CESLAM/ACSLAM: a landmark is out of view (likelihood 0, skipped) when its predicted
     * range or bearing is outside the sensor's limits by more than this many standard
     * deviations of the innovation [sigma]. */
    double visibility_margin_sigma = 3.0;

    // CESLAM / ACSLAM
    CorrectedPose corrected_pose = CorrectedPose::Mean;
    /** CESLAM/ACSLAM: add the pose term H_x Sigma_x H_x^T to the innovation covariance of
     * eq. 4 for association and weight (the pose Gaussian that eq. 5 corrects). false: eq. 4
     * as printed, landmark and sensor noise only. */
    bool pose_uncertainty_in_association = true;
    /** CESLAM/ACSLAM: a step's pose prior adds the last step's eq. 5 covariance, moved by
     * the odometry, to the motion's, so that the uncertainty left after a correction (and
     * that of steps without one) carries on (false: each step starts from the motion's
     * covariance, as the paper does). */
    bool carry_pose_covariance = false;

    /** Adaptive likelihood flattening (see flatteningExponent()): each step's log-likelihoods are
     * multiplied by the largest exponent, at most [PF_options] powFactor, for which the
     * step's conditional ESS stays at least this share of the particle count, so that no
     * single step's measurements collapse the cloud; 0: the exponent is powFactor. */
    double flattening_ess_floor = 0;

    /** Every algorithm: each particle keeps a drift covariance (Drift.h), grown by the
     * motion and reset by the best-anchored landmark it re-observes, and the reported pose
     * covariance (weightedPoseCovariance()) adds it; the estimates are unchanged. */
    bool drift_covariance = true;

    /** Applied first when loading: a named set of the defaults below. */
    Preset preset = Preset::None;

    // Resampling (every algorithm)
    ResamplingSchedule resampling_schedule = ResamplingSchedule::WhenEssLow;
    ResamplingSelection resampling_selection = ResamplingSelection::Proportional;

    // The particle count
    CountRule count_rule = CountRule::Auto;
    unsigned min_particles = 10;          //!< lower bound of the particle count (Ess, Kld)
    unsigned max_particles = 20;          //!< upper bound of the particle count (Ess, Kld)
    double kld_epsilon = 0.05;            //!< Kld: the bound on the KL distance
    double kld_z = 2.326;                 //!< Kld: upper 1 - delta normal quantile (2.326: 0.99)
    double kld_bin_xy = 0.1;              //!< Kld: bin side in x and y [m]
    double kld_bin_yaw = 2 * M_PI / 180;  //!< Kld: bin in heading [rad]; INI key in degrees
    unsigned tournament_size = 2;         //!< Tournament: particles drawn per tournament (k)

    /** 0: every particle in this thread from one random stream (as in all earlier
     * versions). N >= 1: N threads across particles, one random stream per particle slot,
     * so the output is the same for every N >= 1 (but not that of 0). */
    unsigned num_threads = 0;

    /** Landmark existence (unknown associations only), after Montemerlo's FastSLAM: each
     * landmark has a log-odds score, existence_hit when created, + existence_hit when
     * associated (at most existence_max), - existence_miss after each step in which it was
     * well inside the sensor's range and field of view (by 3 sigma of the noise and of its
     * covariance) yet not associated; it is removed when its score drops below
     * existence_prune_below. A sensor without a maximum range gives no negative evidence. */
    bool landmark_existence = false;
    /** Tentative landmarks (unknown associations only): a new landmark enters the map, and
     * counts in the particle's weight and pose, only once it has been associated this many
     * times within tentative_window steps of its creation; until then a measurement
     * associated with it updates it but weighs as a new landmark and corrects no pose;
     * unconfirmed when the window ends, it is removed. 0: every landmark is confirmed. */
    unsigned tentative_hits = 0;
    unsigned tentative_window = 10;  //!< steps a tentative landmark has to be confirmed
    double existence_hit = 1.0;
    double existence_miss = 1.0;
    double existence_max = 5.0;
    double existence_prune_below = 0.5;
    /** landmark_existence: radius of the object each landmark is (a pole, a trunk), which
     * hides the landmarks behind it from the sensor: no negative evidence for those [m];
     * 0: nothing is hidden. */
    double occluder_radius = 0;

    /** Degrees of freedom of the Student-t likelihood that weighs every associated
     * measurement (the same innovation covariance S as the Gaussian, heavier tails); 0:
     * the Gaussian of eq. 3. */
    double likelihood_dof = 0;

    // Sensor model overrides (0 or negative: take the value of each observation)
    double std_range = 0;  //!< range noise, 1-sigma [m]
    /** > 0: the range sigma grows with the measured range r: std_range (or the
     * observation's sensor_std_range) + std_range_per_m * r, replacing the range variance
     * of per-measurement covariances [m/m]. */
    double std_range_per_m = 0;
    double std_bearing = 0;               //!< bearing noise, 1-sigma [rad]; INI key in degrees
    double min_range = -1;                //!< [m]
    double max_range = 0;                 //!< [m]
    double field_of_view = 0;             //!< total angle [rad]; INI key in degrees
    bool sensor_pose_from_rawlog = true;  //!< false: use sensor_x/y/yaw below
    TPose2D sensor_pose{0, 0, 0};         //!< [m, m, rad]; INI yaw in degrees

    MotionModelOptions motion;
    /** Loop closure: keys loop_closure and closure_* (off: the other keys' behaviour). */
    LoopClosureOptions closure;
};

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::Algorithm)
MRPT_FILL_ENUM_CUSTOM_NAME(Algorithm::FastSLAM1, "FastSLAM1");
MRPT_FILL_ENUM_CUSTOM_NAME(Algorithm::FastSLAM2, "FastSLAM2");
MRPT_FILL_ENUM_CUSTOM_NAME(Algorithm::CESLAM, "CESLAM");
MRPT_FILL_ENUM_CUSTOM_NAME(Algorithm::ACSLAM, "ACSLAM");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::ThresholdType)
MRPT_FILL_ENUM_CUSTOM_NAME(ThresholdType::Mahalanobis, "Mahalanobis");
MRPT_FILL_ENUM_CUSTOM_NAME(ThresholdType::LogLikelihood, "LogLikelihood");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::ResamplingSchedule)
MRPT_FILL_ENUM_CUSTOM_NAME(ResamplingSchedule::WhenEssLow, "WhenEssLow");
MRPT_FILL_ENUM_CUSTOM_NAME(ResamplingSchedule::EveryStep, "EveryStep");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::ResamplingSelection)
MRPT_FILL_ENUM_CUSTOM_NAME(ResamplingSelection::Proportional, "Proportional");
MRPT_FILL_ENUM_CUSTOM_NAME(ResamplingSelection::Tournament, "Tournament");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::CountRule)
MRPT_FILL_ENUM_CUSTOM_NAME(CountRule::Auto, "Auto");
MRPT_FILL_ENUM_CUSTOM_NAME(CountRule::Fixed, "Fixed");
MRPT_FILL_ENUM_CUSTOM_NAME(CountRule::Ess, "Ess");
MRPT_FILL_ENUM_CUSTOM_NAME(CountRule::Kld, "Kld");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::Preset)
MRPT_FILL_ENUM_CUSTOM_NAME(Preset::None, "None");
MRPT_FILL_ENUM_CUSTOM_NAME(Preset::Paper, "Paper");
MRPT_FILL_ENUM_CUSTOM_NAME(Preset::Adaptive, "Adaptive");
MRPT_FILL_ENUM_CUSTOM_NAME(Preset::Kld, "Kld");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::CorrectedPose)
MRPT_FILL_ENUM_CUSTOM_NAME(CorrectedPose::Mean, "Mean");
MRPT_FILL_ENUM_CUSTOM_NAME(CorrectedPose::Sample, "Sample");
MRPT_ENUM_TYPE_END()
