// SPDX-License-Identifier: BSD-3-Clause
/** @file Measurements.cpp
 * @brief A sensory frame's bearing-range observations as the step's measurements and sensor
 * views, under the options' sensor overrides.
 */
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>

#include <cmath>
#include <stdexcept>

#include "filter/detail/StepTypes.h"

namespace acslam::step
{
SensorView viewOf(const FastSlamOptions& options, const mrpt::obs::CObservationBearingRange& obs)
{
    const auto& sp = obs.sensorLocationOnRobot;
    SensorView v;
    v.sensor =
        options.sensor_pose_from_rawlog ? TPose2D{sp.x(), sp.y(), sp.yaw()} : options.sensor_pose;
    if (!std::isfinite(v.sensor.x) || !std::isfinite(v.sensor.y) || !std::isfinite(v.sensor.phi))
        throw std::invalid_argument("bearing-range observation with a non-finite sensor pose");
    v.minRange = options.min_range >= 0 ? options.min_range : obs.minSensorDistance;
    v.maxRange = options.max_range > 0 ? options.max_range : obs.maxSensorDistance;
    const double fov = options.field_of_view > 0 ? options.field_of_view : obs.fieldOfView_yaw;
    v.halfFov = fov > 0 ? 0.5 * fov : M_PI;
    v.varRange = options.std_range > 0 ? mrpt::square(options.std_range)
                                       : mrpt::square(obs.sensor_std_range);
    v.varBearing = options.std_bearing > 0 ? mrpt::square(options.std_bearing)
                                           : mrpt::square(obs.sensor_std_yaw);
    return v;
}

std::vector<SensorView> sensorViewsOf(const FastSlamOptions& options,
                                      const mrpt::obs::CSensoryFrame& sf)
{
    std::vector<SensorView> out;
    for (const auto& o : sf)
        if (const auto* obs = dynamic_cast<const mrpt::obs::CObservationBearingRange*>(o.get()))
            out.push_back(viewOf(options, *obs));
    return out;
}

std::vector<Measurement> measurementsOf(const FastSlamOptions& options,
                                        const mrpt::obs::CSensoryFrame& sf, size_t* invalid)
{
    std::vector<Measurement> out;
    for (const auto& o : sf)
    {
        const auto* obs = dynamic_cast<const mrpt::obs::CObservationBearingRange*>(o.get());
        if (!obs) continue;
        const SensorView view = viewOf(options, *obs);
        for (const auto& d : obs->sensedData)
        {
            double varRange = view.varRange, varBearing = view.varBearing, covRB = 0;
            if (obs->validCovariances)
            {
                if (options.std_range <= 0) varRange = d.covariance(0, 0);
                if (options.std_bearing <= 0) varBearing = d.covariance(1, 1);
                if (options.std_range <= 0 && options.std_bearing <= 0) covRB = d.covariance(0, 1);
            }
            if (options.std_range_per_m > 0)
                varRange = mrpt::square(std::sqrt(view.varRange) +
                                        options.std_range_per_m * std::max(0.0, double(d.range)));
            if (!(varRange > 0) || !(varBearing > 0) || !std::isfinite(varRange) ||
                !std::isfinite(varBearing) || !std::isfinite(covRB))
                throw std::invalid_argument(
                    "bearing-range observation without finite, positive range or bearing noise "
                    "(sensor_std_range / sensor_std_yaw): set std_range and std_bearing_deg in "
                    "[FastSLAM]");
            SensorLimits limits;
            limits.maxRange = view.maxRange;
            limits.halfFov = view.halfFov;
            limits.stdRange = std::sqrt(varRange), limits.stdBearing = std::sqrt(varBearing);
            if (checkMeasurement(d.range, d.yaw, limits) != MeasurementFault::None)
            {
                if (invalid) ++*invalid;
                continue;
            }
            Measurement m;
            m.z = {d.range, wrapAngle(d.yaw)};
            m.R << varRange, covRB, covRB, varBearing;
            m.id = d.landmarkID;
            m.sensor = view.sensor;
            m.minRange = view.minRange, m.maxRange = view.maxRange, m.halfFov = view.halfFov;
            if (options.use_landmark_ids && m.id < 0)
                throw std::invalid_argument(
                    "use_landmark_ids = true but a measurement has landmarkID = -1");
            out.push_back(m);
        }
    }
    return out;
}

}  // namespace acslam::step
