#!/usr/bin/env python3
"""Cross-check rta's `pathtrace` against Mitsuba 3 on the scenes of `twins.rs`.

    pip install mitsuba numpy
    python3 rta/benches/vs_mitsuba.py [--variant scalar_rgb|llvm_ad_rgb] [--size 96x72]
                                      [--runs 16] [--spp 64] [--series 16,64,256]
                                      [--scenes glass,rough,mesh,ellipsoid,capped] [--exe TWINS] [--out DIR]
                                      [--mitsuba-sampler independent|ldsampler|multijitter|...] [--seed 1000]

For `llvm_ad_rgb` install a recent libLLVM (Debian: `apt-get install libllvm19`) and set
DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so. Results: results-mitsuba.md.

Per scene:

0. Loading — the twin's PLY side files (meshes, ellipsoids) must come back from
   Mitsuba's loader with the face and vertex counts of their headers, and with vertex
   normals exactly when the file has them.
1. Agreement — a per-pixel two-sample Z-test, the method of Mitsuba's own render
   tests: each renderer renders RUNS independent images of SPP samples (alternating
   rta and Mitsuba); per pixel and channel z = (mean_rta - mean_mi) /
   sqrt(var_rta/RUNS + var_mi/RUNS) (sample variances of the per-run images),
   p = erfc(|z|/sqrt 2). With the Sidak-corrected level alpha' = 1 - (1 - 0.01)^(1/M)
   (M = pixels x 3) a pixel passes when all three channels have p >= alpha'. The scene
   passes when >= 99.75 % of the pixels pass.
1b. Image mean — Welch's two-sample t-test (Welch-Satterthwaite degrees of freedom) on
   the per-run means of the whole image (per channel, Sidak-corrected over the 3 channels): it sees a bias far smaller than any
   pixel can (a 0.3 % bias fails it on the rough-glass furnace at the default budget).
   Printed as the relative difference rta - Mitsuba of the mean over channels.
1c. Block means — the same t-test on the per-run means of BLOCK x BLOCK pixel blocks (8 x 8),
   Sidak-corrected over blocks x channels: a bias confined to a region (a silhouette,
   a shadow). The scene passes when no block fails. A scene passes the cross-check when
   it passes 1, 1b and 1c.
1d. For the furnace scenes (names starting "furnace" or "fill"; radiance 1 everywhere
   outside the object), the energy lost = 1 - the mean over the pixels that see the
   object (where either mean image differs from 1), for both renderers.
2. Speed at equal error, from the same runs — an unbiased renderer's image of N samples
   has expected relMSE V/N against the true image, V/SPP = mean over pixels and
   channels of var_run / (ref + 0.01)^2 (the per-run sample variance, ref the mean of
   all 2 x RUNS images). The time to relMSE 1e-3 is then t_SPP x (V/SPP) / 1e-3, t_SPP
   the median time of the RUNS renders (timed: rta's render loop, without start-up,
   scene build and EXR writing; Mitsuba's mi.render plus the copy to numpy, after a
   warm-up render that compiles the LLVM kernels). This is the primary figure: it uses
   every run and no reference noise enters it. CPU seconds per run are printed too
   (rta: the whole process, start-up and EXR writing included; Mitsuba: its process
   during mi.render), which a loaded machine disturbs less than wall time, and the
   5-95 % bootstrap interval of the time ratio (runs resampled; times held fixed).
3. A check on it, the measured convergence — SERIES sample counts rendered once each
   (seed 7, alternating), relMSE = mean (v - ref)^2 / (ref + 0.01)^2 against ref, which
   itself has the noise of 2 x RUNS x SPP samples (its floor is printed), and the time
   to 1e-3 interpolated on log-log axes (extrapolated with slope -1 past the last point).
"""

import argparse
import glob
import math
import os
import re
import resource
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


def ply_header(path):
    """(faces, vertices, has normals) from a PLY header."""
    with open(path, "rb") as f:
        head = f.read(1024).split(b"end_header")[0].decode()
    count = lambda what: int(re.search(rf"element {what} (\d+)", head).group(1))
    return count("face"), count("vertex"), "property float nx" in head


