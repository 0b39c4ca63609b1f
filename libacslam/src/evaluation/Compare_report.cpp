// SPDX-License-Identifier: BSD-3-Clause
/** @file Compare_report.cpp
 * @brief acslam-cli compare / merge: the report of one or many output folders. Its files
 * (runs.csv, steps.csv and the Fig. 2 data of maps/, read and written) and its figures; the
 * tables are Compare_tables.cpp's.
 */
#include <acslam/evaluation/Compare.h>
#include <acslam/evaluation/Figures.h>
#include <mrpt/system/filesystem.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "evaluation/detail/compare_internal.h"

namespace acslam
{
namespace detail::compare
{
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
}  // namespace detail::compare

using namespace detail::compare;  // what the parts of Compare share: compare_internal.h

namespace
{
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

/** The lowest and the highest of the curves' peaks (their largest finite value), over the
 * curves with a positive peak. */
std::pair<double, double> peaks(const std::vector<Series>& series)
{
    double lowestPeak = std::numeric_limits<double>::infinity(), highestPeak = 0;
    for (const auto& s : series)
    {
        double peak = 0;
        for (double v : s.mean)
            if (std::isfinite(v)) peak = std::max(peak, v);
        if (peak > 0) lowestPeak = std::min(lowestPeak, peak);
        highestPeak = std::max(highestPeak, peak);
    }
    return {lowestPeak, highestPeak};
}

/** Whether a per-step figure of `series` needs a log y axis: when one curve's peak is more
 * than ten times another's (e.g. MRPT's RBPF on odometry, 100 m where the others stay within
 * metres), which would squash the others on a linear axis. */
bool wideRange(const std::vector<Series>& series)
{
    const auto [lowest, highest] = peaks(series);
    return highest > 10 * lowest;
}
/** The runs of the runs.csv files read back: datasets and methods in order of appearance, the
 * statistics of each column per dataset and method, the notes, and the rows themselves. */
struct RunRecords
{
    std::vector<std::string> datasets, methods;
    Stats stats;
    std::map<std::string, std::string> notes;  //!< by "dataset|method"
    std::vector<std::vector<std::string>> rows;
};

/** runs.csv of each of `inputDirs`, checked for duplicate runs. */
RunRecords readRuns(const std::vector<std::string>& inputDirs)
{
    RunRecords r;
    std::set<std::string> seen;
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
            if (std::find(r.datasets.begin(), r.datasets.end(), row[0]) == r.datasets.end())
                r.datasets.push_back(row[0]);
            if (std::find(r.methods.begin(), r.methods.end(), row[1]) == r.methods.end())
                r.methods.push_back(row[1]);
            for (size_t i = 3; i + 1 < kRunColumns.size(); i++)
                r.stats[row[0]][row[1]][kRunColumns[i]].add(toDouble(row[i]));
            // Landmark counts mean nothing without landmarks to compare with (none matched or
            // missed), in place or after the map fit.
            auto& st = r.stats[row[0]][row[1]];
            for (const std::string prefix : {"landmarks_", "map_fit_"})
                if (toDouble(row[runColumn(prefix + "matched")]) +
                        toDouble(row[runColumn(prefix + "missed")]) ==
                    0)
                    for (const char* k : {"matched", "missed", "spurious"})
                        st[prefix + k].v.pop_back();
            if (!row.back().empty()) r.notes[row[0] + "|" + row[1]] = row.back();
            r.rows.push_back(row);
        }
    }
    return r;
}

/** `rows` sorted by dataset, method and seed. */
void sortRuns(std::vector<std::vector<std::string>>& rows)
{
    std::sort(rows.begin(), rows.end(),
              [](const auto& a, const auto& b)
              {
                  return std::tie(a[0], a[1]) < std::tie(b[0], b[1]) ||
                         (std::tie(a[0], a[1]) == std::tie(b[0], b[1]) &&
                          std::stoul(a[2]) < std::stoul(b[2]));
              });
}

