// SPDX-License-Identifier: BSD-3-Clause
/** @file Importers.cpp
 * @brief Victoria Park and UTIAS MRCLAM raw files to acslam Datasets.
 */
#include <acslam/data/Importers.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/system/datetime.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/detail/mrclam_files.h"
#include "data/detail/odometry.h"
#include "data/detail/raw_files.h"
#include "data/detail/text_rows.h"
#include "data/detail/victoria_park_files.h"

namespace acslam
{
using mrpt::obs::CObservationBearingRange;

MotionModelParameters victoriaParkMotionModel()
{
    MotionModelParameters m;
    m.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
    m.gaussianModel.a1 = 0.1;                        // [m/m]
    m.gaussianModel.a2 = mrpt::RAD2DEG(0.001);       // [m/rad] (MRPT's default)
    m.gaussianModel.a3 = mrpt::DEG2RAD(1.5);         // [rad/m]
    m.gaussianModel.a4 = 0.05;                       // [rad/rad] (MRPT's default)
    m.gaussianModel.minStdXY = 0.01;                 // [m] (MRPT's default)
    m.gaussianModel.minStdPHI = mrpt::DEG2RAD(0.2);  // [rad] (MRPT's default)
    return m;
}

MotionModelParameters mrclamMotionModel()
{
    MotionModelParameters m;
    m.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
    m.gaussianModel.a1 = 0.05;          // [m/m]
    m.gaussianModel.a2 = 0.035;         // [m/rad]
    m.gaussianModel.a3 = 0.37;          // [rad/m]
    m.gaussianModel.a4 = 0.6;           // [rad/rad]
    m.gaussianModel.minStdXY = 0.001;   // [m]
    m.gaussianModel.minStdPHI = 0.002;  // [rad]
    return m;
}

namespace
{
using detail::at;
using detail::inDir;
using detail::integerIn;
using detail::number;
using detail::requireColumns;
using detail::requireCsvHeader;
using detail::requireIncreasing;

void requireOption(bool ok, const std::string& what)
{
    if (!ok) throw std::invalid_argument(what);
}

using detail::PiecewiseOdometry;
using detail::unicycleArc;

/** A frame with one bearing-range observation stamped `time` [s]. */
struct Frame
{
    mrpt::obs::CSensoryFrame::Ptr frame;
    CObservationBearingRange::Ptr obs;
};
Frame makeFrame(double time, const std::string& label, double stdRange, double stdBearing,
                double maxRange, double fov)
{
    Frame f;
    f.obs = CObservationBearingRange::Create();
    f.obs->sensorLabel = label;
    f.obs->timestamp = mrpt::Clock::fromDouble(time);
    f.obs->minSensorDistance = 0;
    f.obs->maxSensorDistance = static_cast<float>(maxRange);
    f.obs->fieldOfView_yaw = static_cast<float>(fov);
    f.obs->fieldOfView_pitch = 0;
    f.obs->sensor_std_range = static_cast<float>(stdRange);
    f.obs->sensor_std_yaw = static_cast<float>(stdBearing);
    f.obs->sensor_std_pitch = 0;
    f.obs->validCovariances = false;
    f.frame = mrpt::obs::CSensoryFrame::Create();
    f.frame->insert(f.obs);
    return f;
}

void addMeasurement(CObservationBearingRange& obs, double range, double bearing, int32_t id)
{
    CObservationBearingRange::TMeasurement m;
    m.range = static_cast<float>(range);
    m.yaw = static_cast<float>(wrapAngle(bearing));
    m.pitch = 0;
    m.landmarkID = id;
    obs.sensedData.push_back(m);
}

void requireMotionModel(const MotionModelParameters& m)
{
    const auto& g = m.gaussianModel;
    for (const double x : {g.a1, g.a2, g.a3, g.a4, g.minStdXY, g.minStdPHI})
        requireOption(std::isfinite(x) && x >= 0,
                      "motion model: Gaussian parameters must be finite and >= 0");
}

using detail::CarSample;
using detail::ScanRows;
}  // namespace

VictoriaParkImport importVictoriaPark(const VictoriaParkImportOptions& o)
{
    requireOption(!o.dir.empty(), "Victoria Park import: no folder given");
    requireOption(std::isfinite(o.std_range_m) && o.std_range_m > 0,
                  "Victoria Park import: std_range_m must be > 0");
    requireOption(std::isfinite(o.std_bearing_rad) && o.std_bearing_rad > 0,
                  "Victoria Park import: std_bearing_rad must be > 0");
    requireOption(std::isfinite(o.max_range_m) && o.max_range_m > 0,
                  "Victoria Park import: max_range_m must be > 0");
    requireOption(std::isfinite(o.a) && std::isfinite(o.b) && std::isfinite(o.H) &&
                      std::isfinite(o.L) && o.L > 0,
                  "Victoria Park import: car geometry a, b, H must be finite and L > 0");
    requireMotionModel(o.motion);

    VictoriaParkImport out;

    // Odometry: time, speed of the rear left wheel, steering.
    const std::vector<CarSample> odo =
        detail::readCarOdometry(inDir(o.dir, "odometry.csv"), o.H, o.L);
    std::vector<double> odoTimes;
    for (const CarSample& s : odo) odoTimes.push_back(s.time);

    // Tree detections, grouped by scan.
    const std::vector<ScanRows> scans = detail::readTreeScans(inDir(o.dir, "tree_detections.csv"));

    // One step per scan index; times of scans without detections interpolated.
    PiecewiseOdometry integrator(odoTimes);
    const auto piece = [&](size_t k, double dt)
    {
        // The laser sits at (a, b, 0) on the axle frame: its motion is S^-1 (+) axle (+) S.
        const CarSample& s = odo[k];
        return detail::mountedIncrement(detail::carAxleArc(s.speed, s.steering, o.H, o.L, dt), o.a,
                                        o.b);
    };
    Dataset& d = out.dataset;
    double previousTime = scans.front().time;
    size_t next = 0;  // scans[next] is the next listed scan
    for (long long index = scans.front().index; index <= scans.back().index; index++)
    {
        double time;
        const ScanRows* rows = nullptr;
        if (scans[next].index == index)
        {
            rows = &scans[next];
            time = rows->time;
            next++;
        }
        else
        {
            const ScanRows& a = scans[next - 1];
            const ScanRows& b = scans[next];
            time = a.time + (b.time - a.time) * static_cast<double>(index - a.index) /
                                static_cast<double>(b.index - a.index);
            out.scansWithoutDetections++;
        }
        const TPose2D inc =
            d.steps.empty() ? TPose2D{0, 0, 0} : integrator.increment(previousTime, time, piece);
        previousTime = time;

        Frame f = makeFrame(time, "TREES", o.std_range_m, o.std_bearing_rad, o.max_range_m, M_PI);
        if (rows)
            for (const auto& [range, bearing] : rows->rangeBearing)
            {
                if (range > o.max_range_m)
                {
                    out.detectionsBeyondMaxRange++;
                    continue;
                }
                addMeasurement(*f.obs, range, bearing, -1);
                out.maxRange = std::max(out.maxRange, range);
                out.detections++;
            }
        d.steps.push_back({time, odometryAction(inc, o.motion, time), f.frame});
    }
    out.scans = d.steps.size();

    if (!o.references) return out;

    std::vector<StampedPose> gps = detail::readGps(inDir(o.dir, "gps.csv"));
    d.references.emplace_back("gps", std::move(gps));

    const std::string posesPath = inDir(o.dir, "isam2_reference_poses.txt");
    detail::forEachRow(posesPath,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 3, "x y theta", posesPath, line);
                           out.isam2Poses.push_back({v[0], v[1], v[2]});
                       });
    if (out.isam2Poses.empty()) throw std::runtime_error(posesPath + ": no rows");
    const std::string lmPath = inDir(o.dir, "isam2_reference_landmarks.txt");
    detail::forEachRow(lmPath,
                       [&](const std::vector<double>& v, size_t line)
                       {
                           requireColumns(v, 2, "x y", lmPath, line);
                           out.isam2Landmarks.push_back(
                               {v[0], v[1], static_cast<int64_t>(out.isam2Landmarks.size())});
                       });
    if (out.isam2Landmarks.empty()) throw std::runtime_error(lmPath + ": no rows");
    return out;
}

