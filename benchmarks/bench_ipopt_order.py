"""One IPOPT solve of the crease NLP in each of MUMPS's fill-reducing orders, per mode and mesh.

Run: python benchmarks/bench_ipopt_order.py [--json FILE]

The solve is the buckling solver's typical one (symfold.mechanics.buckling): the semicircle at δ̃ = 5e-5 from
the solution at 1e-4 rescaled by √0.5, 2-3 IPOPT iterations, so that MUMPS's analysis and factorisations are
most of its time. Orders: MUMPS's automatic choice (mumps_pivot_order 7, IPOPT's default) against AMD (0,
symfold's setting, crease_nlp.MUMPS_ORDER) and METIS (5); median of repeats of the same solver, the
iteration count, and the load multiplier's difference to the automatic order's (the iterates are the same
up to round-off).
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import casadi as ca
import numpy as np

from symfold.mechanics import crease_nlp
from symfold.mechanics.reference_curve import arc_curve

ORDERS = {"automatic": 7, "amd": 0, "metis": 5}
MESHES = (8, 16, 32, 64, 128)
REPEATS = 9


def solve_times(mode: str, intervals: int) -> dict:
    nlp = crease_nlp.build_problem(mode, arc_curve(180.0), intervals, 3, "legendre")
    start = crease_nlp.solve_shortening(nlp, 1e-4)
    args = {"x0": nlp.rescaled(start.w, math.sqrt(0.5)), "p": np.concatenate([[0.5e-4], nlp.parameters]),
            "lbx": nlp.lbw, "ubx": nlp.ubw, "lbg": nlp.lbg, "ubg": nlp.ubg}
    out = {}
    for name, order in ORDERS.items():
        options = dict(crease_nlp._solver_options(0), **{"ipopt.mumps_pivot_order": order})
        solver = ca.nlpsol(f"order_{name}", "ipopt", crease_nlp._nlp(mode, intervals, 3, "legendre"), options)
        times = []
        for _ in range(REPEATS):
            begin = time.perf_counter()
            result = solver(**args)
            times.append(time.perf_counter() - begin)
        stats = solver.stats()
        out[name] = {"ms": 1e3 * statistics.median(times), "iterations": int(stats["iter_count"]),
                     "status": stats["return_status"],
                     "multiplier": float(result["lam_g"][nlp.shortening_constraint_index])}
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    rows = []
    print(f"{'mode':>10} {'N':>4} {'unknowns':>8} | " + " | ".join(f"{n:>10} ms" for n in ORDERS)
          + " | auto/amd | iterations | max |dλ| vs automatic")
    for mode in crease_nlp.MODES:
        for intervals in MESHES:
            timing = solve_times(mode, intervals)
            unknowns = crease_nlp.build_problem(mode, arc_curve(180.0), intervals, 3, "legendre").lbw.size
            base = timing["automatic"]["multiplier"]
            change = max(abs(t["multiplier"] - base) for t in timing.values())
            ratio = timing["automatic"]["ms"] / timing["amd"]["ms"]
            rows.append({"mode": mode, "intervals": intervals, "unknowns": int(unknowns), "orders": timing,
                         "automatic_over_amd": ratio, "max_multiplier_difference": change})
            print(f"{mode:>10} {intervals:>4} {unknowns:>8} | "
                  + " | ".join(f"{timing[n]['ms']:>13.2f}" for n in ORDERS)
                  + f" | {ratio:>8.2f} | {'/'.join(str(timing[n]['iterations']) for n in ORDERS):>10} | {change:.1e}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"repeats": REPEATS, "rows": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
