"""Bistrip modes 1-6: solve time, accuracy and robustness, collocation (IPOPT / Newton) vs scipy solve_bvp.

For each mode preset the solvers work on the same generated equations with the same end conditions
and the same initial guess:

* collocation + IPOPT (the default path of ``solve_bistrip``: Gauss-Legendre degree 5 on the preset's
  mesh as a constrained NLP, kappa >= max|kappa_g| + margin as bounds, zero objective, the zero
  Hessian block; IPOPT tol 1e-10), and the same with CasADi's exact Lagrangian Hessian,
* collocation + damped Newton on the same square system (stops at max|residual| <= 1e-10),
* scipy ``solve_bvp`` with the analytic Jacobian of the same right-hand side, tol 1e-8 (and once
  with its default finite-difference Jacobian), started on max(40, preset) uniform nodes.

"Accuracy" is each solution's max |dκ|, |dτ| against a reference: collocation on a mesh 4 times
finer. Times are medians of ``--repeats`` warm runs (setup done before, reported separately):
"solve" is the solver alone (guess, IPOPT/Newton or solve_bvp iterations), "call" adds the
post-processing of solve_bistrip (Frenet-Serret rebuild of the crease, no strips). Robustness: how
many of 8 common initial guesses converge with each solver (auto = IPOPT, then Newton if IPOPT fails).

    python benchmarks/bench_bistrip.py [--repeats 3] [--json FILE]
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from symfold import bistrip
from symfold.bistrip import equations
from symfold.bistrip.backends import ipopt
from symfold.errors import SymfoldError
from symfold.numerics.strategy import Collocation, SolverOptions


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
    parser.add_argument("--json", default=None, help="also write the rows to this JSON file")
    args = parser.parse_args(argv)

    print("Setup (once per mesh; cached for the process):")
    for nodes, degree, grading in sorted({(p.nodes, p.degree, p.grading) for p in bistrip.MODES.values()}):
        start = time.perf_counter()
        ipopt.ipopt_transcription(nodes, degree, "legendre", 0.0, 300, "zero", 1e-10, grading)
        t_ipopt = time.perf_counter() - start
        start = time.perf_counter()
        equations.collocation_system(nodes, degree, "legendre", grading)
        t_newton = time.perf_counter() - start
        print(f"  {nodes:>3} intervals, degree {degree}, grading {grading}: IPOPT nlpsol {t_ipopt:.2f} s, "
              f"Newton system + sparse Jacobian (additionally) {t_newton:.2f} s")
    print()
    header = (f"{'mode':>4} | {'IPOPT solve':>11} | {'call':>6} | {'it':>3} | {'error':>7} | {'exact H':>8} | "
              f"{'Newton':>8} | {'it':>3} | {'bvp solve':>9} | {'error':>7} | {'bvp/IPOPT':>9} | {'bvp/Newton':>10} | "
              f"{'bvp FD':>7} | {'converged IPOPT/Newton/auto/bvp':>31}")
    print(header)
    print("-" * len(header))
    rows = []
    for number, preset in sorted(bistrip.MODES.items()):
        common = dict(torsion_ends=preset.torsion_ends, parameters=preset.parameters)

        def collocation(method, guess=preset.guess, nodes=preset.nodes, hessian="zero"):
            return bistrip.solve_bistrip(preset.applied_force,
                                         collocation=Collocation(intervals=nodes, degree=preset.degree,
                                                                 grading=preset.grading),
                                         solver=SolverOptions(method=method, hessian=hessian),
                                         initial_guess=guess, build_strips=False,
                                         **common)

        def scipy_solve(guess=preset.guess, analytic=True, stations=None):
            return bistrip.solve_bistrip_scipy(preset.applied_force, intervals=max(40, preset.nodes),
                                               initial_guess=guess, tol=1e-8, analytic_jacobian=analytic,
                                               stations=stations, **common)

        reference = collocation("auto", nodes=4 * preset.nodes)
        for warm in (lambda: collocation("ipopt"), lambda: collocation("ipopt", hessian="exact"),
                     lambda: collocation("newton"), scipy_solve):
            try:
                warm()
            except SymfoldError:
                pass
        t_ipopt, c_ipopt, r_ipopt = attempt(lambda: collocation("ipopt"), args.repeats)
        t_exact, _, _ = attempt(lambda: collocation("ipopt", hessian="exact"), args.repeats)
        t_newton, _, r_newton = attempt(lambda: collocation("newton"), args.repeats)
        # solve_bvp's own C1 interpolant evaluated at the reference's mesh points (no resampling error)
        t_bvp, _, r_bvp = attempt(lambda: scipy_solve(stations=reference.s), args.repeats)
        t_fd, _, _ = attempt(lambda: scipy_solve(analytic=False), 1)
        converged = {"ipopt": 0, "newton": 0, "auto": 0, "solve_bvp": 0}
        pool = guesses(preset.parameters)
        for guess in pool:
            ok = {}
            for method in ("ipopt", "newton"):
                try:
                    collocation(method, guess=guess)
                    ok[method] = True
                except SymfoldError:
                    ok[method] = False
                converged[method] += ok[method]
            converged["auto"] += ok["ipopt"] or ok["newton"]  # what "auto" (IPOPT, then Newton) would return
            try:
                scipy_solve(guess=guess)
                converged["solve_bvp"] += 1
            except SymfoldError:
                pass
        it_i = r_ipopt.solver.iterations if r_ipopt else -1
        it_n = r_newton.solver.iterations if r_newton else -1
        counts = "/".join(str(converged[k]) for k in ("ipopt", "newton", "auto", "solve_bvp"))
        print(f"{number:>4} | {t_ipopt:>9.4f} s | {c_ipopt:>6.3f} | {it_i:>3} | {error(r_ipopt, reference):>7.1e} | "
              f"{t_exact:>6.4f} s | {t_newton:>6.4f} s | {it_n:>3} | {t_bvp:>7.4f} s | "
              f"{error(r_bvp, reference):>7.1e} | {t_bvp / t_ipopt:>9.1f} | {t_bvp / t_newton:>10.1f} | "
              f"{t_fd:>7.3f} | {counts + f' of {len(pool)}':>31}", flush=True)
        rows.append({"mode": number, "ipopt_s": t_ipopt, "ipopt_call_s": c_ipopt, "ipopt_iterations": it_i,
                     "ipopt_exact_hessian_s": t_exact, "newton_s": t_newton, "solve_bvp_s": t_bvp,
                     "solve_bvp_fd_s": t_fd, "ratio_bvp_over_ipopt": t_bvp / t_ipopt,
                     "ratio_bvp_over_newton": t_bvp / t_newton, "error_ipopt": error(r_ipopt, reference),
                     "error_solve_bvp": error(r_bvp, reference), "converged_of_8": converged})
    print("\nintervals / degree / grading per mode: "
          + ", ".join(f"{n}: {p.nodes}/{p.degree}/{p.grading}" for n, p in sorted(bistrip.MODES.items()))
          + ". nan = that solver did not converge from the preset's guess.")
    if args.json:
        import json

        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=2)
    return rows


if __name__ == "__main__":
    main()
