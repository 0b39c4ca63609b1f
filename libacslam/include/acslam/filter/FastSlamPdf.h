// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf.h
 * @brief The particle PDF over (robot pose, landmark map) for 2D range-bearing SLAM that runs
 * FastSLAM 1.0, FastSLAM 2.0, CESLAM and ACSLAM, driven by
 * mrpt::bayes::CParticleFilter::executeOn().
 */
#pragma once

#include <acslam/filter/Drift.h>
#include <acslam/filter/Genealogy.h>
#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/LoopClosure.h>
#include <acslam/filter/MotionModel.h>
#include <acslam/filter/SharedLandmarkMap.h>
#include <acslam/filter/SharedPath.h>
#include <mrpt/bayes/CParticleFilterCapable.h>
#include <mrpt/bayes/CParticleFilterData.h>
#include <mrpt/obs/obs_frwds.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/typemeta/TEnumType.h>

#include <array>
#include <limits>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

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

/** One particle's state: robot pose and its own landmark map (copy-on-write: copying a
 * particle shares the map's chunks until one of the copies writes to them). */
struct FastSlamParticle
{
    TPose2D pose{0, 0, 0};
    /** The pose estimate: the mean of the Gaussian this step's pose was drawn from, given the
     * particle's history and the step's measurements (FastSLAM 2.0's proposal, CESLAM and
     * ACSLAM's eq. 5 correction), which the draw only adds noise to; FastSLAM 1.0 (whose
     * weights select among the drawn poses): the pose itself. */
    TPose2D mean{0, 0, 0};
    Matrix3 meanCov = Matrix3::Zero();  //!< that Gaussian's covariance (FastSLAM 1.0: zero)
    /** drift_covariance: how far the pose may lie from the world frame in ways the particle's
     * own map cannot show (see Drift.h); zero otherwise. */
    Matrix3 drift = Matrix3::Zero();
    SharedLandmarkMap landmarks;
    /** tentative_hits: indices of the landmarks not yet confirmed (in creation order). */
    std::vector<uint32_t> tentative;
    /** Loop closure on: the poses each step mapped from (copy-on-write, like the map). */
    SharedPath path;
    /** The last step in which a measurement started a new landmark (none: UINT32_MAX). */
    uint32_t newLandmarkStep = UINT32_MAX;
    /** The last time the particle found landmarks it had not seen for a while (what ties its
     * pose to an older part of its map; see ClosureSync). */
    ClosureSync sync;
};

/** What the particles' loop-closure checks found in one step, or in all so far. */
struct ClosureStats
{
    size_t detected = 0;  //!< particles whose joint match with old landmarks succeeded
    size_t accepted = 0;  //!< particles that closed a loop (moved, and relaxed with CorrectMap)
    double jump = 0;      //!< sum over those particles of the position correction [m]
    size_t moved = 0;     //!< landmarks moved by the relaxations, summed over the particles
    size_t merged = 0;    //!< landmarks merged into older ones, summed over the particles
    ClosureStats& operator+=(const ClosureStats& o)
    {
        detected += o.detected, accepted += o.accepted, jump += o.jump;
        moved += o.moved, merged += o.merged;
        return *this;
    }
};

/** Particle PDF over (robot pose, landmark map) for range-bearing FastSLAM.
 *
 * Run it with mrpt::bayes::CParticleFilter::executeOn(), one call per (action, sensory frame).
 * The filter's options must have `adaptiveSampleSize = true`: this PDF resamples itself (MRPT
 * 2.5.8's own resampling leaves stale weights and cannot change the particle count).
 *
 * Resampling is deferred to the start of the next step, so that after executeOn() the weights
 * still describe the last observation (the best particle is meaningful): by default when
 * ESS < BETA * M (resampling_schedule), in proportion to the weights with
 * TParticleFilterOptions::resamplingMethod or by tournament (resampling_selection), to the
 * count the count rule gives (count_rule: ACSLAM's ESS rule, KLD-sampling, or the count
 * unchanged). After any resampling every particle has log_w = 0.
 *
 * Cost: data association evaluates only the landmarks of a particle's spatial grid near the
 * measured point, within a radius that provably contains every landmark the gate could
 * accept (see gateRadii()), in increasing index order, so results equal those of a loop over
 * the whole map; resampling copies maps by sharing their chunks. A step costs about
 * O(M (k + N / SharedLandmarkMap::kChunkSize)) for M particles, k measurements and N landmarks.
 */
