// SPDX-License-Identifier: BSD-3-Clause
/** @file Metrics.h
 * @brief Evaluation metrics: optimal landmark matching against ground truth, the normalized
 * estimation error squared (NEES) of a pose or position, and the process's peak memory.
 */
#pragma once

#include <acslam/filter/range_bearing.h>

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace acslam
{
/** Result of matchLandmarks(). */
struct LandmarkMatching
{
    /** Matched (estimated index, true index) pairs, sorted by estimated index. */
    std::vector<std::pair<size_t, size_t>> pairs;
    size_t missed = 0;    //!< true landmarks with no estimate matched
    size_t spurious = 0;  //!< estimates matched to no true landmark
    double rmse_m = std::numeric_limits<double>::quiet_NaN();  //!< over the pairs [m]; NaN: none
};

/** Optimal one-to-one assignment of estimated to true landmarks (both in the same frame).
 *
 * Pairs farther apart than `gate_m` are not allowed. Among the allowed assignments it returns
 * one of minimum total cost sum(d^2 over pairs) + gate_m^2 / 2 * (missed + spurious): leaving
 * an estimate and a truth unmatched costs gate_m^2, so every pair inside the gate is worth
 * matching and the squared distances decide which (the GOSPA cost with cut-off gate_m,
 * exponent 2). Exact: a rectangular Hungarian (shortest augmenting path) algorithm on each
 * connected component of the gated candidate graph, with one dummy "unmatched" column per row
 * at cost gate_m^2, so the cost is O(r^2 c) per component of r x c landmarks (r <= c); with a
 * gate much smaller than the landmark spacing the components are tiny. Non-finite positions
 * are never matched.
 * \throws std::invalid_argument unless gate_m is finite and > 0. */
LandmarkMatching matchLandmarks(const std::vector<Vector2>& estimated,
                                const std::vector<Vector2>& truth, double gate_m);

/** Result of matchLandmarksFitted(). */
struct FittedLandmarkMatching
{
    LandmarkMatching matching;  //!< of the fitted estimates
    TPose2D fit{0, 0, 0};       //!< the SE(2) transform applied to the estimates
};

/** The estimated map's shape against the truth: the estimates moved by the rigid transform
 * that fits them onto the true landmarks, then matched as matchLandmarks() does. The transform
 * is found by alternating matching and a least-squares fit of the matched pairs until the pairs
 * stop changing (at most 50 rounds); fewer than 2 pairs: no fit. As that stops in a local
 * optimum, it runs from several starts and keeps the fit that matches most landmarks, then the
 * one of lowest RMSE (the earlier on a tie): the identity, coarse to fine (gates of 4, 2 and 1 x
 * gate_m), and up to 8 alignments hypothesised by a Hough vote (for each rotation in 1 deg
 * steps, the translation most estimate-truth pairs agree on, in cells of gate_m; the rotations
 * of most votes, 3 deg apart at least), each coarse to fine and at gate_m alone. Deterministic.
 * A map that is rigidly displaced (from an error of the path it was built from), whatever the
 * angle, matches as well as one in place; one with duplicated or distorted parts does not.
 * Cost: the vote is O(360 x estimates x truths), estimates thinned to 400,000 pairs (Victoria
 * Park's 960 x 151: about 0.3 s).
 * \throws std::invalid_argument unless gate_m is finite and > 0. */
FittedLandmarkMatching matchLandmarksFitted(const std::vector<Vector2>& estimated,
                                            const std::vector<Vector2>& truth, double gate_m);

/** NEES of a pose estimate: e^T P^-1 e with e = (dx, dy, wrapped dphi) = estimate - truth and
 * P the estimate's covariance [m^2, rad^2]. NaN if P (symmetrized) is not positive definite or
 * anything is not finite. Its expectation is 3 for a consistent estimator. */
double poseNees(const TPose2D& estimate, const TPose2D& truth, const Matrix3& P);

/** NEES of a position estimate: e^T P^-1 e with e = estimate - truth and P its 2x2 covariance
 * [m^2] (e.g. the top-left block of a pose covariance). NaN as in poseNees(); expectation 2. */
double positionNees(const Vector2& estimate, const Vector2& truth, const Matrix2& P);

/** Peak resident memory of this process so far [MiB] (getrusage ru_maxrss). */
double peakMemoryMiB();
/** Resident memory of this process now [MiB] (Linux /proc/self/statm; NaN elsewhere). */
double residentMemoryMiB();

}  // namespace acslam
