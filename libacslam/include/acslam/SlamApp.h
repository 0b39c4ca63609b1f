// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp.h
 * @brief The acslam-cli application as a library class: parses a command line, runs it.
 */
#pragma once

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/system/COutputLogger.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace acslam
{
/** `acslam-cli COMMAND [options]`. Commands: `run`. */
class SlamApp : public mrpt::system::COutputLogger
{
public:
    SlamApp();

    /** Parses the command line; throws std::invalid_argument on bad usage. After it,
     * `params` holds the INI with the command-line overrides applied. */
    void initialize(int argc, const char* const* argv);

    /** Runs the parsed command, printing a summary to `out`; throws on error. */
    void run(std::ostream& out);

    std::string command;                     //!< run | help
    mrpt::config::CConfigFileMemory params;  //!< the INI (with overrides)
    std::string iniDir = ".";                //!< base for the INI's relative paths
    std::string outDir;                      //!< --out
    bool dumpDefaults = false;               //!< --dump-defaults

    /** The top-level usage text. */
    static std::string usage();
};

/** The whole CLI: returns the process exit code, errors printed to `err` on one line. */
int cliMain(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace acslam
