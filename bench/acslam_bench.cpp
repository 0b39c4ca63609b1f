// SPDX-License-Identifier: BSD-3-Clause
/** @file acslam_bench.cpp
 * @brief Benchmark of the FastSLAM family (not a test: timings depend on the machine and its
 * load). Prints Markdown tables:
 *  - scaling: filter CPU per step against the particle count M and the map size N, in
 *    simulated view-limited worlds (about 20 landmarks in view whatever N);
 *  - datasets: whole-run filter CPU of each algorithm at 20 particles on kf-slam_demo,
 *    long-loop and Victoria Park, and MRPT's EKF-SLAM per step;
 *  - paper: ACSLAM's time over FastSLAM 2.0's at equal particle counts on paper-world.
 *
 * Usage: acslam_bench [--part scaling|datasets|paper|all] [--M 10,20,100,1000]
 *                     [--N 100,1000,10000] [--repeat 3] [--quick]
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/SlamRun.h>
#include <acslam/filter/FastSlamPdf.h>
#include <acslam/filter/SharedLandmarkMap.h>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/obs/CObservationBearingRange.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace acslam;
using mrpt::bayes::CParticleFilter;

namespace
{
/** CPU time consumed by this thread [s] (as libacslam/src/detail/cpu_time.h). */
double threadCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<size_t> parseList(const std::string& s)
{
    std::vector<size_t> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(std::stoul(item));
    return out;
}

std::string name(Algorithm a)
{
    return mrpt::typemeta::TEnumType<Algorithm>::value2name(a);
}

// ---------------------------------------------------------------------------------------------
// (a) Scaling

constexpr double kMaxRange = 10.0;  //!< [m], 180 deg field of view
constexpr double kInView = 20.0;    //!< landmarks in view on average

/** A square world whose area grows with N so that about kInView landmarks are in view, the
 * robot driving twice around an 8 m square about the centre. */
Simulator scalingWorld(size_t N)
{
    const double density = kInView / (0.5 * M_PI * kMaxRange * kMaxRange);  // [1/m^2]
    const double half = std::max(0.5 * std::sqrt(N / density), 12.0);
    SimulatorOptions o;
    o.world_min_x = o.world_min_y = -half - 1;
    o.world_max_x = o.world_max_y = half + 1;
    o.boundary_walls = false;
    o.landmark_boxes = {{-half, -half, half, half, static_cast<unsigned>(N)}};
    o.world_seed = 1;
    for (int loop = 0; loop < 2; loop++)
        for (int side = 0; side < 4; side++)
        {
            o.commands.push_back({false, 1.0, 8});
            o.commands.push_back({true, mrpt::DEG2RAD(15.0), 6});
        }
    o.max_range = kMaxRange;
    o.min_range = 0.1;
    o.field_of_view = M_PI;
    o.std_range = 0.1;
    o.std_bearing = mrpt::DEG2RAD(1.0);
    o.occlusion_by_walls = false;
    o.hide_landmark_ids = true;
    o.laser = false;
    o.random_seed = 1;
    return Simulator(o);
}

/** The true landmarks as a map (covariance (5 cm)^2 I), in the order a robot would have met
 * them (Z order of 5 m cells), so that landmarks near each other share chunks as in a map
 * built by the filter. */
SharedLandmarkMap prebuiltMap(const std::vector<Vector2>& truth)
{
    const auto zOrder = [](const Vector2& p)
    {
        const auto cx = static_cast<uint32_t>(std::floor(p[0] / 5.0) + 32768);
        const auto cy = static_cast<uint32_t>(std::floor(p[1] / 5.0) + 32768);
        uint64_t z = 0;
        for (int b = 0; b < 16; b++)
            z |= (uint64_t((cx >> b) & 1) << (2 * b)) | (uint64_t((cy >> b) & 1) << (2 * b + 1));
        return z;
    };
    std::vector<Vector2> sorted = truth;
    std::sort(sorted.begin(), sorted.end(),
              [&](const Vector2& a, const Vector2& b) { return zOrder(a) < zOrder(b); });
    SharedLandmarkMap map;
    map.setCellSize(kMaxRange / 8);  // FastSlamPdf's rule: no re-filing on the first step
    for (const Vector2& p : sorted)
    {
        Landmark lm;
        lm.mean = p;
        lm.cov = Matrix2::Identity() * 0.05 * 0.05;
        map.push_back(lm);
    }
    return map;
}

struct ScalingResult
{
    double msPerStep = 0;
    double measurementsPerStep = 0;
};

