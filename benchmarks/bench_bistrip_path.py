"""Bistrip at any load: seeded random loads and 100-step paths, beside IPOPT, fatrop, Newton and solve_bvp.

Random set: ``--loads`` loads drawn (seed 11) from |N1| <= 0.25, |N2|, |N3| <= 0.075, the default parameters,
torsion ends alternating same/opposite, 24 graded intervals (degree 5). Each solver starts from the default
(uniform) guess; "default" is ``solve_bistrip`` as a user calls it (IPOPT, then continuation from zero load
when the direct solve fails). Columns: loads solved, median wall time of a solve (warm: the CasADi
functions built beforehand), median over the solved loads, and the ratio to IPOPT. A solution counts as
solved when its collocation residual is below 1e-7 (fatrop, IPOPT) or solve_bvp converges.

Paths: 100 steps of a pinned compression path (shortening 4, with stability at every point) and of the
paper's mode 2 from zero load (stability undefined there), against the baseline of 100 direct IPOPT solves
stepped in the load, each warm-started from the previous solution. The whole-process time runs the command
line in a fresh interpreter (imports and CasADi setup included).

    python benchmarks/bench_bistrip_path.py [--loads 40] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

import numpy as np

from symfold import bistrip
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.problem import BistripProblem
from symfold.errors import SymfoldError
from symfold.numerics.strategy import Collocation, SolverOptions

MESH = {"nodes": 24, "grading": 0.5}
COLLOCATION = Collocation(intervals=MESH["nodes"], grading=MESH["grading"])


def random_loads(count: int):
    rng = np.random.default_rng(11)
    loads = np.column_stack([rng.uniform(-0.25, 0.25, count), rng.uniform(-0.075, 0.075, count),
                             rng.uniform(-0.075, 0.075, count)])
    return [(tuple(force), "same" if k % 2 == 0 else "opposite") for k, force in enumerate(loads)]


def run(solver: str, force, ends):
    start = time.perf_counter()
    try:
        if solver == "solve_bvp":
            bistrip.solve_bistrip_scipy(force, ends, intervals=40, tol=1e-8)
        elif solver == "default":
            bistrip.solve_bistrip(force, ends, build_strips=False, collocation=COLLOCATION)
        else:
            bistrip.solve_bistrip(force, ends,
                                  solver=SolverOptions(method=solver, max_iterations=60 if solver == "fatrop" else 300),
                                  build_strips=False, continuation="never", collocation=COLLOCATION)
        return True, time.perf_counter() - start
    except SymfoldError:
        return False, time.perf_counter() - start


def random_set(count: int) -> list[dict]:
    loads = random_loads(count)
    for solver in ("ipopt", "newton", "fatrop"):  # build the functions once (not timed)
        run(solver, *loads[0])
    rows = []
    for solver in ("ipopt", "fatrop", "newton", "solve_bvp", "default"):
        outcomes = [run(solver, force, ends) for force, ends in loads]
        solved = [t for ok, t in outcomes if ok]
        rows.append({"solver": solver, "solved": len(solved), "loads": count,
                     "median_s": statistics.median(t for _, t in outcomes),
                     "median_solved_s": statistics.median(solved) if solved else float("nan")})
    base = rows[0]["median_s"]
    for row in rows:
        row["ratio_to_ipopt"] = row["median_s"] / base
    return rows


def paths() -> list[dict]:
    rows = []
    mode = bistrip.MODES[2]
    cases = [("pinned, shortening 4 (stability)", BistripProblem.build(None, ends="pinned", shortening=4.0), MESH),
             ("paper, mode 2 from zero", BistripProblem.build(mode.applied_force, mode.torsion_ends, mode.parameters),
              {"nodes": mode.nodes, "grading": mode.grading})]
    for label, problem, mesh in cases:
        trace_bistrip_path(problem, steps=5, compare_direct=False, collocation=Collocation.of(mesh))  # build once
        start = time.perf_counter()
        path = trace_bistrip_path(problem, steps=100, compare_direct=False, collocation=Collocation.of(mesh))
        elapsed = time.perf_counter() - start
        # baseline: 100 direct IPOPT solves stepped in the load, each from the previous solution
        start = time.perf_counter()
        guess, failures = None, 0
        for factor in np.linspace(0.01, 1.0, 100):
            try:
                guess = bistrip.transcription.solve_problem(
                    problem.scaled(factor), initial_guess=guess, build_strips=False,
                    **bistrip.transcription.solve_options(**mesh))
            except SymfoldError:
                failures += 1
        stepped = time.perf_counter() - start
        rows.append({"path": label, "points": len(path.points), "stop": path.stop_reason, "seconds": elapsed,
                     "ipopt_stepping_s": stepped, "ipopt_stepping_failures": failures, "ratio": elapsed / stepped})
    return rows


def whole_process(count: int = 3) -> list[float]:
    """Fresh-interpreter wall time of ``symfold bistrip --force ... --json`` for the first solved loads."""
    times = []
    for force, ends in random_loads(40):
        if len(times) >= count:
            break
        command = [sys.executable, "-c", "import sys; from symfold.cli import main; sys.exit(main())", "bistrip",
                   "--force", ",".join(f"{v:.6g}" for v in force), "--torsion-ends", ends, "--nodes", "24",
                   "--grading", "0.5", "--json"]
        start = time.perf_counter()
        completed = subprocess.run(command, capture_output=True, text=True)
        if completed.returncode == 0:
            times.append(time.perf_counter() - start)
    return times


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--loads", type=int, default=40)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    print(f"Random loads ({args.loads}, 24 graded intervals, degree 5):")
    print("| solver | solved | median s | median s (solved) | ratio to IPOPT |\n|---|---|---|---|---|")
    table = random_set(args.loads)
    for row in table:
        print(f"| {row['solver']} | {row['solved']} / {row['loads']} | {row['median_s']:.3f} | "
              f"{row['median_solved_s']:.3f} | {row['ratio_to_ipopt']:.2f} |")
    print("\n100-step paths:")
    print("| path | points | stop | continuation s | 100 stepped IPOPT solves s (failures) | ratio |\n"
          "|---|---|---|---|---|---|")
    path_rows = paths()
    for row in path_rows:
        print(f"| {row['path']} | {row['points']} | {row['stop']} | {row['seconds']:.2f} | "
              f"{row['ipopt_stepping_s']:.2f} ({row['ipopt_stepping_failures']}) | {row['ratio']:.2f} |")
    process = whole_process()
    print(f"\nWhole process (fresh interpreter, solved loads): {', '.join(f'{t:.2f} s' for t in process)}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"random": table, "paths": path_rows, "whole_process_s": process}, handle, indent=2)


if __name__ == "__main__":
    main()
