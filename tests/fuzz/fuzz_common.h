// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_common.h
 * @brief What the fuzz targets share: the invariants checked after a filter step, and one
 * step run the way SlamRun's filter loop runs it.
 */
#pragma once

#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/bayes/CParticleFilter.h>

#include <cmath>
#include <cstdio>

namespace acslam::fuzz
{
/** Traps (a finding) unless the filter has particles and every particle pose is finite. Called
 * after each step that did not throw: bad input must be an exception or be skipped, never a
 * NaN or infinite pose. */
inline void requireFinitePoses(const FastSlamPdf& pdf, size_t step)
{
    if (pdf.m_particles.empty())
    {
        std::fprintf(stderr, "acslam fuzz invariant: no particles after step %zu\n", step);
        __builtin_trap();
    }
    for (size_t i = 0; i < pdf.m_particles.size(); i++)
    {
        const TPose2D& x = pdf.m_particles[i].d.pose;
        if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.phi)) continue;
        std::fprintf(stderr,
                     "acslam fuzz invariant: particle %zu of %zu has pose (%g, %g, %g) after "
                     "step %zu\n",
                     i, pdf.m_particles.size(), x.x, x.y, x.phi, step);
        __builtin_trap();
    }
}

/** After a step that did not throw: the invariants, then the estimates SlamRun's runFilter()
 * records after every step. */
inline void checkStep(const FastSlamPdf& pdf, size_t k)
{
    requireFinitePoses(pdf, k);
    volatile double sink = pdf.bestParticle().pose.x;
    sink = pdf.weightedMeanPose().y;
    sink = pdf.weightedPoseCovariance()(0, 0);
    sink = static_cast<double>(pdf.bestParticle().landmarks.size() + pdf.logWeights().size());
    (void)sink;
}

/** One filter step as runFilter() makes it, then checkStep(). Exceptions propagate. */
inline void step(mrpt::bayes::CParticleFilter& pf, FastSlamPdf& pdf,
                 const mrpt::obs::CActionCollection* action, const mrpt::obs::CSensoryFrame* frame,
                 size_t k)
{
    pf.executeOn(pdf, action, frame);
    checkStep(pdf, k);
}

}  // namespace acslam::fuzz
