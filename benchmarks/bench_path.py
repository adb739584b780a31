"""Benchmark: 100 continuation steps of each mode's load–shortening path, warm starts against cold starts.

    python benchmarks/bench_path.py [--nodes 16] [--steps 100] [--max-shortening 0.5]

Rows per mode: IPOPT warm-started primal-dual from the predicted point (the default corrector),
IPOPT warm-started primal only (IPOPT estimates the multipliers), the pseudo-arclength chord-Newton
corrector on the KKT system, and the baseline: IPOPT cold-started at every step from the mode's
generic buckled initial guess (no information from the previous step). Each row traces the same
path (δy from max/steps to max in `steps` steps) with the stability (sparse LDLᵀ inertia) at every
point; the NLP build and the geometry check are excluded and timed separately. Single thread.
"""
from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from symfold.mechanics.path import _crease_shape, admissibility, build_continuation, trace_path  # noqa: E402
from symfold.numerics.strategy import Collocation, SolverOptions  # noqa: E402

VARIANTS = (("ipopt, primal-dual warm start", "ipopt", "primal-dual"),
            ("ipopt, primal warm start", "ipopt", "primal"),
            ("newton (pseudo-arclength)", "newton", "primal-dual"),
            ("ipopt, cold start (baseline)", "ipopt", "none"))


def run(nodes: int, steps: int, max_shortening: float):
    rows = []
    for mode in ("overlaid", "symmetric"):
        begin = time.perf_counter()
        nlp, continuation = build_continuation(mode, collocation=Collocation(intervals=nodes))
        build = time.perf_counter() - begin
        # the NLP's shortening is δy/L; the continuation metric weighs it by L², so parameter_step is in δy
        step = max_shortening / steps
        first = 0.5 * step / nlp.length
        start = continuation.start(first, nlp.initial_guess(first))
        reference = None
        for label, corrector, warm in VARIANTS:
            continuation.counters = {k: 0 for k in continuation.counters}
            continuation._chord = None
            begin = time.perf_counter()
            path = continuation.trace(start, steps=steps + 5, parameter_step=step, corrector=corrector,
                                      warm_start=warm, cold_guess=nlp.initial_guess,
                                      parameter_stop=(0.0, max_shortening / nlp.length))
            wall = time.perf_counter() - begin
            if reference is None:
                reference = path
            from scipy.interpolate import CubicSpline

            inside = (reference.parameter >= path.parameter[0]) & (reference.parameter <= path.parameter[-1])
            spline = CubicSpline(path.parameter, path.load)
            deviation = float(np.max(np.abs(spline(reference.parameter[inside]) - reference.load[inside])))
            rows.append(dict(mode=mode, variant=label, wall=wall, steps=len(path.points) - 1,
                             ipopt=continuation.counters["ipopt_iterations"],
                             newton=continuation.counters["newton_iterations"],
                             lu=continuation.counters["lu_factorisations"], status=path.stop_reason,
                             end=path.parameter[-1], deviation=deviation, build=build))
        geometry_begin = time.perf_counter()
        for point in reference.points[:: max(1, len(reference.points) // 10)]:
            admissibility(_crease_shape(nlp, point.w), mode, 180.0)
        per_fold = (time.perf_counter() - geometry_begin) / len(reference.points[:: max(1,
                                                                                        len(reference.points) // 10)])
        rows[-1]["fold_check_s"] = per_fold
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--nodes", type=int, default=16)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--max-shortening", type=float, default=0.5)
    args = parser.parse_args()
    rows = run(args.nodes, args.steps, args.max_shortening)
    print(f"load-shortening path, {args.steps} steps to dy = {args.max_shortening}, {args.nodes} intervals of degree 3")
    header = (f"{'mode':<10} {'corrector':<31} {'wall s':>7} {'ms/step':>8} {'steps':>5} {'IPOPT it':>8} "
              f"{'Newton it':>9} {'LU':>4} {'vs cold':>8} {'max |dc| vs default':>20}")
    print(header)
    print("-" * len(header))
    cold = {r["mode"]: r["wall"] for r in rows if "cold" in r["variant"]}
    for r in rows:
        print(f"{r['mode']:<10} {r['variant']:<31} {r['wall']:7.2f} {1000 * r['wall'] / max(r['steps'], 1):8.1f} "
              f"{r['steps']:5d} {r['ipopt']:8d} {r['newton']:9d} {r['lu']:4d} {r['wall'] / cold[r['mode']]:8.2f} "
              f"{r['deviation']:20.1e}")
    for mode in ("overlaid", "symmetric"):
        mode_rows = [r for r in rows if r["mode"] == mode]
        print(f"{mode}: NLP build {mode_rows[0]['build']:.2f} s; fold + admissibility check "
              f"{mode_rows[-1]['fold_check_s'] * 1000:.0f} ms per point")
    default = sum(r["wall"] for r in rows if r["variant"].startswith("ipopt, primal-dual"))
    newton = sum(r["wall"] for r in rows if r["variant"].startswith("newton"))
    baseline = sum(cold.values())
    print(f"total for both modes: warm IPOPT {default:.2f} s, Newton {newton:.2f} s, cold IPOPT {baseline:.2f} s "
          f"(target < 10 s); speed-up over cold: {baseline / default:.1f}x (IPOPT warm), "
          f"{baseline / newton:.1f}x (Newton)")
    print()
    print("trace_path (NLP build, polishing and error bounds included, no fold check): default tol 1e-6 against "
          "a fixed mesh without error estimation")
    for mode in ("overlaid", "symmetric"):
        begin = time.perf_counter()
        bounded = trace_path(mode, args.max_shortening, args.steps, geometry=False)
        with_bounds = time.perf_counter() - begin
        begin = time.perf_counter()
        trace_path(mode, args.max_shortening, args.steps, collocation=Collocation(intervals=bounded.nodes),
                   solver=SolverOptions(estimate_error=False), geometry=False)
        without = time.perf_counter() - begin
        print(f"{mode:<10} tol 1e-6: {with_bounds:6.2f} s on {bounded.nodes} intervals (largest bound "
              f"{bounded.max_load_coefficient_error:.1e}); same mesh without bounds {without:6.2f} s "
              f"(ratio {with_bounds / without:.2f})")


if __name__ == "__main__":
    main()
