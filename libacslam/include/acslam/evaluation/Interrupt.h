// SPDX-License-Identifier: BSD-3-Clause
/** @file Interrupt.h
 * @brief A process-wide request to stop at the next step boundary, set by SIGINT or SIGTERM
 * (or by requestInterrupt()), so that an interrupted run still writes what it has done.
 *
 * The signal handler only stores the signal's number in a lock-free std::atomic (async-signal
 * safe); the work checks interruptRequested() between steps. The handler is installed with
 * SA_RESETHAND: a second signal of the same kind ends the process at once.
 */
#pragma once

#include <stdexcept>
#include <string>

namespace acslam
{
/** Installs the SIGINT and SIGTERM handlers (idempotent). A signal that is ignored when this is
 * called (e.g. SIGINT of a background job started by a non-interactive shell) stays ignored. */
void installInterruptHandlers();

/** True once a handled signal arrived or requestInterrupt() was called. */
bool interruptRequested();

/** The signal that requested the stop (SIGINT, SIGTERM), or 0 (none, or requestInterrupt()). */
int interruptSignal();

/** Requests a stop as the signal `signal` would (0: no signal). */
void requestInterrupt(int signal = 0);

/** Forgets any request (e.g. between tests). */
void clearInterrupt();

/** Thrown when work stopped early because of an interrupt request; what() says what was kept.
 */
class Interrupted : public std::runtime_error
{
public:
    Interrupted(const std::string& message, int signal)
        : std::runtime_error(message), m_signal(signal)
    {
    }
    int signal() const { return m_signal; }  //!< as interruptSignal()
    /** The exit code of a process ended by it: 128 + the signal, as the shell reports a process
     * the signal killed (130 for SIGINT, 143 for SIGTERM), or 1 without a signal. */
    int exitCode() const { return m_signal > 0 ? 128 + m_signal : 1; }

private:
    int m_signal = 0;
};

}  // namespace acslam
