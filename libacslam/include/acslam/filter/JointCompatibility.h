// SPDX-License-Identifier: BSD-3-Clause
/** @file JointCompatibility.h
 * @brief Joint compatibility branch and bound (Neira and Tardos 2001) over the pairings of a
 * set of observations with landmarks that share one unknown pose correction: the largest set
 * of pairings that one correction explains, tested jointly at every node.
 *
 * MRPT 2.5.8 has a JCBB (mrpt::slam::data_association_full_covariance), but its search only
 * tests each pairing on its own and keeps the hypothesis with the most individually
 * compatible pairings; the joint test that makes a wide gate safe is not applied while
 * searching (libs/slam/src/slam/data_association.cpp, JCBB_recursive). This one applies it.
 */
#pragma once

#include <acslam/filter/range_bearing.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace acslam
{
/** What a joint association searches over. */
struct JointProblem
{
    /** Covariance of the prior of the correction delta = (dx, dy, dphi) (mean zero). */
    Matrix3 priorCov = Matrix3::Zero();
    /** Per observation, the landmarks it may pair with, most likely first. */
    std::vector<std::vector<uint32_t>> candidates;
    /** Observation o against landmark l after correction delta: the innovation nu, its
     * Jacobian H with respect to delta (nu ~ -H d delta) and the covariance Q of everything
     * but delta (landmark and sensor noise). */
    std::function<void(uint32_t o, uint32_t l, const Vector3& delta, Vector2& nu, Matrix23& H,
                       Matrix2& Q)>
        predict;
};

/** Search settings. */
struct JointOptions
{
    double individualGate2 = 13.69;   //!< a pairing's d^2 under the correction so far, at most
    double jointProbability = 0.999;  //!< chi-square quantile of the joint test (2k dof)
    size_t maxNodes = 2000;           //!< the search stops after this many nodes
};

/** The best hypothesis: most pairings, then smallest joint NIS. */
struct JointHypothesis
{
    std::vector<std::pair<uint32_t, uint32_t>> pairs;  //!< (observation, landmark)
    Vector3 delta = Vector3::Zero();                   //!< posterior mean of the correction
    Matrix3 cov = Matrix3::Zero();                     //!< its covariance
    double nis = 0;        //!< joint normalized innovation squared of the pairs
    double logLik = 0;     //!< log of the pairs' joint marginal likelihood (delta integrated out)
    size_t nodes = 0;      //!< nodes visited
    bool complete = true;  //!< false: the node budget ran out first
};

/** JCBB: observations are visited most constrained first; each may pair with one of its
 * candidates (each landmark used once) or with none. A pairing joins the hypothesis if its
 * innovation under the correction estimated from the pairs so far (a sequential EKF on
 * delta) passes individualGate2 and the joint NIS of all pairs passes the chi-square
 * quantile with 2k degrees of freedom. */
JointHypothesis jointCompatibility(const JointProblem& problem, const JointOptions& options);

}  // namespace acslam
