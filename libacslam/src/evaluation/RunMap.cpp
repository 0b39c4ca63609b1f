// SPDX-License-Identifier: BSD-3-Clause
/** @file RunMap.cpp
 * @brief A run's map as Fig. 2 data, as an MRPT scene, and both written as files.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/evaluation/RunMap.h>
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
#include <limits>
#include <stdexcept>

namespace acslam
{
namespace
{
/** End points of the rays of `frame`'s measurements (laser hits, or else the landmark
 * measurements) from the robot at `robot`. */
std::vector<Vector2> raysOf(const mrpt::obs::CSensoryFrame& frame, const TPose2D& robot)
{
    std::vector<Vector2> rays;
    if (const auto scan = frame.getObservationByClass<mrpt::obs::CObservation2DRangeScan>())
    {
        const TPose2D l =
            compose(robot, {scan->sensorPose.x(), scan->sensorPose.y(), scan->sensorPose.yaw()});
        const size_t n = scan->getScanSize();
        for (size_t i = 0; i < n; i++)
        {
            if (!scan->getScanRangeValidity(i)) continue;
            const double a =
                l.phi - scan->aperture / 2 + scan->aperture * i / std::max<size_t>(1, n - 1);
            const double rr = scan->getScanRange(i);
            rays.emplace_back(l.x + rr * std::cos(a), l.y + rr * std::sin(a));
        }
    }
    else if (const auto br = frame.getObservationByClass<mrpt::obs::CObservationBearingRange>())
    {
        const auto& sp = br->sensorLocationOnRobot;
        const TPose2D s = compose(robot, {sp.x(), sp.y(), sp.yaw()});
        for (const auto& m : br->sensedData)
            rays.emplace_back(s.x + m.range * std::cos(s.phi + m.yaw),
                              s.y + m.range * std::sin(s.phi + m.yaw));
    }
    return rays;
}

/** What Fig. 2 shows after `records.size()` steps, everything in the estimates' frame. */
struct FigureParts
{
    const std::vector<StepRecord>& records;
    const std::vector<std::optional<TPose2D>>& truth;  //!< per step, or empty
    const std::vector<TrueLandmark>& trueLandmarks;
    std::vector<TPose2D> particles;
    std::vector<Landmark> landmarks;
    std::string note;
};

/** The one assembly of a MapFigure, for a finished run and for a run under way alike. */
MapFigure assemble(const FigureParts& p, const RunInputs& in, const std::string& title)
{
    const size_t done = p.records.size();
    if (done == 0 || done > in.rawlog.steps.size())
        throw std::invalid_argument("mapFigureOf: " + std::to_string(done) +
                                    " steps for a rawlog of " +
                                    std::to_string(in.rawlog.steps.size()));
    MapFigure f;
    f.title = title;
    // Steps without truth as NaN: the path breaks there instead of jumping across the gap.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t k = 0; k < std::min(done, p.truth.size()); k++)
        f.truePath.push_back(p.truth[k] ? *p.truth[k] : TPose2D{nan, nan, nan});
    while (!f.truePath.empty() && !std::isfinite(f.truePath.back().x)) f.truePath.pop_back();
    for (const auto& s : p.records)
    {
        f.estimatedPath.push_back(s.pose);
        if (s.closures.accepted > 0) f.loopClosures.emplace_back(s.pose.x, s.pose.y);
    }
    f.particles = p.particles;
    const bool haveTruth = p.truth.size() >= done && p.truth[done - 1];
    f.robot = haveTruth ? *p.truth[done - 1] : p.records.back().pose;
    for (const auto& l : p.trueLandmarks) f.trueLandmarks.emplace_back(l.x, l.y);
    f.estimatedLandmarks = p.landmarks;
    f.note = p.note;
    // The last step's rays from the robot (an interrupted run's last step is not the rawlog's).
    f.sensorRays = raysOf(*in.rawlog.steps[done - 1].frame, f.robot);
    return f;
}
}  // namespace

MapFigure mapFigureOf(const SlamResult& r, const RunInputs& in, const std::string& title)
{
    MapFigure f =
        assemble({r.steps, r.groundTruth, r.trueLandmarks, r.finalParticles, r.landmarks, r.note},
                 in, title);
    // What the estimated path is, by method.
    f.estimatedPathLabel = r.config.run.method == Method::MRPT_EKF ? "estimated path (EKF mean)"
                           : r.config.run.method == Method::FLOOR  ? "smoothed path (the floor)"
                           : r.config.run.method == Method::MRPT_RBPF
                               ? "estimated path (weighted mean)"
                           : r.config.effectiveEstimate() == PoseEstimate::WeightedMean
                               ? "estimated path (weighted mean)"
                               : "estimated path (best particle)";
    return f;
}

