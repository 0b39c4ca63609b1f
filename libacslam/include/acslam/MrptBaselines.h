// SPDX-License-Identifier: BSD-3-Clause
/** @file MrptBaselines.h
 * @brief MRPT's own landmark SLAM driven in-process on the same steps as acslam's filters.
 */
#pragma once

#include <acslam/LandmarkEKF.h>
#include <acslam/RawlogReader.h>
#include <acslam/range_bearing.h>
#include <mrpt/typemeta/TEnumType.h>

#include <vector>

namespace acslam
{
/** Options of the MRPT EKF-SLAM baseline, INI section [MRPT_EKF]. */
struct EkfSlamOptions
{
    bool hide_landmark_ids = true;  //!< landmarkID = -1: the EKF associates by itself
    bool use_jcbb = false;          //!< data association: JCBB instead of nearest neighbour
    double std_range = 0;           //!< [m]; 0: from the first observation
    double std_bearing = 0;         //!< [rad]; 0: from the first observation
};

/** Result of a baseline run. */
struct BaselineRun
{
    std::vector<TPose2D> path;       //!< estimate after each step
    std::vector<double> step_cpu_s;  //!< filter CPU time of each step [s]
    double filter_cpu_s = 0;         //!< CPU time of the filter alone [s]
    LandmarkMap landmarks;           //!< final map (means and 2x2 covariances)
};

/** mrpt::slam::CRangeBearingKFSLAM2D over every step of `rawlog`. A step without odometry
 * (the first of an SF-first rawlog) is given a zero motion with a tiny covariance. */
BaselineRun runMrptEkfSlam(const Rawlog& rawlog, const EkfSlamOptions& options = {});

}  // namespace acslam
