// SPDX-License-Identifier: BSD-3-Clause
/** @file Compare.cpp
 * @brief acslam-cli compare / merge: runs, CSV records, tables and figures.
 */
#include <acslam/data/Simulator.h>
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Figures.h>
#include <acslam/evaluation/Interrupt.h>
#include <acslam/evaluation/RunMap.h>
#include <mrpt/config/CConfigFile.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "detail/ini.h"

namespace acslam
{
namespace
{
const double kNaN = std::numeric_limits<double>::quiet_NaN();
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

std::string num(double x)
{
    if (!std::isfinite(x)) return "nan";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return buf;
}

double toDouble(const std::string& s)
{
    if (s.empty() || s == "nan") return kNaN;
    return std::strtod(s.c_str(), nullptr);
}

bool isAlgorithm(const std::string& n)
{
    return n == "FastSLAM1" || n == "FastSLAM2" || n == "CESLAM" || n == "ACSLAM";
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
    if (!isAlgorithm(m.name) && m.name != "MRPT_EKF" && m.name != "MRPT_RBPF")
        bad("unknown method (FastSLAM1 | FastSLAM2 | CESLAM | ACSLAM | MRPT_EKF | MRPT_RBPF)");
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
    if (m.name == "ACSLAM" || m.name == "MRPT_EKF")
        bad("no particle count for ACSLAM (min/max_particles) or MRPT_EKF");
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

/** A CSV file read into rows of named fields. */
struct Table
{
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    size_t col(const std::string& name, const std::string& file) const
    {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) throw std::runtime_error(file + ": no column '" + name + "'");
        return static_cast<size_t>(it - header.begin());
    }
};

std::vector<std::string> splitCsv(const std::string& line)
{
    std::vector<std::string> out;
    std::string cur;
    for (char c : line)
        if (c == ',')
            out.push_back(cur), cur.clear();
        else if (c != '\r')
            cur += c;
    out.push_back(cur);
    return out;
}

Table readCsv(const std::string& path)
{
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": no such file (not a compare output folder?)");
    Table t;
    std::string line;
    if (!std::getline(f, line)) throw std::runtime_error(path + ": empty");
    t.header = splitCsv(line);
    for (size_t n = 2; std::getline(f, line); n++)
    {
        if (line.empty()) continue;
        t.rows.push_back(splitCsv(line));
        if (t.rows.back().size() != t.header.size())
            throw std::runtime_error(path + ":" + std::to_string(n) + ": " +
                                     std::to_string(t.rows.back().size()) + " fields, header has " +
                                     std::to_string(t.header.size()));
    }
    return t;
}

std::string csvSafe(std::string s)
{
    std::replace(s.begin(), s.end(), ',', ';');
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

// ---------------------------------------------------------------------------------------------
// What one run records
// ---------------------------------------------------------------------------------------------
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
                                              "mean_particles",
                                              "min_particles",
                                              "max_particles",
                                              "filter_cpu_s",
                                              "filter_cpu_ms_per_step",
                                              "peak_memory_mib",
                                              "note"};

/** The index of column `name` of kRunColumns. */
size_t runColumn(const std::string& name)
{
    const auto it = std::find(kRunColumns.begin(), kRunColumns.end(), name);
    if (it == kRunColumns.end()) throw std::logic_error("no run column " + name);
    return static_cast<size_t>(it - kRunColumns.begin());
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
            num(r.mean_particles),
            std::to_string(r.min_particles),
            std::to_string(r.max_particles),
            num(r.filter_cpu_s),
            num(1e3 * r.filter_cpu_s / static_cast<double>(r.steps.size())),
            num(r.peak_memory_mib),
            csvSafe(r.note)};
}

const std::vector<std::string> kStepColumns = {"dataset",          "method",    "seed", "step",
                                               "position_error_m", "particles", "ess",  "cpu_s"};

void appendCsv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows)
{
    const bool fresh = !mrpt::system::fileExists(path);
    std::ofstream f(path, std::ios::app);
    if (!f) throw std::runtime_error(path + ": cannot write");
    const auto line = [&](const std::vector<std::string>& v)
    {
        for (size_t i = 0; i < v.size(); i++) f << (i ? "," : "") << v[i];
        f << "\n";
    };
    if (fresh) line(header);
    for (const auto& r : rows) line(r);
}

