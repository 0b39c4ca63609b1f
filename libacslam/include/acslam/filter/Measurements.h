// SPDX-License-Identifier: BSD-3-Clause
/** @file Measurements.h
 * @brief A step's inputs as the filter reads them, for consumers outside it (the smoother's
 * floor): the motion model of an action and the range-bearing measurements of a sensory frame,
 * under the [FastSLAM] overrides (motion model, sensor pose, std_range, std_bearing, ...).
 */
#pragma once

#include <acslam/filter/FastSlamOptions.h>
#include <acslam/filter/MotionModel.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/obs_frwds.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace acslam
{
/** The odometry of an action as the filter moves its particles by it: MRPT's best estimate,
 * or (MRPT ranks by the determinant of the covariance and returns none when that is NaN) the
 * first, which MotionModel then rejects; no action or no odometry: no motion. */
MotionModel motionModelOf(const mrpt::obs::CActionCollection* action,
                          const MotionModelOptions& options);

/** One range-bearing measurement with the sensor model the filter weighs it by. */
struct RangeBearingMeasurement
{
    Vector2 z;       //!< (range [m], bearing [rad], wrapped)
    Matrix2 R;       //!< noise covariance [m^2, m rad, rad^2]
    int32_t id;      //!< landmarkID from the observation (-1: unknown)
    TPose2D sensor;  //!< sensor pose on the robot
};

/** The valid measurements of a sensory frame exactly as the filter reads them (its noise and
 * sensor-pose overrides applied, invalid ones skipped and counted into `invalid` if given).
 * Throws std::invalid_argument on a sensor without finite positive noise, a non-finite sensor
 * pose, or (options.use_landmark_ids) a measurement without an ID. */
std::vector<RangeBearingMeasurement> rangeBearingMeasurementsOf(const FastSlamOptions& options,
                                                                const mrpt::obs::CSensoryFrame& sf,
                                                                size_t* invalid = nullptr);

}  // namespace acslam
