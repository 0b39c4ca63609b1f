// SPDX-License-Identifier: BSD-3-Clause
/** @file StepTypes.h
 * @brief Private: what the stages of a FastSlamPdf step pass between them (measurements, sensor
 * views, associations), the per-worker scratch, and the shared table of known landmark IDs.
 */
#pragma once

#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/obs/obs_frwds.h>

#include <limits>
#include <shared_mutex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace acslam::step
{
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
inline constexpr uint32_t kNoPairs = UINT32_MAX;

/** Buffers of one worker, reused so that the per-measurement loop does not allocate, and the
 * counts it has not yet handed to the PDF. */
struct Scratch
{
    std::vector<uint32_t> candidates;
    std::vector<Pair> pairs;             //!< exclusive_association: the scan's gated pairs
    std::vector<Association> plan;       //!< per measurement; empty: associate each alone
    std::vector<uint32_t> order;         //!< the order the scan's measurements are applied in
    std::vector<uint32_t> taken;         //!< landmarks already assigned in the scan
    std::vector<double> assignedLogLik;  //!< per measurement: its assigned pair's
    std::vector<std::pair<int, const Measurement*>> updates;  //!< deferred map updates
    std::vector<uint32_t> seen;                               //!< landmarks associated in this step
    std::vector<uint32_t> pruned;  //!< landmarks to remove after this step
    size_t prunedTotal = 0;        //!< landmarks removed, not yet added to the total
    size_t outliers = 0;           //!< (particle, measurement) outliers, not yet counted
    double nisSum = 0;             //!< meanNis(): not yet counted
    size_t nisCount = 0;
    ClosureStats closures;  //!< this step's, not yet counted
    /** drift_covariance: the world-frame covariance of the pose new landmarks are mapped
     * from, which they record (anchorLandmark()): the step's drift as predicted, before the
     * step's re-observations reset it (Drift.h says why), plus the pose Gaussian's. */
    Matrix3 mappedFromCov = Matrix3::Zero();
    /** The earliest step in which a landmark associated this step had last been seen. */
    uint32_t oldestSeen = UINT32_MAX;
};

/** Known associations (use_landmark_ids): the landmark index of each ID, one table for all
 * particles. It holds only while every particle creates its landmarks in the same order and
 * none erases one: validate() rejects the options that erase (landmark_existence,
 * tentative_hits), loop closure merges none with known IDs, and eraseLandmarks() is the one
 * guard. Shared by the worker threads; copies as an independent table. */
class KnownIds
{
public:
    KnownIds() = default;
    KnownIds(const KnownIds& o) : m_index(o.m_index) {}
    KnownIds& operator=(const KnownIds& o)
    {
        m_index = o.m_index;
        return *this;
    }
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
    mutable std::shared_mutex m_mutex;
};

/** The view of one bearing-range observation under the options (overrides applied). Throws
 * std::invalid_argument on a non-finite sensor pose. */
SensorView viewOf(const FastSlamOptions& options, const mrpt::obs::CObservationBearingRange& obs);
/** The view of each bearing-range observation of a frame, with or without measurements. */
std::vector<SensorView> sensorViewsOf(const FastSlamOptions& options,
                                      const mrpt::obs::CSensoryFrame& sf);
/** The valid measurements of a sensory frame under the options (overrides applied);
 * `invalid`, if given, is increased by the number skipped as invalid. Throws
 * std::invalid_argument on a sensor without finite positive noise or a non-finite pose. */
std::vector<Measurement> measurementsOf(const FastSlamOptions& options,
                                        const mrpt::obs::CSensoryFrame& sf,
                                        size_t* invalid = nullptr);

}  // namespace acslam::step
