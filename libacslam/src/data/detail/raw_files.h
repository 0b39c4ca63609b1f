// SPDX-License-Identifier: BSD-3-Clause
/** @file raw_files.h
 * @brief Private helper: paths of raw dataset files and checks of their rows, with one-line
 * errors naming file and line (used with forEachRow of text_rows.h).
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace acslam::detail
{
/** "path:line: ", the prefix of an error about one line. */
inline std::string at(const std::string& path, size_t line)
{
    return path + ":" + std::to_string(line) + ": ";
}

/** A number as text, up to 15 significant digits. */
inline std::string number(double x)
{
    std::ostringstream o;
    o.precision(15);
    o << x;
    return o.str();
}

/** `name` inside folder `dir`. */
inline std::string inDir(const std::string& dir, const std::string& name)
{
    if (dir.empty() || dir.back() == '/') return dir + name;
    return dir + "/" + name;
}

/** A row must have `n` values (`names` lists them for the error). */
inline void requireColumns(const std::vector<double>& v, size_t n, const char* names,
                           const std::string& path, size_t line)
{
    if (v.size() != n)
        throw std::runtime_error(at(path, line) + "expected " + std::to_string(n) + " columns (" +
                                 names + "), found " + std::to_string(v.size()));
}

/** The header of a CSV must name `n` columns (forEachRow skips it unchecked). */
inline void requireCsvHeader(const std::string& path, size_t n, const char* names)
{
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": no such file");
    std::string line;
    for (size_t lineNo = 1; std::getline(f, line); lineNo++)
    {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '%' || line[first] == '#') continue;
        const size_t found = std::count(line.begin(), line.end(), ',') + 1;
        char* end = nullptr;
        std::strtod(line.c_str() + first, &end);
        if (end != line.c_str() + first)
            throw std::runtime_error(at(path, lineNo) + "expected a header line (" + names +
                                     "), found numbers");
        if (found != n)
            throw std::runtime_error(at(path, lineNo) + "header has " + std::to_string(found) +
                                     " columns, expected " + std::to_string(n) + " (" + names +
                                     ")");
        return;
    }
    throw std::runtime_error(path + ": empty file");
}

/** A value that must be a whole number in [lo, hi]. */
inline long long integerIn(double x, long long lo, long long hi, const char* what,
                           const std::string& path, size_t line)
{
    if (x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
        throw std::runtime_error(at(path, line) + what + " " + number(x) +
                                 " is not an integer in " + std::to_string(lo) + ".." +
                                 std::to_string(hi));
    return static_cast<long long>(x);
}

/** Times must increase (`strictly`) or at least not go backwards. */
inline void requireIncreasing(double previous, double t, bool strictly, const std::string& path,
                              size_t line)
{
    if (strictly ? !(t > previous) : !(t >= previous))
        throw std::runtime_error(at(path, line) + "time " + number(t) +
                                 (strictly ? " does not increase" : " goes backwards") +
                                 " (previous " + number(previous) + ")");
}

}  // namespace acslam::detail
