// SPDX-License-Identifier: BSD-3-Clause
/** @file FastSlamPdf.cpp
 * @brief FastSlamPdf, MRPT's particle-filter interface over the step: the step's inputs
 * (odometry, measurements), the particle loop over ParticleStep (src/filter/step/), the weights,
 * resampling, the particle count, and what the PDF reports.
 */
#include <acslam/filter/FastSlamPdf.h>

#include <acslam/filter/Flattening.h>
#include <acslam/filter/Measurements.h>
#include <acslam/filter/Resampling.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CSensoryFrame.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

#include "filter/detail/FilterState.h"
#include "filter/detail/ParticleStep.h"

namespace acslam
{
using mrpt::bayes::CParticleFilter;

FastSlamPdf::FastSlamPdf(size_t numParticles) : m_state(std::make_unique<State>())
{
    reset(numParticles);
}

FastSlamPdf::FastSlamPdf(const FastSlamPdf& o)
    : CParticleFilterData(o), options(o.options), m_state(std::make_unique<State>(*o.m_state))
{
}

FastSlamPdf& FastSlamPdf::operator=(const FastSlamPdf& o)
{
    if (this == &o) return *this;
    CParticleFilterData::operator=(o);
    options = o.options;
    *m_state = *o.m_state;
    return *this;
}

FastSlamPdf::FastSlamPdf(FastSlamPdf&&) noexcept = default;
FastSlamPdf& FastSlamPdf::operator=(FastSlamPdf&&) noexcept = default;
FastSlamPdf::~FastSlamPdf() = default;

void FastSlamPdf::reset(size_t numParticles)
{
    m_particles.assign(numParticles, CParticleData{});
    State& s = *m_state;
    s.slotRng.clear();
    s.knownIds.clear();
    s.cellSize = 0;
    s.steps = 0;
    s.invalidMeasurements = 0;
    s.underflowSteps = 0;
    s.prunedLandmarks = 0;
    s.outliers = 0;
    s.nisSum = 0;
    s.nisCount = 0;
    s.closureWindow.clear();
    s.closuresLastStep = s.closures = {};
    s.genealogy.clear();
}

void FastSlamPdf::setMap(const std::vector<Landmark>& map, double cellSize)
{
    if (!(cellSize > 0)) throw std::invalid_argument("setMap: cellSize must be > 0");
    m_state->cellSize = cellSize;
    m_state->knownIds.clear();
    SharedLandmarkMap shared;
    shared.setCellSize(cellSize);
    for (size_t i = 0; i < map.size(); i++)
    {
        Landmark lm = map[i];
        lm.hits = std::numeric_limits<uint16_t>::max();  // known: never tentative
        shared.push_back(lm);
        if (map[i].id >= 0) m_state->knownIds.set(map[i].id, i);
    }
    for (auto& p : m_particles)
    {
        p.d.landmarks = shared;
        p.d.tentative.clear();
    }
}

void FastSlamPdf::setSeed(uint32_t seed)
{
    m_state->seed = seed;
    m_state->rng = mrpt::random::CRandomGenerator(seed);
    m_state->slotRng.clear();
}

size_t FastSlamPdf::stepCount() const
{
    return m_state->steps;
}
size_t FastSlamPdf::prunedLandmarks() const
{
    return m_state->prunedLandmarks;
}
size_t FastSlamPdf::invalidMeasurements() const
{
    return m_state->invalidMeasurements;
}
double FastSlamPdf::outlierMeasurements() const
{
    return m_state->outliers;
}
size_t FastSlamPdf::underflowSteps() const
{
    return m_state->underflowSteps;
}
const ClosureStats& FastSlamPdf::lastStepClosures() const
{
    return m_state->closuresLastStep;
}
const ClosureStats& FastSlamPdf::closures() const
{
    return m_state->closures;
}
double FastSlamPdf::lastWeightExponent() const
{
    return m_state->weightExponent;
}

double FastSlamPdf::meanNis() const
{
    return m_state->nisCount ? m_state->nisSum / static_cast<double>(m_state->nisCount)
                             : std::numeric_limits<double>::quiet_NaN();
}

size_t FastSlamPdf::commonAncestorDepth() const
{
    const size_t steps = m_state->steps;
    return steps == 0 ? 0 : m_state->genealogy.commonAncestorDepth(steps - 1, m_particles.size());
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

PoseEstimate resolveEstimate(PoseEstimate kind, Preset preset)
{
    if (kind != PoseEstimate::Auto) return kind;
    return preset == Preset::Paper ? PoseEstimate::BestParticle : PoseEstimate::WeightedMean;
}

namespace
{
using Particles = FastSlamPdf::CParticleList;

/** The weighted mean of the particles' pose estimates under relative weights `w`. */
TPose2D meanPoseOf(const Particles& particles, const std::vector<double>& w)
{
    std::vector<TPose2D> means;
    means.reserve(particles.size());
    for (const auto& p : particles) means.push_back(p.d.mean);
    return weightedMeanOf(means, w);
}

/** FilterEstimate::cov about `center` under relative weights `w`. */
Matrix3 covarianceAbout(const Particles& particles, const std::vector<double>& w,
                        const TPose2D& center)
{
    double sw = 0;
    Matrix3 cov = Matrix3::Zero();
    for (size_t i = 0; i < w.size(); i++)
    {
        const FastSlamParticle& p = particles[i].d;
        const Vector3 d(p.mean.x - center.x, p.mean.y - center.y,
                        wrapAngle(p.mean.phi - center.phi));
        sw += w[i];
        cov += w[i] * (d * d.transpose() + p.meanCov + p.drift);
    }
    return cov / sw;
}
}  // namespace

TPose2D FastSlamPdf::weightedMeanPose() const
{
    return meanPoseOf(m_particles, relativeWeights(logWeights()));
}

Matrix3 FastSlamPdf::poseCovarianceAbout(const TPose2D& center) const
{
    return covarianceAbout(m_particles, relativeWeights(logWeights()), center);
}

Matrix3 FastSlamPdf::weightedPoseCovariance() const
{
    const std::vector<double> w = relativeWeights(logWeights());
    return covarianceAbout(m_particles, w, meanPoseOf(m_particles, w));
}

FilterEstimate FastSlamPdf::estimate(PoseEstimate kind) const
{
    FilterEstimate e;
    e.kind = resolveEstimate(kind, options.preset);
    const std::vector<double> w = relativeWeights(logWeights());  // once for pose and covariance
    e.pose =
        e.kind == PoseEstimate::BestParticle ? bestParticle().mean : meanPoseOf(m_particles, w);
    e.cov = covarianceAbout(m_particles, w, e.pose);
    e.ancestorDepth = commonAncestorDepth();
    e.weightExponent = m_state->weightExponent;
    return e;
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
    std::vector<size_t> indices =
        options.resampling_selection == ResamplingSelection::Tournament
            ? tournamentSelection(logW, n, options.tournament_size, m_state->rng)
            : proportionalResampling(pfOpts.resamplingMethod, logW, n, m_state->rng);
    // New particle i is a copy of old particle indices[i] once sorted, as performSubstitution()
    // orders them (tournament selection draws them in any order): the genealogy records that.
    std::sort(indices.begin(), indices.end());
    performSubstitution(indices);
    m_state->genealogy.resampled(m_state->steps, indices);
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
    State& s = *m_state;
    options.validate();  // options set or changed in code: the INI's errors, before the step
    if (s.steps > 0) resample(pfOpts);

    const MotionModel motion = motionModelOf(action, options.motion);
    const std::vector<step::Measurement> measurements =
        sf ? step::measurementsOf(options, *sf, &s.invalidMeasurements)
           : std::vector<step::Measurement>{};
    const std::vector<step::SensorView> views = sf && options.landmark_existence
                                                    ? step::sensorViewsOf(options, *sf)
                                                    : std::vector<step::SensorView>{};
    const std::vector<double> logWBefore = logWeights();
    if (s.cellSize <= 0 && !measurements.empty())
    {  // Grid cells: 1/8 of the sensor's range (a few cells per query, a few landmarks per
       // cell: the fastest of 1/4, 1/8, 1/16, 1/32 on Victoria Park), fixed by the first
       // measurement, which is every particle's first landmark.
        const step::Measurement& m = measurements.front();
        s.cellSize = (m.maxRange > 0 ? m.maxRange : 4 * m.z[0]) / 8;
        if (!(s.cellSize >= 1e-3) || !std::isfinite(s.cellSize)) s.cellSize = 1.0;
    }
    step::updateClosureWindow(options, s.steps, measurements, s.closureWindow);
    step::StepContext ctx{options,         s.steps, s.cellSize,   s.knownIds,
                          s.closureWindow, motion,  measurements, views};
    ctx.closureScreen = screenClosures(ctx);
    runParticles(ctx);
    weigh(logWBefore, pfOpts.powFactor);
    collectCounts();
    s.steps++;
}

bool FastSlamPdf::screenClosures(const step::StepContext& ctx) const
{
    if (options.closure.mode == LoopClosureMode::None || m_particles.empty()) return false;
    // The heaviest particle at its odometry prediction stands for all: the others look only
    // when it finds a closure (their maps share its ancestors'; this saves the search on
    // every other step).
    const FastSlamParticle& p = getMostLikelyParticle()->d;
    const Matrix3 J = composeJacobianIncrement(p.pose);
    PoseGaussian pose;
    pose.mean = compose(p.pose, ctx.motion.mean());
    pose.cov = J * ctx.motion.cov() * J.transpose();
    return step::detectClosure(ctx, p, pose).accepted;
}

void FastSlamPdf::runParticles(const step::StepContext& ctx)
{
    State& s = *m_state;
    const size_t n = m_particles.size();
    s.stepLogLik.assign(n, 0.0);
    if (options.num_threads == 0)
    {
        if (s.scratch.empty()) s.scratch.resize(1);
        step::ParticleStep stepper(ctx, s.scratch[0]);
        for (size_t i = 0; i < n; i++) s.stepLogLik[i] = stepper.run(m_particles[i].d, s.rng);
        return;
    }
    // One random stream per particle slot, whatever thread runs it: the same output for every
    // thread count.
    while (s.slotRng.size() < n)
        s.slotRng.emplace_back(s.seed ^
                               (0x9E3779B9u * static_cast<uint32_t>(s.slotRng.size() + 1)));
    const size_t threads = std::min<size_t>(options.num_threads, n);
    if (s.scratch.size() < threads) s.scratch.resize(threads);
    std::vector<std::exception_ptr> errors(threads);
    const auto work = [&](size_t t)
    {
        try
        {
            step::ParticleStep stepper(ctx, s.scratch[t]);
            for (size_t i = t * n / threads; i < (t + 1) * n / threads; i++)
                s.stepLogLik[i] = stepper.run(m_particles[i].d, s.slotRng[i]);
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

void FastSlamPdf::weigh(const std::vector<double>& logWBefore, double powFactor)
{
    State& s = *m_state;
    // [PF_options] powFactor flattens the step's likelihoods, or less (flattening_ess_floor).
    s.weightExponent =
        flatteningExponent(logWBefore, s.stepLogLik, options.flattening_ess_floor, powFactor);
    for (size_t i = 0; i < m_particles.size(); i++)
        m_particles[i].log_w += s.weightExponent * s.stepLogLik[i];
    recoverFromUnderflow(logWBefore);
}

void FastSlamPdf::collectCounts()
{
    State& s = *m_state;
    const auto n = static_cast<double>(m_particles.size());
    s.closuresLastStep = {};
    for (step::Scratch& sc : s.scratch)
    {
        s.prunedLandmarks += std::exchange(sc.prunedTotal, 0);
        s.outliers += static_cast<double>(std::exchange(sc.outliers, 0)) / n;
        s.nisSum += std::exchange(sc.nisSum, 0.0);
        s.nisCount += std::exchange(sc.nisCount, 0);
        s.closuresLastStep += std::exchange(sc.closures, {});
    }
    s.closures += s.closuresLastStep;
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
    if (!(bestFactor >= zero) || !anyFinite) m_state->underflowSteps++;
    if (!anyFinite)
        for (auto& p : m_particles) p.log_w = 0;  // nothing left to rank them by
    else
        for (auto& p : m_particles)
            if (std::isnan(p.log_w)) p.log_w = -std::numeric_limits<double>::infinity();
}

void FastSlamPdf::prediction_and_update_pfOptimalProposal(
    const mrpt::obs::CActionCollection*, const mrpt::obs::CSensoryFrame*,
    const CParticleFilter::TParticleFilterOptions&)
{
    throw std::invalid_argument(
        "[PF_options] PF_algorithm = pfOptimalProposal: acslam's PDF has one proposal per "
        "[FastSLAM] algorithm (FastSLAM2 is the optimal one); set PF_algorithm = "
        "pfStandardProposal");
}

}  // namespace acslam
