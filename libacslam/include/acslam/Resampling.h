// SPDX-License-Identifier: BSD-3-Clause
/** @file Resampling.h
 * @brief Effective sample size (eq. 9-10), ACSLAM's ESS-to-particle-count rule, tournament
 * selection and the classic resamplers, all producing indices for
 * CParticleFilterDataImpl::performSubstitution() with any output count.
 */
#pragma once

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/random/RandomGenerators.h>

#include <cstddef>
#include <vector>

namespace acslam
{
/** ESS = M / (1 + cv^2), cv^2 = (1/M) sum (M w_i - 1)^2 (eq. 9-10), with w the weights
 * normalized from the log-weights `logW` (any offset). In [1, M]; 0 for an empty set. */
double effectiveSampleSize(const std::vector<double>& logW);

/** ACSLAM's next particle count: linear in the normalized ESS, from `maxCount` at ESS = 1 (one
 * particle holds all the weight) down to `minCount` at ESS = M (equal weights), rounded to the
 * nearest integer. */
size_t particleCountFromEss(double ess, size_t M, size_t minCount, size_t maxCount);

/** Tournament selection: for each of `count` outputs, draw `k` distinct particles uniformly at
 * random (k is clamped to M) and keep the heaviest (the first drawn on ties). */
std::vector<size_t> tournamentSelection(const std::vector<double>& logW, size_t count, size_t k,
                                        mrpt::random::CRandomGenerator& rng);

/** Weight-proportional resampling to `count` outputs (multinomial, stratified or systematic;
 * residual is not offered). */
std::vector<size_t> proportionalResampling(
    mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm method,
    const std::vector<double>& logW, size_t count, mrpt::random::CRandomGenerator& rng);

}  // namespace acslam
