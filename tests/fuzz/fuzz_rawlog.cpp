// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_rawlog.cpp
 * @brief libFuzzer target: the input is a rawlog file. acslam::readRawlog() must load it or
 * throw a std::exception; a loaded rawlog is replayed through acslam::FastSlamPdf for at most
 * kMaxSteps steps, which must also end in poses or an exception. Anything else (a crash, a
 * sanitizer report, a leak, a hang, a non-finite pose) is a finding.
 */
#include <acslam/data/RawlogReader.h>
#include <acslam/evaluation/SlamRun.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "fuzz_alloc.h"
#include "fuzz_common.h"

namespace
{
constexpr size_t kMaxSteps = 30;
/** Heap that reading one rawlog may use [MiB]: more is a std::bad_alloc (see fuzz_alloc.h). */
constexpr size_t kReadHeapBudgetMiB = 128;

/** This process's input file (readRawlog() takes a path), in $TMPDIR; removed at exit. */
const std::string& inputPath()
{
    static const std::string path = []
    {
        const auto p = std::filesystem::temp_directory_path() /
                       ("acslam_fuzz_rawlog_" + std::to_string(::getpid()) + ".rawlog");
        std::atexit([] { std::remove(inputPath().c_str()); });
        return p.string();
    }();
    return path;
}

bool writeInput(const uint8_t* data, size_t size)
{
    std::FILE* f = std::fopen(inputPath().c_str(), "wb");
    if (!f) return false;
    const bool ok = std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
}

/** The filter configuration, picked by the input's size so that every algorithm, with and
 * without landmark IDs, sees every kind of rawlog. */
acslam::SlamConfig configFor(size_t size)
{
    acslam::SlamConfig cfg;
    cfg.slam.algorithm = static_cast<acslam::Algorithm>(size % 4);
    cfg.slam.use_landmark_ids = (size / 4) % 2 == 1;
    cfg.pf.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
    cfg.pf.sampleSize = 6;
    cfg.slam.min_particles = 3;
    cfg.slam.max_particles = 8;
    return cfg;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (!writeInput(data, size))
    {
        std::perror(inputPath().c_str());
        std::abort();  // the harness, not the input: stop the run
    }
    acslam::Rawlog rawlog;
    try
    {
        const acslam::fuzz::HeapBudget budget(kReadHeapBudgetMiB);
        rawlog = acslam::readRawlog(inputPath());
    }
    catch (const std::exception&)
    {
        return 0;  // a clear error is the right outcome for bad input
    }
    acslam::ConfiguredFilter filter(configFor(size));  // random_seed 1
    try
    {
        for (size_t k = 0; k < rawlog.steps.size() && k < kMaxSteps; k++)
        {
            const acslam::Step& s = rawlog.steps[k];
            acslam::fuzz::step(filter.pf, filter.pdf, s.action.get(), s.frame.get(), k);
        }
    }
    catch (const std::exception&)
    {
    }
    return 0;
}
