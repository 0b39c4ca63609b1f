// SPDX-License-Identifier: BSD-3-Clause
/** @file MrptBaselines.cpp
 * @brief In-process runs of mrpt::slam::CRangeBearingKFSLAM2D and
 * mrpt::slam::CMetricMapBuilderRBPF.
 */
#include <acslam/evaluation/MrptBaselines.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/poses/CPose3DPDFParticles.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMetricMapBuilderRBPF.h>
#include <mrpt/slam/CRangeBearingKFSLAM2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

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

/** An action collection with a zero motion and a tiny covariance, for steps without odometry. */
mrpt::obs::CActionCollection::Ptr zeroMotion()
{
    auto still = mrpt::obs::CActionCollection::Create();
    mrpt::obs::CActionRobotMovement2D move;
    mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mo;
    mo.gaussianModel.minStdXY = 1e-4;
    mo.gaussianModel.minStdPHI = 1e-5;
    move.computeFromOdometry(mrpt::poses::CPose2D(), mo);
    still->insert(move);
    return still;
}

/** Weighted mean (circular for the heading) and covariance (heading deviations wrapped) of
 * planar particles, weights normalized from the log-weights. MRPT 2.5.8's
 * CPose3DPDFParticles::getCovarianceAndMean() takes |yaw - mean| and so loses the sign of the
 * heading cross-covariances. */
std::pair<TPose2D, Matrix3> weightedMeanAndCovariance(const mrpt::poses::CPose3DPDFParticles& pdf)
{
    std::vector<double> logW;
    std::vector<TPose2D> poses;
    for (const auto& p : pdf.m_particles)
    {
        logW.push_back(p.log_w);
        poses.push_back({p.d.x, p.d.y, p.d.yaw});
    }
    const std::vector<double> w = relativeWeights(logW);
    const double sw = std::accumulate(w.begin(), w.end(), 0.0);
    const TPose2D mean = weightedMeanOf(poses, w);
    Matrix3 cov = Matrix3::Zero();
    for (size_t i = 0; i < w.size(); i++)
    {
        const auto& p = pdf.m_particles[i].d;
        const Vector3 d(p.x - mean.x, p.y - mean.y, wrapAngle(p.yaw - mean.phi));
        cov += (w[i] / sw) * d * d.transpose();
    }
    return {mean, cov};
}
}  // namespace

BaselineRun runMrptEkfSlam(const Rawlog& rawlog, const EkfSlamOptions& options,
                           const StepObserver& onStep)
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

    const auto still = zeroMotion();  // for steps without odometry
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
        run.path_cov.push_back(pose.cov.asEigen());
        if (onStep && !onStep(run.path.size(), rawlog.steps.size())) break;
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

BaselineRun runMrptRbpfSlam(const Rawlog& rawlog, const RbpfSlamOptions& options,
                            const StepObserver& onStep)
{
    if (options.particles == 0) throw std::invalid_argument("RBPF-SLAM: particles must be > 0");
    using mrpt::bayes::CParticleFilter;
    mrpt::slam::CMetricMapBuilderRBPF::TConstructionOptions o;
    o.verbosity_level = mrpt::system::LVL_ERROR;
    o.insertionLinDistance = static_cast<float>(options.insertion_lin_distance);
    o.insertionAngDistance = static_cast<float>(options.insertion_ang_distance);
    o.localizeLinDistance = static_cast<float>(options.localize_lin_distance);
    o.localizeAngDistance = static_cast<float>(options.localize_ang_distance);

    BaselineRun run;
    for (const Step& s : rawlog.steps)
        run.used_laser |=
            bool(s.frame->getObservationByClass<mrpt::obs::CObservation2DRangeScan>());

    CParticleFilter::TParticleFilterOptions& pf = o.PF_options;
    pf.PF_algorithm = run.used_laser || !options.standard_proposal_without_laser
                          ? options.pf_algorithm
                          : CParticleFilter::pfStandardProposal;
    pf.resamplingMethod = options.resampling_method;
    pf.adaptiveSampleSize = false;
    pf.sampleSize = options.particles;
    pf.BETA = options.beta;
    pf.powFactor = options.pow_factor;
    pf.pfAuxFilterOptimal_MaximumSearchSamples = options.max_search_samples;

    mrpt::maps::COccupancyGridMap2D::TMapDefinition grid;
    grid.resolution = static_cast<float>(options.grid_resolution);
    grid.insertionOpts.maxDistanceInsertion = static_cast<float>(options.max_insertion_range);
    grid.insertionOpts.maxOccupancyUpdateCertainty = 0.60f;
    grid.insertionOpts.considerInvalidRangesAsFreeSpace = true;
    grid.insertionOpts.wideningBeamsWithDistance = false;
    grid.likelihoodOpts.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
    grid.likelihoodOpts.LF_decimation = options.likelihood_decimation;
    grid.likelihoodOpts.LF_stdHit = static_cast<float>(options.likelihood_std_hit);
    grid.likelihoodOpts.LF_maxCorrsDistance =
        static_cast<float>(options.likelihood_max_corrs_distance);
    grid.likelihoodOpts.LF_zHit = 0.999f;
    grid.likelihoodOpts.LF_zRandom = 0.001f;
    grid.likelihoodOpts.LF_maxRange = static_cast<float>(options.likelihood_max_range);
    grid.likelihoodOpts.LF_alternateAverageMethod = false;
    grid.likelihoodOpts.enableLikelihoodCache = true;
    o.mapsInitializers.push_back(grid);
    o.predictionOptions.pfOptimalProposal_mapSelection = 0;  // the grid

    // Reproducible: a fresh generator drops any Gaussian cached by earlier draws.
    mrpt::random::getRandomGenerator() = mrpt::random::CRandomGenerator(options.random_seed);
    mrpt::slam::CMetricMapBuilderRBPF rbpf(o);
    rbpf.setVerbosityLevel(mrpt::system::LVL_ERROR);
    rbpf.mapPDF.setVerbosityLevel(mrpt::system::LVL_ERROR);  // its PF_implementation warns
    rbpf.initialize();

    const auto still = zeroMotion();
    for (const Step& s : rawlog.steps)
    {
        // MRPT takes non-const references: copies (actions deep, observations shared).
        mrpt::obs::CActionCollection action(s.action ? *s.action : *still);
        mrpt::obs::CSensoryFrame frame(*s.frame);
        const double t0 = detail::threadCpuSeconds();
        try
        {
            rbpf.processActionObservation(action, frame);
        }
        catch (const std::exception& e)
        {
            throw std::runtime_error(rawlog.path + ": entry " + std::to_string(s.entry) +
                                     ": MRPT RBPF-SLAM: " + detail::innermostMessage(e));
        }
        run.step_cpu_s.push_back(detail::threadCpuSeconds() - t0);
        run.filter_cpu_s += run.step_cpu_s.back();

        const auto pdf = std::dynamic_pointer_cast<mrpt::poses::CPose3DPDFParticles>(
            rbpf.getCurrentPoseEstimation());
        ASSERT_(pdf && !pdf->m_particles.empty());
        const auto [mean, cov] = weightedMeanAndCovariance(*pdf);
        run.path.push_back(mean);
        run.path_cov.push_back(cov);
        if (onStep && !onStep(run.path.size(), rawlog.steps.size())) break;
    }
    return run;
}

}  // namespace acslam
