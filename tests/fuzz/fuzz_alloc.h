// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_alloc.h
 * @brief A live-heap budget for the throwing operator new of fuzz_alloc.cpp.
 */
#pragma once

#include <cstddef>

namespace acslam::fuzz
{
/** While one of these lives, a throwing operator new fails with std::bad_alloc once the heap
 * in use would exceed `megabytes`. MRPT's deserializer sizes containers from the file; a
 * std::deque (CActionCollection) is grown in 512-byte blocks, which no per-allocation cap
 * (max_allocation_size_mb) sees, so a 1 kB rawlog could otherwise ask for tens of gigabytes.
 * Not nestable; meant around the code that reads untrusted input. */
class HeapBudget
{
public:
    explicit HeapBudget(size_t megabytes);
    ~HeapBudget();
    HeapBudget(const HeapBudget&) = delete;
    HeapBudget& operator=(const HeapBudget&) = delete;
};
}  // namespace acslam::fuzz
