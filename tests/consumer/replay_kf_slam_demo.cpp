// SPDX-License-Identifier: BSD-3-Clause
/** @file replay_kf_slam_demo.cpp
 * @brief A program outside acslam that links the installed library: replays MRPT's kf-slam
 * demo through acslam::FastSlamPdf run by mrpt::bayes::CParticleFilter (FastSLAM 2.0, known
 * landmark IDs) and checks the map and the final pose against the ground truth.
 *
 * Usage: replay_kf_slam_demo RAWLOG GROUND_TRUTH_ROBOT_PATH; exit code 0 when the map has the
 * demo's 70 landmarks and the final position is within 5 cm of the truth.
 */
#include <acslam/data/GroundTruth.h>
#include <acslam/data/RawlogReader.h>
#include <acslam/filter/FastSlamPdf.h>
#include <mrpt/bayes/CParticleFilter.h>

#include <cmath>
#include <cstdio>
#include <exception>

int main(int argc, char** argv)
{
    if (argc != 3)
    {
        std::fprintf(stderr, "usage: %s RAWLOG GROUND_TRUTH_ROBOT_PATH\n", argv[0]);
        return 2;
    }
    try
    {
        const acslam::Rawlog log = acslam::readRawlog(argv[1]);
        const auto truth = acslam::relativeToFirst(acslam::loadRobotPath(argv[2]));

        acslam::FastSlamPdf pdf(20);
        pdf.options.algorithm = acslam::Algorithm::FastSLAM2;
        pdf.options.use_landmark_ids = true;
        pdf.setSeed(1);
        mrpt::bayes::CParticleFilter pf;
        pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
        pf.m_options.adaptiveSampleSize = true;  // the PDF resamples itself
        pf.m_options.sampleSize = 20;
        pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
        for (const acslam::Step& step : log.steps)
            pf.executeOn(pdf, step.action.get(), step.frame.get());

        const auto& best = pdf.bestParticle();
        const double error = std::hypot(best.mean.x - truth.back().x, best.mean.y - truth.back().y);
        const size_t landmarks = best.landmarks.size();
        std::printf("%zu steps, %zu landmarks, final position error %.4f m\n", log.steps.size(),
                    landmarks, error);
        if (truth.size() != log.steps.size() || landmarks != 70 || !(error < 0.05))
        {
            std::fprintf(stderr, "expected 70 landmarks and an error below 0.05 m\n");
            return 1;
        }
        return 0;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
