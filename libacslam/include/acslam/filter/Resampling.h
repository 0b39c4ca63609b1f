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
/** Linear weights from log-weights, up to one common factor: exp(logW_i - max logW) (the
 * heaviest is 1; -inf gives 0). What every weighted sum of particles starts from. */
std::vector<double> relativeWeights(const std::vector<double>& logW);

/** Linear weights normalized to sum 1 (relativeWeights() over their sum). */
std::vector<double> normalizedWeights(const std::vector<double>& logW);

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

/** Weight-proportional resampling to `count` outputs, in increasing index order: multinomial,
 * stratified, systematic, or residual (floor(count w_i) copies of each particle, the rest drawn
 * multinomially in proportion to the remainders). */
std::vector<size_t> proportionalResampling(
    mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm method,
    const std::vector<double>& logW, size_t count, mrpt::random::CRandomGenerator& rng);

/** KLD-sampling's particle count (Fox, IJRR 2003) for a set that occupies `bins` histogram
 * bins: the number of samples for which, with probability 1 - delta (z = the upper 1 - delta
 * quantile of the standard normal), the Kullback-Leibler distance between the sample-based and
 * the true distribution stays below epsilon: (k - 1) / (2 epsilon) {1 - 2 / (9 (k - 1)) +
 * sqrt(2 / (9 (k - 1))) z}^3, rounded up, clamped to [minCount, maxCount]; one bin: minCount. */
size_t particleCountFromKld(size_t bins, double epsilon, double z, size_t minCount,
                            size_t maxCount);

}  // namespace acslam
