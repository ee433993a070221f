"""bench_run.py — one `softvs bench` process and its CSV line, for cost_fit.py and ab_bench.py.

Python 3 standard library only.
"""
import re
import subprocess
import sys

RSS = re.compile(r"peak RSS ([0-9.]+) MiB(?: \(([0-9.]+) MiB before it loaded\))?")


def run(command, who):
    """Runs `command` (softvs bench for one workload): its CSV line's fields (lpbench's columns,
    driver,threads,mesh,tris,width,height,lighting,ms_per_frame_median,...) and the peak RSS it
    reported, (MiB, MiB before loading) or None. Exits naming `who` and the command when the process
    fails or prints other than one result line."""
    r = subprocess.run(command, capture_output=True, text=True)
    shown = " ".join(command)
    if r.returncode != 0:
        sys.exit(f"{who}: {shown} exited {r.returncode}: {r.stderr.strip()}")
    lines = [l for l in r.stdout.splitlines() if l.startswith("softvs,")]
    if len(lines) != 1:
        sys.exit(f"{who}: expected one CSV line from {shown}, got: {r.stdout!r}")
    rss = RSS.search(r.stderr)
    return lines[0].split(","), (float(rss[1]), float(rss[2] or "nan")) if rss else None
