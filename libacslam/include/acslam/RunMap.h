// SPDX-License-Identifier: BSD-3-Clause
/** @file RunMap.h
 * @brief The map of one run at its last step, as a picture (Fig. 2, map.png) and as an MRPT 3D
 * scene (map.3Dscene, which MRPT's SceneViewer3D opens): path, estimated and true landmarks
 * with their ellipses, particles.
 */
#pragma once

#include <acslam/Figures.h>
#include <acslam/SlamRun.h>
#include <mrpt/opengl/COpenGLScene.h>

#include <string>

namespace acslam
{
/** Fig. 2's content for `result`, in the estimates' frame: its true and estimated paths, final
 * particles and landmarks, the robot at its last step (true pose if known) and the rays of
 * that step's measurements (laser hits, or else the landmark measurements) from `inputs`. */
MapFigure mapFigureOf(const SlamResult& result, const RunInputs& inputs, const std::string& title);

/** Names of the objects mapScene() puts into the main viewport (an object with nothing to
 * show, such as the true path without ground truth, is left out). */
namespace scene_objects
{
inline constexpr const char* kGround = "ground";                 //!< CGridPlaneXY, 1 m cells
inline constexpr const char* kTruePath = "true_path";            //!< CSetOfLines
inline constexpr const char* kEstimatedPath = "estimated_path";  //!< CSetOfLines
inline constexpr const char* kTrueLandmarks = "true_landmarks";  //!< CPointCloud
/** CSetOfObjects: per landmark its 95 % ellipse (a CSetOfLines named kLandmarkEllipse, of
 * kEllipseSegments lines), then a CPointCloud of their means named kLandmarkMeans. */
inline constexpr const char* kEstimatedLandmarks = "estimated_landmarks";
inline constexpr const char* kLandmarkEllipse = "landmark_ellipse";
inline constexpr const char* kLandmarkMeans = "landmark_means";
inline constexpr size_t kEllipseSegments = 36;
inline constexpr const char* kParticles = "particles";     //!< CPointCloud, one per particle
inline constexpr const char* kRobot = "robot";             //!< CSetOfObjects (a Pioneer)
inline constexpr const char* kSensorRays = "sensor_rays";  //!< CSetOfLines
}  // namespace scene_objects

/** The content of `f` as an MRPT scene (z = 0 plane, Fig. 2's colours; see scene_objects). */
mrpt::opengl::COpenGLScene::Ptr mapScene(const MapFigure& f);

/** Writes mapScene(f) to `path` as MRPT's apps write their .3Dscene files (the serialized
 * scene, gzip-compressed). Throws std::runtime_error naming the file if it cannot be written. */
void saveMapScene(const MapFigure& f, const std::string& path);

/** Writes map.png (drawMapFigure) and map.3Dscene (saveMapScene) of a run into `dir`. */
void writeRunMap(const SlamResult& result, const RunInputs& inputs, const std::string& dir);

}  // namespace acslam
