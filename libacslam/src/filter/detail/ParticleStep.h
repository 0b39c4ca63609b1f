// SPDX-License-Identifier: BSD-3-Clause
/** @file ParticleStep.h
 * @brief Private: one particle's step of FastSlamPdf, as named stages in the order they run
 * (docs/extending.md):
 *  1. prior (Prior.cpp): the pose Gaussian of the motion, drawn or at its mean;
 *  2. closure (Closure.cpp): the loop-closure check against old landmarks, which may move it;
 *  3. associate and correct (Association.cpp, ParticleStep.cpp): each measurement's landmark,
 *     its weight, and the pose correction of the proposal;
 *  4. map (Map.cpp): new landmarks and landmark EKF updates, at once or after the scan;
 *  5. bookkeeping (Bookkeeping.cpp): the drift covariance, landmark existence, tentative
 *     landmarks and the path of loop closure.
 * What differs between the algorithms is their proposal's row of kProposals (ProposalTraits).
 */
#pragma once

#include <acslam/filter/Drift.h>
#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/random/RandomGenerators.h>

#include <array>
#include <vector>

#include "filter/detail/LoopCloser.h"
#include "filter/detail/StepTypes.h"

namespace acslam::step
{
/** How a proposal moves a particle through a step: one row per Proposal. */
struct ProposalTraits
{
    bool drawsPrior;         //!< the prior's mean drawn from the odometry (else its mean)
    bool correctsPose;       //!< each associated, confirmed landmark corrects the pose Gaussian
    bool defersMap;          //!< the map is updated after the scan, from the drawn pose
    bool checksVisibility;   //!< association skips landmarks predicted out of the sensor's view
    bool poseTerm;           //!< association's S has the pose term H_x Sigma H_x^T
    bool poseTermByOption;   //!< ... if pose_uncertainty_in_association
    bool drawsPose;          //!< the final pose is drawn from the corrected Gaussian
    bool drawsPoseByOption;  //!< ... if corrected_pose = Sample
    bool carriesCovariance;  //!< carry_pose_covariance applies
    bool mapsFromMean;       //!< the step maps from the corrected mean (else the drawn pose)
    bool keepsPosterior;     //!< the path keeps the pose Gaussian's covariance (else the noise)
};

/** The rows, indexed by Proposal (Odometry, Sequential, Correction). */
inline constexpr std::array<ProposalTraits, 3> kProposals{{
    // FastSLAM 1.0: the drawn pose is final; the measurements only weigh it.
    {true, false, false, false, false, false, false, false, false, false, false},
    // FastSLAM 2.0: the odometry's mean corrected by each measurement in turn, the pose drawn
    // from the result, the map updated from the drawn pose afterwards.
    {false, true, true, false, true, false, true, false, false, false, true},
    // CESLAM, ACSLAM: the drawn pose corrected by each landmark in turn (eq. 5), each landmark
    // updated from the pose as corrected so far.
    {true, true, false, true, false, true, false, true, true, true, true},
}};

inline const ProposalTraits& traitsOf(Proposal p)
{
    return kProposals[static_cast<size_t>(p)];
}

/** What every particle of one step shares (read-only in the particle loop, but for the
 * thread-safe known-ID table). */
struct StepContext
{
    const FastSlamOptions& options;
    size_t step;      //!< this step's index (0-based)
    double cellSize;  //!< side of every particle's grid cells [m]
    KnownIds& knownIds;
    const std::vector<ClosureObservation>& closureWindow;
    const MotionModel& motion;
    const std::vector<Measurement>& measurements;
    const std::vector<SensorView>& views;  //!< landmark_existence only
    bool closureScreen = false;  //!< the heaviest particle closes a loop: all particles look
};

/** One particle's step (see the file comment), run by one worker with its own scratch. */
class ParticleStep
{
public:
    ParticleStep(const StepContext& ctx, Scratch& scratch);

    /** Moves p and updates its map; returns the log-likelihood of this step's measurements
     * (the PDF weighs it, flattened). */
    double run(FastSlamParticle& p, mrpt::random::CRandomGenerator& rng);

private:
    // 1. prior (Prior.cpp)
    /** The step's prior pose Gaussian of p: mean drawn from the odometry (or its mean),
     * covariance the motion `noise` in the world frame (plus, carry_pose_covariance, the last
     * step's moved by the odometry). */
    PoseGaussian prior(const FastSlamParticle& p, const Matrix3& noise,
                       mrpt::random::CRandomGenerator& rng) const;

    // 2. closure (Closure.cpp)
    /** Loop closure (options.closure): checks the window's measurements against p's old
     * landmarks from its prior `pose` and applies what it finds (moves `pose`; CorrectMap:
     * relaxes p's path and map). Returns the log weight factor. */
    double closeLoop(FastSlamParticle& p, PoseGaussian& pose);

