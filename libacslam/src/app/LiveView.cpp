// SPDX-License-Identifier: BSD-3-Clause
/** @file LiveView.cpp
 * @brief The live view: MRPT's 3D window fed with mapScene() of the run's state.
 *
 * Threads: MRPT runs the window in its own wxWidgets thread (the GUI thread), which renders
 * the window's scene while holding the scene's lock. The filter's thread builds each frame's
 * scene and leaves it in a slot; a function posted to the GUI thread swaps it in and points
 * the camera. So the filter never waits for a render, every OpenGL object is created and
 * released by the GUI thread, a frame that was never shown is simply dropped, and the window's
 * canvas (camera, repaints, image capture) is touched by the GUI thread only.
 *
 * Lifetimes: a posted function holds the slot (a shared_ptr), not the view, and touches the
 * window only under the slot's lock while the slot still names it; the view clears that name
 * before it destroys the window. A function that runs late, or never (posted as the window
 * closed), thus never meets a destroyed window or view. The last view ends MRPT's GUI thread
 * (detail::endMrptGuiThread()), so that it does not run on while the process exits.
 */
#include <acslam/app/LiveView.h>
#include <acslam/evaluation/Interrupt.h>
#include <acslam/evaluation/RunMap.h>
#include <mrpt/gui/CDisplayWindow3D.h>
#include <mrpt/opengl/COpenGLViewport.h>
#include "app/detail/gui_thread.h"

