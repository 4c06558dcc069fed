#!/usr/bin/env python3
"""Cone tracing (`--aa cone`) against jittered supersampling at equal wall time.

    cargo build --release
    python3 rta/benches/cone_vs_jitter.py [--rta target/release/rta] [--scene S] [--runs 5]

Renders the reference once (the thesis model at 1024 stratified samples per pixel), then
`rta compare --aa cone,jitter:1,…,jitter:32 --reference-image …` --runs times, one run
each with its own seed, so the methods alternate on the shared machine. Prints, per
method, the median render time (and its spread) and the median RMSE; then jitter's RMSE at
the cone's median time, interpolated log-log between the two jitter counts around it, and
the ratio cone / jitter (the issue's acceptance asks ≤ 0.5).
"""

import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile

METHODS = ["cone", "jitter:1", "jitter:2", "jitter:4", "jitter:8", "jitter:16", "jitter:32"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rta", default="target/release/rta")
    ap.add_argument("--scene", default="rta/benches/spheres-aa.toml")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=240)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--model", default="thesis")
    ap.add_argument("--diffuse", action="store_true",
                    help="the scene with every highlight surface made diffuse (no hot spots)")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="rta-cone-bench-")
    if a.diffuse:
        with open(a.scene) as f:
            text = f.read().replace('surface = "highlight"', 'surface = "diffuse"')
        a.scene = os.path.join(work, "diffuse.toml")
        with open(a.scene, "w") as f:
            f.write(text)
    size = ["--width", str(a.width), "--height", str(a.height)]
    ref = os.path.join(work, "reference.exr")
    subprocess.run([a.rta, "render", a.scene, "--model", a.model, "--spp", "1024", "--seed", "99999",
                    "--display", "none", "-q", "-o", ref] + size, check=True)
    rows = {m: [] for m in METHODS}
    for run in range(a.runs):
        out = os.path.join(work, f"run{run}")
        subprocess.run([a.rta, "compare", a.scene, "--models", a.model, "--aa", ",".join(METHODS),
                        "--reference-image", ref, "--threads", str(a.threads), "--seed", str(run),
                        "-o", out] + size, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(out, "results.csv")) as f:
            for r in csv.DictReader(f):
                rows[r["aa"]].append((float(r["seconds"]), float(r["rmse"]), int(r["rays"])))
    print(f"scene {a.scene}{' (highlights made diffuse)' if a.diffuse else ''}, {a.width}×{a.height}, model {a.model}, {a.threads} thread(s), "
          f"{a.runs} alternated runs; reference {a.model} at 1024 spp\n")
    print("| method | time (s), median | spread (min–max) | rays/pixel | RMSE, median |")
    print("|---|---:|---:|---:|---:|")
    med = {}
    for m in METHODS:
        t = [r[0] for r in rows[m]]
        e = [r[1] for r in rows[m]]
        rays = statistics.median(r[2] for r in rows[m]) / (a.width * a.height)
        med[m] = (statistics.median(t), statistics.median(e))
        print(f"| {m} | {med[m][0]:.4f} | {min(t):.4f}–{max(t):.4f} | {rays:.2f} | {med[m][1]:.5f} |")
    tc, ec = med["cone"]
    jit = sorted((med[m] for m in METHODS if m != "cone"))
    lower = [p for p in jit if p[0] <= tc]
    upper = [p for p in jit if p[0] >= tc]
    if not lower or not upper:
        print(f"\nthe cone's time {tc:.4f} s lies outside jitter's range: no equal-time figure")
        return
    (t0, e0), (t1, e1) = lower[-1], upper[0]
    if t1 == t0:
        ej = e0
    else:
        w = (math.log(tc) - math.log(t0)) / (math.log(t1) - math.log(t0))
        ej = math.exp(math.log(e0) + w * (math.log(e1) - math.log(e0)))
    print(f"\nat the cone's {tc:.4f} s, jitter's RMSE (log-log between {t0:.4f} s and {t1:.4f} s) "
          f"is {ej:.5f}; cone {ec:.5f}: ratio {ec / ej:.3f} (acceptance: ≤ 0.5)")


if __name__ == "__main__":
    sys.exit(main())
