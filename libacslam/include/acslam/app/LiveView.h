// SPDX-License-Identifier: BSD-3-Clause
/** @file LiveView.h
 * @brief A run drawn while it runs (acslam-cli run --live), as MRPT's kf-slam and rbpf-slam
 * show theirs (SHOW_3D_LIVE): an mrpt::gui::CDisplayWindow3D showing mapScene() of the state
 * after every N steps, with the step and particle count as text.
 *
 * Keys in the window: space pauses and resumes, f makes the camera follow the run again after
 * it was moved with the mouse. Closing the window stops the run (the caller keeps its outputs,
 * as after SIGINT).
 */
#pragma once

#include <acslam/evaluation/SlamRun.h>

#include <cstddef>
#include <memory>
#include <string>

namespace acslam
{
/** How a LiveView draws and ends. */
struct LiveViewOptions
{
    /** A redraw is due every `every` steps (>= 1), and at the first and last step. Drawing
     * never holds the filter up: a due redraw is skipped while the window has not yet taken the
     * previous frame, or until three times the last redraw's cost has passed since it (drawing
     * then takes at most a quarter of the run's time). */
    size_t every = 1;
    /** After the run, showResult() waits for a key in the window or its closing (< 0), or shows
     * the finished run this long [s] (>= 0; ACSLAM_LIVE_HOLD_S in acslam-cli, for scripts). */
    double holdSeconds = -1;
    /** Wall-clock time each step takes at least [s] (>= 0; `run --live-pace`): onStep()
     * returns no sooner than this after the previous step's onStep() returned, so that a person
     * can follow a short run step by step. 0: full speed. */
    double pace = 0;
    unsigned width = 1000;  //!< window width [px]
    unsigned height = 750;  //!< window height [px]
};

/** The window of a run under way: give viewer() to runSlam(), then showResult() the result. */
class LiveView
{
public:
    /** Opens the window, titled `title`, for a run over `inputs` (kept by reference: they must
     * outlive the view). Throws std::runtime_error with a one-line message naming the problem
     * when there is no display (requireDisplay()) or MRPT cannot create the window there. The
     * destructor closes the window once its last frame is on screen, then ends MRPT's GUI
     * thread, so that it does not run on while the process exits (MRPT 2.5 leaves it running,
     * and its exit-time shutdown then corrupts the heap). Hence one LiveView per process: a
     * second one throws std::logic_error. */
    LiveView(const RunInputs& inputs, const std::string& title,
             const LiveViewOptions& options = {});
    ~LiveView();
    LiveView(const LiveView&) = delete;
    LiveView& operator=(const LiveView&) = delete;

    /** One step of the run: redraws when due (mapFigureOf(view, ...) through mapScene(); see
     * LiveViewOptions::every), handles the keys, keeps LiveViewOptions::pace, and while paused
     * waits ("PAUSED" shown). Returns false, stopping the run, once the window is closed, or if
     * an interrupt (SIGINT, SIGTERM) arrives while paused. */
    bool onStep(const StepView& view);

    /** onStep() as a runSlam() StepViewer (this view must outlive the run). */
    StepViewer viewer();

    /** Draws the finished (or stopped) run as map.png draws it (mapFigureOf(result, ...)), then
     * waits as LiveViewOptions::holdSeconds says, unless the window is closed or an interrupt
     * (SIGINT, SIGTERM) was requested; one arriving while it waits ends the wait. */
    void showResult(const SlamResult& result);

    /** True once the user closed the window. */
    bool closed() const;

    /** Throws std::runtime_error (one line) unless an X display can be opened: DISPLAY set, and
     * an X server answering there within 5 s (one that is still starting is waited for). */
    static void requireDisplay();

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace acslam
