"""Embree peer for rta1/benches/bvh.rs: traces the same meshes and rays with Embree
(PyPI `embreex`, Embree 4 through Cython) and prints build time and single-thread
Mrays/s beside what rta measured.

Usage:  cargo bench -p rta1 --bench bvh   (writes $TMPDIR/rta-bench/*.bin)
        pip install embreex numpy && python3 rta1/benches/embree_peer.py

Notes on fairness, stated in the output:
- Both trace f32 triangles: Embree's vertices are the f64 ones rounded to f32, rta's are
  rounded to f32 about the mesh's centre (so they differ by f32 rounding). Hits are
  compared (hit/miss and triangle) and the disagreements counted: they are rays within
  f32 rounding of an edge.
- Embree picks its ISA at run time (SSE2 to AVX-512; on an AVX2/AVX-512 CPU it builds
  8-wide BVHs and tests 8 triangles at once); rta is portable code for baseline x86-64
  (SSE2, 4 lanes). The CPU's flags are printed.
- `EmbreeScene.run` loops over the rays in C, calling rtcIntersect1 once per ray on one
  thread; the whole batch is one Python call. Its binding overhead is measured as the
  time of a call with one ray (a fixed cost per call) and the time to convert the
  f64 arrays to f32 (done outside the timed loop, as rta's rays are prepared outside).
- Embree's build runs on its own (TBB) threads; rta's build uses rayon on the same cores.
- For primary rays both sides also print the time per ray by class (hits, rays that miss
  the mesh's bounding box, rays that enter it and miss): where each spends its time.
"""

import os
import struct
import sys
import tempfile
import time

import numpy as np
from embreex import rtcore_scene as rtcs
from embreex.mesh_construction import TriangleMesh

DIR = os.path.join(tempfile.gettempdir(), "rta-bench")
REPS = 7


def read_mesh(path):
    b = open(path, "rb").read()
    nv, nt = struct.unpack_from("<II", b, 0)
    v = np.frombuffer(b, dtype="<f8", count=nv * 3, offset=8).reshape(nv, 3)
    i = np.frombuffer(b, dtype="<u4", count=nt * 3, offset=8 + nv * 24).reshape(nt, 3)
    return v, i


def read_rays(path):
    b = open(path, "rb").read()
    (n,) = struct.unpack_from("<I", b, 0)
    rec = np.dtype([("o", "<f8", 3), ("d", "<f8", 3), ("t", "<f8"), ("tri", "<u4")])
    r = np.frombuffer(b, dtype=rec, count=n, offset=4)
    return r["o"], r["d"], r["t"], r["tri"]


def class_costs(scene, o, d, hit, v):
    """Embree's time per ray on the classes bvh.rs prints: rays rta finds a hit for, rays
    that miss the mesh's bounding box, and rays that enter it but miss the mesh. The
    time of a ray that misses the box is a floor: it includes the per-ray work of
    EmbreeScene.run's loop (it fills an RTCRayHit and writes eight result arrays)."""
    lo, hi = v.min(0), v.max(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        a, b = (lo - o) * inv, (hi - o) * inv
        misses_box = np.maximum(np.minimum(a, b).max(1), 0) > np.maximum(a, b).min(1)
    parts = []
    for label, sel in [("hits", hit), ("box misses", ~hit & misses_box), ("in-box misses", ~hit & ~misses_box)]:
        o32 = np.ascontiguousarray(o[sel], dtype=np.float32)
        d32 = np.ascontiguousarray(d[sel], dtype=np.float32)
        times = []
        for _ in range(REPS):
            t = time.perf_counter()
            scene.run(o32, d32, output=1)
            times.append(time.perf_counter() - t)
        med = median_spread(times)[0]
        parts.append(f"{label} {len(o32)} x {med / max(len(o32), 1) * 1e9:.1f} ns")
    return "single rays by class: " + ", ".join(parts)


def median_spread(ts):
    s = sorted(ts)
    return s[len(s) // 2], s[0], s[-1]


def main():
    if not os.path.isdir(DIR):
        sys.exit(f"{DIR} not found: run `cargo bench -p rta1 --bench bvh` first")
    print(f"Embree (embreex) peer, {REPS} repetitions; median [min - max]")
    print("Embree: EmbreeScene.run = a C loop calling rtcIntersect1 once per ray, one thread; ISA chosen by Embree at run time")
    try:
        flags = next(l for l in open("/proc/cpuinfo") if l.startswith("flags")).split()
        print("CPU SIMD flags:", " ".join(f for f in ["sse2", "sse4_2", "avx", "avx2", "avx512f"] if f in flags))
    except (OSError, StopIteration):
        pass
    for k, name in [(1, "bunny subdivided"), (2, "procedural height field")]:
        mp = os.path.join(DIR, f"mesh-{k}.bin")
        if not os.path.exists(mp):
            continue
        v, idx = read_mesh(mp)
        v32 = v.astype(np.float32)
        i32 = idx.astype(np.int32)
        builds = []
        for _ in range(REPS):
            t = time.perf_counter()
            scene = rtcs.EmbreeScene()
            TriangleMesh(scene, v32, i32)
            scene.run(np.zeros((1, 3), np.float32), np.ones((1, 3), np.float32))  # commits the BVH
            builds.append(time.perf_counter() - t)
        med, lo, hi = median_spread(builds)
        nt = len(idx)
        print(f"\n{name}: {nt} triangles; build {med*1e3:.1f} ms [{lo*1e3:.1f} - {hi*1e3:.1f}], {nt/med/1e6:.2f} Mtris/s")
        one_o = np.zeros((1, 3), np.float32)
        one_d = np.array([[0.0, 0.0, 1.0]], np.float32)
        calls = []
        for _ in range(200):
            t = time.perf_counter()
            scene.run(one_o, one_d, output=1)
            calls.append(time.perf_counter() - t)
        per_call = median_spread(calls)[0]
        for kind in ["primary", "random"]:
            rp = os.path.join(DIR, f"rays-{k}-{kind}.bin")
            o, d, t_rta, tri_rta = read_rays(rp)
            t = time.perf_counter()
            o32 = np.ascontiguousarray(o, dtype=np.float32)
            d32 = np.ascontiguousarray(d, dtype=np.float32)
            convert = time.perf_counter() - t
            times = []
            for _ in range(REPS):
                t = time.perf_counter()
                res = scene.run(o32, d32, output=1)
                times.append(time.perf_counter() - t)
            med, lo, hi = median_spread(times)
            n = len(o)
            hit_e = res["geomID"] != -1
            hit_r = t_rta >= 0
            disagree = int(np.sum(hit_e != hit_r)) + int(np.sum((hit_e & hit_r) & (res["primID"].astype(np.int64) != tri_rta.astype(np.int64))))
            print(
                f"  {kind:<8} {n:>7} rays: {n/med/1e6:.2f} Mrays/s [{n/hi/1e6:.2f} - {n/lo/1e6:.2f}]  "
                f"hit {100*hit_e.mean():.1f} %  disagreements with rta {disagree} ({100*disagree/n:.3f} %)"
            )
            print(
                f"           binding overhead: {per_call*1e6:.1f} us per call (one call per batch, "
                f"{100*per_call/med:.3f} % of it), f64->f32 conversion {convert*1e3:.2f} ms (not timed)"
            )
            if kind == "primary":
                print("           " + class_costs(scene, o, d, hit_r, v))


if __name__ == "__main__":
    main()