#include <X11/Xlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace acslam
{
namespace
{
using Clock = std::chrono::steady_clock;
constexpr auto kPoll = std::chrono::milliseconds(10);  //!< polling while waiting
/** A redraw is skipped unless this many times the last one's cost has passed since it: drawing
 * takes at most a quarter of the run's time. */
constexpr double kDrawShare = 3.0;
/** How long requireDisplay() waits for the X server named by DISPLAY to answer [s]. */
constexpr double kDisplayWaitSeconds = 5.0;

/** The camera the view last set, to notice when the user moved it. */
struct Camera
{
    float x = 0, y = 0, zoom = 1, azimuth = -90, elevation = 90;
    bool near(const Camera& o) const
    {
        const auto close = [](float a, float b)
        { return std::abs(a - b) <= 1e-3f * (1 + std::abs(a)); };
        return close(x, o.x) && close(y, o.y) && close(zoom, o.zoom) && close(azimuth, o.azimuth) &&
               close(elevation, o.elevation);
    }
};

/** Waits until done() or `seconds` have passed; returns done(). */
template <class Done>
bool waitFor(Done done, double seconds)
{
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (!done())
    {
        if (Clock::now() >= until) return false;
        std::this_thread::sleep_for(kPoll);
    }
    return true;
}

/** What the view and the functions it posts to the GUI thread share. */
struct GuiSlot
{
    std::mutex mutex;
    /** The window, while the view has it; null once the view lets it go (mutex). */
    mrpt::gui::CDisplayWindow3D* window = nullptr;
    mrpt::opengl::COpenGLScene::Ptr pending;  //!< built, not yet swapped in (mutex)
    MapFrame pendingFrame;                    //!< what the pending scene shows (mutex)
    bool posted = false;             //!< a swap is posted to the GUI thread and has not run (mutex)
    double aspect = 4.0 / 3;         //!< the window's width / height
    std::atomic<bool> follow{true};  //!< the camera frames the run at each swap
    std::atomic<bool> refollow{false};  //!< 'f' pressed: frame the run again from the next swap
    // The GUI thread's only:
    Camera camera;  //!< as last set (follow)
    bool cameraSet = false;

    /** GUI thread: the camera, looking down on `b` (the frame map.png draws), unless the user
     * moved it since it was last set. */
    void frame(mrpt::gui::CDisplayWindow3D& w, const MapFrame& b)
    {
        if (refollow.exchange(false)) follow = true, cameraSet = false;
        Camera now;
        float z = 0;
        w.getCameraPointingToPoint(now.x, now.y, z);
        now.zoom = w.getCameraZoom();
        now.azimuth = w.getCameraAzimuthDeg();
        now.elevation = w.getCameraElevationDeg();
        if (follow && cameraSet && !camera.near(now)) follow = false;  // moved by the user
        if (!follow) return;
        cameraSet = true;
        const double fov = mrpt::DEG2RAD(std::max(1.0f, w.getFOV()));
        const double half = std::max(0.5 * (b.maxY - b.minY), 0.5 * (b.maxX - b.minX) / aspect);
        camera.x = float(0.5 * (b.minX + b.maxX));
        camera.y = float(0.5 * (b.minY + b.maxY));
        camera.zoom = float(std::max(1.0, half / std::tan(0.5 * fov)));
        w.setCameraPointingToPoint(camera.x, camera.y, 0);
        w.setCameraZoom(camera.zoom);
        w.setCameraAzimuthDeg(camera.azimuth);
        w.setCameraElevationDeg(camera.elevation);
    }

    /** GUI thread, under mutex: the pending scene becomes the window's (under its lock: the
     * render then releases the old one, whose OpenGL objects it holds), framed. */
    void swapIn(mrpt::gui::CDisplayWindow3D& w)
    {
        posted = false;
        auto scene = std::move(pending);
        if (!scene) return;
        w.get3DSceneAndLock() = std::move(scene);
        w.unlockAccess3DScene();
        frame(w, pendingFrame);
        repaint(w);
    }

    /** GUI thread: a repaint, if the window is still open. Its request then runs in this same
     * pass over MRPT's queue, before the window can be closed or destroyed (a closed window's
     * object may be gone by the time a later pass would run it). */
    static void repaint(mrpt::gui::CDisplayWindow3D& w)
    {
        if (w.isOpen()) w.forceRepaint();
    }
};

/** Runs `f` on the window in the GUI thread, if the view still has the window by then. */
template <class F>
void runOnGui(const std::shared_ptr<GuiSlot>& slot, mrpt::gui::CDisplayWindow3D& window, F f)
{
    window.sendFunctionToRunOnGUIThread(
        [slot, f]
        {
            std::lock_guard<std::mutex> lock(slot->mutex);
            if (slot->window) f(*slot);
        });
}
}  // namespace

struct LiveView::Impl
{
    const RunInputs& inputs;
    std::string title;
    LiveViewOptions options;
    mrpt::gui::CDisplayWindow3D::Ptr window;
    std::shared_ptr<GuiSlot> slot = std::make_shared<GuiSlot>();
    Display* display = nullptr;  //!< our own connection to the display, while the view lives
    bool paused = false;
    bool wasClosed = false;
    Clock::time_point lastEnd{};  //!< when the last redraw ended
    double lastCost = 0;          //!< what it cost [s]
    /** When the last step's onStep() returned (options.pace); unset before the first step. */
    std::optional<Clock::time_point> lastStep;

    Impl(const RunInputs& in, const std::string& t, const LiveViewOptions& o)
        : inputs(in), title(t), options(o)
    {
        slot->aspect = double(o.width) / o.height;
    }

    ~Impl()
    {
        if (window)
        {
            showLastFrame();
            {
                // From here no posted function touches the window: it may go.
                std::lock_guard<std::mutex> lock(slot->mutex);
                slot->window = nullptr;
            }
            window.reset();
        }
        // Also when the window never opened: MRPT's GUI thread may have started.
        detail::endMrptGuiThread();
        if (display) XCloseDisplay(display);
    }

    bool open()
    {
        if (!wasClosed && !window->isOpen()) wasClosed = true;
        return !wasClosed;
    }

    bool isPosted()
    {
        std::lock_guard<std::mutex> lock(slot->mutex);
        return slot->posted;
    }

    /** Space: pause or resume; f: follow the run again. */
    void handleKeys()
    {
        while (window->keyHit())
        {
            const int key = window->getPushedKey();
            if (key == ' ')
                paused = !paused;
            else if (key == 'f' || key == 'F')
                slot->follow = true, slot->refollow = true;
        }
    }

    /** Posts a swap unless one is posted already. */
    void post()
    {
        bool send = false;
        {
            std::lock_guard<std::mutex> lock(slot->mutex);
            if (!slot->posted && slot->pending) slot->posted = send = true;
        }
        if (send) runOnGui(slot, *window, [](GuiSlot& s) { s.swapIn(*s.window); });
    }

    /** Builds the scene of `f` with the status lines and hands it to the window. */
    void show(const MapFigure& f, const std::string& status, const std::string& help)
    {
        const auto t0 = Clock::now();
        auto scene = mapScene(f);
        auto view = scene->getViewport();
        view->setCustomBackgroundColor(mrpt::img::TColorf(1, 1, 1));
        mrpt::opengl::TFontParams font;
        font.vfont_name = "sans";
        font.vfont_scale = 15;
        font.color = mrpt::img::TColorf(0.1f, 0.1f, 0.1f);
        view->addTextMessage(10, -24, status, 0, font);
        font.vfont_scale = 12;
        font.color = mrpt::img::TColorf(0.35f, 0.35f, 0.35f);
        view->addTextMessage(10, 10, help, 1, font);
        {
            std::lock_guard<std::mutex> lock(slot->mutex);
            slot->pending = std::move(scene);  // a frame never shown is dropped here
            slot->pendingFrame = mapFrame(f);
        }
        post();
        lastEnd = Clock::now();
        lastCost = std::chrono::duration<double>(lastEnd - t0).count();
    }

    /** Waits (a few seconds at most) until the last frame handed over has been rendered, so
     * that no render is pending when the window goes: MRPT's window may still paint once after
     * its object is gone otherwise. */
    void showLastFrame()
    {
        if (!open()) return;
        waitFor(
            [&]
            {
                post();
                std::lock_guard<std::mutex> lock(slot->mutex);
                return (!slot->posted && !slot->pending) || !window->isOpen();
            },
            3.0);
        // Each render then leaves its image: a new one says a render happened.
        const auto before = window->getLastWindowImagePtr();
        runOnGui(slot, *window,
                 [](GuiSlot& s)
                 {
                     s.window->captureImagesStart();
                     GuiSlot::repaint(*s.window);
                 });
        waitFor([&] { return window->getLastWindowImagePtr() != before || !window->isOpen(); },
                3.0);
        runOnGui(slot, *window, [](GuiSlot& s) { s.window->captureImagesStop(); });
    }

    /** Waits until options.pace has passed since the last step (since `entered` for the first
     * step), handling the keys; a pause, the window's closing or an interrupt ends the wait. */
    void keepPace(Clock::time_point entered)
    {
        if (options.pace > 0)
        {
            const Clock::time_point until =
                lastStep.value_or(entered) + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(options.pace));
            while (Clock::now() < until && !paused && open() && !interruptRequested())
            {
                const Clock::duration left = until - Clock::now();
                std::this_thread::sleep_for(std::min<Clock::duration>(kPoll, left));
                handleKeys();
            }
        }
        lastStep = Clock::now();
    }

    std::string help() const
    {
        return std::string(paused ? "PAUSED - space: resume" : "space: pause") +
               (slot->follow ? "" : "   f: follow the run") + "   close the window: stop the run";
    }

    void showStep(const StepView& v)
    {
        char status[160];
        std::snprintf(status, sizeof(status), "step %zu / %zu   particles %zu   landmarks %zu",
                      v.done, v.total, v.records->back().particles, v.records->back().landmarks);
        show(mapFigureOf(v, inputs, title), status, help());
    }
};

