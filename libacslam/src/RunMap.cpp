// SPDX-License-Identifier: BSD-3-Clause
/** @file RunMap.cpp
 * @brief A run's map as Fig. 2 data, as an MRPT scene, and both written as files.
 */
#include <acslam/RunMap.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/opengl/CGridPlaneXY.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/stock_objects.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace acslam
{
MapFigure mapFigureOf(const SlamResult& r, const RunInputs& in, const std::string& title)
{
    if (r.steps.empty() || r.steps.size() > in.rawlog.steps.size())
        throw std::invalid_argument("mapFigureOf: " + std::to_string(r.steps.size()) +
                                    " steps for a rawlog of " +
                                    std::to_string(in.rawlog.steps.size()));
    MapFigure f;
    f.title = title;
    for (const auto& g : r.groundTruth)
        if (g) f.truePath.push_back(*g);
    for (const auto& s : r.steps) f.estimatedPath.push_back(s.pose);
    f.particles = r.finalParticles;
    const bool haveTruth = !r.groundTruth.empty() && r.groundTruth.back();
    f.robot = haveTruth ? *r.groundTruth.back() : r.steps.back().pose;
    for (const auto& l : r.trueLandmarks) f.trueLandmarks.emplace_back(l.x, l.y);
    f.estimatedLandmarks = r.landmarks;
    f.note = r.note;
    // The last step's rays from the robot (an interrupted run's last step is not the rawlog's).
    const auto& frame = *in.rawlog.steps[r.steps.size() - 1].frame;
    if (const auto scan = frame.getObservationByClass<mrpt::obs::CObservation2DRangeScan>())
    {
        const TPose2D l =
            compose(f.robot, {scan->sensorPose.x(), scan->sensorPose.y(), scan->sensorPose.yaw()});
        const size_t n = scan->getScanSize();
        for (size_t i = 0; i < n; i++)
        {
            if (!scan->getScanRangeValidity(i)) continue;
            const double a =
                l.phi - scan->aperture / 2 + scan->aperture * i / std::max<size_t>(1, n - 1);
            const double rr = scan->getScanRange(i);
            f.sensorRays.emplace_back(l.x + rr * std::cos(a), l.y + rr * std::sin(a));
        }
    }
    else if (const auto br = frame.getObservationByClass<mrpt::obs::CObservationBearingRange>())
    {
        const auto& sp = br->sensorLocationOnRobot;
        const TPose2D s = compose(f.robot, {sp.x(), sp.y(), sp.yaw()});
        for (const auto& m : br->sensedData)
            f.sensorRays.emplace_back(s.x + m.range * std::cos(s.phi + m.yaw),
                                      s.y + m.range * std::sin(s.phi + m.yaw));
    }
    return f;
}

namespace
{
using namespace mrpt::opengl;

bool finite(double x, double y)
{
    return std::isfinite(x) && std::isfinite(y);
}

template <typename T>
void paint(T& obj, const Rgb& c, const char* name)
{
    obj.setColor_u8(c.r, c.g, c.b);
    obj.setName(name);
}

CSetOfLines::Ptr pathLines(const std::vector<TPose2D>& path, const Rgb& c, const char* name,
                           float width)
{
    auto lines = CSetOfLines::Create();
    for (size_t k = 1; k < path.size(); k++)
        if (finite(path[k - 1].x, path[k - 1].y) && finite(path[k].x, path[k].y))
            lines->appendLine(path[k - 1].x, path[k - 1].y, 0, path[k].x, path[k].y, 0);
    lines->setLineWidth(width);
    paint(*lines, c, name);
    return lines;
}
/** A landmark's 95 % ellipse (ellipse95(), as Fig. 2 draws it), a closed polygon of
 * kEllipseSegments lines. */
CSetOfLines::Ptr ellipseLines(const Landmark& l)
{
    const EllipseAxes a = ellipse95(l.cov);
    const double c = std::cos(a.angle), s = std::sin(a.angle);
    const auto at = [&](size_t i)
    {
        const double t = 2 * M_PI * static_cast<double>(i) / scene_objects::kEllipseSegments;
        const double u = a.major * std::cos(t), v = a.minor * std::sin(t);
        return mrpt::math::TPoint3D(l.mean.x() + c * u - s * v, l.mean.y() + s * u + c * v, 0);
    };
    auto lines = CSetOfLines::Create();
    for (size_t i = 0; i < scene_objects::kEllipseSegments; i++)
        lines->appendLine(at(i), at(i + 1));
    paint(*lines, colours::kEstimatedLandmark, scene_objects::kLandmarkEllipse);
    return lines;
}
}  // namespace

COpenGLScene::Ptr mapScene(const MapFigure& f)
{
    namespace names = scene_objects;
    auto scene = COpenGLScene::Create();
    // The ground grid spans everything drawn (a 1 m margin, whole metres).
    double minX = f.robot.x, maxX = f.robot.x, minY = f.robot.y, maxY = f.robot.y;
    const auto grow = [&](double x, double y)
    {
        if (!finite(x, y)) return;
        minX = std::min(minX, x), maxX = std::max(maxX, x);
        minY = std::min(minY, y), maxY = std::max(maxY, y);
    };
    for (const auto* path : {&f.truePath, &f.estimatedPath, &f.particles})
        for (const auto& p : *path) grow(p.x, p.y);
    for (const auto& p : f.trueLandmarks) grow(p.x(), p.y());
    for (const auto& l : f.estimatedLandmarks) grow(l.mean.x(), l.mean.y());
    {
        auto grid = CGridPlaneXY::Create(std::floor(minX - 1), std::ceil(maxX + 1),
                                         std::floor(minY - 1), std::ceil(maxY + 1), 0, 1);
        paint(*grid, Rgb{200, 200, 200}, names::kGround);
        scene->insert(grid);
    }
    if (!f.sensorRays.empty())
    {
        auto rays = CSetOfLines::Create();
        for (const auto& p : f.sensorRays)
            if (finite(p.x(), p.y())) rays->appendLine(f.robot.x, f.robot.y, 0, p.x(), p.y(), 0);
        paint(*rays, colours::kSensorRay, names::kSensorRays);
        scene->insert(rays);
    }
    if (!f.trueLandmarks.empty())
    {
        auto points = CPointCloud::Create();
        for (const auto& p : f.trueLandmarks)
            if (finite(p.x(), p.y())) points->insertPoint(p.x(), p.y(), 0);
        points->setPointSize(6);
        paint(*points, colours::kTrueLandmark, names::kTrueLandmarks);
        scene->insert(points);
    }
    if (f.truePath.size() > 1)
        scene->insert(pathLines(f.truePath, colours::kTruePath, names::kTruePath, 2));
    if (f.estimatedPath.size() > 1)
        scene->insert(
            pathLines(f.estimatedPath, colours::kEstimatedPath, names::kEstimatedPath, 1));
    if (!f.estimatedLandmarks.empty())
    {
        auto set = CSetOfObjects::Create();
        set->setName(names::kEstimatedLandmarks);
        auto means = CPointCloud::Create();
        for (const auto& l : f.estimatedLandmarks)
        {
            if (!finite(l.mean.x(), l.mean.y())) continue;
            set->insert(ellipseLines(l));
            means->insertPoint(l.mean.x(), l.mean.y(), 0);
        }
        means->setPointSize(4);
        paint(*means, colours::kEstimatedLandmark, names::kLandmarkMeans);
        set->insert(means);
        scene->insert(set);
    }
    if (!f.particles.empty())
    {
        auto points = CPointCloud::Create();
        for (const auto& p : f.particles)
            if (finite(p.x, p.y)) points->insertPoint(p.x, p.y, 0);
        points->setPointSize(3);
        paint(*points, colours::kParticle, names::kParticles);
        scene->insert(points);
    }
    if (finite(f.robot.x, f.robot.y) && std::isfinite(f.robot.phi))
    {
        auto robot = stock_objects::RobotPioneer();
        robot->setPose(mrpt::math::TPose2D(f.robot.x, f.robot.y, f.robot.phi));
        robot->setName(names::kRobot);
        scene->insert(robot);
    }
    return scene;
}

void saveMapScene(const MapFigure& f, const std::string& path)
{
    const auto scene = mapScene(f);
    mrpt::io::CFileGZOutputStream file;
    if (!file.open(path)) throw std::runtime_error(path + ": cannot write");
    auto out = mrpt::serialization::archiveFrom(file);
    out << *scene;
    file.close();
}

void writeRunMap(const SlamResult& r, const RunInputs& in, const std::string& dir)
{
    std::string title = r.config.methodName() + ", " +
                        mrpt::system::extractFileName(
                            r.config.run.rawlog.empty() ? in.rawlog.path : r.config.run.rawlog) +
                        ", seed " + std::to_string(r.config.run.random_seed);
    const MapFigure f = mapFigureOf(r, in, title);
    drawMapFigure(f, dir + "/map.png");
    saveMapScene(f, dir + "/map.3Dscene");
}

}  // namespace acslam
