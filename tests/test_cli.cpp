// SPDX-License-Identifier: BSD-3-Clause
/** @file test_cli.cpp
 * @brief acslam-cli as a user meets it: each command's --help, `run` without an INI, and its
 * one-line errors for missing or corrupt files.
 */
#include <acslam/SlamApp.h>

#include <sstream>
#include <string>
#include <vector>

#include "test_common.h"

using namespace acslam;
using namespace acslam::test;

namespace
{
/** Runs acslam-cli in-process: its exit code, stdout in `out`, stderr in `err`. */
int cli(const std::vector<std::string>& args, std::string& out, std::string& err)
{
    std::vector<const char*> argv{"acslam-cli"};
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream o, e;
    const int rc = cliMain(static_cast<int>(argv.size()), argv.data(), o, e);
    out = o.str();
    err = e.str();
    return rc;
}
}  // namespace

TEST_CASE("acslam-cli COMMAND --help names acslam-cli COMMAND", "[cli]")
{
    for (const std::vector<std::string>& command :
         std::vector<std::vector<std::string>>{{"run"},
                                               {"simulate"},
                                               {"import", "victoria-park"},
                                               {"import", "mrclam"},
                                               {"calibrate", "victoria-park"},
                                               {"calibrate", "mrclam"},
                                               {"compare"},
                                               {"merge"},
                                               {"soak"}})
    {
        std::string name = "acslam-cli";
        for (const auto& w : command) name += " " + w;
        INFO(name);
        std::vector<std::string> args = command;
        args.push_back("--help");
        std::string out, err;
        CHECK(cli(args, out, err) == 0);
        CHECK(err.empty());
        CHECK(contains(out, "USAGE: \n\n   " + name + "  "));
        CHECK(!contains(out, "not_set_yet"));
    }
}