ScalingResult runScaling(Algorithm a, size_t M, const Dataset& d, const SharedLandmarkMap& map)
{
    FastSlamPdf pdf(M);
    pdf.options.algorithm = a;
    pdf.options.min_particles = pdf.options.max_particles = static_cast<unsigned>(M);
    pdf.setSeed(1);
    for (auto& p : pdf.m_particles) p.d.landmarks = map;  // shared chunks
    CParticleFilter pf;
    pf.m_options.adaptiveSampleSize = true;
    pf.m_options.sampleSize = M;
    pf.m_options.BETA = 0.5;
    pf.m_options.resamplingMethod = CParticleFilter::prSystematic;
    pf.m_options.PF_algorithm = CParticleFilter::pfStandardProposal;
    pf.setMinLoggingLevel(mrpt::system::LVL_ERROR);
    const size_t warmup = 5;
    double cpu = 0, measurements = 0;
    for (size_t k = 0; k < d.steps.size(); k++)
    {
        const double t0 = threadCpuSeconds();
        pf.executeOn(pdf, d.steps[k].action.get(), d.steps[k].frame.get());
        const double dt = threadCpuSeconds() - t0;
        if (k < warmup) continue;
        cpu += dt;
        for (const auto& o : *d.steps[k].frame)
            if (const auto* br = dynamic_cast<const mrpt::obs::CObservationBearingRange*>(o.get()))
                measurements += br->sensedData.size();
    }
    const double n = static_cast<double>(d.steps.size() - warmup);
    return {1e3 * cpu / n, measurements / n};
}

void partScaling(const std::vector<size_t>& Ms, const std::vector<size_t>& Ns, size_t repeat)
{
    std::cout << "## (a) Filter CPU per step [ms] against particles M and landmarks N\n\n"
              << "Simulated square worlds with N uniform landmarks, area growing with N so that "
                 "about 20 are in view (10 m, 180 deg); every particle starts with the true map "
                 "(covariance (5 cm)^2 I, shared copy-on-write); 2 loops of an 8 m square, 112 "
                 "steps, the first 5 not timed; min of "
              << repeat << " runs; thread CPU time.\n\n";
    std::vector<Dataset> data;
    std::vector<SharedLandmarkMap> maps;
    std::vector<double> inView;
    for (size_t N : Ns)
    {
        const Simulator sim = scalingWorld(N);
        data.push_back(sim.run());
        maps.push_back(prebuiltMap(sim.landmarks()));
    }
    const auto i1000 = std::find(Ns.begin(), Ns.end(), 1000) - Ns.begin();
    const auto i10000 = std::find(Ns.begin(), Ns.end(), 10000) - Ns.begin();
    const bool ratio = i1000 < long(Ns.size()) && i10000 < long(Ns.size());
    for (Algorithm a : {Algorithm::ACSLAM, Algorithm::FastSLAM2})
    {
        std::cout << "### " << name(a)
                  << (a == Algorithm::ACSLAM ? " (min_particles = max_particles = M)" : "")
                  << "\n\n| M \\ N |";
        for (size_t N : Ns) std::cout << " " << N << " |";
        if (ratio) std::cout << " N=10000 / N=1000 |";
        std::cout << "\n|---|";
        for (size_t i = 0; i < Ns.size() + (ratio ? 1 : 0); i++) std::cout << "---|";
        std::cout << "\n";
        std::vector<double> measured(Ns.size(), 0);
        for (size_t M : Ms)
        {
            std::vector<double> ms(Ns.size(), std::numeric_limits<double>::infinity());
            for (size_t j = 0; j < Ns.size(); j++)
                for (size_t r = 0; r < repeat; r++)
                {
                    const ScalingResult s = runScaling(a, M, data[j], maps[j]);
                    ms[j] = std::min(ms[j], s.msPerStep);
                    measured[j] = s.measurementsPerStep;
                }
            std::cout << "| " << M << " |";
            char buf[64];
            for (double v : ms)
            {
                std::snprintf(buf, sizeof(buf), " %.3f |", v);
                std::cout << buf;
            }
            if (ratio)
            {
                std::snprintf(buf, sizeof(buf), " %.2f |", ms[i10000] / ms[i1000]);
                std::cout << buf;
            }
            std::cout << "\n" << std::flush;
        }
        std::cout << "\nMeasurements per step:";
        for (size_t j = 0; j < Ns.size(); j++) std::cout << " N=" << Ns[j] << ": " << measured[j];
        std::cout << "\n\n";
    }
}

// ---------------------------------------------------------------------------------------------
// (b) Datasets, (c) paper-world

SlamConfig configFromIni(const std::string& ini)
{
    return SlamConfig::fromIni(mrpt::config::CConfigFile(ini),
                               mrpt::system::extractFileDirectory(ini));
}

/** Least filter CPU [s] of `repeat` runs. */
double filterCpu(const SlamConfig& c, const RunInputs& in, size_t repeat)
{
    double best = std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < repeat; r++) best = std::min(best, runSlam(c, in).filter_cpu_s);
    return best;
}

