// SPDX-License-Identifier: BSD-3-Clause
/** @file Floor.h
 * @brief The floor: the smoother over a whole rawlog given the true associations (each
 * measurement's landmarkID), the best estimate the data allows, evaluated as a run is.
 *
 * Odometry factors come from each step's action as the filter's MotionModel reads it (the
 * [FastSLAM] motion options of the INI), range-bearing factors from each measurement with the
 * sensor pose and noise the filter uses ([FastSLAM] std_range, std_bearing, ... overrides), so
 * that filter and floor weigh the same data alike.
 */
#pragma once

#include <acslam/evaluation/SlamRun.h>
#include <acslam/smoother/Smoother.h>

#include <string>
#include <vector>

namespace acslam
{
/** Which starts the floor solves from; the one of lowest final cost wins. */
enum class FloorStartKind
{
    Both,           //!< dead reckoning and growing prefixes
    DeadReckoning,  //!< the odometry means composed, one solve
    Prefixes        //!< growing prefixes of the rawlog, each warm-started from the last
};

struct FloorOptions
{
    SmootherOptions smoother;
    FloorStartKind starts = FloorStartKind::Both;
    /** Growing prefixes: the rawlog in this many equal parts, one solve per part added. */
    size_t prefixes = 10;

    /** Throws std::invalid_argument naming the option out of range. */
    void validate() const;
};

/** What one start reached. */
struct FloorStart
{
    std::string name;  //!< "dead reckoning" | "prefixes"
    size_t solves = 0, iterations = 0;
    double final_cost = 0;       //!< of the last (whole-rawlog) solve
    double cpu_s = 0;            //!< over its solves
    double position_rmse_m = 0;  //!< NaN without ground truth
    bool converged = false;      //!< the last solve stopped on a tolerance
};

struct FloorResult
{
    /** The winning start's path (one pose per step) and map, with a run's metrics (position
     * RMSE after the run's alignment, landmark and map-fit figures). Landmarks: id, mean, the
     * marginal covariance with SmootherOptions::landmark_covariances (else zero), observations. */
    SlamResult run;
    std::vector<FloorStart> starts;
    size_t chosen = 0;  //!< index into starts
    std::string linear_solver, loss;
    size_t poses = 0;  //!< variables: the origin before the first step and one per moving step
    size_t odometry_factors = 0, range_bearing_factors = 0;
    size_t measurements_without_id = 0;  //!< skipped: landmarkID -1
    /** Mean e^T S^-1 e per factor at the true poses and landmarks (no loss): about 3 for the
     * odometry and 2 for range-bearing when the models are right; NaN where the truth has no
     * heading, or no true landmark carries the measurements' IDs. */
    double odometry_error_at_truth = 0, sensor_error_at_truth = 0;
    size_t odometry_factors_at_truth = 0, sensor_factors_at_truth = 0;
    /** Share of the range-bearing factors at the truth beyond the 99.73 % chi-square (2 dof)
     * quantile, 11.83 (0.27 % when Gaussian and right: "beyond 3 sigma"). */
    double sensor_beyond_3_sigma = 0;
};

/** The floor of `inputs` under `config`'s [FastSLAM] motion and sensor options. Throws
 * std::invalid_argument when no measurement has a landmark ID. */
FloorResult runFloor(const SlamConfig& config, const RunInputs& inputs,
                     const FloorOptions& options = {});

/** Writes trajectory_floor.tum, landmarks_floor.txt and metrics.json into `dir`. */
void writeFloorOutputs(const FloorResult& result, const std::string& dir);

/** What `acslam-cli floor` prints: the problem, each start, the chosen one's accuracy and the
 * whitened errors at the truth, one line each. */
std::string floorSummary(const FloorResult& result);

/** The floor's figures as a one-level JSON object (metrics.json). */
std::string floorMetricsJson(const FloorResult& result);

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::FloorStartKind)
MRPT_FILL_ENUM_CUSTOM_NAME(FloorStartKind::Both, "both");
MRPT_FILL_ENUM_CUSTOM_NAME(FloorStartKind::DeadReckoning, "dead-reckoning");
MRPT_FILL_ENUM_CUSTOM_NAME(FloorStartKind::Prefixes, "prefixes");
MRPT_ENUM_TYPE_END()
