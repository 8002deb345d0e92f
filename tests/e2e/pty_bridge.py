#!/usr/bin/env python3
"""A null-modem cable between two pseudo-terminals, for tests of the serial path without
hardware: prints the two slave paths on one line ("A B"); bytes written to A come out of B and
the other way. Like `socat pty,raw pty,raw`, which Debian's base system does not have. Runs until
killed."""
import os, select, termios, tty

ends = []
for _ in range(2):
    master, slave = os.openpty()
    tty.setraw(slave)
    attrs = termios.tcgetattr(slave)
    attrs[3] &= ~termios.ECHO
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    ends.append((master, slave))
print(os.ttyname(ends[0][1]), os.ttyname(ends[1][1]), flush=True)
a, b = ends[0][0], ends[1][0]
peer = {a: b, b: a}
while True:
    ready, _, _ = select.select([a, b], [], [])
    for fd in ready:
        try:
            data = os.read(fd, 4096)
        except OSError:
            continue
        if data:
            os.write(peer[fd], data)
