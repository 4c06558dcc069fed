#!/usr/bin/env python3
"""Checkpoints that cannot resume wrong, and interrupts that lose nothing.

1. A real checkpoint (a render interrupted by SIGINT) is damaged 20 ways: bit flips
   anywhere (header and tiles), truncations, tile headers moved off the 16 x 16 grid
   or shrunk to 1 x 1 with their checksums recomputed (so only the grid check can
   catch them), a tile saved twice, a tile count raised with the header checksum
   recomputed. Every one must be refused: exit 2, "damaged checkpoint".
2. 12 interrupt/resume cycles (SIGINT, then --resume) end in an image bit-identical
   to an uninterrupted render.

    tests/hostile/checkpoints.py [RTA]
"""
import os
import random
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
rta = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "target/release/rta"))
work = tempfile.mkdtemp(prefix="rta-ckpt-")
os.chdir(work)
ARGS = ["render", "--width", "320", "--height", "240", "--spp", "320", "--threads", "1", "--checkpoint-every", "1"]
HEADER = 8 + 16 + 8 + 4 + 4 + 4 + 4
failures = 0


def render(out, ckpt, resume=False, interrupt_after=None):
    cmd = [rta] + ARGS + ["-o", out, "--checkpoint", ckpt] + (["--resume"] if resume else [])
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if interrupt_after is not None:
        time.sleep(interrupt_after)
        p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    return p.returncode, err.decode(errors="replace").strip()


def records(data):
    """(offset, length) of each committed tile record."""
    count = struct.unpack_from("<I", data, HEADER - 8)[0]
    out, pos = [], HEADER
    for _ in range(count):
        w, h = struct.unpack_from("<II", data, pos + 8)
        n = 16 + w * h * 12 + 4
        out.append((pos, n))
        pos += n
    return out


def with_crc(body):
    return body + struct.pack("<I", zlib.crc32(body))


# --- 1. damaged checkpoints -----------------------------------------------------------
rc, err = render("part.exr", "good.ckpt", interrupt_after=2.5)
good = open("good.ckpt", "rb").read()
recs = records(good)
print(f"checkpoint: exit {rc}, {len(good)} bytes, {len(recs)} tiles ({err})")
assert rc == 130 and len(recs) >= 3, "the interrupted render saved too little to damage"
rng = random.Random(16)
damaged = []
for k in range(7):
    pos = rng.randrange(len(good)) if k >= 2 else rng.randrange(HEADER)
    b = bytearray(good)
    b[pos] ^= 1 << rng.randrange(8)
    damaged.append((f"bit flip at byte {pos}", bytes(b)))
for cut in [10, HEADER - 1, HEADER + 7, recs[1][0] + 100, len(good) - 1]:
    damaged.append((f"truncated to {cut} bytes", good[:cut]))
for k, (dx, dy, w, h) in enumerate([(1, 0, 16, 16), (0, 8, 16, 16), (0, 0, 1, 1), (320, 0, 16, 16)]):
    off, n = recs[1]
    x, y, tw, th = struct.unpack_from("<IIII", good, off)
    pixels = good[off + 16 : off + n - 4]
    body = struct.pack("<IIII", x + dx, y + dy, w, h) + pixels[: w * h * 12]
    damaged.append((f"tile header off the grid ({x + dx}, {y + dy}, {w}x{h}), checksum recomputed", good[:off] + with_crc(body) + good[off + n :]))
# A tile saved twice, and a count raised: header checksum recomputed each time.
off, n = recs[0]
count = len(recs)
head = lambda c: with_crc(good[: HEADER - 8] + struct.pack("<I", c))
damaged.append(("tile 1 saved twice, count and checksum fixed", head(count + 1) + good[HEADER:] + good[off : off + n]))
damaged.append(("count raised by one, checksum fixed", head(count + 1) + good[HEADER:]))
damaged.append(("tile count 0xFFFFFFFF, checksum fixed", head(0xFFFFFFFF) + good[HEADER:]))
damaged.append(("record checksum flipped", good[: off + n - 1] + bytes([good[off + n - 1] ^ 0x80]) + good[off + n :]))
assert len(damaged) == 20
refused = 0
for what, data in damaged:
    open("bad.ckpt", "wb").write(data)
    p = subprocess.run([rta] + ARGS + ["-o", "bad.exr", "--checkpoint", "bad.ckpt", "--resume"], capture_output=True, timeout=60)
    msg = p.stderr.decode(errors="replace").strip()
    ok = p.returncode == 2 and "damaged checkpoint" in msg
    refused += ok
    print(f"  {'refused' if ok else 'NOT REFUSED'}: {what}: exit {p.returncode}: {msg[:110]}")
print(f"damaged checkpoints refused: {refused} of {len(damaged)}")
failures += len(damaged) - refused

# --- 2. interrupt/resume cycles ---------------------------------------------------------
for f in ["full.exr", "part.exr", "c.ckpt"]:
    if os.path.exists(f):
        os.remove(f)
start = time.monotonic()
p = subprocess.run([rta] + ARGS + ["-o", "full.exr"], capture_output=True, timeout=300)
assert p.returncode == 0, p.stderr
# Each run is interrupted after a twentieth of the uninterrupted render's time, so the
# twelve cycles cover some three fifths of the image however fast the machine is.
slice_s = (time.monotonic() - start) / 20
cycles, rc = 0, 130
while cycles < 12 and rc == 130:
    rc, err = render("part.exr", "c.ckpt", resume=cycles > 0, interrupt_after=slice_s)
    if rc == 130:
        cycles += 1
        print(f"  cycle {cycles}: {err}")
if rc == 130:
    rc, err = render("part.exr", "c.ckpt", resume=True)
same = open("full.exr", "rb").read() == open("part.exr", "rb").read() if os.path.exists("part.exr") else False
print(f"interrupt/resume cycles: {cycles}, last exit {rc}, image bit-identical to the uninterrupted one: {same}")
if not (cycles >= 12 and rc == 0 and same):
    failures += 1
sys.exit(1 if failures else 0)
