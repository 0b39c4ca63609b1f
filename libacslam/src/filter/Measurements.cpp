// SPDX-License-Identifier: BSD-3-Clause
/** @file Measurements.cpp
 * @brief The filter's reading of a step's inputs, public: the same functions the step uses.
 */
#include <acslam/filter/Measurements.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>

#include "filter/detail/StepTypes.h"

namespace acslam
{
MotionModel motionModelOf(const mrpt::obs::CActionCollection* action,
                          const MotionModelOptions& options)
{
    auto odometry = action ? action->getBestMovementEstimation() : nullptr;
    if (action && !odometry)
        odometry = action->getActionByClass<mrpt::obs::CActionRobotMovement2D>();
    return odometry ? MotionModel(*odometry, options) : MotionModel();
}

std::vector<RangeBearingMeasurement> rangeBearingMeasurementsOf(const FastSlamOptions& options,
                                                                const mrpt::obs::CSensoryFrame& sf,
                                                                size_t* invalid)
{
    std::vector<RangeBearingMeasurement> out;
    for (const step::Measurement& m : step::measurementsOf(options, sf, invalid))
        out.push_back({m.z, m.R, m.id, m.sensor});
    return out;
}

}  // namespace acslam
