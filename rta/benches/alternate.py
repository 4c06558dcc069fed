#!/usr/bin/env python3
"""Several rta binaries on the same render, alternated, for before/after CPU figures.

    python3 rta/benches/alternate.py ROUNDS NAME=BINARY NAME=BINARY ... [-- RENDER ARGS]

Each round runs every binary once, the order rotated by one each round, so that a load
that comes and goes on a shared machine falls on all of them alike. Prints a Markdown
table of medians [min–max] of the CPU time (user + system of the child), the render
phase of `--stats` and the wall time. The default render is pcrt.rta at the size
vs_povray.py uses (1024 × 1024, 4 spp, depth 5), one thread, to a PNG in the temporary
directory.
"""

import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    if len(argv) < 2:
        sys.exit(__doc__)
    rounds = int(argv[0])
    bins = dict(a.split("=", 1) for a in argv[1:])
    out = Path(tempfile.gettempdir()) / "rta-alternate.png"
    args = extra or [str(ROOT / "scenes/pcrt.rta"), "--width", "1024", "--height", "1024",
                     "--spp", "4", "--max-depth", "5", "--threads", "1"]
    cmd = args + ["-o", str(out), "--stats"]
    names = list(bins)
    res = {k: {"cpu": [], "wall": [], "render": []} for k in names}
    for r in range(rounds):
        for k in names[r % len(names):] + names[:r % len(names)]:
            c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            p = subprocess.run([bins[k], "render"] + cmd, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            if p.returncode != 0:
                sys.exit(f"{k} failed ({p.returncode}):\n{p.stderr[-2000:]}")
            res[k]["cpu"].append(c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime)
            res[k]["wall"].append(wall)
            m = re.search(r"render ([\d.]+) s", p.stderr)
            res[k]["render"].append(float(m.group(1)) if m else float("nan"))
    print(f"{rounds} alternated rounds: rta render {' '.join(args)}; median [min–max]\n")
    print("| binary | CPU s | render phase s | wall s |")
    print("|---|---:|---:|---:|")
    f = lambda xs: f"{statistics.median(xs):.3f} [{min(xs):.3f}–{max(xs):.3f}]"
    for k in names:
        print(f"| {k} | {f(res[k]['cpu'])} | {f(res[k]['render'])} | {f(res[k]['wall'])} |")


if __name__ == "__main__":
    main()
