// SPDX-License-Identifier: BSD-3-Clause
/** @file json.h
 * @brief Private: the values of the one-level JSON objects evaluation writes (metrics.json of
 * a run and of the floor).
 */
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace acslam::detail::json
{
/** A number as JSON: "%.9g", null when not finite. */
inline std::string num(double x)
{
    if (!std::isfinite(x)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return buf;
}

/** A string as JSON, '"' and '\' escaped. */
inline std::string quoted(const std::string& s)
{
    std::string o = "\"";
    for (char ch : s)
    {
        if (ch == '"' || ch == '\\') o += '\\';
        o += ch;
    }
    return o + "\"";
}

}  // namespace acslam::detail::json
