// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf.h
 * @brief The particle PDF over (robot pose, landmark map) for 2D range-bearing SLAM that runs
 * FastSLAM 1.0, FastSLAM 2.0, CESLAM and ACSLAM, driven by
 * mrpt::bayes::CParticleFilter::executeOn(): MRPT's particle-filter interface over the private
 * stages of the step (libacslam/src/filter/step/, docs/extending.md).
 */
#pragma once

#include <acslam/filter/FastSlamOptions.h>
#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/LoopClosure.h>
#include <acslam/filter/SharedLandmarkMap.h>
#include <acslam/filter/SharedPath.h>
#include <mrpt/bayes/CParticleFilterCapable.h>
#include <mrpt/bayes/CParticleFilterData.h>
#include <mrpt/obs/obs_frwds.h>
#include <mrpt/typemeta/TEnumType.h>

#include <memory>
#include <vector>

namespace acslam
{
namespace step
{
struct StepContext;
}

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

/** Which pose the filter reports ([SLAM_App] estimate). */
enum class PoseEstimate
{
    Auto,          //!< WeightedMean, but BestParticle under [FastSLAM] preset = Paper
    BestParticle,  //!< the heaviest particle's pose estimate (FastSlamParticle::mean)
    WeightedMean   //!< the weighted mean of the particles' pose estimates
};

/** `kind` with Auto resolved for `preset`. */
PoseEstimate resolveEstimate(PoseEstimate kind, Preset preset);

/** What the filter reports after a step (FastSlamPdf::estimate()). */
struct FilterEstimate
{
    PoseEstimate kind = PoseEstimate::WeightedMean;  //!< resolved: never Auto
    TPose2D pose{0, 0, 0};                           //!< the estimate
    /** The covariance of the state about `pose`: sum_i w_i (d_i d_i^T + meanCov_i + drift_i),
     * d_i = mean_i - pose (heading wrapped), w_i the normalized weights [m^2, rad^2]. */
    Matrix3 cov = Matrix3::Zero();
    /** How many steps back the particles' most recent common ancestor lies (0 before any). */
    size_t ancestorDepth = 0;
    /** The exponent the last step's likelihoods were raised to. */
    double weightExponent = 1;
};

/** Particle PDF over (robot pose, landmark map) for range-bearing FastSLAM.
 *
 * Run it with mrpt::bayes::CParticleFilter::executeOn(), one call per (action, sensory frame),
 * with PF_algorithm = pfStandardProposal (the proposal is `options.algorithm`'s). The filter's
 * options must have `adaptiveSampleSize = true`: this PDF resamples itself (MRPT 2.5.8's own
 * resampling leaves stale weights and cannot change the particle count). `options` is checked
 * (TOptions::validate()) before every step.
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
 * accept, in increasing index order, so results equal those of a loop over the whole map;
 * resampling copies maps by sharing their chunks. A step costs about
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
    using TOptions = FastSlamOptions;  //!< INI section [FastSLAM] by convention
    TOptions options;

    explicit FastSlamPdf(size_t numParticles = 20);
    FastSlamPdf(const FastSlamPdf& o);
    FastSlamPdf& operator=(const FastSlamPdf& o);
    FastSlamPdf(FastSlamPdf&&) noexcept;
    FastSlamPdf& operator=(FastSlamPdf&&) noexcept;
    ~FastSlamPdf() override;

    /** All particles back at the origin with empty maps and equal weights. */
    void reset(size_t numParticles);
    /** Gives every particle the same map (e.g. a known one, for localization only); with
     * use_landmark_ids, measurements find the landmarks by their `id`. `cellSize`: side of
     * the grid cells of the maps' spatial index [m]. */
    void setMap(const std::vector<Landmark>& map, double cellSize);
    /** Seeds the PDF's own random streams (motion sampling and resampling). */
    void setSeed(uint32_t seed);

    /** Replaces the particles by those at `indx` (any count), in increasing index order as
     * MRPT's implementation does, but moves each particle's data into its last copy instead
     * of copying it (the other copies share its map's chunks). */
    void performSubstitution(const std::vector<size_t>& indx) override;
    /** Resamples now, as the next step would (see the class description). */
    void resample(const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts);
    /** The particle count the count rule gives for the next generation, from the current
     * weights (ESS) and poses (KLD bins). */
    size_t nextParticleCount() const;
    /** nextParticleCount() with the ESS of the current weights already at hand. */
    size_t nextParticleCount(double ess) const;
    /** The (x, y, heading) bins of kld_bin_xy x kld_bin_xy x kld_bin_yaw the particles'
     * poses occupy. */
    size_t occupiedBins() const;

