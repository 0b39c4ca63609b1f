// SPDX-License-Identifier: BSD-3-Clause
/** @file MotionModel.cpp
 * @brief Per-step odometry motion model (Gaussian or Thrun) from CActionRobotMovement2D.
 */
#include <acslam/filter/MotionModel.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/poses/CPosePDF.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "detail/ini.h"

namespace acslam
{
using mrpt::obs::CActionRobotMovement2D;

namespace
{
using O = MotionModelOptions;
using detail::degreesOption;
using detail::nonNegative;
using detail::option;
const char* const kNonNegative = "must be >= 0";

/** Every motion key, in the order they are written. */
const std::vector<detail::Option<O>>& declarations()
{
    static const std::vector<detail::Option<O>> all{
        option<O>("motion_model", &O::motion_model,
                  "FromRawlog (each action's own model) | Gaussian | Thrun (recomputed from the "
                  "raw odometry increment with the parameters below)"),
        option<O>("motion_gaussian_a1", &O::gaussian_a1, "Gaussian: XY std per metre [m/m]",
                  nonNegative, kNonNegative),
        option<O>("motion_gaussian_a2", &O::gaussian_a2, "Gaussian: XY std per radian [m/rad]",
                  nonNegative, kNonNegative),
        degreesOption<O>("motion_gaussian_a3_deg", &O::gaussian_a3,
                         "Gaussian: heading std per metre [deg/m]", nonNegative, kNonNegative),
        option<O>("motion_gaussian_a4", &O::gaussian_a4,
                  "Gaussian: heading std per radian [rad/rad]", nonNegative, kNonNegative),
        option<O>("motion_gaussian_min_std_xy", &O::gaussian_min_std_xy,
                  "Gaussian: minimum XY std [m]", nonNegative, kNonNegative),
        degreesOption<O>("motion_gaussian_min_std_phi_deg", &O::gaussian_min_std_phi,
                         "Gaussian: minimum heading std [deg]", nonNegative, kNonNegative),
        option<O>("motion_thrun_alpha1_rot_rot", &O::thrun_alpha1_rot_rot,
                  "Thrun: rotation std per radian turned [rad/rad]", nonNegative, kNonNegative),
        option<O>("motion_thrun_alpha2_rot_trans", &O::thrun_alpha2_rot_trans,
                  "Thrun: rotation std per metre travelled [rad/m]", nonNegative, kNonNegative),
        option<O>("motion_thrun_alpha3_trans_trans", &O::thrun_alpha3_trans_trans,
                  "Thrun: translation std per metre travelled [m/m]", nonNegative, kNonNegative),
        option<O>("motion_thrun_alpha4_trans_rot", &O::thrun_alpha4_trans_rot,
                  "Thrun: translation std per radian turned [m/rad]", nonNegative, kNonNegative),
        option<O>("motion_thrun_additional_std_xy", &O::thrun_additional_std_xy,
                  "Thrun: additional XY std per step [m]", nonNegative, kNonNegative),
        degreesOption<O>("motion_thrun_additional_std_phi_deg", &O::thrun_additional_std_phi,
                         "Thrun: additional heading std per step [deg]", nonNegative, kNonNegative),
    };
    return all;
}
}  // namespace

void MotionModelOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                            const std::string& s)
{
    detail::readAll(declarations(), *this, c, s);
}

void MotionModelOptions::validate(const std::string& s) const
{
    detail::checkAll(declarations(), *this, s);
}

void MotionModelOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c,
                                          const std::string& s) const
{
    detail::writeAll(declarations(), *this, c, s);
}

CActionRobotMovement2D::TMotionModelOptions toMrpt(const MotionModelOptions& o)
{
    CActionRobotMovement2D::TMotionModelOptions mo;
    mo.modelSelection = o.motion_model == MotionModelType::Thrun
                            ? CActionRobotMovement2D::mmThrun
                            : CActionRobotMovement2D::mmGaussian;
    mo.gaussianModel = {o.gaussian_a1, o.gaussian_a2,         o.gaussian_a3,
                        o.gaussian_a4, o.gaussian_min_std_xy, o.gaussian_min_std_phi};
    auto& t = mo.thrunModel;
    t.alfa1_rot_rot = static_cast<float>(o.thrun_alpha1_rot_rot);
    t.alfa2_rot_trans = static_cast<float>(o.thrun_alpha2_rot_trans);
    t.alfa3_trans_trans = static_cast<float>(o.thrun_alpha3_trans_trans);
    t.alfa4_trans_rot = static_cast<float>(o.thrun_alpha4_trans_rot);
    t.additional_std_XY = static_cast<float>(o.thrun_additional_std_xy);
    t.additional_std_phi = static_cast<float>(o.thrun_additional_std_phi);
    return mo;
}

