"""Time to the critical load coefficient c at 4 significant digits, per mode, beside scipy solve_bvp.

Run: python benchmarks/bench_buckling.py

For each mode: the transcription + IPOPT set-up ("build", code generation of the SX functions and
their derivatives, done once per mode and mesh) and the solve that gives c (one IPOPT solve at the
shortening 1e-3 with c = (2E/δy − λ)/π, plus the initial guess), median of repeats. The baseline is
the independent reduced BVP of the symmetric mode by scipy solve_bvp at a tolerance giving 4 digits.
The 4-digit check compares with a fine-mesh value computed in the same run.
"""
from __future__ import annotations

import math
import statistics
import time

import casadi as ca

from symfold.mechanics import buckling
from symfold.mechanics.buckling_reference import solve_reduced_symmetric

NODES = 8  # mesh intervals of degree 3 (Gauss–Legendre): error < 1e-6 in c (tests/test_buckling.py study)
REPEATS = 7


def build(mode):
    nlp = buckling.build_crease_nlp(mode, 180.0, nodes=NODES)
    solver = ca.nlpsol(f"bench_{mode}", "ipopt", {"x": nlp.w, "p": nlp.shortening, "f": nlp.energy, "g": nlp.g},
                       {"expand": True, **buckling.IPOPT_OPTIONS})
    return nlp, solver


def solve(nlp, solver):
    result = buckling.solve_shortening(nlp, solver, 1e-3)
    return buckling.load_estimate(result) / math.pi


def timed(fn, repeats=REPEATS):
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), value


def main():
    rows = []
    reference_bvp_time, bvp = timed(lambda: solve_reduced_symmetric(180.0, tol=1e-6, initial_mesh=20), repeats=3)
    for mode in buckling.MODES:
        build_time, (nlp, solver) = timed(lambda: build(mode), repeats=3)
        solve_time, c = timed(lambda: solve(nlp, solver))
        fine = buckling.critical_load(mode, 180.0, nodes=32, estimate_error=False).load_coefficient
        digits_ok = f"{c:.4g}" == f"{fine:.4g}"
        rows.append((mode, c, fine, digits_ok, build_time, solve_time))
    print(f"critical load coefficient c, semicircle, {NODES} intervals of degree 3 (Gauss–Legendre), one core")
    print(f"{'mode':<10} {'c':>10} {'c (32 int.)':>12} {'4 digits':>8} {'build s':>8} {'solve s':>8} "
          f"{'solve/bvp':>9} {'(build+solve)/bvp':>17}")
    for mode, c, fine, ok, b, s in rows:
        print(f"{mode:<10} {c:10.6f} {fine:12.6f} {str(ok):>8} {b:8.3f} {s:8.3f} {s / reference_bvp_time:9.2f} "
              f"{(b + s) / reference_bvp_time:17.2f}")
    print(f"{'solve_bvp':<10} {bvp.load_coefficient:10.6f} {'':>12} {'':>8} {'':>8} {reference_bvp_time:8.3f} "
          f"{1.0:9.2f} {'':>17}   (symmetric mode, reduced BVP, tol 1e-6, {bvp.mesh_points} points)")


if __name__ == "__main__":
    main()
