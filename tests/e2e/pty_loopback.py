#!/usr/bin/env python3
"""A loopback plug on a pseudo-terminal, for hil-rig selftest's tests: the slave's path is
printed on stdout (one line), and what is written to the slave comes back on it.
  pty_loopback.py echo          every byte back
  pty_loopback.py silent        nothing back (no plug)
  pty_loopback.py corrupt N     every byte back, but one byte flipped in every N-th frame
Frames are counted as the non-empty runs between 0x00 delimiters (the protocol's COBS framing). Runs until killed."""
import os, select, sys, termios, tty

mode = sys.argv[1]
every = int(sys.argv[2]) if mode == "corrupt" else 0
master, slave = os.openpty()
tty.setraw(slave)
attrs = termios.tcgetattr(slave)
attrs[3] &= ~termios.ECHO
termios.tcsetattr(slave, termios.TCSANOW, attrs)
print(os.ttyname(slave), flush=True)
frames, flipped, in_frame = 0, False, False
while True:
    select.select([master], [], [])
    data = bytearray(os.read(master, 4096))
    if mode == "silent":
        continue
    if mode == "corrupt":
        for i, b in enumerate(data):
            if b == 0:  # a delimiter; frames may have one on both sides
                frames += 1 if in_frame else 0
                flipped, in_frame = False, False
                continue
            in_frame = True
            if frames % every == every - 1 and not flipped:
                data[i] = b ^ (0x01 if b == 0x10 else 0x10)  # never a delimiter
                flipped = True
    os.write(master, bytes(data))
