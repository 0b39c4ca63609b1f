// SPDX-License-Identifier: BSD-3-Clause
/** @file Compare.cpp
 * @brief acslam-cli compare: the options, the (dataset, seed) jobs, the records they append
 * and the resumption of an interrupted comparison. The report (tables and figures):
 * Compare_report.cpp and Compare_tables.cpp.
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Interrupt.h>
#include <acslam/evaluation/RunMap.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "detail/ini.h"
#include "evaluation/detail/compare_internal.h"

namespace acslam
{
using namespace detail::compare;  // what the parts of Compare share: compare_internal.h

namespace
{
constexpr const char* kSection = "Compare";

std::vector<std::string> splitList(const std::string& v)
{
    std::vector<std::string> out;
    std::string cur;
    for (char c : v + ",")
    {
        if (c == ',' || c == ' ' || c == '\t')
        {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        }
        else
            cur += c;
    }
    return out;
}

bool isAlgorithm(const std::string& n)
{
    Algorithm a{};
    return mrpt::typemeta::TEnumType<Algorithm>::getBimap().inverse(n, a);
}

/** "FastSLAM1 | ... | ACSLAM | MRPT_EKF | MRPT_RBPF | FLOOR": every method a comparison can
 * name. */
std::string methodNames()
{
    std::string out;
    for (const Algorithm a : kAllAlgorithms)
        out += mrpt::typemeta::TEnumType<Algorithm>::value2name(a) + " | ";
    return out + "MRPT_EKF | MRPT_RBPF | FLOOR";
}

MethodSpec parseMethod(const std::string& token)
{
    MethodSpec m;
    m.label = token;
    const auto at = token.find('@');
    const std::string head = token.substr(0, at);
    const auto colon = head.find(':');
    m.name = head.substr(0, colon);
    const auto bad = [&](const std::string& why)
    { throw std::invalid_argument("INI [Compare] methods: '" + token + "': " + why); };
    if (!isAlgorithm(m.name) && m.name != "MRPT_EKF" && m.name != "MRPT_RBPF" && m.name != "FLOOR")
        bad("unknown method (" + methodNames() + ")");
    if (colon != std::string::npos)
    {
        Preset preset = Preset::None;
        if (!isAlgorithm(m.name) ||
            !mrpt::typemeta::TEnumType<Preset>::getBimap().inverse(head.substr(colon + 1), preset))
            bad("a preset (':Paper') follows one of acslam's algorithms");
        m.preset = preset;
    }
    if (at == std::string::npos) return m;
    const std::string p = token.substr(at + 1);
    if (m.name == "ACSLAM" || m.name == "MRPT_EKF" || m.name == "FLOOR")
        bad("no particle count for ACSLAM (min/max_particles), MRPT_EKF or FLOOR");
    if (p.rfind("ACSLAM", 0) == 0)  // ACSLAM or ACSLAM:PRESET, a method listed before
    {
        m.particlesFrom = p;
        return m;
    }
    char* end = nullptr;
    const long n = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || *end != '\0' || n < 1 || n > 100000)
        bad("particles after @ must be a positive integer or ACSLAM");
    m.particles = static_cast<unsigned>(n);
    return m;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// What one run records
// ---------------------------------------------------------------------------------------------
namespace detail::compare
{
const std::vector<std::string> kRunColumns = {"dataset",
                                              "method",
                                              "seed",
                                              "steps",
                                              "evaluated_steps",
                                              "mean_position_error_m",
                                              "position_rmse_m",
                                              "final_position_error_m",
                                              "yaw_rmse_deg",
                                              "odometry_position_rmse_m",
                                              "landmark_rmse_m",
                                              "landmarks_estimated",
                                              "landmarks_matched",
                                              "landmarks_missed",
                                              "landmarks_spurious",
                                              "map_fit_rmse_m",
                                              "map_fit_matched",
                                              "map_fit_missed",
                                              "map_fit_spurious",
                                              "mean_nees",
                                              "position_coverage_95",
                                              "median_error_over_std",
                                              "mean_particles",
                                              "min_particles",
                                              "max_particles",
                                              "filter_cpu_s",
                                              "filter_cpu_ms_per_step",
                                              "peak_memory_mib",
                                              "note"};

const std::vector<std::string> kStepColumns = {"dataset",          "method",    "seed", "step",
                                               "position_error_m", "particles", "ess",  "cpu_s",
                                               "position_2sigma_m"};

size_t runColumn(const std::string& name)
{
    const auto it = std::find(kRunColumns.begin(), kRunColumns.end(), name);
    if (it == kRunColumns.end()) throw std::logic_error("no run column " + name);
    return static_cast<size_t>(it - kRunColumns.begin());
}
}  // namespace detail::compare