    // 3. associate and correct (ParticleStep.cpp, Association.cpp)
    /** Every measurement associated, weighed and applied: the pose corrected (correctsPose),
     * the map updated at once or its updates queued (defersMap). Returns the log-likelihood. */
    double associateAndCorrect(FastSlamParticle& p, PoseGaussian& pose, DriftUpdate& drift);
    /** The particle's pose after the corrections: drawn from, or the mean of, `pose`. */
    void settlePose(FastSlamParticle& p, const PoseGaussian& pose,
                    mrpt::random::CRandomGenerator& rng) const;
    bool accepted(double logLik, double mahalanobis2) const;
    /** The log weight factor of an associated measurement (robust when likelihood_dof > 0),
     * counted in meanNis(). */
    double weightOf(const Association& a);
    /** An outlier or ambiguous association is not applied: adds its weight factor to
     * `logLik` and returns true. */
    bool notApplied(const Association& a, const Measurement& m, double& logLik) const;
    double newLandmarkLogWeight(const Measurement& m) const;
    /** Per covariance tier of `map`, a radius about the measured point outside which no
     * landmark can pass the association gate; false: no finite bound (check all). */
    bool gateRadii(const SharedLandmarkMap& map, const Matrix3* poseCov, const Measurement& m,
                   std::array<double, SharedLandmarkMap::kTiers>& radius) const;
    /** m against landmark i seen from the sensor's world pose `sw` (prediction, Q, likelihood
     * with S including H_x poseCov H_x^T when poseCov is given); false: the visibility check
     * skips it. */
    bool evaluateLandmark(const FastSlamParticle& p, const SensorInWorld& sw,
                          const Matrix3* poseCov, const Measurement& m, size_t i,
                          bool checkVisibility, Association& out) const;
    /** The most likely landmark for `m` seen from `x` that passes the gate (known IDs: the
     * landmark with m's ID, an outlier when beyond known_id_gate). `measurement` other than
     * kNoPairs: every gated candidate is also added to scratch.pairs under that index. */
    Association associate(const FastSlamParticle& p, const TPose2D& x, const Matrix3* poseCov,
                          const Measurement& m, uint32_t measurement = kNoPairs);
    /** The order in which the scan's measurements are applied (scratch.order) and, with
     * exclusive_association (unknown IDs), their joint association at the prior pose
     * (scratch.plan): the gated pairs assigned most likely first, so that no landmark takes
     * two measurements of one scan. */
    void planScan(const FastSlamParticle& p, const TPose2D& x, const Matrix3* poseCov);
    /** Measurement j's association: planScan()'s, predicted from the pose as corrected so far,
     * or, without a plan, associate(). */
    Association associateInScan(const FastSlamParticle& p, const TPose2D& x, const Matrix3* poseCov,
                                const Measurement& m, uint32_t j);

    // 4. map (Map.cpp)
    /** Measurement m applied to p's map from pose x: a new landmark (index < 0), else the EKF
     * update of landmark `index`. */
    void applyToMap(FastSlamParticle& p, int index, const TPose2D& x, const Measurement& m)
    {
        if (index < 0)
            addLandmark(p, x, m);
        else
            updateLandmarkAt(p, static_cast<size_t>(index), x, m);
    }
    void addLandmark(FastSlamParticle& p, const TPose2D& x, const Measurement& m);
    /** EKF update of landmark `index` of `p` with m, predicted from pose x. */
    void updateLandmarkAt(FastSlamParticle& p, size_t index, const TPose2D& x,
                          const Measurement& m);
    /** The map updates FastSLAM 2.0 defers to the end of the scan, from the drawn pose. */
    void applyDeferred(FastSlamParticle& p);

    // 5. bookkeeping (Bookkeeping.cpp)
    /** Landmark i was associated this step: its score (landmark_existence), its hit count
     * (tentative_hits; not counted without). */
    void markSeen(FastSlamParticle& p, size_t i);
    /** tentative_hits: whether landmark i is not yet confirmed. */
    bool isTentative(const FastSlamParticle& p, int i) const
    {
        return m_opt.tentative_hits > 0 && i >= 0 && p.landmarks[i].hits < m_opt.tentative_hits;
    }
    /** After the map: the drift covariance's reset, the path of loop closure (the pose
     * `mapped` the step mapped from, the motion `noise` it added), landmark existence and
     * tentative landmarks. */
    void bookkeeping(FastSlamParticle& p, const DriftUpdate& drift, const Matrix3& noise);
    /** Loop closure on: records this step into p's path. */
    void recordPath(FastSlamParticle& p, const TPose2D& mapped, const Matrix3& noise);
    /** landmark_existence: negative evidence for the landmarks in view that were not seen (but
     * for those created this step), and removal of those that fall below the threshold.
     * Returns the count removed. */
    size_t updateExistence(FastSlamParticle& p);
    /** tentative_hits: removes the tentative landmarks whose window has ended. Returns the
     * count removed. */
    size_t expireTentative(FastSlamParticle& p);

    const StepContext& m_ctx;
    const FastSlamOptions& m_opt;
    Scratch& m_scratch;
    const ProposalTraits& m_traits;
    const bool m_poseTerm;   //!< resolved: association's S has the pose term
    const bool m_drawsPose;  //!< resolved: the final pose is drawn
};

/** Removes the landmarks `indices` (sorted descending, unique) from p's map, keeping
 * p.tentative's indices valid; throws std::logic_error with known IDs (see KnownIds). */
void eraseLandmarks(const FastSlamOptions& options, FastSlamParticle& p,
                    const std::vector<uint32_t>& indices);

/** The loop closer of the options (its single-pairing gate from the association gate). */
LoopCloser loopCloserFor(const FastSlamOptions& options);
/** The closure check of p at its prior `pose` (nothing if p started no landmark lately). */
ClosureOutcome detectClosure(const StepContext& ctx, const FastSlamParticle& p,
                             const PoseGaussian& pose);
/** The window of loop closure after step `step`: its measurements and those of the window's
 * earlier steps (as every particle sees them). */
void updateClosureWindow(const FastSlamOptions& options, size_t step,
                         const std::vector<Measurement>& measurements,
                         std::vector<ClosureObservation>& window);

}  // namespace acslam::step
