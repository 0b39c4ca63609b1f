// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_filter_step.cpp
 * @brief libFuzzer target: a few steps of acslam::FastSlamPdf, run by
 * mrpt::bayes::CParticleFilter::executeOn(), on odometry and bearing-range observations built
 * from the input: NaN, infinite, negative, zero and huge ranges, bearings, IDs, sensor limits,
 * noise and odometry increments, empty or missing frames and actions, decreasing timestamps.
 *
 * The filter options are written as an INI [FastSLAM] section and loaded by
 * FastSlamPdf::TOptions::loadFromConfigFile(), so they are always options a user could give
 * (the loader rejects the rest). A step may throw a std::exception; after every step that did
 * not, each particle pose must be finite (fuzz_common.h traps otherwise). The first exception
 * ends the input, as it ends a run.
 */
#include <acslam/filter/FastSlamPdf.h>
#include <fuzzer/FuzzedDataProvider.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>

#include "fuzz_common.h"

namespace
{
using mrpt::bayes::CParticleFilter;
using mrpt::obs::CActionCollection;
using mrpt::obs::CActionRobotMovement2D;
using mrpt::obs::CObservationBearingRange;
using mrpt::obs::CSensoryFrame;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kMaxSteps = 8;
constexpr size_t kMaxObservations = 3;   //!< per frame
constexpr size_t kMaxMeasurements = 12;  //!< per observation

/** A double: an edge case, a value of a typical scale, or any finite value. */
double anyDouble(FuzzedDataProvider& in)
{
    static constexpr double kSpecial[] = {0.0,   -0.0,   1.0,    -1.0,    0.5,      1e-3,
                                          1e-9,  1e-300, 5e-324, 1e6,     -1e6,     1e30,
                                          -1e30, 1e300,  -1e300, DBL_MAX, -DBL_MAX, kNaN,
                                          kInf,  -kInf,  M_PI,   -M_PI,   2 * M_PI, 100.0};
    switch (in.ConsumeIntegralInRange<int>(0, 2))
    {
        case 0:
            return in.PickValueInArray(kSpecial);
        case 1:
            return in.ConsumeFloatingPointInRange<double>(-20.0, 20.0);
        default:
            return in.ConsumeFloatingPoint<double>();
    }
}

/** A float, the same way (MRPT stores ranges, bearings and sensor limits as float). */
float anyFloat(FuzzedDataProvider& in)
{
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    constexpr float inf = std::numeric_limits<float>::infinity();
    static constexpr float kSpecial[] = {
        0.0f,  -0.0f,   1.0f,     -1.0f, 0.5f, 1e-3f, 1e-30f,      1e-45f,       1e6f,       -1e6f,
        1e30f, FLT_MAX, -FLT_MAX, nan,   inf,  -inf,  3.14159265f, -3.14159265f, 6.2831853f, 10.0f};
    switch (in.ConsumeIntegralInRange<int>(0, 2))
    {
        case 0:
            return in.PickValueInArray(kSpecial);
        case 1:
            return in.ConsumeFloatingPointInRange<float>(-20.0f, 20.0f);
        default:
            return in.ConsumeFloatingPoint<float>();
    }
}

/** A value for an option: usually sensible, sometimes anything (the loader judges it). */
double optionValue(FuzzedDataProvider& in, double lo, double hi)
{
    return in.ConsumeBool() ? in.ConsumeFloatingPointInRange<double>(lo, hi) : anyDouble(in);
}

std::string number(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

/** The [FastSLAM] section a user could have written. */
std::string fastSlamIni(FuzzedDataProvider& in, unsigned& minParticles, unsigned& maxParticles)
{
    static constexpr const char* kMotion[] = {"FromRawlog", "Gaussian", "Thrun"};
    minParticles = in.ConsumeIntegralInRange<unsigned>(1, 6);
    maxParticles = in.ConsumeIntegralInRange<unsigned>(minParticles, 8);
    std::string s = "[FastSLAM]\n";
    const auto key = [&](const char* k, const std::string& v) { s += k + (" = " + v) + "\n"; };
    key("algorithm", mrpt::typemeta::TEnumType<acslam::Algorithm>::value2name(
                         in.PickValueInArray(acslam::kAllAlgorithms)));
    key("use_landmark_ids", in.ConsumeBool() ? "true" : "false");
    const bool mahalanobis = in.ConsumeBool();
    key("association_threshold_type", mahalanobis ? "Mahalanobis" : "LogLikelihood");
    key("association_threshold",
        number(mahalanobis ? optionValue(in, 0.1, 10) : optionValue(in, -50, 0)));
    key("visibility_margin_sigma", number(optionValue(in, 0, 5)));
    key("corrected_pose", in.ConsumeBool() ? "Mean" : "Sample");
    key("pose_uncertainty_in_association", in.ConsumeBool() ? "true" : "false");
    key("min_particles", std::to_string(minParticles));
    key("max_particles", std::to_string(maxParticles));
    key("tournament_size", std::to_string(in.ConsumeIntegralInRange<unsigned>(1, 4)));
    key("num_threads", in.ConsumeBool() ? "2" : "0");
    // Overrides: 0 (or -1 for min_range) takes each observation's value.
    if (in.ConsumeBool()) key("std_range", number(optionValue(in, 0, 1)));
    if (in.ConsumeBool()) key("std_bearing_deg", number(optionValue(in, 0, 10)));
    if (in.ConsumeBool()) key("min_range", number(optionValue(in, -1, 2)));
    if (in.ConsumeBool()) key("max_range", number(optionValue(in, 0, 50)));
    if (in.ConsumeBool()) key("field_of_view_deg", number(optionValue(in, 0, 360)));
    if (in.ConsumeBool())
    {
        key("sensor_pose_from_rawlog", "false");
        key("sensor_x", number(optionValue(in, -1, 1)));
        key("sensor_y", number(optionValue(in, -1, 1)));
        key("sensor_yaw_deg", number(optionValue(in, -180, 180)));
    }
    key("motion_model", in.PickValueInArray(kMotion));
    if (in.ConsumeBool())
    {
        key("motion_gaussian_a1", number(optionValue(in, 0, 1)));
        key("motion_gaussian_min_std_xy", number(optionValue(in, 0, 1)));
        key("motion_thrun_alpha1_rot_rot", number(optionValue(in, 0, 1)));
        key("motion_thrun_additional_std_xy", number(optionValue(in, 0, 1)));
    }
    return s;
}

/** An odometry action (MRPT's Gaussian or Thrun model), an empty action or none. */
CActionCollection::Ptr makeAction(FuzzedDataProvider& in, mrpt::Clock::time_point t)
{
    const int kind = in.ConsumeIntegralInRange<int>(0, 3);
    if (kind == 0) return nullptr;
    auto acts = CActionCollection::Create();
    if (kind == 1) return acts;
    CActionRobotMovement2D::TMotionModelOptions model;
    if (kind == 3)
    {
        model.modelSelection = CActionRobotMovement2D::mmThrun;
        model.thrunModel.nParticlesCount = in.ConsumeIntegralInRange<uint32_t>(1, 50);
        if (in.ConsumeBool())
        {
            model.thrunModel.alfa1_rot_rot = anyFloat(in);
            model.thrunModel.alfa3_trans_trans = anyFloat(in);
            model.thrunModel.additional_std_XY = anyFloat(in);
            model.thrunModel.additional_std_phi = anyFloat(in);
        }
    }
    else if (in.ConsumeBool())
    {
        model.gaussianModel.a1 = anyDouble(in);
        model.gaussianModel.a3 = anyDouble(in);
        model.gaussianModel.minStdXY = anyDouble(in);
        model.gaussianModel.minStdPHI = anyDouble(in);
    }
    const double dx = anyDouble(in), dy = anyDouble(in), dphi = anyDouble(in);
    CActionRobotMovement2D move;
    move.timestamp = t;
    move.computeFromOdometry(mrpt::poses::CPose2D(dx, dy, dphi), model);
    acts->insert(move);
    return acts;
}

CObservationBearingRange::Ptr makeBearingRange(FuzzedDataProvider& in, mrpt::Clock::time_point t)
{
    static constexpr int32_t kIds[] = {-1, 0, 1, 2, 3, 7, -2, INT32_MAX, INT32_MIN};
    auto obs = CObservationBearingRange::Create();
    obs->timestamp = t;
    obs->sensorLabel = "LANDMARKS";
    // Limits and noise: usually sensible, sometimes anything.
    const bool wild = in.ConsumeBool();
    const auto value = [&](float lo, float hi)
    { return wild ? anyFloat(in) : in.ConsumeFloatingPointInRange<float>(lo, hi); };
    obs->minSensorDistance = value(0, 1);
    obs->maxSensorDistance = value(0, 50);
    obs->fieldOfView_yaw = value(0, 6.3f);
    obs->sensor_std_range = value(0, 1);
    obs->sensor_std_yaw = value(0, 0.2f);
    obs->sensor_std_pitch = value(0, 0.2f);
    if (in.ConsumeBool())
        obs->sensorLocationOnRobot =
            mrpt::poses::CPose3D(anyDouble(in), anyDouble(in), 0, anyDouble(in), 0, 0);
    obs->validCovariances = in.ConsumeBool();
    const size_t n = in.ConsumeIntegralInRange<size_t>(0, kMaxMeasurements);
    for (size_t i = 0; i < n && in.remaining_bytes() > 0; i++)
    {
        CObservationBearingRange::TMeasurement m;
        const bool plain = in.ConsumeBool();  // a plausible measurement, or anything
        m.range = plain ? in.ConsumeFloatingPointInRange<float>(0, 20) : anyFloat(in);
        m.yaw = plain ? in.ConsumeFloatingPointInRange<float>(-3.2f, 3.2f) : anyFloat(in);
        m.pitch = 0;
        m.landmarkID = in.ConsumeBool() ? in.PickValueInArray(kIds) : in.ConsumeIntegral<int32_t>();
        m.covariance.setZero();
        if (obs->validCovariances)
        {
            m.covariance(0, 0) = anyDouble(in);
            m.covariance(1, 1) = anyDouble(in);
            m.covariance(0, 1) = m.covariance(1, 0) = in.ConsumeBool() ? 0.0 : anyDouble(in);
        }
        obs->sensedData.push_back(m);
    }
    return obs;
}

/** A frame of 0..kMaxObservations observations (bearing-range, or odometry that the filter
 * ignores), or none. */
CSensoryFrame::Ptr makeFrame(FuzzedDataProvider& in, mrpt::Clock::time_point t)
{
    if (in.ConsumeIntegralInRange<int>(0, 15) == 15) return nullptr;
    auto sf = CSensoryFrame::Create();
    const size_t n = in.ConsumeIntegralInRange<size_t>(0, kMaxObservations);
    for (size_t i = 0; i < n; i++)
    {
        if (in.ConsumeIntegralInRange<int>(0, 7) == 0)
        {
            auto odo = mrpt::obs::CObservationOdometry::Create();
            odo->timestamp = t;
            odo->odometry = mrpt::poses::CPose2D(anyDouble(in), anyDouble(in), anyDouble(in));
            sf->insert(odo);
        }
        else
            sf->insert(makeBearingRange(in, t));
    }
    return sf;
}

/** The next step's timestamp: forward, backward, unchanged, or an extreme (saturating, so
 * that the harness itself has no signed overflow). */
mrpt::Clock::time_point nextTime(FuzzedDataProvider& in, mrpt::Clock::time_point t)
{
    using D = mrpt::Clock::duration;
    const int64_t now = t.time_since_epoch().count();
    const auto shifted = [now](int64_t delta)
    {
        int64_t out = 0;
        if (__builtin_add_overflow(now, delta, &out))
            out = delta > 0 ? std::numeric_limits<int64_t>::max()
                            : std::numeric_limits<int64_t>::min();
        return mrpt::Clock::time_point(D(out));
    };
    switch (in.ConsumeIntegralInRange<int>(0, 3))
    {
        case 0:
            return shifted(in.ConsumeIntegralInRange<int64_t>(0, 100000000));  // <= 10 s ahead
        case 1:
            return shifted(-in.ConsumeIntegralInRange<int64_t>(0, 100000000));
        case 2:
            return t;
        default:
            return mrpt::Clock::time_point(D(in.ConsumeIntegral<int64_t>()));
    }
}

/** ACSLAM_FUZZ_VERBOSE=1: print what an input builds (to turn a reproducer into a test). */
bool verbose()
{
    static const bool on = std::getenv("ACSLAM_FUZZ_VERBOSE") != nullptr;
    return on;
}

double seconds(mrpt::Clock::time_point t)
{
    return static_cast<double>(t.time_since_epoch().count()) * 1e-7;
}

void describe(size_t k, mrpt::Clock::time_point t, const CActionCollection* action,
              const CSensoryFrame* frame)
{
    std::fprintf(stderr, "step %zu: t = %.17g s (raw %lld)\n", k, seconds(t),
                 static_cast<long long>(t.time_since_epoch().count()));
    if (!action)
        std::fprintf(stderr, "  action: none\n");
    else if (const auto move = action->getActionByClass<CActionRobotMovement2D>())
    {
        const auto& r = move->rawOdometryIncrementReading;
        const auto& m = move->motionModelConfiguration;
        std::fprintf(stderr, "  odometry (%.17g, %.17g, %.17g), model %s", r.x(), r.y(), r.phi(),
                     m.modelSelection == CActionRobotMovement2D::mmGaussian ? "Gaussian" : "Thrun");
        if (m.modelSelection == CActionRobotMovement2D::mmGaussian)
            std::fprintf(stderr, " a1 %.17g a3 %.17g minStdXY %.17g minStdPHI %.17g\n",
                         m.gaussianModel.a1, m.gaussianModel.a3, m.gaussianModel.minStdXY,
                         m.gaussianModel.minStdPHI);
        else
            std::fprintf(stderr, " n %u alfa1 %.9g alfa3 %.9g addXY %.9g addPhi %.9g\n",
                         m.thrunModel.nParticlesCount, m.thrunModel.alfa1_rot_rot,
                         m.thrunModel.alfa3_trans_trans, m.thrunModel.additional_std_XY,
                         m.thrunModel.additional_std_phi);
    }
    else
        std::fprintf(stderr, "  action: empty collection\n");
    if (!frame)
    {
        std::fprintf(stderr, "  frame: none\n");
        return;
    }
    std::fprintf(stderr, "  frame: %zu observations\n", frame->size());
    for (const auto& o : *frame)
    {
        const auto* br = dynamic_cast<const CObservationBearingRange*>(o.get());
        if (!br)
        {
            std::fprintf(stderr, "    %s\n", o->GetRuntimeClass()->className);
            continue;
        }
        const auto& sp = br->sensorLocationOnRobot;
        std::fprintf(stderr,
                     "    bearing-range: min %.9g max %.9g fov %.9g std_range %.9g std_yaw %.9g "
                     "sensor (%.17g, %.17g, %.17g) validCovariances %d, %zu measurements\n",
                     br->minSensorDistance, br->maxSensorDistance, br->fieldOfView_yaw,
                     br->sensor_std_range, br->sensor_std_yaw, sp.x(), sp.y(), sp.yaw(),
                     br->validCovariances ? 1 : 0, br->sensedData.size());
        for (const auto& d : br->sensedData)
            std::fprintf(stderr, "      range %.9g yaw %.9g id %d cov (%.17g, %.17g, %.17g)\n",
                         d.range, d.yaw, d.landmarkID, d.covariance(0, 0), d.covariance(1, 1),
                         d.covariance(0, 1));
    }
}

void describePoses(const acslam::FastSlamPdf& pdf)
{
    for (const auto& p : pdf.m_particles)
        std::fprintf(stderr, "  particle (%.17g, %.17g, %.17g) log_w %.17g\n", p.d.pose.x,
                     p.d.pose.y, p.d.pose.phi, p.log_w);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    FuzzedDataProvider in(data, size);
    unsigned minParticles = 1, maxParticles = 1;
    const std::string ini = fastSlamIni(in, minParticles, maxParticles);

    CParticleFilter pf;
    pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
    auto& o = pf.m_options;
    o.PF_algorithm = CParticleFilter::pfStandardProposal;  // pfOptimalProposal throws: tested
    static constexpr CParticleFilter::TParticleResamplingAlgorithm kResampling[] = {
        CParticleFilter::prMultinomial, CParticleFilter::prStratified,
        CParticleFilter::prSystematic};
    o.resamplingMethod = in.PickValueInArray(kResampling);
    o.adaptiveSampleSize = true;  // required by FastSlamPdf (SlamConfig::fromIni checks it)
    o.BETA = in.ConsumeProbability<double>();
    o.sampleSize = in.ConsumeIntegralInRange<unsigned>(minParticles, maxParticles);

    acslam::FastSlamPdf pdf(o.sampleSize);
    try
    {
        pdf.options.loadFromConfigFile(mrpt::config::CConfigFileMemory(ini), "FastSLAM");
    }
    catch (const std::exception&)
    {
        return 0;  // options a user could not give either
    }
    pdf.setSeed(in.ConsumeIntegral<uint32_t>());
    if (verbose())
        std::fprintf(stderr, "%sPF_algorithm %d resamplingMethod %d BETA %.17g sampleSize %u\n",
                     ini.c_str(), static_cast<int>(o.PF_algorithm),
                     static_cast<int>(o.resamplingMethod), o.BETA, o.sampleSize);

    mrpt::Clock::time_point t = mrpt::Clock::fromDouble(1000.0);
    const size_t steps = in.ConsumeIntegralInRange<size_t>(1, kMaxSteps);
    try
    {
        for (size_t k = 0; k < steps; k++)
        {
            t = nextTime(in, t);
            const auto action = makeAction(in, t);
            const auto frame = makeFrame(in, t);
            if (verbose()) describe(k, t, action.get(), frame.get());
            pf.executeOn(pdf, action.get(), frame.get());
            if (verbose()) describePoses(pdf);
            acslam::fuzz::checkStep(pdf, k);
        }
    }
    catch (const std::exception& e)
    {
        if (verbose()) std::fprintf(stderr, "exception: %s\n", e.what());
    }
    return 0;
}