namespace
{
/** A connection to the display DISPLAY names, waited for (an X server just launched may not
 * answer yet); throws std::runtime_error (one line) if there is none within
 * kDisplayWaitSeconds. */
Display* openDisplay()
{
    const char* name = std::getenv("DISPLAY");
    if (!name || !*name)
        throw std::runtime_error(
            "--live: no display: DISPLAY is not set (run in an X session, with ssh -X, or under "
            "xvfb-run)");
    Display* d = nullptr;
    waitFor([&] { return (d = XOpenDisplay(name)) != nullptr; }, kDisplayWaitSeconds);
    if (!d)
    {
        char message[200];
        std::snprintf(message, sizeof(message),
                      "--live: cannot open display '%s' (no X server answered there within %g s)",
                      name, kDisplayWaitSeconds);
        throw std::runtime_error(message);
    }
    return d;
}
}  // namespace

void LiveView::requireDisplay()
{
    XCloseDisplay(openDisplay());
}

LiveView::LiveView(const RunInputs& inputs, const std::string& title,
                   const LiveViewOptions& options)
    : m(std::make_unique<Impl>(inputs, title, options))
{
    if (options.every == 0) throw std::invalid_argument("LiveView: every must be >= 1");
    if (detail::mrptGuiThreadEnded())
        throw std::logic_error(
            "LiveView: one per process (the last one ended MRPT's GUI thread, "
            "which does not start again)");
    // Held while the view lives: an X server resets when its last client leaves, and one that
    // is resetting refuses connections, GTK's too ("Unable to initialize GTK+"). The check of
    // requireDisplay(), just before, may have been that last client.
    m->display = openDisplay();
    m->window =
        mrpt::gui::CDisplayWindow3D::Create("acslam: " + title, options.width, options.height);
    // Not open at once: not created. Closed while its OpenGL context is made: by the user,
    // whose run then stops at its first step.
    const bool created = m->window->isOpen();
    if (!created || (!m->window->wait_for_GL_context(30.0) && m->window->isOpen()))
    {
        m->window.reset();
        throw std::runtime_error(std::string("--live: MRPT could not open its 3D window on "
                                             "display '") +
                                 std::getenv("DISPLAY") + "'");
    }
    std::lock_guard<std::mutex> lock(m->slot->mutex);
    m->slot->window = m->window.get();
}

