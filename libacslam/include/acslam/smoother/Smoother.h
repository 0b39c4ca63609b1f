// SPDX-License-Identifier: BSD-3-Clause
/** @file Smoother.h
 * @brief Nonlinear least squares over a planar path and a landmark map (Ceres Solver): odometry
 * factors between poses and range-bearing factors from a pose to a landmark, the first pose
 * held fixed (the gauge). Independent of the particle filter: a problem is plain data, built by
 * whoever has the associations (the floor from a rawlog's true IDs, later the filter's shared
 * path).
 *
 * Residuals: an odometry factor from pose i to pose j with increment u (mean, covariance S, in
 * the frame of pose i) has r = S^-1/2 (between(x_i, x_j) - u), heading wrapped; a range-bearing
 * factor has r = R^-1/2 (g(x, m) - z), bearing wrapped, with g = predictMeasurement()
 * (filter/range_bearing.h, the filter's one measurement model), under a robust loss.
 */
#pragma once

#include <acslam/filter/range_bearing.h>
#include <mrpt/typemeta/TEnumType.h>

#include <cstddef>
#include <string>
#include <vector>

namespace acslam
{
/** An odometry factor: the increment from pose `from` to pose `to`, in the frame of `from`. */
struct OdometryFactor
{
    size_t from = 0, to = 0;        //!< pose indices
    TPose2D increment{0, 0, 0};     //!< mean [m, m, rad]
    Matrix3 cov = Matrix3::Zero();  //!< covariance of the increment; positive definite
};

/** A range-bearing factor: landmark `landmark` measured from pose `pose`. */
struct RangeBearingFactor
{
    size_t pose = 0, landmark = 0;    //!< indices
    Vector2 z{0, 0};                  //!< (range [m], bearing [rad])
    Matrix2 R = Matrix2::Identity();  //!< measurement covariance; positive definite
    TPose2D sensor{0, 0, 0};          //!< sensor pose on the robot
};

/** The variables with their starting values, and the factors between them. Pose 0 is held
 * fixed; a landmark no factor observes keeps its starting value. */
struct SmoothingProblem
{
    std::vector<TPose2D> poses;
    std::vector<Vector2> landmarks;
    std::vector<OdometryFactor> odometry;
    std::vector<RangeBearingFactor> observations;
};

/** The robust loss of the range-bearing factors (odometry factors have none). */
enum class RobustLoss
{
    None,   //!< plain least squares
    Huber,  //!< quadratic up to `loss_scale` whitened units, linear beyond (ceres::HuberLoss)
    Cauchy  //!< log(1 + s / scale^2) (ceres::CauchyLoss)
};

/** The linear solver of each Gauss-Newton step. */
enum class SmootherLinearSolver
{
    SparseNormalCholesky,  //!< ceres::SPARSE_NORMAL_CHOLESKY
    SparseSchur            //!< ceres::SPARSE_SCHUR, landmarks eliminated first
};

struct SmootherOptions
{
    RobustLoss loss = RobustLoss::Huber;
    double loss_scale = 3.0;  //!< [whitened units, sigma] where the loss leaves the quadratic
    SmootherLinearSolver linear_solver = SmootherLinearSolver::SparseNormalCholesky;
    int max_iterations = 100;
    double function_tolerance = 1e-8;   //!< relative cost change that ends the solve
    int num_threads = 1;                //!< 1: results bit-identical run to run
    bool landmark_covariances = false;  //!< also the landmarks' marginals (ceres::Covariance)

    /** Throws std::invalid_argument naming the option out of range. */
    void validate() const;
};

struct SmoothingResult
{
    std::vector<TPose2D> poses;  //!< headings wrapped
    std::vector<Vector2> landmarks;
    /** Marginal covariance of each landmark (landmark_covariances), else empty; NaN where
     * Ceres could not compute one (a landmark no factor observes, a rank-deficient problem). */
    std::vector<Matrix2> landmark_covariances;
    size_t iterations = 0;    //!< Levenberg-Marquardt iterations
    double initial_cost = 0;  //!< Ceres' cost (half the robustified sum of squares)
    double final_cost = 0;
    double cpu_s = 0;        //!< thread CPU time of the solve (and the covariances) [s]
    bool converged = false;  //!< Ceres stopped on a tolerance, not on max_iterations
    std::string report;      //!< Ceres' one-line summary
};

/** Solves `problem` from its starting values. Throws std::invalid_argument on an index out of
 * range, a non-finite value or a covariance that is not positive definite. */
SmoothingResult smooth(const SmoothingProblem& problem, const SmootherOptions& options = {});

/** Each factor's squared whitened error e^T S^-1 e at the problem's values (no robust loss):
 * about 3 per odometry factor and 2 per range-bearing factor on average when the noise models
 * are right. NaN where a value is not finite. */
struct FactorErrors
{
    std::vector<double> odometry;      //!< one per problem.odometry
    std::vector<double> observations;  //!< one per problem.observations
};
FactorErrors factorErrors(const SmoothingProblem& problem);

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::RobustLoss)
MRPT_FILL_ENUM_CUSTOM_NAME(RobustLoss::None, "None");
MRPT_FILL_ENUM_CUSTOM_NAME(RobustLoss::Huber, "Huber");
MRPT_FILL_ENUM_CUSTOM_NAME(RobustLoss::Cauchy, "Cauchy");
MRPT_ENUM_TYPE_END()

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::SmootherLinearSolver)
MRPT_FILL_ENUM_CUSTOM_NAME(SmootherLinearSolver::SparseNormalCholesky, "SPARSE_NORMAL_CHOLESKY");
MRPT_FILL_ENUM_CUSTOM_NAME(SmootherLinearSolver::SparseSchur, "SPARSE_SCHUR");
MRPT_ENUM_TYPE_END()
