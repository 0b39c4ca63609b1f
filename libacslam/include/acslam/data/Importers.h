// SPDX-License-Identifier: BSD-3-Clause
/** @file Importers.h
 * @brief Importers that turn two real datasets into an acslam Dataset (odometry actions plus one
 * CObservationBearingRange per step): ACFR Victoria Park (tree detections from a car) and UTIAS
 * MRCLAM (barcode range-bearing measurements from small robots, with Vicon ground truth).
 *
 * Both read the files exactly as published (see ../shared/datasets/README.md beside the checkout)
 * and throw a one-line std::runtime_error naming the file and line (std::invalid_argument for bad
 * options) on a missing file, a row with too few or too many columns, a non-finite value,
 * timestamps that go backwards or an unknown barcode (when asked to). Timestamps of actions,
 * observations and frames are mrpt::Clock::fromDouble(time [s]).
 */
#pragma once

#include <acslam/data/Dataset.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/typemeta/TEnumType.h>

#include <cstddef>
#include <string>
#include <vector>

namespace acslam
{
using MotionModelParameters = mrpt::obs::CActionRobotMovement2D::TMotionModelOptions;

/** MRPT's Gaussian odometry model for Victoria Park steps (one per scan, 0.214 s, up to 1.4 m).
 * sigma_xy = 0.01 m + 0.1 m/m * d + 0.057 m/rad * |dphi|;
 * sigma_phi = 0.2 deg + 1.5 deg/m * d + 0.05 * |dphi|. There is no ground truth: a1 and a3 are
 * set against GPS over 5-10 s windows without drop-outs, whose scatter (GPS noise included) is
 * a rough upper bound of the odometry error (`acslam-cli calibrate victoria-park`, default
 * geometry): distance ratio GPS/odometry 0.997, robust sigma 2.4 % over 10 s (the model gives
 * 1.8 %); change of chord heading, robust sigma 0.053 rad over 5 s (the model: 0.075 rad). A
 * smaller a3 (0.85 deg/m) measured worse against GPS. a2, a4 and the minima are MRPT's
 * defaults. */
MotionModelParameters victoriaParkMotionModel();

/** MRPT's Gaussian odometry model for MRCLAM steps (one per measurement time, median 0.24 s,
 * median 1.6 cm), fitted by robust maximum likelihood to the difference between integrated
 * odometry and Vicon increments over the 10,577 steps of the five robots of dataset 6
 * (`acslam-cli calibrate mrclam`: 0.049, 0.033, 0.364, 0.620, 0.0009, 0.0026 in the order
 * below), rounded: sigma_xy = 0.001 m + 0.05 m/m * d + 0.035 m/rad * |dphi|;
 * sigma_phi = 0.002 rad + 0.37 rad/m * d + 0.6 rad/rad * |dphi| (MRCLAM's yaw rates are
 * poor, and late: see MrclamImportOptions::odometry_delay_s). 96.1 % of the residuals lie
 * within 2 sigma (heavier tails than a Gaussian: 97.7 % within 3 sigma). */
MotionModelParameters mrclamMotionModel();

/** Options of importVictoriaPark(). */
struct VictoriaParkImportOptions
{
    /** Folder with odometry.csv, tree_detections.csv and (when `references`) gps.csv,
     * isam2_reference_poses.txt and isam2_reference_landmarks.txt. */
    std::string dir;
    /** Range noise, 1-sigma [m]. Scan-to-scan repeatability of a tree is 0.041 m (robust
     * sigma of consecutive detections through odometry, divided by sqrt 2, at the default
     * geometry; `acslam-cli calibrate victoria-park`): a lower bound, since a trunk centre is
     * range + diameter / 2 from a fitted circle (diameters up to 1.5 m). 0.25 m measured worse
     * against GPS (more duplicated trees). */
    double std_range_m = 0.5;
    /** Bearing noise, 1-sigma [rad]. Repeatability 0.14 deg, close to the quantization of the
     * 0.5 deg beam spacing (0.14 deg): 1 deg leaves room for odometry-to-scan timing; 0.5 and
     * 2 deg measured worse against GPS. */
    double std_bearing_rad = mrpt::DEG2RAD(1.0);
    /** maxSensorDistance [m]: the SICK's 80 m (longer readings are "no reflection"); the data's
     * longest detection is 75.6 m. Detections beyond it are dropped (and counted). */
    double max_range_m = 80.0;
    MotionModelParameters motion = victoriaParkMotionModel();  //!< written into every action
    /** Car geometry: laser a ahead and b left of the rear axle centre, encoder on the rear
     * left wheel H left of that centre, wheelbase L [m]. info.txt gives a = 0.95 m without
     * saying from where; the data put the laser 3.78 m = L + 0.95 m ahead of the rear axle
     * (0.95 m ahead of the front axle), as public implementations do: re-observed trees scatter
     * least there (median 0.189 m, against 0.382 m at a = 0.95 m and 0.185 m at the grid's
     * best (4.05, 0.65); `acslam-cli calibrate victoria-park`), and GPS agrees (mean RMSE over
     * seeds 1..10 at 3.78 / 0.5 against 4.05 / 0.65: FastSLAM 2.0 2.25 / 2.27 m, ACSLAM 1.79 /
     * 2.17 m, CESLAM 1.77 / 2.16 m). */
    double a = 3.78, b = 0.5, H = 0.76, L = 2.83;
    /** Read gps.csv and the iSAM2 files (each then required). */
    bool references = true;
};

/** What importVictoriaPark() returns. */
struct VictoriaParkImport
{
    /** One step per laser scan, scan indices first..last listed (0..7248: 7,249 steps); the
     * robot frame is the laser's (sensorLocationOnRobot = identity). `references` holds {"gps",
     * GPS fixes with yaw 0 (GPS has no heading), in the GPS frame as given}; truePath and
     * landmarks stay empty (no ground truth). */
    Dataset dataset;
    /** iSAM2 smoothing solution (x y theta) in the frame of its own graph, starting at
     * (0, 0, 0). It has no timestamps, 6,968 rows against 7,249 scans, and its odometry and
     * landmark measurements do not line up one to one with our scans, so no time is assigned:
     * write it as a plain `x y yaw` path beside the rawlog. */
    std::vector<TPose2D> isam2Poses;
    std::vector<TrueLandmark> isam2Landmarks;  //!< its landmarks, ids 0, 1, ... in file order
    size_t scans = 0;                          //!< = steps
    /** Scans missing from tree_detections.csv: an empty observation, at a time interpolated
     * linearly (in scan index) between the neighbouring listed scans. */
    size_t scansWithoutDetections = 0;
    size_t detections = 0;                //!< measurements written
    size_t detectionsBeyondMaxRange = 0;  //!< dropped
    double maxRange = 0;                  //!< longest range written (to the trunk centre) [m]
};

/** Imports ACFR Victoria Park. Odometry (time, speed of the rear left wheel ve, steering) is held
 * constant from each sample to the next; over each such piece the rear axle centre moves on
 * the exact arc of the kinematic model of Guivant & Nebot (vc = ve / (1 - tan(steer) H / L),
 * yaw rate vc tan(steer) / L) and the laser with it; the laser's increment between scans is each
 * step's CActionRobotMovement2D. A detection becomes range + diameter / 2 (the trunk centre)
 * and bearing - pi/2 (0 ahead, positive to the left), landmarkID -1; fieldOfView_yaw = pi.
 * Conventions checked on the data: positive steering turns left (dead reckoning fits the
 * first 80 s of GPS with 1.6 m RMSE, 8.2 m with the sign flipped); the bearing sign and the
 * laser at (+a, +b) make re-observed trees stay put best between scans. */
VictoriaParkImport importVictoriaPark(const VictoriaParkImportOptions& options);

/** What to do with a measurement whose barcode is not in Barcodes.dat. Dataset 6 has six, all
 * misreads of landmark barcodes (43 for 45, 34 for 36, 50 for 70, by Vicon). */
enum class UnknownBarcodePolicy
{
    Error,   //!< throw, naming the file and line
    Drop,    //!< skip it, with a warning naming the file and line
    Clutter  //!< keep it with landmarkID -1 (and a warning)
};

/** Options of importMrclam(). */
struct MrclamImportOptions
{
    /** Folder with Barcodes.dat, Landmark_Groundtruth.dat and RobotN_{Odometry, Measurement,
     * Groundtruth}.dat. */
    std::string dir;
    int robot = 1;                   //!< 1..5
    bool hide_ids = false;           //!< true: every landmarkID is -1
    bool robots_as_clutter = false;  //!< true: keep measurements of robots, landmarkID -1
    UnknownBarcodePolicy unknown_barcodes = UnknownBarcodePolicy::Drop;
    /** Range noise, 1-sigma [m]: std of range minus Vicon-predicted range over the 15,383
     * landmark measurements of dataset 6 (all robots), 5-robust-sigma outliers dropped; the
     * robust sigma (MAD x 1.4826) is 0.131 m, median bias +0.012 m. It grows with range
     * (robust 0.07 m below 1.5 m, 0.09 m at 1.5-3 m, 0.18 m at 3-5 m, 0.14 m at 5-10 m; `acslam-cli
     * calibrate mrclam`), not monotonically: [FastSLAM] std_range_per_m models such growth. */
    double std_range_m = 0.17;
    /** Bearing noise, 1-sigma [rad]: 0.0113 rad (0.65 deg) by the same measure; robust sigma
     * 0.0083 rad, median bias -0.0014 rad; heavy tails (plain std 4.0 deg; 1.0 % beyond 5
     * robust sigma), best fitted by a Student-t of 4 degrees of freedom ([FastSLAM]
     * likelihood_dof). */
    double std_bearing_rad = 0.0113;
    /** maxSensorDistance [m]: the longest range in dataset 6 is 8.63 m. Longer measurements
     * are dropped (and counted). */
    double max_range_m = 9.0;
    /** fieldOfView_yaw [rad]: bearings in dataset 6 span -0.592..0.572 rad. Measurements
     * outside +-field_of_view_rad / 2 are dropped (and counted). */
    double field_of_view_rad = 1.2;
    /** Added to every odometry time [s]. 0 keeps the data as published; dataset 6 matches Vicon
     * best at +0.2 s for every robot (the robots execute their (v, w) that much later: the
     * per-step heading residual std falls from 0.0273 to 0.0190 rad over the five robots, from
     * 0.0269 to 0.0187 rad for robot 1; `acslam-cli calibrate mrclam`). */
    double odometry_delay_s = 0;
    /** > 0: steps without measurements (empty frames) are inserted in longer gaps between
     * measurement times, so that no step spans more than this [s]: the filters then propagate
     * the pose through a long gap (up to 53 s in dataset 6) in small increments. */
    double max_step_interval_s = 0;
    MotionModelParameters motion = mrclamMotionModel();  //!< written into every action
};

/** What importMrclam() returns. */
struct MrclamImport
{
    /** One step per distinct measurement time inside the span of both odometry and Vicon (a
     * step whose measurements were all dropped keeps an empty observation); step 0's action is
     * a zero increment. truePath: Vicon interpolated at each step time, expressed in the frame
     * of the first step's true pose (so it starts at (0, 0, 0)); landmarks: the surveyed ones
     * (id = subject 6..20) in that frame; references: {"vicon", every Vicon pose inside the
     * steps' span, same frame}. Robot frame = Vicon body frame (sensor at the origin). */
    Dataset dataset;
    TPose2D origin;                   //!< first step's Vicon pose in the Vicon world frame
    size_t landmarkMeasurements = 0;  //!< kept, of subjects 6..20
    size_t robotMeasurements = 0;     //!< of subjects 1..5 (dropped unless robots_as_clutter)
    size_t unknownBarcodes = 0;       //!< measurements with a barcode not in Barcodes.dat
    /** Measurements that would be kept but lie beyond max_range_m or the field of view. */
    size_t outsideSensorLimits = 0;
    size_t measurementsOutsideSpan = 0;  //!< before odometry/Vicon start or after either ends
    size_t odometryOnlySteps = 0;        //!< inserted by max_step_interval_s
    std::vector<std::string> warnings;   //!< one line each, naming file and line
};

/** Imports one robot of a UTIAS MRCLAM dataset. The second column of RobotN_Measurement.dat
 * holds barcodes, mapped to subjects with Barcodes.dat. Odometry (v, w) is held constant from
 * each sample to the next and integrated exactly (unicycle arcs) between step times. Throws
 * std::invalid_argument for a robot outside 1..5 or non-positive noise, range or field of
 * view. */
MrclamImport importMrclam(const MrclamImportOptions& options);

}  // namespace acslam

MRPT_ENUM_TYPE_BEGIN_NAMESPACE(acslam, acslam::UnknownBarcodePolicy)
MRPT_FILL_ENUM_CUSTOM_NAME(UnknownBarcodePolicy::Error, "Error");
MRPT_FILL_ENUM_CUSTOM_NAME(UnknownBarcodePolicy::Drop, "Drop");
MRPT_FILL_ENUM_CUSTOM_NAME(UnknownBarcodePolicy::Clutter, "Clutter");
MRPT_ENUM_TYPE_END()
