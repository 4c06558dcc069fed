#!/usr/bin/env python3
"""Mutation run of the command line: truncations and byte flips of every scene, mesh,
MTL and glTF sample, each rendered at 8 x 6 (`rta render FILE`) under `timeout 10`.

Pass: every exit code is 0, 1 or 2, no stderr mentions a panic, no run hangs. A mutated
MTL file is loaded through a small OBJ that names it; glTF files keep their neighbours
(external buffers) beside them.

    tests/hostile/mutate.py [RTA [RUNS [JOBS [SAMPLE]]]]   (defaults: target/release/rta, 20000, 2)

With SAMPLE (a file name), only the runs of that sample are made (to find a bad run again:
run k mutates sample k mod the number of samples with the seed k).
"""
import glob
import os
import random
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from multiprocessing import Pool

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
rta = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target/release/rta"))
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 20000
jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 2
only = sys.argv[4] if len(sys.argv) > 4 else None
samples = sorted(
    glob.glob(os.path.join(root, "scenes/*.rta"))
    + glob.glob(os.path.join(root, "scenes/*.toml"))
    + glob.glob(os.path.join(root, "scenes/*.obj"))
    + glob.glob(os.path.join(root, "scenes/*.mtl"))
    + glob.glob(os.path.join(root, "tests/data/*.obj"))
    + glob.glob(os.path.join(root, "tests/data/*.mtl"))
    + glob.glob(os.path.join(root, "tests/data/*.gltf"))
    + glob.glob(os.path.join(root, "tests/data/*.glb"))
)
OBJ_FOR_MTL = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl bunny\nf 1 2 3\nusemtl a\nf 2 4 3\n"


def mutate(data, rng):
    if rng.random() < 0.3 or len(data) < 2:
        return data[: rng.randrange(len(data) + 1)], "truncated"
    b = bytearray(data)
    for _ in range(rng.choice([1, 1, 2, 4, 8, 32])):
        i = rng.randrange(len(b))
        b[i] = rng.randrange(256) if rng.random() < 0.5 else b[i] ^ (1 << rng.randrange(8))
    return bytes(b), "flipped"


def one(k):
    rng = random.Random(k)
    src = samples[k % len(samples)]
    data, how = mutate(open(src, "rb").read(), rng)
    d = tempfile.mkdtemp(prefix="rta-mut-")
    try:
        ext = os.path.splitext(src)[1]
        if ext == ".mtl":
            open(os.path.join(d, "m.mtl"), "wb").write(data)
            target = os.path.join(d, "m.obj")
            open(target, "wb").write(OBJ_FOR_MTL)
        else:
            if ext == ".toml" or ext == ".obj":
                # Keep the files a scene or mesh names (bunny.obj, bunny.mtl) beside it.
                for f in glob.glob(os.path.join(os.path.dirname(src), "bunny.*")):
                    shutil.copy(f, d)
            target = os.path.join(d, os.path.basename(src))
            open(target, "wb").write(data)
        cmd = ["timeout", "10", rta, "render", target, "--width", "8", "--height", "6", "--threads", "1", "-o", os.path.join(d, "o.png")]
        p = subprocess.run(cmd, capture_output=True)
        err = p.stderr.decode(errors="replace")
        bad = p.returncode not in (0, 1, 2) or "panicked" in err
        return (os.path.basename(src), how, p.returncode, bad, err.strip().splitlines()[:1], k)
    finally:
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    os.nice(19)
    with Pool(jobs) as pool:
        ks = [k for k in range(runs) if only is None or os.path.basename(samples[k % len(samples)]) == only]
        results = pool.map(one, ks, chunksize=16)
    codes = Counter(r[2] for r in results)
    bad = [r for r in results if r[3]]
    print(f"{len(results)} runs over {len(samples)} samples; exit codes: {dict(sorted(codes.items()))}")
    print(f"exit codes other than 0/1/2: {sum(1 for r in results if r[2] not in (0, 1, 2))}, panics: {sum(1 for r in bad if r[4] and 'panicked' in r[4][0])}, hangs (timeout, 124): {codes.get(124, 0)}")
    for r in bad[:10]:
        print("  BAD:", r)
    sys.exit(1 if bad else 0)
