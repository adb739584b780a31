"""CasADi Functions called from Python against the same Functions evaluated through their buffers
(symfold.numerics.buffers), on the buckling solver's hot calls, and the two SuperLU orders of the symmetric
mode's KKT matrices (symfold.mechanics.crease_nlp.factorise).

Run: python benchmarks/bench_buffers.py [--intervals 32] [--json FILE]

On the half ellipse of aspect 1.3 with ``--intervals`` intervals of degree 3, median of repeats (ms):
  frenet      the Frenet matrices at the collocation points (flat_state: 144 numbers a point)
  kinematics  κ, κ', τ at the collocation points (CreaseNLP.fields)
  kkt         the KKT matrix's nonzeros and the Lagrangian's gradient (the multiplier's Newton step)
  ipopt       one warm-started IPOPT solve (δ̃/2 from the solution at δ̃ rescaled by √0.5: 2-3 iterations)
  superlu     the symmetric mode's KKT factorisation in COLAMD's order and in SYMMETRIC_ORDER
Each pair is checked to give the same numbers to the bit (SuperLU: the same residual size).
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from pathlib import Path

import numpy as np

from symfold.mechanics import crease_nlp
from symfold.mechanics.reference_curve import parse_curve
from symfold.numerics import buffers
from symfold.sweep.targets import half_ellipse

REPEATS = 51


def median_ms(run) -> float:
    run()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def pair(name, by_call, by_buffer, same) -> dict:
    out = {"call_ms": median_ms(by_call), "buffer_ms": median_ms(by_buffer), "same": bool(same(by_call(), by_buffer()))}
    print(f"  {name:11s} call {out['call_ms']:7.3f} ms   buffer {out['buffer_ms']:7.3f} ms   "
          f"x{out['call_ms'] / out['buffer_ms']:4.1f}   same numbers: {out['same']}")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, default=32)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    curve = parse_curve(half_ellipse(1.3))
    report = {"intervals": args.intervals}
    print(f"half ellipse 1.3, {args.intervals} intervals of degree 3 (median of {REPEATS}):")
    nlp = crease_nlp.build_problem("overlaid", curve, args.intervals)
    kg = nlp.geodesic_curvature
    frenet = crease_nlp._mapped(crease_nlp._frenet_matrix, kg.size)
    report["frenet"] = pair("frenet", lambda: np.asarray(frenet(kg[None, :], kg[None, :])),
                            lambda: buffers.call(frenet, kg, kg)[0], np.array_equal)
    kinematics = crease_nlp._mapped(crease_nlp.generated_kinematics.crease_curvature_torsion, kg.size)
    values = [kg, nlp.geodesic_curvature_derivative, 0.1 * kg, 0.2 * kg, 0.05 * kg]
    report["kinematics"] = pair(
        "kinematics", lambda: [np.asarray(v) for v in kinematics(*[v[None, :] for v in values])],
        lambda: buffers.call(kinematics, *values), lambda a, b: all(np.array_equal(x, y) for x, y in zip(a, b)))

    for mode in ("overlaid", "symmetric"):
        nlp = crease_nlp.build_problem(mode, curve, args.intervals)
        solver = crease_nlp.parametric_solver(*nlp.solver_key[:4], 0, energy=nlp.solver_key[4])
        first = crease_nlp.solve_shortening(nlp, 4e-3, w0=nlp.initial_guess(4e-3))
        guess = nlp.rescaled(first.w, math.sqrt(0.5))
        arguments = {"x0": guess, "p": np.concatenate([[2e-3], nlp.parameters]), "lbx": nlp.lbw, "ubx": nlp.ubw,
                     "lbg": nlp.lbg, "ubg": nlp.ubg, "lam_x0": 0.0, "lam_g0": 0.0}
        padded = [np.broadcast_to(np.asarray(arguments[solver.name_in(k)], float), (solver.nnz_in(k),))
                  for k in range(solver.n_in())]

        def by_call():
            result = solver(**arguments)
            return [np.asarray(result[k]).ravel() for k in ("x", "lam_g", "g")]

        def by_buffer():
            outputs = dict(zip(solver.name_out(), buffers.call(solver, *padded)))
            return [outputs[k].ravel() for k in ("x", "lam_g", "g")]

        report[f"ipopt_{mode}"] = pair(f"ipopt {mode[:3]}", by_call, by_buffer,
                                       lambda a, b: all(np.array_equal(x, y) for x, y in zip(a, b)))
        free = np.flatnonzero(~(np.isfinite(nlp.lbw) & (nlp.lbw == nlp.ubw)))
        assembly = crease_nlp._kkt_assembly(solver, free)
        w, lam = first.w, first.multipliers
        p = np.concatenate([[4e-3], nlp.parameters])
        def assembled():
            kkt, gradient = assembly.function(w, p, lam)
            return np.array(kkt.nonzeros()), np.asarray(gradient)

        report[f"kkt_{mode}"] = pair(f"kkt {mode[:3]}", assembled, lambda: buffers.call(assembly.function, w, p, lam),
                                     lambda a, b: np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]))
    report["superlu_symmetric"] = [superlu_orders(curve, n) for n in (4, 8, 16, 32) if n <= args.intervals]
    if args.json:
        args.json.write_text(json.dumps(report, indent=2))


def superlu_orders(curve, intervals: int) -> dict:
    """The symmetric mode's KKT factorisation (and solve) at a solution in COLAMD's order and in SYMMETRIC_ORDER."""
    import scipy.sparse as sparse
    import scipy.sparse.linalg as sparse_linalg

    nlp = crease_nlp.build_problem("symmetric", curve, intervals)
    solver = crease_nlp.parametric_solver(*nlp.solver_key[:4], 0, energy=nlp.solver_key[4])
    solved = crease_nlp.solve_shortening(nlp, 4e-3, w0=nlp.initial_guess(4e-3))
    assembly = crease_nlp._kkt_assembly(solver, np.flatnonzero(~(np.isfinite(nlp.lbw) & (nlp.lbw == nlp.ubw))))
    values, _ = buffers.call(assembly.function, solved.w, np.concatenate([[4e-3], nlp.parameters]), solved.multipliers)
    size = assembly.sparsity.size1()
    matrix = sparse.csc_matrix((values, assembly.indices, assembly.indptr), shape=(size, size))
    rhs = np.ones(size)
    colamd = median_ms(lambda: sparse_linalg.splu(matrix).solve(rhs))
    ordered = median_ms(lambda: sparse_linalg.splu(matrix, **crease_nlp.SYMMETRIC_ORDER).solve(rhs))
    residuals = [float(np.max(np.abs(matrix @ f.solve(rhs) - rhs))) for f in
                 (sparse_linalg.splu(matrix), sparse_linalg.splu(matrix, **crease_nlp.SYMMETRIC_ORDER))]
    print(f"  superlu sym {intervals:2d} intervals ({size} unknowns): COLAMD {colamd:7.3f} ms   "
          f"SYMMETRIC_ORDER {ordered:7.3f} ms   x{colamd / ordered:4.2f}   (residuals {residuals[0]:.1e}, "
          f"{residuals[1]:.1e})")
    return {"intervals": intervals, "unknowns": size, "colamd_ms": colamd, "symmetric_order_ms": ordered,
            "residuals": residuals}


if __name__ == "__main__":
    main()
