"""Where an IPOPT solve of the bistrip collocation NLP spends its time, next to damped Newton.

For each mode preset (its mesh and initial guess, the settings ``solve_bistrip`` uses):

* IPOPT stopped after 0 and 1 iterations, and run to convergence (k iterations): "fixed" is the
  0-iteration call (problem set-up inside IPOPT, first evaluations), "first" the extra cost of the
  first iteration (MUMPS's symbolic analysis of the KKT matrix and its first factorisation), and
  "per it." (full − 1-iteration) / (k − 1);
* the share of the converged call spent in CasADi's function evaluations (``t_wall_nlp_*`` stats),
  and the share IPOPT's own timing statistics give to solving its 2n × 2n KKT system with MUMPS
  (``StdAugSystemSolverMultiSolve`` over ``OverallAlgorithm``);
* scipy's sparse LU of the n × n Jacobian J and one solve, at the solution (what each Newton
  iteration factorises);
* damped Newton on the same square system: time and iterations.

Medians of ``--repeats`` warm runs. The point of the table: the IPOPT route's floor on this problem
is solving the KKT system with MUMPS, several times the LU of J that Newton needs.

    python benchmarks/profile_bistrip_ipopt.py [--modes 1,2,3,4,5,6] [--repeats 9] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tempfile

import casadi as ca
import numpy as np
from bench_fold_export import timed as median_time  # warm-up, then the median; this folder is on sys.path
from scipy.sparse.linalg import splu

from symfold import bistrip
from symfold.bistrip import equations, transcription
from symfold.bistrip.backends import ipopt as ipopt_backend
from symfold.bistrip.backends import newton
from symfold.bistrip.problem import BistripProblem
from symfold.numerics.collocation import Mesh


def kkt_share(eq, w0, lower, p):
    """The share of one solve's wall time that IPOPT's own timing statistics give to solving the
    augmented (KKT) system: MUMPS's analysis, factorisations and back-solves. The report is printed
    by IPOPT to the process's standard output, captured here and parsed."""
    options = dict(ipopt_backend.IPOPT_OPTIONS, **{"ipopt.print_level": 3, "ipopt.print_timing_statistics": "yes",
                                                   "hess_lag": ipopt_backend.zero_hessian(
                                                       eq.w.shape[0], eq.p.shape[0], eq.g.shape[0])})
    solver = ca.nlpsol("bistrip_timed", "ipopt", {"x": eq.w, "p": eq.p, "f": 0, "g": eq.g}, options)

    def captured():
        sys.stdout.flush()
        saved = os.dup(1)
        with tempfile.TemporaryFile(mode="w+") as capture:
            os.dup2(capture.fileno(), 1)
            try:
                solver(x0=w0, p=p, lbx=lower, ubx=np.inf, lbg=0.0, ubg=0.0)
            finally:
                os.dup2(saved, 1)
                os.close(saved)
            capture.seek(0)
            return capture.read()

    captured()  # warm
    report = captured()
    wall = {name: float(value) for name, value in
            re.findall(r"^\s*(\w+)\.*:.*?wall:\s*([0-9.eE+-]+)\)", report, flags=re.MULTILINE)}
    return wall.get("StdAugSystemSolverMultiSolve", float("nan")) / wall.get("OverallAlgorithm", float("nan"))


def jacobian_lu(eq, w, p, repeats):
    """Median time (s) of scipy's sparse LU of J and one solve, at the point w (a Newton iteration's
    linear algebra)."""
    jacobian = ca.Function("jacobian", [eq.w, eq.p], [ca.jacobian(eq.g, eq.w)])
    J = jacobian(w, p).sparse().tocsc()
    ones = np.ones(J.shape[0])
    return median_time(lambda: splu(J, permc_spec="NATURAL").solve(ones), repeats), int(J.nnz)


