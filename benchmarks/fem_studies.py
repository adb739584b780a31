"""The studies behind docs/fem.md: every number there comes from one run of this script (needs ccx).

    python benchmarks/fem_studies.py [--only NAME ...] [--json out.json]

Sections: plate (closed-form check, mesh and thickness), mesh (convergence at ω κg = 1/3, S8R and S4),
thickness (c against h/ω), poisson (D against E h³/12), sweep (ω κg = 1/3 ... 1/48 and ω → 0),
anticlastic (the plate form's symmetric load against Sadowsky's), imperfection (the path against the
imperfection's amplitude), paths (nonlinear runs beside `symfold path`), fields (the modes' curvature
fields beside the finite-width model). Prints markdown tables with the ccx wall times.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from symfold.fem import buckle, reduced
from symfold.fem.path import trace_path
from symfold.fem.plate import plate_buckling
from symfold.fem.study import mesh_convergence, width_sweep
from symfold.results import jsonable


def plate():
    rows = []
    for elements in ("S8R", "S4"):
        for n in (4, 8, 16, 32):
            r = plate_buckling(mesh=(n, n), elements=elements)
            rows.append((elements, n, r.thickness, "hard", r.buckling_coefficient, r.relative_error, r.wall_time_s))
    for h in (0.003, 0.01, 0.03):
        for hard in (True, False):
            r = plate_buckling(mesh=(16, 16), thickness=h, hard_support=hard)
            rows.append(("S8R", 16, h, "hard" if hard else "soft", r.buckling_coefficient, r.relative_error,
                         r.wall_time_s))
    print("| elements | mesh | h/b | support | k | relative error | ccx s |\n|---|---|---|---|---|---|---|")
    for e, n, h, s, k, err, t in rows:
        print(f"| {e} | {n} × {n} | {h:g} | {s} | {k:.6f} | {err:+.2e} | {t:.1f} |")
    return rows


def mesh():
    out = {}
    for elements, levels in (("S8R", 4), ("S4", 4)):
        base = (2, 32) if elements == "S8R" else (3, 32)
        study = mesh_convergence(1 / 3, 1 / 90, [(base[0] * 2**k, base[1] * 2**k) for k in range(levels)],
                                 elements=elements)
        out[elements] = study
        print(f"\n{elements}, ω κg = 1/3, h = ω/30:\n| mesh | overlaid c | symmetric c | ccx s |\n|---|---|---|---|")
        for k, m in enumerate(study.meshes):
            print(f"| {m[0]} × {m[1]} | {study.load_coefficients['overlaid'][k]:.6f} | "
                  f"{study.load_coefficients['symmetric'][k]:.6f} | {study.wall_times_s[k]:.1f} |")
        for kind in ("overlaid", "symmetric"):
            print(f"  {kind}: observed order {study.observed_order[kind]}, Richardson {study.extrapolated[kind]}, "
                  f"error of the finest {study.error_estimate[kind]}")
    return out


def thickness():
    rows = []
    for w in (1 / 3, 1 / 12):
        for ratio in (1 / 10, 1 / 30, 1 / 100):
            r = buckle(width=w, thickness=w * ratio, compare=False, modes=2)
            rows.append((w, ratio, r.lowest("overlaid").load_coefficient, r.lowest("symmetric").load_coefficient))
    print("\n| ω κg | h/ω | overlaid c | symmetric c |\n|---|---|---|---|")
    for w, ratio, o, s in rows:
        print(f"| 1/{round(1 / w)} | 1/{round(1 / ratio)} | {o:.6f} | {s:.6f} |")
    return rows


def poisson():
    rows = []
    for w in (1 / 3, 1 / 24):
        for nu in (0.0, 0.3, 0.45):
            r = buckle(width=w, poisson=nu, compare=False, modes=2)
            o, s = r.lowest("overlaid"), r.lowest("symmetric")
            rows.append((w, nu, o.load_coefficient, o.load_coefficient_eh3, s.load_coefficient, s.load_coefficient_eh3))
    print("\n| ω κg | ν | overlaid c (D) | overlaid c (E h³/12) | symmetric c (D) | symmetric c (E h³/12) |")
    print("|---|---|---|---|---|---|")
    for w, nu, *c in rows:
        print(f"| 1/{round(1 / w)} | {nu:g} | " + " | ".join(f"{v:.5f}" for v in c) + " |")
    return rows


def sweep():
    s = width_sweep()
    print(f"\nwidth study {s.elements} {s.mesh}, h/ω = {s.thickness_ratio:.4g}:\n"
          "| ω κg | overlaid | symmetric | ccx s |"
          "\n|---|---|---|---|")
    for i, w in enumerate(s.widths):
        print(f"| 1/{round(1 / w)} | {s.load_coefficients['overlaid'][i]:.6f} | "
              f"{s.load_coefficients['symmetric'][i]:.6f} | {s.wall_times_s[i]:.1f} |")
    for kind, e in s.extrapolation.items():
        print(f"  {kind}: c0 = {e['value']:.6f} (quadratic), {e['linear']:.6f} (linear, 3 narrowest), "
              f"± {e['error_estimate']:.1e}; symfold buckle {s.reduced[kind]:.6f}; "
              f"difference {s.difference[kind]:+.2e}")
    finer = width_sweep(widths=(1 / 24, 1 / 48), mesh=(4, 128), compare=False)
    for kind in ("overlaid", "symmetric"):
        print(f"  {kind} on (4, 128) at 1/24, 1/48: {finer.load_coefficients[kind]}")
    return s, finer


def anticlastic():
    """Symmetric mode (φ the flanks' rotation about the crease, κn = κg φ, τg = φ', κg = 1, semicircle):
    min over φ of E/(π δy) with δy = ½ ∫ φ² sin s ds, for Sadowsky's density (κn² + τg²)²/κn² and for the
    quadratic plate form κn² + 2 τg² of linear buckling at ν = 0 (cubic spline on 41 nodes, BFGS)."""
    from numpy.polynomial.legendre import leggauss
    from scipy.interpolate import CubicSpline
    from scipy.optimize import minimize

    nodes = np.linspace(0.0, np.pi, 41)
    x, w = leggauss(6)
    mid, half = 0.5 * (nodes[1:] + nodes[:-1]), 0.5 * np.diff(nodes)
    s_q = (mid[:, None] + half[:, None] * x).ravel()
    w_q = (half[:, None] * w).ravel()

    def quotient(values, density):
        phi = CubicSpline(nodes, values)
        p, dp = phi(s_q), phi(s_q, 1)
        return np.sum(w_q * density(p, dp)) / (0.5 * np.sum(w_q * p**2 * np.sin(s_q))) / np.pi

    forms = {"Sadowsky": lambda p, dp: (p**2 + dp**2) ** 2 / p**2,
             "plate (linear, ν = 0)": lambda p, dp: p**2 + 2 * dp**2}
    out = {}
    for name, density in forms.items():
        r = minimize(quotient, 1.0 + 0.3 * np.sin(nodes), args=(density,), method="BFGS",
                     options={"gtol": 1e-10, "maxiter": 5000})
        out[name] = float(r.fun)
        print(f"  symmetric mode, {name}: c = {r.fun:.6f}")
    print(f"  symfold buckle --mode symmetric: {reduced.critical_load_coefficient('symmetric', 180.0):.6f}")
    return out


def imperfection():
    rows = []
    for w in (1 / 3, 1 / 12):
        for xi in (0.025, 0.05, 0.1, 0.2, 0.4):
            r = trace_path("overlaid", width=w, mesh=(2, 32), max_shortening=0.25, imperfection=xi, compare=False)
            s_, c = r.shortening, r.load_coefficient
            rows.append((w, xi, *(float(np.interp(x, s_, c)) for x in (0.02, 0.1, 0.25))))
    print("\n| ω κg | ξ/h | c(0.02) | c(0.1) | c(0.25) |\n|---|---|---|---|---|")
    for w, xi, *c in rows:
        print(f"| 1/{round(1 / w)} | {xi:g} | " + " | ".join(f"{v:.5f}" for v in c) + " |")
    return rows


def paths():
    out = []
    runs = [(mode, w, (2, 32), 0.0, True) for mode in ("overlaid", "symmetric") for w in (1 / 3, 1 / 12)]
    runs += [("overlaid", 1 / 3, (4, 64), 0.0, True), ("overlaid", 1 / 3, (2, 32), 0.3, True)]
    for mode, w, mesh_, nu, extrapolate in runs:
        start = time.perf_counter()
        r = trace_path(mode, width=w, mesh=mesh_, poisson=nu, max_shortening=0.5, extrapolate=extrapolate)
        out.append(r)
        c0 = reduced.critical_load_coefficient(mode, 180.0)
        print(f"\n{mode}, ω κg = 1/{round(1 / w)}, {mesh_}, ν = {nu:g}: "
              f"linear c = {r.linear_buckling_load_coefficient:.5f}"
              f" (reduced {c0:.5f}); {r.solver.extra['increments']} increments, {time.perf_counter() - start:.0f} s "
              f"(ccx {r.solver.extra['ccx_wall_time_s']:.0f} s)")
        print("| δy κg | c (ξ = 0.05 h) | c (ξ = 0.1 h) | c (ξ → 0) | c − c_lin | c symfold path | c − c0 (reduced) "
              "| rise ratio | c/c_lin − c_path/c0 |\n|---|---|---|---|---|---|---|---|---|")
        c_lin = r.linear_buckling_load_coefficient
        for row in r.comparison:
            red = row["reduced"]
            single = [float(np.interp(row["shortening"], run["shortening"], run["load_coefficient"])) for run in r.runs]
            print(f"| {row['shortening']:g} | " + " | ".join(f"{v:.5f}" for v in single)
                  + f" | {row['fem']:.5f} | {row['fem'] - c_lin:+.5f} | {red:.5f} | {red - c0:+.5f} "
                  f"| {(row['fem'] - c_lin) / (red - c0):.2f} | {100 * (row['fem'] / c_lin - red / c0):+.2f} % |")
    return out


def straight_end_lines(width: float, mesh=(4, 64)) -> dict:
    """{kind: c} of the shell at ω κg = ``width`` with both strips' end lines held straight (the model's end
    line is a ruling): *EQUATION rows w_k = (1 − λ_k) w_crease + λ_k w_far on the end lines' inner nodes."""
    import dataclasses
    import math

    from symfold.fem.buckling import bending_stiffness, solve_buckling
    from symfold.fem.classify import DEFAULT_TOLERANCE, classify
    from symfold.fem.mesh import origami_mesh
    from symfold.fem.mode_fields import mode_fields
    from symfold.fem.model import buckling_deck

    grid = origami_mesh(1.0, 180.0, width, mesh[0], mesh[1], "S8R")
    thickness, n = width / 30, grid.strip_nodes
    unit = math.pi * bending_stiffness(1.0, thickness, 0.0) * width
    xyz = grid.xyz[:n]
    r, phi = np.hypot(xyz[:, 0], xyz[:, 1]), np.arctan2(xyz[:, 0], xyz[:, 1])
    rows = []
    for crease in (grid.crease_a[0], grid.crease_a[-1]):
        line = np.flatnonzero(np.isclose(phi, phi[crease - 1], atol=1e-9))
        line = line[np.argsort(-r[line])]
        for offset in (0, n):  # strip B's crease follows strip A's through the hinge
            for k in line[1:-1]:
                lam = (1.0 - r[k]) / width
                rows.append(((int(k + 1 + offset), 3, 1.0), (int(crease), 3, lam - 1.0),
                             (int(line[-1] + 1 + offset), 3, -lam)))

    def deck(load):
        base = buckling_deck(grid, thickness, 1.0, 0.0, load, 4, 1e-7)
        return dataclasses.replace(base, equations=base.equations + tuple(rows))

    run = solve_buckling(deck, 0.5 * unit)
    found = {}
    for k in np.argsort(run.factors):
        if run.factors[k] > 0:
            block = run.blocks[k]
            kind = classify(block.by_node(grid.strip_a_ids()), block.by_node(grid.strip_b_ids()),
                            DEFAULT_TOLERANCE).kind
            if kind not in found:
                u_a = block.by_node(grid.strip_a_ids())
                found[kind] = mode_fields(grid.xyz, u_a / np.abs(u_a).max(), kind,
                                          float(run.factors[k] * run.reference_load / unit), 1.0, 180.0, width, mesh)
    return found