MapFigure mapFigureOf(const StepView& v, const RunInputs& in, const std::string& title)
{
    if (!v.records || v.records->size() != v.done)
        throw std::invalid_argument("mapFigureOf: a StepView without its records");
    // The truth in the estimates' frame: as it is, or fitted (SE2) onto the steps so far once
    // they span a metre (before that the rotation is undetermined: no truth shown).
    std::vector<std::optional<TPose2D>> truth(in.truth.begin(),
                                              in.truth.begin() + std::min(in.truth.size(), v.done));
    TPose2D alignment{0, 0, 0};
    if (in.alignment == GroundTruthAlignment::SE2 && !truth.empty())
    {
        std::vector<Vector2> a, b;
        for (size_t k = 0; k < truth.size(); k++)
            if (truth[k])
            {
                a.emplace_back((*v.records)[k].pose.x, (*v.records)[k].pose.y);
                b.emplace_back(truth[k]->x, truth[k]->y);
            }
        double span = 0;
        for (const auto& q : b) span = std::max(span, (q - b.front()).norm());
        if (span >= 1.0)
        {
            alignment = fitSE2(a, b);
            for (auto& t : truth)
                if (t) t = between(alignment, *t);
        }
        else
            truth.clear();
    }
    std::vector<TrueLandmark> landmarks = in.landmarks;
    if (in.alignment == GroundTruthAlignment::SE2 && truth.empty()) landmarks.clear();
    for (auto& l : landmarks)
    {
        const TPose2D q = between(alignment, TPose2D{l.x, l.y, 0});
        l.x = q.x, l.y = q.y;
    }
    FigureParts parts{*v.records, truth, landmarks, {}, {}, {}};
    if (v.pdf)
    {
        for (const auto& p : v.pdf->m_particles) parts.particles.push_back(p.d.pose);
        parts.landmarks = v.pdf->bestParticle().landmarks.toVector();
    }
    return assemble(parts, in, title);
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
/** The finite points of `items` as a point cloud; xy(item) gives a point's (x, y). */
template <class Items, class XY>
CPointCloud::Ptr pointCloud(const Items& items, XY xy, float size, const Rgb& c, const char* name)
{
    auto points = CPointCloud::Create();
    for (const auto& item : items)
    {
        const auto [x, y] = xy(item);
        if (finite(x, y)) points->insertPoint(x, y, 0);
    }
    points->setPointSize(size);
    paint(*points, c, name);
    return points;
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
    const double span = std::max({maxX - minX, maxY - minY, 1.0});
    {
        double cell = 1;  // the smallest 1, 2, 5 x 10^k m giving at most 40 cells across
        for (double decade = 1; span / cell > 40; decade *= 10)
            for (double m : {1.0, 2.0, 5.0, 10.0})
                if (span / cell > 40) cell = m * decade;
        const auto down = [&](double v) { return cell * std::floor(v / cell); };
        const auto up = [&](double v) { return cell * std::ceil(v / cell); };
        auto grid = CGridPlaneXY::Create(down(minX - 1), up(maxX + 1), down(minY - 1), up(maxY + 1),
                                         0, cell);
        paint(*grid, Rgb{200, 200, 200}, names::kGround);
        scene->insert(grid);
    }
    // Layers as Fig. 2 draws them, each a little above the one before (0.1 % of the scene, at
    // least 1 cm), so that the depth test shows the later ones on top whatever MRPT's render
    // order; the particles above the robot (0.25 m tall), which would hide them.
    const double layer = 1e-3 * std::max(span, 10.0);
    const double robotScale = std::max(1.0, span / 40);  // the Pioneer: 0.4 m long, 0.3 m tall
    const auto onLayer = [&](CRenderizable& o, int k) { o.setLocation(0, 0, k * layer); };
    const auto vectorXY = [](const auto& p) { return std::pair(p.x(), p.y()); };
    if (!f.sensorRays.empty())
    {
        auto rays = CSetOfLines::Create();
        for (const auto& p : f.sensorRays)
            if (finite(p.x(), p.y())) rays->appendLine(f.robot.x, f.robot.y, 0, p.x(), p.y(), 0);
        paint(*rays, colours::kSensorRay, names::kSensorRays);
        onLayer(*rays, 1);
        scene->insert(rays);
    }
    if (!f.trueLandmarks.empty())
    {
        auto points =
            pointCloud(f.trueLandmarks, vectorXY, 6, colours::kTrueLandmark, names::kTrueLandmarks);
        onLayer(*points, 2);
        scene->insert(points);
    }
    if (f.truePath.size() > 1)
    {
        auto lines = pathLines(f.truePath, colours::kTruePath, names::kTruePath, 2);
        onLayer(*lines, 3);
        scene->insert(lines);
    }
    if (f.estimatedPath.size() > 1)
    {
        auto lines = pathLines(f.estimatedPath, colours::kEstimatedPath, names::kEstimatedPath, 1);
        onLayer(*lines, 4);
        scene->insert(lines);
    }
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
        onLayer(*set, 5);
        scene->insert(set);
    }
    if (!f.loopClosures.empty())
    {
        auto points =
            pointCloud(f.loopClosures, vectorXY, 12, colours::kLoopClosure, names::kLoopClosures);
        onLayer(*points, 6);
        scene->insert(points);
    }
    if (!f.particles.empty())
    {
        auto points = pointCloud(
            f.particles, [](const TPose2D& p) { return std::pair(p.x, p.y); }, 3,
            colours::kParticle, names::kParticles);
        points->setLocation(0, 0, std::max(0.3 * robotScale, 6 * layer));
        scene->insert(points);
    }
    if (finite(f.robot.x, f.robot.y) && std::isfinite(f.robot.phi))
    {
        auto robot = stock_objects::RobotPioneer();
        robot->setPose(mrpt::math::TPose2D(f.robot.x, f.robot.y, f.robot.phi));
        robot->setScale(float(robotScale));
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

std::string mapTitle(const SlamConfig& config, const RunInputs& in)
{
    return config.methodName() + ", " +
           mrpt::system::extractFileName(config.run.rawlog.empty() ? in.rawlog.path
                                                                   : config.run.rawlog) +
           ", seed " + std::to_string(config.run.random_seed);
}

void writeRunMap(const SlamResult& r, const RunInputs& in, const std::string& dir)
{
    const MapFigure f = mapFigureOf(r, in, mapTitle(r.config, in));
    drawMapFigure(f, dir + "/map.png");
    saveMapScene(f, dir + "/map.3Dscene");
}

}  // namespace acslam
