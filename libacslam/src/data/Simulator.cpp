// SPDX-License-Identifier: BSD-3-Clause
/** @file Simulator.cpp
 * @brief World, path, odometry, landmark sensor and laser of the simulator.
 */
#include <acslam/data/Simulator.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "detail/ini.h"

namespace acslam
{
using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservationBearingRange;

std::optional<double> rayCircle(const Vector2& origin, double angle, const Vector2& c, double r)
{
    // |o + t u - c|^2 = r^2  ->  t^2 + 2 t (u . d) + |d|^2 - r^2 = 0, d = o - c.
    const Vector2 u(std::cos(angle), std::sin(angle));
    const Vector2 d = origin - c;
    const double b = u.dot(d), q = d.squaredNorm() - r * r;
    const double disc = b * b - q;
    if (disc < 0) return std::nullopt;
    const double sq = std::sqrt(disc);
    const double t0 = -b - sq, t1 = -b + sq;
    if (t0 >= 0) return t0;
    if (t1 >= 0) return t1;
    return std::nullopt;
}

std::optional<double> raySegment(const Vector2& origin, double angle, const Segment& s)
{
    // o + t u = a + v (b - a), t >= 0, v in [0, 1].
    const Vector2 u(std::cos(angle), std::sin(angle));
    const Vector2 e = s.b - s.a, w = s.a - origin;
    const double den = u.x() * e.y() - u.y() * e.x();
    if (std::abs(den) < 1e-12) return std::nullopt;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double v = (w.x() * u.y() - w.y() * u.x()) / den;
    if (t < 0 || v < 0 || v > 1) return std::nullopt;
    return t;
}

// ---------------------------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------------------------
namespace
{
using detail::requireKey;

/** Items of a comma-separated list, each split into words. */
std::vector<std::vector<std::string>> listItems(const std::string& v)
{
    std::vector<std::vector<std::string>> out;
    std::stringstream items(v);
    std::string item;
    while (std::getline(items, item, ','))
    {
        std::istringstream words(item);
        std::vector<std::string> w;
        for (std::string x; words >> x;) w.push_back(x);
        if (!w.empty()) out.push_back(w);
    }
    return out;
}

double toNumber(const std::string& word, const std::string& s, const std::string& key,
                const std::string& value)
{
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    requireKey(end && *end == '\0' && std::isfinite(x), s, key, value,
               "'" + word + "' is not a finite number");
    return x;
}

/** A list of items of exactly `n` numbers each. */
std::vector<std::vector<double>> readNumberList(const mrpt::config::CConfigFileBase& c,
                                                const std::string& s, const std::string& key,
                                                size_t n, const std::string& itemForm)
{
    const std::string v = c.read_string(s, key, "");
    std::vector<std::vector<double>> out;
    for (const auto& words : listItems(v))
    {
        requireKey(words.size() == n, s, key, v, "each item must be '" + itemForm + "'");
        std::vector<double> nums;
        for (const auto& w : words) nums.push_back(toNumber(w, s, key, v));
        out.push_back(nums);
    }
    return out;
}

std::vector<Vector2> readPoints(const mrpt::config::CConfigFileBase& c, const std::string& s,
                                const std::string& key)
{
    std::vector<Vector2> out;
    for (const auto& p : readNumberList(c, s, key, 2, "x y")) out.emplace_back(p[0], p[1]);
    return out;
}

std::string joinItems(const std::vector<std::string>& items)
{
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
    return out;
}

std::string num(double x)
{
    std::ostringstream o;
    o.precision(10);
    o << x;
    return o.str();
}

std::string pointsToString(const std::vector<Vector2>& pts)
{
    std::vector<std::string> items;
    for (const auto& p : pts) items.push_back(num(p.x()) + " " + num(p.y()));
    return joinItems(items);
}

/** Writes a value that may be empty (MRPT's parser reads "key = // comment" as a value). */
void writeList(mrpt::config::CConfigFileBase& c, const std::string& s, const std::string& key,
               const std::string& v, const std::string& comment)
{
    if (v.empty())
        c.write(s, key, v);
    else
        detail::writeKey(c, s, key, v, comment);
}

using O = SimulatorOptions;
using Declaration = detail::Option<O>;
using detail::degreesOption;
using detail::option;

/** The three keys PREFIX_x, PREFIX_y, PREFIX_yaw_deg of a pose on the robot. */
std::vector<Declaration> poseKeys(const std::string& prefix, TPose2D O::*pose,
                                  const std::string& what)
{
    Declaration d;
    d.read = [=](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
    {
        TPose2D& p = o.*pose;
        p.x = detail::readDouble(c, s, prefix + "_x", p.x);
        p.y = detail::readDouble(c, s, prefix + "_y", p.y);
        p.phi = detail::readDegrees(c, s, prefix + "_yaw_deg", p.phi);
    };
    d.write = [=](const O& o, mrpt::config::CConfigFileBase& c, const std::string& s)
    {
        const TPose2D& p = o.*pose;
        detail::writeKey(c, s, prefix + "_x", p.x, what + " on the robot: x [m]");
        detail::writeKey(c, s, prefix + "_y", p.y, what + " on the robot: y [m]");
        detail::writeDegrees(c, s, prefix + "_yaw_deg", p.phi, what + " on the robot: yaw [deg]");
    };
    return {d};
}

/** A key whose value is a comma-separated list, read by `parse` and written by `print`. */
template <typename Parse, typename Print>
Declaration listKey(const char* key, const char* comment, Parse parse, Print print)
{
    return {[=](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
            { parse(o, c, s); },
            [=](const O& o, mrpt::config::CConfigFileBase& c, const std::string& s)
            { writeList(c, s, key, print(o), comment); }};
}

using detail::atLeastOne;
using detail::nonNegative;
using detail::positive;
const auto inHalfOpen = [](double lo, double hi)
{ return [=](double v) { return v > lo && v <= hi; }; };

/** Every [Simulator] key, in the order they are written. */
const std::vector<Declaration>& declarations()
{
    static const std::vector<Declaration> all = []
    {
        std::vector<Declaration> d{
            option<O>("world_min_x", &O::world_min_x,
                      "world rectangle [m]; the robot starts at (0,0,0)"),
            option<O>("world_min_y", &O::world_min_y, "[m]"),
            option<O>("world_max_x", &O::world_max_x, "[m]"),
            option<O>("world_max_y", &O::world_max_y, "[m]"),
            option<O>("boundary_walls", &O::boundary_walls, "walls along the world rectangle"),
            listKey(
                "walls", "further walls: x1 y1 x2 y2, ... [m]",
                [](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
                {
                    o.walls.clear();
                    for (const auto& w : readNumberList(c, s, "walls", 4, "x1 y1 x2 y2"))
                        o.walls.push_back({{w[0], w[1]}, {w[2], w[3]}});
                },
                [](const O& o)
                {
                    std::vector<std::string> w;
                    for (const auto& x : o.walls)
                        w.push_back(num(x.a.x()) + " " + num(x.a.y()) + " " + num(x.b.x()) + " " +
                                    num(x.b.y()));
                    return joinItems(w);
                }),
            option<O>("pole_radius", &O::pole_radius, "landmarks are poles of this radius [m]",
                      nonNegative, "must be >= 0"),
            listKey(
                "landmarks", "explicit landmarks: x y, ... [m]",
                [](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
                { o.landmarks = readPoints(c, s, "landmarks"); },
                [](const O& o) { return pointsToString(o.landmarks); }),
            listKey(
                "landmark_boxes", "uniform random landmarks: min_x min_y max_x max_y count, ...",
                [](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
                {
                    o.landmark_boxes.clear();
                    for (const auto& b :
                         readNumberList(c, s, "landmark_boxes", 5, "min_x min_y max_x max_y count"))
                    {
                        detail::requireKey(
                            b[2] >= b[0] && b[3] >= b[1] && b[4] >= 0 && b[4] <= 1e6 &&
                                b[4] == std::floor(b[4]),
                            s, "landmark_boxes", c.read_string(s, "landmark_boxes", ""),
                            "each box needs max >= min and an integer count in 0..1000000");
                        o.landmark_boxes.push_back(
                            {b[0], b[1], b[2], b[3], static_cast<unsigned>(b[4])});
                    }
                },
                [](const O& o)
                {
                    std::vector<std::string> b;
                    for (const auto& x : o.landmark_boxes)
                        b.push_back(num(x.min_x) + " " + num(x.min_y) + " " + num(x.max_x) + " " +
                                    num(x.max_y) + " " + std::to_string(x.count));
                    return joinItems(b);
                }),
            option<O>("landmarks_csv", &O::landmarks_csv, "CSV file of landmarks (header, x, y)"),
            option<O>("world_seed", &O::world_seed, "seed of landmark_boxes"),
            listKey(
                "commands",
                "motion commands, one step each: forward METRES [xN], turn DEG [xN], ...",
                [](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
                {
                    using detail::requireKey;
                    const std::string cmd = c.read_string(s, "commands", "");
                    o.commands.clear();
                    for (const auto& w : listItems(cmd))
                    {
                        requireKey((w.size() == 2 || w.size() == 3) &&
                                       (w[0] == "forward" || w[0] == "turn"),
                                   s, "commands", cmd,
                                   "each item must be 'forward METRES [xN]' or 'turn DEG [xN]'");
                        SimulatorOptions::Command k;
                        k.turn = w[0] == "turn";
                        k.amount = toNumber(w[1], s, "commands", cmd);
                        if (k.turn) k.amount = mrpt::DEG2RAD(k.amount);
                        if (w.size() == 3)
                        {
                            requireKey(w[2].size() > 1 && w[2][0] == 'x', s, "commands", cmd,
                                       "a repeat count is written xN, e.g. x40");
                            const double n = toNumber(w[2].substr(1), s, "commands", cmd);
                            requireKey(n >= 1 && n <= 1e9 && n == std::floor(n), s, "commands", cmd,
                                       "a repeat count must be an integer in 1..1000000000");
                            k.repeat = static_cast<unsigned>(n);
                        }
                        o.commands.push_back(k);
                    }
                },
                [](const O& o)
                {
                    std::vector<std::string> k;
                    for (const auto& x : o.commands)
                        k.push_back(std::string(x.turn ? "turn " : "forward ") +
                                    num(x.turn ? mrpt::RAD2DEG(x.amount) : x.amount) +
                                    (x.repeat > 1 ? " x" + std::to_string(x.repeat) : ""));
                    return joinItems(k);
                }),
            option<O>("command_dt", &O::command_dt, "time per command step [s]", positive,
                      "must be > 0"),
            listKey(
                "waypoints", "waypoints for the steering controller: x y, ... [m]",
                [](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
                { o.waypoints = readPoints(c, s, "waypoints"); },
                [](const O& o) { return pointsToString(o.waypoints); }),
            option<O>("waypoints_csv", &O::waypoints_csv, "CSV file of waypoints (header, x, y)"),
            option<O>("speed", &O::speed, "waypoint mode: speed [m/s]", positive, "must be > 0"),
            option<O>("wheelbase", &O::wheelbase, "waypoint mode: bicycle-model wheelbase [m]",
                      positive, "must be > 0"),
            degreesOption<O>(
                "max_steer_deg", &O::max_steer, "waypoint mode: steering limit [deg]",
                [](double v) { return v > 0 && v < 90; }, "must be in (0, 90)"),
            degreesOption<O>("max_steer_rate_deg", &O::max_steer_rate,
                             "waypoint mode: steering rate limit [deg/s]", positive, "must be > 0"),
            option<O>("control_dt", &O::control_dt, "waypoint mode: control period [s]", positive,
                      "must be > 0"),
            option<O>("controls_per_step", &O::controls_per_step,
                      "waypoint mode: control periods per step", atLeastOne, "must be >= 1"),
            option<O>("waypoint_tolerance", &O::waypoint_tolerance,
                      "waypoint mode: distance at which a waypoint is reached [m]", positive,
                      "must be > 0"),
            option<O>("loops", &O::loops, "waypoint mode: passes over the waypoints", atLeastOne,
                      "must be >= 1"),
            option<O>("max_steps", &O::max_steps,
                      "stop after this many steps (0: when the path ends)"),
            {[](O& o, const mrpt::config::CConfigFileBase& c, const std::string& s)
             { o.odometry.loadFromConfigFile(c, s); },
             [](const O& o, mrpt::config::CConfigFileBase& c, const std::string& s)
             { o.odometry.saveToConfigFile(c, s); }},
        };
        const auto add = [&](std::vector<Declaration> more)
        { d.insert(d.end(), more.begin(), more.end()); };
        add(poseKeys("sensor", &O::sensor_pose, "landmark sensor"));
        add({
            option<O>("std_range", &O::std_range, "landmark range noise std [m]", nonNegative,
                      "must be >= 0"),
            option<O>("std_range_per_m", &O::std_range_per_m,
                      "growth of the range noise std with range [m/m]: std_range + "
                      "std_range_per_m * r",
                      nonNegative, "must be >= 0"),
            degreesOption<O>("std_bearing_deg", &O::std_bearing, "landmark bearing noise std [deg]",
                             nonNegative, "must be >= 0"),
            option<O>("min_range", &O::min_range, "landmark sensor minimum range [m]"),
            option<O>("max_range", &O::max_range, "landmark sensor maximum range [m]"),
            degreesOption<O>("field_of_view_deg", &O::field_of_view,
                             "landmark sensor field of view [deg]", inHalfOpen(0, 360),
                             "must be in (0, 360]"),
            option<O>(
                "detection_probability", &O::detection_probability,
                "probability of detecting a landmark in view",
                [](double v) { return v >= 0 && v <= 1; }, "must be in [0, 1]"),
            option<O>("occlusion_by_walls", &O::occlusion_by_walls,
                      "walls hide the poles behind them"),
            option<O>("hide_landmark_ids", &O::hide_landmark_ids,
                      "write landmarkID = -1 (no known association)"),
            option<O>(
                "clutter_rate", &O::clutter_rate,
                "false detections per scan (Poisson mean), uniform over the field of "
                "view, landmarkID -1",
                [](double v) { return v >= 0 && v <= 1000; },
                "must be in [0, 1000] (false detections per scan)"),
            option<O>("laser", &O::laser, "add a CObservation2DRangeScan to every frame"),
            option<O>(
                "laser_beams", &O::laser_beams, "laser beams", [](unsigned v) { return v >= 2; },
                "must be >= 2"),
            degreesOption<O>("laser_field_of_view_deg", &O::laser_field_of_view,
                             "laser aperture [deg]", inHalfOpen(0, 360), "must be in (0, 360]"),
            option<O>("laser_max_range", &O::laser_max_range, "laser maximum range [m]", positive,
                      "must be > 0"),
            option<O>("laser_std_range", &O::laser_std_range, "laser range noise std [m]",
                      nonNegative, "must be >= 0"),
        });
        add(poseKeys("laser", &O::laser_pose, "laser"));
        add({
            option<O>("random_seed", &O::random_seed, "seed of odometry, sensor and laser noise"),
            option<O>("start_time", &O::start_time, "timestamp of step 0 [s] (> 0)", positive,
                      "must be > 0"),
        });
        return d;
    }();
    return all;
}
}  // namespace

void SimulatorOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& c,
                                          const std::string& s)
{
    using detail::requireKey;
    detail::readAll(declarations(), *this, c, s);
    // What one key's own range cannot say:
    requireKey(world_max_x > world_min_x && world_max_y > world_min_y, s, "world_max_x",
               world_max_x, "the world must have positive width and height");
    requireKey(odometry.motion_model != MotionModelType::FromRawlog, s, "motion_model",
               odometry.motion_model, "the simulator needs Gaussian or Thrun");
    requireKey(min_range >= 0 && max_range > min_range, s, "max_range", max_range,
               "need 0 <= min_range < max_range");
}

void SimulatorOptions::saveToConfigFile(mrpt::config::CConfigFileBase& c,
                                        const std::string& s) const
{
    detail::writeAll(declarations(), *this, c, s);
}

// ---------------------------------------------------------------------------------------------
// Simulator
// ---------------------------------------------------------------------------------------------
namespace
{
std::vector<Vector2> csvPoints(const std::string& path)
{
    std::vector<Vector2> out;
    for (const auto& r : loadCsv(path, 2)) out.emplace_back(r[0], r[1]);
    return out;
}

double gaussian(mrpt::random::CRandomGenerator& rng, double sigma)
{
    return sigma > 0 ? sigma * rng.drawGaussian1D_normalized() : 0.0;
}
}  // namespace

Simulator::Simulator(const SimulatorOptions& o) : m_opts(o)
{
    m_landmarks = o.landmarks;
    if (!o.landmarks_csv.empty())
        for (const auto& p : csvPoints(detail::resolvePath(o.landmarks_csv, o.base_dir)))
            m_landmarks.push_back(p);
    mrpt::random::CRandomGenerator rng(o.world_seed);
    for (const auto& b : o.landmark_boxes)
        for (unsigned i = 0; i < b.count; i++)
        {
            const double x = rng.drawUniform(b.min_x, b.max_x);
            const double y = rng.drawUniform(b.min_y, b.max_y);
            m_landmarks.emplace_back(x, y);
        }
    if (o.boundary_walls)
    {
        const Vector2 p00(o.world_min_x, o.world_min_y), p10(o.world_max_x, o.world_min_y);
        const Vector2 p11(o.world_max_x, o.world_max_y), p01(o.world_min_x, o.world_max_y);
        m_walls = {{p00, p10}, {p10, p11}, {p11, p01}, {p01, p00}};
    }
    m_walls.insert(m_walls.end(), o.walls.begin(), o.walls.end());
    const bool haveWaypoints = !o.waypoints.empty() || !o.waypoints_csv.empty();
    if (o.commands.empty() == !haveWaypoints)
        throw std::invalid_argument(
            "INI [Simulator] commands: give either commands or waypoints (waypoints_csv), not "
            "both or neither");
}

std::vector<TPose2D> Simulator::truePath() const
{
    const SimulatorOptions& o = m_opts;
    std::vector<TPose2D> path{{0, 0, 0}};
    const auto full = [&] { return o.max_steps > 0 && path.size() >= o.max_steps; };
    if (!o.commands.empty())
    {
        for (const auto& c : o.commands)
            for (unsigned i = 0; i < c.repeat && !full(); i++)
                path.push_back(compose(path.back(),
                                       c.turn ? TPose2D{0, 0, c.amount} : TPose2D{c.amount, 0, 0}));
        return path;
    }
    std::vector<Vector2> wps = o.waypoints;
    if (!o.waypoints_csv.empty())
        for (const auto& p : csvPoints(detail::resolvePath(o.waypoints_csv, o.base_dir)))
            wps.push_back(p);
    // Bicycle model driven towards the current waypoint, steering rate- and angle-limited.
    TPose2D x{0, 0, 0};
    double steer = 0;
    size_t target = 0;
    unsigned loop = 0;
    const size_t limit = o.max_steps > 0 ? o.max_steps : 1000000;
    while (path.size() < limit)
    {
        for (unsigned c = 0; c < o.controls_per_step && loop < o.loops; c++)
        {
            const Vector2 d = wps[target] - Vector2(x.x, x.y);
            if (d.norm() < o.waypoint_tolerance)
            {
                if (++target == wps.size()) target = 0, loop++;
                continue;
            }
            const double want = wrapAngle(std::atan2(d.y(), d.x()) - x.phi);
            const double maxChange = o.max_steer_rate * o.control_dt;
            steer += std::clamp(wrapAngle(want - steer), -maxChange, maxChange);
            steer = std::clamp(steer, -o.max_steer, o.max_steer);
            const double ds = o.speed * o.control_dt;
            x.x += ds * std::cos(x.phi + steer);
            x.y += ds * std::sin(x.phi + steer);
            x.phi = wrapAngle(x.phi + ds * std::sin(steer) / o.wheelbase);
        }
        path.push_back(x);
        if (loop >= o.loops) return path;
    }
    if (o.max_steps == 0)
        throw std::invalid_argument(
            "INI [Simulator] waypoints: not all reached after " + std::to_string(limit) +
            " steps (raise waypoint_tolerance or max_steer_deg, or set max_steps)");
    return path;
}

CObservationBearingRange::Ptr Simulator::observeLandmarks(const TPose2D& x,
                                                          mrpt::random::CRandomGenerator& rng) const
{
    const SimulatorOptions& o = m_opts;
    auto obs = CObservationBearingRange::Create();
    obs->sensorLabel = "LANDMARKS";
    obs->minSensorDistance = static_cast<float>(o.min_range);
    obs->maxSensorDistance = static_cast<float>(o.max_range);
    obs->fieldOfView_yaw = static_cast<float>(o.field_of_view);
    obs->fieldOfView_pitch = 0;
    obs->sensorLocationOnRobot =
        mrpt::poses::CPose3D(o.sensor_pose.x, o.sensor_pose.y, 0, o.sensor_pose.phi, 0, 0);
    obs->sensor_std_range = static_cast<float>(o.std_range);
    obs->sensor_std_yaw = static_cast<float>(o.std_bearing);
    const RangeBearingNoise noise{o.std_range, o.std_range_per_m, o.std_bearing};
    obs->validCovariances = o.std_range_per_m > 0;  // else sensor_std_range says it all
    const TPose2D s = compose(x, o.sensor_pose);
    const Vector2 origin(s.x, s.y);
    for (size_t i = 0; i < m_landmarks.size(); i++)
    {
        const Vector2 z = predictMeasurement(x, o.sensor_pose, m_landmarks[i]).z;
        if (z[0] < o.min_range || z[0] > o.max_range || std::abs(z[1]) > o.field_of_view / 2)
            continue;
        if (o.detection_probability < 1 && rng.drawUniform(0.0, 1.0) >= o.detection_probability)
            continue;
        if (o.occlusion_by_walls)
        {
            bool hidden = false;
            for (const auto& w : m_walls)
                if (const auto t = raySegment(origin, s.phi + z[1], w); t && *t < z[0])
                    hidden = true;
            if (hidden) continue;
        }
        CObservationBearingRange::TMeasurement m;
        const double sigmaRange = noise.rangeSigma(z[0]);
        m.range = static_cast<float>(std::max(1e-3, z[0] + gaussian(rng, sigmaRange)));
        m.yaw = static_cast<float>(wrapAngle(z[1] + gaussian(rng, o.std_bearing)));
        if (obs->validCovariances)
        {
            const Matrix2 R = noise.covariance(z[0]);  // range, yaw; pitch stays 0 (2D)
            m.covariance.setZero();
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++) m.covariance(i, j) = R(i, j);
        }
        m.pitch = 0;
        m.landmarkID = o.hide_landmark_ids ? -1 : static_cast<int32_t>(i + 1);
        obs->sensedData.push_back(m);
    }
    return obs;
}

void Simulator::addClutter(CObservationBearingRange& obs, mrpt::random::CRandomGenerator& rng) const
{
    const SimulatorOptions& o = m_opts;
    if (!(o.clutter_rate > 0)) return;
    // Poisson count by multiplying uniforms (Knuth); the rate is small.
    const double limit = std::exp(-o.clutter_rate);
    size_t n = 0;
    for (double prod = rng.drawUniform(0.0, 1.0); prod > limit; prod *= rng.drawUniform(0.0, 1.0))
        n++;
    const double r0 = o.min_range * o.min_range, r1 = o.max_range * o.max_range;
    for (size_t k = 0; k < n; k++)
    {
        CObservationBearingRange::TMeasurement m;
        m.range = static_cast<float>(std::sqrt(rng.drawUniform(r0, r1)));  // uniform in area
        m.yaw = static_cast<float>(rng.drawUniform(-0.5 * o.field_of_view, 0.5 * o.field_of_view));
        m.pitch = 0;
        m.landmarkID = -1;
        obs.sensedData.push_back(m);
    }
}

CObservation2DRangeScan::Ptr Simulator::scanLaser(const TPose2D& x,
                                                  mrpt::random::CRandomGenerator& rng) const
{
    const SimulatorOptions& o = m_opts;
    auto scan = CObservation2DRangeScan::Create();
    scan->sensorLabel = "LASER";
    scan->aperture = static_cast<float>(o.laser_field_of_view);
    scan->rightToLeft = true;
    scan->maxRange = static_cast<float>(o.laser_max_range);
    scan->stdError = static_cast<float>(o.laser_std_range);
    scan->sensorPose =
        mrpt::poses::CPose3D(o.laser_pose.x, o.laser_pose.y, 0, o.laser_pose.phi, 0, 0);
    scan->resizeScan(o.laser_beams);
    const TPose2D l = compose(x, o.laser_pose);
    const Vector2 origin(l.x, l.y);
    // Only poles that a beam can reach.
    std::vector<Vector2> near;
    for (const auto& m : m_landmarks)
        if ((m - origin).norm() <= o.laser_max_range + o.pole_radius) near.push_back(m);
    for (unsigned i = 0; i < o.laser_beams; i++)
    {
        const double a =
            l.phi - o.laser_field_of_view / 2 + o.laser_field_of_view * i / (o.laser_beams - 1);
        double best = std::numeric_limits<double>::infinity();
        for (const auto& w : m_walls)
            if (const auto t = raySegment(origin, a, w)) best = std::min(best, *t);
        if (o.pole_radius > 0)
            for (const auto& m : near)
                if (const auto t = rayCircle(origin, a, m, o.pole_radius))
                    best = std::min(best, *t);
        const bool valid = best <= o.laser_max_range;
        const double r =
            valid ? std::max(0.0, best + gaussian(rng, o.laser_std_range)) : o.laser_max_range;
        scan->setScanRange(i, static_cast<float>(r));
        scan->setScanRangeValidity(i, valid);
    }
    return scan;
}

Dataset Simulator::run() const
{
    const SimulatorOptions& o = m_opts;
    mrpt::random::CRandomGenerator rng(o.random_seed);
    Dataset d;
    d.truePath = truePath();
    for (size_t i = 0; i < m_landmarks.size(); i++)
        d.landmarks.push_back(
            {m_landmarks[i].x(), m_landmarks[i].y(), static_cast<int64_t>(i + 1)});
    mrpt::random::CRandomGenerator clutterRng = clutterRandom();
    for (size_t k = 0; k < d.truePath.size(); k++)
        d.steps.push_back(simulateStep(k > 0 ? &d.truePath[k - 1] : nullptr, d.truePath[k],
                                       o.start_time + k * stepPeriod(), rng, clutterRng));
    return d;
}

double Simulator::stepPeriod() const
{
    return m_opts.commands.empty() ? m_opts.control_dt * m_opts.controls_per_step
                                   : m_opts.command_dt;
}

mrpt::random::CRandomGenerator Simulator::clutterRandom() const
{
    // A stream of its own, so that clutter leaves every other draw as it is without clutter.
    return mrpt::random::CRandomGenerator(m_opts.random_seed ^ 0xC1077E4u);
}

DatasetStep Simulator::simulateStep(const TPose2D* previous, const TPose2D& pose, double time,
                                    mrpt::random::CRandomGenerator& rng,
                                    mrpt::random::CRandomGenerator& clutterRng) const
{
    const SimulatorOptions& o = m_opts;
    const auto model = toMrpt(o.odometry);
    DatasetStep step;
    step.time = time;
    // The odometry reading: drawn from the motion model around the true increment.
    TPose2D reading{0, 0, 0};
    if (previous)
    {
        const TPose2D truth = between(*previous, pose);
        mrpt::obs::CActionRobotMovement2D a;
        a.computeFromOdometry(mrpt::poses::CPose2D(truth.x, truth.y, truth.phi), model);
        reading = MotionModel(a, o.odometry).sample(rng);
    }
    step.action = odometryAction(reading, model, step.time);
    step.frame = mrpt::obs::CSensoryFrame::Create();
    auto obs = observeLandmarks(pose, rng);
    addClutter(*obs, clutterRng);
    obs->timestamp = mrpt::Clock::fromDouble(step.time);
    step.frame->insert(obs);
    if (o.laser)
    {
        auto scan = scanLaser(pose, rng);
        scan->timestamp = obs->timestamp;
        step.frame->insert(scan);
    }
    return step;
}

SimulatorOptions loadSimulatorOptions(const mrpt::config::CConfigFileBase& ini,
                                      const std::string& iniDir)
{
    const std::string section = "Simulator";
    if (!ini.sectionExists(section)) throw std::invalid_argument("INI has no [Simulator] section");
    SimulatorOptions opts;
    {
        mrpt::config::CConfigFileMemory saved;
        opts.saveToConfigFile(saved, section);
        mrpt::config::CConfigFileMemory reparsed(saved.getContent());
        detail::rejectUnknownKeys(ini, reparsed, section,
                                  "see the [Simulator] keys in docs/datasets.md");
    }
    opts.loadFromConfigFile(ini, section);
    opts.base_dir = iniDir;
    return opts;
}

Dataset simulateToFiles(const mrpt::config::CConfigFileBase& ini, const std::string& iniDir,
                        const std::string& prefix, std::optional<uint32_t> seed)
{
    const std::string section = "Simulator";
    SimulatorOptions opts = loadSimulatorOptions(ini, iniDir);
    if (seed) opts.random_seed = *seed;
    const Dataset d = Simulator(opts).run();
    writeDataset(d, prefix);

    // PREFIX.ini: the options used (file paths relative to it) and a [SLAM_App] to replay it.
    namespace fs = std::filesystem;
    const fs::path outDir = fs::absolute(fs::path(prefix)).parent_path();
    const auto relative = [&](const std::string& p)
    {
        if (p.empty()) return p;
        return fs::relative(fs::absolute(detail::resolvePath(p, iniDir)), outDir).string();
    };
    SimulatorOptions used = opts;
    used.landmarks_csv = relative(opts.landmarks_csv);
    used.waypoints_csv = relative(opts.waypoints_csv);
    mrpt::config::CConfigFileMemory out;
    used.saveToConfigFile(out, section);
    const DatasetFiles files(prefix);
    out.write("SLAM_App", "rawlog", fs::path(files.rawlog).filename().string());
    out.write("SLAM_App", "ground_truth", fs::path(files.robotPath).filename().string());
    std::ofstream f(prefix + ".ini");
    f << "# Written by acslam-cli simulate: the configuration and seed of " << prefix << ".rawlog\n"
      << out.getContent();
    if (!f) throw std::runtime_error(prefix + ".ini: cannot write");
    return d;
}

}  // namespace acslam
