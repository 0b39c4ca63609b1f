#!/usr/bin/env python3
# Test helper: closes the top-level X window whose name starts with PREFIX as a window manager
# does when its close button is clicked (a WM_DELETE_WINDOW message), waiting up to TIMEOUT
# seconds for the window to appear, then DELAY seconds more; the message is sent again each
# second until the window is gone or process PID ended (TIMEOUT seconds at most). Only libX11,
# through ctypes: no window manager, no extra package. Exit 0 once sent, 1 if no such window
# appeared, 2 without a display, 3 if process PID (when given) ended before its window appeared.
# Usage: x11_close_window.py PREFIX [TIMEOUT_S [DELAY_S [PID]]]
import ctypes
import ctypes.util
import os
import sys
import time

x = ctypes.cdll.LoadLibrary(ctypes.util.find_library("X11") or "libX11.so.6")
vp, ul = ctypes.c_void_p, ctypes.c_ulong
x.XOpenDisplay.restype, x.XOpenDisplay.argtypes = vp, [ctypes.c_char_p]
x.XDefaultRootWindow.restype, x.XDefaultRootWindow.argtypes = ul, [vp]
x.XInternAtom.restype, x.XInternAtom.argtypes = ul, [vp, ctypes.c_char_p, ctypes.c_int]
x.XQueryTree.argtypes = [vp, ul, ctypes.POINTER(ul), ctypes.POINTER(ul),
                         ctypes.POINTER(ctypes.POINTER(ul)), ctypes.POINTER(ctypes.c_uint)]
x.XFetchName.argtypes = [vp, ul, ctypes.POINTER(ctypes.c_char_p)]
x.XSendEvent.argtypes = [vp, ul, ctypes.c_int, ctypes.c_long, vp]
x.XFlush.argtypes = x.XCloseDisplay.argtypes = [vp]
x.XFree.argtypes = [vp]


class ClientMessage(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("serial", ul), ("send_event", ctypes.c_int),
                ("display", vp), ("window", ul), ("message_type", ul),
                ("format", ctypes.c_int), ("l", ctypes.c_long * 5)]


class XEvent(ctypes.Union):
    _fields_ = [("xclient", ClientMessage), ("pad", ctypes.c_long * 24)]


def find(d, prefix):
    """The first child of the root window whose name starts with prefix, or None."""
    root, parent = ul(), ul()
    children, n = ctypes.POINTER(ul)(), ctypes.c_uint()
    if not x.XQueryTree(d, x.XDefaultRootWindow(d), ctypes.byref(root), ctypes.byref(parent),
                        ctypes.byref(children), ctypes.byref(n)):
        return None
    found = None
    for i in range(n.value):
        name = ctypes.c_char_p()
        if x.XFetchName(d, children[i], ctypes.byref(name)) and name.value:
            if name.value.decode(errors="replace").startswith(prefix):
                found = children[i]
            x.XFree(name)
        if found:
            break
    if children:
        x.XFree(children)
    return found


prefix = sys.argv[1]
timeout = float(sys.argv[2]) if len(sys.argv) > 2 else 30
delay = float(sys.argv[3]) if len(sys.argv) > 3 else 0
pid = int(sys.argv[4]) if len(sys.argv) > 4 else None


def alive():
    """Whether the watched process still runs (always, without a PID)."""
    if pid is None:
        return True
    try:
        with open(f"/proc/{pid}/stat") as f:  # a zombie (ended, not yet reaped) counts as ended
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


d = x.XOpenDisplay(None)
if not d:
    sys.exit(2)
until = time.monotonic() + timeout
win = find(d, prefix)
while win is None and time.monotonic() < until:
    if not alive():
        print(f"process {pid} ended before a window named {prefix}... appeared", file=sys.stderr)
        sys.exit(3)
    time.sleep(0.05)
    win = find(d, prefix)
if win is None:
    print(f"no window named {prefix}... within {timeout} s", file=sys.stderr)
    sys.exit(1)
time.sleep(delay)


def send_close(window):
    e = XEvent()
    e.xclient.type = 33  # ClientMessage
    e.xclient.window = window
    e.xclient.message_type = x.XInternAtom(d, b"WM_PROTOCOLS", 0)
    e.xclient.format = 32
    e.xclient.l[0] = x.XInternAtom(d, b"WM_DELETE_WINDOW", 0)
    x.XSendEvent(d, window, 0, 0, ctypes.byref(e))
    x.XFlush(d)


# Sent again each second until the window is gone (or the process ended), within TIMEOUT: on a
# loaded machine one message has once been lost (the run then finished and waited for a key).
send_close(win)
until = time.monotonic() + timeout
sent = time.monotonic()
while alive() and find(d, prefix) is not None and time.monotonic() < until:
    time.sleep(0.05)
    if time.monotonic() - sent >= 1.0 and alive() and find(d, prefix) is not None:
        send_close(win)
        sent = time.monotonic()
x.XCloseDisplay(d)