    /** What the filter reports now: the `kind` of pose (Auto resolved by options.preset) with
     * the covariance about it, the ancestor depth and the weight exponent. */
    FilterEstimate estimate(PoseEstimate kind = PoseEstimate::Auto) const;
    /** Heaviest particle. */
    const FastSlamParticle& bestParticle() const;
    /** Weighted mean of the particles' pose estimates (FastSlamParticle::mean; circular mean
     * for the heading). */
    TPose2D weightedMeanPose() const;
    /** FilterEstimate::cov about weightedMeanPose(). */
    Matrix3 weightedPoseCovariance() const;
    /** FilterEstimate::cov about `center`. */
    Matrix3 poseCovarianceAbout(const TPose2D& center) const;
    /** Log-weights of all particles. */
    std::vector<double> logWeights() const;

    /** Number of steps processed. */
    size_t stepCount() const;
    /** Landmarks removed so far by landmark_existence, over all particles. */
    size_t prunedLandmarks() const;
    /** Measurements skipped so far because checkMeasurement() rejected them under the
     * sensor limits in use (the options' overrides, else the observation's own). */
    size_t invalidMeasurements() const;
    /** Measurements with known landmark IDs whose innovation lay beyond the association gate,
     * so that they were not applied, summed over steps and averaged over the particles. */
    double outlierMeasurements() const;
    /** Mean normalized innovation squared nu^T S^-1 nu of the associations that weighed the
     * particles so far (all particles, S as the algorithm weighs with): 2 for a filter whose S
     * is right, more for one that is overconfident. NaN before any. */
    double meanNis() const;
    /** Steps so far in which every particle's likelihood underflowed (each step's weight
     * factor below exp(-744), zero as a double, or not finite). Log weights keep such a step
     * meaningful; if no weight is finite any more, all become equal. */
    size_t underflowSteps() const;
    /** The loop closures of the last step (summed over its particles). */
    const ClosureStats& lastStepClosures() const;
    /** The loop closures of every step so far. */
    const ClosureStats& closures() const;
    /** After a step: how many steps back the particles' most recent common ancestor lies
     * (Genealogy::commonAncestorDepth()); 0 before the first step. */
    size_t commonAncestorDepth() const;
    /** The exponent the last step's likelihoods were raised to ([PF_options] powFactor, or
     * less with flattening_ess_floor). */
    double lastWeightExponent() const;

    /** The step (MRPT's pfStandardProposal). */
    void prediction_and_update_pfStandardProposal(
        const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
        const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts) override;
    /** Throws std::invalid_argument: the proposal is options.algorithm's (FastSLAM 2.0 is the
     * optimal one), so PF_algorithm must be pfStandardProposal. */
    void prediction_and_update_pfOptimalProposal(
        const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
        const mrpt::bayes::CParticleFilter::TParticleFilterOptions& pfOpts) override;

private:
    /** Whether the heaviest particle, at its odometry prediction, closes a loop this step
     * (only then do the particles look for their own closures). */
    bool screenClosures(const step::StepContext& ctx) const;
    /** ParticleStep::run() of every particle, in this thread or num_threads workers. */
    void runParticles(const step::StepContext& ctx);
    /** The step's log-likelihoods, flattened (flattening_ess_floor), added to the weights. */
    void weigh(const std::vector<double>& logWBefore, double powFactor);
    /** Counts an underflow step (see underflowSteps()) given the log weights before it, and
     * makes the weights usable again: NaN ones -inf, all equal if none is finite. */
    void recoverFromUnderflow(const std::vector<double>& logWBefore);
    /** The workers' counts of the step added to the PDF's. */
    void collectCounts();

    struct State;  //!< what the PDF keeps between steps (src/filter/detail/FilterState.h)
    std::unique_ptr<State> m_state;
};

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::PoseEstimate)
MRPT_FILL_ENUM_CUSTOM_NAME(PoseEstimate::Auto, "Auto");
MRPT_FILL_ENUM_CUSTOM_NAME(PoseEstimate::BestParticle, "BestParticle");
MRPT_FILL_ENUM_CUSTOM_NAME(PoseEstimate::WeightedMean, "WeightedMean");
MRPT_ENUM_TYPE_END()