// ------------------------------------------------------------------ UTIAS MRCLAM
namespace
{
using detail::kMrclamRobots;

using Velocity = detail::MrclamVelocity;

/** Vicon pose at t by linear interpolation (shortest arc in yaw); t within the samples. */
TPose2D interpolate(const std::vector<StampedPose>& gt, double t)
{
    auto it = std::upper_bound(gt.begin(), gt.end(), t,
                               [](double x, const StampedPose& p) { return x < p.time; });
    if (it == gt.begin()) return gt.front().pose;
    if (it == gt.end()) return gt.back().pose;
    const StampedPose& b = *it;
    const StampedPose& a = *(it - 1);
    const double f = (t - a.time) / (b.time - a.time);
    return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
            wrapAngle(a.pose.phi + f * wrapAngle(b.pose.phi - a.pose.phi))};
}

/** Throws std::invalid_argument naming the first of the options `o` out of its range. */
void checkMrclamOptions(const MrclamImportOptions& o)
{
    requireOption(o.robot >= 1 && o.robot <= kMrclamRobots,
                  "MRCLAM import: robot " + std::to_string(o.robot) + " is not in 1..5");
    requireOption(!o.dir.empty(), "MRCLAM import: no folder given");
    requireOption(std::isfinite(o.std_range_m) && o.std_range_m > 0,
                  "MRCLAM import: std_range_m must be > 0");
    requireOption(std::isfinite(o.std_bearing_rad) && o.std_bearing_rad > 0,
                  "MRCLAM import: std_bearing_rad must be > 0");
    requireOption(std::isfinite(o.max_range_m) && o.max_range_m > 0,
                  "MRCLAM import: max_range_m must be > 0");
    requireOption(std::isfinite(o.field_of_view_rad) && o.field_of_view_rad > 0 &&
                      o.field_of_view_rad <= 2 * M_PI,
                  "MRCLAM import: field_of_view_rad must be in (0, 2 pi]");
    requireOption(std::isfinite(o.odometry_delay_s),
                  "MRCLAM import: odometry_delay_s must be finite");
    requireOption(std::isfinite(o.max_step_interval_s) && o.max_step_interval_s >= 0,
                  "MRCLAM import: max_step_interval_s must be >= 0");
    requireMotionModel(o.motion);
}