LiveView::~LiveView() = default;

bool LiveView::closed() const
{
    return m->wasClosed;
}

StepViewer LiveView::viewer()
{
    return [this](const StepView& v) { return onStep(v); };
}

bool LiveView::onStep(const StepView& v)
{
    const auto entered = Clock::now();
    if (!m->open()) return false;
    m->handleKeys();
    // Due every `every` steps, and at the first and last; skipped while the window has not
    // taken the last frame yet or too soon after the last redraw, so that drawing never holds
    // the filter up (the first and last steps and a pause are always drawn).
    const bool always = v.done == 1 || v.done == v.total || m->paused;
    const bool due = v.done % m->options.every == 0;
    const bool soon =
        Clock::now() - m->lastEnd < std::chrono::duration<double>(kDrawShare * m->lastCost);
    if (always || (due && !soon && !m->isPosted())) m->showStep(v);
    m->keepPace(entered);
    const bool wasPaused = m->paused;
    while (m->paused && m->open() && !interruptRequested())
    {
        std::this_thread::sleep_for(kPoll);
        m->handleKeys();
    }
    if (wasPaused && m->open()) m->showStep(v);  // without "PAUSED"
    return m->open() && !(wasPaused && interruptRequested());
}

void LiveView::showResult(const SlamResult& r)
{
    if (!m->open() || r.steps.empty()) return;
    const size_t total = m->inputs.rawlog.steps.size();
    char status[200];
    std::snprintf(status, sizeof(status), "%s: %zu / %zu steps   particles %zu   landmarks %zu",
                  r.complete ? "done" : "stopped", r.steps.size(), total, r.steps.back().particles,
                  r.landmarks.size());
    const bool wait = m->options.holdSeconds < 0;
    m->paused = false;
    // SIGINT / SIGTERM end the wait as a key does: ours again, should a GUI library have taken
    // them since the run began (a signal ignored from the start stays ignored).
    installInterruptHandlers();
    m->show(mapFigureOf(r, m->inputs, m->title), status,
            wait ? "press a key here, close the window, or Ctrl-C in the terminal, to exit" : "");
    m->showLastFrame();
    if (interruptRequested()) return;
    m->window->clearKeyHitFlag();
    waitFor([&] { return !m->open() || interruptRequested() || (wait && m->window->keyHit()); },
            wait ? 1e9 : m->options.holdSeconds);
}

}  // namespace acslam
