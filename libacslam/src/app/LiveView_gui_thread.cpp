// SPDX-License-Identifier: BSD-3-Clause
/** @file LiveView_gui_thread.cpp
 * @brief endMrptGuiThread(): MRPT's GUI thread ended before exit, as MRPT 2.5 does not.
 *
 * MRPT runs wxWidgets in a thread of its own (mrpt::gui::WxSubsystem) that it never ends: it
 * is built without WXSHUTDOWN_DO_IT_CLEAN, so at exit its static shutdowner pushes a shutdown
 * request (999) and sleeps 100 ms. By then exit() has already destroyed the request queue (a
 * function-local static, constructed when the first window opened, so destroyed before the
 * shutdowner), and the GUI thread still runs its 10 ms timer on it. This file needs
 * wxWidgets' headers (MRPT's WxSubsystem.h includes them); it calls only libmrpt-gui.
 */
#include "app/detail/gui_thread.h"

#include <mrpt/gui/WxSubsystem.h>

#include <chrono>
#include <future>
#include <mutex>

namespace acslam::detail
{
bool endMrptGuiThread()
{
    using mrpt::gui::WxSubsystem;
    static std::mutex mutex;
    static bool ended = false;
    std::lock_guard<std::mutex> lock(mutex);
    if (ended) return true;
    // A wxWidgets application of its own runs its loop: none of MRPT's to end.
    if (!WxSubsystem::isConsoleApp()) return true;
    WxSubsystem::TWxMainThreadData& gui = WxSubsystem::GetWxMainThreadInstance();
    if (!gui.m_wxMainThreadId.joinable() || !WxSubsystem::CWXMainFrame::oneInstance)
        return true;  // never started, or its wxWidgets failed to start (it then returned)
    // 999: the GUI thread closes its hidden main frame; wxWidgets then leaves its loop, cleans
    // up (MRPT's CWXMainFrame destructor resets oneInstance, so the shutdowner's own 999 is
    // dropped at exit) and fulfils m_done.
    auto* request = new WxSubsystem::TRequestToWxMainThread[1];
    request->OPCODE = 999;
    WxSubsystem::pushPendingWxRequest(request);  // MRPT frees it
    std::future<void> done = gui.m_done.get_future();
    if (done.wait_for(std::chrono::seconds(10)) != std::future_status::ready) return false;
    gui.m_wxMainThreadId.join();
    ended = true;
    return true;
}
}  // namespace acslam::detail
