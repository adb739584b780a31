"""Bistrip modes 1-6: solve time and robustness, collocation + IPOPT vs scipy solve_bvp, in one run.

For each mode preset, both methods solve the same generated equations with the same end conditions,
from the preset's initial guess (timed, median of repeats) and from a common set of initial guesses
(how often each converges, and to a solution satisfying the end conditions). The NLP is built once
per mesh (its build time is reported separately); solve_bvp gets the analytic Jacobian of the same
right-hand side. Tolerances: IPOPT tol 1e-10 on the scaled NLP, solve_bvp tol 1e-8 (its residual
tolerance); the two solutions are compared (max |dκ|, |dτ|).

    python benchmarks/bench_bistrip.py [--repeats 3]
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from symfold import bistrip
from symfold.errors import SymfoldError


def guesses(parameters):
    k = bistrip.uniform_state_curvature(parameters)
    return [bistrip.InitialGuess(), bistrip.InitialGuess(torsion=0.5 * k), bistrip.InitialGuess(torsion=-0.5 * k),
            bistrip.InitialGuess(torsion_amplitude=0.5 * k), bistrip.InitialGuess(torsion_second=0.5 * k),
            bistrip.InitialGuess(curvature=1.5 * k), bistrip.InitialGuess(curvature=2 * k, torsion=0.5 * k),
            bistrip.InitialGuess(curvature=2 * k, torsion_amplitude=0.5 * k)]


def timed(function, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)

    for nodes in sorted({preset.nodes for preset in bistrip.MODES.values()}):
        start = time.perf_counter()
        bistrip._transcription(nodes, 3, "legendre", 0.0, 300)
        print(f"NLP build (once per mesh, {nodes} intervals, degree 3): {time.perf_counter() - start:.2f} s")
    print()
    header = (f"{'mode':>4} | {'IPOPT solve s':>13} | {'iters':>5} | {'solve_bvp s':>11} | {'ratio':>6} | "
              f"{'bvp FD-jac s':>12} | {'ratio':>6} | "
              f"{'max|dκ|':>8} | {'max|dτ|':>8} | {'IPOPT conv.':>11} | {'bvp conv.':>9}")
    print(header)
    print("-" * len(header))
    rows = []
    for number, preset in sorted(bistrip.MODES.items()):
        def ipopt():
            return bistrip.solve_bistrip(preset.force, preset.torsion_ends, preset.parameters, nodes=preset.nodes,
                                         initial_guess=preset.guess, build_strips=False)

        def scipy_solve():
            return bistrip.solve_bistrip_scipy(preset.force, preset.torsion_ends, preset.parameters,
                                               nodes=preset.nodes, initial_guess=preset.guess)

        try:
            t_ipopt, r_ipopt = timed(ipopt, args.repeats)
            t_solver = r_ipopt.solver.wall_time_s
        except SymfoldError as error:
            t_ipopt, r_ipopt, t_solver = float("nan"), None, float("nan")
            print(f"  mode {number}: IPOPT failed: {error}")
        try:
            t_scipy, r_scipy = timed(scipy_solve, args.repeats)
        except SymfoldError as error:
            t_scipy, r_scipy = float("nan"), None
            print(f"  mode {number}: solve_bvp failed: {error}")
        try:
            t_fd, _ = timed(lambda: bistrip.solve_bistrip_scipy(
                preset.force, preset.torsion_ends, preset.parameters, nodes=preset.nodes,
                initial_guess=preset.guess, analytic_jacobian=False), 1)
        except SymfoldError:
            t_fd = float("nan")
        if r_ipopt is not None and r_scipy is not None:
            diff = bistrip.compare(r_ipopt, bistrip.solve_bistrip_scipy(
                preset.force, preset.torsion_ends, preset.parameters, nodes=preset.nodes,
                initial_guess=preset.guess, stations=r_ipopt.s))
            dk, dt = diff["max_curvature_difference"], diff["max_torsion_difference"]
        else:
            dk = dt = float("nan")
        ok_ipopt = ok_scipy = 0
        pool = guesses(preset.parameters)
        for guess in pool:
            try:
                bistrip.solve_bistrip(preset.force, preset.torsion_ends, preset.parameters, nodes=preset.nodes,
                                      initial_guess=guess, build_strips=False)
                ok_ipopt += 1
            except SymfoldError:
                pass
            try:
                bistrip.solve_bistrip_scipy(preset.force, preset.torsion_ends, preset.parameters, nodes=preset.nodes,
                                            initial_guess=guess)
                ok_scipy += 1
            except SymfoldError:
                pass
        ratio = t_scipy / t_ipopt if t_ipopt == t_ipopt and t_ipopt > 0 else float("nan")
        print(f"{number:>4} | {t_ipopt:>13.3f} | {r_ipopt.solver.iterations if r_ipopt else -1:>5} | "
              f"{t_scipy:>11.3f} | {ratio:>6.2f} | {t_fd:>12.3f} | {t_fd / t_ipopt:>6.2f} | {dk:>8.1e} | {dt:>8.1e} | "
              f"{ok_ipopt:>5}/{len(pool):<5} | {ok_scipy:>4}/{len(pool):<4}", flush=True)
        rows.append((number, t_ipopt, t_solver, t_scipy, ratio))
    print("\nIPOPT solve s = whole solve_bistrip call without strips (guess, IPOPT, crease rebuild); "
          "solve_bvp s = with the analytic Jacobian of the generated right-hand side; bvp FD-jac s = solve_bvp "
          "with its default finite-difference Jacobian; ratios = solve_bvp time / IPOPT time.")
    return rows


if __name__ == "__main__":
    main()
