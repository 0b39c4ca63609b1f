// SPDX-License-Identifier: BSD-3-Clause
/** @file rawlog_fixtures.h
 * @brief Small rawlogs written by the tests: good ones in each layout, and broken ones.
 */
#pragma once

#include <acslam/data/RawlogReader.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>

#include <string>
#include <tuple>
#include <vector>

namespace acslam::test
{
/** Writes `objects` as an uncompressed rawlog. */
inline void writeRawlog(const std::string& path,
                        const std::vector<mrpt::serialization::CSerializable::Ptr>& objects)
{
    mrpt::io::CFileOutputStream f(path);
    auto out = mrpt::serialization::archiveFrom(f);
    for (const auto& o : objects) out << *o;
}

/** An odometry action of increment (dx, dy, dphi), MRPT's default Gaussian model. */
inline mrpt::obs::CActionCollection::Ptr odometry(double dx, double dy, double dphi)
{
    mrpt::obs::CActionRobotMovement2D move;
    move.computeFromOdometry(mrpt::poses::CPose2D(dx, dy, dphi),
                             mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
    auto acts = mrpt::obs::CActionCollection::Create();
    acts->insert(move);
    return acts;
}

/** A bearing-range observation of the given (range, bearing) pairs. */
inline mrpt::obs::CObservationBearingRange::Ptr bearingRange(
    const std::vector<std::pair<float, float>>& rb)
{
    auto o = mrpt::obs::CObservationBearingRange::Create();
    o->sensor_std_range = 0.01f;
    o->sensor_std_yaw = 0.002f;
    o->maxSensorDistance = 10;
    for (const auto& [r, b] : rb)
    {
        mrpt::obs::CObservationBearingRange::TMeasurement m;
        m.range = r, m.yaw = b, m.pitch = 0, m.landmarkID = -1;
        o->sensedData.push_back(m);
    }
    return o;
}

inline mrpt::obs::CSensoryFrame::Ptr frameOf(const mrpt::obs::CObservation::Ptr& o)
{
    auto sf = mrpt::obs::CSensoryFrame::Create();
    sf->insert(o);
    return sf;
}

/** A bearing-range frame with the given (range, bearing, id) measurements. */
inline mrpt::obs::CSensoryFrame::Ptr measurementFrame(
    const std::vector<std::tuple<float, float, int32_t>>& z)
{
    auto o = bearingRange({});
    for (const auto& [r, b, id] : z)
    {
        mrpt::obs::CObservationBearingRange::TMeasurement m;
        m.range = r, m.yaw = b, m.pitch = 0, m.landmarkID = id;
        o->sensedData.push_back(m);
    }
    return frameOf(o);
}
}  // namespace acslam::test
