#!/usr/bin/env python3
"""How right is the progress bar's ETA? Renders a scene under a pseudo-terminal (the bar
only draws on one), reads every redraw of `NN% ETA hh:mm:ss` with the time it arrived,
and, once the render is done, prints at each tenth of the progress the elapsed time,
the ETA the bar showed and the true remaining time (and at 95 %) (the end of the render is the moment
the bar reached 100 %, so the image write is not part of either).

    python3 rta/benches/eta.py [--rta target/release/rta] [-- RENDER ARGS...]

Default render: scenes/mesh.toml under pathtrace, 1024², 48 spp (the render issue 23's
audit measured). Goal: the shown ETA within 25 % of the truth from 30 % on.
"""
import argparse
import os
import pty
import re
import select
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("--rta", default="target/release/rta")
ap.add_argument("rest", nargs="*")
a = ap.parse_args()
args = a.rest or ["scenes/mesh.toml", "--model", "pathtrace", "-s", "48", "-W", "1024", "-H", "1024",
                  "-o", "/tmp/rta-eta.exr"]
master, slave = pty.openpty()
t0 = time.monotonic()
p = subprocess.Popen([a.rta, "render", *args], stdin=slave, stdout=slave, stderr=slave, close_fds=True)
os.close(slave)
pat = re.compile(rb"(\d+)% ETA (\d\d):(\d\d):(\d\d)")
samples, buf, done_at = [], b"", None
while True:
    r, _, _ = select.select([master], [], [], 0.5)
    if r:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        now = time.monotonic() - t0
        buf += chunk
        for m in pat.finditer(buf):
            pct = int(m.group(1))
            eta = int(m.group(2)) * 3600 + int(m.group(3)) * 60 + int(m.group(4))
            samples.append((now, pct, eta))
            if pct >= 100 and done_at is None:
                done_at = now
        buf = buf[-64:]
    elif p.poll() is not None:
        break
p.wait()
if p.returncode != 0 or not samples:
    sys.exit(f"render failed (exit {p.returncode}) or drew no bar")
end = done_at if done_at is not None else samples[-1][0]
print(f"render: {' '.join(args)}  (bar at 100 % after {end:.1f} s, exit {p.returncode})")
print("| progress | elapsed (s) | shown ETA (s) | true remaining (s) | error |")
print("|---:|---:|---:|---:|---:|")
worst = 0.0
for mark in [10, 20, 30, 40, 50, 60, 70, 80, 90, 95]:
    first = next((s for s in samples if s[1] >= mark), None)
    if first is None:
        continue
    now, pct, eta = first
    true = end - now
    err = (eta - true) / true if true > 0 else 0.0
    if pct >= 30:
        worst = max(worst, abs(err))
    print(f"| {pct} % | {now:.1f} | {eta} | {true:.1f} | {err:+.0%} |")
print(f"worst error from 30 % on: {worst:.0%} (goal ≤ 25 %)")