namespace
{
/** Lower factor L with L L^T = C for a symmetric positive semi-definite C. */
Matrix3 covarianceSqrt(const Matrix3& C)
{
    Eigen::LLT<Matrix3> llt(C);
    if (llt.info() == Eigen::Success) return llt.matrixL();
    Eigen::SelfAdjointEigenSolver<Matrix3> es(C);
    return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}
}  // namespace

MotionModel::MotionModel(const CActionRobotMovement2D& action, const MotionModelOptions& opts)
    : m_still(false)
{
    const mrpt::poses::CPose2D& raw = action.rawOdometryIncrementReading;
    const bool useThrun =
        opts.motion_model == MotionModelType::Thrun ||
        (opts.motion_model == MotionModelType::FromRawlog &&
         action.motionModelConfiguration.modelSelection == CActionRobotMovement2D::mmThrun);
    if (useThrun)
    {
        auto a1 = opts.thrun_alpha1_rot_rot, a2 = opts.thrun_alpha2_rot_trans;
        auto a3 = opts.thrun_alpha3_trans_trans, a4 = opts.thrun_alpha4_trans_rot;
        m_addStdXY = opts.thrun_additional_std_xy;
        m_addStdPhi = opts.thrun_additional_std_phi;
        if (opts.motion_model == MotionModelType::FromRawlog)
        {
            const auto& t = action.motionModelConfiguration.thrunModel;
            a1 = t.alfa1_rot_rot, a2 = t.alfa2_rot_trans, a3 = t.alfa3_trans_trans,
            a4 = t.alfa4_trans_rot;
            m_addStdXY = t.additional_std_XY, m_addStdPhi = t.additional_std_phi;
        }
        m_thrun = true;
        m_trans = std::hypot(raw.x(), raw.y());
        m_rot1 = m_trans < 1e-6 ? 0.0 : std::atan2(raw.y(), raw.x());
        m_rot2 = wrapAngle(raw.phi() - m_rot1);
        m_stdRot1 = a1 * std::abs(m_rot1) + a2 * m_trans;
        m_stdTrans = a3 * m_trans + a4 * (std::abs(m_rot1) + std::abs(m_rot2));
        m_stdRot2 = a1 * std::abs(m_rot2) + a2 * m_trans;
        m_mean = {raw.x(), raw.y(), raw.phi()};
        // Linearized covariance of (trans cos rot1, trans sin rot1, rot1 + rot2):
        const double c = std::cos(m_rot1), s = std::sin(m_rot1);
        Matrix3 J;
        J << -m_trans * s, c, 0, m_trans * c, s, 0, 1, 0, 1;
        const Vector3 var(m_stdRot1 * m_stdRot1, m_stdTrans * m_stdTrans, m_stdRot2 * m_stdRot2);
        m_cov = J * var.asDiagonal() * J.transpose();
        m_cov.diagonal() +=
            Vector3(m_addStdXY * m_addStdXY, m_addStdXY * m_addStdXY, m_addStdPhi * m_addStdPhi);
    }
    else
    {
        mrpt::math::CMatrixDouble33 cov;
        mrpt::poses::CPose2D mean;
        if (opts.motion_model == MotionModelType::Gaussian)
        {
            CActionRobotMovement2D a;
            a.computeFromOdometry(raw, toMrpt(opts));
            a.poseChange->getCovarianceAndMean(cov, mean);
        }
        else
        {
            if (!action.poseChange)
                throw std::invalid_argument("odometry action without a pose change PDF");
            action.poseChange->getCovarianceAndMean(cov, mean);
        }
        m_mean = {mean.x(), mean.y(), mean.phi()};
        m_cov = cov.asEigen();
        m_covSqrt = covarianceSqrt(m_cov);
    }
    if (!std::isfinite(m_mean.x) || !std::isfinite(m_mean.y) || !std::isfinite(m_mean.phi) ||
        !m_cov.allFinite())
        throw std::invalid_argument("odometry increment or its covariance is not finite");
}

TPose2D MotionModel::sample(mrpt::random::CRandomGenerator& rng) const
{
    if (m_still) return {0, 0, 0};
    if (m_thrun)
    {
        const double rot1 = m_rot1 + m_stdRot1 * rng.drawGaussian1D_normalized();
        const double trans = m_trans + m_stdTrans * rng.drawGaussian1D_normalized();
        const double rot2 = m_rot2 + m_stdRot2 * rng.drawGaussian1D_normalized();
        return {trans * std::cos(rot1) + m_addStdXY * rng.drawGaussian1D_normalized(),
                trans * std::sin(rot1) + m_addStdXY * rng.drawGaussian1D_normalized(),
                wrapAngle(rot1 + rot2 + m_addStdPhi * rng.drawGaussian1D_normalized())};
    }
    Vector3 n;
    for (int i = 0; i < 3; i++) n[i] = rng.drawGaussian1D_normalized();
    const Vector3 d = m_covSqrt * n;
    return {m_mean.x + d[0], m_mean.y + d[1], wrapAngle(m_mean.phi + d[2])};
}

}  // namespace acslam
