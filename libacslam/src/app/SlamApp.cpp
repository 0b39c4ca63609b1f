// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp.cpp
 * @brief Command-line parsing and dispatch of acslam-cli.
 */
#include <acslam/app/LiveView.h>
#include <acslam/app/ProgressLine.h>
#include <acslam/app/SlamApp.h>
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Floor.h>
#include <acslam/evaluation/Interrupt.h>
#include <acslam/evaluation/RunMap.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/evaluation/Soak.h>
#include <mrpt/3rdparty/tclap/CmdLine.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/system/filesystem.h>

#include <unistd.h>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "app/detail/cli.h"
#include "detail/errors.h"
#include "detail/ini.h"

namespace acslam
{
namespace
{
using namespace cli;

/** ACSLAM_LIVE_HOLD_S: how long [s] the live view shows the finished run instead of waiting for
 * a key (scripts, the tests); unset: wait. */
double liveHoldSeconds()
{
    const char* v = std::getenv("ACSLAM_LIVE_HOLD_S");
    if (!v || !*v) return -1;
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    if (*end != '\0' || !(s >= 0) || !std::isfinite(s))
        throw std::invalid_argument(std::string("ACSLAM_LIVE_HOLD_S=") + v +
                                    ": not a number of seconds >= 0");
    return s;
}

std::string summaryLine(const SlamConfig& cfg, const SlamResult& r)
{
    const std::string algo = cfg.methodName();
    char buf[512];
    int n = std::snprintf(buf, sizeof(buf), "%s on %s (%zu steps, seed %u): ", algo.c_str(),
                          mrpt::system::extractFileName(cfg.run.rawlog).c_str(), r.steps.size(),
                          cfg.run.random_seed);
    if (r.groundTruth.empty())
        n += std::snprintf(buf + n, sizeof(buf) - n, "no ground truth, ");
    else
    {
        n += std::snprintf(buf + n, sizeof(buf) - n,
                           "position RMSE %.4f m (odometry alone %.4f m), final error %.4f m, ",
                           r.position_rmse_m, r.odometry_position_rmse_m, r.final_position_error_m);
        if (std::isfinite(r.yaw_rmse_deg))
            n += std::snprintf(buf + n, sizeof(buf) - n, "yaw RMSE %.3f deg, ", r.yaw_rmse_deg);
    }
    if (!r.groundTruth.empty() && (r.evaluated_steps < r.steps.size() ||
                                   cfg.run.ground_truth_alignment != GroundTruthAlignment::None))
        n +=
            std::snprintf(buf + n, sizeof(buf) - n, "(%zu of %zu steps with truth, alignment %s), ",
                          r.evaluated_steps, r.steps.size(),
                          mrpt::typemeta::TEnumType<GroundTruthAlignment>::value2name(
                              cfg.run.ground_truth_alignment)
                              .c_str());
    if (r.invalid_measurements > 0)
        n += std::snprintf(buf + n, sizeof(buf) - n, "%zu invalid measurements skipped, ",
                           r.invalid_measurements);
    if (r.underflow_steps > 0)
        n += std::snprintf(buf + n, sizeof(buf) - n,
                           "%zu steps with every likelihood underflowed, ", r.underflow_steps);
    if (r.outlier_measurements > 0)
        n += std::snprintf(buf + n, sizeof(buf) - n,
                           "%.1f outlier measurements not applied (per particle), ",
                           r.outlier_measurements);
    std::snprintf(buf + n, sizeof(buf) - n,
                  "%zu landmarks, mean particles %.1f, filter CPU %.3f s\n", r.landmarks.size(),
                  r.mean_particles, r.filter_cpu_s);
    return buf;
}

/** The INI of `acslam-cli run`: --ini's file (or, without it, the defaults: as MRPT's apps, the
 * rawlog brings the sensor and motion models), with the keys the other options override. */
IniFile runIni(TCLAP::ValueArg<std::string>& ini, TCLAP::ValueArg<std::string>& rawlog,
               TCLAP::ValueArg<std::string>& gt, TCLAP::ValueArg<std::string>& gtLandmarks,
               TCLAP::ValueArg<std::string>& algorithm, TCLAP::ValueArg<std::string>& seed,
               TCLAP::MultiArg<std::string>& set)
{
    IniFile f;
    if (ini.isSet())
        f = loadIni(ini.getValue());
    else
        f.dir = mrpt::system::getcwd();
    if (rawlog.isSet()) f.content.write("SLAM_App", "rawlog", absolute(rawlog.getValue()));
    if (gt.isSet()) f.content.write("SLAM_App", "ground_truth", absolute(gt.getValue()));
    if (gtLandmarks.isSet())
        f.content.write("SLAM_App", "ground_truth_landmarks", absolute(gtLandmarks.getValue()));
    if (algorithm.isSet() &&
        (algorithm.getValue() == "MRPT_EKF" || algorithm.getValue() == "MRPT_RBPF" ||
         algorithm.getValue() == "FLOOR"))
        f.content.write("SLAM_App", "method", algorithm.getValue());
    else if (algorithm.isSet())
    {
        f.content.write("SLAM_App", "method", "FastSLAM");
        f.content.write("FastSLAM", "algorithm", algorithm.getValue());
    }
    if (const auto s = parseSeed(seed)) f.content.write("SLAM_App", "random_seed", *s);
    for (const std::string& item : set.getValue())
    {
        std::array<std::string, 3> setting;
        if (!detail::parseSetting(item, setting))
            throw std::invalid_argument("--set '" + item +
                                        "': expected 'Section.key value', e.g. "
                                        "'FastSLAM.algorithm FastSLAM2'");
        f.content.write(setting[0], setting[1], setting[2]);
    }
    return f;
}

/** The live view's options from --live, --live-every and --live-pace, or none without --live. */
std::optional<LiveViewOptions> runLiveOptions(const SlamConfig& cfg, TCLAP::SwitchArg& live,
                                              TCLAP::ValueArg<std::string>& liveEvery,
                                              TCLAP::ValueArg<std::string>& livePace)
{
    std::optional<LiveViewOptions> liveOptions;
    if (liveEvery.isSet() && !live.isSet())
        throw std::invalid_argument("--live-every: needs --live");
    if (livePace.isSet() && !live.isSet()) throw std::invalid_argument("--live-pace: needs --live");
    if (live.isSet())
    {
        if (cfg.run.method != Method::FastSLAM)
            throw std::invalid_argument(
                "--live: draws acslam's filters (FastSLAM1, FastSLAM2, CESLAM, ACSLAM), not " +
                cfg.methodName() + ", which reports no state while it runs");
        LiveViewOptions lo;
        if (liveEvery.isSet()) lo.every = parseCount("--live-every", liveEvery.getValue());
        if (livePace.isSet()) lo.pace = parseSeconds("--live-pace", livePace.getValue());
        lo.holdSeconds = liveHoldSeconds();
        LiveView::requireDisplay();  // before anything runs
        liveOptions = lo;
    }
    return liveOptions;
}

/** The run itself: replays cfg's rawlog (in a live view with `liveOptions`), writes the outputs
 * into outDir and prints the summary line. */
std::function<void(std::ostream&)> runCommand(const SlamConfig& cfg,
                                              const std::optional<LiveViewOptions>& liveOptions,
                                              const std::string& outDir)
{
    return [cfg, liveOptions, outDir](std::ostream& o)
    {
        // SIGINT / SIGTERM: the step under way ends the run, whose outputs are written.
        installInterruptHandlers();
        const RunInputs in = loadRunInputs(cfg);
        std::unique_ptr<LiveView> view;
        if (liveOptions) view = std::make_unique<LiveView>(in, mapTitle(cfg, in), *liveOptions);
        // A progress line on a terminal once the run takes over a second, nothing otherwise.
        ProgressLine progress(std::cerr, isatty(fileno(stderr)) != 0);
        const SlamResult r = runSlam(
            cfg, in,
            [&](size_t done, size_t total)
            {
                progress.update(done, total);
                return !interruptRequested();
            },
            view ? view->viewer() : StepViewer{});
        progress.finish();
        writeRunOutputs(r, outDir);
        writeRunMap(r, in, outDir);
        o << summaryLine(cfg, r) << "outputs in " << outDir << "\n" << std::flush;
        const bool closed = view && view->closed();
        if (view && !closed && !interruptRequested())
        {
            if (liveOptions->holdSeconds < 0)
                std::cerr << "live view: press a key in its window, close it, or Ctrl-C here, to "
                             "exit\n";
            view->showResult(r);
        }
        view.reset();
        if (!r.complete)
            throw Interrupted(
                (closed ? std::string("live view window closed") : signalName(interruptSignal())) +
                    " after step " + std::to_string(r.steps.size()) + " of " +
                    std::to_string(in.rawlog.steps.size()) + ": the outputs so far are in " +
                    outDir + " (metrics.json: \"complete\": false)",
                closed ? SIGINT : interruptSignal());
    };
}

std::function<void(std::ostream&)> parseRun(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd("acslam-cli run: replay a rawlog with one SLAM algorithm", ' ', "0.1.0");
    TCLAP::ValueArg<std::string> ini(
        "", "ini",
        "INI file (MRPT dialect); without it every option keeps its default (ACSLAM, models "
        "from the rawlog) and --rawlog is required",
        false, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> rawlog("", "rawlog", "rawlog (overrides [SLAM_App] rawlog)", false,
                                        "", "FILE", cmd);
    TCLAP::ValueArg<std::string> gt("", "ground-truth",
                                    "robot-path ground truth (overrides [SLAM_App] ground_truth)",
                                    false, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> gtLandmarks(
        "", "ground-truth-landmarks",
        "true landmarks, x y z type 0 0 ID (overrides [SLAM_App] ground_truth_landmarks)", false,
        "", "FILE", cmd);
    TCLAP::ValueArg<std::string> algorithm(
        "", "algorithm",
        "FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM (overrides [FastSLAM]) | MRPT_EKF (MRPT's "
        "EKF-SLAM, [MRPT_EKF]) | MRPT_RBPF (MRPT's grid-map RBPF on the laser, [MRPT_RBPF]) | "
        "FLOOR (the "
        "smoother with the rawlog's true landmark IDs)",
        false, "", "NAME", cmd);
    TCLAP::ValueArg<std::string> seed("", "seed", "random seed (overrides [SLAM_App])", false, "",
                                      "N", cmd);
    TCLAP::ValueArg<std::string> out("", "out", "output directory", false, "", "DIR", cmd);
    TCLAP::MultiArg<std::string> set(
        "", "set", "'Section.key value': sets one INI key over the file (repeatable)", false,
        "SETTING", cmd);
    TCLAP::SwitchArg dump("", "dump-defaults", "print a commented INI of every option", cmd);
    TCLAP::SwitchArg live("", "live",
                          "show the run in an MRPT 3D window while it runs (space: pause; "
                          "closing the window stops the run, outputs kept); needs a display",
                          cmd);
    TCLAP::ValueArg<std::string> liveEvery(
        "", "live-every",
        "with --live, redraw every N steps (default 1; a redraw the window cannot take yet is "
        "skipped: drawing never holds the run up)",
        false, "", "N", cmd);
    TCLAP::ValueArg<std::string> livePace(
        "", "live-pace",
        "with --live, each step takes at least this long, wall clock (e.g. 0.05, to follow a "
        "short run step by step; default 0: full speed)",
        false, "", "SECONDS", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);

    if (dump.getValue())
        return [](std::ostream& o)
        {
            mrpt::config::CConfigFileMemory ini;
            SlamConfig{}.saveToIni(ini);
            o << "# acslam-cli run: every option with its default.\n" << ini.getContent();
        };
    if (!ini.isSet() && !rawlog.isSet())
        throw std::invalid_argument("run: give --rawlog FILE, --ini FILE or both (try --help)");
    if (!out.isSet()) throw std::invalid_argument("run: --out DIR is required");
    const IniFile f = runIni(ini, rawlog, gt, gtLandmarks, algorithm, seed, set);
    const SlamConfig cfg = SlamConfig::fromIni(f.content, f.dir);
    return runCommand(cfg, runLiveOptions(cfg, live, liveEvery, livePace), out.getValue());
}

/** An enum option's value by name, or a one-line error listing the names. */
template <typename E>
E enumArg(const std::string& option, const std::string& value, const std::string& names)
{
    E e{};
    if (!mrpt::typemeta::TEnumType<E>::getBimap().inverse(value, e))
        throw std::invalid_argument(option + " " + value + ": not one of " + names);
    return e;
}

std::function<void(std::ostream&)> parseFloor(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd(
        "acslam-cli floor: the smoother over the whole rawlog given its true associations "
        "(landmark IDs), evaluated as a run",
        ' ', "0.1.0");
    TCLAP::ValueArg<std::string> ini("", "ini",
                                     "INI naming rawlog and ground truth ([SLAM_App]) "
                                     "and the motion and sensor options ([FastSLAM])",
                                     true, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> rawlog("", "rawlog", "rawlog (overrides the INI's)", false, "",
                                        "FILE", cmd);
    TCLAP::ValueArg<std::string> gt("", "ground-truth", "ground truth (overrides the INI's)", false,
                                    "", "FILE", cmd);
    TCLAP::ValueArg<std::string> gtLandmarks("", "ground-truth-landmarks", "true landmarks", false,
                                             "", "FILE", cmd);
    TCLAP::MultiArg<std::string> set("", "set", "an INI key, 'Section.key value' (repeatable)",
                                     false, "SETTING", cmd);
    TCLAP::ValueArg<std::string> loss("", "loss",
                                      "range-bearing loss: Huber (default), Cauchy, "
                                      "None",
                                      false, "Huber", "NAME", cmd);
    TCLAP::ValueArg<double> scale("", "loss-scale", "the loss's scale [sigma] (default 3)", false,
                                  3.0, "X", cmd);
    TCLAP::ValueArg<std::string> solver("", "solver",
                                        "SPARSE_NORMAL_CHOLESKY (default) or "
                                        "SPARSE_SCHUR (landmarks eliminated first)",
                                        false, "SPARSE_NORMAL_CHOLESKY", "NAME", cmd);
    TCLAP::ValueArg<int> iterations("", "max-iterations", "per solve (default 100)", false, 100,
                                    "N", cmd);
    TCLAP::ValueArg<std::string> starts("", "start",
                                        "both (default: the lower final cost wins), "
                                        "dead-reckoning, prefixes",
                                        false, "both", "NAME", cmd);
    TCLAP::ValueArg<size_t> prefixes("", "prefixes",
                                     "growing prefixes: the rawlog in N parts, "
                                     "one solve per part (default 10)",
                                     false, 10, "N", cmd);
    TCLAP::SwitchArg covariances("", "covariances",
                                 "landmark marginals (ceres::Covariance) into "
                                 "landmarks_floor.txt",
                                 cmd);
    TCLAP::ValueArg<std::string> out("", "out",
                                     "writes trajectory_floor.tum, "
                                     "landmarks_floor.txt and metrics.json here",
                                     false, "", "DIR", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);
    TCLAP::ValueArg<std::string> none("", "none", "", false, "", "");  // no algorithm, no seed
    const IniFile f = runIni(ini, rawlog, gt, gtLandmarks, none, none, set);
    const SlamConfig cfg = SlamConfig::fromIni(f.content, f.dir);
    FloorOptions o;
    o.smoother.loss = enumArg<RobustLoss>("--loss", loss.getValue(), "Huber, Cauchy, None");
    o.smoother.loss_scale = scale.getValue();
    o.smoother.linear_solver = enumArg<SmootherLinearSolver>(
        "--solver", solver.getValue(), "SPARSE_NORMAL_CHOLESKY, SPARSE_SCHUR");
    o.smoother.max_iterations = iterations.getValue();
    o.smoother.landmark_covariances = covariances.getValue();
    o.starts =
        enumArg<FloorStartKind>("--start", starts.getValue(), "both, dead-reckoning, prefixes");
    o.prefixes = prefixes.getValue();
    o.validate();
    return [cfg, o, dir = out.getValue()](std::ostream& os)
    {
        const FloorResult r = runFloor(cfg, loadRunInputs(cfg), o);
        os << floorSummary(r);
        if (!dir.empty()) writeFloorOutputs(r, dir);
    };
}

std::function<void(std::ostream&)> parseSoak(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd("acslam-cli soak: a long simulated run that keeps nothing, printing memory",
                       ' ', "0.1.0");
    TCLAP::ValueArg<std::string> ini(
        "", "ini", "INI with [Simulator] (a closed path) and the filter's sections", true, "",
        "FILE", cmd);
    TCLAP::ValueArg<size_t> steps("", "steps", "steps to run (default 1000000)", false, 1000000,
                                  "N", cmd);
    TCLAP::ValueArg<size_t> every("", "report-every", "steps between reports (default 100000)",
                                  false, 100000, "N", cmd);
    TCLAP::ValueArg<std::string> seed("", "seed", "seed of the simulation and the filter", false,
                                      "", "N", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);
    const IniFile f = loadIni(ini.getValue());
    const auto s = parseSeed(seed);
    return [text = f.content.getContent(), dir = f.dir, s, n = steps.getValue(),
            k = every.getValue()](std::ostream& o)
    {
        const mrpt::config::CConfigFileMemory content(text);
        o << "step,resident_mib,landmarks,particles,pruned,invalid,underflow_steps,"
             "window_rmse_m,window_cpu_s\n";
        double first = 0, worst = 0;
        runSoak(content, dir, n, k, s,
                [&](const SoakReport& r)
                {
                    char line[256];
                    std::snprintf(line, sizeof(line), "%zu,%.1f,%zu,%zu,%zu,%zu,%zu,%.3f,%.2f\n",
                                  r.step, r.resident_mib, r.landmarks, r.particles, r.pruned,
                                  r.invalid, r.underflow_steps, r.window_rmse_m, r.window_cpu_s);
                    o << line << std::flush;
                    if (first == 0) first = r.resident_mib;
                    worst = std::max(worst, r.resident_mib);
                });
        char line[160];
        std::snprintf(line, sizeof(line),
                      "resident memory: %.1f MiB at the first report, at most %.1f MiB after it "
                      "(%+.1f %%)\n",
                      first, worst, 100 * (worst - first) / first);
        o << line;
    };
}

std::function<void(std::ostream&)> parseCompare(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd("acslam-cli compare: every method on every dataset and seed", ' ', "0.1.0");
    TCLAP::ValueArg<std::string> ini("", "ini", "comparison INI ([Compare] and dataset sections)",
                                     true, "", "FILE", cmd);
    TCLAP::ValueArg<std::string> seeds("", "seeds", "seeds A..B (overrides [Compare] seeds)", false,
                                       "", "A..B", cmd);
    TCLAP::ValueArg<std::string> shard(
        "", "shard", "run only shard K of N (jobs i with i mod N = K-1)", false, "1/1", "K/N", cmd);
    TCLAP::ValueArg<std::string> out("", "out", "output directory", true, "", "DIR", cmd);
    TCLAP::SwitchArg restart(
        "", "restart",
        "start afresh: without it, the (dataset, seed) jobs already complete in DIR from the "
        "same comparison are kept (an interrupted compare resumes)",
        cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);
    IniFile f = loadIni(ini.getValue());
    if (seeds.isSet()) f.content.write("Compare", "seeds", seeds.getValue());
    const CompareOptions opts = CompareOptions::fromIni(f.content, f.dir);
    const Shard sh = Shard::parse(shard.getValue());
    return [opts, sh, dir = out.getValue(), resume = !restart.getValue()](std::ostream& o)
    {
        installInterruptHandlers();  // SIGINT / SIGTERM: the job under way is dropped
        o << runComparison(opts, sh, dir, std::cerr, isatty(fileno(stderr)) != 0, resume)
          << "tables and figures in " << dir << "\n";
    };
}

std::function<void(std::ostream&)> parseMerge(int argc, const char* const* argv)
{
    TCLAP::CmdLine cmd("acslam-cli merge: tables and figures of several compare shards", ' ',
                       "0.1.0");
    TCLAP::ValueArg<std::string> out("", "out", "output directory", true, "", "DIR", cmd);
    TCLAP::ValueArg<std::string> reference("", "reference",
                                           "method of the ratio columns (default: the shards')",
                                           false, "", "METHOD", cmd);
    TCLAP::UnlabeledMultiArg<std::string> dirs("dirs", "compare output folders (shards)", true,
                                               "DIR", cmd);
    std::string help;
    if (!parseCommand(cmd, argc, argv, 2, help)) return printHelp(help);
    std::string ref = reference.getValue();
    if (ref.empty())
    {
        std::ifstream f(dirs.getValue().front() + "/reference.txt");
        if (!(f >> ref)) ref = "FastSLAM2";
    }
    return [inputs = dirs.getValue(), ref, dir = out.getValue()](std::ostream& o)
    { o << renderReport(inputs, dir, ref) << "tables and figures in " << dir << "\n"; };
}
}  // namespace

SlamApp::SlamApp() : mrpt::system::COutputLogger("acslam") {}

std::string SlamApp::usage()
{
    return "acslam-cli: particle-filter landmark SLAM (FastSLAM 1.0/2.0, CESLAM, ACSLAM) on MRPT\n"
           "\n"
           "Usage:\n"
           "  acslam-cli run [--ini FILE] [--rawlog FILE] [--ground-truth FILE]\n"
           "                 [--ground-truth-landmarks FILE]\n"
           "                 [--algorithm FastSLAM1|...|ACSLAM|MRPT_EKF|MRPT_RBPF|FLOOR]\n"
           "                 [--seed N] [--set 'Section.key value']...\n"
           "                 [--live [--live-every N] [--live-pace SECONDS]]\n"
           "                 --out DIR\n"
           "      Replays a rawlog (without --ini: the defaults, ACSLAM, the rawlog's sensor\n"
           "      and motion models); writes trajectory.tum, landmarks.txt, steps.csv,\n"
           "      metrics.json, config.ini, map.png and map.3Dscene (SceneViewer3D) into DIR\n"
           "      and prints the accuracy. On a terminal, a run over a second long shows a\n"
           "      progress line with its ETA on stderr. --live [--live-every N] shows the run\n"
           "      in an MRPT 3D window (space pauses; closing it stops the run).\n"
           "  acslam-cli run --dump-defaults\n"
           "      Prints a commented INI with every option and its default.\n"
           "  acslam-cli simulate --ini FILE --out PREFIX [--seed N]\n"
           "      Simulates [Simulator] of FILE: PREFIX.rawlog, PREFIX.ini and ground truth.\n"
           "  acslam-cli import victoria-park --dir DIR --out PREFIX\n"
           "  acslam-cli import mrclam --dir DIR [--robot N] [--hide-ids] --out PREFIX\n"
           "      Converts a raw dataset (../shared/datasets) to PREFIX.rawlog + ground truth.\n"
           "  acslam-cli calibrate victoria-park --dir DIR\n"
           "  acslam-cli calibrate mrclam --dir DIR [--robots 1..5] [--residuals FILE]\n"
           "      Reproduces the import defaults that came from fits of the raw data (Markdown).\n"
           "  acslam-cli compare --ini FILE [--seeds A..B] [--shard K/N] [--restart] --out DIR\n"
           "      Every method of FILE on every dataset and seed: tables and figures in DIR.\n"
           "      Jobs already complete in DIR (same comparison) are kept: rerun to resume.\n"
           "  acslam-cli merge DIR1 DIR2 ... --out DIR\n"
           "      The tables and figures of several compare shards together.\n"
           "  acslam-cli soak --ini FILE [--steps N] [--report-every N] [--seed N]\n"
           "      A long simulated run that keeps nothing; prints memory and map size (CSV).\n"
           "  acslam-cli floor --ini FILE [--solver NAME] [--start NAME] [--out DIR]\n"
           "      The smoother over the whole rawlog with its true landmark IDs: the best\n"
           "      path and map the data allows, its RMSE, and the whitened errors at the truth.\n"
           "  acslam-cli COMMAND --help\n"
           "      Options of one command.\n"
           "\n"
           "SIGINT or SIGTERM (once) stops run after its current step, writing the outputs so\n"
           "far, and compare after its current run, keeping the jobs complete; either then exits\n"
           "with 128 + the signal (130, 143). A second signal ends the process at once.\n";
}

void SlamApp::initialize(int argc, const char* const* argv)
{
    const std::string command = argc < 2 ? "help" : argv[1];
    m_job = {};
    if (command == "help" || command == "--help" || command == "-h")
        m_job = [](std::ostream& o) { o << usage(); };
    else if (command == "run")
        m_job = parseRun(argc, argv);
    else if (command == "simulate")
        m_job = parseSimulate(argc, argv);
    else if (command == "import")
        m_job = parseImport(argc, argv);
    else if (command == "calibrate")
        m_job = parseCalibrate(argc, argv);
    else if (command == "compare")
        m_job = parseCompare(argc, argv);
    else if (command == "soak")
        m_job = parseSoak(argc, argv);
    else if (command == "merge")
        m_job = parseMerge(argc, argv);
    else if (command == "floor")
        m_job = parseFloor(argc, argv);
    else
        throw std::invalid_argument("unknown command '" + command + "' (try acslam-cli --help)");
}

void SlamApp::run(std::ostream& out)
{
    if (m_job) m_job(out);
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
    catch (const Interrupted& e)
    {
        err << "acslam-cli: interrupted: " << e.what() << "\n";
        return e.exitCode();
    }
    catch (const std::exception& e)
    {
        err << "acslam-cli: error: " << detail::innermostMessage(e) << "\n";
        return 1;
    }
}

}  // namespace acslam
