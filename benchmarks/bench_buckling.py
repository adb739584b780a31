"""Time to the critical load coefficient c against the requested tolerance, per mode, beside scipy solve_bvp.

Run: python benchmarks/bench_buckling.py [--json FILE]

For each mode and tolerance 1e-4 ... 1e-10: ``critical_load(mode, solver=SolverOptions(tol=...))`` on the
semicircle, cold (every CasADi transcription, solver and KKT function built afresh) and warm (built once, the
second call), median of repeats; the meshes the adaptive refinement used, the reported bound on c and the true error
|c − c_ref| against the closed form (circular) or a converged reference computed here (degree 5,
tol 1e-11). The baseline is the independent reduced BVP of the symmetric mode by scipy solve_bvp at
tol 1e-6 (4 digits) as in the earlier benchmark; the old fixed default of 40 intervals (with its
20-interval error estimate) is timed as well.
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import time

from symfold.generated import small_deformation as generated_small_deformation
from symfold.mechanics import buckling, crease_nlp
from symfold.mechanics.buckling_reference import solve_reduced_symmetric
from symfold.numerics import sparse_lu
from symfold.numerics.strategy import Collocation, SolverOptions

TOLERANCES = (1e-4, 1e-6, 1e-8, 1e-9, 1e-10)
REPEATS = 3


def clear_caches():
    crease_nlp._transcription.cache_clear()
    crease_nlp.parametric_solver.cache_clear()
    crease_nlp._KKT_ASSEMBLY.clear()
    sparse_lu._ORDERS.clear()


def timed(fn, repeats=REPEATS, cold=False):
    times, value = [], None
    for _ in range(repeats):
        if cold:
            clear_caches()
        start = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), value


def reference(mode):
    if mode == "circular":
        return float(generated_small_deformation.circular_load_coefficient()(math.pi))
    return buckling.critical_load(mode, 180.0, collocation=Collocation(degree=5),
                                  solver=SolverOptions(tol=1e-11)).load_coefficient


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", default=None, help="also write the rows to this JSON file")
    args = parser.parse_args()
    bvp_time, bvp = timed(lambda: solve_reduced_symmetric(180.0, tol=1e-6, initial_mesh=20))
    rows = []
    for mode in buckling.MODES:
        ref = reference(mode)
        for tol in TOLERANCES:
            cold, result = timed(lambda: buckling.critical_load(mode, 180.0, solver=SolverOptions(tol=tol)), cold=True)
            warm, _ = timed(lambda: buckling.critical_load(mode, 180.0, solver=SolverOptions(tol=tol)))
            rows.append({"mode": mode, "tol": tol, "meshes": result.solver.extra["meshes"],
                         "c": result.load_coefficient, "bound": result.load_coefficient_error,
                         "error": abs(result.load_coefficient - ref), "met": result.tolerance_met,
                         "cold_s": cold, "warm_s": warm})
        old, result = timed(lambda: buckling.critical_load(mode, 180.0, collocation=Collocation(intervals=40)),
                            cold=True)
        rows.append({"mode": mode, "tol": None, "meshes": result.solver.extra["meshes"], "c": result.load_coefficient,
                     "bound": result.load_coefficient_error, "error": abs(result.load_coefficient - ref),
                     "met": result.tolerance_met, "cold_s": old, "warm_s": None})
    print("critical load coefficient c of the semicircle against the requested tolerance (degree 3, Gauss-Legendre)")
    header = (f"{'mode':<10} {'tol':>7} {'meshes':<22} {'c':>14} {'bound':>8} {'|c-ref|':>8} {'met':>5} "
              f"{'cold s':>7} {'warm s':>7} {'cold/bvp':>8}")
    print(header)
    print("-" * len(header))
    for r in rows:
        tol = "--nodes 40" if r["tol"] is None else f"{r['tol']:.0e}"
        warm = "" if r["warm_s"] is None else f"{r['warm_s']:7.3f}"
        print(f"{r['mode']:<10} {tol:>7} {','.join(map(str, r['meshes'])):<22} {r['c']:14.11f} {r['bound']:8.1e} "
              f"{r['error']:8.1e} {str(r['met']):>5} {r['cold_s']:7.3f} {warm:>7} {r['cold_s'] / bvp_time:8.2f}")
    print(f"{'solve_bvp':<10} {'1e-06':>7} {'reduced symmetric BVP':<22} {bvp.load_coefficient:14.11f} "
          f"{'':>8} {'':>8} {'':>5} {bvp_time:7.3f} {'':>7} {1.0:8.2f}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"rows": rows, "solve_bvp_s": bvp_time}, handle, indent=2)


if __name__ == "__main__":
    main()
