#!/usr/bin/env python3
"""Radiosity against the path tracer on one image pair (both EXR, same size):
relMSE over the whole image, relMSE with geometric edges masked (pixels within 2 of a
place where the reference changes by more than 10 % between neighbours), and the
relative difference of 8 x 8 block means over the blocks that hold no masked pixel
(patch-sized areas away from edges).

    python3 rta/benches/radiosity_vs_pathtrace.py RADIOSITY.exr PATHTRACE.exr

Reads EXR through Mitsuba's Bitmap (`pip install mitsuba`), as vs_mitsuba.py does.
"""
import sys

import numpy as np


def read_exr(path):
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def rel_mse(v, ref, mask=None):
    e = (v - ref) ** 2 / (ref + 0.01) ** 2
    if mask is not None:
        e = e[mask]
    return float(np.mean(e))


rad, ref = read_exr(sys.argv[1]), read_exr(sys.argv[2])
lum = ref.mean(axis=2)
edge = np.zeros(lum.shape, dtype=bool)
for axis in (0, 1):
    a = lum
    b = np.roll(lum, -1, axis=axis)
    jump = np.abs(a - b) > 0.1 * np.maximum(np.maximum(a, b), 1e-3)
    edge |= jump | np.roll(jump, 1, axis=axis)
grown = edge.copy()
for _ in range(2):
    g = grown.copy()
    for axis in (0, 1):
        for s in (-1, 1):
            g |= np.roll(grown, s, axis=axis)
    grown = g
keep = ~grown
print(f"pixels {lum.size}, masked as edges {int(grown.sum())} ({grown.mean():.1%})")
print(f"relMSE whole image {rel_mse(rad, ref):.5f}; edges masked {rel_mse(rad, ref, keep):.5f}")
h, w = lum.shape
diffs = []
for j in range(0, h - 7, 8):
    for i in range(0, w - 7, 8):
        if grown[j:j + 8, i:i + 8].any():
            continue
        a = rad[j:j + 8, i:i + 8].mean(axis=(0, 1))
        b = ref[j:j + 8, i:i + 8].mean(axis=(0, 1))
        if b.mean() > 1e-3:
            diffs.append(float(np.abs(a - b).mean() / b.mean()))
d = np.array(diffs)
print(f"8x8 blocks away from edges: {len(d)}; relative difference of block means: median {np.median(d):.4f}, "
      f"90 % {np.quantile(d, 0.9):.4f}, max {d.max():.4f}; within 1 %: {np.mean(d <= 0.01):.0%}")
