// SPDX-License-Identifier: BSD-3-Clause
/** @file text_rows.h
 * @brief Private helper: numeric rows of a text file, with errors naming file and line.
 */
#pragma once

#include <mrpt/system/filesystem.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace acslam::detail
{
/** Numeric rows of a text file, comments (% or #) and blank lines skipped; `onRow` gets the
 * values and the 1-based line number. `csv`: values separated by commas, and the first
 * non-comment line is a header. */
template <typename F>
inline void forEachRow(const std::string& path, F onRow, bool csv = false)
{
    if (!mrpt::system::fileExists(path)) throw std::runtime_error(path + ": no such file");
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::string line;
    bool header = csv;
    for (size_t lineNo = 1; std::getline(f, line); lineNo++)
    {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '%' || line[first] == '#') continue;
        if (header)
        {
            header = false;
            continue;
        }
        if (csv)
            for (char& ch : line)
                if (ch == ',') ch = ' ';
        std::istringstream ss(line);
        std::vector<double> v;
        std::string tok;
        while (ss >> tok)
        {
            char* end = nullptr;
            const double x = std::strtod(tok.c_str(), &end);
            if (*end != '\0' || !std::isfinite(x))
                throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": '" + tok +
                                         "' is not a finite number");
            v.push_back(x);
        }
        onRow(v, lineNo);
    }
}

}  // namespace acslam::detail
