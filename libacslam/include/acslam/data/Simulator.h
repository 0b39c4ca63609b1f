// SPDX-License-Identifier: BSD-3-Clause
/** @file Simulator.h
 * @brief A 2D world of pole landmarks and walls, a robot driven by motion commands or by a
 * steering controller through waypoints, noisy odometry, a range-bearing landmark sensor (the
 * same measurement model as the filter) and a 2D laser scanner. Writes MRPT rawlogs.
 */
#pragma once

#include <acslam/data/Dataset.h>
#include <acslam/filter/MotionModel.h>
#include <acslam/filter/range_bearing.h>
#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/random/RandomGenerators.h>

#include <optional>
#include <string>
#include <vector>

namespace acslam
{
/** A wall: the segment from a to b. */
struct Segment
{
    Vector2 a, b;
};

/** First intersection of the ray origin + t (cos angle, sin angle), t >= 0, with the circle of
 * centre c and radius r: t, or nothing. A ray starting inside the circle hits its far side. */
std::optional<double> rayCircle(const Vector2& origin, double angle, const Vector2& c, double r);

/** Intersection of the same ray with a segment: t, or nothing (parallel rays miss). */
std::optional<double> raySegment(const Vector2& origin, double angle, const Segment& s);

/** Configuration of a simulation, INI section [Simulator]. Lists are comma-separated items of
 * space-separated numbers. Angles are written in degrees in the INI. */
struct SimulatorOptions : public mrpt::config::CLoadableOptions
{
    SimulatorOptions() { odometry.motion_model = MotionModelType::Gaussian; }
    void loadFromConfigFile(const mrpt::config::CConfigFileBase& c, const std::string& s) override;
    void saveToConfigFile(mrpt::config::CConfigFileBase& c, const std::string& s) const override;

    /** A uniform random block of landmarks. */
    struct Box
    {
        double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
        unsigned count = 0;
    };
    /** One motion command, repeated `repeat` times, one step each. */
    struct Command
    {
        bool turn = false;  //!< false: forward `amount` [m]; true: turn `amount` [rad], left > 0
        double amount = 0;
        unsigned repeat = 1;
    };

    // World (the robot starts at (0, 0, 0) in world coordinates).
    double world_min_x = -5, world_min_y = -25, world_max_x = 45, world_max_y = 25;  //!< [m]
    bool boundary_walls = true;       //!< walls along the world's rectangle
    std::vector<Segment> walls;       //!< further walls, INI "x1 y1 x2 y2, ..."
    double pole_radius = 0.1;         //!< [m]: landmarks are poles; the sensor sees the centre
    std::vector<Vector2> landmarks;   //!< explicit positions, INI "x y, x y, ..."
    std::vector<Box> landmark_boxes;  //!< INI "min_x min_y max_x max_y count, ..."
    std::string landmarks_csv;        //!< CSV with a header and x, y columns (Bailey's maps)
    uint32_t world_seed = 1;          //!< seed of the random landmark boxes

    // Path: commands, or waypoints followed by a steering controller.
    std::vector<Command> commands;   //!< INI "forward 1 x40, turn 15 x6, ..." (turn in degrees)
    double command_dt = 1.0;         //!< [s] per command step
    std::vector<Vector2> waypoints;  //!< INI "x y, x y, ..."
    std::string waypoints_csv;       //!< CSV with a header and x, y columns
    double speed = 3.0;              //!< [m/s] along the waypoints
    double wheelbase = 4.0;          //!< [m] of the bicycle model
    double max_steer = mrpt::DEG2RAD(30.0);       //!< [rad]
    double max_steer_rate = mrpt::DEG2RAD(20.0);  //!< [rad/s]
    double control_dt = 0.025;                    //!< [s] per control period
    unsigned controls_per_step = 8;               //!< control periods per filter step
    double waypoint_tolerance = 1.0;              //!< [m]: a waypoint closer than this is reached
    unsigned loops = 1;                           //!< passes over the waypoint list
    unsigned max_steps = 0;                       //!< 0: until the path ends

    // Odometry: the reading is drawn from this model around the true increment, and the
    // model is written into every CActionRobotMovement2D so that the filter reads it.
    MotionModelOptions odometry;

