// SPDX-License-Identifier: BSD-3-Clause
/** @file json.h
 * @brief Private: the values of the one-level JSON objects evaluation writes (metrics.json of
 * a run and of the floor).
 */
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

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

/** The keys and values of a one-level object, in the order written. */
using KeyValues = std::vector<std::pair<std::string, std::string>>;

/** `kv` as a JSON object, one key a line. */
inline std::string object(const KeyValues& kv)
{
    std::string out = "{\n";
    for (size_t i = 0; i < kv.size(); i++)
        out +=
            "  " + quoted(kv[i].first) + ": " + kv[i].second + (i + 1 < kv.size() ? ",\n" : "\n");
    return out + "}\n";
}

}  // namespace acslam::detail::json
