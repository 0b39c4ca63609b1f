// SPDX-License-Identifier: BSD-3-Clause
/** @file ProgressLine.h
 * @brief A progress line with an ETA, redrawn in place on a terminal, for work that takes a
 * while (`acslam-cli run` on a large map).
 */
#pragma once

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace acslam
{
/** `[#####.........] step 120/2000, 0m02s elapsed, ETA 0m31s`, redrawn with '\r' on `out`.
 * Nothing is drawn unless `enabled` (meant: `out` is a terminal), nor before `delay` seconds
 * have passed since construction (quick work stays quiet), nor more often than every 0.1 s. */
class ProgressLine
{
public:
    ProgressLine(std::ostream& out, bool enabled, double delay = 1.0);
    ~ProgressLine();  //!< finish()

    /** `done` of `total` units of work, now. */
    void update(size_t done, size_t total);
    /** The same at `elapsed` seconds since the start (tests give the time). */
    void update(size_t done, size_t total, double elapsed);
    /** Ends the line (a newline) if anything was drawn; later updates start a new one. */
    void finish();
    bool drawn() const { return m_drawn; }  //!< whether anything was drawn since finish()

    /** `XmYYs`, or `XhYYm` from an hour on. */
    static std::string duration(double seconds);

private:
    std::ostream& m_out;
    bool m_enabled;
    double m_delay;
    std::chrono::steady_clock::time_point m_start;
    double m_lastDraw = -1;  //!< elapsed time of the last redraw [s]
    bool m_drawn = false;
};

}  // namespace acslam
