// SPDX-License-Identifier: BSD-3-Clause
/** @file test_run_map.cpp
 * @brief map.png and map.3Dscene of a run: the scene read back with MRPT holds every object
 * of Fig. 2, with one ellipse per landmark and one point per particle and true landmark.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/evaluation/RunMap.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/serialization/CArchive.h>

#include <opencv2/imgcodecs.hpp>
#include <set>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** A .3Dscene read back as MRPT's SceneViewer3D reads it. */
mrpt::opengl::COpenGLScene loadScene(const std::string& path)
{
    mrpt::opengl::COpenGLScene scene;
    mrpt::io::CFileGZInputStream file(path);
    auto in = mrpt::serialization::archiveFrom(file);
    in >> scene;
    return scene;
}

/** The names of the main viewport's objects. */
std::multiset<std::string> names(mrpt::opengl::COpenGLScene& scene)
{
    std::multiset<std::string> out;
    for (const auto& o : *scene.getViewport("main")) out.insert(o->getName());
    return out;
}

template <typename T>
std::shared_ptr<T> object(mrpt::opengl::COpenGLScene& scene, const char* name)
{
    auto o = std::dynamic_pointer_cast<T>(scene.getByName(name));
    INFO(name);
    REQUIRE(o);
    return o;
}
}  // namespace

TEST_CASE("run map: map.png and a map.3Dscene that MRPT reads back, object by object", "[map]")
{
    requireDemoDataset();
    namespace so = scene_objects;
    const std::string dir = tempDir("run_map");
    const SlamConfig cfg = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth +
        "\nground_truth_landmarks=" + std::string(ACSLAM_MRPT_DATASETS) +
        "/kf-slam_demo_ground_truth.txt\n"));
    const RunInputs in = loadRunInputs(cfg);
    const SlamResult r = runSlam(cfg, in);
    writeRunMap(r, in, dir);

    const cv::Mat png = cv::imread(dir + "/map.png");
    CHECK(png.cols == 900);
    CHECK(png.rows > 200);

    auto scene = loadScene(dir + "/map.3Dscene");
    CHECK(names(scene) == std::multiset<std::string>{so::kGround, so::kSensorRays,
                                                     so::kTrueLandmarks, so::kTruePath,
                                                     so::kEstimatedPath, so::kEstimatedLandmarks,
                                                     so::kParticles, so::kRobot});
    CHECK(object<mrpt::opengl::CPointCloud>(scene, so::kTrueLandmarks)->size() == 70);
    CHECK(object<mrpt::opengl::CPointCloud>(scene, so::kParticles)->size() ==
          r.finalParticles.size());
    CHECK(object<mrpt::opengl::CSetOfLines>(scene, so::kEstimatedPath)->size() ==
          r.steps.size() - 1);
    CHECK(object<mrpt::opengl::CSetOfLines>(scene, so::kTruePath)->size() == r.steps.size() - 1);
    // One 95 % ellipse per estimated landmark, around its mean, and the means as points.
    auto landmarks = object<mrpt::opengl::CSetOfObjects>(scene, so::kEstimatedLandmarks);
    REQUIRE(!r.landmarks.empty());
    size_t ellipses = 0;
    for (const auto& o : *landmarks)
        if (o->getName() == so::kLandmarkEllipse)
        {
            const auto e = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(o);
            REQUIRE(e);
            REQUIRE(e->size() == so::kEllipseSegments);
            const auto& l = r.landmarks[ellipses++];
            const EllipseAxes axes = ellipse95(l.cov);
            // The first vertex is the end of the major axis.
            double x0, y0, z0, x1, y1, z1;
            e->getLineByIndex(0, x0, y0, z0, x1, y1, z1);
            CHECK(std::hypot(x0 - l.mean.x(), y0 - l.mean.y()) == Approx(axes.major).epsilon(1e-4));
            CHECK(z0 == 0);
        }
    CHECK(ellipses == r.landmarks.size());
    const auto means = std::dynamic_pointer_cast<mrpt::opengl::CPointCloud>(
        landmarks->getByName(so::kLandmarkMeans));
    REQUIRE(means);
    CHECK(means->size() == r.landmarks.size());

    // Without ground truth: no true path, no true landmarks.
    SlamConfig bare = cfg;
    bare.run.ground_truth.clear();
    bare.run.ground_truth_landmarks.clear();
    const RunInputs bareIn = loadRunInputs(bare);
    writeRunMap(runSlam(bare, bareIn), bareIn, dir);
    auto bareScene = loadScene(dir + "/map.3Dscene");
    CHECK(names(bareScene) ==
          std::multiset<std::string>{so::kGround, so::kSensorRays, so::kEstimatedPath,
                                     so::kEstimatedLandmarks, so::kParticles, so::kRobot});
}

