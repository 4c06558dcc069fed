#!/usr/bin/env python3
"""rta against POV-Ray 3.7 on the same work, side by side.

For each benchmark scene the script writes the POV-Ray twin with `rta export --to
povray` (same camera, primitives, floor, lamps, depth, sampling), then renders it with
rta and with POV-Ray *alternately*, several repetitions, at 1 and 2 threads, and reports
medians with their spread (min-max) of wall and CPU time (user + system of the child
process), rays per second, the speed-up POV-Ray time / rta time, rta's rays by kind and
its time per phase (from `--stats`), and the work each renderer did (camera rays per
pixel, depth, primitives).

    python3 rta/benches/vs_povray.py                 # everything, 3 repetitions
    python3 rta/benches/vs_povray.py --reps 5 --scenes pcrt sparc
    python3 rta/benches/vs_povray.py --quick         # quarter resolution, 1 repetition

It builds rta with `cargo build --release` unless `--rta PATH` is given, and needs
`povray` on PATH (Debian: apt-get install povray; create ~/.povray/3.7 first). The
machine may be shared: alternation spreads any load over both renderers, and the
spread column says how noisy a figure is. The report is Markdown on stdout.
"""

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# name: (scene file relative to the root, width, height, spp, max depth, note)
SCENES = {
    "sparc": ("scenes/sparc.rta", 1152, 900, 1, 5, "thesis: Sun SPARCstation 1, just under 6 minutes"),
    "pcrt": ("scenes/pcrt.rta", 1024, 1024, 4, 5, "thesis: IBM PC RT, 1 h 15 min (at 1 sample per pixel)"),
    "default": ("scenes/default.rta", 640, 480, 4, 5, ""),
    "spheres1000": ("scenes/spheres1000.rta", 640, 480, 1, 5, "1 000 spheres"),
    "mesh": ("scenes/mesh.toml", 640, 480, 4, 5, "the Stanford bunny (3 674 triangles), a mirror and a glass ball"),
}
THESIS_SECONDS = {"sparc": 6 * 60, "pcrt": 75 * 60}


def run(cmd, env=None):
    """Runs cmd; returns (wall seconds, stdout, stderr, exit status)."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    out, err = p.communicate()
    wall = time.perf_counter() - t0
    return wall, out.decode(errors="replace"), err.decode(errors="replace"), p.returncode


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd, env=None):
    """Runs cmd; returns (wall, CPU, stdout, stderr). CPU is the user + system time of
    the child, read from this process's children totals around the run (one child at
    a time)."""
    c0 = child_cpu()
    wall, out, err, code = run(cmd, env)
    cpu = child_cpu() - c0
    if code != 0:
        sys.exit(f"failed ({code}): {' '.join(map(str, cmd))}\n{err[-2000:]}")
    return wall, cpu, out, err


def rta_stats(text):
    """The numbers of rta's --stats report."""
    s = {}
    m = re.search(r"rays\s+camera (\d+)\s+shadow (\d+)\s+reflection (\d+)\s+refraction (\d+)\s+total (\d+)", text)
    if m:
        s.update(zip(["camera", "shadow", "reflection", "refraction", "total"], map(int, m.groups())))
    m = re.search(r"time\s+parse ([\d.]+) s\s+build ([\d.]+) s\s+render ([\d.]+) s\s+write ([\d.]+) s", text)
    if m:
        s.update(zip(["parse", "build", "render", "write"], map(float, m.groups())))
    return s


def pov_stats(text):
    """The numbers of POV-Ray's render statistics."""
    s = {}
    for key, pat in [
        ("pixels", r"Pixels:\s+(\d+)"),
        ("samples", r"Samples:\s+(\d+)"),
        ("rays", r"Rays:\s+(\d+)\s+Saved"),
        ("shadow", r"Shadow Ray Tests:\s+(\d+)"),
        ("reflection", r"Reflected Rays:\s+(\d+)"),
        ("refraction", r"Refracted Rays:\s+(\d+)"),
        ("transmitted", r"Transmitted Rays:\s+(\d+)"),
    ]:
        m = re.search(pat, text)
        s[key] = int(m.group(1)) if m else 0
    m = re.search(r"Trace Time:.*\(([\d.]+) seconds\)", text)
    s["trace"] = float(m.group(1)) if m else 0.0
    return s


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def spread(xs):
    return f"{med(xs):.3f} [{min(xs):.3f}–{max(xs):.3f}]" if xs else "–"