class FastSlamPdf
    : public mrpt::bayes::CParticleFilterData<FastSlamParticle,
                                              mrpt::bayes::particle_storage_mode::VALUE>,
      public mrpt::bayes::CParticleFilterDataImpl<
          FastSlamPdf,
          mrpt::bayes::CParticleFilterData<
              FastSlamParticle, mrpt::bayes::particle_storage_mode::VALUE>::CParticleList>
{
public:
    /** Options, INI section [FastSLAM] by convention. */
    struct TOptions : public mrpt::config::CLoadableOptions
    {
        void loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                const std::string& s) override;
        void saveToConfigFile(mrpt::config::CConfigFileBase& c,
                              const std::string& s) const override;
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

        /** Adaptive tempering (see temperingExponent()): each step's log-likelihoods are
         * multiplied by the largest exponent, at most [PF_options] powFactor, for which the
         * step's conditional ESS stays at least this share of the particle count, so that no
         * single step's measurements collapse the cloud; 0: the exponent is powFactor. */
        double tempering_ess_floor = 0;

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
        unsigned min_particles = 10;  //!< lower bound of the particle count (Ess, Kld)
        unsigned max_particles = 20;  //!< upper bound of the particle count (Ess, Kld)
        double kld_epsilon = 0.05;    //!< Kld: the bound on the KL distance
        double kld_z = 2.326;         //!< Kld: upper 1 - delta normal quantile (2.326: 0.99)
        double kld_bin_xy = 0.1;      //!< Kld: bin side in x and y [m]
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
    TOptions options;

    explicit FastSlamPdf(size_t numParticles = 20);

    /** All particles back at the origin with empty maps and equal weights. */
    void reset(size_t numParticles);

    /** Gives every particle the same map (e.g. a known one, for localization only); with
     * use_landmark_ids, measurements find the landmarks by their `id`. `cellSize`: side of
     * the grid cells of the maps' spatial index [m]. */
    void setMap(const std::vector<Landmark>& map, double cellSize);

    /** Seeds the PDF's own random streams (motion sampling and resampling). */
    void setSeed(uint32_t seed)
    {
        m_seed = seed;
        m_rng = mrpt::random::CRandomGenerator(seed);
        m_slotRng.clear();
    }

    /** Replaces the particles by those at `indx` (any count), in increasing index order as
     * MRPT's implementation does, but moves each particle's data into its last copy instead
     * of copying it (the other copies share its map's chunks). */
    void performSubstitution(const std::vector<size_t>& indx) override;

    /** Resamples now, as the next step would (see the class description). */
    void resample(const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts);
    /** The particle count the count rule gives for the next generation, from the current
     * weights (ESS) and poses (KLD bins). */
    size_t nextParticleCount() const;
    /** The (x, y, heading) bins of kld_bin_xy x kld_bin_xy x kld_bin_yaw the particles'
     * poses occupy. */
    size_t occupiedBins() const;
    /** nextParticleCount() with the ESS of the current weights already at hand. */
    size_t nextParticleCount(double ess) const;

    /** Heaviest particle. */
    const FastSlamParticle& bestParticle() const;
    /** Weighted mean of the particles' pose estimates (FastSlamParticle::mean; circular mean
     * for the heading). */
    TPose2D weightedMeanPose() const;
    /** Weighted covariance of the particles' pose estimates about weightedMeanPose() (heading
     * deviations wrapped to (-pi, pi]), with the weights normalized from the log-weights:
     * sum_i w_i (d_i d_i^T + meanCov_i) [m^2, rad^2], the spread of the estimates plus the
     * uncertainty each holds. */
    Matrix3 weightedPoseCovariance() const;
    /** Log-weights of all particles. */
    std::vector<double> logWeights() const;

    /** Number of steps processed. */
    size_t stepCount() const { return m_steps; }
    /** Landmarks removed so far by landmark_existence, over all particles. */
    size_t prunedLandmarks() const { return m_prunedLandmarks; }
    /** Measurements skipped so far because checkMeasurement() rejected them under the
     * sensor limits in use (the options' overrides, else the observation's own). */
    size_t invalidMeasurements() const { return m_invalidMeasurements; }
    /** Measurements with known landmark IDs whose innovation lay beyond the association gate,
     * so that they were not applied, summed over steps and averaged over the particles. */
    double outlierMeasurements() const { return m_outliers; }
    /** Mean normalized innovation squared nu^T S^-1 nu of the associations that weighed the
     * particles so far (all particles, S as the algorithm weighs with): 2 for a filter whose S
     * is right, more for one that is overconfident. NaN before any. */
    double meanNis() const
    {
        return m_nisCount ? m_nisSum / static_cast<double>(m_nisCount)
                          : std::numeric_limits<double>::quiet_NaN();
    }
    /** Steps so far in which every particle's likelihood underflowed (each step's weight
     * factor below exp(-744), zero as a double, or not finite). Log weights keep such a step
     * meaningful; if no weight is finite any more, all become equal. */
    size_t underflowSteps() const { return m_underflowSteps; }
    /** The loop closures of the last step (summed over its particles). */
    const ClosureStats& lastStepClosures() const { return m_closuresLastStep; }
    /** After a step: how many steps back the particles' most recent common ancestor lies
     * (Genealogy::commonAncestorDepth()); 0 before the first step. */
    size_t commonAncestorDepth() const
    {
        return m_steps == 0 ? 0 : m_genealogy.commonAncestorDepth(m_steps - 1, m_particles.size());
    }
    /** The exponent the last step's likelihoods were raised to ([PF_options] powFactor, or
     * less with tempering_ess_floor). */
    double lastWeightExponent() const { return m_weightExponent; }
    /** The loop closures of every step so far. */
    const ClosureStats& closures() const { return m_closures; }

    // The step, for both proposals MRPT may call (the `algorithm` option decides):
    void prediction_and_update_pfStandardProposal(
        const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
        const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts) override;
    void prediction_and_update_pfOptimalProposal(
        const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
        const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts) override;

    /** One measurement, with the sensor model that produced it. */
    struct Measurement
    {
        Vector2 z;                           //!< (range [m], bearing [rad])
        Matrix2 R;                           //!< noise covariance
        int32_t id;                          //!< landmarkID from the observation (-1 unknown)
        TPose2D sensor;                      //!< sensor pose on the robot
        double minRange, maxRange, halfFov;  //!< [m, m, rad]; maxRange <= 0: unlimited
    };
    /** A sensor as the options see it (overrides applied). */
    struct SensorView
    {
        TPose2D sensor;                      //!< sensor pose on the robot
        double minRange, maxRange, halfFov;  //!< [m, m, rad]; maxRange <= 0: unlimited
        double varRange, varBearing;         //!< noise [m^2, rad^2]
    };
    /** The view of each bearing-range observation of a frame, with or without measurements. */
    std::vector<SensorView> sensorViewsOf(const mrpt::obs::CSensoryFrame& sf) const;

    /** The valid measurements of a sensory frame under the current options (overrides
     * applied); `invalid`, if given, is increased by the number skipped as invalid. Throws
     * std::invalid_argument on a sensor without finite positive noise or a non-finite pose. */
    std::vector<Measurement> measurementsOf(const mrpt::obs::CSensoryFrame& sf,
                                            size_t* invalid = nullptr) const;

private:
    /** One measurement's association with a landmark. */
    struct Association
    {
        int index = -1;  //!< landmark index in the particle's map; -1: none accepted
        RangeBearingPrediction pred;
        Matrix2 Q;  //!< H_m P H_m^T + R (no pose term)
        /** log N(nu; 0, S) and nu^T S^-1 nu, S including the pose term where one was given. */
        GaussianLogLik ll{-std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
        bool outlier = false;  //!< known ID, but the innovation is beyond the gate: not applied
        /** Unknown IDs: none accepted, but the nearest within new_landmark_threshold: neither
         * associated nor a new landmark (not applied). */
        bool ambiguous = false;
    };
    /** A gated (measurement, landmark) pair of one scan, for exclusive_association. */
    struct Pair
    {
        double logLik;
        uint32_t measurement, landmark;
    };
    static constexpr uint32_t kNoPairs = UINT32_MAX;
    /** Buffers of one worker, reused so that the per-measurement loop does not allocate. */
    struct Scratch
    {
        std::vector<uint32_t> candidates;
        std::vector<Pair> pairs;             //!< exclusive_association: the scan's gated pairs
        std::vector<Association> plan;       //!< per measurement; empty: associate each alone
        std::vector<uint32_t> order;         //!< the order the scan's measurements are applied in
        std::vector<uint32_t> taken;         //!< landmarks already assigned in the scan
        std::vector<double> assignedLogLik;  //!< per measurement: its assigned pair's
        std::vector<std::pair<int, const Measurement*>> updates;
        std::vector<uint32_t> seen;    //!< landmarks associated in this step
        std::vector<uint32_t> pruned;  //!< landmarks to remove after this step
        size_t prunedTotal = 0;        //!< landmarks removed, not yet added to the total
        size_t outliers = 0;           //!< (particle, measurement) outliers, not yet counted
        double nisSum = 0;             //!< meanNis(): not yet counted
        size_t nisCount = 0;
        ClosureStats closures;  //!< this step's, not yet counted
        /** drift_covariance: the world-frame covariance of the pose new landmarks are mapped
         * from (the drift plus the pose Gaussian's), which they record (anchorLandmark()). */
        Matrix3 mappedFromCov = Matrix3::Zero();
        /** The earliest step in which a landmark associated this step had last been seen. */
        uint32_t oldestSeen = UINT32_MAX;
    };
    SensorView viewOf(const mrpt::obs::CObservationBearingRange& obs) const;
    /** Landmark i was associated this step: its score (landmark_existence), its hit count
     * (tentative_hits; not counted without). */
    void markSeen(FastSlamParticle& p, size_t i, Scratch& scratch) const;
    /** landmark_existence: + existence_hit for landmark i (seen this step). */
    void updateScore(FastSlamParticle& p, size_t i, Scratch& scratch) const;
    /** landmark_existence: negative evidence for the landmarks in view of `views` that were not
     * seen (but for those created this step), and removal of those that fall below the
     * threshold. Returns the count removed. */
    size_t updateExistence(FastSlamParticle& p, const std::vector<SensorView>& views,
                           Scratch& scratch) const;
    /** tentative_hits: whether landmark i is not yet confirmed. */
    bool isTentative(const FastSlamParticle& p, int i) const
    {
        return options.tentative_hits > 0 && i >= 0 && p.landmarks[i].hits < options.tentative_hits;
    }
    /** tentative_hits: removes the tentative landmarks whose window has ended. Returns the count
     * removed. */
    size_t expireTentative(FastSlamParticle& p, Scratch& scratch) const;
    /** Removes the landmarks `indices` (sorted descending, unique) from p's map, keeping
     * p.tentative's indices valid. */
    void eraseLandmarks(FastSlamParticle& p, const std::vector<uint32_t>& indices) const;
    /** m against landmark i seen from x (the sensor's pose: sensorInWorld(); prediction, Q,
     * likelihood with S including H_x poseCov H_x^T when poseCov is given); false: CESLAM's
     * visibility check skips it. */
    bool evaluateLandmark(const FastSlamParticle& p, const SensorInWorld& x, const Matrix3* poseCov,
                          const Measurement& m, size_t i, bool checkVisibility,
                          Association& out) const;
    /** The most likely landmark for `m` seen from `x` that passes the gate (known IDs: the
     * landmark with m's ID, an outlier when beyond known_id_gate). `measurement` other than
     * kNoPairs: every gated candidate is also added to scratch.pairs under that index. */
    Association associate(Scratch& scratch, const FastSlamParticle& p, const TPose2D& x,
                          const Matrix3* poseCov, const Measurement& m, bool checkVisibility,
                          uint32_t measurement = kNoPairs) const;
    /** The order in which a scan's measurements are applied (scratch.order) and, with
     * exclusive_association (unknown IDs), their joint association at the prior pose
     * (scratch.plan): the gated pairs assigned most likely first, so that no landmark takes
     * two measurements of one scan. */
    void planScan(Scratch& scratch, const FastSlamParticle& p, const TPose2D& x,
                  const Matrix3* poseCov, const std::vector<Measurement>& measurements,
                  bool checkVisibility) const;
    /** Measurement j's association: planScan()'s, predicted from the pose as corrected so far,
     * or, without a plan, associate(). */
    Association associateInScan(Scratch& scratch, const FastSlamParticle& p, const TPose2D& x,
                                const Matrix3* poseCov, const Measurement& m, uint32_t j,
                                bool checkVisibility) const;
    /** An outlier or ambiguous association is not applied: adds its weight factor to
     * `logLik` and returns true. */
    bool notApplied(const Association& a, const Measurement& m, double& logLik) const;
    bool accepted(double logLik, double mahalanobis2) const;
    /** The log weight factor of an associated measurement (robust when likelihood_dof > 0),
     * counted in meanNis(). */
    double weightOf(const Association& a, Scratch& scratch) const;
    /** Per covariance tier of `map`, a radius about the measured point outside which no
     * landmark can pass the association gate; false: no finite bound (check all). */
    bool gateRadii(const SharedLandmarkMap& map, const Matrix3* poseCov, const Measurement& m,
                   std::array<double, SharedLandmarkMap::kTiers>& radius) const;
    double newLandmarkLogWeight(const Measurement& m) const;
    /** Counts an underflow step (see underflowSteps()) given the log weights before it, and
     * makes the weights usable again: NaN ones -inf, all equal if none is finite. */
    void recoverFromUnderflow(const std::vector<double>& logWBefore);
    /** The step's prior pose Gaussian of p under its algorithm's proposal: mean drawn from the
     * odometry (or its mean, FastSLAM 2.0), covariance the motion `noise` in the world frame
     * (plus, carry_pose_covariance, the last step's moved by the odometry). */
    PoseGaussian priorPose(const FastSlamParticle& p, const MotionModel& motion,
                           const Matrix3& noise, mrpt::random::CRandomGenerator& rng) const;
    /** The one update loop of all algorithms (see proposalOf()): p moved and its map updated;
     * returns the log-likelihood of this step's measurements (the step weighs it, tempered). */
    double updateParticle(FastSlamParticle& p, const MotionModel& motion,
                          const std::vector<Measurement>& measurements,
                          const std::vector<SensorView>& views, mrpt::random::CRandomGenerator& rng,
                          Scratch& scratch);
    /** Measurement m applied to p's map from pose x: a new landmark (index < 0), else the EKF
     * update of landmark `index`. */
    void applyToMap(FastSlamParticle& p, int index, const TPose2D& x, const Measurement& m,
                    Scratch& scratch);
    void addLandmark(FastSlamParticle& p, const TPose2D& x, const Measurement& m, Scratch& scratch);
    /** Loop closure (options.closure): checks the window's measurements against p's old
     * landmarks from its prior `pose` (this step's prediction) and applies what it finds
     * (moves `pose`; CorrectMap: relaxes p's path and map). Returns the log weight factor. */
    double closeLoop(FastSlamParticle& p, PoseGaussian& pose, Scratch& scratch) const;
    LoopCloser loopCloser() const;
    /** The closure check of p at its prior `pose` (nothing if p started no landmark lately). */
    ClosureOutcome detectClosure(const FastSlamParticle& p, const PoseGaussian& pose) const;
    /** Sets m_closureScreen: whether the heaviest particle, at its odometry prediction, closes
     * a loop this step (only then do the particles look for their own closures). */
    void screenClosures(const MotionModel& motion);
    /** Loop closure on: records this step into p's path, the pose `mapped` it mapped from and
     * the motion noise `noise` (world frame) that the step added. */
    void recordStep(FastSlamParticle& p, const TPose2D& mapped, const Matrix3& noise,
                    Scratch& scratch) const;
    /** The window of loop closure: this step's measurements and those of the window's earlier
     * steps (as every particle sees them). */
    void updateClosureWindow(const std::vector<Measurement>& measurements);
    /** EKF update of landmark `index` of `p` with m, predicted from pose x. */
    void updateLandmarkAt(FastSlamParticle& p, size_t index, const TPose2D& x, const Measurement& m,
                          Scratch& scratch);

    mrpt::random::CRandomGenerator m_rng{1};
    size_t m_steps = 0;
    size_t m_invalidMeasurements = 0;
    size_t m_underflowSteps = 0;
    size_t m_prunedLandmarks = 0;
    double m_outliers = 0;
    double m_nisSum = 0;
    size_t m_nisCount = 0;
    double m_weightExponent = 1;       //!< the exponent of the last step's likelihoods
    std::vector<double> m_stepLogLik;  //!< per particle: the current step's log-likelihood
    Genealogy m_genealogy;
    std::vector<ClosureObservation> m_closureWindow;
    ClosureStats m_closuresLastStep, m_closures;
    bool m_closureScreen = false;  //!< screenClosures(): this step's particles look for closures
    /** Side of every particle's grid cells [m], fixed by the first landmark; 0: not yet. */
    double m_cellSize = 0;
    /** A mutex that copies as a fresh one, so that the PDF stays copyable. */
    struct Mutex
    {
        Mutex() = default;
        Mutex(const Mutex&) {}
        Mutex& operator=(const Mutex&) { return *this; }
        std::shared_mutex m;
    };
    /** Known associations (use_landmark_ids): the landmark index of each ID, one table for all
     * particles. It holds only while every particle creates its landmarks in the same order and
     * none erases one: validate() rejects the options that erase (landmark_existence,
     * tentative_hits), loop closure merges none with known IDs, and eraseLandmarks() is the one
     * guard. Shared by the worker threads. */
    class KnownIds
    {
    public:
        void clear() { m_index.clear(); }
        void set(int32_t id, size_t index) { m_index[id] = index; }
        /** The index of landmark `id`; -1: none yet. */
        int find(int32_t id) const;
        /** The index of landmark `id` in a particle's map of `size` landmarks: the one the table
         * holds, or `size` (the particle's next landmark), now recorded, for an ID not seen
         * before. Throws std::logic_error if the table holds an index beyond `size`. */
        size_t claim(int32_t id, size_t size);

    private:
        std::unordered_map<int32_t, size_t> m_index;
        mutable Mutex m_mutex;
    };
    KnownIds m_knownIds;
    std::vector<Scratch> m_scratch;  //!< one per worker
    uint32_t m_seed = 1;
    /** num_threads >= 1: one stream per particle slot (seeded from m_seed and the slot). */
    std::vector<mrpt::random::CRandomGenerator> m_slotRng;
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
