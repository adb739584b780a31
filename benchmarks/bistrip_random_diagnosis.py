"""The seeded random loads of the bistrip in the regular state: which are solved, and why the others end.

The set is ``bench_bistrip_path.random_loads`` (40 loads, seed 11, |N1| <= 0.25, |N2|, |N3| <= 0.075, default
parameters, torsion ends alternating). For each load:

1. ``solve_bistrip`` as a user calls it (default mesh chosen for the default tolerance 1e-6: direct solve
   from the default guess, then continuation from zero load, then the accuracy refinement); solved means a
   result whose field-error bound meets the tolerance. For a solution: the route, the flat crossings
   (sin theta = 0) and whether the rigid model's multipliers blow up there (M1 != 0);
2. the reason a load ends otherwise (``Unreachable.status``: ``turned_back`` a limit point, ``fold_closing``,
   ``moment_singularity``, ...; ``not_mesh_converged``), and a second route: continuation along the straight
   load line from a regular loaded anchor, the paper's mode 2 (N0 = (-0.08, 0, 0), tau = 0 so both torsion
   conditions hold), on 24 graded intervals; where that walk stops.

    python benchmarks/bistrip_random_diagnosis.py [--count 40] [--json FILE]
"""
from __future__ import annotations

import argparse
import collections
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_bistrip_path import MESH, random_loads  # noqa: E402

from symfold import bistrip  # noqa: E402
from symfold.bistrip.continuation import LoadCurve, follow  # noqa: E402
from symfold.bistrip.problem import BistripProblem  # noqa: E402
from symfold.errors import SolverError, SymfoldError  # noqa: E402
from symfold.numerics.arclength import CurvePoint  # noqa: E402
from symfold.numerics.strategy import Collocation, SolverOptions  # noqa: E402

ANCHOR = (-0.08, 0.0, 0.0)


def from_anchor(force, ends, anchor_result) -> dict:
    """The straight load line from mode 2's solution to the load (the second route)."""
    target = BistripProblem.build(force, ends)
    curve = LoadCurve(target, nodes=MESH["nodes"], grading=MESH["grading"], start=BistripProblem.build(ANCHOR, ends),
                      guess=anchor_result)
    corrected = curve.arclength.correct(curve.guess, 0.0, np.append(np.zeros(curve.n), 1.0), fix_parameter=True)
    if corrected is None:
        return {"stop": "anchor_not_a_solution", "load_fraction": 0.0}
    w = corrected[0]
    tangent, test = curve.arclength.tangent(w, 0.0)
    tangent = tangent if tangent[-1] > 0 else -tangent
    walk = follow(curve, CurvePoint(w, 0.0, tangent, 0.0, 0, test), target=1.0, parameter_step=0.05,
                  max_steps=400, stop_below=0.0)
    return {"stop": walk.stop_reason, "load_fraction": float(walk.points[-1].parameter), **walk.detail,
            "limit_points": [e.parameter for e in walk.events if e.kind == "limit_point"]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=40)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    anchors = {ends: bistrip.solve_bistrip(ANCHOR, ends, build_strips=False, collocation=Collocation.of(MESH),
                                           solver=SolverOptions(estimate_error=False))
               for ends in ("same", "opposite")}
    rows = []
    for k, (force, ends) in enumerate(random_loads(40)[: args.count]):
        start = time.perf_counter()
        row = {"load": k, "force": [round(float(v), 6) for v in force], "torsion_ends": ends}
        try:
            result = bistrip.solve_bistrip(force, ends, build_strips=False)
            accuracy = result.report.get("accuracy", {})
            row.update(outcome="solved" if accuracy.get("met") else "not_mesh_converged",
                       field_error=result.field_error, intervals=result.solver.nodes,
                       route=result.solver.extra.get("route", "direct"),
                       flat_crossings=len(result.report.get("flat_crossings", [])),
                       multipliers_blow_up=bool(result.report.get("multipliers_blow_up")),
                       normal_curvature_changes_sign=result.report.get("normal_curvature_changes_sign"),
                       max_curvature=float(np.max(result.curvature)))
        except SymfoldError as failure:
            row.update(outcome=getattr(failure, "status", "error") or "error", message=str(failure)[:600])
        if row["outcome"] != "solved":
            try:
                row["second_route"] = from_anchor(force, ends, anchors[ends])
            except SolverError as failure:
                row["second_route"] = {"stop": failure.status}
        row["seconds"] = time.perf_counter() - start
        rows.append(row)
        second = row.get("second_route", {})
        print(k, np.round(force, 3), ends, row["outcome"], second.get("stop", ""),
              f"{second.get('load_fraction', float('nan')):.3f}" if second else "", f"{row['seconds']:.1f} s",
              flush=True)
    solved = [r for r in rows if r["outcome"] == "solved"]
    print(f"\nsolved {len(solved)} / {len(rows)} (through a flat crossing: "
          f"{sum(r['flat_crossings'] > 0 for r in solved)}, multipliers blow up there: "
          f"{sum(r['multipliers_blow_up'] for r in solved)}; by continuation from zero: "
          f"{sum(r['route'] == 'continuation' for r in solved)})")
    print("\n| outcome of solve_bistrip | loads | second route (from mode 2) stopped by |\n|---|---|---|")
    groups = collections.defaultdict(list)
    for r in rows:
        if r["outcome"] != "solved":
            groups[r["outcome"]].append(r["second_route"]["stop"])
    for outcome, stops in sorted(groups.items()):
        counted = ", ".join(f"{stop} ({n})" for stop, n in collections.Counter(stops).items())
        print(f"| {outcome} | {len(stops)} | {counted} |")
    print(f"\ntime per load: median {np.median([r['seconds'] for r in rows]):.2f} s")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