def build_rta():
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    subprocess.run(["cargo", "build", "--release", "-p", "rta", "-q"], cwd=ROOT, check=True)
    return target / "release" / "rta"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rta", help="the rta binary (default: cargo build --release)")
    ap.add_argument("--povray", default="povray")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--quick", action="store_true", help="half width and height, 1 repetition")
    args = ap.parse_args()
    if args.quick:
        args.reps = 1
    rta = Path(args.rta) if args.rta else build_rta()
    if not shutil.which(args.povray):
        sys.exit("povray not found: apt-get install povray (and mkdir -p ~/.povray/3.7)")
    work = Path(tempfile.mkdtemp(prefix="rta-vs-povray-"))
    # POV-Ray wants a writable configuration directory.
    home = work / "home"
    (home / ".povray" / "3.7").mkdir(parents=True)
    env = dict(os.environ, HOME=str(home))
    env.pop("RUST_BACKTRACE", None)

    results = []
    skipped = []
    for name in args.scenes:
        if name not in SCENES:
            sys.exit(f"unknown scene {name}; known: {', '.join(SCENES)}")
        rel, w, h, spp, depth, note = SCENES[name]
        path = ROOT / rel
        if not path.exists():
            skipped.append(f"{name}: {rel} is not in this tree")
            continue
        if args.quick:
            w, h = w // 2, h // 2
        pov = work / f"{name}.pov"
        timed([rta, "export", "--to", "povray", path, "-o", pov, "--width", str(w), "--height", str(h),
               "--spp", str(spp), "--max-depth", str(depth)], env)
        n = round(spp ** 0.5)
        aa = ["+AM1", "+A0.0", f"+R{n}", "-J"] if spp > 1 else ["-A"]
        text = pov.read_text()
        prims = sum(1 for line in text.splitlines() if line.startswith(("sphere", "quadric", "mesh")))
        tris = sum(int(n) for n in re.findall(r"face_indices \{ (\d+)", text))
        if tris:
            prims = f"{prims} ({tris:,} triangles)"
        for threads in args.threads:
            r = {"scene": name, "threads": threads, "w": w, "h": h, "spp": spp, "depth": depth, "note": note,
                 "prims": prims, "rta_wall": [], "rta_cpu": [], "pov_wall": [], "pov_cpu": [], "rta": [], "pov": []}
            for rep in range(args.reps):
                order = ["rta", "pov"] if rep % 2 == 0 else ["pov", "rta"]
                for who in order:
                    if who == "rta":
                        wall, cpu, _, err = timed([rta, "render", path, "-o", work / f"{name}.png", "--width", str(w),
                                                   "--height", str(h), "--spp", str(spp), "--max-depth", str(depth),
                                                   "--threads", str(threads), "--stats"], env)
                        r["rta_wall"].append(wall)
                        r["rta_cpu"].append(cpu)
                        r["rta"].append(rta_stats(err))
                    else:
                        wall, cpu, out, err = timed([args.povray, f"+I{pov}", f"+O{work / (name + '-pov.png')}",
                                                     f"+W{w}", f"+H{h}", "-D", "-V", f"+WT{threads}", *aa], env)
                        r["pov_wall"].append(wall)
                        r["pov_cpu"].append(cpu)
                        r["pov"].append(pov_stats(out + err))
                print(f"  {name} {threads}t rep {rep + 1}: rta {r['rta_wall'][-1]:.2f} s, POV-Ray {r['pov_wall'][-1]:.2f} s",
                      file=sys.stderr)
            results.append(r)

    report(results, skipped, args)
    shutil.rmtree(work, ignore_errors=True)


