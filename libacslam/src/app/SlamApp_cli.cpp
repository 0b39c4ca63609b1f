// SPDX-License-Identifier: BSD-3-Clause
/** @file SlamApp_cli.cpp
 * @brief What acslam-cli's commands share: argument parsing, INI files, errors (detail/cli.h).
 */
#include <mrpt/system/filesystem.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/detail/cli.h"

namespace acslam::cli
{
namespace
{
/** TCLAP output that turns a parse failure into an exception (one-line error). */
struct ThrowingOutput : public TCLAP::StdOutput
{
    void failure(TCLAP::CmdLineInterface&, TCLAP::ArgException& e) override
    {
        const std::string id = e.argId();
        const bool named = id.find_first_not_of(' ') != std::string::npos;
        throw std::invalid_argument((named ? id + ": " : std::string()) + e.error() +
                                    " (try --help)");
    }
};
}  // namespace

std::string absolute(const std::string& path)
{
    if (path.empty() || path.front() == '/') return path;
    return mrpt::system::getcwd() + "/" + path;
}

std::string readTextFile(const std::string& path)
{
    if (!mrpt::system::fileExists(path)) throw std::runtime_error(path + ": no such file");
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path + ": cannot open");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

bool wantsHelp(int argc, const char* const* argv)
{
    for (int i = 1; i < argc; i++)
    {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") return true;
    }
    return false;
}

IniFile loadIni(const std::string& path)
{
    IniFile f;
    f.content.setContent(readTextFile(path));
    f.dir = mrpt::system::extractFileDirectory(absolute(path));
    if (f.dir.empty()) f.dir = ".";
    return f;
}

/** The name a command's help and errors show: `acslam-cli COMMAND` (and a subcommand). */
std::string commandName(const char* const* argv, int first)
{
    std::string name = "acslam-cli";
    for (int i = 1; i < first; i++) name += std::string(" ") + argv[i];
    return name;
}

/** Parses `acslam-cli COMMAND args...` with TCLAP (the command's name, then its arguments,
 * from argv[first]); returns false when --help was given, with the usage text in `help`. */
bool parseCommand(TCLAP::CmdLine& cmd, int argc, const char* const* argv, int first,
                  std::string& help)
{
    ThrowingOutput output;
    delete cmd.getOutput();  // TCLAP's own default output: setOutput() would leak it
    cmd.setOutput(&output);
    const std::string name = commandName(argv, first);
    cmd.getProgramName() = name;  // TCLAP names the program only once it parses
    std::vector<const char*> args{name.c_str()};
    for (int i = first; i < argc; i++) args.push_back(argv[i]);
    if (wantsHelp(argc, argv))
    {
        // TCLAP prints its usage to std::cout: capture it, so that it goes to cliMain's `out`.
        std::ostringstream text;
        struct Restore
        {
            std::streambuf* previous;
            ~Restore() { std::cout.rdbuf(previous); }
        } restore{std::cout.rdbuf(text.rdbuf())};
        TCLAP::StdOutput().usage(cmd);
        help = text.str();
        return false;
    }
    cmd.parse(static_cast<int>(args.size()), args.data());
    return true;
}

/** The job that prints a command's --help. */
std::function<void(std::ostream&)> printHelp(const std::string& help)
{
    return [help](std::ostream& o) { o << help; };
}

std::string signalName(int signal)
{
    if (signal == SIGINT) return "SIGINT";
    if (signal == SIGTERM) return "SIGTERM";
    return signal > 0 ? "signal " + std::to_string(signal) : "interrupt";
}

/** The integer `text` given to `option`, in lo..hi; else "OPTION TEXT: not a WHAT". */
long long parseInteger(const std::string& option, const std::string& text, long long lo,
                       long long hi, const char* what)
{
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < lo || v > hi)
        throw std::invalid_argument(option + " " + text + ": not a " + what);
    return v;
}

std::optional<uint32_t> parseSeed(TCLAP::ValueArg<std::string>& arg)
{
    if (!arg.isSet()) return std::nullopt;
    return static_cast<uint32_t>(
        parseInteger("--seed", arg.getValue(), 0, 0xffffffffLL, "non-negative integer"));
}

/** A positive count given as `text` to `option`. */
size_t parseCount(const std::string& option, const std::string& text)
{
    return static_cast<size_t>(
        parseInteger(option, text, 1, std::numeric_limits<long long>::max(), "positive integer"));
}

/** A duration given as `text` to `option`: a finite number of seconds >= 0, else
 * "OPTION TEXT: not a number of seconds >= 0". */
double parseSeconds(const std::string& option, const std::string& text)
{
    char* end = nullptr;
    const double s = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(s >= 0) || !std::isfinite(s))
        throw std::invalid_argument(option + " " + text + ": not a number of seconds >= 0");
    return s;
}

}  // namespace acslam::cli
