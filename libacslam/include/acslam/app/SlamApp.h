// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp.h
 * @brief The acslam-cli application as a library class: parses a command line, runs it.
 */
#pragma once

#include <mrpt/system/COutputLogger.h>

#include <functional>
#include <iosfwd>
#include <string>

namespace acslam
{
/** `acslam-cli COMMAND [options]`. Commands: `run`, `simulate`. */
class SlamApp : public mrpt::system::COutputLogger
{
public:
    SlamApp();

    /** Parses the command line; throws std::invalid_argument on bad usage. */
    void initialize(int argc, const char* const* argv);

    /** Runs the parsed command, printing a summary to `out`; throws on error. */
    void run(std::ostream& out);

    /** The top-level usage text. */
    static std::string usage();

private:
    std::function<void(std::ostream&)> m_job;  //!< the parsed command
};

/** The whole CLI: returns the process exit code, errors printed to `err` on one line. */
int cliMain(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace acslam
