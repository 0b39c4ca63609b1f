// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp.cpp
 * @brief Command-line parsing and dispatch of acslam-cli.
 */
#include <acslam/SlamApp.h>
#include <acslam/SlamRun.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>
#include <mrpt/system/filesystem.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "detail/errors.h"

namespace acslam
{
namespace
{
/** TCLAP output that turns a parse failure into an exception (one-line error). */
struct ThrowingOutput : public TCLAP::StdOutput
{
    void failure(TCLAP::CmdLineInterface&, TCLAP::ArgException& e) override
    {
        throw std::invalid_argument(e.argId() + ": " + e.error());
    }
};

std::string absolute(const std::string& path)
{
    if (path.empty() || path.front() == '/') return path;
    return mrpt::system::getcwd() + "/" + path;
}

std::string readTextFile(const std::string& path)
{
    if (!mrpt::system::fileExists(path)) throw std::runtime_error(path + ": no such file");
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

bool wantsHelp(int argc, const char* const* argv)
{
    for (int i = 1; i < argc; i++)
    {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") return true;
    }
    return false;
}
}  // namespace

SlamApp::SlamApp() : mrpt::system::COutputLogger("acslam") {}

std::string SlamApp::usage()
{
    return "acslam-cli: particle-filter landmark SLAM (FastSLAM 1.0/2.0, CESLAM, ACSLAM) on MRPT\n"
           "\n"
           "Usage:\n"
           "  acslam-cli run --ini FILE [--rawlog FILE] [--ground-truth FILE]\n"
           "                 [--algorithm FastSLAM1|FastSLAM2|CESLAM|ACSLAM] [--seed N] --out DIR\n"
           "      Replays a rawlog; writes trajectory.tum, landmarks.txt, steps.csv,\n"
           "      metrics.json and config.ini into DIR and prints the accuracy.\n"
           "  acslam-cli run --dump-defaults\n"
           "      Prints a commented INI with every option and its default.\n"
           "  acslam-cli COMMAND --help\n"
           "      Options of one command.\n";
}

void SlamApp::initialize(int argc, const char* const* argv)
{
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
        std::string(argv[1]) == "help")
    {
        command = "help";
        return;
    }
    command = argv[1];
    if (command != "run")
        throw std::invalid_argument("unknown command '" + command + "' (try acslam-cli --help)");

    TCLAP::CmdLine cmd("acslam-cli run: replay a rawlog with one SLAM algorithm", ' ', "0.1.0");
    ThrowingOutput output;
    cmd.setOutput(&output);
    TCLAP::ValueArg<std::string> ini("", "ini", "INI file (MRPT dialect)", false, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> rawlog("", "rawlog", "rawlog (overrides [SLAM_App] rawlog)", false,
                                        "", "FILE", cmd);
    TCLAP::ValueArg<std::string> gt("", "ground-truth",
                                    "robot-path ground truth (overrides [SLAM_App] ground_truth)",
                                    false, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> algorithm(
        "", "algorithm", "FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM (overrides [FastSLAM])", false,
        "", "NAME", cmd);
    TCLAP::ValueArg<std::string> seed("", "seed", "random seed (overrides [SLAM_App])", false, "",
                                      "N", cmd);
    TCLAP::ValueArg<std::string> out("", "out", "output directory", false, "", "DIR", cmd);
    TCLAP::SwitchArg dump("", "dump-defaults", "print a commented INI of every option", cmd);

    // TCLAP wants argv[0] then the command's arguments.
    std::vector<const char*> args{argv[0]};
    for (int i = 2; i < argc; i++) args.push_back(argv[i]);
    if (wantsHelp(argc, argv))
    {
        TCLAP::StdOutput().usage(cmd);
        command = "done";
        return;
    }
    cmd.parse(static_cast<int>(args.size()), args.data());

    dumpDefaults = dump.getValue();
    if (dumpDefaults) return;
    if (!ini.isSet()) throw std::invalid_argument("run: --ini FILE is required");
    if (!out.isSet()) throw std::invalid_argument("run: --out DIR is required");
    params.setContent(readTextFile(ini.getValue()));
    iniDir = mrpt::system::extractFileDirectory(absolute(ini.getValue()));
    if (iniDir.empty()) iniDir = ".";
    outDir = out.getValue();
    if (rawlog.isSet()) params.write("SLAM_App", "rawlog", absolute(rawlog.getValue()));
    if (gt.isSet()) params.write("SLAM_App", "ground_truth", absolute(gt.getValue()));
    if (algorithm.isSet()) params.write("FastSLAM", "algorithm", algorithm.getValue());
    if (seed.isSet()) params.write("SLAM_App", "random_seed", seed.getValue());
}

void SlamApp::run(std::ostream& out)
{
    if (command == "help")
    {
        out << usage();
        return;
    }
    if (command == "done") return;
    if (dumpDefaults)
    {
        mrpt::config::CConfigFileMemory ini;
        SlamConfig{}.saveToIni(ini);
        out << "# acslam-cli run: every option with its default.\n" << ini.getContent();
        return;
    }
    const SlamConfig cfg = SlamConfig::fromIni(params, iniDir);
    const SlamResult r = runSlam(cfg);
    writeRunOutputs(r, outDir);
    const std::string algo = mrpt::typemeta::TEnumType<Algorithm>::value2name(cfg.slam.algorithm);
    char buf[512];
    int n = std::snprintf(buf, sizeof(buf), "%s on %s (%zu steps, seed %u): ", algo.c_str(),
                          mrpt::system::extractFileName(cfg.run.rawlog).c_str(), r.steps.size(),
                          cfg.run.random_seed);
    if (r.groundTruth.empty())
        n += std::snprintf(buf + n, sizeof(buf) - n, "no ground truth, ");
    else
        n += std::snprintf(buf + n, sizeof(buf) - n,
                           "position RMSE %.4f m (odometry alone %.4f m), final error %.4f m, "
                           "yaw RMSE %.3f deg, ",
                           r.position_rmse_m, r.odometry_position_rmse_m, r.final_position_error_m,
                           r.yaw_rmse_deg);
    std::snprintf(buf + n, sizeof(buf) - n,
                  "%zu landmarks, mean particles %.1f, filter CPU %.3f s\n", r.landmarks.size(),
                  r.mean_particles, r.filter_cpu_s);
    out << buf << "outputs in " << outDir << "\n";
}

int cliMain(int argc, const char* const* argv, std::ostream& out, std::ostream& err)
{
    try
    {
        SlamApp app;
        app.initialize(argc, argv);
        app.run(out);
        return 0;
    }
    catch (const std::exception& e)
    {
        err << "acslam-cli: error: " << detail::innermostMessage(e) << "\n";
        return 1;
    }
}

}  // namespace acslam
