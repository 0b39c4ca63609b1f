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
namespace
{
std::mutex mutex;
bool ended = false;  //!< (mutex)
}  // namespace

bool mrptGuiThreadEnded()
{
    std::lock_guard<std::mutex> lock(mutex);
    return ended;
}

bool endMrptGuiThread()
{
    using mrpt::gui::WxSubsystem;
    std::lock_guard<std::mutex> lock(mutex);
    if (ended) return true;
    // A wxWidgets application of its own runs its loop: none of MRPT's to end.
    if (!WxSubsystem::isConsoleApp()) return true;
    WxSubsystem::TWxMainThreadData& gui = WxSubsystem::GetWxMainThreadInstance();
    if (!gui.m_wxMainThreadId.joinable()) return true;  // never started
    ended = true;                                       // from here it cannot be started again
    // 999: the GUI thread closes its hidden main frame; wxWidgets then leaves its loop, cleans
    // up (MRPT's CWXMainFrame destructor resets oneInstance, so the shutdowner's own 999 is
    // dropped at exit) and fulfils m_done. Without the frame, wxWidgets failed to start (the
    // thread has returned, or is returning) or is still starting (MRPT gave up waiting).
    if (WxSubsystem::CWXMainFrame::oneInstance)
    {
        auto* request = new WxSubsystem::TRequestToWxMainThread[1];
        request->OPCODE = 999;
        WxSubsystem::pushPendingWxRequest(request);  // MRPT frees it
    }
    std::future<void> done = gui.m_done.get_future();
    if (done.wait_for(std::chrono::seconds(10)) != std::future_status::ready) return false;
    gui.m_wxMainThreadId.join();
    return true;
}
}  // namespace acslam::detail
