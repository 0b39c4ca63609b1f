// SPDX-License-Identifier: BSD-3-Clause
/** @file gui_thread.h
 * @brief The end of MRPT's GUI thread (wxWidgets), which the live view's window starts.
 */
#pragma once

namespace acslam::detail
{
/** Ends MRPT's GUI thread, if it runs, and waits (a few seconds at most) until it has cleaned
 * up and returned; returns whether it has (true also when it never ran). Call it from the main
 * thread once no MRPT window is left, before the process exits: left running, the thread still
 * polls MRPT's request queue while exit() destroys that queue, and MRPT's own exit-time
 * shutdown then pushes its last request into the destroyed queue (heap corruption: "corrupted
 * double-linked list"). MRPT's GUI thread cannot be started again afterwards. */
bool endMrptGuiThread();

/** True once endMrptGuiThread() has ended the thread (or found it ended): no MRPT window can
 * open in this process any more. */
bool mrptGuiThreadEnded();
}  // namespace acslam::detail
