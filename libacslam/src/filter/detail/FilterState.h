// SPDX-License-Identifier: BSD-3-Clause
/** @file FilterState.h
 * @brief Private: what a FastSlamPdf keeps between steps besides its particles.
 */
#pragma once

#include <acslam/filter/FastSlamPdf.h>
#include <acslam/filter/Genealogy.h>
#include <mrpt/random/RandomGenerators.h>

#include <vector>

#include "filter/detail/StepTypes.h"

namespace acslam
{
struct FastSlamPdf::State
{
    mrpt::random::CRandomGenerator rng{1};  //!< num_threads = 0, and resampling
    uint32_t seed = 1;
    /** num_threads >= 1: one stream per particle slot (seeded from `seed` and the slot). */
    std::vector<mrpt::random::CRandomGenerator> slotRng;
    size_t steps = 0;
    size_t invalidMeasurements = 0;
    size_t underflowSteps = 0;
    size_t prunedLandmarks = 0;
    double outliers = 0;
    double nisSum = 0;
    size_t nisCount = 0;
    double weightExponent = 1;       //!< the exponent of the last step's likelihoods
    std::vector<double> stepLogLik;  //!< per particle: the current step's log-likelihood
    Genealogy genealogy;
    std::vector<ClosureObservation> closureWindow;
    ClosureStats closuresLastStep, closures;
    /** Side of every particle's grid cells [m], fixed by the first landmark; 0: not yet. */
    double cellSize = 0;
    step::KnownIds knownIds;
    std::vector<step::Scratch> scratch;  //!< one per worker
};

}  // namespace acslam
