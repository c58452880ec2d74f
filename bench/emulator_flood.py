#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# A host writing to an emulator's pty as fast as it can (what comes back is discarded)
# while the emulator's resident set is sampled (docs/performance.md, issue 21
# repro 3). Usage: bench/emulator_flood.py build/bin/director flock|glove|eye SECONDS
import os, sys, time, subprocess, termios, tty, select
director, device, seconds = sys.argv[1], sys.argv[2], float(sys.argv[3])
link = f"/tmp/director-flood-{device}-{os.getpid()}"
emu = subprocess.Popen([director, "--log-level", "warn", "emulate", device, "--link", "pty:" + link],
                       stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
emu.stdout.readline()
def rss():
    for l in open(f"/proc/{emu.pid}/status"):
        if l.startswith("VmRSS"): return int(l.split()[1]) / 1024
fd = os.open(link, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
tty.setraw(fd)
chunk = bytes(range(256)) * 256
written, start, last, peak = 0, time.time(), 0, 0
base = rss()
while time.time() - start < seconds:
    try:
        written += os.write(fd, chunk)
    except BlockingIOError:
        select.select([], [fd], [], 0.01)
    try:
        while os.read(fd, 65536): pass
    except BlockingIOError: pass
    if time.time() - last > 0.5:
        last = time.time(); peak = max(peak, rss())
peak = max(peak, rss())
print(f"{device}: {seconds:.0f} s flood: {written} bytes taken by the pty; RSS {base:.1f} MiB before, {peak:.1f} MiB at most")
os.close(fd); emu.terminate(); emu.wait()