void saveMapFigure(const MapFigure& f, const std::string& path)
{
    std::ofstream o(path);
    if (!o) throw std::runtime_error(path + ": cannot write");
    o.precision(9);
    o << "title " << f.title << "\nnote " << f.note << "\npath_label " << f.estimatedPathLabel
      << "\n";
    o << "robot " << f.robot.x << " " << f.robot.y << " " << f.robot.phi << "\n";
    for (const auto& p : f.truePath) o << "T " << p.x << " " << p.y << " " << p.phi << "\n";
    for (const auto& p : f.estimatedPath) o << "E " << p.x << " " << p.y << " " << p.phi << "\n";
    for (const auto& p : f.particles) o << "P " << p.x << " " << p.y << " " << p.phi << "\n";
    for (const auto& p : f.trueLandmarks) o << "L " << p.x() << " " << p.y() << "\n";
    for (const auto& l : f.estimatedLandmarks)
        o << "M " << l.mean.x() << " " << l.mean.y() << " " << l.cov(0, 0) << " " << l.cov(0, 1)
          << " " << l.cov(1, 1) << "\n";
    for (const auto& p : f.sensorRays) o << "R " << p.x() << " " << p.y() << "\n";
}

MapFigure loadMapFigure(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    MapFigure f;
    std::string line;
    while (std::getline(in, line))
    {
        const auto sp = line.find(' ');
        const std::string key = line.substr(0, sp);
        const std::string rest = sp == std::string::npos ? "" : line.substr(sp + 1);
        // Numbers as written by operator<< (std::strtod also reads its "nan": gaps in a path).
        struct Numbers
        {
            const char* p;
            bool ok = true;
            Numbers& operator>>(double& v)
            {
                char* end = nullptr;
                v = std::strtod(p, &end);
                ok = ok && end != p;
                p = end;
                return *this;
            }
            explicit operator bool() const { return ok; }
        } s{rest.c_str()};
        double a = 0, b = 0, c = 0, d = 0, e = 0;
        if (key == "title")
            f.title = rest;
        else if (key == "note")
            f.note = rest;
        else if (key == "path_label")
            f.estimatedPathLabel = rest;
        else if (key == "robot" && (s >> a >> b >> c))
            f.robot = {a, b, c};
        else if ((key == "T" || key == "E" || key == "P") && (s >> a >> b >> c))
            (key == "T"   ? f.truePath
             : key == "E" ? f.estimatedPath
                          : f.particles)
                .push_back({a, b, c});
        else if (key == "L" && (s >> a >> b))
            f.trueLandmarks.emplace_back(a, b);
        else if (key == "R" && (s >> a >> b))
            f.sensorRays.emplace_back(a, b);
        else if (key == "M" && (s >> a >> b >> c >> d >> e))
        {
            Landmark l;
            l.mean = {a, b};
            l.cov << c, d, d, e;
            f.estimatedLandmarks.push_back(l);
        }
        else if (!line.empty())
            throw std::runtime_error(path + ": malformed line '" + line + "'");
    }
    return f;
}

std::string fileSafe(std::string s)
{
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return s;
}

void writeFile(const std::string& path, const std::string& text)
{
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error(path + ": cannot write");
}