namespace
{
std::string csvSafe(std::string s)
{
    std::replace(s.begin(), s.end(), ',', ';');
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

std::vector<std::string> runRow(const std::string& dataset, const std::string& method,
                                uint32_t seed, const SlamResult& r)
{
    const bool noLandmarkTruth = r.trueLandmarks.empty();
    const bool noMapFit = noLandmarkTruth && r.referenceLandmarks.empty();
    return {dataset,
            method,
            std::to_string(seed),
            std::to_string(r.steps.size()),
            std::to_string(r.evaluated_steps),
            num(r.mean_position_error_m),
            num(r.position_rmse_m),
            num(r.final_position_error_m),
            num(r.yaw_rmse_deg),
            num(r.odometry_position_rmse_m),
            num(r.landmark_rmse_m),
            std::to_string(r.landmarks.size()),
            noLandmarkTruth ? "nan" : std::to_string(r.landmarks_matched),
            noLandmarkTruth ? "nan" : std::to_string(r.landmarks_missed),
            noLandmarkTruth ? "nan" : std::to_string(r.landmarks_spurious),
            num(r.map_fit_rmse_m),
            noMapFit ? "nan" : std::to_string(r.map_fit_matched),
            noMapFit ? "nan" : std::to_string(r.map_fit_missed),
            noMapFit ? "nan" : std::to_string(r.map_fit_spurious),
            num(r.mean_nees),
            num(r.position_coverage_95),
            num(r.median_error_over_std),
            num(r.mean_particles),
            std::to_string(r.min_particles),
            std::to_string(r.max_particles),
            num(r.filter_cpu_s),
            num(1e3 * r.filter_cpu_s / static_cast<double>(r.steps.size())),
            num(r.peak_memory_mib),
            csvSafe(r.note)};
}

/** A (dataset, seed) job of a comparison. */
using JobKey = std::pair<std::string, uint32_t>;

/** What decides a comparison's records: its methods, Fig. 2's seed, and each dataset's INI
 * with its settings applied (seeds and shards only choose which jobs run). */
std::string comparisonKey(const CompareOptions& o, uint32_t figureSeed)
{
    std::string key = "# acslam-cli compare: the records in this folder are of this comparison\n";
    key += "figure_seed " + std::to_string(figureSeed) + "\nmethods";
    for (const auto& m : o.methods) key += " " + m.label;
    key += "\n";
    for (const auto& d : o.datasets)
        key += "\n# dataset " + d.name + (d.simulate ? " (simulated)" : "") + ", " + d.ini + "\n" +
               d.loadIni().getContent() + "\n";
    return key;
}

/** The complete lines of a CSV file split into fields, the header first; a last line without
 * its newline (cut short by a kill) is left out. */
std::vector<std::vector<std::string>> completeCsvLines(const std::string& path)
{
    const std::string text = readWhole(path);
    std::vector<std::vector<std::string>> out;
    size_t begin = 0;
    for (size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
        if (end > begin) out.push_back(splitCsv(text.substr(begin, end - begin)));
    return out;
}

/** Keeps in outDir's runs.csv and steps.csv the rows of the jobs among `wanted` that every
 * method of `o` completed, drops the others, and returns those jobs. */
std::set<JobKey> keepCompleteJobs(const std::string& outDir, const CompareOptions& o,
                                  const std::set<JobKey>& wanted)
{
    const std::string runsPath = outDir + "/runs.csv", stepsPath = outDir + "/steps.csv";
    auto runs = completeCsvLines(runsPath);
    auto steps = completeCsvLines(stepsPath);
    std::set<JobKey> complete;
    if (runs.empty() || runs[0] != kRunColumns || steps.empty() || steps[0] != kStepColumns)
    {
        // Written by another version (other columns), or no records: started afresh.
        std::filesystem::remove(runsPath);
        std::filesystem::remove(stepsPath);
        return complete;
    }
    const auto jobOf = [](const std::vector<std::string>& row) {
        return JobKey{row[0], static_cast<uint32_t>(std::strtoul(row[2].c_str(), nullptr, 10))};
    };
    std::map<JobKey, std::set<std::string>> methodsDone;
    for (size_t i = 1; i < runs.size(); i++)
        if (runs[i].size() == kRunColumns.size()) methodsDone[jobOf(runs[i])].insert(runs[i][1]);
    for (const auto& entry : methodsDone)  // (clang: lambdas cannot capture bindings in C++17)
    {
        const std::set<std::string>& methods = entry.second;
        if (wanted.count(entry.first) && methods.size() == o.methods.size() &&
            std::all_of(o.methods.begin(), o.methods.end(),
                        [&](const MethodSpec& m) { return methods.count(m.label) > 0; }))
            complete.insert(entry.first);
    }
    // Rewritten with only those jobs' rows, in their order (a rename replaces each at once).
    const auto rewrite = [&](const std::string& path, std::vector<std::vector<std::string>>& rows)
    {
        std::ostringstream text;
        for (size_t i = 0; i < rows.size(); i++)
        {
            if (i > 0 && (rows[i].size() != rows[0].size() || !complete.count(jobOf(rows[i]))))
                continue;
            for (size_t j = 0; j < rows[i].size(); j++) text << (j ? "," : "") << rows[i][j];
            text << "\n";
        }
        writeFile(path + ".tmp", text.str());
        std::filesystem::rename(path + ".tmp", path);
    };
    rewrite(stepsPath, steps);
    rewrite(runsPath, runs);
    return complete;
}

std::string duration(double s)
{
    char buf[32];
    const int t = static_cast<int>(std::lround(s));
    if (t >= 3600)
        std::snprintf(buf, sizeof(buf), "%dh%02dm", t / 3600, (t % 3600) / 60);
    else
        std::snprintf(buf, sizeof(buf), "%dm%02ds", t / 60, t % 60);
    return buf;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------------------------
mrpt::config::CConfigFileMemory DatasetSpec::loadIni() const
{
    std::ifstream file(ini);
    std::stringstream text;
    text << file.rdbuf();
    if (!file) throw std::runtime_error(ini + ": cannot read");
    mrpt::config::CConfigFileMemory out(text.str());
    for (const auto& [section, key, value] : set) out.write(section, key, value);
    return out;
}

CompareOptions CompareOptions::fromIni(const mrpt::config::CConfigFileBase& ini,
                                       const std::string& baseDir)
{
    using detail::requireKey;
    if (!ini.sectionExists(kSection)) throw std::invalid_argument("INI has no [Compare] section");
    {
        std::vector<std::string> keys;
        ini.getAllKeys(kSection, keys);
        const std::set<std::string> known = {"datasets", "methods", "seeds", "reference",
                                             "figure_seed"};
        for (const auto& k : keys)
            requireKey(known.count(k) > 0, kSection, k, ini.read_string(kSection, k, ""),
                       "unknown key (datasets, methods, seeds, reference, figure_seed)");
    }
    CompareOptions o;
    const std::string ds = ini.read_string(kSection, "datasets", "");
    requireKey(!splitList(ds).empty(), kSection, "datasets", ds, "name at least one dataset");
    for (const auto& name : splitList(ds))
    {
        requireKey(ini.sectionExists(name), kSection, "datasets", ds,
                   "no section [" + name + "] for dataset '" + name + "'");
        std::vector<std::string> keys;
        ini.getAllKeys(name, keys);
        for (const auto& k : keys)
            requireKey(k == "ini" || k == "simulate" || k == "set", name, k,
                       ini.read_string(name, k, ""), "unknown key (ini, simulate, set)");
        DatasetSpec d;
        d.name = name;
        d.ini = detail::resolvePath(ini.read_string(name, "ini", ""), baseDir);
        requireKey(!d.ini.empty(), name, "ini", d.ini, "the dataset's run INI is required");
        requireKey(mrpt::system::fileExists(d.ini), name, "ini", d.ini, "no such file");
        d.simulate = detail::readBool(ini, name, "simulate", false);
        const std::string set = ini.read_string(name, "set", "");
        std::istringstream items(set);
        for (std::string item; std::getline(items, item, ',');)
        {
            std::array<std::string, 3> setting;
            requireKey(detail::parseSetting(item, setting), name, "set", set,
                       "items are 'Section.key value', e.g. 'FastSLAM.num_threads 2'");
            d.set.push_back(setting);
        }
        o.datasets.push_back(d);
    }
    const std::string ms = ini.read_string(kSection, "methods", "");
    requireKey(!splitList(ms).empty(), kSection, "methods", ms, "name at least one method");
    std::set<std::string> labels;
    for (const auto& t : splitList(ms))
    {
        const MethodSpec m = parseMethod(t);
        requireKey(labels.insert(m.label).second, kSection, "methods", ms,
                   "'" + t + "' is listed twice");
        requireKey(m.particlesFrom.empty() ||
                       std::any_of(o.methods.begin(), o.methods.end(),
                                   [&](const MethodSpec& e)
                                   { return e.name == "ACSLAM" && e.label == m.particlesFrom; }),
                   kSection, "methods", ms,
                   "'" + t + "' needs " + m.particlesFrom + " listed before it");
        o.methods.push_back(m);
    }
    const std::string seeds = ini.read_string(kSection, "seeds", "1");
    {
        const auto dots = seeds.find("..");
        char* e1 = nullptr;
        char* e2 = nullptr;
        const std::string a = seeds.substr(0, dots);
        const std::string b = dots == std::string::npos ? a : seeds.substr(dots + 2);
        const long x = std::strtol(a.c_str(), &e1, 10), y = std::strtol(b.c_str(), &e2, 10);
        requireKey(!a.empty() && !b.empty() && *e1 == '\0' && *e2 == '\0' && x >= 0 && y >= x,
                   kSection, "seeds", seeds, "must be N or A..B with 0 <= A <= B");
        o.first_seed = static_cast<uint32_t>(x), o.last_seed = static_cast<uint32_t>(y);
    }
    o.reference = ini.read_string(kSection, "reference", o.reference);
    requireKey(std::any_of(o.methods.begin(), o.methods.end(),
                           [&](const MethodSpec& m) { return m.label == o.reference; }),
               kSection, "reference", o.reference, "must be one of the methods, as written there");
    o.figure_seed = detail::readUnsigned(ini, kSection, "figure_seed", o.first_seed);
    return o;
}

Shard Shard::parse(const std::string& text)
{
    Shard s;
    unsigned k = 0, n = 0;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%u/%u%c", &k, &n, &extra) != 2 || n < 1 || k < 1 || k > n)
        throw std::invalid_argument("--shard " + text + ": must be K/N with 1 <= K <= N");
    s.index = k, s.count = n;
    return s;
}

// ---------------------------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------------------------
namespace
{
/** One (dataset, seed) of a comparison: every method on that dataset with that seed. */
struct Job
{
    size_t dataset;
    uint32_t seed;
};

/** The jobs of `shard`: every shard.count-th (dataset, seed), datasets outermost. */
std::vector<Job> shardJobs(const CompareOptions& o, const Shard& shard)
{
    std::vector<Job> jobs;
    size_t index = 0;
    for (size_t d = 0; d < o.datasets.size(); d++)
        for (uint32_t s = o.first_seed; s <= o.last_seed; s++, index++)
            if (index % shard.count == shard.index - 1) jobs.push_back({d, s});
    return jobs;
}

/** The progress bar of a comparison: runs done of all, elapsed time and ETA. */
struct CompareProgress
{
    std::ostream& progress;
    bool progressBar;
    size_t total, done;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();

    /** Redraws the bar, `what` the run under way; nothing without a bar. */
    void report(const std::string& what) const
    {
        if (!progressBar) return;
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double eta = done > 0 ? el * (total - done) / done : 0;
        const int width = 30, filled = total ? static_cast<int>(width * done / total) : width;
        progress << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                 << done << "/" << total << " runs, " << duration(el) << " elapsed, ETA "
                 << (done ? duration(eta) : std::string("?")) << "  " << what << "        "
                 << std::flush;
    }
};

/** The configuration of method m on a dataset (`base`) with `seed`; `meanParticles` the mean
 * particle counts of the job's runs so far, by method label (for particlesFrom). */
SlamConfig methodConfig(const SlamConfig& base, const MethodSpec& m, uint32_t seed,
                        std::map<std::string, double>& meanParticles)
{
    SlamConfig c = base;
    c.run.random_seed = seed;
    if (isAlgorithm(m.name))
    {
        c.run.method = Method::FastSLAM;
        mrpt::typemeta::TEnumType<Algorithm>::getBimap().inverse(m.name, c.slam.algorithm);
        if (m.preset) c.slam.applyPreset(*m.preset);
        if (m.particles) c.pf.sampleSize = m.particles;
        if (!m.particlesFrom.empty())
            c.pf.sampleSize =
                static_cast<unsigned>(std::max(1.0, std::round(meanParticles[m.particlesFrom])));
        if (m.name == "ACSLAM")
            c.pf.sampleSize =
                std::clamp<unsigned>(c.pf.sampleSize, c.slam.min_particles, c.slam.max_particles);
    }
    else if (m.name == "MRPT_EKF")
        c.run.method = Method::MRPT_EKF;
    else if (m.name == "FLOOR")
        c.run.method = Method::FLOOR;
    else
    {
        c.run.method = Method::MRPT_RBPF;
        if (m.particles) c.rbpf.particles = m.particles;
        if (!m.particlesFrom.empty())
            c.rbpf.particles =
                static_cast<unsigned>(std::max(1.0, std::round(meanParticles[m.particlesFrom])));
    }
    return c;
}

/** The rows of steps.csv of run r (method `label` on `dataset` with `seed`). */
std::vector<std::vector<std::string>> stepRows(const std::string& dataset, const std::string& label,
                                               uint32_t seed, const SlamResult& r)
{
    std::vector<std::vector<std::string>> steps;
    for (size_t k = 0; k < r.steps.size(); k++)
    {
        const auto& s = r.steps[k];
        // The filter's own 2 sigma of its position: 2 sqrt(trace of the xy covariance).
        const double twoSigma =
            s.pose_cov ? 2 * std::sqrt((*s.pose_cov)(0, 0) + (*s.pose_cov)(1, 1)) : kNaN;
        steps.push_back({dataset, label, std::to_string(seed), std::to_string(k),
                         s.position_error_m ? num(*s.position_error_m) : "nan",
                         std::to_string(s.particles), num(s.ess), num(s.cpu_s), num(twoSigma)});
    }
    return steps;
}
}  // namespace

std::string runComparison(const CompareOptions& o, const Shard& shard, const std::string& outDir,
                          std::ostream& progress, bool progressBar, bool resume)
{
    namespace fs = std::filesystem;
    fs::create_directories(fs::path(outDir) / "maps");
    {
        std::ofstream f(outDir + "/reference.txt");
        f << o.reference << "\n";
    }
    const std::vector<Job> jobs = shardJobs(o, shard);
    // Fig. 2's seed, within the seeds run (--seeds may have moved them).
    const uint32_t figureSeed = o.figure_seed >= o.first_seed && o.figure_seed <= o.last_seed
                                    ? o.figure_seed
                                    : o.first_seed;

    // The jobs already complete in outDir from the same comparison (resume), or none.
    std::set<JobKey> wanted, complete;
    for (const Job& job : jobs) wanted.insert({o.datasets[job.dataset].name, job.seed});
    const std::string key = comparisonKey(o, figureSeed);
    const std::string keyPath = outDir + "/compare-key.txt";
    if (resume && readWhole(keyPath) == key)
        complete = keepCompleteJobs(outDir, o, wanted);
    else
        for (const char* f : {"runs.csv", "steps.csv"}) fs::remove(fs::path(outDir) / f);
    writeFile(keyPath, key);
    if (!complete.empty())
        progress << "compare: resuming in " << outDir << ": " << complete.size() << " of "
                 << jobs.size() << " (dataset, seed) jobs already complete\n";

    CompareProgress bar{progress, progressBar, jobs.size() * o.methods.size(),
                        complete.size() * o.methods.size()};
    std::vector<SlamConfig> base(o.datasets.size());
    std::vector<std::optional<RunInputs>> replay(o.datasets.size());
    for (size_t d = 0; d < o.datasets.size(); d++)
    {
        base[d] = SlamConfig::fromIni(o.datasets[d].loadIni(),
                                      mrpt::system::extractFileDirectory(o.datasets[d].ini));
    }
    const StepObserver keepGoing = [](size_t, size_t) { return !interruptRequested(); };
    const auto stop = [&]
    {
        if (progressBar) progress << "\n";
        const int sig = interruptSignal();
        throw Interrupted(std::string(sig == SIGTERM  ? "SIGTERM"
                                      : sig == SIGINT ? "SIGINT"
                                                      : "stop") +
                              ": " + std::to_string(complete.size()) + " of " +
                              std::to_string(jobs.size()) + " (dataset, seed) jobs complete in " +
                              outDir + " (no tables yet); the same command resumes",
                          sig);
    };
    for (const Job& job : jobs)
    {
        const DatasetSpec& ds = o.datasets[job.dataset];
        if (complete.count({ds.name, job.seed})) continue;
        if (interruptRequested()) stop();
        RunInputs simulated;
        const RunInputs* in = nullptr;
        if (ds.simulate)
        {
            SimulatorOptions so =
                loadSimulatorOptions(ds.loadIni(), mrpt::system::extractFileDirectory(ds.ini));
            so.random_seed = job.seed;
            simulated = runInputsOf(Simulator(so).run(), ds.name);
            in = &simulated;
        }
        else
        {
            if (!replay[job.dataset]) replay[job.dataset] = loadRunInputs(base[job.dataset]);
            in = &*replay[job.dataset];
        }
        std::map<std::string, double> meanParticles;  // of the runs so far, by method label
        std::vector<std::vector<std::string>> runs, steps;
        for (const MethodSpec& m : o.methods)
        {
            bar.report(ds.name + " seed " + std::to_string(job.seed) + " " + m.label);
            const SlamConfig c = methodConfig(base[job.dataset], m, job.seed, meanParticles);
            const SlamResult r = runSlam(c, *in, keepGoing);
            if (!r.complete) stop();  // the job's records so far are dropped
            meanParticles[m.label] = r.mean_particles;
            runs.push_back(runRow(ds.name, m.label, job.seed, r));
            const auto rows = stepRows(ds.name, m.label, job.seed, r);
            steps.insert(steps.end(), rows.begin(), rows.end());
            if (job.seed == figureSeed)
                saveMapFigure(
                    mapFigureOf(r, *in,
                                m.label + ", " + ds.name + ", seed " + std::to_string(job.seed)),
                    outDir + "/maps/" + fileSafe(ds.name) + "__" + fileSafe(m.label) + ".txt");
            bar.done++;
        }
        // steps.csv first: a job is complete once its rows are in runs.csv.
        appendCsv(outDir + "/steps.csv", kStepColumns, steps);
        appendCsv(outDir + "/runs.csv", kRunColumns, runs);
        complete.insert({ds.name, job.seed});
    }
    bar.report("done");
    if (progressBar) progress << "\n";
    return renderReport({outDir}, outDir, o.reference);
}

}  // namespace acslam
