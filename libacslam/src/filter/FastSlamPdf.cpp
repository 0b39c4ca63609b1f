// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf.cpp
 * @brief The step shared by FastSLAM 1.0, FastSLAM 2.0, CESLAM and ACSLAM: measurements,
 * motion, the per-particle update, resampling and the particle count. Association:
 * FastSlamPdf_association.cpp; map management: FastSlamPdf_map.cpp; loop closure:
 * FastSlamPdf_closure.cpp; options: FastSlamPdf_TOptions.cpp.
 */
#include <acslam/filter/FastSlamPdf.h>

#include <acslam/filter/Resampling.h>
#include <acslam/filter/Tempering.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <exception>
#include <mutex>
#include <thread>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace acslam
{
using mrpt::bayes::CParticleFilter;

FastSlamPdf::FastSlamPdf(size_t numParticles)
{
    reset(numParticles);
}

void FastSlamPdf::reset(size_t numParticles)
{
    m_particles.assign(numParticles, CParticleData{});
    m_slotRng.clear();
    m_knownIds.clear();
    m_cellSize = 0;
    m_steps = 0;
    m_invalidMeasurements = 0;
    m_underflowSteps = 0;
    m_prunedLandmarks = 0;
    m_outliers = 0;
    m_nisSum = 0;
    m_nisCount = 0;
    m_closureWindow.clear();
    m_closuresLastStep = m_closures = {};
    m_genealogy.clear();
}

void FastSlamPdf::setMap(const std::vector<Landmark>& map, double cellSize)
{
    if (!(cellSize > 0)) throw std::invalid_argument("setMap: cellSize must be > 0");
    m_cellSize = cellSize;
    m_knownIds.clear();
    SharedLandmarkMap shared;
    shared.setCellSize(cellSize);
    for (size_t i = 0; i < map.size(); i++)
    {
        Landmark lm = map[i];
        lm.hits = std::numeric_limits<uint16_t>::max();  // known: never tentative
        shared.push_back(lm);
        if (map[i].id >= 0) m_knownIds.set(map[i].id, i);
    }
    for (auto& p : m_particles)
    {
        p.d.landmarks = shared;
        p.d.tentative.clear();
    }
}

std::vector<double> FastSlamPdf::logWeights() const
{
    std::vector<double> w;
    w.reserve(m_particles.size());
    for (const auto& p : m_particles) w.push_back(p.log_w);
    return w;
}

const FastSlamParticle& FastSlamPdf::bestParticle() const
{
    return getMostLikelyParticle()->d;
}

TPose2D FastSlamPdf::weightedMeanPose() const
{
    double maxLogW = -std::numeric_limits<double>::infinity();
    for (const auto& p : m_particles) maxLogW = std::max(maxLogW, p.log_w);
    double sw = 0, x = 0, y = 0, c = 0, s = 0;
    for (const auto& p : m_particles)
    {
        const double w = std::exp(p.log_w - maxLogW);
        sw += w, x += w * p.d.mean.x, y += w * p.d.mean.y;
        c += w * std::cos(p.d.mean.phi), s += w * std::sin(p.d.mean.phi);
    }
    return {x / sw, y / sw, std::atan2(s, c)};
}

Matrix3 FastSlamPdf::weightedPoseCovariance() const
{
    const TPose2D mean = weightedMeanPose();
    double maxLogW = -std::numeric_limits<double>::infinity();
    for (const auto& p : m_particles) maxLogW = std::max(maxLogW, p.log_w);
    double sw = 0;
    Matrix3 cov = Matrix3::Zero();
    for (const auto& p : m_particles)
    {
        const double w = std::exp(p.log_w - maxLogW);
        const Vector3 d(p.d.mean.x - mean.x, p.d.mean.y - mean.y,
                        wrapAngle(p.d.mean.phi - mean.phi));
        sw += w;
        cov += w * (d * d.transpose() + p.d.meanCov + p.d.drift);
    }
    return cov / sw;
}

FastSlamPdf::SensorView FastSlamPdf::viewOf(const mrpt::obs::CObservationBearingRange& obs) const
{
    const auto& sp = obs.sensorLocationOnRobot;
    SensorView v;
    v.sensor =
        options.sensor_pose_from_rawlog ? TPose2D{sp.x(), sp.y(), sp.yaw()} : options.sensor_pose;
    if (!std::isfinite(v.sensor.x) || !std::isfinite(v.sensor.y) || !std::isfinite(v.sensor.phi))
        throw std::invalid_argument("bearing-range observation with a non-finite sensor pose");
    v.minRange = options.min_range >= 0 ? options.min_range : obs.minSensorDistance;
    v.maxRange = options.max_range > 0 ? options.max_range : obs.maxSensorDistance;
    const double fov = options.field_of_view > 0 ? options.field_of_view : obs.fieldOfView_yaw;
    v.halfFov = fov > 0 ? 0.5 * fov : M_PI;
    v.varRange = options.std_range > 0 ? mrpt::square(options.std_range)
                                       : mrpt::square(obs.sensor_std_range);
    v.varBearing = options.std_bearing > 0 ? mrpt::square(options.std_bearing)
                                           : mrpt::square(obs.sensor_std_yaw);
    return v;
}

std::vector<FastSlamPdf::SensorView> FastSlamPdf::sensorViewsOf(
    const mrpt::obs::CSensoryFrame& sf) const
{
    std::vector<SensorView> out;
    for (const auto& o : sf)
        if (const auto* obs = dynamic_cast<const mrpt::obs::CObservationBearingRange*>(o.get()))
            out.push_back(viewOf(*obs));
    return out;
}

std::vector<FastSlamPdf::Measurement> FastSlamPdf::measurementsOf(
    const mrpt::obs::CSensoryFrame& sf, size_t* invalid) const
{
    std::vector<Measurement> out;
    for (const auto& o : sf)
    {
        const auto* obs = dynamic_cast<const mrpt::obs::CObservationBearingRange*>(o.get());
        if (!obs) continue;
        const SensorView view = viewOf(*obs);
        for (const auto& d : obs->sensedData)
        {
            double varRange = view.varRange, varBearing = view.varBearing, covRB = 0;
            if (obs->validCovariances)
            {
                if (options.std_range <= 0) varRange = d.covariance(0, 0);
                if (options.std_bearing <= 0) varBearing = d.covariance(1, 1);
                if (options.std_range <= 0 && options.std_bearing <= 0) covRB = d.covariance(0, 1);
            }
            if (options.std_range_per_m > 0)
                varRange = mrpt::square(std::sqrt(view.varRange) +
                                        options.std_range_per_m * std::max(0.0, double(d.range)));
            if (!(varRange > 0) || !(varBearing > 0) || !std::isfinite(varRange) ||
                !std::isfinite(varBearing) || !std::isfinite(covRB))
                throw std::invalid_argument(
                    "bearing-range observation without finite, positive range or bearing noise "
                    "(sensor_std_range / sensor_std_yaw): set std_range and std_bearing_deg in "
                    "[FastSLAM]");
            SensorLimits limits;
            limits.maxRange = view.maxRange;
            limits.halfFov = view.halfFov;
            limits.stdRange = std::sqrt(varRange), limits.stdBearing = std::sqrt(varBearing);
            if (checkMeasurement(d.range, d.yaw, limits) != MeasurementFault::None)
            {
                if (invalid) ++*invalid;
                continue;
            }
            Measurement m;
            m.z = {d.range, wrapAngle(d.yaw)};
            m.R << varRange, covRB, covRB, varBearing;
            m.id = d.landmarkID;
            m.sensor = view.sensor;
            m.minRange = view.minRange, m.maxRange = view.maxRange, m.halfFov = view.halfFov;
            if (options.use_landmark_ids && m.id < 0)
                throw std::invalid_argument(
                    "use_landmark_ids = true but a measurement has landmarkID = -1");
            out.push_back(m);
        }
    }
    return out;
}

void FastSlamPdf::updateLandmarkAt(FastSlamParticle& p, size_t index, const TPose2D& x,
                                   const Measurement& m, Scratch& scratch)
{
    p.landmarks.modify(index,
                       [&](Landmark& lm)
                       {
                           updateLandmark(lm, predictMeasurement(x, m.sensor, lm.mean), m.z, m.R);
                           scratch.oldestSeen = std::min(scratch.oldestSeen, lm.seen);
                           lm.seen = static_cast<uint32_t>(m_steps);
                           lm.observations++;
                       });
    markSeen(p, index, scratch);
}

int FastSlamPdf::KnownIds::find(int32_t id) const
{
    const std::shared_lock lock(m_mutex.m);
    const auto it = m_index.find(id);
    return it == m_index.end() ? -1 : static_cast<int>(it->second);
}

size_t FastSlamPdf::KnownIds::claim(int32_t id, size_t size)
{
    const std::unique_lock lock(m_mutex.m);
    const size_t index = m_index.emplace(id, size).first->second;
    if (index > size)
        throw std::logic_error(
            "known landmark IDs: the shared ID table and a particle's map "
            "diverged (a landmark was removed)");
    return index;
}

void FastSlamPdf::addLandmark(FastSlamParticle& p, const TPose2D& x, const Measurement& m,
                              Scratch& scratch)
{
    p.landmarks.setCellSize(m_cellSize);
    if (options.use_landmark_ids)
    {
        const size_t index = m_knownIds.claim(m.id, p.landmarks.size());
        if (index < p.landmarks.size())
        {  // seen twice before the map caught up (FastSLAM 2.0 defers): update instead
            updateLandmarkAt(p, index, x, m, scratch);
            return;
        }
    }
    Landmark lm = initLandmark(x, m.sensor, m.z, m.R, options.use_landmark_ids ? m.id : -1);
    if (options.drift_covariance) anchorLandmark(lm, x, scratch.mappedFromCov);
    if (options.landmark_existence) lm.existence = static_cast<float>(options.existence_hit);
    lm.born = lm.seen = static_cast<uint32_t>(m_steps);
    p.newLandmarkStep = static_cast<uint32_t>(m_steps);
    if (options.tentative_hits > 0)
        p.tentative.push_back(static_cast<uint32_t>(p.landmarks.size()));
    p.landmarks.push_back(lm);
}

namespace
{
TPose2D sampleGaussian(const PoseGaussian& g, mrpt::random::CRandomGenerator& rng)
{
    Eigen::LLT<Matrix3> llt(g.cov);
    if (llt.info() != Eigen::Success) return g.mean;  // degenerate (e.g. no motion)
    Vector3 n;
    for (int i = 0; i < 3; i++) n[i] = rng.drawGaussian1D_normalized();
    const Vector3 d = llt.matrixL() * n;
    if (!d.allFinite()) return g.mean;  // overflow of an absurd covariance
    return {g.mean.x + d[0], g.mean.y + d[1], wrapAngle(g.mean.phi + d[2])};
}
}  // namespace

PoseGaussian FastSlamPdf::priorPose(const FastSlamParticle& p, const MotionModel& motion,
                                    const Matrix3& noise, mrpt::random::CRandomGenerator& rng) const
{
    const Proposal proposal = proposalOf(options.algorithm);
    PoseGaussian pose;
    pose.cov = noise;
    // FastSLAM 2.0 starts from the odometry's mean; the others draw from it.
    pose.mean =
        compose(p.pose, proposal == Proposal::Sequential ? motion.mean() : motion.sample(rng));
    if (proposal == Proposal::Correction && options.carry_pose_covariance)
    {  // the last step's eq. 5 covariance, moved by the odometry (x' = x (+) u)
        const TPose2D u = motion.mean();
        const double c = std::cos(p.pose.phi), s = std::sin(p.pose.phi);
        Matrix3 F = Matrix3::Identity();
        F(0, 2) = -u.x * s - u.y * c;
        F(1, 2) = u.x * c - u.y * s;
        pose.cov += F * p.meanCov * F.transpose();
    }
    return pose;
}

void FastSlamPdf::applyToMap(FastSlamParticle& p, int index, const TPose2D& x, const Measurement& m,
                             Scratch& scratch)
{
    if (index < 0)
        addLandmark(p, x, m, scratch);
    else
        updateLandmarkAt(p, static_cast<size_t>(index), x, m, scratch);
}

/* The one update loop of every algorithm; the proposal (proposalOf()) decides
 *  - the prior: drawn from the odometry (Odometry, Correction) or its mean (Sequential);
 *  - whether the association's innovation covariance has the pose term (Sequential; Correction
 *    with pose_uncertainty_in_association) and checks visibility (Correction);
 *  - whether each associated landmark corrects the pose Gaussian (Sequential, Correction);
 *  - when the map is updated: at once from the pose as it stands (Odometry, Correction), or
 *    after the scan from the pose drawn from the corrected Gaussian (Sequential).
 * Each measurement weighs the particle in the same way: an associated, confirmed landmark by
 * its likelihood (at the pose before its correction), a new or tentative one by the new-landmark
 * factor, an outlier or ambiguous one as notApplied() says. */
double FastSlamPdf::updateParticle(FastSlamParticle& p, const MotionModel& motion,
                                   const std::vector<Measurement>& measurements,
                                   const std::vector<SensorView>& views,
                                   mrpt::random::CRandomGenerator& rng, Scratch& scratch)
{
    const Proposal proposal = proposalOf(options.algorithm);
    const bool corrects = proposal != Proposal::Odometry;
    const bool deferMap = proposal == Proposal::Sequential;
    const bool checkVisibility = proposal == Proposal::Correction;
    scratch.seen.clear();
    scratch.updates.clear();

    const Matrix3 J = composeJacobianIncrement(p.pose);
    const Matrix3 noise = J * motion.cov() * J.transpose();  // motion noise in the world frame
    PoseGaussian pose = priorPose(p, motion, noise, rng);
    const bool drift = options.drift_covariance;
    if (drift) p.drift = predictDrift(p.drift, p.pose, motion.mean(), noise);
    DriftUpdate driftUpdate;
    double stepLogLik = 0;  // the log-likelihood of this step's measurements
    stepLogLik += closeLoop(p, pose, scratch);
    if (!corrects) p.pose = p.mean = pose.mean;  // FastSLAM 1.0: the drawn pose is final
    const bool poseTerm =
        proposal == Proposal::Sequential ||
        (proposal == Proposal::Correction && options.pose_uncertainty_in_association);
    const Matrix3* poseCov = poseTerm ? &pose.cov : nullptr;
    planScan(scratch, p, pose.mean, poseCov, measurements, checkVisibility);
    for (const uint32_t j : scratch.order)
    {
        const Measurement& m = measurements[j];
        const Association a =
            associateInScan(scratch, p, pose.mean, poseCov, m, j, checkVisibility);
        if (notApplied(a, m, stepLogLik)) continue;
        // A new or tentative landmark is not yet evidence about the pose.
        const bool evidence = a.index >= 0 && !isTentative(p, a.index);
        stepLogLik += evidence ? weightOf(a, scratch) : newLandmarkLogWeight(m);
        if (evidence && drift) driftUpdate.observe(p.landmarks[a.index], pose.mean);
        if (evidence && corrects) correctPose(pose, a.pred, a.Q, m.z);
        if (deferMap)
            scratch.updates.emplace_back(a.index, &m);
        else
        {
            if (drift) scratch.mappedFromCov = p.drift + (corrects ? pose.cov : Matrix3::Zero());
            applyToMap(p, a.index, pose.mean, m, scratch);
        }
    }
    if (corrects)
    {
        const bool draw =
            proposal == Proposal::Sequential || options.corrected_pose == CorrectedPose::Sample;
        p.pose = draw ? sampleGaussian(pose, rng) : pose.mean;
        p.mean = pose.mean;
        p.meanCov = pose.cov;
    }
    if (drift && deferMap) scratch.mappedFromCov = p.drift + p.meanCov;
    for (const auto& [index, m] : scratch.updates) applyToMap(p, index, p.pose, *m, scratch);
    if (drift) p.drift = driftUpdate.result(p.drift);
    // The pose the step mapped from: FastSLAM 1.0 and 2.0 map from the drawn pose, CESLAM and
    // ACSLAM from the corrected mean.
    recordStep(p, proposal == Proposal::Correction ? p.mean : p.pose, noise, scratch);
    if (options.landmark_existence) scratch.prunedTotal += updateExistence(p, views, scratch);
    if (options.tentative_hits > 0) scratch.prunedTotal += expireTentative(p, scratch);
    return stepLogLik;
}

void FastSlamPdf::performSubstitution(const std::vector<size_t>& indx)
{
    std::vector<size_t> sorted(indx);
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty() && sorted.back() >= m_particles.size())
        throw std::out_of_range("performSubstitution: particle index out of range");
    CParticleList parts(sorted.size());
    for (size_t i = 0; i < sorted.size(); i++)
    {
        CParticleData& src = m_particles[sorted[i]];
        parts[i].log_w = src.log_w;
        if (i + 1 == sorted.size() || sorted[i + 1] != sorted[i])
            parts[i].d = std::move(src.d);  // its last use
        else
            parts[i].d = src.d;
    }
    m_particles = std::move(parts);
}

