// SPDX-License-Identifier: BSD-3-Clause
/** @file cli.h
 * @brief Private: what acslam-cli's commands share (argument parsing, INI files, errors), and
 * the commands defined outside SlamApp.cpp (SlamApp_data.cpp: simulate, import, calibrate).
 */
#pragma once

#include <mrpt/3rdparty/tclap/CmdLine.h>
#include <mrpt/config/CConfigFileMemory.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace acslam::cli
{
/** What a parsed command runs: it writes its report to the stream. */
using Job = std::function<void(std::ostream&)>;

/** `path` made absolute against the working directory. */
std::string absolute(const std::string& path);
/** The whole text of a file; std::runtime_error naming it if it is missing or unreadable. */
std::string readTextFile(const std::string& path);
/** Whether --help or -h is among the arguments. */
bool wantsHelp(int argc, const char* const* argv);

/** The INI file of --ini, and the folder its relative paths are resolved against. */
struct IniFile
{
    mrpt::config::CConfigFileMemory content;
    std::string dir;
};
IniFile loadIni(const std::string& path);

/** The name a command's help and errors show: `acslam-cli COMMAND` (and a subcommand). */
std::string commandName(const char* const* argv, int first);
/** Parses `acslam-cli COMMAND args...` with TCLAP (the command's name, then its arguments,
 * from argv[first]); returns false when --help was given, with the usage text in `help`. A
 * parse failure throws std::invalid_argument with a one-line message. */
bool parseCommand(TCLAP::CmdLine& cmd, int argc, const char* const* argv, int first,
                  std::string& help);
/** The job that prints a command's --help. */
Job printHelp(const std::string& help);
/** SIGINT, SIGTERM, "signal N" or "interrupt". */
std::string signalName(int signal);

/** The integer `text` given to `option`, in lo..hi; else "OPTION TEXT: not a WHAT". */
long long parseInteger(const std::string& option, const std::string& text, long long lo,
                       long long hi, const char* what);
/** --seed's value, if given. */
std::optional<uint32_t> parseSeed(TCLAP::ValueArg<std::string>& arg);
/** A positive count given as `text` to `option`. */
size_t parseCount(const std::string& option, const std::string& text);
/** A duration given as `text` to `option`: a finite number of seconds >= 0, else
 * "OPTION TEXT: not a number of seconds >= 0". */
double parseSeconds(const std::string& option, const std::string& text);

/** acslam-cli simulate, import and calibrate (SlamApp_data.cpp). */
Job parseSimulate(int argc, const char* const* argv);
Job parseImport(int argc, const char* const* argv);
Job parseCalibrate(int argc, const char* const* argv);

}  // namespace acslam::cli
