// SPDX-License-Identifier: BSD-3-Clause
/** @file Smoother.cpp
 * @brief The problem built in one place from its factors, solved by Ceres, and its factors'
 * whitened errors.
 */
#include <acslam/smoother/Smoother.h>
#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "detail/cpu_time.h"
#include "smoother/detail/Factors.h"

namespace acslam
{
void SmootherOptions::validate() const
{
    const auto fail = [](const std::string& what)
    { throw std::invalid_argument("smoother options: " + what); };
    if (!(loss_scale > 0) || !std::isfinite(loss_scale))
        fail("loss_scale must be finite and > 0, not " + std::to_string(loss_scale));
    if (max_iterations < 1) fail("max_iterations must be >= 1");
    if (!(function_tolerance > 0)) fail("function_tolerance must be > 0");
    if (num_threads < 1) fail("num_threads must be >= 1");
}

namespace
{
using smoother::OdometryCost;
using smoother::RangeBearingCost;
using smoother::sqrtInformation;

void checkIndices(const SmoothingProblem& p)
{
    const auto fail = [](const std::string& what)
    { throw std::invalid_argument("smooth: " + what); };
    for (const auto& f : p.odometry)
        if (f.from >= p.poses.size() || f.to >= p.poses.size() || f.from == f.to)
            fail("an odometry factor between poses " + std::to_string(f.from) + " and " +
                 std::to_string(f.to) + " of " + std::to_string(p.poses.size()));
    for (const auto& f : p.observations)
        if (f.pose >= p.poses.size() || f.landmark >= p.landmarks.size())
            fail("a range-bearing factor of pose " + std::to_string(f.pose) + ", landmark " +
                 std::to_string(f.landmark) + " (" + std::to_string(p.poses.size()) + " poses, " +
                 std::to_string(p.landmarks.size()) + " landmarks)");
}

void checkValues(const SmoothingProblem& p)
{
    const auto fail = [](const std::string& what)
    { throw std::invalid_argument("smooth: " + what); };
    for (const auto& x : p.poses)
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.phi))
            fail("a pose's starting value is not finite");
    for (const auto& m : p.landmarks)
        if (!m.allFinite()) fail("a landmark's starting value is not finite");
}

/** The variables as Ceres' parameter blocks. */
struct Variables
{
    std::vector<std::array<double, 3>> poses;
    std::vector<std::array<double, 2>> landmarks;
};

std::unique_ptr<ceres::LossFunction> lossOf(const SmootherOptions& o)
{
    switch (o.loss)
    {
        case RobustLoss::Huber:
            return std::make_unique<ceres::HuberLoss>(o.loss_scale);
        case RobustLoss::Cauchy:
            return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
        case RobustLoss::None:
            break;
    }
    return nullptr;
}

/** Every factor of `p` as a residual block over `v`, pose 0 constant. The loss is shared by
 * the range-bearing blocks and owned by the caller. */
void addFactors(const SmoothingProblem& p, Variables& v, ceres::LossFunction* loss,
                ceres::Problem& problem)
{
    for (const auto& f : p.odometry)
        problem.AddResidualBlock(new OdometryCost(f.increment, sqrtInformation(f.cov)), nullptr,
                                 v.poses[f.from].data(), v.poses[f.to].data());
    for (const auto& f : p.observations)
        problem.AddResidualBlock(new RangeBearingCost(f.z, sqrtInformation(f.R), f.sensor), loss,
                                 v.poses[f.pose].data(), v.landmarks[f.landmark].data());
    if (!v.poses.empty() && problem.HasParameterBlock(v.poses[0].data()))
        problem.SetParameterBlockConstant(v.poses[0].data());
}

ceres::Solver::Options solverOptions(const SmootherOptions& o, Variables& v,
                                     const ceres::Problem& problem)
{
    ceres::Solver::Options s;
    s.max_num_iterations = o.max_iterations;
    s.function_tolerance = o.function_tolerance;
    s.num_threads = o.num_threads;
    s.logging_type = ceres::SILENT;
    s.minimizer_progress_to_stdout = false;
    if (o.linear_solver == SmootherLinearSolver::SparseSchur)
    {
        s.linear_solver_type = ceres::SPARSE_SCHUR;
        auto* ordering = new ceres::ParameterBlockOrdering;  // landmarks first: eliminated
        for (auto& m : v.landmarks)
            if (problem.HasParameterBlock(m.data())) ordering->AddElementToGroup(m.data(), 0);
        for (auto& x : v.poses)
            if (problem.HasParameterBlock(x.data())) ordering->AddElementToGroup(x.data(), 1);
        s.linear_solver_ordering.reset(ordering);
    }
    else
        s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    return s;
}

