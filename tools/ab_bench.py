#!/usr/bin/python3
"""ab_bench.py — two softvs binaries' frame times, side by side, in an order that cannot favour either.

usage: tools/ab_bench.py [--workloads "a d s"] [--rounds N] [--frames F] [--threads T] [--cpu C]
                         OLD NEW

Runs `softvs bench --workload W --threads T --frames F` of each binary as separate processes, one
workload a process, N rounds. Round r runs OLD then NEW when r is odd and NEW then OLD when it is
even (ABBA): in this VM, which of two back-to-back processes runs first moved workload (d) by a
quarter or more either way (docs/performance.md, "How it is measured"), so a fixed order measures the order.
Each process reports its median frame; the table gives the median of those per binary and their
ratio. --cpu pins every process to that CPU (`taskset -c`; the VM's vCPUs differ in speed), which
is what one-thread A/Bs want.

Output (stdout): CSV, `workload,threads,old_ms,new_ms,new_over_old,rounds`, one line a workload.
Progress goes to stderr. Python 3 standard library only.
"""
import argparse
import os
import sys
from statistics import median

import bench_run  # beside this script


def bench(binary, workload, args):
    """One process: the workload's mesh-size key and its median ms."""
    command = [binary, "bench", "--workload", workload, "--threads", str(args.threads), "--frames", str(args.frames)]
    if args.cpu is not None:
        command = ["taskset", "-c", str(args.cpu)] + command
    f, _ = bench_run.run(command, "ab_bench.py")
    return f"{f[2]}-{f[4]}x{f[5]}", float(f[7])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--workloads", default="a d s", help="bench workloads, space- or comma-separated")
    p.add_argument("--rounds", type=int, default=8)
    p.add_argument("--frames", type=int, default=20)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--cpu", type=int, default=None)
    args = p.parse_args()
    for name in (args.old, args.new):
        if not (os.path.isfile(name) and os.access(name, os.X_OK)):
            sys.exit(f"ab_bench.py: {name}: not an executable file")
    if args.rounds < 1 or args.frames < 1 or args.threads < 1:
        sys.exit("ab_bench.py: --rounds, --frames and --threads must be at least 1")
    workloads = args.workloads.replace(",", " ").split()
    times = {}  # (workload, which) -> [ms]
    keys = {}
    for r in range(1, args.rounds + 1):
        order = ("old", "new") if r % 2 == 1 else ("new", "old")
        for w in workloads:
            for which in order:
                key, ms = bench(getattr(args, which), w, args)
                keys[w] = key
                times.setdefault((w, which), []).append(ms)
        print(f"round {r}/{args.rounds} done", file=sys.stderr)
    print("workload,threads,old_ms,new_ms,new_over_old,rounds")
    for w in workloads:
        old, new = median(times[(w, "old")]), median(times[(w, "new")])
        print(f"{keys[w]},{args.threads},{old:.4f},{new:.4f},{new / old:.3f},{args.rounds}")


if __name__ == "__main__":
    main()