/** The whole file, or "" if it cannot be read. */
std::string readWhole(const std::string& path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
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
        return complete;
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
std::string runComparison(const CompareOptions& o, const Shard& shard, const std::string& outDir,
                          std::ostream& progress, bool progressBar, bool resume)
{
    namespace fs = std::filesystem;
    fs::create_directories(fs::path(outDir) / "maps");
    {
        std::ofstream f(outDir + "/reference.txt");
        f << o.reference << "\n";
    }
    struct Job
    {
        size_t dataset;
        uint32_t seed;
    };
    std::vector<Job> jobs;
    size_t index = 0;
    for (size_t d = 0; d < o.datasets.size(); d++)
        for (uint32_t s = o.first_seed; s <= o.last_seed; s++, index++)
            if (index % shard.count == shard.index - 1) jobs.push_back({d, s});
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

    const size_t total = jobs.size() * o.methods.size();
    size_t done = complete.size() * o.methods.size();
    const auto t0 = std::chrono::steady_clock::now();
    const auto report = [&](const std::string& what)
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
    };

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
            report(ds.name + " seed " + std::to_string(job.seed) + " " + m.label);
            SlamConfig c = base[job.dataset];
            c.run.random_seed = job.seed;
            if (isAlgorithm(m.name))
            {
                c.run.method = Method::FastSLAM;
                mrpt::typemeta::TEnumType<Algorithm>::getBimap().inverse(m.name, c.slam.algorithm);
                if (m.preset) c.slam.applyPreset(*m.preset);
                if (m.particles) c.pf.sampleSize = m.particles;
                if (!m.particlesFrom.empty())
                    c.pf.sampleSize = static_cast<unsigned>(
                        std::max(1.0, std::round(meanParticles[m.particlesFrom])));
                if (m.name == "ACSLAM")
                    c.pf.sampleSize = std::clamp<unsigned>(c.pf.sampleSize, c.slam.min_particles,
                                                           c.slam.max_particles);
            }
            else if (m.name == "MRPT_EKF")
                c.run.method = Method::MRPT_EKF;
            else
            {
                c.run.method = Method::MRPT_RBPF;
                if (m.particles) c.rbpf.particles = m.particles;
                if (!m.particlesFrom.empty())
                    c.rbpf.particles = static_cast<unsigned>(
                        std::max(1.0, std::round(meanParticles[m.particlesFrom])));
            }
            const SlamResult r = runSlam(c, *in, keepGoing);
            if (!r.complete) stop();  // the job's records so far are dropped
            meanParticles[m.label] = r.mean_particles;
            runs.push_back(runRow(ds.name, m.label, job.seed, r));
            for (size_t k = 0; k < r.steps.size(); k++)
            {
                const auto& s = r.steps[k];
                steps.push_back({ds.name, m.label, std::to_string(job.seed), std::to_string(k),
                                 s.position_error_m ? num(*s.position_error_m) : "nan",
                                 std::to_string(s.particles), num(s.ess), num(s.cpu_s)});
            }
            if (job.seed == figureSeed)
                saveMapFigure(
                    mapFigureOf(r, *in,
                                m.label + ", " + ds.name + ", seed " + std::to_string(job.seed)),
                    outDir + "/maps/" + fileSafe(ds.name) + "__" + fileSafe(m.label) + ".txt");
            done++;
        }
        // steps.csv first: a job is complete once its rows are in runs.csv.
        appendCsv(outDir + "/steps.csv", kStepColumns, steps);
        appendCsv(outDir + "/runs.csv", kRunColumns, runs);
        complete.insert({ds.name, job.seed});
    }
    report("done");
    if (progressBar) progress << "\n";
    return renderReport({outDir}, outDir, o.reference);
}

// ---------------------------------------------------------------------------------------------
// Tables and figures
// ---------------------------------------------------------------------------------------------
namespace
{
struct Stat
{
    std::vector<double> v;
    void add(double x)
    {
        if (std::isfinite(x)) v.push_back(x);
    }
    double mean() const
    {
        if (v.empty()) return kNaN;
        double s = 0;
        for (double x : v) s += x;
        return s / static_cast<double>(v.size());
    }
    double stdev() const
    {
        if (v.size() < 2) return v.empty() ? kNaN : 0.0;
        const double m = mean();
        double s = 0;
        for (double x : v) s += (x - m) * (x - m);
        return std::sqrt(s / static_cast<double>(v.size() - 1));
    }
    double min() const { return v.empty() ? kNaN : *std::min_element(v.begin(), v.end()); }
    double max() const { return v.empty() ? kNaN : *std::max_element(v.begin(), v.end()); }
};

std::string pm(const Stat& s, const char* fmt = "%.4f")
{
    if (s.v.empty()) return "-";
    char a[32], b[32];
    std::snprintf(a, sizeof(a), fmt, s.mean());
    std::snprintf(b, sizeof(b), fmt, s.stdev());
    return std::string(a) + " +- " + b;
}

std::string fixed(double x, const char* fmt = "%.3f")
{
    if (!std::isfinite(x)) return "-";
    char a[32];
    std::snprintf(a, sizeof(a), fmt, x);
    return a;
}

/** The accuracy-against-CPU figure's series for one dataset: one curve per algorithm run at
 * several fixed counts (NAME@N, in increasing CPU, each point labelled with its N), one point
 * per other method; at the mean filter CPU [s] (a log axis) the mean position RMSE, and +-1
 * std over the seeds as the band. */
std::vector<Series> accuracyAgainstCpu(std::map<std::string, std::map<std::string, Stat>>& byMethod,
                                       const std::vector<std::string>& methods)
{
    std::vector<std::string> families;
    std::map<std::string, std::vector<std::string>> members;
    for (const auto& m : methods)
    {
        if (!byMethod.count(m)) continue;
        const auto at = m.find('@');
        const bool counted = at != std::string::npos && at + 1 < m.size() &&
                             std::isdigit(static_cast<unsigned char>(m[at + 1]));
        const std::string family = counted ? m.substr(0, at) + "@N" : m;
        if (!members.count(family)) families.push_back(family);
        members[family].push_back(m);
    }
    std::vector<Series> out;
    for (const auto& f : families)
    {
        auto& ms = members[f];
        std::sort(
            ms.begin(), ms.end(),
            [&](const std::string& a, const std::string& b)
            { return byMethod[a]["filter_cpu_s"].mean() < byMethod[b]["filter_cpu_s"].mean(); });
        Series s;
        s.label = f;
        if (ms.size() > 1) s.label += ", N at the points";
        for (const auto& m : ms)
        {
            auto& st = byMethod[m];
            const double rmse = st["position_rmse_m"].mean(), sd = st["position_rmse_m"].stdev();
            s.x.push_back(st["filter_cpu_s"].mean());
            s.mean.push_back(rmse);
            s.low.push_back(rmse - sd);
            s.high.push_back(rmse + sd);
            if (ms.size() > 1) s.pointLabels.push_back(m.substr(m.find('@') + 1));
        }
        s.bandLabel = "+-1 std over seeds";
        out.push_back(s);
    }
    return out;
}
}  // namespace

