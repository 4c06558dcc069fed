#!/usr/bin/env python3
"""Cross-check rta's `pathtrace` against Mitsuba 3 on the scenes of `twins.rs`.

    pip install mitsuba numpy
    python3 rta/benches/vs_mitsuba.py [--variant scalar_rgb|llvm_ad_rgb] [--size 96x72]
                                      [--runs 16] [--spp 64] [--series 4,16,64,256] [--out DIR]

For `llvm_ad_rgb` install a recent libLLVM (Debian: `apt-get install libllvm19`) and set
DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so.

Per scene:

1. Agreement — a per-pixel two-sample Z-test, the method of Mitsuba's own render
   tests: each renderer renders RUNS independent images of SPP samples; per pixel and
   channel z = (mean_rta - mean_mi) / sqrt(var_rta/RUNS + var_mi/RUNS) (sample
   variances of the per-run images), p = erfc(|z|/sqrt 2). With the Sidak-corrected
   level alpha' = 1 - (1 - 0.01)^(1/M) (M = pixels x 3) a pixel passes when all three
   channels have p >= alpha'. The scene passes when >= 99.75 % of the pixels pass.
2. Speed at equal error — the reference is the mean of all 2 x RUNS images; each
   renderer renders the SERIES sample counts (timed: rta's render loop, Mitsuba's
   mi.render after a warm-up render), relMSE = mean (v - ref)^2 / (ref + 0.01)^2, and
   the time to reach relMSE 1e-3 is interpolated on log-log axes (extrapolated with
   slope -1 past the last point).
"""

import argparse
import math
import os
import re
import subprocess
import sys
import time

import numpy as np


def twins_binary(root):
    out = subprocess.run(["cargo", "bench", "-p", "rta", "--bench", "twins", "--no-run"], cwd=root, capture_output=True, text=True)
    m = re.search(r"Executable .*\((.*twins-[0-9a-f]+)\)", out.stderr + out.stdout)
    if not m:
        sys.exit("cannot build the twins bench:\n" + out.stderr)
    return m.group(1)


def read_exr(path):
    import mitsuba as mi
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def rel_mse(v, ref):
    return float(np.mean((v - ref) ** 2 / (ref + 0.01) ** 2))


def time_to(series, target=1e-3):
    """series: [(seconds, relMSE)] by increasing spp -> seconds to reach target."""
    pts = [(t, e) for t, e in series if t > 0 and e > 0]
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 >= target >= e1:
            k = (math.log(e1) - math.log(e0)) / (math.log(t1) - math.log(t0))
            return math.exp(math.log(t0) + (math.log(target) - math.log(e0)) / k), "interpolated"
    t, e = pts[-1]
    if e <= target:
        return t * e / target, "extrapolated below"
    return t * e / target, "extrapolated"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--size", default="96x72")
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--series", default="4,16,64,256")
    ap.add_argument("--scenes", default="glass,rough,ellipsoid")
    ap.add_argument("--out", default="target/vs_mitsuba")
    ap.add_argument("--bias", type=float, default=1.0, help="scale Mitsuba's images (checks that the Z-test detects a bias)")
    a = ap.parse_args()
    w, h = (int(x) for x in a.size.split("x"))
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(root, a.out) if not os.path.isabs(a.out) else a.out
    os.makedirs(out, exist_ok=True)
    exe = twins_binary(root)
    subprocess.run([exe, "export", out, str(w), str(h)], check=True, capture_output=True)

    import mitsuba as mi
    mi.set_variant(a.variant)

    def rta(name, spp, seed):
        r = subprocess.run([exe, "render", out, name, str(spp), str(seed), str(w), str(h)], check=True, capture_output=True, text=True)
        return read_exr(os.path.join(out, name, f"rta_{spp}_{seed}.exr")), float(r.stdout.strip())

    rows = []
    for name in a.scenes.split(","):
        scene = mi.load_file(os.path.join(out, name, "twin.xml"))
        mi.render(scene, spp=4, seed=999_999)  # warm-up (JIT compilation for the LLVM variant)

        def mts(spp, seed):
            t = time.perf_counter()
            img = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]
            return img * a.bias, time.perf_counter() - t

        ra = np.stack([rta(name, a.spp, 1000 + k)[0] for k in range(a.runs)])
        ma = np.stack([mts(a.spp, 1000 + k)[0] for k in range(a.runs)])
        mr, mm = ra.mean(0), ma.mean(0)
        se = np.sqrt(ra.var(0, ddof=1) / a.runs + ma.var(0, ddof=1) / a.runs)
        diff = np.abs(mr - mm)
        z = np.where(se > 0, diff / np.where(se > 0, se, 1), np.where(diff > 1e-6, np.inf, 0.0))
        from math import erfc, sqrt
        p = np.vectorize(lambda x: erfc(x / sqrt(2)))(z)
        m_tests = p.size
        alpha = 1 - (1 - 0.01) ** (1 / m_tests)
        passed = np.all(p >= alpha, axis=-1)
        rate = float(passed.mean())
        ref = 0.5 * (mr + mm)
        np.save(os.path.join(out, name, "fail_mask.npy"), ~passed)
        np.save(os.path.join(out, name, "reference.npy"), ref)
        series = [int(s) for s in a.series.split(",")]
        rs = [rta(name, s, 7) for s in series]
        ms = [mts(s, 7) for s in series]
        r_err = [(t, rel_mse(img, ref)) for img, t in rs]
        m_err = [(t, rel_mse(img, ref)) for img, t in ms]
        tr, how_r = time_to(r_err)
        tm, how_m = time_to(m_err)
        mean_rel = rel_mse(mr, mm)
        rows.append((name, rate, tr, how_r, tm, how_m, r_err, m_err, mean_rel))
        print(f"{name}: Z-test pass rate {100 * rate:.2f} % ({'pass' if rate >= 0.9975 else 'FAIL'}); "
              f"time to relMSE 1e-3: rta {tr:.3f} s ({how_r}), mitsuba {a.variant} {tm:.3f} s ({how_m}); "
              f"relMSE(mean rta vs mean mitsuba) {mean_rel:.2e}", flush=True)
        print("   series rta      " + "  ".join(f"{s}spp {t:.3f}s {e:.2e}" for s, (t, e) in zip(series, r_err)))
        print("   series mitsuba  " + "  ".join(f"{s}spp {t:.3f}s {e:.2e}" for s, (t, e) in zip(series, m_err)))

    print(f"\n| scene | Z-test pass (≥ 99.75 %) | rta: s to relMSE 1e-3 | Mitsuba {a.variant}: s to relMSE 1e-3 | rta / Mitsuba |")
    print("|---|---:|---:|---:|---:|")
    for name, rate, tr, _, tm, _, _, _, _ in rows:
        print(f"| {name} | {100 * rate:.2f} % | {tr:.3f} | {tm:.3f} | {tr / tm:.2f} |")
    print(f"\n{w}x{h} pixels, {a.runs} runs x {a.spp} spp per renderer for the Z-test; series {a.series} spp; "
          f"rta threads = cores, Mitsuba threads = cores.")


if __name__ == "__main__":
    main()
