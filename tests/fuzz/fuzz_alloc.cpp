// SPDX-License-Identifier: BSD-3-Clause
/** @file fuzz_alloc.cpp
 * @brief Throwing operator new that fails with std::bad_alloc under AddressSanitizer, and the
 * live-heap budget of fuzz_alloc.h.
 *
 * ASan's own throwing operator new (compiler-rt 14) reports "out of memory" and aborts when its
 * allocator refuses a request, even with allocator_may_return_null=1. MRPT's deserializer sizes
 * vectors from the file, so garbage input asks for gigabytes; without ASan that is a
 * std::bad_alloc, which readRawlog() turns into an error naming the entry. These definitions
 * replace ASan's (weak) throwing forms by its nothrow forms plus a throw, so that with
 * allocator_may_return_null=1 and max_allocation_size_mb (scripts/fuzz.sh) a huge request is a
 * std::bad_alloc again. Memory still comes from ASan's allocator, tagged new or new[] as before,
 * so ASan's deallocation-mismatch checks keep working; the operator delete forms stay ASan's.
 */
#include "fuzz_alloc.h"

#include <sanitizer/allocator_interface.h>

#include <atomic>
#include <cstddef>
#include <new>

namespace
{
std::atomic<size_t> g_budgetBytes{0};  //!< 0: no budget
std::atomic<unsigned> g_calls{0};

/** Throws when a budget is set and the heap in use plus `size` exceeds it. The heap is
 * measured on every 256th call and for every request of 1 MiB or more, so the budget may be
 * overshot by at most 256 small blocks. */
void checkBudget(size_t size)
{
    const size_t budget = g_budgetBytes.load(std::memory_order_relaxed);
    if (budget == 0) return;
    if (size < (size_t{1} << 20) && (g_calls.fetch_add(1, std::memory_order_relaxed) & 255) != 0)
        return;
    if (size > budget || __sanitizer_get_current_allocated_bytes() > budget - size)
        throw std::bad_alloc();
}
}  // namespace

namespace acslam::fuzz
{
HeapBudget::HeapBudget(size_t megabytes)
{
    g_budgetBytes = megabytes << 20;
}
HeapBudget::~HeapBudget()
{
    g_budgetBytes = 0;
}
}  // namespace acslam::fuzz

void* operator new(std::size_t size)
{
    checkBudget(size);
    if (void* p = ::operator new(size, std::nothrow)) return p;
    throw std::bad_alloc();
}

void* operator new[](std::size_t size)
{
    checkBudget(size);
    if (void* p = ::operator new[](size, std::nothrow)) return p;
    throw std::bad_alloc();
}

void* operator new(std::size_t size, std::align_val_t align)
{
    checkBudget(size);
    if (void* p = ::operator new(size, align, std::nothrow)) return p;
    throw std::bad_alloc();
}

void* operator new[](std::size_t size, std::align_val_t align)
{
    checkBudget(size);
    if (void* p = ::operator new[](size, align, std::nothrow)) return p;
    throw std::bad_alloc();
}
