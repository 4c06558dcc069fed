#!/usr/bin/env python3
"""What CSG cutters cost: a union of 1000 differences against the same 1000 solids uncut.

    python3 rta/benches/csg_union.py [--rta target/release/rta] [--reps 7] [--size 480x360]

Writes two scenes into the temporary directory: a 40 × 25 grid of boxes on the floor,
`union` of them (which the loader turns into 1000 objects of the scene's BVH), and the
same grid where each box is a `difference` with a sphere cut out of its top (a dimple),
and renders both alternately (`--threads 1`, 1 spp, depth 5) with `--stats`. Prints a
Markdown table of the render phase and the CPU time, medians [min–max], and the ratio of
the medians (issue 21's budget: at most 2).
"""

import argparse
import re
import resource
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

HEAD = """ambient = [0.25, 0.25, 0.25]
[camera]
position = [20, -14, 16]
look_at = [20, 12.5, 0]
fov = 55
[floor]
colour1 = [0.9, 0.9, 0.9]
colour2 = [0.15, 0.15, 0.2]
[material.red]
colour = [0.8, 0.25, 0.2]
surface = "highlight"
[[light]]
position = [10, -10, 30]
intensity = [900, 900, 900]
[[object]]
kind = "union"
material = "red"
"""


def scene(cut):
    out = [HEAD]
    for i in range(40):
        for j in range(25):
            x, y = i + 0.5, j + 0.5
            box = (f'kind = "box"\nmin = [{x - 0.4}, {y - 0.4}, 0]\n'
                   f'max = [{x + 0.4}, {y + 0.4}, 0.8]\n')
            if cut:
                out.append('[[object.operand]]\nkind = "difference"\n')
                out.append('[[object.operand.operand]]\n' + box)
                out.append(f'[[object.operand.operand]]\nkind = "sphere"\n'
                           f'centre = [{x}, {y}, 0.85]\nradius = 0.35\n')
            else:
                out.append('[[object.operand]]\n' + box)
    return "".join(out)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rta", default=str(ROOT / "target/release/rta"))
    p.add_argument("--reps", type=int, default=7)
    p.add_argument("--size", default="480x360")
    a = p.parse_args()
    w, h = a.size.split("x")
    tmp = Path(tempfile.gettempdir())
    files = {}
    for name, cut in [("solids", False), ("differences", True)]:
        f = tmp / f"rta-csg-{name}.toml"
        f.write_text(scene(cut))
        files[name] = f
    times = {n: {"render": [], "cpu": [], "wall": []} for n in files}
    for rep in range(a.reps):
        order = list(files) if rep % 2 == 0 else list(files)[::-1]
        for name in order:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            r = subprocess.run([a.rta, "render", str(files[name]), "-o", str(tmp / f"rta-csg-{name}.png"),
                                "--width", w, "--height", h, "--spp", "1", "--max-depth", "5",
                                "--threads", "1", "--stats"], capture_output=True, text=True, check=True)
            wall = time.perf_counter() - t0
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            m = re.search(r"render ([0-9.]+) s", r.stderr + r.stdout)
            times[name]["render"].append(float(m.group(1)) if m else float("nan"))
            times[name]["cpu"].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            times[name]["wall"].append(wall)

    def cell(xs):
        return f"{statistics.median(xs):.3f} [{min(xs):.3f}–{max(xs):.3f}]"

    print(f"{a.reps} alternating repetitions, {w} × {h}, 1 spp, depth 5, 1 thread; seconds")
    print()
    print("| scene | render phase | CPU | wall |")
    print("|---|---|---|---|")
    for name in files:
        t = times[name]
        print(f"| 1000 {name} | {cell(t['render'])} | {cell(t['cpu'])} | {cell(t['wall'])} |")
    ratio = statistics.median(times["differences"]["render"]) / statistics.median(times["solids"]["render"])
    print()
    print(f"ratio of the render medians, differences / solids: {ratio:.2f} (budget ≤ 2)")


if __name__ == "__main__":
    main()