def check_loading(mi, scene, d):
    """Compares Mitsuba's loaded PLY meshes with the side files' headers."""
    want = sorted(ply_header(p) for p in glob.glob(os.path.join(d, "*.ply")))
    got = sorted((s.face_count(), s.vertex_count(), bool(s.has_vertex_normals())) for s in scene.shapes() if s.is_mesh() and str(s).startswith("PLYMesh"))
    if got != want:
        sys.exit(f"{d}: Mitsuba loaded the meshes {got}, the side files hold {want}")
    return want


def t_sf2(t, nu):
    """Two-sided tail probability of Student's t with nu degrees of freedom:
    I_{nu/(nu+t^2)}(nu/2, 1/2), the regularized incomplete beta by its continued
    fraction (Lentz; Numerical Recipes' betacf)."""
    if not math.isfinite(t):
        return 0.0
    x, a, b = nu / (nu + t * t), nu / 2, 0.5
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0

    def cf(a, b, x):
        tiny = 1e-300
        c, d = 1.0, 1 - (a + b) * x / (a + 1)
        d = 1 / (d if abs(d) > tiny else tiny)
        h = d
        for m in range(1, 500):
            for aa in (m * (b - m) * x / ((a - 1 + 2 * m) * (a + 2 * m)), -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 1 + 2 * m))):
                d = 1 + aa * d
                d = 1 / (d if abs(d) > tiny else tiny)
                c = 1 + aa / c
                c = c if abs(c) > tiny else tiny
                h *= d * c
            if abs(d * c - 1) < 1e-15:
                break
        return h

    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1 - x))
    if x < (a + 1) / (a + b + 2):
        return front * cf(a, b, x) / a
    return 1 - front * cf(b, a, 1 - x) / b


def two_sample(ra, ma, level=0.01):
    """Per-statistic Welch t-test of per-run statistics ra, ma (runs x ...), with the
    Welch-Satterthwaite degrees of freedom (16 runs a side: about 30, whose tails at a
    Sidak-corrected level are far heavier than the normal's): the p-values, the
    Sidak-corrected level over all of them, and the two means."""
    n_r, n_m = len(ra), len(ma)
    mr, mm = ra.mean(0), ma.mean(0)
    vr, vm = ra.var(0, ddof=1) / n_r, ma.var(0, ddof=1) / n_m
    se = np.sqrt(vr + vm)
    diff = np.abs(mr - mm)
    z = np.where(se > 0, diff / np.where(se > 0, se, 1), np.where(diff > 1e-6, np.inf, 0.0))
    nu = np.where(se > 0, (vr + vm) ** 2 / np.maximum(vr**2 / (n_r - 1) + vm**2 / (n_m - 1), 1e-300), 1.0)
    p = np.vectorize(t_sf2)(z, nu)
    return p, 1 - (1 - level) ** (1 / p.size), mr, mm


