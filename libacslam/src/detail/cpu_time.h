// SPDX-License-Identifier: BSD-3-Clause
/** @file cpu_time.h
 * @brief Private: CPU time of the calling thread, for filter timings that exclude I/O.
 */
#pragma once

#include <ctime>

namespace acslam::detail
{
/** CPU time consumed by this thread [s]. */
inline double threadCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/** CPU time consumed by all threads of this process [s] (for runs with worker threads). */
inline double processCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
}  // namespace acslam::detail
