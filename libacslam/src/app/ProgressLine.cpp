// SPDX-License-Identifier: BSD-3-Clause
/** @file ProgressLine.cpp
 * @brief The progress line of long runs.
 */
#include <acslam/app/ProgressLine.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace acslam
{
ProgressLine::ProgressLine(std::ostream& out, bool enabled, double delay)
    : m_out(out), m_enabled(enabled), m_delay(delay), m_start(std::chrono::steady_clock::now())
{
}

ProgressLine::~ProgressLine()
{
    finish();
}

std::string ProgressLine::duration(double seconds)
{
    char buf[32];
    const long t = std::isfinite(seconds) && seconds > 0 ? std::lround(seconds) : 0;
    if (t >= 3600)
        std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t % 3600) / 60);
    else
        std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
    return buf;
}

void ProgressLine::update(size_t done, size_t total)
{
    if (!m_enabled) return;
    update(done, total,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count());
}

void ProgressLine::update(size_t done, size_t total, double elapsed)
{
    if (!m_enabled || elapsed < m_delay) return;
    if (m_drawn && elapsed - m_lastDraw < 0.1 && done < total) return;
    m_lastDraw = elapsed;
    constexpr int kWidth = 30;
    const int filled =
        total > 0 ? static_cast<int>(kWidth * std::min(done, total) / total) : kWidth;
    const std::string eta =
        done > 0 ? duration(elapsed * static_cast<double>(total - std::min(done, total)) /
                            static_cast<double>(done))
                 : std::string("?");
    char buf[160];
    std::snprintf(buf, sizeof(buf), "\r[%s%s] step %zu/%zu, %s elapsed, ETA %s   ",
                  std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done,
                  total, duration(elapsed).c_str(), eta.c_str());
    m_out << buf << std::flush;
    m_drawn = true;
}

void ProgressLine::finish()
{
    if (m_drawn) m_out << "\n" << std::flush;
    m_drawn = false;
    m_lastDraw = -1;
}

}  // namespace acslam
