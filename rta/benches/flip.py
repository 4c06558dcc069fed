#!/usr/bin/env python3
"""FLIP (NVIDIA's perceptual image difference, Andersson et al. 2020) for an
`rta compare` output directory.

    pip install flip-evaluator numpy mitsuba
    python3 rta/benches/flip.py DIR

Reads DIR/results.csv and DIR/images/MODEL_SPP_RUN.exr, computes LDR-FLIP of each image
(linear -> sRGB, clamped to [0, 1], as a screen shows it) against DIR/reference.exr
(or the --reference-image it was given, if it is an EXR named reference.exr there),
and writes DIR/results_flip.csv (results.csv plus a flip column) and DIR/results_flip.md.
"""

import csv
import os
import sys

try:
    import numpy as np
    import flip_evaluator as flip
except ImportError as e:
    sys.exit(f"flip.py: {e.name} is not installed; install it with: pip install flip-evaluator numpy mitsuba")


def read_exr(path):
    # flip_evaluator.load crashes on some EXR layouts; Mitsuba's reader does not.
    try:
        import mitsuba as mi
    except ImportError:
        sys.exit("flip.py: mitsuba is not installed (it reads the EXR files); install it with: pip install mitsuba")
    mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def srgb(linear):
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055).astype(np.float32)


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "compare-out"
    ref = np.ascontiguousarray(srgb(read_exr(os.path.join(d, "reference.exr"))))
    rows = list(csv.DictReader(open(os.path.join(d, "results.csv"))))
    for r in rows:
        img = np.ascontiguousarray(srgb(read_exr(os.path.join(d, "images", f"{r['model']}_{r['spp']}_{r['run']}.exr"))))
        _, mean, _ = flip.evaluate(ref, img, "LDR", applyMagma=False)
        r["flip"] = f"{mean:.5f}"
    with open(os.path.join(d, "results_flip.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    lines = ["| model | spp | time (s) | relMSE | FLIP |", "|---|---:|---:|---:|---:|"]
    keys = []
    for r in rows:
        if (r["model"], r["spp"]) not in keys:
            keys.append((r["model"], r["spp"]))
    for m, s in keys:
        sel = [r for r in rows if r["model"] == m and r["spp"] == s]
        t = np.mean([float(r["seconds"]) for r in sel])
        rel = np.mean([float(r["relmse"]) for r in sel])
        fl = np.mean([float(r["flip"]) for r in sel])
        lines.append(f"| {m} | {s} | {t:.4f} | {rel:.3e} | {fl:.4f} |")
    text = "\n".join(lines) + "\n"
    open(os.path.join(d, "results_flip.md"), "w").write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