/** The marginal covariance of each observed landmark; NaN elsewhere or on failure. */
std::vector<Matrix2> landmarkCovariances(Variables& v, ceres::Problem& problem)
{
    std::vector<Matrix2> out(v.landmarks.size(),
                             Matrix2::Constant(std::numeric_limits<double>::quiet_NaN()));
    std::vector<std::pair<const double*, const double*>> blocks;
    for (auto& m : v.landmarks)
        if (problem.HasParameterBlock(m.data())) blocks.emplace_back(m.data(), m.data());
    ceres::Covariance::Options o;
    o.num_threads = 1;
    ceres::Covariance covariance(o);
    if (blocks.empty() || !covariance.Compute(blocks, &problem)) return out;
    for (size_t i = 0; i < v.landmarks.size(); i++)
    {
        if (!problem.HasParameterBlock(v.landmarks[i].data())) continue;
        Eigen::Matrix<double, 2, 2, Eigen::RowMajor> c;
        covariance.GetCovarianceBlock(v.landmarks[i].data(), v.landmarks[i].data(), c.data());
        out[i] = c;
    }
    return out;
}
}  // namespace

SmoothingResult smooth(const SmoothingProblem& p, const SmootherOptions& options)
{
    options.validate();
    checkIndices(p);
    checkValues(p);
    const double t0 = detail::threadCpuSeconds();
    Variables v;
    for (const auto& x : p.poses) v.poses.push_back({x.x, x.y, x.phi});
    for (const auto& m : p.landmarks) v.landmarks.push_back({m[0], m[1]});

    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one loss for every block
    ceres::Problem problem(po);
    const std::unique_ptr<ceres::LossFunction> loss = lossOf(options);
    addFactors(p, v, loss.get(), problem);

    SmoothingResult r;
    if (problem.NumResidualBlocks() > 0)
    {
        ceres::Solver::Summary summary;
        ceres::Solve(solverOptions(options, v, problem), &problem, &summary);
        r.iterations = summary.iterations.empty() ? 0 : summary.iterations.size() - 1;
        r.initial_cost = summary.initial_cost;
        r.final_cost = summary.final_cost;
        r.converged = summary.termination_type == ceres::CONVERGENCE;
        r.report = summary.BriefReport();
        if (options.landmark_covariances) r.landmark_covariances = landmarkCovariances(v, problem);
    }
    for (const auto& x : v.poses) r.poses.push_back({x[0], x[1], wrapAngle(x[2])});
    for (const auto& m : v.landmarks) r.landmarks.emplace_back(m[0], m[1]);
    r.cpu_s = detail::threadCpuSeconds() - t0;
    return r;
}

FactorErrors factorErrors(const SmoothingProblem& p)
{
    checkIndices(p);
    FactorErrors out;
    const auto squaredNorm =
        [](const ceres::CostFunction& f, const double* a, const double* b, int n)
    {
        const double* parameters[] = {a, b};
        double r[3];
        if (!f.Evaluate(parameters, r, nullptr)) return std::numeric_limits<double>::quiet_NaN();
        double s = 0;
        for (int i = 0; i < n; i++) s += r[i] * r[i];
        return s;
    };
    for (const auto& f : p.odometry)
    {
        const TPose2D &a = p.poses[f.from], &b = p.poses[f.to];
        const double xa[3] = {a.x, a.y, a.phi}, xb[3] = {b.x, b.y, b.phi};
        out.odometry.push_back(
            squaredNorm(OdometryCost(f.increment, sqrtInformation(f.cov)), xa, xb, 3));
    }
    for (const auto& f : p.observations)
    {
        const TPose2D& x = p.poses[f.pose];
        const double xa[3] = {x.x, x.y, x.phi};
        out.observations.push_back(
            squaredNorm(RangeBearingCost(f.z, sqrtInformation(f.R), f.sensor), xa,
                        p.landmarks[f.landmark].data(), 2));
    }
    return out;
}

}  // namespace acslam