/** Per-step series of one method on one dataset over the seeds: error of every method
 * (Fig. 3), ACSLAM's particles and ESS, the filter's own 2 sigma (the consistency figure). */
struct PerStep
{
    std::vector<Stat> error, particles, ess, twoSigma;
    void grow(size_t k)
    {
        if (error.size() <= k)
            error.resize(k + 1), particles.resize(k + 1), ess.resize(k + 1), twoSigma.resize(k + 1);
    }
};
using PerSteps = std::map<std::string, std::map<std::string, PerStep>>;  //!< dataset, method

/** steps.csv of each of `inputDirs` as PerSteps; unless `sameDir`, their rows merged into
 * outDir's steps.csv. */
PerSteps readSteps(const std::vector<std::string>& inputDirs, const std::string& outDir,
                   bool sameDir)
{
    namespace fs = std::filesystem;
    PerSteps per;
    std::vector<std::vector<std::string>> allSteps;
    for (const auto& dir : inputDirs)
    {
        const std::string path = dir + "/steps.csv";
        const Table t = readCsv(path);
        const size_t cd = t.col("dataset", path), cm = t.col("method", path),
                     ck = t.col("step", path), ce = t.col("position_error_m", path),
                     cp = t.col("particles", path), cs = t.col("ess", path);
        // Each of kStepColumns in this file, or SIZE_MAX: a column it has not (a folder of an
        // older version, before position_2sigma_m), read and merged as "nan".
        std::vector<size_t> from;
        for (const auto& c : kStepColumns)
        {
            const auto it = std::find(t.header.begin(), t.header.end(), c);
            from.push_back(it == t.header.end() ? SIZE_MAX : size_t(it - t.header.begin()));
        }
        const size_t c2s =
            from[std::find(kStepColumns.begin(), kStepColumns.end(), "position_2sigma_m") -
                 kStepColumns.begin()];
        for (const auto& row : t.rows)
        {
            auto& ps = per[row[cd]][row[cm]];
            const size_t k = std::stoul(row[ck]);
            ps.grow(k);
            ps.error[k].add(toDouble(row[ce]));
            ps.particles[k].add(toDouble(row[cp]));
            ps.ess[k].add(toDouble(row[cs]));
            ps.twoSigma[k].add(c2s == SIZE_MAX ? kNaN : toDouble(row[c2s]));
            if (sameDir) continue;
            std::vector<std::string> merged;
            for (size_t i : from) merged.push_back(i == SIZE_MAX ? "nan" : row[i]);
            allSteps.push_back(merged);
        }
    }
    if (!sameDir)
    {
        fs::remove(fs::path(outDir) / "steps.csv");
        appendCsv(outDir + "/steps.csv", kStepColumns, allSteps);
    }
    return per;
}

/** The per-step figures' series of one dataset. */
struct DatasetSeries
{
    std::vector<Series> err, counts, consistency;
};

/** The series of dataset d: each method's error, its error and 2 sigma, its particle count. */
DatasetSeries datasetSeries(const std::string& d, const std::vector<std::string>& methods,
                            Stats& stats, PerSteps& per)
{
    DatasetSeries out;
    std::vector<Series>& err = out.err;
    std::vector<Series>& counts = out.counts;
    std::vector<Series>& consistency = out.consistency;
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
        s.bandLabel = "min..max over " + std::to_string(stats[d][m]["steps"].v.size()) + " seeds";
        err.push_back(s);
        // Every method with a covariance: its mean error and its mean 2 sigma, in its Fig. 3
        // colour, the 2 sigma dashed (dotted where colours repeat and its error is dashed).
        if (std::any_of(ps.twoSigma.begin(), ps.twoSigma.end(),
                        [](const Stat& k) { return !k.v.empty(); }))
        {
            const int colour = int(err.size() - 1);
            Series e, sigma;
            e.label = m + " error";
            sigma.label = m + " 2 sigma";
            for (size_t k = 0; k < ps.error.size(); k++)
            {
                e.mean.push_back(ps.error[k].mean());
                sigma.mean.push_back(ps.twoSigma[k].mean());
            }
            e.colour = sigma.colour = colour;
            sigma.style =
                size_t(colour) / kSeriesColours == 1 ? LineStyle::Dotted : LineStyle::Dashed;
            consistency.push_back(e);
            consistency.push_back(sigma);
        }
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
    return out;
}

