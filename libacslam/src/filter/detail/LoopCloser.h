// SPDX-License-Identifier: BSD-3-Clause
/** @file LoopCloser.h
 * @brief Private: the loop-closure check and correction of one particle (LoopCloser) and the
 * types of its named steps, which the tests include from src/.
 */
#pragma once

#include <acslam/filter/JointCompatibility.h>
#include <acslam/filter/LoopClosure.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace acslam
{
/** Where a closure check stopped, or what it decided (ClosureOutcome::verdict). */
enum class ClosureVerdict
{
    Off,            //!< not checked: closure off, no path or map, or a window too small
    JustClosed,     //!< the particle closed a loop too recently (min_travel / 2)
    NoOld,          //!< no old landmark around
    FewCandidates,  //!< fewer than min_pairs observations have a drift-gate candidate
    FewPairs,       //!< the joint match paired fewer than min_pairs
    Insignificant,  //!< the correction is within the match's own uncertainty
    TooLarge,       //!< the correction exceeds max_jump or max_turn
    Chance,         //!< chance alone would give more than max_chance matches as large
    Contradicted,   //!< two or more unpaired measurements fit pre-loop landmarks only uncorrected
    Accepted        //!< a closure: apply() it
};

/** What one particle's closure check found and did. */
struct ClosureOutcome
{
    ClosureVerdict verdict = ClosureVerdict::Off;  //!< where the check stopped, or its decision
    /** A joint match of at least min_pairs old landmarks was found (whether or not it asked
     * for a correction). */
    bool detected = false;
    bool accepted = false;               //!< it asked for a significant correction: applied
    size_t step = 0;                     //!< the step it was checked at
    Vector3 delta = Vector3::Zero();     //!< the correction (dx, dy, dphi) of the pose
    Matrix3 driftCov = Matrix3::Zero();  //!< the prior of delta (the drift the path allows)
    /** The step the loop began at: the latest at which a matched landmark had been seen. */
    size_t anchor = 0;
    std::vector<std::pair<uint32_t, uint32_t>> pairs;  //!< (window observation, landmark)
    size_t nodes = 0;                                  //!< joint-search nodes
    bool complete = true;  //!< the joint search ended within its node budget
    /** The number of matches as large as this one that chance alone would give. */
    double chance = 0;
    size_t moved = 0;  //!< landmarks moved by the relaxation
    /** Landmarks merged into older ones: to be erased, descending. */
    std::vector<uint32_t> merged;
    /** Log weight factor of the correction: the odometry prior of the path's deformation,
     * -1/2 delta^T D^-1 delta. */
    double logWeight = 0;
};

/** Where one window observation was made from, as the particle's path tells it. */
struct ObservationPose
{
    TPose2D pose{0, 0, 0};               //!< the pose it was made from
    Matrix3 relative = Matrix3::Zero();  //!< covariance of the current pose relative to it
    bool usable = false;                 //!< false: its step is not in the path
};

/** The window's observation poses (LoopCloser::observationPoses()). */
struct ObservationPoses
{
    std::vector<ObservationPose> from;  //!< one per window observation
    /** The farthest any usable observation can point from the current position [m]. */
    double reach = 0;
};

/** A landmark the drift gate searches: last seen long enough ago. */
struct OldLandmark
{
    uint32_t index;  //!< its index in the map
    Matrix3 D;       //!< the drift since it was last seen, capped (the prior of a correction)
};

/** The landmarks a closure check looks at (LoopCloser::oldLandmarks()). */
struct OldLandmarks
{
    /** The landmarks around, ascending: within reach + max_jump of the current position, or
     * (known IDs) those of the window's IDs. */
    std::vector<uint32_t> near;
    std::vector<OldLandmark> old;  //!< those of `near` that are old, in the same order
};

/** One pairing the drift gate admits. */
struct GateCandidate
{
    double d2;     //!< its squared Mahalanobis distance under the drift
    uint32_t old;  //!< the old landmark (an index into OldLandmarks::old)
};

/** The pairings the drift gate admits (LoopCloser::driftGate()). */
struct DriftGate
{
    /** Per window observation, its candidates, smallest d2 first. */
    std::vector<std::vector<GateCandidate>> candidates;
    size_t withCandidates = 0;  //!< observations with at least one candidate
    static constexpr size_t kNone = SIZE_MAX;
    /** Of the old landmarks the gate pairs with some observation (an index into
     * OldLandmarks::old), the one of the widest drift (trace): the joint match's prior of the
     * correction, which then covers every pairing it may choose; kNone: no candidate. */
    size_t widest = kNone;
};

/** The joint match of the gated pairings (LoopCloser::jointMatch()). */
struct JointMatch
{
    JointProblem problem;  //!< what was searched (its predict() refers to the inputs)
    JointHypothesis best;  //!< what the search found
};

/** The closure check and correction of one particle (stateless; thread-safe).
 *
 * detect() runs the named steps in order: observationPoses(), justClosed(), oldLandmarks(),
 * driftGate(), jointMatch(), chance() (with expectedChanceMatches()) and judge() (with
 * contradictions()); each is public so that it can be tested alone. */
class LoopCloser
{
public:
    /** `gate2`: the largest squared Mahalanobis distance of a single pairing (the filter's
     * association gate). */
    LoopCloser(const LoopClosureOptions& options, double gate2) : m_opt(options), m_gate2(gate2) {}

    /** Looks for a closure at step `step` (the path holds the steps before it) for a particle
     * whose pose prior this step is `prior` (mean and this step's motion covariance), over
     * the observations of `window` (steps <= `step`), given the particle's last `sync`. Known IDs
     * (`indexOfId` given): each observation pairs only with the landmark of its ID. */
    ClosureOutcome detect(const SharedLandmarkMap& map, const SharedPath& path, size_t step,
                          const PoseGaussian& prior, const std::vector<ClosureObservation>& window,
                          const ClosureSync& sync,
                          const std::function<int(int32_t)>* indexOfId) const;

    /** The drift of a particle's pose at step `step` (prior `prior`) relative to a landmark
     * last seen at step `seen`: the smaller of the drift since then along the path and the one
     * through the particle's last sync. */
    static Matrix3 driftSince(const SharedPath& path, size_t step, const PoseGaussian& prior,
                              size_t seen, const ClosureSync& sync, PathNoise noise);

    /** Applies an accepted closure: moves `prior` by the correction; CorrectMap: relaxes the
     * path of the steps (anchor, step) and moves the landmarks created on it, then lists in
     * `out.merged` those that coincide with older ones (after merging them into those). */
    void apply(ClosureOutcome& out, SharedLandmarkMap& map, SharedPath& path, size_t step,
               PoseGaussian& prior, bool knownIds) const;

    /** Whether the robot has driven min_travel (`sensorTravel` if that option is 0) since the
     * step `seen` along `path`: a landmark last seen then may be old. */
    bool leftBehind(const SharedPath& path, size_t seen, double sensorTravel) const;

    const LoopClosureOptions& options() const { return m_opt; }

    /** Step (a): where each window observation was made from and the covariance of the
     * current pose (prior `prior` at step `step`) relative to that pose: this step's from the
     * prior's mean (relative covariance zero), an earlier step's from its path pose (the
     * path's drift since it plus the prior's covariance); a step not in the path is unusable.
     * `reach`: the largest distance from the prior's position to an observation's pose plus
     * its range plus its sensor's offset. */
    ObservationPoses observationPoses(const SharedPath& path, size_t step,
                                      const PoseGaussian& prior,
                                      const std::vector<ClosureObservation>& window) const;

    /** Whether the particle's last accepted closure (`sync.closed`) is less than half of
     * min_travel (0: twice the window's largest sensor range) behind along the path. */
    bool justClosed(const SharedPath& path, size_t step, const ClosureSync& sync,
                    const std::vector<ClosureObservation>& window) const;

    /** Step (b): the landmarks around (within `reach` + max_jump of the prior's position, or
     * with known IDs those of the window's IDs) and those of them that are old: not seen at
     * the last step, left behind (leftBehind()), each with capped(driftSince()). */
    OldLandmarks oldLandmarks(const SharedLandmarkMap& map, const SharedPath& path, size_t step,
                              const PoseGaussian& prior,
                              const std::vector<ClosureObservation>& window,
                              const ClosureSync& sync, const std::function<int(int32_t)>* indexOfId,
                              double reach) const;

    /** Step (c): per usable observation, the old landmarks (of its ID when `knownIds`) whose
     * drift matters (it widens the usual innovation covariance by more than drift_ratio in
     * some direction, else the usual association finds them) and whose innovation passes
     * the association gate under the usual covariance plus the drift's. */
    DriftGate driftGate(const SharedLandmarkMap& map, const PoseGaussian& prior,
                        const std::vector<ClosureObservation>& window,
                        const ObservationPoses& poses, const std::vector<OldLandmark>& old,
                        bool knownIds) const;

    /** Step (d): JCBB (jointCompatibility()) over the gated pairings, with a correction of
     * the current pose that moves every observation pose rigidly about the current
     * position, and the drift of the gate's widest candidate (DriftGate::widest) as its
     * prior. The problem's predict() refers to the arguments, which must outlive the result. */
    JointMatch jointMatch(const SharedLandmarkMap& map, const PoseGaussian& prior,
                          const std::vector<ClosureObservation>& window,
                          const ObservationPoses& poses, const std::vector<OldLandmark>& old,
                          const DriftGate& gate) const;

    /** Step (e): the number of matches as large as `match.best` that chance alone would give
     * among `oldCount` old landmarks within `reach` + max_jump: expectedChanceMatches() of
     * the gate's candidates and each pairing's gate area, pi gate2 r sqrt(det S) (the
     * association gate in range and bearing, the bearing's extent times the range r, S the
     * innovation covariance under the match's correction). */
    double chance(const JointMatch& match, const DriftGate& gate, size_t oldCount, double reach,
                  const std::vector<ClosureObservation>& window) const;

    /** The chance estimate's formula: with density = oldCount / (pi radius^2), the seeds
     * (`seeds` candidate pairings, any two of which fix a correction: seeds^2 / 2) times, for
     * each further pairing (the smallest areas but two, ascending), the chance
     * min(1, density area) that an old landmark falls in its gate, times the ways of choosing
     * them among the other observations with candidates, C(withCandidates - 2, pairs - 2). */
    static double expectedChanceMatches(size_t oldCount, double radius, size_t seeds,
                                        size_t withCandidates, std::vector<double> areas);

    /** Step (f): the acceptance test of a joint match `best` whose chance estimate is
     * `chance`: the correction is significant (its squared Mahalanobis distance under the
     * match's covariance above the chi-square quantile of joint_probability, 3 dof), within
     * max_jump and max_turn, chance <= max_chance (unknown IDs only), and fewer than two
     * contradictions (`contradictions` is called only if all else passes). The first failure
     * is returned, else Accepted. */
    ClosureVerdict judge(const JointHypothesis& best, double chance, bool knownIds,
                         const std::function<size_t()>& contradictions) const;

    /** This step's unpaired measurements (of `out`, a detected match) that fit a landmark of
     * `near` created before the loop began (born <= out.anchor) at the prior pose but none
     * at the corrected one. */
    size_t contradictions(const SharedLandmarkMap& map, const std::vector<uint32_t>& near,
                          const ClosureOutcome& out, const PoseGaussian& prior,
                          const std::vector<ClosureObservation>& window) const;

    /** The drift `D` with its position and heading standard deviations capped at a third of
     * max_jump and max_turn, keeping its correlations. */
    Matrix3 capped(const Matrix3& D) const;

private:
    void splitCorrection(const ClosureOutcome& out, const SharedPath& path, size_t a, size_t step,
                         const PoseGaussian& prior, std::vector<Vector3>& change) const;
    void relax(ClosureOutcome& out, SharedLandmarkMap& map, SharedPath& path, size_t step,
               const PoseGaussian& prior) const;
    void merge(ClosureOutcome& out, SharedLandmarkMap& map,
               const std::vector<uint32_t>& moved) const;

    LoopClosureOptions m_opt;
    double m_gate2;
};

}  // namespace acslam
