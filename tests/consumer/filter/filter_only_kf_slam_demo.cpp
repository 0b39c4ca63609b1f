// SPDX-License-Identifier: BSD-3-Clause
/** @file filter_only_kf_slam_demo.cpp
 * @brief A program outside acslam that links only the installed filter layer (acslam::filter):
 * reads MRPT's kf-slam demo with MRPT's own CRawlog, runs acslam::FastSlamPdf under
 * mrpt::bayes::CParticleFilter (FastSLAM 2.0, known landmark IDs) and checks the map and the
 * path of the heaviest particle against the ground truth.
 *
 * Usage: filter_only_kf_slam_demo RAWLOG GROUND_TRUTH_ROBOT_PATH; exit code 0 when the map has
 * the demo's 70 landmarks, the final position is within 5 cm of the truth and the position
 * RMSE over the steps is below 10 cm.
 */
#include <acslam/filter.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
/** MRPT's robot-path file (x y z yaw pitch roll per row, % comments), relative to its first
 * pose, as the filter starts at the origin. Empty if the file cannot be read. */
std::vector<mrpt::poses::CPose2D> readRobotPath(const std::string& path)
{
    std::vector<mrpt::poses::CPose2D> poses;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
    {
        if (line.empty() || line[0] == '%') continue;
        std::istringstream row(line);
        double x = 0, y = 0, z = 0, yaw = 0;
        if (!(row >> x >> y >> z >> yaw)) return {};
        poses.emplace_back(x, y, yaw);
    }
    for (size_t i = poses.size(); i-- > 0;) poses[i] = poses[i] - poses[0];
    return poses;
}

int run(char** argv)
{
    mrpt::obs::CRawlog rawlog;
    if (!std::ifstream(argv[1]) || !rawlog.loadFromRawLogFile(argv[1]))
    {
        std::fprintf(stderr, "error: cannot read the rawlog %s\n", argv[1]);
        return 1;
    }
    const auto truth = readRobotPath(argv[2]);
    if (truth.empty())
    {
        std::fprintf(stderr, "error: cannot read the robot path %s\n", argv[2]);
        return 1;
    }

    acslam::FastSlamPdf pdf(20);
    pdf.options.algorithm = acslam::Algorithm::FastSLAM2;
    pdf.options.use_landmark_ids = true;
    pdf.setSeed(1);
    mrpt::bayes::CParticleFilter pf;
    pf.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
    pf.m_options.adaptiveSampleSize = true;  // the PDF resamples itself
    pf.m_options.sampleSize = 20;
    pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);

    // The demo is sensory frame first (SF0, ACT0, SF1, ...): each frame is one step, with the
    // odometry received since the previous one (none before the first), so that step k lines
    // up with row k of the ground truth.
    mrpt::obs::CActionCollection::Ptr odometry;
    size_t steps = 0;
    double squaredErrors = 0, error = 0;
    for (size_t i = 0; i < rawlog.size(); i++)
    {
        if (rawlog.getType(i) == mrpt::obs::CRawlog::etActionCollection)
        {
            odometry = rawlog.getAsAction(i);
            continue;
        }
        if (rawlog.getType(i) != mrpt::obs::CRawlog::etSensoryFrame) continue;
        const auto frame = rawlog.getAsObservations(i);
        pf.executeOn(pdf, odometry.get(), frame.get());
        odometry.reset();
        if (steps < truth.size())
        {
            const auto& estimate = pdf.bestParticle().mean;
            error = std::hypot(estimate.x - truth[steps].x(), estimate.y - truth[steps].y());
            squaredErrors += error * error;
        }
        steps++;
    }
    const double rmse = steps ? std::sqrt(squaredErrors / std::min(steps, truth.size())) : 0;
    const size_t landmarks = pdf.bestParticle().landmarks.size();
    std::printf("filter only: %zu steps, %zu landmarks, position RMSE %.4f m, final error %.4f m\n",
                steps, landmarks, rmse, error);
    if (steps != truth.size() || landmarks != 70 || !(error < 0.05) || !(rmse < 0.10))
    {
        std::fprintf(stderr,
                     "expected %zu steps, 70 landmarks, a final error below 0.05 m and an "
                     "RMSE below 0.10 m\n",
                     truth.size());
        return 1;
    }
    return 0;
}
}  // namespace

int main(int argc, char** argv)
{
    if (argc != 3)
    {
        std::fprintf(stderr, "usage: %s RAWLOG GROUND_TRUTH_ROBOT_PATH\n", argv[0]);
        return 2;
    }
    try
    {
        return run(argv);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