size_t FastSlamPdf::occupiedBins() const
{
    std::vector<std::array<int64_t, 3>> bins;
    bins.reserve(m_particles.size());
    for (const auto& p : m_particles)
        bins.push_back({static_cast<int64_t>(std::floor(p.d.pose.x / options.kld_bin_xy)),
                        static_cast<int64_t>(std::floor(p.d.pose.y / options.kld_bin_xy)),
                        static_cast<int64_t>(std::floor(p.d.pose.phi / options.kld_bin_yaw))});
    std::sort(bins.begin(), bins.end());
    return static_cast<size_t>(std::unique(bins.begin(), bins.end()) - bins.begin());
}

size_t FastSlamPdf::nextParticleCount() const
{
    return nextParticleCount(effectiveSampleSize(logWeights()));
}

size_t FastSlamPdf::nextParticleCount(double ess) const
{
    const size_t M = m_particles.size();
    switch (options.effectiveCountRule())
    {
        case CountRule::Ess:
            return particleCountFromEss(ess, M, options.min_particles, options.max_particles);
        case CountRule::Kld:
            return particleCountFromKld(occupiedBins(), options.kld_epsilon, options.kld_z,
                                        options.min_particles, options.max_particles);
        default:
            return M;
    }
}

void FastSlamPdf::resample(const CParticleFilter::TParticleFilterOptions& pfOpts)
{
    const std::vector<double> logW = logWeights();
    const double ess = effectiveSampleSize(logW);
    const size_t M = logW.size();
    if (options.resampling_schedule == ResamplingSchedule::WhenEssLow && ess >= pfOpts.BETA * M)
        return;
    const size_t n = nextParticleCount(ess);
    const std::vector<size_t> indices =
        options.resampling_selection == ResamplingSelection::Tournament
            ? tournamentSelection(logW, n, options.tournament_size, m_rng)
            : proportionalResampling(pfOpts.resamplingMethod, logW, n, m_rng);
    performSubstitution(indices);
    m_genealogy.resampled(m_steps, indices);
    for (auto& p : m_particles) p.log_w = 0;
}

