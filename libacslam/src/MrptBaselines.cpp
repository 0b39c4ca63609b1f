// SPDX-License-Identifier: BSD-3-Clause
/** @file MrptBaselines.cpp
 * @brief In-process runs of mrpt::slam::CRangeBearingKFSLAM2D.
 */
#include <acslam/MrptBaselines.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/slam/CRangeBearingKFSLAM2D.h>

#include "detail/cpu_time.h"
#include "detail/errors.h"

namespace acslam
{
namespace
{
/** A copy of `sf` whose bearing-range observations carry landmarkID = -1. */
mrpt::obs::CSensoryFrame::Ptr withoutIds(const mrpt::obs::CSensoryFrame& sf)
{
    auto out = mrpt::obs::CSensoryFrame::Create();
    for (const auto& o : sf)
    {
        if (auto br = std::dynamic_pointer_cast<mrpt::obs::CObservationBearingRange>(o))
        {
            auto copy = std::make_shared<mrpt::obs::CObservationBearingRange>(*br);
            for (auto& d : copy->sensedData) d.landmarkID = -1;
            out->insert(copy);
        }
        else
            out->insert(o);
    }
    return out;
}
}  // namespace

BaselineRun runMrptEkfSlam(const Rawlog& rawlog, const EkfSlamOptions& options)
{
    mrpt::slam::CRangeBearingKFSLAM2D ekf;
    ekf.setVerbosityLevel(mrpt::system::LVL_ERROR);
    ekf.KF_options.verbosity_level = mrpt::system::LVL_ERROR;
    ekf.options.std_sensor_range = static_cast<float>(options.std_range);
    ekf.options.std_sensor_yaw = static_cast<float>(options.std_bearing);
    for (const Step& s : rawlog.steps)
    {
        const auto br = s.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>();
        if (!br) continue;
        if (options.std_range <= 0) ekf.options.std_sensor_range = br->sensor_std_range;
        if (options.std_bearing <= 0) ekf.options.std_sensor_yaw = br->sensor_std_yaw;
        break;
    }
    ekf.options.data_assoc_method = options.use_jcbb ? mrpt::slam::assocJCBB : mrpt::slam::assocNN;

    // Zero motion for steps without odometry:
    auto still = mrpt::obs::CActionCollection::Create();
    {
        mrpt::obs::CActionRobotMovement2D move;
        mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mo;
        mo.gaussianModel.minStdXY = 1e-4;
        mo.gaussianModel.minStdPHI = 1e-5;
        move.computeFromOdometry(mrpt::poses::CPose2D(), mo);
        still->insert(move);
    }

    BaselineRun run;
    for (const Step& s : rawlog.steps)
    {
        auto action = s.action ? s.action : still;
        auto frame = options.hide_landmark_ids ? withoutIds(*s.frame) : s.frame;
        if (!frame->getObservationByClass<mrpt::obs::CObservationBearingRange>())
        {
            // MRPT's EKF requires one in every frame: an empty observation sees nothing.
            frame = std::make_shared<mrpt::obs::CSensoryFrame>(*frame);
            frame->insert(mrpt::obs::CObservationBearingRange::Create());
        }
        const double t0 = detail::threadCpuSeconds();
        try
        {
            ekf.processActionObservation(action, frame);
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(s.entry) +
                                     ": MRPT EKF-SLAM: " + detail::innermostMessage(e));
        }
        run.step_cpu_s.push_back(detail::threadCpuSeconds() - t0);
        run.filter_cpu_s += run.step_cpu_s.back();
        mrpt::poses::CPosePDFGaussian pose;
        ekf.getCurrentRobotPose(pose);
        run.path.push_back({pose.mean.x(), pose.mean.y(), pose.mean.phi()});
    }
    mrpt::poses::CPosePDFGaussian pose;
    std::vector<mrpt::math::TPoint2D> points;
    std::map<unsigned int, mrpt::maps::CLandmark::TLandmarkID> ids;
    mrpt::math::CVectorDouble state;
    mrpt::math::CMatrixDouble cov;
    ekf.getCurrentState(pose, points, ids, state, cov);
    for (size_t i = 0; i < points.size(); i++)
    {
        Landmark l;
        l.mean = {points[i].x, points[i].y};
        const size_t j = 3 + 2 * i;  // state: robot (x, y, phi), then (x, y) per landmark
        l.cov << cov(j, j), cov(j, j + 1), cov(j + 1, j), cov(j + 1, j + 1);
        run.landmarks.push_back(l);
    }
    return run;
}

}  // namespace acslam
