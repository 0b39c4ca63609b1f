// SPDX-License-Identifier: BSD-3-Clause
/** @file Flattening.h
 * @brief Adaptive likelihood flattening of a step's weights: the largest exponent of the step's
 * likelihoods for which the conditional effective sample size stays above a floor, so that one
 * step's measurements cannot leave the cloud with one lineage. The evidence above the chosen
 * exponent is dropped for good: this is flattening, not the tempering of Zhou, Johansen and Aston
 * (2016), whose exponent reaches 1 over intermediate steps with a move step between them and
 * which uses the same conditional ESS to choose each one.
 */
#pragma once

#include <vector>

namespace acslam
{
/** The conditional ESS of a step, as a share of the particle count: with W_i the weights
 * before the step (normalized from `logWBefore`) and u_i = exp(exponent * stepLogLik_i),
 * (sum W_i u_i)^2 / (sum W_i u_i^2), in (0, 1]: 1 when the step changes no relative weight. */
double conditionalEssShare(const std::vector<double>& logWBefore,
                           const std::vector<double>& stepLogLik, double exponent);

/** The largest exponent in (0, `maxExponent`] whose conditionalEssShare() is at least `floor`
 * (`maxExponent` itself when it passes; floor <= 0: `maxExponent`), by bisection to a relative
 * 1e-3. The share falls as the exponent grows, so every exponent below it passes too. */
double flatteningExponent(const std::vector<double>& logWBefore,
                          const std::vector<double>& stepLogLik, double floor, double maxExponent);

}  // namespace acslam
