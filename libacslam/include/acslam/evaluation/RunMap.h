// SPDX-License-Identifier: BSD-3-Clause
/** @file RunMap.h
 * @brief The map of one run at its last step, as a picture (Fig. 2, map.png) and as an MRPT 3D
 * scene (map.3Dscene, which MRPT's SceneViewer3D opens): path, estimated and true landmarks
 * with their ellipses, particles.
 */
#pragma once

#include <acslam/evaluation/Figures.h>
#include <acslam/evaluation/SlamRun.h>
#include <mrpt/opengl/COpenGLScene.h>

#include <string>

namespace acslam
{
/** Fig. 2's content for `result`, in the estimates' frame: its true and estimated paths, final
 * particles and landmarks, the robot at its last step (true pose if known) and the rays of
 * that step's measurements (laser hits, or else the landmark measurements) from `inputs`. */
MapFigure mapFigureOf(const SlamResult& result, const RunInputs& inputs, const std::string& title);

/** The same content for a run under way (what the live view draws, acslam-cli run --live): the
 * steps done so far, the particles and the best particle's landmarks after the last of them
 * (none for MRPT's methods), the truth up to that step. With ground_truth_alignment = SE2 the
 * truth is fitted onto the estimates so far, and shown once it spans 1 m. */
MapFigure mapFigureOf(const StepView& view, const RunInputs& inputs, const std::string& title);

/** Names of the objects mapScene() puts into the main viewport (an object with nothing to
 * show, such as the true path without ground truth, is left out). */
namespace scene_objects
{
/** CGridPlaneXY; cells of 1, 2, 5 x 10^k m, the smallest that leaves at most 40 across the
 * scene (1 m up to 40 m). */
inline constexpr const char* kGround = "ground";
inline constexpr const char* kTruePath = "true_path";            //!< CSetOfLines
inline constexpr const char* kEstimatedPath = "estimated_path";  //!< CSetOfLines
inline constexpr const char* kTrueLandmarks = "true_landmarks";  //!< CPointCloud
/** CSetOfObjects: per landmark its 95 % ellipse (a CSetOfLines named kLandmarkEllipse, of
 * kEllipseSegments lines), then a CPointCloud of their means named kLandmarkMeans. */
inline constexpr const char* kEstimatedLandmarks = "estimated_landmarks";
inline constexpr const char* kLandmarkEllipse = "landmark_ellipse";
inline constexpr const char* kLandmarkMeans = "landmark_means";
inline constexpr size_t kEllipseSegments = 36;
inline constexpr const char* kParticles = "particles";  //!< CPointCloud, one per particle
/** CSetOfObjects: a Pioneer (0.4 m long), scaled up in scenes over 40 m across so that it
 * stays 1 % of the scene. */
inline constexpr const char* kRobot = "robot";
inline constexpr const char* kSensorRays = "sensor_rays";  //!< CSetOfLines
/** CPointCloud: the estimate at each step in which a particle closed a loop. */
inline constexpr const char* kLoopClosures = "loop_closures";
}  // namespace scene_objects

/** The content of `f` as an MRPT scene (Fig. 2's colours; see scene_objects), in the z = 0
 * plane: each kind of object lifted a little (0.1 % of the scene, at least 1 cm) above the one
 * Fig. 2 draws before it, and the particles above the robot, so that a view from above stacks
 * them as Fig. 2 does. */
mrpt::opengl::COpenGLScene::Ptr mapScene(const MapFigure& f);

/** Writes mapScene(f) to `path` as MRPT's apps write their .3Dscene files (the serialized
 * scene, gzip-compressed). Throws std::runtime_error naming the file if it cannot be written. */
void saveMapScene(const MapFigure& f, const std::string& path);

/** The title of a run's map: "METHOD, RAWLOG FILE NAME, seed N" (map.png, the live view). */
std::string mapTitle(const SlamConfig& config, const RunInputs& inputs);

/** Writes map.png (drawMapFigure) and map.3Dscene (saveMapScene) of a run into `dir`, titled
 * mapTitle(). */
void writeRunMap(const SlamResult& result, const RunInputs& inputs, const std::string& dir);

}  // namespace acslam