def median_spread(xs):
    return float(np.median(xs)), float(np.min(xs)), float(np.max(xs))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--size", default="96x72")
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--series", default="16,64,256", help="sample counts of the convergence check ('' for none)")
    ap.add_argument("--scenes", default="glass,rough,mesh,ellipsoid,capped,furnace-glass-0.3,plane-glass,beckmann,absorbing,two-lamps,visible-lamp")
    ap.add_argument("--mitsuba-sampler", default="independent", help="Mitsuba's sampler instead of the twin's independent one (say ldsampler, multijitter)")
    ap.add_argument("--seed", type=int, default=1000, help="seed of the first Z-test run (runs use SEED, SEED + 1, ...)")
    ap.add_argument("--exe", default=None, help="the twins bench binary (default: build it with cargo)")
    ap.add_argument("--out", default="target/vs_mitsuba")
    ap.add_argument("--bias", type=float, default=1.0, help="scale Mitsuba's images (checks that the Z-test detects a bias)")
    ap.add_argument("--block", type=int, default=8, help="block size of the block-mean test")
    a = ap.parse_args()
    w, h = (int(x) for x in a.size.split("x"))
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(root, a.out) if not os.path.isabs(a.out) else a.out
    os.makedirs(out, exist_ok=True)
    exe = a.exe or twins_binary(root)
    subprocess.run([exe, "export", out, str(w), str(h)], check=True, capture_output=True)
    if a.mitsuba_sampler != "independent":
        for name in a.scenes.split(","):
            x = os.path.join(out, name, "twin.xml")
            with open(x) as f:
                text = f.read()
            with open(x, "w") as f:
                f.write(text.replace('<sampler type="independent">', f'<sampler type="{a.mitsuba_sampler}">'))

    import mitsuba as mi
    mi.set_variant(a.variant)
    from math import erfc, sqrt

    cpu = {"rta": [], "mitsuba": []}  # CPU seconds per Z-test run of the current scene

    def rta(name, spp, seed):
        c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        r = subprocess.run([exe, "render", out, name, str(spp), str(seed), str(w), str(h)], check=True, capture_output=True, text=True)
        c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        if spp == a.spp:
            cpu["rta"].append(c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime)
        return read_exr(os.path.join(out, name, f"rta_{spp}_{seed}.exr")), float(r.stdout.strip())

    rows, checks = [], []
    for name in a.scenes.split(","):
        load0 = os.getloadavg()[0]
        d = os.path.join(out, name)
        try:
            scene = mi.load_file(os.path.join(d, "twin.xml"))
        except Exception as e:  # a twin Mitsuba refuses is a failed row, not the end of the run
            print(f"{name}: FAIL — Mitsuba cannot load the twin: {e}", flush=True)
            checks.append((name, 0.0, float("nan"), float("nan"), 0.0, -1, 0, False, float("nan"), "not loaded"))
            continue
        meshes = check_loading(mi, scene, d)
        mi.render(scene, spp=4, seed=999_999)  # warm-up (JIT compilation for the LLVM variant)
        mi.render(scene, spp=a.spp, seed=999_998)

        def mts(spp, seed):
            t, c = time.perf_counter(), time.process_time()
            img = np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)[..., :3]
            if spp == a.spp:
                cpu["mitsuba"].append(time.process_time() - c)
            return img * a.bias, time.perf_counter() - t

        cpu["rta"].clear()
        cpu["mitsuba"].clear()

        rr, mr_ = [], []
        for k in range(a.runs):  # alternating, so that both see the same machine load
            rr.append(rta(name, a.spp, a.seed + k))
            mr_.append(mts(a.spp, a.seed + k))
        ra, ma = np.stack([x for x, _ in rr]), np.stack([x for x, _ in mr_])
        rt, mt = [t for _, t in rr], [t for _, t in mr_]
        mr, mm = ra.mean(0), ma.mean(0)
        se = np.sqrt(ra.var(0, ddof=1) / a.runs + ma.var(0, ddof=1) / a.runs)
        diff = np.abs(mr - mm)
        z = np.where(se > 0, diff / np.where(se > 0, se, 1), np.where(diff > 1e-6, np.inf, 0.0))
        p = np.vectorize(lambda x: erfc(x / sqrt(2)))(z)
        alpha = 1 - (1 - 0.01) ** (1 / p.size)
        passed = np.all(p >= alpha, axis=-1)
        rate = float(passed.mean())
        ref = 0.5 * (mr + mm)
        np.save(os.path.join(d, "fail_mask.npy"), ~passed)
        np.save(os.path.join(d, "reference.npy"), ref)
        wgt = 1.0 / (ref + 0.01) ** 2
        v_r = float(np.mean(ra.var(0, ddof=1) * wgt))  # expected relMSE of one SPP image
        v_m = float(np.mean(ma.var(0, ddof=1) * wgt))
        t_r, t_m = median_spread(rt), median_spread(mt)
        tr, tm = t_r[0] * v_r / 1e-3, t_m[0] * v_m / 1e-3
        # The uncertainty of the variance ratio (fireflies make it heavy-tailed): the
        # runs resampled with replacement, 5 and 95 % points of the time ratio.
        rng = np.random.default_rng(1)
        boot = []
        for _ in range(200):
            i, j = rng.integers(0, a.runs, a.runs), rng.integers(0, a.runs, a.runs)
            boot.append(float(np.mean(ra[i].var(0, ddof=1) * wgt)) / max(float(np.mean(ma[j].var(0, ddof=1) * wgt)), 1e-30))
        ratio_lo, ratio_hi = (float(q) * t_r[0] / t_m[0] for q in np.percentile(boot, [5, 95]))
        # 1b: the image means per run and channel.
        p_img, a_img, im_r, im_m = two_sample(ra.mean(axis=(1, 2)), ma.mean(axis=(1, 2)))
        img_pass = bool(np.all(p_img >= a_img))
        img_diff = float(im_r.mean() / im_m.mean() - 1)
        img_se = float(np.sqrt(ra.mean(axis=(1, 2, 3)).var(ddof=1) / a.runs + ma.mean(axis=(1, 2, 3)).var(ddof=1) / a.runs) / im_m.mean())
        # 1c: the block means.
        b = a.block
        hb, wb = h // b, w // b
        blocks = lambda x: x[:, : hb * b, : wb * b].reshape(len(x), hb, b, wb, b, 3).mean(axis=(2, 4))
        p_blk, a_blk, _, _ = two_sample(blocks(ra), blocks(ma))
        bad_blocks = int(np.sum(np.any(p_blk < a_blk, axis=-1)))
        all_pass = rate >= 0.9975 and img_pass and bad_blocks == 0
        energy = ""
        if name.startswith(("furnace", "fill")):
            seen = np.any((np.abs(mr - 1) > 1e-6) | (np.abs(mm - 1) > 1e-6), axis=-1)
            e_r = 1 - ra[:, seen].mean(axis=(1, 2))
            e_m = 1 - ma[:, seen].mean(axis=(1, 2))
            energy = (f"{e_r.mean():.5f} ± {e_r.std(ddof=1) / math.sqrt(a.runs):.5f} / {e_m.mean():.5f} ± {e_m.std(ddof=1) / math.sqrt(a.runs):.5f} "
                      f"(Δ {e_r.mean() - e_m.mean():+.5f}; {int(seen.sum())} px)")
        print(f"{name}: {'PASS' if all_pass else 'FAIL'} — per-pixel Z-test pass rate {100 * rate:.2f} % ({'pass' if rate >= 0.9975 else 'FAIL'}); "
              f"image mean rta/mitsuba - 1 = {100 * img_diff:+.3f} % ± {100 * img_se:.3f} % (min p {p_img.min():.2e} vs level {a_img:.2e}: {'pass' if img_pass else 'FAIL'}); "
              f"{bad_blocks} of {hb * wb} {b}x{b} blocks fail; relMSE(mean rta vs mean mitsuba) {rel_mse(mr, mm):.2e}; "
              f"meshes {meshes or 'none'}" + (f"; energy lost rta / mitsuba {energy}" if energy else ""), flush=True)
        print(f"   {a.spp} spp: rta {t_r[0]:.3f} s [{t_r[1]:.3f}-{t_r[2]:.3f}], relMSE {v_r:.2e}; mitsuba {a.variant} {t_m[0]:.3f} s [{t_m[1]:.3f}-{t_m[2]:.3f}], relMSE {v_m:.2e}")
        c_r, c_m = float(np.median(cpu["rta"])), float(np.median(cpu["mitsuba"]))
        print(f"   time to relMSE 1e-3: rta {tr:.3f} s, mitsuba {tm:.3f} s, ratio {tr / tm:.2f} [bootstrap 5-95 %: {ratio_lo:.2f}-{ratio_hi:.2f}] (per-sample cost {t_r[0] / t_m[0]:.2f} x variance {v_r / v_m:.2f}); "
              f"CPU s per {a.spp}-spp run: rta {c_r:.3f} (whole process), mitsuba {c_m:.3f}")
        series = [int(s) for s in a.series.split(",") if s]
        sr = ""
        if series:
            rs, ms = [], []
            for s in series:
                rs.append(rta(name, s, 7))
                ms.append(mts(s, 7))
            r_err = [(t, rel_mse(img, ref)) for img, t in rs]
            m_err = [(t, rel_mse(img, ref)) for img, t in ms]
            floor = 0.5 * (v_r + v_m) / (2 * a.runs)
            (sr_r, how_r), (sr_m, how_m) = time_to(r_err), time_to(m_err)
            sr = f"{sr_r:.2f} / {sr_m:.2f}"
            print(f"   series (reference floor relMSE {floor:.1e}): time to 1e-3 rta {sr_r:.3f} s ({how_r}), mitsuba {sr_m:.3f} s ({how_m})")
            print("     rta      " + "  ".join(f"{s}spp {t:.3f}s {e:.2e}" for s, (t, e) in zip(series, r_err)))
            print("     mitsuba  " + "  ".join(f"{s}spp {t:.3f}s {e:.2e}" for s, (t, e) in zip(series, m_err)))
        load1 = os.getloadavg()[0]
        rows.append((name, rate, t_r, v_r, tr, t_m, v_m, tm, sr, load0, load1, c_r, c_m, ratio_lo, ratio_hi))
        checks.append((name, rate, img_diff, img_se, float(p_img.min()), bad_blocks, hb * wb, all_pass, v_r / v_m, energy))

    print(f"\nMitsuba {a.variant} ({a.mitsuba_sampler} sampler; rta: Owen-scrambled Sobol), {w}x{h} pixels, {a.runs} runs x {a.spp} spp per renderer; {os.cpu_count()} CPUs, rta threads = Mitsuba threads = all"
          + (f"; Mitsuba's images scaled by {a.bias}" if a.bias != 1 else "") + ".\n")
    print(f"| scene | per-pixel pass (≥ 99.75 %) | image mean rta / Mitsuba − 1 (± s.e.) | min p (level {1 - 0.99 ** (1 / 3):.1e}) | failing {a.block}×{a.block} blocks | all three | variance per sample rta / Mitsuba | energy lost rta / Mitsuba |")
    print("|---|---:|---:|---:|---:|---|---:|---|")
    for name, rate, d, se_, pmin, bad, nb, ok, vr, energy in checks:
        print(f"| {name} | {100 * rate:.2f} % | {100 * d:+.3f} % (± {100 * se_:.3f} %) | {pmin:.1e} | {bad} of {nb} | {'**pass**' if ok else '**FAIL**'} | {vr:.2f} | {energy} |")
    print()
    print(f"| scene | Z-test pass (≥ 99.75 %) | rta s/{a.spp} spp median [min–max] | Mitsuba s/{a.spp} spp | rta relMSE@{a.spp} | Mitsuba relMSE@{a.spp} "
          f"| rta s to 1e-3 | Mitsuba s to 1e-3 | rta / Mitsuba [bootstrap 5–95 %] | CPU s/run rta / Mitsuba | series check rta / Mitsuba s | load 1 min (start, end) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, rate, t_r, v_r, tr, t_m, v_m, tm, sr, l0, l1, c_r, c_m, lo, hi in rows:
        print(f"| {name} | {100 * rate:.2f} % | {t_r[0]:.3f} [{t_r[1]:.3f}–{t_r[2]:.3f}] | {t_m[0]:.3f} [{t_m[1]:.3f}–{t_m[2]:.3f}] | {v_r:.2e} | {v_m:.2e} "
              f"| {tr:.2f} | {tm:.2f} | **{tr / tm:.2f}** [{lo:.2f}–{hi:.2f}] | {c_r:.3f} / {c_m:.3f} | {sr} | {l0:.1f}, {l1:.1f} |")


if __name__ == "__main__":
    main()
