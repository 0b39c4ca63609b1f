// SPDX-License-Identifier: BSD-3-Clause
/** @file Interrupt.cpp
 * @brief SIGINT / SIGTERM handlers that only record the request.
 */
#include <acslam/evaluation/Interrupt.h>

#include <atomic>
#include <csignal>

#include <signal.h>

namespace acslam
{
namespace
{
/** 0: no request; > 0: the signal; -1: requestInterrupt() without a signal. */
std::atomic<int> g_request{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void onInterruptSignal(int signal)
{
    g_request.store(signal, std::memory_order_relaxed);
}

void install(int signal)
{
    struct sigaction previous
    {
    };
    if (sigaction(signal, nullptr, &previous) != 0) return;
    if (previous.sa_handler == SIG_IGN || previous.sa_handler == onInterruptSignal) return;
    struct sigaction action
    {
    };
    action.sa_handler = onInterruptSignal;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: blocking reads carry on; SA_RESETHAND: a second signal ends the process.
    action.sa_flags = SA_RESTART | SA_RESETHAND;
    sigaction(signal, &action, nullptr);
}
}  // namespace

void installInterruptHandlers()
{
    install(SIGINT);
    install(SIGTERM);
}

bool interruptRequested()
{
    return g_request.load(std::memory_order_relaxed) != 0;
}

int interruptSignal()
{
    const int r = g_request.load(std::memory_order_relaxed);
    return r > 0 ? r : 0;
}

void requestInterrupt(int signal)
{
    g_request.store(signal > 0 ? signal : -1, std::memory_order_relaxed);
}

void clearInterrupt()
{
    g_request.store(0, std::memory_order_relaxed);
}

}  // namespace acslam