def profile_mode(number, repeats):
    preset = bistrip.MODES[number]
    nodes, degree, grading = preset.nodes, preset.degree, preset.grading
    eq = equations.collocation_equations(nodes, degree, "legendre", grading)
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    mesh = Mesh(intervals=nodes, degree=degree, scheme="legendre", length=1.0, grading=grading)
    w0, lower, p, _ = transcription.nlp_inputs(mesh, problem, preset.guess)

    def ipopt(max_iterations):
        solver = ipopt_backend.ipopt_transcription(nodes, degree, "legendre", 0.0, max_iterations, "zero", 1e-10,
                                                   grading).solver
        run = lambda: solver(x0=w0, p=p, lbx=lower, ubx=np.inf, lbg=0.0, ubg=0.0)  # noqa: E731
        elapsed = median_time(run, repeats)
        solution = run()  # the same deterministic solve once more, for its point and statistics
        return elapsed, solver.stats(), np.asarray(solution["x"]).ravel()

    t0, _, _ = ipopt(0)
    t1, _, _ = ipopt(1)
    t_full, stats, w = ipopt(300)
    iterations = int(stats["iter_count"])
    evaluations = sum(v for k, v in stats.items() if k.startswith("t_wall_nlp_"))
    system = equations.collocation_system(nodes, degree, "legendre", grading)
    t_newton = median_time(lambda: newton.damped_newton(system, w0, p, lower), repeats)
    _, newton_iterations, newton_status = newton.damped_newton(system, w0, p, lower)
    t_lu, nonzeros = jacobian_lu(eq, w, p, repeats)
    return {"mode": number, "intervals": nodes, "variables": int(w.size),
            "jacobian_nonzeros": nonzeros, "ipopt_status": stats["return_status"],
            "ipopt_iterations": iterations, "ipopt_s": t_full, "ipopt_fixed_s": t0, "ipopt_first_iteration_s": t1 - t0,
            "ipopt_per_iteration_s": (t_full - t1) / max(iterations - 1, 1),
            "ipopt_function_evaluation_share": evaluations / t_full,
            "ipopt_kkt_solve_share": kkt_share(eq, w0, lower, p),
            "splu_jacobian_factor_solve_s": t_lu, "newton_s": t_newton,
            "newton_iterations": int(newton_iterations), "newton_status": newton_status}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--modes", default="1,2,3,4,5,6", help="comma-separated mode numbers")
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--json", default=None, help="also write the rows to this JSON file")
    args = parser.parse_args(argv)
    ms = 1e3
    header = (f"{'mode':>4} | {'n':>5} | {'IPOPT':>8} | {'it':>3} | {'fixed':>6} | {'first':>6} | {'per it.':>7} | "
              f"{'f evals':>7} | {'KKT solves':>10} | {'Newton':>7} | {'it':>3} | {'LU of J':>7}")
    print("times in ms (medians); f evals, KKT solves: shares of IPOPT's time; LU of J: one factorisation"
          " and solve at the solution")
    print(header)
    print("-" * len(header))
    rows = []
    for number in (int(m) for m in args.modes.split(",")):
        row = profile_mode(number, args.repeats)
        rows.append(row)
        print(f"{number:>4} | {row['variables']:>5} | {row['ipopt_s'] * ms:>8.1f} | {row['ipopt_iterations']:>3} | "
              f"{row['ipopt_fixed_s'] * ms:>6.1f} | {row['ipopt_first_iteration_s'] * ms:>6.1f} | "
              f"{row['ipopt_per_iteration_s'] * ms:>7.1f} | {100 * row['ipopt_function_evaluation_share']:>6.0f}% | "
              f"{100 * row['ipopt_kkt_solve_share']:>9.0f}% | {row['newton_s'] * ms:>7.1f} | "
              f"{row['newton_iterations']:>3} | {row['splu_jacobian_factor_solve_s'] * ms:>7.2f}", flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=2)
    return rows


if __name__ == "__main__":
    main()