def report(results, skipped, args):
    p = print
    load = os.getloadavg()
    p(f"## rta vs POV-Ray 3.7 — {args.reps} repetitions, alternating; median [min–max]\n")
    p(f"{os.cpu_count()} CPUs; load average at the end {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} (1 / 5 / 15 min). "
      "CPU time is user + system of the process; wall time includes start-up, parsing and writing the PNG.\n")
    p("| scene | size, spp, depth | threads | rta wall s | rta CPU s | POV-Ray wall s | POV-Ray CPU s | speed-up (POV/rta wall) | speed-up (CPU) |")
    p("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        sw = med(r["pov_wall"]) / med(r["rta_wall"])
        sc = med(r["pov_cpu"]) / med(r["rta_cpu"])
        p(f"| {r['scene']} | {r['w']}×{r['h']}, {r['spp']}, {r['depth']} | {r['threads']} | {spread(r['rta_wall'])} | "
          f"{spread(r['rta_cpu'])} | {spread(r['pov_wall'])} | {spread(r['pov_cpu'])} | **{sw:.2f}×** | {sc:.2f}× |")

    p("\n### Tracing alone: rays per second (all rays, shadow rays included) over rta's render phase and POV-Ray's own trace time (medians)\n")
    p("| scene | threads | rta rays | rta render s | rta Mrays/s (render) | POV-Ray rays | POV-Ray trace s (its report) | POV-Ray Mrays/s (trace) | speed-up, tracing only |")
    p("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        s, v = r["rta"][0], r["pov"][0]
        rta_rays = s.get("total", 0)
        pov_rays = v["rays"] + v["shadow"]
        render = med([x.get("render", 0) for x in r["rta"]])
        trace = med([x["trace"] for x in r["pov"]])
        p(f"| {r['scene']} | {r['threads']} | {rta_rays:,} | {render:.3f} | {rta_rays / render / 1e6:.2f} | {pov_rays:,} | "
          f"{trace:.3f} | {pov_rays / trace / 1e6 if trace else 0:.2f} | {trace / render if render else 0:.2f}× |")

    p("\n### Thread scaling (median wall, 1 thread / 2 threads; on a loaded machine a second thread may not get a core)\n")
    p("| scene | rta | POV-Ray |")
    p("|---|---|---|")
    by = {(r["scene"], r["threads"]): r for r in results}
    for name in dict.fromkeys(r["scene"] for r in results):
        if (name, 1) in by and (name, 2) in by:
            a, b = by[(name, 1)], by[(name, 2)]
            p(f"| {name} | {med(a['rta_wall']) / med(b['rta_wall']):.2f}× (render phase "
              f"{med([x['render'] for x in a['rta']]) / med([x['render'] for x in b['rta']]):.2f}×) | "
              f"{med(a['pov_wall']) / med(b['pov_wall']):.2f}× |")

    p("\n### The work each did (first repetition; identical in every one)\n")
    p("| scene | primitives | rta camera rays/pixel | POV-Ray camera rays/pixel | rta shadow | POV-Ray shadow tests | rta reflection | POV-Ray reflected | rta refraction | POV-Ray refracted |")
    p("|---|---|---|---|---|---|---|---|---|---|")
    seen = set()
    for r in results:
        if r["scene"] in seen:
            continue
        seen.add(r["scene"])
        s, v = r["rta"][0], r["pov"][0]
        px = r["w"] * r["h"]
        pov_camera = v["rays"] - v["reflection"] - v["refraction"] - v["transmitted"]
        p(f"| {r['scene']} | {r['prims']} + floor | {s.get('camera', 0) / px:.2f} | {pov_camera / px:.2f} | "
          f"{s.get('shadow', 0):,} | {v['shadow']:,} | {s.get('reflection', 0):,} | {v['reflection']:,} | "
          f"{s.get('refraction', 0):,} | {v['refraction'] + v['transmitted']:,} |")
    p("\nPOV-Ray's `+AM1 +A0.0 +R<n>` traces one ray per pixel corner first, then n×n per pixel: about 1 + n² "
      "camera rays per pixel against rta's n². Both stop at the same depth (`max_trace_level` = `--max-depth`, "
      "`adc_bailout 0`) and both send shadow rays through glass.")

    p("\n### rta's time per phase (median seconds) and rays by kind\n")
    p("| scene | threads | parse | build | render | write | camera | shadow | reflection | refraction |")
    p("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        s = r["rta"][0]
        ph = {k: med([x.get(k, 0) for x in r["rta"]]) for k in ["parse", "build", "render", "write"]}
        p(f"| {r['scene']} | {r['threads']} | {ph['parse']:.3f} | {ph['build']:.3f} | {ph['render']:.3f} | {ph['write']:.3f} | "
          f"{s.get('camera', 0):,} | {s.get('shadow', 0):,} | {s.get('reflection', 0):,} | {s.get('refraction', 0):,} |")

    thesis = [r for r in results if r["scene"] in THESIS_SECONDS]
    if thesis:
        p("\n### Against the thesis's machines\n")
        for r in thesis:
            t = THESIS_SECONDS[r["scene"]]
            p(f"- {r['scene']} at {r['w']}×{r['h']}, {r['spp']} spp, {r['threads']} thread(s): rta {med(r['rta_wall']):.2f} s "
              f"against {t / 60:.0f} min ({r['note']}): {t / med(r['rta_wall']):,.0f}× faster.")
    for s in skipped:
        p(f"\n(skipped {s})")


if __name__ == "__main__":
    main()
