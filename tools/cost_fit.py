#!/usr/bin/python3
"""cost_fit.py — softvs's frame time as a straight line in pixels and in triangles.

usage: tools/cost_fit.py [--softvs PATH] [--rounds N] [--frames F] [--threads T]
                         [--sizes WxH,...] [--segments UxV,...] [--help]

Runs `softvs bench` (a frame = clear + all draws + finish; 2 warm-up frames, then F timed; each
process reports its median) as separate processes, N rounds interleaved over all points, and takes
the median of the per-process medians of each point:
  * pixels:    the lpbench sphere (workload a) and the 16 fill quads (workload c) at each --sizes
               (default 640x480,1280x720,1920x1080,3840x2160); x = megapixels;
  * triangles: the lpbench sphere scene with each --segments (default 100x50,316x158,1000x500,
               2000x1000: 9,800 / 99,224 / 998,000 / 3,996,000 triangles) at 1920x1080;
               x = millions of triangles;
and fits ms = a + b·x by least squares, printing the slope b, the intercept a and R². Also the peak
RSS of workload b (1,032,192 triangles at 1920x1080) and of each triangle count, from bench's stderr.

Output (stdout): Markdown. Progress goes to stderr. Python 3 standard library only.
"""
import argparse
import json
import os
import re
import sys
import tempfile
from statistics import median

import bench_run  # beside this script

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def pairs(text, what):
    """'640x480,1280x720' -> [(640, 480), (1280, 720)]."""
    out = []
    for item in text.split(","):
        m = re.fullmatch(r"([1-9][0-9]*)x([1-9][0-9]*)", item)
        if not m:
            raise argparse.ArgumentTypeError(f"{what}: expected a list like 640x480,1280x720, got '{item}'")
        out.append((int(m[1]), int(m[2])))
    if len(out) < 2:
        raise argparse.ArgumentTypeError(f"{what}: a line needs at least two points")
    return out


def positive(text):
    if not re.fullmatch(r"[1-9][0-9]*", text):
        raise argparse.ArgumentTypeError(f"expected a positive integer, got '{text}'")
    return int(text)


def bench(args, bench_args):
    """One softvs bench process: (ms_per_frame_median, tris, (peak RSS, RSS before loading) MiB or None)."""
    cmd = [args.softvs, "bench", "--scenes", os.path.join(REPO, "scenes"), "--frames", str(args.frames)]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    f, rss = bench_run.run(cmd + bench_args, "cost_fit.py")
    return float(f[7]), int(f[3]), rss


def sphere_scene(directory, u, v):
    """The lpbench sphere scene with U x V segments at 1920x1080, as a file in `directory`."""
    with open(os.path.join(REPO, "scenes", "lpbench_sphere.json")) as f:
        scene = json.load(f)
    scene["image"].update(width=1920, height=1080)
    scene["objects"][0]["mesh"]["segments"] = [u, v]
    path = os.path.join(directory, f"sphere_{u}x{v}.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def fit(xs, ys):
    """Least squares ms = a + b x: (a, b, R²)."""
    n, mx, my = len(xs), sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss_res = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return a, b, (1 - ss_res / ss_tot) if ss_tot > 0 else 1.0


def measure(args, points):
    """points: [(series, label, x, bench args)] -> {index: (median ms, tris, max RSS)}, interleaved."""
    runs = {i: [] for i in range(len(points))}
    for r in range(args.rounds):
        for i, (series, label, _, bench_args) in enumerate(points):
            ms, tris, rss = bench(args, bench_args)
            runs[i].append((ms, tris, rss))
            print(f"[round {r + 1}/{args.rounds}] {series} {label}: {ms:.3f} ms", file=sys.stderr)
    out = {}
    for i, v in runs.items():
        rss = [x[2] for x in v if x[2] is not None]
        out[i] = (median(x[0] for x in v), v[0][1], max(rss) if rss else None)  # the largest peak
    return out


def report(title, unit, rows, show_rss):
    """rows: [(label, x, ms, tris, rss)] -> Markdown table and fit."""
    print(f"### {title}\n")
    print(f"| point | x ({unit}) | triangles | ms |" + (" peak RSS MiB |" if show_rss else ""))
    print("|---|---:|---:|---:|" + ("---:|" if show_rss else ""))
    for label, x, ms, tris, rss in rows:
        extra = f" {rss[0]:.1f} |" if show_rss and rss is not None else (" – |" if show_rss else "")
        print(f"| {label} | {x:.4g} | {tris:,} | {ms:.3f} |{extra}")
    a, b, r2 = fit([r[1] for r in rows], [r[2] for r in rows])
    print(f"\nms = a + b·x: slope b = {b:.4g} ms per {unit}, intercept a = {a:.4g} ms, R² = {r2:.4f}\n")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n".join(__doc__.split("\n")[4:]))
    p.add_argument("--softvs", default=os.path.join(REPO, "build", "bin", "softvs"), help="the softvs binary")
    p.add_argument("--rounds", type=positive, default=3, help="processes per point (default 3)")
    p.add_argument("--frames", type=positive, default=10, help="timed frames per process (default 10)")
    p.add_argument("--threads", type=positive, default=None, help="threads (default: all cores)")
    p.add_argument("--sizes", type=lambda t: pairs(t, "--sizes"),
                   default=pairs("640x480,1280x720,1920x1080,3840x2160", "--sizes"),
                   help="image sizes of the pixel lines (default 640x480,1280x720,1920x1080,3840x2160)")
    p.add_argument("--segments", type=lambda t: pairs(t, "--segments"),
                   default=pairs("100x50,316x158,1000x500,2000x1000", "--segments"),
                   help="sphere segments of the triangle line (default 100x50,316x158,1000x500,2000x1000)")
    args = p.parse_args()
    if not os.access(args.softvs, os.X_OK):
        sys.exit(f"error: '{args.softvs}' not found; build it with: cmake --build build -j2 --target softvs")
    with tempfile.TemporaryDirectory() as tmp:
        points = []
        for workload, name in (("a", "sphere 64×32"), ("c", "16 fill quads")):
            for w, h in args.sizes:
                points.append((name, f"{w}×{h}", w * h / 1e6, ["--workload", workload, "--size", f"{w}x{h}"]))
        for u, v in args.segments:
            points.append(("triangles", f"sphere {u}×{v}", 2 * u * (v - 1) / 1e6,
                           ["--scene", sphere_scene(tmp, u, v)]))
        points.append(("rss", "(b)", 0, ["--workload", "b"]))
        results = measure(args, points)
    threads = f"{args.threads} threads" if args.threads else "all cores"
    print(f"softvs frame time, {threads}, {args.frames} timed frames per process, median of {args.rounds} "
          f"processes ({args.softvs})\n")
    for series, unit, title in (("sphere 64×32", "Mpixel", "Sphere 64×32 against image size"),
                                ("16 fill quads", "Mpixel", "16 fill quads (b2f) against image size"),
                                ("triangles", "Mtriangle", "Sphere against triangle count, 1920×1080")):
        rows = [(label, x, *results[i]) for i, (s, label, x, _) in enumerate(points) if s == series]
        report(title, unit, rows, series == "triangles")
    ms, tris, rss = results[len(points) - 1]
    rss_text = f"{rss[0]:.1f} MiB ({rss[1]:.1f} MiB before it loaded)" if rss is not None else "unknown"
    print(f"Workload (b), {tris:,} triangles at 1920×1080: peak RSS {rss_text}, {ms:.2f} ms per frame.")


if __name__ == "__main__":
    main()
