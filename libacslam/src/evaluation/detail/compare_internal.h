// SPDX-License-Identifier: BSD-3-Clause
/** @file compare_internal.h
 * @brief What the parts of Compare.h share: the records a comparison writes (runs.csv,
 * steps.csv, the Fig. 2 data of maps/) and how they are read back, and the statistics over
 * seeds the tables and figures are made of. Compare.cpp runs the jobs (and resumes them),
 * Compare_report.cpp reads the records and draws the figures, Compare_tables.cpp writes the
 * tables. Private to evaluation/.
 */
#pragma once

#include <acslam/evaluation/Figures.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace acslam::detail::compare
{
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** `x` as runs.csv writes it: "%.9g", "nan" when not finite. */
std::string num(double x);

/** A field of runs.csv or steps.csv: NaN for "" and "nan". */
double toDouble(const std::string& s);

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

/** The fields of one line of CSV (no quoting; '\r' dropped). */
std::vector<std::string> splitCsv(const std::string& line);

/** The CSV file at `path`; throws std::runtime_error naming the file (and line) if it cannot be
 * read or a row has another number of fields than the header. */
Table readCsv(const std::string& path);

/** Appends `rows` to the CSV file at `path`, `header` first when the file is new. */
void appendCsv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows);

/** Writes `text` into `path`; throws std::runtime_error naming the file if it cannot. */
void writeFile(const std::string& path, const std::string& text);

/** The whole file, or "" if it cannot be read. */
std::string readWhole(const std::string& path);

/** `s` with every character but letters, digits, '-' and '_' replaced by '_'. */
std::string fileSafe(std::string s);

/** The columns of runs.csv (one row a run, runRow() in Compare.cpp) and of steps.csv. */
extern const std::vector<std::string> kRunColumns;
extern const std::vector<std::string> kStepColumns;

/** The index of column `name` of kRunColumns. */
size_t runColumn(const std::string& name);

/** The Fig. 2 data of one run into maps/ (a text file), and back. */
void saveMapFigure(const MapFigure& f, const std::string& path);
MapFigure loadMapFigure(const std::string& path);

/** The finite values of one quantity over the seeds. */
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

/** Per dataset, method and runs.csv column: the values over the seeds. */
using Stats = std::map<std::string, std::map<std::string, std::map<std::string, Stat>>>;

/** Table 1 (localization) and Table 2 (runtime), one row per dataset and method of `stats` (in
 * the order of `datasets` and `methods`), into outDir's table_localization.{md,csv} and
 * table_runtime.{md,csv}; `notes` ("dataset|method": note) follow the method's name; the ratio
 * columns divide by `reference`. Returns table_localization.md's text. */
std::string writeTables(Stats& stats, const std::vector<std::string>& datasets,
                        const std::vector<std::string>& methods,
                        std::map<std::string, std::string>& notes, const std::string& reference,
                        const std::string& outDir);

}  // namespace acslam::detail::compare
