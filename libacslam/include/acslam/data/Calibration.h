// SPDX-License-Identifier: BSD-3-Clause
/** @file Calibration.h
 * @brief The fits behind the import defaults of Importers.h, reproduced from the raw files:
 * Victoria Park car geometry, tree repeatability and odometry against GPS; MRCLAM sensor noise
 * against Vicon, odometry model and odometry delay. Results are structs; toMarkdown() prints
 * them as tables (`acslam-cli calibrate`).
 *
 * Files are read as the importers read them (../shared/datasets/README.md); a missing or corrupt
 * file is a one-line std::runtime_error naming file and line, a bad option a one-line
 * std::invalid_argument.
 */
#pragma once

#include <acslam/data/Importers.h>

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace acslam
{
/** Location and spread of a sample. */
struct SampleStats
{
    size_t count = 0;
    double mean = std::numeric_limits<double>::quiet_NaN();
    double median = std::numeric_limits<double>::quiet_NaN();        //!< of the values
    double robust_sigma = std::numeric_limits<double>::quiet_NaN();  //!< 1.4826 x MAD
    double stddev = std::numeric_limits<double>::quiet_NaN();        //!< plain (ddof 0)
    /** Std of the values within trim x robust_sigma of the median. */
    double trimmed_std = std::numeric_limits<double>::quiet_NaN();
};

/** Mean, median (mean of the middle two for an even count), robust sigma, std and trimmed std
 * of `values`; NaNs when empty. */
SampleStats describe(std::vector<double> values, double trim = 5);

// ------------------------------------------------------------------ Victoria Park

/** A car geometry (laser a ahead of the rear axle centre, b to its left [m]) with a name. */
struct NamedGeometry
{
    std::string name;
    double a = 0, b = 0;
};

/** Options of calibrateVictoriaPark(). */
struct VictoriaParkCalibrationOptions
{
    std::string dir;  //!< folder with odometry.csv, tree_detections.csv and gps.csv
    double H = VictoriaParkImportOptions{}.H;  //!< encoder wheel left of the axle centre [m]
    double L = VictoriaParkImportOptions{}.L;  //!< wheelbase [m]

    // 1. Car geometry by the scatter of re-observed trees.
    double max_range_m = 30;               //!< detections used: trunk-centre range below this [m]
    size_t max_scan_gap = 5;               //!< pairs of listed scans i < j <= i + this
    double min_heading_change_rad = 0.05;  //!< pairs whose axle heading changed at least this
    double match_radius_m = 1.5;           //!< nearest-tree distances kept: below this [m]
    double close_match_m = 0.3;            //!< reported: share of kept distances below this [m]
    double a_min_m = 0, a_max_m = 5, b_min_m = -0.5, b_max_m = 1.5;  //!< the grid [m]
    double grid_step_m = 0.25;                                       //!< [m]
    double refine_step_m = 0.05;        //!< step of the refinement around the best [m]
    double refine_half_width_m = 0.25;  //!< its half width; 0: no refinement [m]
    /** Geometries whose scores are reported besides the grid. */
    std::vector<NamedGeometry> reference_geometries{{"info.txt", 0.95, 0.5},
                                                    {"public implementations", 3.78, 0.5}};

    // 2. and 3.: the importer's geometry and motion model.
    double a = VictoriaParkImportOptions{}.a;  //!< laser ahead of the rear axle [m]
    double b = VictoriaParkImportOptions{}.b;  //!< laser left of the rear axle [m]
    double repeat_match_m = 1.0;           //!< 2.: consecutive detections matched below this [m]
    std::vector<double> windows_s{10, 5};  //!< 3.: GPS window lengths [s]
    double max_gps_gap_s = 1.5;            //!< 3.: windows with a longer GPS gap are skipped
    /** 3.: windows used: over each half, the odometry's chord is at least this speed times
     * the half's duration [m/s], so that distances and chord headings mean something. */
    double min_window_speed_mps = 1.0;
    MotionModelParameters motion = victoriaParkMotionModel();  //!< 3.: the model compared
};

/** Score of one car geometry: nearest re-observed tree distances of turning scan pairs. */
struct GeometryScore
{
    double a = 0, b = 0;                                         //!< [m]
    double median_m = std::numeric_limits<double>::quiet_NaN();  //!< of the kept distances
    size_t matches = 0;                                          //!< kept distances
    double share_close = 0;  //!< share of the kept distances below close_match_m
};

/** Odometry against GPS over windows of one length. */
struct GpsWindowStats
{
    double window_s = 0;
    size_t windows = 0;  //!< gap-free windows in which the odometry moved enough
    /** Distance between the window's first and last fix, GPS / odometry: median and robust
     * sigma. */
    double ratio_median = 0, ratio_robust_sigma = 0;
    /** Path length along the fixes, GPS / odometry (GPS noise lengthens the GPS path). */
    double path_ratio_median = 0, path_ratio_robust_sigma = 0;
    /** The motion model's sigma of the distance ratio: sqrt(sum of the steps' sigma_xy^2) /
     * odometry distance, median over the windows. */
    double model_ratio_sigma = 0;
    /** Change of chord heading (second half vs first half), GPS minus odometry: robust sigma
     * [rad]. */
    double heading_robust_sigma_rad = 0;
    /** The model's sigma of that change, noise of every step propagated to first order
     * (median over the windows) [rad]. */
    double model_heading_sigma_rad = 0;
    /** The model's heading drift over a window, sqrt(sum of sigma_phi^2) (median) [rad]. */
    double model_heading_drift_rad = 0;
};

/** What calibrateVictoriaPark() returns. */
struct VictoriaParkCalibration
{
    VictoriaParkCalibrationOptions options;  //!< as run
    size_t scans = 0;                        //!< listed in tree_detections.csv
    size_t detections = 0;                   //!< within max_range_m
    size_t turningPairs = 0;                 //!< scan pairs scored
    std::vector<double> gridA, gridB;        //!< [m]
    std::vector<GeometryScore> grid;         //!< gridA.size() x gridB.size(), row-major in a
    GeometryScore best;                      //!< of the grid (lowest median)
    std::vector<GeometryScore> references;   //!< one per options.reference_geometries
    std::vector<double> refinedA, refinedB;
    std::vector<GeometryScore> refined;  //!< around best, row-major in a
    GeometryScore refinedBest;

    /** 2. Differences of matched trees between consecutive scans, with options.a, b. */
    SampleStats rangeDifference;    //!< [m]
    SampleStats bearingDifference;  //!< [rad]
    double range_sigma_m = 0;       //!< rangeDifference.robust_sigma / sqrt(2)
    double bearing_sigma_rad = 0;   //!< bearingDifference.robust_sigma / sqrt(2)

    std::vector<GpsWindowStats> gps;  //!< 3., one per options.windows_s
};

/** Victoria Park, from odometry.csv, tree_detections.csv and gps.csv. The rear-axle pose is
 * integrated as importVictoriaPark() does (exact arcs of the Guivant-Nebot model, odometry
 * held from each sample to the next), one step per scan index.
 * 1. Car geometry: for each (a, b) of the grid, every detection (trunk centre, < max_range_m)
 *    goes to the world through axle (+) (a, b, 0); for each pair of listed scans i < j <= i +
 *    max_scan_gap whose axle heading changed by min_heading_change_rad or more, each tree of
 *    j is matched to the nearest of i; the score is the median of the distances below
 *    match_radius_m. The grid best is refined on a finer grid around it.
 * 2. Repeatability (importer's a, b): each detection of a listed scan matched to the nearest
 *    tree of the previous listed scan (< repeat_match_m), that tree seen from the later scan;
 *    range and bearing differences, robust sigma / sqrt 2.
 * 3. Odometry against GPS: windows of windows_s starting at a fix, ending at the first fix
 *    that far on, the next window starting there, none with a GPS gap over max_gps_gap_s;
 *    odometry = the laser point (importer's a, b) at the fix times; the motion model's
 *    per-scan-step sigmas summed over the window's steps.
 * Throws std::invalid_argument on bad options, std::runtime_error on a missing or corrupt
 * file. */
VictoriaParkCalibration calibrateVictoriaPark(const VictoriaParkCalibrationOptions& options);

// ------------------------------------------------------------------ UTIAS MRCLAM

/** Options of calibrateMrclam(). */
struct MrclamCalibrationOptions
{
    std::string dir;                         //!< folder of one MRCLAM dataset
    std::vector<int> robots{1, 2, 3, 4, 5};  //!< robots pooled
    /** Range bins [m] (edges): coarse ones, and the 1 m ones the sigma_r = a + b r line is
     * fitted to. Bins are by measured range. */
    std::vector<double> coarse_bins_m{0, 1.5, 3, 5, 10};
    std::vector<double> fine_bins_m{1, 2, 3, 4, 5, 6, 7, 8};
    double correlation_lag_s = 1.0;  //!< pairs of measurements of one landmark this close [s]
    double trim_sigmas = 5;          //!< trimmed std: within this many robust sigmas of the median
    /** Degrees of freedom tried for the bivariate Student-t (plus the Gaussian). */
    std::vector<double> t_dofs{1, 2, 3, 4, 5, 6, 8, 10, 15, 20, 30};
    /** Added to the odometry times for the motion-model fit [s] (the importer's default). */
    double odometry_delay_s = MrclamImportOptions{}.odometry_delay_s;
    double short_step_s = 0.25;  //!< second fit: steps of at most this [s]
    double huber_sigmas = 4;     //!< the fit's loss: Gaussian within, linear beyond [sigma]
    /** Delays added to the odometry times [s] for the heading-residual table. */
    std::vector<double> delays_s{0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4};
};

/** Residuals of one range bin [lo, hi) of measured range. */
struct RangeBin
{
    double lo = 0, hi = 0;                                           //!< [m]
    double mean_range_m = std::numeric_limits<double>::quiet_NaN();  //!< of its measurements
    SampleStats residual;  //!< range minus Vicon-predicted range [m]
};

/** Measurements of one robot. */
struct MrclamRobotCounts
{
    int robot = 0;
    size_t landmark = 0;     //!< used
    size_t robots = 0;       //!< of subjects 1..5, skipped
    size_t unknown = 0;      //!< barcode not in Barcodes.dat, skipped
    size_t outsideSpan = 0;  //!< outside the robot's Vicon span, skipped
};

/** The Gaussian odometry model fitted over a set of steps. */
struct MotionModelFit
{
    size_t steps = 0;
    double max_step_s = 0;  //!< longest step used [s]
    MotionModelParameters::TOptions_GaussianModel model;
    double within2 = 0, within3 = 0;       //!< share of |residual| / sigma below 2, 3 (x, y, phi)
    double within2xy = 0, within2phi = 0;  //!< the same for x and y, and for phi
};

/** Per-step heading residuals (odometry minus Vicon) at one odometry delay. */
struct DelayRow
{
    double delay_s = 0;
    std::vector<SampleStats> perRobot;  //!< [rad], in the order of options.robots
    SampleStats all;                    //!< [rad]
};

/** One landmark measurement against Vicon. */
struct MrclamResidual
{
    int robot = 0, subject = 0;
    double time = 0;           //!< [s]
    double range = 0;          //!< measured [m]
    double range_error = 0;    //!< measured minus Vicon-predicted [m]
    double bearing_error = 0;  //!< [rad]
};

/** What calibrateMrclam() returns. */
struct MrclamCalibration
{
    MrclamCalibrationOptions options;  //!< as run
    std::vector<MrclamRobotCounts> counts;
    std::vector<MrclamResidual> residuals;  //!< every measurement of 1., in file order
    /** Correlation of the residuals of consecutive measurements of one landmark by one robot
     * at most options.correlation_lag_s apart (0: independent errors), and their count. */
    double range_lag_correlation = 0, bearing_lag_correlation = 0;
    size_t lag_pairs = 0;

    // 1. Sensor noise against Vicon.
    RangeBin rangeAll;  //!< every measurement
    std::vector<RangeBin> coarse, fine;
    double sigma_r_a_m = 0, sigma_r_b = 0;  //!< sigma_r = a + b r, weighted by count (fine bins)
    SampleStats bearing;                    //!< residual [rad]
    double beyond3 = 0, beyond5 = 0, beyond10 = 0;  //!< shares beyond k robust sigmas
    /** Mean log-likelihood per measurement of the normalized residuals, per dof (Gaussian:
     * infinity). */
    std::vector<std::pair<double, double>> tLogLikelihood;
    double best_dof = 0;  //!< infinity: the Gaussian

    // 2. Odometry model.
    MotionModelFit motion;       //!< every step
    MotionModelFit motionShort;  //!< steps of at most options.short_step_s
    MotionModelFit importer;     //!< mrclamMotionModel() on every step (not fitted)

    // 3. Odometry delay.
    std::vector<DelayRow> delays;
    size_t delaySteps = 0;  //!< steps inside the odometry span at every delay
};

/** UTIAS MRCLAM, from Barcodes.dat, Landmark_Groundtruth.dat and RobotN_{Odometry,
 * Measurement, Groundtruth}.dat of the chosen robots, pooled. Vicon poses are interpolated
 * linearly in time (yaw unwrapped first).
 * 1. Sensor noise: every measurement of a landmark (barcodes of subjects 6..20; unknown
 *    barcodes and robots skipped) inside the robot's Vicon span against the range and bearing
 *    predicted from Vicon (sensor at the body origin), by bins of measured range; the line
 *    sigma_r = a + b r through the fine bins; the bivariate Student-t dof of the residuals
 *    normalized by (sigma_r(r), robust bearing sigma), by maximum likelihood over t_dofs.
 * 2. Odometry model: steps as importMrclam() makes them (distinct measurement times inside
 *    the odometry and Vicon spans); odometry integrated exactly (unicycle arcs) between step
 *    times against between() of the Vicon poses; MRPT's Gaussian model (x and y residuals
 *    with sigma_xy, heading with sigma_phi) fitted by robust maximum likelihood (Huber loss
 *    at huber_sigmas) with coordinate descent on a log grid.
 * 3. Odometry delay: per-step heading residual, odometry minus Vicon, for each of delays_s
 *    added to the odometry times, over the steps of 2. inside the odometry span at every
 *    delay.
 * Throws std::invalid_argument on bad options, std::runtime_error on a missing or corrupt
 * file. */
MrclamCalibration calibrateMrclam(const MrclamCalibrationOptions& options);

/** Writes every residual of `c` as CSV (robot, time_s, subject, range_m, range_error_m,
 * bearing_error_deg). Throws std::runtime_error naming the file if it cannot. */
void writeResiduals(const MrclamCalibration& c, const std::string& path);

/** The result as Markdown: one table per figure, each under a one-line heading. */
std::string toMarkdown(const VictoriaParkCalibration& result);
std::string toMarkdown(const MrclamCalibration& result);

}  // namespace acslam
