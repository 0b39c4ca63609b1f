// SPDX-License-Identifier: BSD-3-Clause
/** @file MotionModel.h
 * @brief The odometry motion model of one step, built from an MRPT
 * mrpt::obs::CActionRobotMovement2D (Gaussian or Thrun) or from INI overrides.
 */
#pragma once

#include <acslam/filter/range_bearing.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/typemeta/TEnumType.h>

namespace acslam
{
/** Which motion model a step uses. */
enum class MotionModelType
{
    FromRawlog,  //!< whatever each CActionRobotMovement2D says (its pose PDF, or Thrun's model)
    Gaussian,    //!< MRPT's Gaussian model, recomputed from the raw odometry increment
    Thrun        //!< Thrun's odometry model, from the raw odometry increment
};

/** INI-overridable motion model parameters (section [FastSLAM], prefix motion_). */
struct MotionModelOptions : public mrpt::config::CLoadableOptions
{
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s) override;
    /** Checks every key's range as loading would (std::invalid_argument naming section `s`). */
    void validate(const std::string& s) const;
    void saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const override;

    MotionModelType motion_model = MotionModelType::FromRawlog;
    // Gaussian model (MRPT's CActionRobotMovement2D::TMotionModelOptions::gaussianModel).
    double gaussian_a1 = 0.01;                         //!< std of XY per metre travelled [m/m]
    double gaussian_a2 = mrpt::RAD2DEG(0.001);         //!< std of XY per radian turned [m/rad]
    double gaussian_a3 = mrpt::DEG2RAD(1.0);           //!< std of phi per metre travelled [rad/m]
    double gaussian_a4 = 0.05;                         //!< std of phi per radian turned [rad/rad]
    double gaussian_min_std_xy = 0.01;                 //!< [m]
    double gaussian_min_std_phi = mrpt::DEG2RAD(0.2);  //!< [rad]; INI key in degrees
    // Thrun's model, as standard deviations that grow linearly with the motion.
    double thrun_alpha1_rot_rot = 0.05;                     //!< [rad/rad]
    double thrun_alpha2_rot_trans = mrpt::DEG2RAD(4.0);     //!< [rad/m]
    double thrun_alpha3_trans_trans = 0.01;                 //!< [m/m]
    double thrun_alpha4_trans_rot = mrpt::RAD2DEG(0.0001);  //!< [m/rad]
    double thrun_additional_std_xy = 0.001;                 //!< [m]
    double thrun_additional_std_phi = mrpt::DEG2RAD(0.05);  //!< [rad]; INI key in degrees
};

/** The same model as MRPT's motion-model options (Gaussian unless `motion_model` is Thrun), to
 * write into a CActionRobotMovement2D. */
mrpt::obs::CActionRobotMovement2D::TMotionModelOptions toMrpt(const MotionModelOptions& o);

/** The motion of one step: the increment's mean and covariance (robot frame), and a sampler.
 * A default-constructed model is "no motion" (zero increment, zero covariance). */
class MotionModel
{
public:
    MotionModel() = default;
    /** From an action, applying the INI overrides of `opts`. Throws on a non-finite increment. */
    MotionModel(const mrpt::obs::CActionRobotMovement2D& action, const MotionModelOptions& opts);

    const TPose2D& mean() const { return m_mean; }  //!< increment mean, robot frame
    const Matrix3& cov() const { return m_cov; }    //!< increment covariance, robot frame
    bool isStill() const { return m_still; }        //!< true: no odometry this step

    /** A random increment drawn from the model. */
    TPose2D sample(mrpt::random::CRandomGenerator& rng) const;

private:
    bool m_still = true;
    bool m_thrun = false;
    TPose2D m_mean{0, 0, 0};
    Matrix3 m_cov = Matrix3::Zero();
    Matrix3 m_covSqrt = Matrix3::Zero();  //!< lower Cholesky factor of m_cov (Gaussian)
    // Thrun: the raw increment decomposed as rot1, trans, rot2, and the std of each.
    double m_rot1 = 0, m_trans = 0, m_rot2 = 0;
    double m_stdRot1 = 0, m_stdTrans = 0, m_stdRot2 = 0, m_addStdXY = 0, m_addStdPhi = 0;
};

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::MotionModelType)
MRPT_FILL_ENUM_CUSTOM_NAME(MotionModelType::FromRawlog, "FromRawlog");
MRPT_FILL_ENUM_CUSTOM_NAME(MotionModelType::Gaussian, "Gaussian");
MRPT_FILL_ENUM_CUSTOM_NAME(MotionModelType::Thrun, "Thrun");
MRPT_ENUM_TYPE_END()