/** One robot's odometry and Vicon, and the span of time both cover. */
struct MrclamTracks
{
    std::vector<Velocity> odo;    //!< times + odometry delay
    std::vector<StampedPose> gt;  //!< Vicon, yaw wrapped
    double spanStart, spanEnd;    //!< [s]
};

/** The odometry (its times moved by the delay) and the Vicon poses of robot o.robot; throws
 * when they do not overlap in time. */
MrclamTracks readMrclamTracks(const MrclamImportOptions& o, const std::string& robot)
{
    MrclamTracks t;
    const std::string odoPath = inDir(o.dir, robot + "_Odometry.dat");
    t.odo = detail::readMrclamOdometry(odoPath);
    for (Velocity& v : t.odo) v.time += o.odometry_delay_s;
    const std::string gtPath = inDir(o.dir, robot + "_Groundtruth.dat");
    t.gt = detail::readMrclamGroundtruth(gtPath, detail::MrclamYaw::Wrapped);
    t.spanStart = std::max(t.odo.front().time, t.gt.front().time);
    t.spanEnd = std::min(t.odo.back().time, t.gt.back().time);
    if (!(t.spanStart <= t.spanEnd))
        throw std::runtime_error(odoPath + ": odometry and " + gtPath + " do not overlap in time");
    return t;
}

/** A step (empty, not yet with its odometry) stamped `t` [s], its frame with an observation
 * of the sensor that `o` describes. */
Frame mrclamFrame(const MrclamImportOptions& o, double t)
{
    return makeFrame(t, "BARCODES", o.std_range_m, o.std_bearing_rad, o.max_range_m,
                     o.field_of_view_rad);
}

/** The measurements of `measPath` inside `span` as steps of out.dataset, one per distinct time,
 * each with the measurements it keeps; the counts of out. */
void addMeasurementSteps(const MrclamImportOptions& o, const std::string& measPath,
                         const std::map<long long, int>& subjectOf, const MrclamTracks& span,
                         MrclamImport& out)
{
    Dataset& d = out.dataset;
    Frame frame;
    for (const detail::MrclamMeasurement& m : detail::readMrclamMeasurements(measPath))
    {
        const auto it = subjectOf.find(m.barcode);
        const auto unknown = [&]
        {
            return at(measPath, m.line) + "barcode " + std::to_string(m.barcode) + " is not in " +
                   inDir(o.dir, "Barcodes.dat");
        };
        if (it == subjectOf.end() && o.unknown_barcodes == UnknownBarcodePolicy::Error)
            throw std::runtime_error(unknown());
        if (m.time < span.spanStart || m.time > span.spanEnd)
        {
            out.measurementsOutsideSpan++;
            continue;
        }
        int32_t id = -1;
        bool keep = true, landmark = false;
        if (it == subjectOf.end())
        {
            out.unknownBarcodes++;
            keep = o.unknown_barcodes == UnknownBarcodePolicy::Clutter;
            out.warnings.push_back(unknown() + (keep ? " (kept as clutter)" : " (dropped)"));
        }
        else if (it->second <= kMrclamRobots)
        {
            out.robotMeasurements++;
            keep = o.robots_as_clutter;
        }
        else
        {
            landmark = true;
            id = o.hide_ids ? -1 : it->second;
        }
        if (d.steps.empty() || m.time != d.steps.back().time)
        {
            frame = mrclamFrame(o, m.time);
            d.steps.push_back({m.time, nullptr, frame.frame});
        }
        if (!keep) continue;
        if (m.range > o.max_range_m || std::abs(wrapAngle(m.bearing)) > o.field_of_view_rad / 2)
        {
            out.outsideSensorLimits++;
            continue;
        }
        if (landmark) out.landmarkMeasurements++;
        addMeasurement(*frame.obs, m.range, m.bearing, id);
    }
    if (d.steps.empty())
        throw std::runtime_error(measPath + ": no measurement between " + number(span.spanStart) +
                                 " and " + number(span.spanEnd) + " s (odometry and Vicon span)");
}

