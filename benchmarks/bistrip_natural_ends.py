"""The seeded random set of loads with natural ends (θ′ = 0 at both ends) in place of the paper's κa = κb, κ′a = −κ′b.

The set is ``bench_bistrip_path.random_loads`` (40 loads, seed 11, |N1| <= 0.25, |N2|, |N3| <= 0.075, default
parameters, torsion ends alternating). Each load is continued from zero load (``symfold.bistrip.reach``) on 24
and on 48 graded intervals; a load counts as solved when both arrive and their curvatures agree to 1e-6 at the
24-interval stations. The others are listed with the status of each mesh.

    python benchmarks/bistrip_natural_ends.py [--out FILE]
"""
from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_bistrip_path import random_loads  # noqa: E402

from symfold.bistrip.problem import BistripProblem  # noqa: E402
from symfold.bistrip.reach import reach  # noqa: E402
from symfold.errors import SymfoldError  # noqa: E402

MESHES = (24, 48)
AGREEMENT = 1e-6


def solve(problem, nodes):
    try:
        point, curve, _ = reach(problem, nodes=nodes, grading=0.5)
    except SymfoldError as failure:
        return getattr(failure, "status", type(failure).__name__)
    return curve.result(point)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "bistrip_natural_ends.txt"))
    args = parser.parse_args()
    begin, lines, counts = time.perf_counter(), [], collections.Counter()
    for k, (force, torsion_ends) in enumerate(random_loads(40)):
        problem = BistripProblem.build(force, torsion_ends, fold_ends="natural")
        coarse, fine = (solve(problem, n) for n in MESHES)
        if isinstance(coarse, str) or isinstance(fine, str):
            text = " / ".join(r if isinstance(r, str) else "reached" for r in (coarse, fine))
            counts[text] += 1
            lines.append(f"load {k:2d} ({torsion_ends}): {text}")
            continue
        difference = float(np.max(np.abs(fine.states_at(coarse.s)[0] - coarse.curvature)))
        solved = difference <= AGREEMENT
        counts["solved" if solved else "not mesh-converged"] += 1
        lines.append(f"load {k:2d} ({torsion_ends}): reached on {MESHES[0]} and {MESHES[1]} intervals, max|dkappa| "
                     f"{difference:.2g}, kappa in [{fine.curvature.min():.4g}, {fine.curvature.max():.4g}]")
        print(lines[-1], flush=True)
    lines.append("counts: " + ", ".join(f"{name} {n}" for name, n in counts.most_common()))
    lines.append(f"wall time {time.perf_counter() - begin:.1f} s")
    Path(args.out).write_text("\n".join(lines) + "\n")
    print("\n".join(lines[-2:]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
