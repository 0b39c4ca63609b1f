// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp_data.cpp
 * @brief acslam-cli's data commands: simulate, import (Victoria Park, MRCLAM) and calibrate.
 */
#include <acslam/data/Calibration.h>
#include <acslam/data/Importers.h>
#include <acslam/data/Simulator.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/system/filesystem.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/detail/cli.h"
#include "detail/errors.h"
#include "detail/ini.h"

namespace acslam::cli
{
namespace
{
size_t measurementsIn(const Dataset& d)
{
    size_t n = 0;
    for (const auto& step : d.steps)
        if (const auto obs =
                step.frame->getObservationByClass<mrpt::obs::CObservationBearingRange>())
            n += obs->sensedData.size();
    return n;
}

/** Writes rows of `x y yaw` (or `x y id` for landmarks) to a text file. */
void writeRows(const std::string& path, const std::string& header,
               const std::vector<std::array<double, 3>>& rows)
{
    std::ofstream f(path);
    f << header << "\n";
    f.precision(10);
    for (const auto& r : rows) f << r[0] << " " << r[1] << " " << r[2] << "\n";
    if (!f) throw std::runtime_error(path + ": cannot write");
}

/** Robots "A..B" or "A,B,..." (each 1..5). */
std::vector<int> parseRobots(const std::string& text)
{
    const auto bad = [&]
    {
        return std::invalid_argument("--robots " + text +
                                     ": expected A..B or a comma-separated list of robots 1..5");
    };
    const auto robot = [&](const std::string& s)
    {
        char* end = nullptr;
        const long v = std::strtol(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0' || v < 1 || v > 5) throw bad();
        return static_cast<int>(v);
    };
    std::vector<int> out;
    const auto dots = text.find("..");
    if (dots != std::string::npos)
    {
        const int a = robot(text.substr(0, dots)), b = robot(text.substr(dots + 2));
        if (b < a) throw bad();
        for (int k = a; k <= b; k++) out.push_back(k);
        return out;
    }
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(robot(item));
    if (out.empty()) throw bad();
    return out;
}
}  // namespace

/** Count of the bearing-range measurements in a dataset. */

Job parseSimulate(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd("acslam-cli simulate: write a simulated rawlog and its ground truth", ' ',
                       "0.1.0");
    TCLAP::ValueArg<std::string> ini("", "ini", "INI file with a [Simulator] section", true, "",
                                     "FILE", cmd);
    TCLAP::ValueArg<std::string> out("", "out",
                                     "output prefix: writes PREFIX.rawlog, PREFIX.ini and "
                                     "PREFIX_ground_truth*.txt",
                                     true, "", "PREFIX", cmd);
    TCLAP::ValueArg<std::string> seed("", "seed", "noise seed (overrides [Simulator] random_seed)",
                                      false, "", "N", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);
    const IniFile f = loadIni(ini.getValue());
    const auto s = parseSeed(seed);
    return [text = f.content.getContent(), dir = f.dir, s, prefix = out.getValue()](std::ostream& o)
    {
        const mrpt::config::CConfigFileMemory content(text);
        const Dataset d = simulateToFiles(content, dir, prefix, s);
        o << "simulated " << d.steps.size() << " steps, " << d.landmarks.size() << " landmarks, "
          << measurementsIn(d) << " landmark measurements: " << prefix << ".rawlog\n";
    };
}

Job parseImport(int argc, const char* const* argv)
{
    const std::string kind = argc >= 3 ? argv[2] : "";
    if (kind != "victoria-park" && kind != "mrclam")
        throw std::invalid_argument(
            "import: give victoria-park or mrclam (try acslam-cli import "
            "victoria-park --help)");
    TCLAP::CmdLine cmd("acslam-cli import " + kind + ": raw dataset to rawlog + ground truth", ' ',
                       "0.1.0");
    TCLAP::ValueArg<std::string> dir("", "dir", "folder of the raw dataset files", true, "", "DIR",
                                     cmd);
    TCLAP::ValueArg<std::string> out(
        "", "out", "output prefix: PREFIX.rawlog and PREFIX_*.txt / .tum", true, "", "PREFIX", cmd);
    TCLAP::ValueArg<double> stdRange("", "std-range", "range noise written [m]", false, 0, "M",
                                     cmd);
    TCLAP::ValueArg<double> stdBearing("", "std-bearing-deg", "bearing noise written [deg]", false,
                                       0, "DEG", cmd);
    TCLAP::ValueArg<int> robot("", "robot", "mrclam: robot 1..5", false, 1, "N", cmd);
    TCLAP::SwitchArg hideIds("", "hide-ids", "mrclam: write landmarkID = -1", cmd);
    TCLAP::SwitchArg clutter("", "robots-as-clutter",
                             "mrclam: keep measurements of other robots (landmarkID = -1)", cmd);
    TCLAP::ValueArg<std::string> unknown("", "unknown-barcodes",
                                         "mrclam: Error | Drop | Clutter (default Drop)", false,
                                         "Drop", "POLICY", cmd);
    TCLAP::ValueArg<double> delay("", "odometry-delay", "mrclam: added to odometry times [s]",
                                  false, 0, "S", cmd);
    TCLAP::ValueArg<double> maxInterval(
        "", "max-step-interval",
        "mrclam: insert odometry-only steps so that none spans more than S seconds (0: off)", false,
        0, "S", cmd);
    TCLAP::ValueArg<double> carA("", "laser-ahead",
                                 "victoria-park: laser ahead of the rear axle, a [m]", false, 0,
                                 "M", cmd);
    TCLAP::ValueArg<double> carB("", "laser-left",
                                 "victoria-park: laser left of the car's centre line, b [m]", false,
                                 0, "M", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 3, help)) return printHelp(help);
    const auto positive = [](TCLAP::ValueArg<double>& a, const char* name)
    {
        if (a.isSet() && !(a.getValue() > 0))
            throw std::invalid_argument(std::string(name) + ": must be > 0");
    };
    positive(stdRange, "--std-range");
    positive(stdBearing, "--std-bearing-deg");
    const std::string prefix = out.getValue();
    if (kind == "victoria-park")
    {
        VictoriaParkImportOptions o;
        o.dir = dir.getValue();
        if (stdRange.isSet()) o.std_range_m = stdRange.getValue();
        if (stdBearing.isSet()) o.std_bearing_rad = mrpt::DEG2RAD(stdBearing.getValue());
        if (carA.isSet()) o.a = carA.getValue();
        if (carB.isSet()) o.b = carB.getValue();
        return [o, prefix](std::ostream& os)
        {
            const VictoriaParkImport im = importVictoriaPark(o);
            writeDataset(im.dataset, prefix);
            std::vector<std::array<double, 3>> poses, lms;
            for (const auto& p : im.isam2Poses) poses.push_back({p.x, p.y, p.phi});
            for (const auto& l : im.isam2Landmarks)
                lms.push_back({l.x, l.y, static_cast<double>(l.id)});
            writeRows(prefix + "_isam2_robot_path.txt",
                      "% iSAM2 reference solution (not a measurement): x y yaw, no timestamps",
                      poses);
            writeRows(prefix + "_isam2_landmarks.txt", "% iSAM2 reference landmarks: x y ID", lms);
            os << "imported " << im.scans << " scans (" << im.scansWithoutDetections
               << " without detections), " << im.detections << " tree detections ("
               << im.detectionsBeyondMaxRange << " beyond the maximum range dropped): " << prefix
               << ".rawlog, " << prefix << "_gps.tum\n";
        };
    }
    MrclamImportOptions o;
    o.dir = dir.getValue();
    o.robot = robot.getValue();
    o.hide_ids = hideIds.getValue();
    o.robots_as_clutter = clutter.getValue();
    if (!mrpt::typemeta::TEnumType<UnknownBarcodePolicy>::getBimap().inverse(unknown.getValue(),
                                                                             o.unknown_barcodes))
        throw std::invalid_argument("--unknown-barcodes " + unknown.getValue() +
                                    ": not Error, Drop or Clutter");
    o.odometry_delay_s = delay.getValue();
    o.max_step_interval_s = maxInterval.getValue();
    if (stdRange.isSet()) o.std_range_m = stdRange.getValue();
    if (stdBearing.isSet()) o.std_bearing_rad = mrpt::DEG2RAD(stdBearing.getValue());
    return [o, prefix](std::ostream& os)
    {
        const MrclamImport im = importMrclam(o);
        writeDataset(im.dataset, prefix);
        for (const auto& w : im.warnings) os << "warning: " << w << "\n";
        os << "imported robot " << o.robot << ": " << im.dataset.steps.size() << " steps, "
           << im.landmarkMeasurements << " landmark measurements, " << im.robotMeasurements
           << " of robots (" << (o.robots_as_clutter ? "kept as clutter" : "dropped") << "), "
           << im.unknownBarcodes << " unknown barcodes, " << im.outsideSensorLimits
           << " outside the sensor limits, " << im.odometryOnlySteps
           << " odometry-only steps inserted: " << prefix << ".rawlog\n";
    };
}

Job parseCalibrate(int argc, const char* const* argv)
{
    const std::string kind = argc >= 3 ? argv[2] : "";
    if (kind != "victoria-park" && kind != "mrclam")
        throw std::invalid_argument(
            "calibrate: give victoria-park or mrclam (try acslam-cli calibrate "
            "victoria-park --help)");
    TCLAP::CmdLine cmd("acslam-cli calibrate " + kind +
                           ": the fits behind the import defaults, from the raw files (Markdown)",
                       ' ', "0.1.0");
    TCLAP::ValueArg<std::string> dir("", "dir", "folder of the raw dataset files", true, "", "DIR",
                                     cmd);
    TCLAP::ValueArg<std::string> robots("", "robots", "mrclam: robots pooled (default 1..5)", false,
                                        "1..5", "A..B", cmd);
    TCLAP::ValueArg<std::string> residuals(
        "", "residuals", "mrclam: also write every measurement's residual against Vicon (CSV)",
        false, "", "FILE", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 3, help)) return printHelp(help);
    if (kind == "victoria-park")
    {
        if (robots.isSet()) throw std::invalid_argument("--robots: only for calibrate mrclam");
        if (residuals.isSet())
            throw std::invalid_argument("--residuals: only for calibrate mrclam");
        VictoriaParkCalibrationOptions o;
        o.dir = dir.getValue();
        return [o](std::ostream& os) { os << toMarkdown(calibrateVictoriaPark(o)); };
    }
    MrclamCalibrationOptions o;
    o.dir = dir.getValue();
    o.robots = parseRobots(robots.getValue());
    return [o, csv = residuals.getValue()](std::ostream& os)
    {
        const MrclamCalibration c = calibrateMrclam(o);
        if (!csv.empty()) writeResiduals(c, csv);
        os << toMarkdown(c);
    };
}

}  // namespace acslam::cli