void partDatasets(size_t repeat)
{
    const std::string src = ACSLAM_SOURCE_DIR;
    struct Entry
    {
        const char* name;
        std::string ini;
        bool ekf;
    };
    const std::vector<Entry> sets{{"kf-slam_demo", src + "/ini/ACSLAM-kf-slam-demo.ini", true},
                                  {"long-loop", src + "/ini/long-loop.ini", true},
                                  {"victoria-park", src + "/ini/victoria-park.ini", false}};
    std::cout << "## (b) Whole-run filter CPU [s] at 20 particles (ACSLAM: 10..20), seed 1, min "
                 "of "
              << repeat << " runs\n\n"
              << "| dataset | steps | FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM | MRPT EKF-SLAM "
                 "(ms/step) |\n|---|---|---|---|---|---|---|\n";
    for (const Entry& e : sets)
    {
        SlamConfig cfg = configFromIni(e.ini);
        if (!mrpt::system::fileExists(cfg.run.rawlog))
        {
            std::cout << "| " << e.name << " | skipped: " << cfg.run.rawlog
                      << " not found (acslam-cli import victoria-park) | | | | | |\n";
            continue;
        }
        const RunInputs in = loadRunInputs(cfg);
        std::cout << "| " << e.name << " | " << in.rawlog.steps.size() << " |" << std::flush;
        char buf[96];
        for (const Algorithm a : kAllAlgorithms)
        {
            SlamConfig c = cfg;
            c.slam.algorithm = a;
            c.pf.sampleSize = 20;
            c.run.random_seed = 1;
            std::snprintf(buf, sizeof(buf), " %.3f |", filterCpu(c, in, repeat));
            std::cout << buf << std::flush;
        }
        if (e.ekf)
        {
            SlamConfig c = cfg;
            c.run.method = Method::MRPT_EKF;
            const double s = filterCpu(c, in, repeat);
            std::snprintf(buf, sizeof(buf), " %.3f (%.3f) |", s,
                          1e3 * s / static_cast<double>(in.rawlog.steps.size()));
            std::cout << buf;
        }
        else
            std::cout << " skipped (> 15 min) |";
        std::cout << "\n" << std::flush;
    }
    std::cout << "\n";
}

void partPaper(size_t repeat)
{
    const std::string ini = std::string(ACSLAM_SOURCE_DIR) + "/ini/paper-world.ini";
    SlamConfig cfg = configFromIni(ini);
    const RunInputs in = loadRunInputs(cfg);
    std::cout << "## (c) ACSLAM over FastSLAM 2.0 on paper-world (" << in.rawlog.steps.size()
              << " steps), equal particle counts, seed 1, min of " << repeat
              << " runs\n\n| particles | FastSLAM2 [s] | ACSLAM [s] | ACSLAM / FastSLAM2 "
                 "|\n|---|---|---|---|\n";
    char buf[128];
    for (unsigned M : {10u, 20u, 50u, 100u})
    {
        SlamConfig f = cfg, a = cfg;
        f.slam.algorithm = Algorithm::FastSLAM2;
        f.pf.sampleSize = M;
        a.slam.algorithm = Algorithm::ACSLAM;
        a.pf.sampleSize = M;
        a.slam.min_particles = a.slam.max_particles = M;
        const double tf = filterCpu(f, in, repeat), ta = filterCpu(a, in, repeat);
        std::snprintf(buf, sizeof(buf), "| %u | %.4f | %.4f | %.2f |\n", M, tf, ta, ta / tf);
        std::cout << buf << std::flush;
    }
    {
        SlamConfig f = cfg, a = cfg;  // as the paper runs them: ACSLAM picks 10..20
        f.slam.algorithm = Algorithm::FastSLAM2;
        f.pf.sampleSize = 20;
        const double tf = filterCpu(f, in, repeat), ta = filterCpu(a, in, repeat);
        std::snprintf(buf, sizeof(buf), "| 20 (ACSLAM adaptive 10..20) | %.4f | %.4f | %.2f |\n",
                      tf, ta, ta / tf);
        std::cout << buf;
    }
    std::cout << "\n";
}

}  // namespace

int main(int argc, char** argv)
{
    try
    {
        std::string part = "all";
        std::vector<size_t> Ms{10, 20, 100, 1000}, Ns{100, 1000, 10000};
        size_t repeat = 3;
        for (int i = 1; i < argc; i++)
        {
            const std::string a = argv[i];
            const auto value = [&]() -> std::string
            {
                if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
                return argv[++i];
            };
            if (a == "--part")
                part = value();
            else if (a == "--M")
                Ms = parseList(value());
            else if (a == "--N")
                Ns = parseList(value());
            else if (a == "--repeat")
                repeat = std::max<size_t>(1, std::stoul(value()));
            else if (a == "--quick")
                Ms = {10, 100}, Ns = {100, 1000, 10000}, repeat = 1;
            else if (a == "--help" || a == "-h")
            {
                std::cout
                    << "acslam_bench [--part scaling|datasets|paper|all] [--M 10,20,100,1000] "
                       "[--N 100,1000,10000] [--repeat 3] [--quick]\n";
                return 0;
            }
            else
                throw std::invalid_argument("unknown argument " + a + " (see --help)");
        }
        if (part != "all" && part != "scaling" && part != "datasets" && part != "paper")
            throw std::invalid_argument("--part must be scaling, datasets, paper or all");
        if (part == "all" || part == "scaling") partScaling(Ms, Ns, repeat);
        if (part == "all" || part == "datasets") partDatasets(repeat);
        if (part == "all" || part == "paper") partPaper(repeat);
        return 0;
    }
    catch (const std::exception& e)
    {
        std::cerr << "acslam_bench: " << e.what() << "\n";
        return 1;
    }
}
