// SPDX-License-Identifier: BSD-3-Clause
/** @file errors.h
 * @brief Private: one-line error text from exceptions that MRPT wrapped with call stacks.
 */
#pragma once

#include <mrpt/core/exceptions.h>

#include <exception>
#include <string>

namespace acslam::detail
{
/** The original message of `e`, without the call stack MRPT_START/MRPT_END append, on one
 * line. */
inline std::string innermostMessage(const std::exception& e)
{
    const auto* wrapped = dynamic_cast<const mrpt::ExceptionWithCallBackBase*>(&e);
    std::string msg = wrapped ? wrapped->originalWhat : std::string(e.what());
    std::string out;
    for (char ch : msg)
    {
        if (ch == '\n' || ch == '\r') ch = ' ';
        if (ch == ' ' && (out.empty() || out.back() == ' ')) continue;
        out += ch;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}
}  // namespace acslam::detail