TEST_CASE("run map: the live figure of the last step is the run's figure", "[map][live]")
{
    requireDemoDataset();
    const SlamConfig cfg = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth +
        "\nground_truth_landmarks=" + std::string(ACSLAM_MRPT_DATASETS) +
        "/kf-slam_demo_ground_truth.txt\n"));
    const RunInputs in = loadRunInputs(cfg);
    std::vector<MapFigure> live;
    const SlamResult r = runSlam(cfg, in, {},
                                 [&](const StepView& v)
                                 {
                                     if (v.done == 10 || v.done == v.total)
                                         live.push_back(mapFigureOf(v, in, "live"));
                                     return true;
                                 });
    REQUIRE(live.size() == 2);
    const MapFigure end = mapFigureOf(r, in, "live");
    const MapFigure& last = live.back();
    const auto same = [](const TPose2D& a, const TPose2D& b)
    { return a.x == b.x && a.y == b.y && a.phi == b.phi; };
    REQUIRE(last.estimatedPath.size() == end.estimatedPath.size());
    for (size_t k = 0; k < end.estimatedPath.size(); k++)
        CHECK(same(last.estimatedPath[k], end.estimatedPath[k]));
    REQUIRE(last.truePath.size() == end.truePath.size());
    for (size_t k = 0; k < end.truePath.size(); k++) CHECK(same(last.truePath[k], end.truePath[k]));
    REQUIRE(last.particles.size() == end.particles.size());
    for (size_t k = 0; k < end.particles.size(); k++)
        CHECK(same(last.particles[k], end.particles[k]));
    REQUIRE(last.estimatedLandmarks.size() == end.estimatedLandmarks.size());
    for (size_t k = 0; k < end.estimatedLandmarks.size(); k++)
        CHECK(last.estimatedLandmarks[k].mean == end.estimatedLandmarks[k].mean);
    CHECK(last.trueLandmarks.size() == 70);
    CHECK(last.trueLandmarks == end.trueLandmarks);
    CHECK(last.sensorRays == end.sensorRays);
    CHECK(same(last.robot, end.robot));

    // At step 10: ten estimates, the truth so far, that step's rays from the true pose there.
    const MapFigure& early = live.front();
    CHECK(early.estimatedPath.size() == 10);
    CHECK(early.truePath.size() == 10);
    CHECK(same(early.robot, *r.groundTruth[9]));
    CHECK(!early.sensorRays.empty());
    CHECK(early.particles.size() == r.steps[9].particles);
}

TEST_CASE("run map: steps without truth break the true path", "[map]")
{
    requireDemoDataset();
    const SlamConfig cfg = SlamConfig::fromIni(mrpt::config::CConfigFileMemory(
        "[SLAM_App]\nrawlog=" + kDemoRawlog + "\nground_truth=" + kDemoGroundTruth + "\n"));
    RunInputs in = loadRunInputs(cfg);
    for (size_t k = 100; k < 120; k++) in.truth[k].reset();  // e.g. a GPS outage
    in.truth.back().reset();
    const SlamResult r = runSlam(cfg, in);
    const MapFigure f = mapFigureOf(r, in, "gap");
    REQUIRE(f.truePath.size() == 249);  // up to the last step with truth
    for (size_t k = 0; k < f.truePath.size(); k++)
    {
        INFO("step " << k);
        CHECK(std::isfinite(f.truePath[k].x) == (k < 100 || k >= 120));
    }
    const auto scene = mapScene(f);
    const auto path = std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(
        scene->getByName(scene_objects::kTruePath));
    REQUIRE(path);
    CHECK(path->size() == 249 - 1 - 21);  // no segment touches the 20 steps without truth
}
