// SPDX-License-Identifier: BSD-3-Clause
/** @file GroundTruth.cpp
 * @brief Reader for ground-truth robot paths.
 */
#include <acslam/GroundTruth.h>
#include <mrpt/system/filesystem.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace acslam
{
namespace
{
/** Numeric rows of a text file, comments (% or #) and blank lines skipped; `onRow` gets the
 * values and the 1-based line number. */
template <typename F>
void forEachRow(const std::string& path, F onRow)
{
    if (!mrpt::system::fileExists(path)) throw std::runtime_error(path + ": no such file");
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::string line;
    for (size_t lineNo = 1; std::getline(f, line); lineNo++)
    {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '%' || line[first] == '#') continue;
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
}  // namespace

std::vector<TPose2D> loadRobotPath(const std::string& path)
{
    std::vector<TPose2D> out;
    forEachRow(path,
               [&](const std::vector<double>& v, size_t lineNo)
               {
                   if (v.size() == 3)
                       out.push_back({v[0], v[1], v[2]});
                   else if (v.size() == 6)
                       out.push_back({v[0], v[1], v[3]});
                   else
                       throw std::runtime_error(path + ":" + std::to_string(lineNo) +
                                                ": expected 6 columns " +
                                                "(x y z yaw pitch roll) or 3 (x y yaw), found " +
                                                std::to_string(v.size()));
               });
    if (out.empty()) throw std::runtime_error(path + ": no ground-truth rows");
    return out;
}

std::vector<TPose2D> relativeToFirst(const std::vector<TPose2D>& path)
{
    std::vector<TPose2D> out;
    if (path.empty()) return out;
    const TPose2D& o = path.front();
    const double c = std::cos(o.phi), s = std::sin(o.phi);
    for (const auto& p : path)
    {
        const double dx = p.x - o.x, dy = p.y - o.y;
        out.push_back({c * dx + s * dy, -s * dx + c * dy, wrapAngle(p.phi - o.phi)});
    }
    return out;
}

}  // namespace acslam