/** Odometry-only steps (empty frames) in the gaps between measurement times longer than
 * o.max_step_interval_s, evenly spaced. */
void fillLongGaps(const MrclamImportOptions& o, const std::string& measPath, MrclamImport& out)
{
    std::vector<DatasetStep> filled;
    for (const DatasetStep& s : out.dataset.steps)
    {
        if (!filled.empty())
        {
            const double t0 = filled.back().time, gap = s.time - t0;
            if (!(gap / o.max_step_interval_s <= 1e6))
                throw std::runtime_error(measPath + ": a gap of " + number(gap) +
                                         " s between measurements at " + number(t0) +
                                         " s (corrupt time stamps?)");
            const auto extra = static_cast<size_t>(std::ceil(gap / o.max_step_interval_s)) - 1;
            for (size_t i = 1; i <= extra; i++)
            {
                const double t = t0 + gap * static_cast<double>(i) / (extra + 1);
                filled.push_back({t, nullptr, mrclamFrame(o, t).frame});
                out.odometryOnlySteps++;
            }
        }
        filled.push_back(s);
    }
    out.dataset.steps = std::move(filled);
}

/** Each step's odometry increment; the true path, the landmarks and the Vicon reference in
 * the first step's frame (out.origin). */
void addOdometryAndTruth(const MrclamImportOptions& o, const MrclamTracks& tracks,
                         const std::vector<TrueLandmark>& landmarks, MrclamImport& out)
{
    Dataset& d = out.dataset;
    const std::vector<Velocity>& odo = tracks.odo;
    const std::vector<StampedPose>& gt = tracks.gt;
    std::vector<double> odoTimes;
    for (const Velocity& v : odo) odoTimes.push_back(v.time);
    PiecewiseOdometry integrator(odoTimes);
    const auto piece = [&](size_t k, double dt) { return unicycleArc(odo[k].v, odo[k].w, dt); };
    out.origin = interpolate(gt, d.steps.front().time);
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        DatasetStep& s = d.steps[k];
        const TPose2D inc =
            k == 0 ? TPose2D{0, 0, 0} : integrator.increment(d.steps[k - 1].time, s.time, piece);
        s.action = odometryAction(inc, o.motion, s.time);
        d.truePath.push_back(between(out.origin, interpolate(gt, s.time)));
    }
    for (const auto& l : landmarks)
    {
        const TPose2D p = between(out.origin, {l.x, l.y, 0});
        d.landmarks.push_back({p.x, p.y, l.id});
    }
    std::vector<StampedPose> vicon;
    for (const auto& p : gt)
        if (p.time >= d.steps.front().time && p.time <= d.steps.back().time)
            vicon.push_back({p.time, between(out.origin, p.pose)});
    d.references.emplace_back("vicon", std::move(vicon));
}
}  // namespace

MrclamImport importMrclam(const MrclamImportOptions& o)
{
    checkMrclamOptions(o);
    MrclamImport out;
    const std::string robot = "Robot" + std::to_string(o.robot);
    const std::map<long long, int> subjectOf = detail::readMrclamBarcodes(o.dir);
    std::vector<TrueLandmark> landmarks;  // world frame for now
    for (const auto& l : detail::readMrclamLandmarks(o.dir))
        landmarks.push_back({l.x, l.y, static_cast<int64_t>(l.subject)});
    const MrclamTracks tracks = readMrclamTracks(o, robot);
    const std::string measPath = inDir(o.dir, robot + "_Measurement.dat");
    addMeasurementSteps(o, measPath, subjectOf, tracks, out);
    if (o.max_step_interval_s > 0) fillLongGaps(o, measPath, out);
    addOdometryAndTruth(o, tracks, landmarks, out);
    return out;
}

}  // namespace acslam
