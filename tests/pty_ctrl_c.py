#!/usr/bin/env python3
# Test helper: presses Ctrl-C in a terminal as a person does. Runs COMMAND on a new pseudo
# terminal (its controlling terminal, SIGINT at its default disposition), copies what it prints
# into LOG, and once TEXT has appeared types Ctrl-C (^C, which the terminal's line discipline
# turns into SIGINT for the foreground process group); then waits up to DEADLINE_S seconds for
# COMMAND to end. Prints "exit: N" (COMMAND's exit code; 128 + the signal if a signal ended it).
# Exit 0 once COMMAND ended after the ^C, 2 if TEXT did not appear within TIMEOUT_S (or COMMAND
# ended before it), 3 if COMMAND was still running DEADLINE_S after the ^C (then killed).
# Usage: pty_ctrl_c.py TEXT TIMEOUT_S DEADLINE_S LOG COMMAND...
import os
import pty
import select
import signal
import sys
import time

text, timeout, deadline, log = sys.argv[1].encode(), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
command = sys.argv[5:]
signal.signal(signal.SIGINT, signal.SIG_DFL)  # the child inherits the default, not SIG_IGN
pid, fd = pty.fork()
if pid == 0:
    os.execvp(command[0], command)

output = b""
status = None
sent = None
start = time.monotonic()
with open(log, "wb") as f:
    while True:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if ready:
            try:
                data = os.read(fd, 65536)
            except OSError:  # EIO: the other side is closed, COMMAND is ending
                data = b""
            output += data
            f.write(data)
            f.flush()
        done, st = os.waitpid(pid, os.WNOHANG)
        if done:
            status = os.waitstatus_to_exitcode(st)
            break
        now = time.monotonic()
        if sent is None and text in output:
            os.write(fd, b"\x03")  # ^C
            sent = now
        if sent is None and now - start > timeout:
            break
        if sent is not None and now - sent > deadline:
            break
if status is None:
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    if sent is None:
        print(f"pty_ctrl_c: '{text.decode()}' did not appear within {timeout:g} s")
        sys.exit(2)
    print(f"pty_ctrl_c: still running {deadline:g} s after ^C (killed)")
    sys.exit(3)
print(f"exit: {status if status >= 0 else 128 - status}")
if sent is None:
    print(f"pty_ctrl_c: the command ended before '{text.decode()}' appeared")
    sys.exit(2)
print(f"pty_ctrl_c: ended {time.monotonic() - sent:.1f} s after ^C")
sys.exit(0)
