"""Bistrip modes 1-6: solve time, accuracy and robustness, collocation (Newton / IPOPT) vs scipy solve_bvp.

For each mode preset the three solvers work on the same generated equations with the same end
conditions and the same initial guess:

* collocation + Newton (the default path of ``solve_bistrip``; Gauss-Legendre degree 5 on the
  preset's mesh; stops at max|collocation residual| <= 1e-10),
* collocation + IPOPT (same equations and mesh as a constrained NLP, IPOPT tol 1e-10),
* scipy ``solve_bvp`` with the analytic Jacobian of the same right-hand side, tol 1e-8 (and once
  with its default finite-difference Jacobian), started on max(40, preset) uniform nodes.

"Accuracy" is each solution's max |dκ|, |dτ| against a reference: collocation + Newton on a mesh
4 times finer. Times are medians of ``--repeats`` warm runs (setup done before, reported
separately): "solve" is the solver alone (guess, Newton/IPOPT or solve_bvp iterations), "call" adds
the post-processing of solve_bistrip (Frenet-Serret rebuild of the crease, no strips). Robustness:
how many of 8 common initial guesses converge (auto = Newton, then IPOPT if Newton fails).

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
    """Median wall time of the whole call and of the solver alone (result.solver.wall_time_s)."""
    calls, solves, result = [], [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        calls.append(time.perf_counter() - start)
        solves.append(result.solver.wall_time_s)
    return statistics.median(solves), statistics.median(calls), result


def error(result, reference):
    if result is None:
        return float("nan")
    X = reference.states_at(result.s)
    return float(max(np.max(np.abs(X[0] - result.curvature)), np.max(np.abs(X[2] - result.torsion))))


def attempt(function, repeats):
    try:
        return timed(function, repeats)
    except SymfoldError:
        return float("nan"), float("nan"), None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)

    print("Setup (once per mesh; cached for the process):")
    for nodes, degree in sorted({(preset.nodes, preset.degree) for preset in bistrip.MODES.values()}):
        start = time.perf_counter()
        bistrip._newton_system(nodes, degree, "legendre")
        t_newton = time.perf_counter() - start
        start = time.perf_counter()
        bistrip._transcription(nodes, degree, "legendre", 0.0, 300)
        t_ipopt = time.perf_counter() - start
        print(f"  {nodes:>3} intervals, degree {degree}: Newton system + sparse Jacobian {t_newton:.2f} s, "
              f"IPOPT nlpsol (additionally) {t_ipopt:.2f} s")
    print()
    header = (f"{'mode':>4} | {'Newton solve':>12} | {'call':>6} | {'it':>3} | {'error':>7} | "
              f"{'IPOPT solve':>11} | {'error':>7} | {'bvp solve':>9} | {'error':>7} | {'bvp/Newton':>10} | "
              f"{'bvp/IPOPT':>9} | {'bvp FD':>7} | {'conv. auto/bvp':>14}")
    print(header)
    print("-" * len(header))
    rows = []
    for number, preset in sorted(bistrip.MODES.items()):
        common = dict(torsion_ends=preset.torsion_ends, parameters=preset.parameters)

        def collocation(method, guess=preset.guess, nodes=preset.nodes):
            return bistrip.solve_bistrip(preset.force, nodes=nodes, degree=preset.degree, initial_guess=guess,
                                         build_strips=False, method=method, **common)

        def scipy_solve(guess=preset.guess, analytic=True, stations=None):
            return bistrip.solve_bistrip_scipy(preset.force, nodes=max(40, preset.nodes), initial_guess=guess,
                                               tol=1e-8, analytic_jacobian=analytic, stations=stations, **common)

        reference = collocation("auto", nodes=4 * preset.nodes)
        for warm in (lambda: collocation("newton"), lambda: collocation("ipopt"), scipy_solve):
            try:
                warm()
            except SymfoldError:
                pass
        t_newton, c_newton, r_newton = attempt(lambda: collocation("newton"), args.repeats)
        t_ipopt, _, r_ipopt = attempt(lambda: collocation("ipopt"), args.repeats)
        # solve_bvp's own C1 interpolant evaluated at the reference's mesh points (no resampling error)
        t_bvp, _, r_bvp = attempt(lambda: scipy_solve(stations=reference.s), args.repeats)
        t_fd, _, _ = attempt(lambda: scipy_solve(analytic=False), 1)
        ok_auto = ok_bvp = 0
        pool = guesses(preset.parameters)
        for guess in pool:
            try:
                collocation("auto", guess=guess)
                ok_auto += 1
            except SymfoldError:
                pass
            try:
                scipy_solve(guess=guess)
                ok_bvp += 1
            except SymfoldError:
                pass
        it = r_newton.solver.iterations if r_newton else -1
        print(f"{number:>4} | {t_newton:>10.4f} s | {c_newton:>6.3f} | {it:>3} | {error(r_newton, reference):>7.1e} | "
              f"{t_ipopt:>9.4f} s | {error(r_ipopt, reference):>7.1e} | {t_bvp:>7.4f} s | "
              f"{error(r_bvp, reference):>7.1e} | {t_bvp / t_newton:>10.1f} | {t_bvp / t_ipopt:>9.1f} | "
              f"{t_fd:>7.3f} | {ok_auto:>6}/{len(pool)} {ok_bvp:>2}/{len(pool)}", flush=True)
        rows.append({"mode": number, "newton_s": t_newton, "newton_call_s": c_newton, "ipopt_s": t_ipopt,
                     "solve_bvp_s": t_bvp, "ratio_newton": t_bvp / t_newton, "ratio_ipopt": t_bvp / t_ipopt})
    print("\nintervals / degree per mode: "
          + ", ".join(f"{n}: {p.nodes}/{p.degree}" for n, p in sorted(bistrip.MODES.items()))
          + ". nan = that solver did not converge from the preset's guess.")
    return rows


if __name__ == "__main__":
    main()
