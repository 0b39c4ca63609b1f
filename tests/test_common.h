// SPDX-License-Identifier: BSD-3-Clause
/** @file test_common.h
 * @brief Shared helpers of the Catch2 tests.
 */
#pragma once

#if __has_include(<catch2/catch_test_macros.hpp>)  // Catch2 v3
#include <catch2/catch_test_macros.hpp>
#include <catch2/matchers/catch_matchers_floating_point.hpp>
#else
#include <catch2/catch.hpp>  // Catch2 v2 (Debian 12)
#endif

#include <acslam/app/SlamApp.h>
#include <mrpt/system/filesystem.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace acslam::test
{
/** MRPT's kf-slam demo, from package mrpt-common. */
inline const std::string kDemoRawlog = std::string(ACSLAM_MRPT_DATASETS) + "/kf-slam_demo.rawlog";
inline const std::string kDemoGroundTruth =
    std::string(ACSLAM_MRPT_DATASETS) + "/kf-slam_demo_ground_truth_robot_path.txt";

/** Runs acslam-cli in-process: its exit code, stdout in `out`, stderr in `err`. */
inline int cli(const std::vector<std::string>& args, std::string& out, std::string& err)
{
    std::vector<const char*> argv{"acslam-cli"};
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream o, e;
    const int rc = cliMain(static_cast<int>(argv.size()), argv.data(), o, e);
    out = o.str();
    err = e.str();
    return rc;
}

/** The same, stdout dropped. */
inline int cli(const std::vector<std::string>& args, std::string& err)
{
    std::string out;
    return cli(args, out, err);
}

/** Fails loudly (Catch2 v2 has no SKIP) when the demo dataset is not installed. */
/** ../shared/datasets (the real data): ACSLAM_SHARED_DATASETS from the environment if set (so
 * its absence can be tried: ACSLAM_SHARED_DATASETS=/nowhere ctest -R real-data), else the
 * build's. */
inline std::string sharedDatasets()
{
    const char* env = std::getenv("ACSLAM_SHARED_DATASETS");
    return env && *env ? env : ACSLAM_SHARED_DATASETS;
}

/** Whether a test's data is present; when it is not, the test is skipped, never passed: under
 * CTest (tests/CMakeLists.txt sets ACSLAM_SKIP_CODE and the same SKIP_RETURN_CODE) the test
 * process ends with that code, which CTest counts as skipped; run by hand, it warns and the
 * caller returns. Use: if (!dataPresent(exists(f), f)) return; */
inline bool dataPresent(bool present, const std::string& what)
{
    if (present) return true;
    std::cout << "SKIPPED: " << what << " absent" << std::endl;
    if (const char* code = std::getenv("ACSLAM_SKIP_CODE"))
    {
        std::fflush(nullptr);
        std::_Exit(std::atoi(code));  // Catch2 2.x has no skip: the code CTest reads as one
    }
    WARN(what << " absent, skipped");
    return false;
}

inline void requireDemoDataset()
{
    INFO("needs " << kDemoRawlog << " (apt-get install mrpt-common)");
    REQUIRE(mrpt::system::fileExists(kDemoRawlog));
}

/** A fresh temporary directory for one test case. */
inline std::string tempDir(const std::string& name)
{
    const std::string d = mrpt::system::getTempFileName() + "_" + name;
    mrpt::system::createDirectory(d);
    return d;
}

/** The whole content of a file ("" if it cannot be read). */
inline std::string slurp(const std::string& path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

/** True if `haystack` contains `needle`. */
inline bool contains(const std::string& haystack, const std::string& needle)
{
    return haystack.find(needle) != std::string::npos;
}
}  // namespace acslam::test
