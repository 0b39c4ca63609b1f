// SPDX-License-Identifier: BSD-3-Clause
/** @file calibration_internal.h
 * @brief What the calibrations of Calibration.h share (Calibration.cpp defines it): the median
 * (detail/median.h), option checks, and the numbers and Markdown tables of toMarkdown(). Private to
 * data/.
 */
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "detail/median.h"

namespace acslam::detail::calibration
{
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using acslam::detail::medianOf;  // detail/median.h

/** Throws std::invalid_argument(what) unless ok. */
void requireOption(bool ok, const std::string& what);

/** Throws std::invalid_argument when `dir` is empty, std::runtime_error when it is no folder. */
void requireFolder(const std::string& dir, const char* what);

inline double squared(double x)
{
    return x * x;
}

/** `x` with `decimals` decimals, "-" for NaN. */
std::string fixed(double x, int decimals);

/** A share as a percentage: "12.5 %". */
std::string percent(double share, int decimals = 1);

/** A Markdown table under a one-line heading. */
class Table
{
public:
    Table(std::string heading, std::vector<std::string> columns)
        : m_heading(std::move(heading)), m_columns(std::move(columns))
    {
    }
    void row(std::vector<std::string> cells) { m_rows.push_back(std::move(cells)); }
    std::string str() const
    {
        std::string s = "### " + m_heading + "\n\n" + line(m_columns) + "|";
        for (size_t k = 0; k < m_columns.size(); k++) s += k == 0 ? "---|" : "---:|";
        s += "\n";
        for (const auto& r : m_rows) s += line(r);
        return s + "\n";
    }

private:
    static std::string line(const std::vector<std::string>& cells)
    {
        std::string s = "|";
        for (const auto& c : cells) s += " " + c + " |";
        return s + "\n";
    }
    std::string m_heading;
    std::vector<std::string> m_columns;
    std::vector<std::vector<std::string>> m_rows;
};

}  // namespace acslam::detail::calibration
