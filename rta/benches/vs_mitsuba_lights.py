#!/usr/bin/env python3
"""Cross-check rta's `pathtrace` against Mitsuba 3 on scenes with area lights, spots and
emissive surfaces: committed TOML scenes rendered by `rta render` and their twins written
by `rta export --to mitsuba`.

    pip install mitsuba numpy
    python3 rta/benches/vs_mitsuba_lights.py [--variant scalar_rgb|llvm_ad_rgb] [--size 64x64]
                                             [--runs 16] [--spp 64] [--scenes scenes/cornell-area.toml,...]
                                             [--exe target/release/rta] [--out DIR] [--bias 1.0]

The test is `vs_mitsuba.py`'s per-pixel one (its helpers are imported): RUNS independent
images of SPP samples per renderer, alternating; per pixel and channel
z = (mean_rta - mean_mi) / sqrt(var_rta/RUNS + var_mi/RUNS), p = erfc(|z|/sqrt 2); a
pixel passes when all three channels have p >= the Sidak-corrected level
1 - (1 - 0.01)^(1/M) (M = pixels x 3); a scene passes at >= 99.75 % of its pixels. The
image-mean difference (with its standard error) is printed beside it, and `--bias 1.02`
scales Mitsuba's images to check that the test sees a 2 % error.
"""

import argparse
import os
import subprocess
import sys
from math import erfc, sqrt

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vs_mitsuba import read_exr  # noqa: E402


def z_test(ra, ma):
    """Per-pixel pass mask of the two stacks of runs (runs x h x w x 3)."""
    runs = ra.shape[0]
    mr, mm = ra.mean(0), ma.mean(0)
    se = np.sqrt(ra.var(0, ddof=1) / runs + ma.var(0, ddof=1) / runs)
    diff = np.abs(mr - mm)
    # A pixel without noise in either (an emitter seen directly) must agree to the
    # rounding of a float32 mean: a relative 1e-5 (vs_mitsuba.py's absolute 1e-6 is for
    # values below 1; a light's radiance is 17).
    tol = 1e-5 * np.maximum(1.0, np.abs(mm))
    z = np.where(se > 0, diff / np.where(se > 0, se, 1), np.where(diff > tol, np.inf, 0.0))
    p = np.vectorize(lambda x: erfc(x / sqrt(2)))(z)
    alpha = 1 - (1 - 0.01) ** (1 / p.size)
    return np.all(p >= alpha, axis=-1)


def image_mean(ra, ma):
    """Relative difference of the image means and its standard error."""
    a, b = ra.mean(axis=(1, 2, 3)), ma.mean(axis=(1, 2, 3))
    d = a.mean() / b.mean() - 1
    se = sqrt(a.var(ddof=1) / len(a) / a.mean() ** 2 + b.var(ddof=1) / len(b) / b.mean() ** 2)
    return d, se


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--size", default="64x64")
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--scenes", default="scenes/cornell-area.toml")
    ap.add_argument("--exe", default="target/release/rta")
    ap.add_argument("--out", default="target/vs_mitsuba_lights")
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--bias", type=float, default=1.0, help="scale Mitsuba's images (checks that the test detects a bias)")
    a = ap.parse_args()
    w, h = (int(x) for x in a.size.split("x"))
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    exe = os.path.join(root, a.exe)
    import mitsuba as mi
    mi.set_variant(a.variant)
    failed = False
    for scene_path in a.scenes.split(","):
        name = os.path.splitext(os.path.basename(scene_path))[0]
        d = os.path.join(root, a.out, name)
        os.makedirs(d, exist_ok=True)
        src = os.path.join(root, scene_path)
        size = ["--width", str(w), "--height", str(h), "--spp", str(a.spp)]
        subprocess.run([exe, "export", "--to", "mitsuba", src, "-o", os.path.join(d, "twin.xml")] + size, check=True)
        scene = mi.load_file(os.path.join(d, "twin.xml"))
        rr, mm = [], []
        for k in range(a.runs):
            out = os.path.join(d, f"rta_{k}.exr")
            subprocess.run([exe, "render", src, "--model", "pathtrace", "--display", "none", "--seed", str(a.seed + k), "-o", out] + size, check=True)
            rr.append(read_exr(out))
            mm.append(np.array(mi.render(scene, spp=a.spp, seed=a.seed + k), dtype=np.float64)[..., :3] * a.bias)
        ra, ma = np.stack(rr), np.stack(mm)
        passed = z_test(ra, ma)
        rate = float(passed.mean())
        np.save(os.path.join(d, "fail_mask.npy"), ~passed)
        for y, x in zip(*np.nonzero(~passed)):
            print(f"   failing pixel ({x}, {y}): rta {ra[:, y, x].mean(0).round(4)} mitsuba {ma[:, y, x].mean(0).round(4)}")
        dm, se = image_mean(ra, ma)
        ok = rate >= 0.9975
        failed |= not ok
        print(f"{name}: Z-test pass rate {100 * rate:.2f} % ({'pass' if ok else 'FAIL'}); image mean rta/mitsuba - 1 = {100 * dm:+.3f} % ± {100 * se:.3f} %; "
              f"{w}x{h}, {a.runs} runs x {a.spp} spp, Mitsuba {a.variant}", flush=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