def fields():
    """The shell modes' curvature fields beside the finite-width model (docs/buckling.md, "Why")."""
    from symfold.fem.mode_fields import against_model, mode_fields
    from symfold.mechanics.buckling import critical_load

    print("| S8R mesh, ω κg, mode | c shell | c model | ∫κ2²/∫(κ1²+κ2²) (in end bands) | κ2² in end bands (area) | "
          "width factor at end (model) | at apex (model) | κn at end / max (model) | cot β at end (abs) | "
          "far-edge ratio at end | layer (s κg) | energy ratio (end part) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows, models = [], {}
    for width, mesh in ((1 / 3, (4, 64)), (1 / 3, (8, 128)), (1 / 12, (4, 64))):
        result = buckle(180.0, width=width, mesh=mesh, compare=False)
        done = set()
        for mode, (xyz, u_a, _) in zip(result.modes, result.shapes):
            if mode.kind in done or mode.kind not in ("overlaid", "symmetric"):
                continue
            done.add(mode.kind)
            model = models.get((mode.kind, width)) or critical_load(mode.kind, width=width)
            models[(mode.kind, width)] = model
            f = mode_fields(xyz, u_a, mode.kind, mode.load_coefficient, 1.0, 180.0, width, result.mesh)
            g = against_model(f, model)
            apex = len(f.s) // 2
            print(f"| {mesh[0]} × {mesh[1]}, 1/{round(1 / width)}, {mode.kind} | {mode.load_coefficient:.5f} | "
                  f"{model.load_coefficient:.5f} | {f.non_developable_share:.2%} "
                  f"({f.end_non_developable_share:.1%}) | {f.end_share:.0%} "
                  f"({f.end_area_share:.0%}) | {f.width_factor[0]:.3f} ({g.model_width_factor[0]:.3f}) | "
                  f"{f.width_factor[apex]:.3f} ({g.model_width_factor[apex]:.3f}) | {abs(f.normal_curvature[0]):.2f} "
                  f"({abs(g.model_normal_curvature[0]):.2f}) | {abs(f.cot_beta[0]):.3f} | {f.far_edge_ratio[0]:.3f} | "
                  f"{g.end_layer:.2f} | {g.energy_ratio:.4f} ({g.energy_ratio_end_part:.2f}) |")
            rows.append({"width": width, "mesh": mesh, "fields": f, "against_model": g})
    held = straight_end_lines(1 / 3)
    symmetric = held["symmetric"]
    print(f"\nEnd lines held straight (4 × 64, 1/3): overlaid {held['overlaid'].load_coefficient:.5f}, "
          f"symmetric {symmetric.load_coefficient:.5f} (width factor at the end {symmetric.width_factor[0]:.3f}, "
          f"non-developable {symmetric.non_developable_share:.2%}, {symmetric.end_share:.0%} of it in the end bands)")
    return {"rows": rows, "straight_end_lines": held}


SECTIONS = {"plate": plate, "mesh": mesh, "thickness": thickness, "poisson": poisson, "sweep": sweep,
            "anticlastic": anticlastic, "imperfection": imperfection, "paths": paths,
            "fields": fields}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", nargs="*", default=list(SECTIONS), choices=list(SECTIONS))
    parser.add_argument("--json", default=None, help="also write the raw results here")
    args = parser.parse_args()
    results = {}
    for name in args.only:
        start = time.perf_counter()
        print(f"\n## {name}")
        results[name] = SECTIONS[name]()
        print(f"_{name}: {time.perf_counter() - start:.0f} s_")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(jsonable(results), handle, default=str)


if __name__ == "__main__":
    main()
