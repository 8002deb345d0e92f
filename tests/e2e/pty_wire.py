#!/usr/bin/env python3
"""Wiring on pseudo-terminals, for tests of the serial path without hardware. Prints the slave
path(s) on one line, then runs until killed.
  pty_wire.py loopback echo        a loopback plug: every byte written comes back
  pty_wire.py loopback silent      no plug: nothing comes back
  pty_wire.py loopback corrupt N   a bad plug: one byte flipped in every N-th frame
  pty_wire.py null-modem           two ptys "A B": bytes written to A come out of B and back
                                   (like `socat pty,raw pty,raw`; Debian's base has no socat)
Frames are counted as the non-empty runs between 0x00 delimiters (the protocol's COBS framing)."""
import os, select, sys, termios, tty


def raw_pty():
    master, slave = os.openpty()
    tty.setraw(slave)
    attrs = termios.tcgetattr(slave)
    attrs[3] &= ~termios.ECHO
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    return master, slave  # the slave stays open here: the far side's close is no hang-up


class Corrupter:
    def __init__(self, every):
        self.every, self.frames, self.flipped, self.in_frame = every, 0, False, False

    def __call__(self, data):
        for i, b in enumerate(data):
            if b == 0:  # a delimiter; frames may have one on both sides
                self.frames += 1 if self.in_frame else 0
                self.flipped, self.in_frame = False, False
                continue
            self.in_frame = True
            if self.frames % self.every == self.every - 1 and not self.flipped:
                data[i] = b ^ (0x01 if b == 0x10 else 0x10)  # never a delimiter
                self.flipped = True
        return data


def main():
    if sys.argv[1] == "null-modem":
        (a, sa), (b, sb) = raw_pty(), raw_pty()
        print(os.ttyname(sa), os.ttyname(sb), flush=True)
        route = {a: (b, None), b: (a, None)}
    else:
        mode = sys.argv[2]
        m, s = raw_pty()
        print(os.ttyname(s), flush=True)
        change = Corrupter(int(sys.argv[3])) if mode == "corrupt" else None
        route = {m: (None if mode == "silent" else m, change)}
    while True:
        ready, _, _ = select.select(list(route), [], [])
        for fd in ready:
            try:
                data = bytearray(os.read(fd, 4096))
            except OSError:
                continue
            to, change = route[fd]
            if data and to is not None:
                os.write(to, bytes(change(data) if change else data))


main()