/** The per-step figures (particles, Fig. 3, consistency) and the accuracy against CPU figure of
 * dataset d into outDir. */
void drawDatasetFigures(const std::string& d, const std::vector<std::string>& methods, Stats& stats,
                        PerSteps& per, const std::string& outDir)
{
    const DatasetSeries series = datasetSeries(d, methods, stats, per);
    const std::vector<Series>& err = series.err;
    const std::vector<Series>& counts = series.counts;
    const std::vector<Series>& consistency = series.consistency;
    if (!counts.empty())
        drawLinePlot("Particle count per step (mean over seeds), " + d, "step", "particles", counts,
                     outDir + "/fig_particles_" + fileSafe(d) + ".png");
    const bool logError = wideRange(err);
    drawLinePlot("Localization error per step, " + d, "step",
                 logError ? "position error [m], log scale" : "position error [m]", err,
                 outDir + "/fig3_error_vs_step_" + fileSafe(d) + ".png", 900, 500,
                 AxisScale::Linear, logError ? AxisScale::Log : AxisScale::Linear);
    // Whether each filter's stated uncertainty holds its error (the error below its 2
    // sigma). On a log axis, three decades below the highest peak at most: a 2 sigma that
    // collapses (FastSLAM1's particles all alike, 1e-8 m) runs off the bottom instead of
    // squashing the other curves.
    if (!consistency.empty())
    {
        const bool log = wideRange(consistency);
        drawLinePlot("Error and the filter's 2 sigma per step (mean over seeds), " + d, "step",
                     log ? "position error, 2 sigma [m], log scale" : "position error, 2 sigma [m]",
                     consistency, outDir + "/fig_consistency_" + fileSafe(d) + ".png", 900, 500,
                     AxisScale::Linear, log ? AxisScale::Log : AxisScale::Linear,
                     1e-3 * peaks(consistency).second);
    }
    drawLinePlot("Position RMSE against filter CPU (mean +-1 std over seeds), " + d,
                 "filter CPU of a run [s], log scale", "position RMSE [m]",
                 accuracyAgainstCpu(stats[d], methods),
                 outDir + "/fig_accuracy_cpu_" + fileSafe(d) + ".png", 900, 500, AxisScale::Log);
}

/** Fig. 2 of each method on dataset d, from the first input that has its map; unless `sameDir`,
 * the map copied into outDir/maps. */
void drawMapFigures(const std::string& d, const std::vector<std::string>& methods,
                    const std::vector<std::string>& inputDirs, const std::string& outDir,
                    bool sameDir)
{
    namespace fs = std::filesystem;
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
}  // namespace

std::string renderReport(const std::vector<std::string>& inputDirs, const std::string& outDir,
                         const std::string& reference)
{
    namespace fs = std::filesystem;
    fs::create_directories(outDir);
    RunRecords runs = readRuns(inputDirs);
    // runs.csv of the merged set (sorted), unless writing onto the only input.
    sortRuns(runs.rows);
    const bool sameDir = inputDirs.size() == 1 && fs::equivalent(inputDirs[0], outDir);
    if (!sameDir)
    {
        fs::remove(fs::path(outDir) / "runs.csv");
        appendCsv(outDir + "/runs.csv", kRunColumns, runs.rows);
        writeFile(outDir + "/reference.txt", reference + "\n");
    }
    const std::string loc =
        writeTables(runs.stats, runs.datasets, runs.methods, runs.notes, reference, outDir);
    PerSteps per = readSteps(inputDirs, outDir, sameDir);
    for (const auto& d : runs.datasets)
    {
        drawDatasetFigures(d, runs.methods, runs.stats, per, outDir);
        drawMapFigures(d, runs.methods, inputDirs, outDir, sameDir);
    }
    return loc;
}

}  // namespace acslam
