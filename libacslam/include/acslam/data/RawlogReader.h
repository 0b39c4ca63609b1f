// SPDX-License-Identifier: BSD-3-Clause
/** @file RawlogReader.h
 * @brief Reads an MRPT rawlog (sensory-frame first, action first, or observation-only) into
 * filter steps that line up one to one with ground-truth rows.
 */
#pragma once

#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/system/datetime.h>

#include <functional>
#include <string>
#include <vector>

namespace acslam
{
/** One filter step: the odometry since the previous step and the observations at this one. */
struct Step
{
    mrpt::obs::CActionCollection::Ptr action;  //!< null: no odometry (first step)
    mrpt::obs::CSensoryFrame::Ptr frame;       //!< never null
    mrpt::Clock::time_point timestamp;         //!< of the bearing-range observation
    size_t entry = 0;                          //!< rawlog entry (0-based) that made this step
};

/** Called after each step of a replay with the steps done and the rawlog's step count;
 * returning false stops the replay there (its result is then incomplete). */
using StepObserver = std::function<bool(size_t done, size_t total)>;

/** How a rawlog orders its entries. */
enum class RawlogLayout
{
    SensoryFrameFirst,  //!< SF0, ACT0, SF1, ...: step 0 has no odometry (MRPT's simul-landmarks)
    ActionFirst,        //!< ACT0, SF0, ACT1, SF1, ...
    ObservationOnly     //!< CObservationOdometry + CObservationBearingRange, no frames
};

/** A rawlog read into steps. */
struct Rawlog
{
    std::string path;
    RawlogLayout layout = RawlogLayout::SensoryFrameFirst;
    std::vector<Step> steps;
    size_t entries = 0;       //!< top-level objects in the file
    size_t measurements = 0;  //!< usable bearing-range measurements in all steps
    /** Measurements removed by removeInvalidMeasurements() (not in `measurements`). */
    size_t invalid_measurements = 0;
};

/** Reads `path` (plain or gzip). Every sensory frame (or, in an observation-only rawlog, every
 * CObservationBearingRange) is one step, with the odometry received since the previous step;
 * trailing odometry after the last frame is dropped. In an observation-only rawlog the
 * odometry increment becomes a CActionRobotMovement2D with MRPT's default Gaussian model.
 *
 * Invalid measurements (see removeInvalidMeasurements()) are removed and counted in
 * Rawlog::invalid_measurements: a sensor that lies once does not stop a replay.
 *
 * Throws std::runtime_error naming the file and entry on: a missing, truncated or non-rawlog
 * file; an entry of a class that is neither a frame, an action nor an observation; two actions
 * without a frame between them; a non-finite odometry increment; no odometry or no usable
 * bearing-range measurement at all. */
Rawlog readRawlog(const std::string& path);

/** Removes from `obs` every measurement that checkMeasurement() rejects under the
 * observation's own limits (maxSensorDistance, fieldOfView_yaw, its noise) and returns how
 * many it removed. */
size_t removeInvalidMeasurements(mrpt::obs::CObservationBearingRange& obs);

/** Name of a layout, for logs and metrics. */
std::string toString(RawlogLayout layout);

}  // namespace acslam