void FastSlamPdf::prediction_and_update_pfStandardProposal(
    const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
    const CParticleFilter::TParticleFilterOptions& pfOpts)
{
    if (!pfOpts.adaptiveSampleSize)
        throw std::invalid_argument(
            "[PF_options] adaptiveSampleSize must be true: acslam's PDF resamples itself "
            "(MRPT 2.5.8's resampling leaves stale weights)");
    if (m_particles.empty()) throw std::logic_error("FastSlamPdf has no particles");
    if (m_steps == 0) options.validate();  // options set in code: the INI's errors, up front
    if (m_steps > 0) resample(pfOpts);

    auto odometry = action ? action->getBestMovementEstimation() : nullptr;
    // MRPT ranks odometry by the determinant of its covariance and returns none when that is
    // NaN: take the first, which MotionModel then rejects as not finite.
    if (action && !odometry)
        odometry = action->getActionByClass<mrpt::obs::CActionRobotMovement2D>();
    const MotionModel motion = odometry ? MotionModel(*odometry, options.motion) : MotionModel();
    const std::vector<Measurement> measurements =
        sf ? measurementsOf(*sf, &m_invalidMeasurements) : std::vector<Measurement>{};
    const std::vector<SensorView> views =
        sf && options.landmark_existence ? sensorViewsOf(*sf) : std::vector<SensorView>{};
    std::vector<double> logWBefore = logWeights();
    if (m_cellSize <= 0 && !measurements.empty())
    {  // Grid cells: 1/8 of the sensor's range (a few cells per query, a few landmarks per
       // cell: the fastest of 1/4, 1/8, 1/16, 1/32 on Victoria Park), fixed by the first
       // measurement, which is every particle's first landmark.
        const Measurement& m = measurements.front();
        m_cellSize = (m.maxRange > 0 ? m.maxRange : 4 * m.z[0]) / 8;
        if (!(m_cellSize >= 1e-3) || !std::isfinite(m_cellSize)) m_cellSize = 1.0;
    }
    updateClosureWindow(measurements);
    screenClosures(motion);
    const size_t n = m_particles.size();
    m_stepLogLik.assign(n, 0.0);
    if (options.num_threads == 0)
    {
        if (m_scratch.empty()) m_scratch.resize(1);
        for (size_t i = 0; i < n; i++)
            m_stepLogLik[i] =
                updateParticle(m_particles[i].d, motion, measurements, views, m_rng, m_scratch[0]);
    }
    else
    {
        // One random stream per particle slot, whatever thread runs it: the same output for
        // every thread count.
        while (m_slotRng.size() < n)
            m_slotRng.emplace_back(m_seed ^
                                   (0x9E3779B9u * static_cast<uint32_t>(m_slotRng.size() + 1)));
        const size_t threads = std::min<size_t>(options.num_threads, n);
        if (m_scratch.size() < threads) m_scratch.resize(threads);
        std::vector<std::exception_ptr> errors(threads);
        const auto work = [&](size_t t)
        {
            try
            {
                for (size_t i = t * n / threads; i < (t + 1) * n / threads; i++)
                    m_stepLogLik[i] = updateParticle(m_particles[i].d, motion, measurements, views,
                                                     m_slotRng[i], m_scratch[t]);
            }
            catch (...)
            {
                errors[t] = std::current_exception();
            }
        };
        std::vector<std::thread> pool;
        for (size_t t = 1; t < threads; t++) pool.emplace_back(work, t);
        work(0);
        for (auto& th : pool) th.join();
        for (const auto& e : errors)
            if (e) std::rethrow_exception(e);
    }
    // [PF_options] powFactor tempers the step's likelihoods, or less (tempering_ess_floor).
    m_weightExponent =
        temperingExponent(logWBefore, m_stepLogLik, options.tempering_ess_floor, pfOpts.powFactor);
    for (size_t i = 0; i < n; i++) m_particles[i].log_w += m_weightExponent * m_stepLogLik[i];
    recoverFromUnderflow(logWBefore);
    m_closuresLastStep = {};
    for (Scratch& sc : m_scratch)
    {
        m_prunedLandmarks += std::exchange(sc.prunedTotal, 0);
        m_outliers += static_cast<double>(std::exchange(sc.outliers, 0)) / static_cast<double>(n);
        m_nisSum += std::exchange(sc.nisSum, 0.0);
        m_nisCount += std::exchange(sc.nisCount, 0);
        m_closuresLastStep += std::exchange(sc.closures, {});
    }
    m_closures += m_closuresLastStep;
    m_steps++;
}

void FastSlamPdf::recoverFromUnderflow(const std::vector<double>& logWBefore)
{
    // exp() of anything below this is 0 as a double: a linear-weight filter would be lost.
    const double zero = std::log(std::numeric_limits<double>::denorm_min());
    double bestFactor = -std::numeric_limits<double>::infinity();
    bool anyFinite = false;
    for (size_t i = 0; i < m_particles.size(); i++)
    {
        const double lw = m_particles[i].log_w;
        if (std::isfinite(lw)) anyFinite = true;
        const double factor = lw - logWBefore[i];
        if (factor > bestFactor) bestFactor = factor;  // NaN compares false
    }
    if (!(bestFactor >= zero) || !anyFinite) m_underflowSteps++;
    if (!anyFinite)
        for (auto& p : m_particles) p.log_w = 0;  // nothing left to rank them by
    else
        for (auto& p : m_particles)
            if (std::isnan(p.log_w)) p.log_w = -std::numeric_limits<double>::infinity();
}

void FastSlamPdf::prediction_and_update_pfOptimalProposal(
    const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* sf,
    const CParticleFilter::TParticleFilterOptions& pfOpts)
{
    prediction_and_update_pfStandardProposal(action, sf, pfOpts);
}

}  // namespace acslam
