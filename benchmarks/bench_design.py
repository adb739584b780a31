"""Inverse design with the loads' sensitivity gradients against the same outer loop with finite differences.

Run: python benchmarks/bench_design.py [--json FILE]

Each goal of examples/design_*.toml (and a four-coefficient target) is designed twice in one process:
with dc/db from the buckling NLP's KKT sensitivity (symfold.inverse.sensitivity, one sparse solve per
shortening) and with central differences of c (2 n more load evaluations of three IPOPT solves per
gradient), both by SLSQP on the same fixed meshes, warm-started. Reported: wall time, outer iterations,
inner IPOPT solves and iterations, the achieved load (forward re-solve) and the two designs' difference.
The sensitivity run comes second, so that both find every solver compiled (the first pays the builds); a
third run replaces SLSQP by IPOPT (L-BFGS Hessian, symfold.inverse.outer_ipopt) with the same gradients.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from symfold.inverse.goal import load_goal, parse_goal
from symfold.inverse.optimise import design

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent / "examples"
BEZIER_TARGET = {"title": "four-coefficient target", "length_unit": "mm",
                 "design": {"family": "bezier", "length": 150.0, "coefficients": 4, "turning_deg": 180.0,
                            "curvature_min": 0.002, "curvature_max": 0.06},
                 "goal": {"mode": "overlaid", "target": 0.79}}


def goals():
    yield "design_target_arc", load_goal(EXAMPLES / "design_target_arc.toml")
    yield "bezier_target_0.79", parse_goal(BEZIER_TARGET)
    yield "design_max_load", load_goal(EXAMPLES / "design_max_load.toml")


def run(goal, gradient, outer="slsqp"):
    start = time.perf_counter()
    result = design(goal, gradient=gradient, outer=outer)
    return result, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    rows = []
    print(f"{'goal':>20} {'gradient':>12} | {'time s':>7} | {'outer it':>8} | {'inner solves':>12} | "
          f"{'IPOPT it':>8} | {'c (forward)':>12} | ratio (time, solves)")
    for name, goal in goals():
        out = {}
        for gradient, outer in (("differences", "slsqp"), ("sensitivity", "slsqp"), ("sensitivity", "ipopt")):
            result, wall = run(goal, gradient, outer)
            key = gradient if outer == "slsqp" else "ipopt"
            out[key] = {"converged": result.converged, "time_s": wall, "outer_iterations": result.outer_iterations,
                        "inner_solves": result.inner_solves, "inner_iterations": result.inner_iterations,
                        "achieved": result.achieved, "load_coefficient_error": result.load_coefficient_error,
                        "coefficients": result.coefficients.tolist(), "kkt_residual": result.optimality["kkt_residual"]}
        d, s = out["differences"], out["sensitivity"]
        ratio = (d["time_s"] / s["time_s"], d["inner_solves"] / s["inner_solves"])
        rows.append({"goal": name, "runs": out, "time_ratio": ratio[0], "solve_ratio": ratio[1],
                     "achieved_difference": abs(d["achieved"] - s["achieved"])})
        for gradient, r in out.items():
            tail = f"{ratio[0]:.2f}, {ratio[1]:.2f}" if gradient == "sensitivity" else \
                "" if gradient == "differences" else f"converged {r['converged']}, KKT {r['kkt_residual']:.1e}"
            print(f"{name:>20} {gradient:>12} | {r['time_s']:>7.2f} | {r['outer_iterations']:>8} | "
                  f"{r['inner_solves']:>12} | {r['inner_iterations']:>8} | {r['achieved']:>12.9f} | {tail}", flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"rows": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
