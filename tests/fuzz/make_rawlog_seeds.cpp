// SPDX-License-Identifier: BSD-3-Clause
/** @file make_rawlog_seeds.cpp
 * @brief Writes the seed corpus of fuzz_rawlog: small uncompressed rawlogs in each layout
 * acslam reads, and the first entries of a dataset. Run once, by hand, when the corpus needs
 * regenerating:
 *
 *     build-fuzz/tests/fuzz/make_rawlog_seeds tests/fuzz/corpus/fuzz_rawlog \
 *         datasets/paper-world.rawlog
 */
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

using mrpt::obs::CActionCollection;
using mrpt::obs::CActionRobotMovement2D;
using mrpt::obs::CObservationBearingRange;
using mrpt::obs::CSensoryFrame;
using Objects = std::vector<mrpt::serialization::CSerializable::Ptr>;

namespace
{
void write(const std::string& path, const Objects& objects)
{
    mrpt::io::CFileOutputStream f(path);
    auto out = mrpt::serialization::archiveFrom(f);
    for (const auto& o : objects) out << *o;
    std::printf("%s: %zu entries\n", path.c_str(), objects.size());
}

mrpt::Clock::time_point at(double t)
{
    return mrpt::Clock::fromDouble(1000.0 + t);
}

CActionCollection::Ptr odometry(double dx, double dy, double dphi, double t, bool thrun = false)
{
    CActionRobotMovement2D::TMotionModelOptions model;
    if (thrun)
    {
        model.modelSelection = CActionRobotMovement2D::mmThrun;
        model.thrunModel.nParticlesCount = 10;
    }
    CActionRobotMovement2D move;
    move.timestamp = at(t);
    move.computeFromOdometry(mrpt::poses::CPose2D(dx, dy, dphi), model);
    auto acts = CActionCollection::Create();
    acts->insert(move);
    return acts;
}

struct Meas
{
    float range, bearing;
    int32_t id;
};

CObservationBearingRange::Ptr bearingRange(const std::vector<Meas>& ms, double t,
                                           bool covariances = false)
{
    auto o = CObservationBearingRange::Create();
    o->timestamp = at(t);
    o->sensorLabel = "LANDMARKS";
    o->sensor_std_range = 0.05f;
    o->sensor_std_yaw = 0.01f;
    o->minSensorDistance = 0.1f;
    o->maxSensorDistance = 10;
    o->fieldOfView_yaw = 3.14159265f;
    o->validCovariances = covariances;
    for (const auto& m : ms)
    {
        CObservationBearingRange::TMeasurement d;
        d.range = m.range, d.yaw = m.bearing, d.pitch = 0, d.landmarkID = m.id;
        d.covariance.setZero();
        d.covariance(0, 0) = 0.0025, d.covariance(1, 1) = 1e-4;
        o->sensedData.push_back(d);
    }
    return o;
}

CSensoryFrame::Ptr frame(const mrpt::obs::CObservation::Ptr& o)
{
    auto sf = CSensoryFrame::Create();
    sf->insert(o);
    return sf;
}

/** The first `n` entries of a rawlog (plain or gzip), as they are. */
Objects head(const std::string& path, size_t n)
{
    mrpt::io::CFileGZInputStream f(path);
    auto in = mrpt::serialization::archiveFrom(f);
    Objects out;
    for (size_t i = 0; i < n; i++) out.push_back(in.ReadObject());
    return out;
}
}  // namespace

int main(int argc, char** argv)
{
    if (argc < 2)
    {
        std::fprintf(stderr, "usage: %s OUTDIR [DATASET.rawlog]\n", argv[0]);
        return 1;
    }
    try
    {
        const std::string dir = argv[1];
        const float nan = std::numeric_limits<float>::quiet_NaN();
        // SF0, ACT0, SF1, ...: MRPT's simul-landmarks layout, unknown associations.
        write(dir + "/sensory_frame_first.rawlog",
              {frame(bearingRange({{3.0f, 0.2f, -1}, {5.0f, -0.4f, -1}}, 0)), odometry(1, 0, 0, 1),
               frame(bearingRange({{2.1f, 0.3f, -1}, {4.0f, -0.5f, -1}}, 1)),
               odometry(1, 0, 0.1, 2), frame(bearingRange({{1.2f, 0.45f, -1}}, 2))});
        // ACT0, SF0, ...: landmark IDs, per-measurement covariances, a turn.
        write(dir + "/action_first_ids.rawlog",
              {odometry(0.5, 0, 0, 0),
               frame(bearingRange({{3.0f, 0.2f, 1}, {5.0f, -0.4f, 2}}, 0, true)),
               odometry(0.5, 0.1, 0.3, 1),
               frame(bearingRange({{2.6f, 0.0f, 1}, {4.5f, -0.8f, 2}, {6.0f, 1.0f, 3}}, 1, true)),
               odometry(0, 0, -0.3, 2), frame(bearingRange({{2.5f, 0.3f, 1}}, 2, true))});
        // Thrun's motion model (a particle pose PDF in each action), an empty frame.
        write(dir + "/action_first_thrun.rawlog",
              {odometry(1, 0, 0, 0, true), frame(bearingRange({{4.0f, 0.1f, -1}}, 0)),
               odometry(1, 0, 0.2, 1, true), frame(bearingRange({}, 1)),
               odometry(1, 0, 0.2, 2, true), frame(bearingRange({{2.2f, 0.3f, -1}}, 2))});
        // CObservationOdometry + CObservationBearingRange, no frames.
        {
            Objects objs;
            for (int k = 0; k < 4; k++)
            {
                auto odo = mrpt::obs::CObservationOdometry::Create();
                odo->timestamp = at(k);
                odo->odometry = mrpt::poses::CPose2D(0.8 * k, 0.1 * k, 0.05 * k);
                objs.push_back(odo);
                objs.push_back(bearingRange({{4.0f - 0.8f * k, 0.2f, 1}, {6.0f, -0.3f, 2}}, k));
            }
            write(dir + "/observation_only.rawlog", objs);
        }
        // Measurements the reader removes as invalid, next to valid ones.
        write(dir + "/invalid_measurements.rawlog",
              {frame(bearingRange({{3.0f, 0.2f, -1}, {nan, 0.1f, -1}, {-1.0f, 0.0f, -1}}, 0)),
               odometry(1, 0, 0, 1),
               frame(bearingRange({{2.0f, 0.2f, -1}, {50.0f, 0.1f, -1}, {2.0f, 3.1f, -1}}, 1))});
        if (argc > 2) write(dir + "/paper_world_head.rawlog", head(argv[2], 7));
        return 0;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
