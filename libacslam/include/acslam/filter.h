// SPDX-License-Identifier: BSD-3-Clause
/** @file filter.h
 * @brief The filter layer of acslam, all of its public headers: the particle PDF (FastSlamPdf)
 * and its parts. Its target is acslam::filter (find_package(acslam COMPONENTS filter)): MRPT's
 * obs, bayes, poses and Eigen, nothing of the layers above.
 */
#pragma once

#include <acslam/filter/Drift.h>
#include <acslam/filter/FastSlamOptions.h>
#include <acslam/filter/FastSlamPdf.h>
#include <acslam/filter/Flattening.h>
#include <acslam/filter/Genealogy.h>
#include <acslam/filter/JointCompatibility.h>
#include <acslam/filter/LandmarkEKF.h>
#include <acslam/filter/LoopClosure.h>
#include <acslam/filter/Measurements.h>
#include <acslam/filter/MotionModel.h>
#include <acslam/filter/Resampling.h>
#include <acslam/filter/SharedLandmarkMap.h>
#include <acslam/filter/SharedPath.h>
#include <acslam/filter/range_bearing.h>