std::string renderReport(const std::vector<std::string>& inputDirs, const std::string& outDir,
                         const std::string& reference)
{
    namespace fs = std::filesystem;
    fs::create_directories(outDir);
    // Runs, checked for duplicates; datasets and methods in order of appearance.
    std::vector<std::string> datasets, methods;
    std::map<std::string, std::map<std::string, std::map<std::string, Stat>>> stats;
    std::map<std::string, std::string> notes;
    std::set<std::string> seen;
    std::vector<std::vector<std::string>> allRuns;
    for (const auto& dir : inputDirs)
    {
        const std::string path = dir + "/runs.csv";
        const Table t = readCsv(path);
        if (t.header != kRunColumns)
            throw std::runtime_error(path + ": unexpected columns (written by another version?)");
        for (const auto& row : t.rows)
        {
            const std::string key = row[0] + "|" + row[1] + "|" + row[2];
            if (!seen.insert(key).second)
                throw std::runtime_error(path + ": run " + row[0] + " / " + row[1] + " / seed " +
                                         row[2] + " is also in another input (overlapping shards)");
            if (std::find(datasets.begin(), datasets.end(), row[0]) == datasets.end())
                datasets.push_back(row[0]);
            if (std::find(methods.begin(), methods.end(), row[1]) == methods.end())
                methods.push_back(row[1]);
            for (size_t i = 3; i + 1 < kRunColumns.size(); i++)
                stats[row[0]][row[1]][kRunColumns[i]].add(toDouble(row[i]));
            // Landmark counts mean nothing without landmarks to compare with (none matched or
            // missed), in place or after the map fit.
            auto& st = stats[row[0]][row[1]];
            for (const std::string prefix : {"landmarks_", "map_fit_"})
                if (toDouble(row[runColumn(prefix + "matched")]) +
                        toDouble(row[runColumn(prefix + "missed")]) ==
                    0)
                    for (const char* k : {"matched", "missed", "spurious"})
                        st[prefix + k].v.pop_back();
            if (!row.back().empty()) notes[row[0] + "|" + row[1]] = row.back();
            allRuns.push_back(row);
        }
    }
    // runs.csv of the merged set (sorted), unless writing onto the only input.
    std::sort(allRuns.begin(), allRuns.end(),
              [](const auto& a, const auto& b)
              {
                  return std::tie(a[0], a[1]) < std::tie(b[0], b[1]) ||
                         (std::tie(a[0], a[1]) == std::tie(b[0], b[1]) &&
                          std::stoul(a[2]) < std::stoul(b[2]));
              });
    const bool sameDir = inputDirs.size() == 1 && fs::equivalent(inputDirs[0], outDir);
    if (!sameDir)
    {
        fs::remove(fs::path(outDir) / "runs.csv");
        appendCsv(outDir + "/runs.csv", kRunColumns, allRuns);
        writeFile(outDir + "/reference.txt", reference + "\n");
    }

    // Table 1 (localization) and Table 2 (runtime).
    std::ostringstream loc, locCsv, rt, rtCsv;
    loc << "| dataset | method | seeds | mean localization error [m] | localization RMSE [m] | "
           "RMSE / "
        << reference
        << " | final error [m] | yaw RMSE [deg] | landmark RMSE [m] | missed | spurious | "
           "spurious after map fit | pose NEES "
           "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    locCsv << "dataset,method,seeds,mean_error_m,mean_error_std_m,rmse_m,rmse_std_m,rmse_ratio,"
              "final_error_m,yaw_rmse_deg,landmark_rmse_m,missed,spurious,nees\n";
    rt << "| dataset | method | seeds | particles mean (min..max) | filter CPU [s] | per step [ms] "
          "| CPU / "
       << reference << " | peak memory [MiB] |\n|---|---|---|---|---|---|---|---|\n";
    rtCsv << "dataset,method,seeds,mean_particles,min_particles,max_particles,cpu_s,cpu_std_s,"
             "ms_per_step,cpu_ratio,peak_memory_mib\n";
    for (const auto& d : datasets)
        for (const auto& m : methods)
        {
            if (!stats[d].count(m)) continue;
            auto& s = stats[d][m];
            auto& ref = stats[d][reference];
            const size_t n = s["steps"].v.size();
            const double rmseRatio = stats[d].count(reference) ? s["position_rmse_m"].mean() /
                                                                     ref["position_rmse_m"].mean()
                                                               : kNaN;
            const double cpuRatio = stats[d].count(reference)
                                        ? s["filter_cpu_s"].mean() / ref["filter_cpu_s"].mean()
                                        : kNaN;
            const std::string note =
                notes.count(d + "|" + m) ? " (" + notes[d + "|" + m] + ")" : "";
            loc << "| " << d << " | " << m << note << " | " << n << " | "
                << pm(s["mean_position_error_m"]) << " | " << pm(s["position_rmse_m"]) << " | "
                << fixed(rmseRatio, "%.2f") << " | " << pm(s["final_position_error_m"]) << " | "
                << pm(s["yaw_rmse_deg"], "%.2f") << " | " << pm(s["landmark_rmse_m"]) << " | "
                << fixed(s["landmarks_missed"].mean(), "%.1f") << " | "
                << fixed(s["landmarks_spurious"].mean(), "%.1f") << " | "
                << fixed(s["map_fit_spurious"].mean(), "%.1f") << " | "
                << fixed(s["mean_nees"].mean(), "%.3g") << " |\n";
            locCsv << d << "," << m << "," << n << "," << num(s["mean_position_error_m"].mean())
                   << "," << num(s["mean_position_error_m"].stdev()) << ","
                   << num(s["position_rmse_m"].mean()) << "," << num(s["position_rmse_m"].stdev())
                   << "," << num(rmseRatio) << "," << num(s["final_position_error_m"].mean()) << ","
                   << num(s["yaw_rmse_deg"].mean()) << "," << num(s["landmark_rmse_m"].mean())
                   << "," << num(s["landmarks_missed"].mean()) << ","
                   << num(s["landmarks_spurious"].mean()) << "," << num(s["mean_nees"].mean())
                   << "\n";
            rt << "| " << d << " | " << m << " | " << n << " | "
               << fixed(s["mean_particles"].mean(), "%.1f") << " ("
               << fixed(s["min_particles"].min(), "%.0f") << ".."
               << fixed(s["max_particles"].max(), "%.0f") << ") | " << pm(s["filter_cpu_s"], "%.3f")
               << " | " << fixed(s["filter_cpu_ms_per_step"].mean(), "%.3f") << " | "
               << fixed(cpuRatio, "%.2f") << " | " << fixed(s["peak_memory_mib"].max(), "%.0f")
               << " |\n";
            rtCsv << d << "," << m << "," << n << "," << num(s["mean_particles"].mean()) << ","
                  << num(s["min_particles"].min()) << "," << num(s["max_particles"].max()) << ","
                  << num(s["filter_cpu_s"].mean()) << "," << num(s["filter_cpu_s"].stdev()) << ","
                  << num(s["filter_cpu_ms_per_step"].mean()) << "," << num(cpuRatio) << ","
                  << num(s["peak_memory_mib"].max()) << "\n";
        }
    writeFile(outDir + "/table_localization.md", loc.str());
    writeFile(outDir + "/table_localization.csv", locCsv.str());
    writeFile(outDir + "/table_runtime.md", rt.str());
    writeFile(outDir + "/table_runtime.csv", rtCsv.str());

    // Per-step series: error of every method (Fig. 3), ACSLAM's particles and ESS.
    struct PerStep
    {
        std::vector<Stat> error, particles, ess;
        void grow(size_t k)
        {
            if (error.size() <= k) error.resize(k + 1), particles.resize(k + 1), ess.resize(k + 1);
        }
    };
    std::map<std::string, std::map<std::string, PerStep>> per;
    std::vector<std::vector<std::string>> allSteps;
    std::vector<std::string> stepHeader;
    for (const auto& dir : inputDirs)
    {
        const std::string path = dir + "/steps.csv";
        const Table t = readCsv(path);
        stepHeader = t.header;
        const size_t cd = t.col("dataset", path), cm = t.col("method", path),
                     ck = t.col("step", path), ce = t.col("position_error_m", path),
                     cp = t.col("particles", path), cs = t.col("ess", path);
        for (const auto& row : t.rows)
        {
            auto& ps = per[row[cd]][row[cm]];
            const size_t k = std::stoul(row[ck]);
            ps.grow(k);
            ps.error[k].add(toDouble(row[ce]));
            ps.particles[k].add(toDouble(row[cp]));
            ps.ess[k].add(toDouble(row[cs]));
            if (!sameDir) allSteps.push_back(row);
        }
    }
    if (!sameDir)
    {
        fs::remove(fs::path(outDir) / "steps.csv");
        appendCsv(outDir + "/steps.csv", stepHeader, allSteps);
    }
    for (const auto& d : datasets)
    {
        std::vector<Series> err, counts;
        for (const auto& m : methods)
        {
            if (!per[d].count(m)) continue;
            const auto& ps = per[d][m];
            Series s;
            s.label = m;
            for (const auto& e : ps.error)
            {
                s.mean.push_back(e.mean());
                s.low.push_back(e.min());
                s.high.push_back(e.max());
            }
            s.bandLabel =
                "min..max over " + std::to_string(stats[d][m]["steps"].v.size()) + " seeds";
            err.push_back(s);
            // The count of every method whose count changes (a count rule), and ACSLAM's ESS.
            if (stats[d][m]["min_particles"].min() < stats[d][m]["max_particles"].max() ||
                m == "ACSLAM")
            {
                Series count;
                count.label = m + " particles";
                for (const auto& k : ps.particles) count.mean.push_back(k.mean());
                counts.push_back(count);
            }
            if (m == "ACSLAM")
            {
                Series ess;
                ess.label = "ACSLAM ESS after weighting";
                for (const auto& k : ps.ess) ess.mean.push_back(k.mean());
                counts.push_back(ess);
            }
        }
        if (!counts.empty())
            drawLinePlot("Particle count per step (mean over seeds), " + d, "step", "particles",
                         counts, outDir + "/fig_particles_" + fileSafe(d) + ".png");
        // One method far worse than another (e.g. MRPT's RBPF on odometry only: 100 m where
        // the others stay within metres) would squash the others on a linear axis: log then.
        double lowestPeak = std::numeric_limits<double>::infinity(), highestPeak = 0;
        for (const auto& s : err)
        {
            double peak = 0;
            for (double v : s.mean)
                if (std::isfinite(v)) peak = std::max(peak, v);
            if (peak > 0) lowestPeak = std::min(lowestPeak, peak);
            highestPeak = std::max(highestPeak, peak);
        }
        const bool logError = highestPeak > 10 * lowestPeak;
        drawLinePlot("Localization error per step, " + d, "step",
                     logError ? "position error [m], log scale" : "position error [m]", err,
                     outDir + "/fig3_error_vs_step_" + fileSafe(d) + ".png", 900, 500,
                     AxisScale::Linear, logError ? AxisScale::Log : AxisScale::Linear);
        drawLinePlot("Position RMSE against filter CPU (mean +-1 std over seeds), " + d,
                     "filter CPU of a run [s], log scale", "position RMSE [m]",
                     accuracyAgainstCpu(stats[d], methods),
                     outDir + "/fig_accuracy_cpu_" + fileSafe(d) + ".png", 900, 500,
                     AxisScale::Log);
        for (const auto& m : methods)
            for (const auto& dir : inputDirs)
            {
                const std::string map = dir + "/maps/" + fileSafe(d) + "__" + fileSafe(m) + ".txt";
                if (!mrpt::system::fileExists(map)) continue;
                drawMapFigure(loadMapFigure(map),
                              outDir + "/fig2_" + fileSafe(d) + "_" + fileSafe(m) + ".png");
                if (!sameDir)
                {
                    fs::create_directories(fs::path(outDir) / "maps");
                    fs::copy_file(map, fs::path(outDir) / "maps" / fs::path(map).filename(),
                                  fs::copy_options::overwrite_existing);
                }
                break;
            }
    }
    return loc.str();
}

}  // namespace acslam
