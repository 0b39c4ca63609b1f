// SPDX-License-Identifier: BSD-3-Clause
/** @file LoopClosure.h
 * @brief Loop closure for one particle of a Rao-Blackwellized landmark filter: a joint match
 * of the recent measurements against the landmarks the particle last saw long ago, under the
 * drift its path allows since then; the particle moved to the matched pose; its path since
 * the loop began relaxed, the landmarks it mapped on that stretch moved with it, and those
 * that then coincide with old ones merged. Public: the options and what a particle keeps; the
 * check itself (LoopCloser) is private to the filter (src/filter/detail/LoopCloser.h).
 */
#pragma once

#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/SharedLandmarkMap.h>
#include <acslam/filter/SharedPath.h>
#include <mrpt/typemeta/TEnumType.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace acslam
{
/** What a particle does when its measurements close a loop. */
enum class LoopClosureMode
{
    None,       //!< nothing: old landmarks are found only inside the usual gate
    Relocate,   //!< the particle's pose moves to the matched pose; its map stays as it is
    CorrectMap  //!< Relocate, and the path since the loop began is relaxed with its landmarks
};

/** How CorrectMap spreads a closing correction over the loop's path. */
enum class Relaxation
{
    /** The linear smoother of the odometry chain: step k moves by C_kt C^-1 delta (C_kt the
     * path's cross-covariance of step k's pose with the current one). */
    Chain,
    /** The heading correction in proportion to each step's heading noise (each displacement
     * turned with it), then the position left in proportion to each step's position noise. */
    Split
};

/** Loop-closure settings ([FastSLAM] keys loop_closure and closure_*). */
struct LoopClosureOptions
{
    LoopClosureMode mode = LoopClosureMode::CorrectMap;
    /** Pairings of one joint match needed to close a loop (with known IDs too: one pairing
     * leaves most of the correction to the drift prior). */
    unsigned min_pairs = 3;
    /** Steps of measurements matched jointly (1: this step's scan), each from its path pose. */
    unsigned window = 1;
    /** Old landmarks are looked for within this distance of where the window's measurements
     * could be [m]: the largest correction a closure can make. */
    double max_jump = 15;
    /** The largest heading correction a closure can make [rad]; INI key in degrees. With
     * max_jump, caps the drift the path allows at a third of each. */
    double max_turn = 10 * M_PI / 180;
    /** A landmark is old only once the robot has driven this far since it last saw it (it
     * left and came back) [m]; 0: twice the sensor's maximum range (none if unlimited). */
    double min_travel = 0;
    /** A landmark is old (searched with the drift gate, not the usual one) when the drift
     * since it was last seen widens its innovation covariance by more than this factor in
     * some direction (the largest eigenvalue of S^-1 H D H^T). */
    double drift_ratio = 3;
    /** Chi-square quantile of the joint test and of the significance of the correction. */
    double joint_probability = 0.999;
    unsigned max_nodes = 2000;  //!< joint search budget per particle and step
    /** A match is applied only if chance alone would give fewer matches as large as it (in
     * the gates it was found in, among the old landmarks around) than this. */
    double max_chance = 0.01;
    /** CorrectMap: a landmark moved by the relaxation merges with an old one within this
     * Mahalanobis distance (sum of both covariances) [sigma]; 0: no merging. */
    double merge_sigma = 3;
    /** CorrectMap: a moved landmark's covariance grows by what the correction leaves
     * uncertain about the pose it was created from, so that later sightings can move it. */
    bool inflate = false;
    /** The per-step noise whose sum bounds the drift (the gate of old landmarks). */
    PathNoise drift_noise = PathNoise::Motion;
    Relaxation relax = Relaxation::Chain;  //!< CorrectMap: how the correction is spread
    /** CorrectMap: the per-step noise the relaxation spreads the correction by. */
    PathNoise relax_noise = PathNoise::Posterior;
    /** Steps of path each particle keeps (loops longer than this are relaxed from its start);
     * 0: all. */
    unsigned path_window = 10000;
};

/** One measurement of the closure window, as every particle sees it. */
struct ClosureObservation
{
    size_t step;      //!< the step it was made at
    Vector2 z;        //!< (range, bearing)
    Matrix2 R;        //!< noise covariance
    TPose2D sensor;   //!< sensor pose on the robot
    int32_t id;       //!< landmarkID (-1: unknown)
    double maxRange;  //!< the sensor's maximum range [m]; <= 0: unlimited
};

/** The last time a particle associated landmarks it had not seen for a while: at step `step`
 * its pose was tied to landmarks last seen at step `seen`, so that its drift relative to a
 * landmark last seen at s is at most its drift since `step` plus the path's between `seen`
 * and s. */
struct ClosureSync
{
    uint32_t step = UINT32_MAX;  //!< UINT32_MAX: none
    uint32_t seen = 0;
    /** The particle's last accepted closure (UINT32_MAX: none): no other is looked for until
     * the robot has driven min_travel / 2 since. */
    uint32_t closed = UINT32_MAX;
};

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::Relaxation)
MRPT_FILL_ENUM_CUSTOM_NAME(Relaxation::Chain, "Chain");
MRPT_FILL_ENUM_CUSTOM_NAME(Relaxation::Split, "Split");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::PathNoise)
MRPT_FILL_ENUM_CUSTOM_NAME(PathNoise::Motion, "Motion");
MRPT_FILL_ENUM_CUSTOM_NAME(PathNoise::Posterior, "Posterior");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::LoopClosureMode)
MRPT_FILL_ENUM_CUSTOM_NAME(LoopClosureMode::None, "None");
MRPT_FILL_ENUM_CUSTOM_NAME(LoopClosureMode::Relocate, "Relocate");
MRPT_FILL_ENUM_CUSTOM_NAME(LoopClosureMode::CorrectMap, "CorrectMap");
MRPT_ENUM_TYPE_END()
