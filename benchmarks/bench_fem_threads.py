"""ccx wall time on one and two threads, alone and beside a busy process: the evidence for the default.

`symfold reproduce` runs its sections in two worker processes on a 2-core machine, so the CalculiX
runs of the fem section share the cores with another section. This script times the same decks
(the closed-form plate, the specimen's modes, the width study, one fine mesh) with ``threads`` 1
and 2, first alone and then while a second process spins on one core, and prints the ratios.

Run: python benchmarks/bench_fem_threads.py [--json out.json] [--repeats N]
"""
from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import subprocess
import sys

from symfold.fem.buckling import buckle
from symfold.fem.plate import plate_buckling
from symfold.fem.run import find_ccx
from symfold.fem.study import width_sweep

#: case -> ccx's own wall time of all its runs, given the thread count
CASES = {
    "plate 16 x 16 S8R": lambda threads: plate_buckling(mesh=(16, 16), threads=threads).wall_time_s,
    "specimen modes 4 x 64": lambda threads: buckle(180.0, compare=False,
                                                    threads=threads).solver.extra["ccx_wall_time_s"],
    "width study, 5 widths, 4 x 64": lambda threads: sum(width_sweep(compare=False, threads=threads).wall_times_s),
    "specimen modes 8 x 256": lambda threads: buckle(180.0, compare=False, mesh=(8, 256),
                                                     threads=threads).solver.extra["ccx_wall_time_s"],
}


@contextlib.contextmanager
def _busy_core(enabled: bool):
    """A second process spinning on one core (what the other reproduce section does to ccx)."""
    if not enabled:
        yield
        return
    spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        yield
    finally:
        spinner.kill()
        spinner.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    if find_ccx() is None:
        print("ccx is not installed: nothing to measure")
        return
    rows = []
    for case, ccx_seconds in CASES.items():
        row = {"case": case}
        for busy in (False, True):
            for threads in (1, 2):
                with _busy_core(busy):
                    times = [ccx_seconds(threads) for _ in range(args.repeats)]
                row[f"{'busy' if busy else 'alone'}_{threads}"] = statistics.median(times)
        rows.append(row)
        print(f"measured {case}", flush=True)
    print(f"\nccx wall time, s (median of {args.repeats}); ratio = 2 threads / 1 thread\n")
    print("| case | alone, 1 thread | alone, 2 threads | ratio | beside a busy core, 1 | busy, 2 | ratio |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['alone_1']:.2f} | {r['alone_2']:.2f} | {r['alone_2'] / r['alone_1']:.2f} | "
              f"{r['busy_1']:.2f} | {r['busy_2']:.2f} | {r['busy_2'] / r['busy_1']:.2f} |")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=2)


if __name__ == "__main__":
    main()