    // Landmark sensor.
    TPose2D sensor_pose{0, 0, 0};  //!< on the robot [m, m, rad]
    double std_range = 0.05;       //!< [m]
    /** Growth of the range sigma with the true range: std_range + std_range_per_m * r [m/m]
     * (acslam::RangeBearingNoise, as the filter's option of the same name). With it, each
     * measurement carries its covariance (validCovariances). */
    double std_range_per_m = 0;
    double std_bearing = mrpt::DEG2RAD(0.5);   //!< [rad]
    double min_range = 0.1, max_range = 10.0;  //!< [m]
    double field_of_view = M_PI;               //!< [rad], centred ahead
    double detection_probability = 1.0;
    bool occlusion_by_walls = true;  //!< a wall between sensor and pole hides it
    bool hide_landmark_ids = false;  //!< write landmarkID = -1 (true IDs otherwise)
    /** False detections per scan (Poisson mean), uniform over the area of the field of view
     * between min_range and max_range, with landmarkID = -1, appended after the true ones.
     * They come from a random stream of their own: with clutter, every other draw stays. */
    double clutter_rate = 0;

    // Laser scanner (a CObservation2DRangeScan in the same frame).
    bool laser = true;
    unsigned laser_beams = 181;
    double laser_field_of_view = M_PI;  //!< [rad]
    double laser_max_range = 10.0;      //!< [m]
    double laser_std_range = 0.01;      //!< [m]
    TPose2D laser_pose{0, 0, 0};        //!< on the robot

    uint32_t random_seed = 1;  //!< seed of odometry, sensor and laser noise
    double start_time = 1.0;   //!< [s] timestamp of step 0 (MRPT reads 0 as "no timestamp")

    /** Relative CSV paths are resolved against this folder (the INI's). */
    std::string base_dir = ".";
};

/** The simulation of one run. */
class Simulator
{
public:
    /** Builds the world (landmarks from the list, the boxes and the CSV file). Throws
     * std::invalid_argument naming the INI key on inconsistent options. */
    explicit Simulator(const SimulatorOptions& options);

    const std::vector<Vector2>& landmarks() const { return m_landmarks; }
    const std::vector<Segment>& walls() const { return m_walls; }

    /** The true poses of the whole run (step 0 at the origin), from the commands or the
     * waypoint controller. */
    std::vector<TPose2D> truePath() const;

    /** What the landmark sensor reports at true pose x (IDs are landmark index + 1). */
    mrpt::obs::CObservationBearingRange::Ptr observeLandmarks(
        const TPose2D& x, mrpt::random::CRandomGenerator& rng) const;

    /** Appends clutter_rate false detections (on average) to `obs`. */
    void addClutter(mrpt::obs::CObservationBearingRange& obs,
                    mrpt::random::CRandomGenerator& rng) const;
    /** The random stream of the clutter (seeded from random_seed). */
    mrpt::random::CRandomGenerator clutterRandom() const;
    /** Seconds between steps. */
    double stepPeriod() const;
    /** One step at true pose `pose` and time `time` [s]: odometry from `previous` (none:
     * the first step), the landmark observation with clutter, and the laser scan. `rng` draws
     * the noise, `clutterRng` the clutter; run() is simulateStep() along truePath(). */
    DatasetStep simulateStep(const TPose2D* previous, const TPose2D& pose, double time,
                             mrpt::random::CRandomGenerator& rng,
                             mrpt::random::CRandomGenerator& clutterRng) const;
    /** The laser scan at true pose x. */
    mrpt::obs::CObservation2DRangeScan::Ptr scanLaser(const TPose2D& x,
                                                      mrpt::random::CRandomGenerator& rng) const;

    /** The whole run: steps, true path and true landmarks. */
    Dataset run() const;

private:
    SimulatorOptions m_opts;
    std::vector<Vector2> m_landmarks;
    std::vector<Segment> m_walls;
};

/** [Simulator] of `ini`, relative paths against `iniDir`. Throws std::invalid_argument naming
 * the key on an unknown or out-of-range key, or when the section is missing. */
SimulatorOptions loadSimulatorOptions(const mrpt::config::CConfigFileBase& ini,
                                      const std::string& iniDir);

/** Runs [Simulator] of `ini` (seed overridden when given) and writes PREFIX.rawlog, the
 * ground-truth files and PREFIX.ini (the options and seed used). Returns the dataset. */
Dataset simulateToFiles(const mrpt::config::CConfigFileBase& ini, const std::string& iniDir,
                        const std::string& prefix, std::optional<uint32_t> seed);

}  // namespace acslam
