"""The finite in-plane stiffness bistrip against the rigid one, and through the flat state.

1. Convergence to the rigid model: for Fig. 6's modes 1, 2, 3 (their presets), max |Δκ|, |Δτ| and
   |Δm_i2| (the in-plane moments EI_g (κ cos αi − κgi) against the rigid multipliers) for
   EI_g / EI = 1e1 ... 1e5, with the observed rates (``symfold.bistrip.inplane.convergence_to_rigid``).
2. Two loads of the seeded random set (``bench_bistrip_path.random_loads``) where the rigid continuation
   from zero load stops at the curvature bound (κ → |κg| at s = 0): the finite model (EI_g = 1e3 EI) is
   started from the rigid state at the last load fraction reached and continued in the load by
   pseudo-arclength, on 12 and 24 graded intervals: where the normal curvature κ sin αi first changes sign
   (the strips pass through the flat state), the largest load reached (a limit point when it turns back),
   the smallest κ sin αi and the largest in-plane moment along the way.
3. Mesh studies (``symfold.bistrip.inplane.mesh_study``) of the difference to the rigid model against EI_g /
   EI on two loads of the random set: load 5 (no flat crossing; 12, 24, 48 intervals) and load 2 (flat
   crossings with M1 != 0, where the rigid multipliers blow up; Newton from the rigid state on 96 intervals,
   then 48 and 192 from that solution; and the soft start's branch, 10 EI raised, on 24, 48, 96).

    python benchmarks/bistrip_inplane_study.py [--mesh-study-only]
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_bistrip_path import random_loads  # noqa: E402

from symfold import bistrip  # noqa: E402
from symfold.bistrip.inplane import continue_load, convergence_to_rigid, mesh_study, solve_in_plane  # noqa: E402
from symfold.bistrip.presets import solve_mode  # noqa: E402
from symfold.bistrip.problem import BistripProblem  # noqa: E402
from symfold.bistrip.reach import Unreachable, reach  # noqa: E402
from symfold.numerics.strategy import Collocation, SolverOptions  # noqa: E402

OUT = Path(__file__).resolve().parent / "results" / "bistrip_inplane_study.txt"


def _format(value):
    return "–" if value is None else f"{value:.3g}"


def convergence(lines):
    lines.append("## 1. max difference to the rigid model against EI_g / EI (observed rate in brackets)\n")
    lines.append("| mode | EI_g/EI | Δκ | Δτ | Δm_i2 |")
    lines.append("|---|---|---|---|---|")
    for mode in (1, 2, 3):
        rigid = solve_mode(mode, solver=SolverOptions(estimate_error=False))
        for row in convergence_to_rigid(rigid, ratios=(1e1, 1e2, 1e3, 1e4, 1e5)):
            if row.get("failed"):
                lines.append(f"| {mode} | {row['ratio']:.0e} | no solution reached ({row['failed']}) | | |")
                continue
            cells = [f"{_format(row[k])} ({_format(row.get('rate_' + k))})" for k in
                     ("curvature", "torsion", "in_plane_moments")]
            lines.append(f"| {mode} | {row['ratio']:.0e} | " + " | ".join(cells) + " |")


def flat_crossing(lines, stiffness=1e3):
    lines.append(f"\n## 2. past the rigid model's stop: EI_g = {stiffness:g} EI, pseudo-arclength in the load from "
                 "the rigid path's last point\n")
    lines.append("| load | ends | intervals | rigid stops at λ | max abs m_i2, rigid | κ sin αi changes sign at λ | "
                 "largest λ (limit point) | min κ sin αi | max abs m_i2, finite | stop |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    loads = random_loads(40)
    for k in (4, 6):
        force, ends = loads[k]
        problem = BistripProblem.build(force, ends)
        for nodes in (12, 24):
            try:
                reach(problem, nodes=nodes, grading=0.5)
                lines.append(f"| {k} | {ends} | {nodes} | reached by the rigid model | | | | | | |")
                continue
            except Unreachable as failure:
                leg = failure.legs[0]
            point = leg.walk.points[-2]
            rigid = leg.curve.result(point)
            _, rows, reason = continue_load(solve_in_plane(rigid, stiffness), rigid, force, max_steps=60)
            lam = np.array([point.parameter + r["fraction"] * (1.0 - point.parameter) for r in rows])
            normal = np.array([min(r["min_normal_curvature"]) for r in rows])
            crossing = f"{lam[np.argmax(normal < 0)]:.4g}" if np.any(normal < 0) else "none"
            moment = max(r["max_in_plane_moment"] for r in rows)
            lines.append(f"| {k} | {ends} | {nodes} | {point.parameter:.4g} ({leg.walk.stop_reason}) | "
                         f"{max(np.abs(rigid.m12).max(), np.abs(rigid.m22).max()):.3g} | {crossing} | "
                         f"{lam.max():.4g} | {normal.min():.3g} | {moment:.3g} | {reason} |")


MESH_STUDIES = (  # (load, EI_g / EI, meshes, start mesh, what it is)
    (5, (1e1, 1e2, 1e3, 1e4, 1e5), (12, 24, 48), 12, "no flat crossing"),
    (2, (1e2, 1e3, 1e4, 1e5), (48, 96, 192), 96, "flat crossings with M1 != 0, Newton from the rigid state"),
    (2, (1e1, 3.16e1, 1e2, 3.16e2), (24, 48, 96), 24, "the same load, the soft start's branch (from 10 EI raised)"),
)


def mesh_studies(lines):
    lines.append("\n## 3. mesh studies: the difference to the rigid model (24 graded intervals) against EI_g / EI\n")
    lines.append("Differences over 401 uniform stations on the finest mesh; 'inside': s/L in [0.1, 0.9]; mesh "
                 "changes: max |κ_n − κ_2n|, with the observed order; rate: −d log Δ / d log EI_g.\n")
    loads = random_loads(40)
    for k, ratios, meshes, start, label in MESH_STUDIES:
        force, ends = loads[k]
        rigid = bistrip.solve_bistrip(force, ends, collocation=Collocation(intervals=24, grading=0.5),
                                      build_strips=False)
        rows = (mesh_study(rigid, ratios=ratios, meshes=meshes, start_nodes=start) if "soft" not in label else
                _soft_branch(rigid, ratios, meshes))
        lines.append(f"\n### load {k} ({ends} torsion ends): {label}\n")
        lines.append("| EI_g/EI | meshes | Δκ (rate) | Δτ (rate) | Δκ inside (rate) | Δτ inside (rate) | "
                     "max abs m_i2 | κ(0) | mesh changes (order) |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for row in rows:
            if row["failed"]:
                lines.append(f"| {row['ratio']:.3g} | – | no solution ({row['failed']}) | | | | | | |")
                continue
            cells = [f"{_format(row[key])} ({_format(row.get('rate_' + key))})" for key in
                     ("curvature", "torsion", "curvature_inside", "torsion_inside")]
            changes = ", ".join(_format(c) for c in row["mesh_changes"])
            orders = ", ".join(_format(o) for o in row["observed_orders"])
            lines.append(f"| {row['ratio']:.3g} | {row['meshes']} | " + " | ".join(cells) +
                         f" | {_format(row['max_in_plane_moment'])} | {_format(row['end_curvature'])} | "
                         f"{changes} ({orders}) |")


def _soft_branch(rigid, ratios, meshes):
    """The soft start's branch: solve_in_plane's fallback when Newton from the rigid state fails (24 intervals)."""
    return mesh_study(rigid, ratios=ratios, meshes=meshes, start_nodes=meshes[0], soft_start=True)


def main():
    lines = ["# bistrip with finite in-plane stiffness (benchmarks/bistrip_inplane_study.py)\n"]
    if "--mesh-study-only" in sys.argv:
        previous = OUT.read_text().split("\n## 3.")[0].rstrip("\n").split("\n") if OUT.exists() else lines
        lines = previous
    else:
        convergence(lines)
        flat_crossing(lines)
    mesh_studies(lines)
    text = "\n".join(lines) + "\n"
    OUT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
