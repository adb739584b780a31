"""Why the random loads of the bistrip fail: every route tried on each load of the seeded set, and where it stopped.

The set is ``bench_bistrip_path.random_loads`` (40 loads, seed 11, |N1| <= 0.25, |N2|, |N3| <= 0.075, default
parameters, torsion ends alternating, 24 graded intervals). For each load:

1. ``solve_bistrip`` as a user calls it (IPOPT from the default guess, then continuation from zero load:
   the branch leaving the unloaded family where the bifurcation equation holds, else the admitted part N0'
   of the load and then N0' -> N0); the reason it gives when it fails;
2. for the loads that fail: continuation along the straight load line from a regular loaded anchor, the
   paper's mode 2 (N0 = (-0.08, 0, 0), default parameters, tau = 0 so both torsion conditions hold),
   which avoids the singular unloaded state altogether; where that walk stops and the smallest crease
   curvature margin on its last point.

    python benchmarks/bistrip_random_diagnosis.py [--json FILE]
"""
from __future__ import annotations

import argparse
import collections
import json
import re
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_bistrip_path import MESH, random_loads  # noqa: E402

from symfold import bistrip  # noqa: E402
from symfold.bistrip.continuation import LoadCurve, _unloaded, follow  # noqa: E402
from symfold.bistrip.problem import BistripProblem  # noqa: E402
from symfold.errors import SolverError, SymfoldError  # noqa: E402
from symfold.mechanics.arclength import CurvePoint  # noqa: E402

ANCHOR = (-0.08, 0.0, 0.0)
STATUS_WORDS = {"curvature reaches": "flattening (kappa -> |kappa_g| + margin)",
                "turns back at a limit point": "limit point, branch turns back",
                "bifurcation equation has no zero": "no branch leaves the unloaded family",
                "not mesh-converged": "not mesh-converged (coarse-mesh artefact)"}


def _reasons(text: str) -> list[str]:
    return [label for words, label in STATUS_WORDS.items() if words in text] or ["other"]


def from_anchor(force, ends, anchor_result) -> dict:
    target = BistripProblem.build(force, ends)
    curve = LoadCurve(target, nodes=MESH["nodes"], grading=MESH["grading"], start=BistripProblem.build(ANCHOR, ends),
                      guess=anchor_result)
    try:
        w, _ = _unloaded(curve)  # the curve's start (here the anchor's load) corrected at λ = 0
    except SolverError:
        return {"stop": "anchor_not_a_solution", "load_fraction": 0.0}
    tangent, test = curve.arclength.tangent(w, 0.0)
    tangent = tangent if tangent[-1] > 0 else -tangent
    walk = follow(curve, CurvePoint(w, 0.0, tangent, 0.0, 0, test), target=1.0, parameter_step=0.05,
                  max_steps=400, stop_below=0.0)
    last = walk.points[-1]
    margin, station = curve.curvature_margin(last.w)
    return {"stop": walk.stop_reason, "load_fraction": float(last.parameter), "curvature_margin": margin,
            "station": station, "limit_points": [e.parameter for e in walk.events if e.kind == "limit_point"]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)
    anchors = {ends: bistrip.solve_bistrip(ANCHOR, ends, build_strips=False, field_error=False, **MESH)
               for ends in ("same", "opposite")}
    rows = []
    for k, (force, ends) in enumerate(random_loads(40)):
        start = time.perf_counter()
        row = {"load": k, "force": [round(float(v), 6) for v in force], "torsion_ends": ends}
        try:
            result = bistrip.solve_bistrip(force, ends, build_strips=False, **MESH)
            row.update(solved=True, minimum_curvature=float(np.min(result.curvature)))
        except SymfoldError as failure:
            text = str(failure)
            fractions = [float(v) for v in re.findall(r"load fraction ([0-9.eE+-]+) reached", text)]
            row.update(solved=False, reasons=_reasons(text), load_fraction_reached=max(fractions, default=0.0))
            row["from_anchor"] = from_anchor(force, ends, anchors[ends])
        row["seconds"] = time.perf_counter() - start
        rows.append(row)
        print(k, np.round(force, 3), ends, "solved" if row["solved"] else
              f"{'; '.join(row['reasons'])} | from mode 2: {row['from_anchor']['stop']} at "
              f"{row['from_anchor']['load_fraction']:.3f}", flush=True)
    failed = [r for r in rows if not r["solved"]]
    print(f"\nsolved {len(rows) - len(failed)} / {len(rows)}")
    print("\n| reason given by solve_bistrip (a load may name several routes) | loads |\n|---|---|")
    for reason, count in collections.Counter(x for r in failed for x in r["reasons"]).most_common():
        print(f"| {reason} | {count} |")
    print("\n| continuation from mode 2's solution | loads | load fraction reached (median) |\n|---|---|---|")
    by_stop = collections.defaultdict(list)
    for r in failed:
        by_stop[r["from_anchor"]["stop"]].append(r["from_anchor"]["load_fraction"])
    for stop, fractions in sorted(by_stop.items()):
        print(f"| {stop} | {len(fractions)} | {np.median(fractions):.3f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
