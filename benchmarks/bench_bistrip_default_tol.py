"""The bistrip's default tolerance: accuracy against time on seeded arbitrary loads.

Loads (seed 34): pinned and clamped ends under a load P or a shortening d, and the paper's ends under a force
N0, the default parameters (see ``random_loads``). For each load, ``solve_bistrip`` as a user calls it with
``tol`` in TOLERANCES (the mesh doubled from 8 intervals graded 0.5 until the field-error bound meets tol), and the
fixed meshes used before a default tolerance existed (40 uniform intervals for the paper's ends, 24 graded
0.5 for pinned and clamped ends). Columns: the mesh chosen, the bound ``field_error``, the true error (max
|Δκ|, |Δτ| over 8 stations per interval against the same solution refined to 4 times the intervals), and
the wall time of the call (warm: every mesh's functions built beforehand by a first pass, whose times,
setup included, are listed too; a configuration that fails in the first pass is not repeated).

    python benchmarks/bench_bistrip_default_tol.py [--loads 8] [--json FILE]
    python benchmarks/bench_bistrip_default_tol.py --paper [--json FILE]   # PAPER_LOADS, fixed mesh vs default
"""
from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from symfold import bistrip
from symfold.bistrip.accuracy import DEFAULT_TOL, sample_stations
from symfold.errors import SymfoldError
from symfold.numerics.strategy import Collocation, SolverOptions

TOLERANCES = (1e-4, 1e-6, 1e-8)
OLD_MESH = {"paper": {"nodes": 40, "grading": 0.0}, "pinned": {"nodes": 24, "grading": 0.5},
            "clamped": {"nodes": 24, "grading": 0.5}}


def random_loads(count: int, seed: int = 34) -> list[dict]:
    """``count`` solve_bistrip arguments: pinned/clamped load P in [-0.5, 1], shortening d in [0.2, 3], and
    the paper's force with |N1| <= 0.12, |N2|, |N3| <= 0.04 (torsion ends alternating)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        kind = k % 4
        if kind == 0:
            out.append({"ends": "pinned", "load": float(rng.uniform(-0.5, 1.0))})
        elif kind == 1:
            out.append({"ends": "clamped", "load": float(rng.uniform(-0.5, 1.0))})
        elif kind == 2:
            out.append({"ends": "pinned" if k % 8 == 2 else "clamped", "shortening": float(rng.uniform(0.2, 3.0))})
        else:
            force = (rng.uniform(-0.12, 0.12), rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04))
            out.append({"ends": "paper", "applied_force": tuple(float(v) for v in force),
                        "torsion_ends": "same" if k % 8 == 3 else "opposite"})
    return out


#: the paper's ends under loads the continuation reaches (the random draws above are refused at every mesh):
#: end layers there decide the mesh (``--paper`` runs these against the fixed mesh and the default only)
PAPER_LOADS = (((0.1, 0.01, -0.02), "same"), ((-0.1, 0.0, 0.02), "same"), ((-0.05, 0.02, 0.01), "opposite"),
               ((0.06, -0.015, 0.0), "same"), ((0.1, 0.01, 0.0), "same"))


def paper_loads() -> list[dict]:
    return [{"ends": "paper", "applied_force": force, "torsion_ends": ends} for force, ends in PAPER_LOADS]


def describe(case: dict) -> str:
    if case["ends"] == "paper":
        return f"paper {case['torsion_ends']}, N0 = (" + ", ".join(f"{v:+.3f}" for v in case["applied_force"]) + ")"
    control = "load" if "load" in case else "shortening"
    return f"{case['ends']}, {control} {case[control]:+.3f}"


def reference(result, factor: int = 4):
    """The same problem on ``factor`` times the intervals, by Newton refinements from the result."""
    current = result
    while current.solver.nodes < factor * result.solver.nodes:
        current = bistrip.solve_bistrip(
            None if result.ends != "paper" else result.applied_force, result.torsion_ends, result.parameters,
            collocation=Collocation(intervals=2 * current.solver.nodes, grading=result.solver.extra["grading"],
                                    degree=result.solver.extra["degree"]),
            solver=SolverOptions(method="newton", estimate_error=False),
            initial_guess=current, build_strips=False, continuation="never",
            ends=result.ends, **({} if result.ends == "paper" else
                                 {result.control: result.load if result.control == "load" else result.shortening}))
    return current


def true_error(result, fine) -> float:
    stations = sample_stations(result)
    a, b = result.states_at(stations), fine.states_at(stations)
    return float(max(np.max(np.abs(a[0] - b[0])), np.max(np.abs(a[2] - b[2]))))


def configurations_for(case, tolerances=TOLERANCES):
    yield "fixed (before)", {"collocation": Collocation.of(OLD_MESH[case["ends"]])}
    for tol in tolerances:  # the default mesh: doubled from 8 intervals, graded 0.5
        yield f"tol {tol:g}", {"solver": SolverOptions(tol=tol)}


def run_case(case, options):
    begin = time.perf_counter()
    try:
        result = bistrip.solve_bistrip(build_strips=False, **case, **options)
    except SymfoldError as failure:
        return {"failed": f"{type(failure).__name__}: {getattr(failure, 'status', '')}",
                "time_s": time.perf_counter() - begin}
    wall = time.perf_counter() - begin
    accuracy = result.report.get("accuracy", {})
    fine = reference(result) if 4 * result.solver.nodes <= 640 else None  # the mesh limit
    return {"intervals": result.solver.nodes, "field_error": result.field_error, "met": accuracy.get("met"),
            "true_error": float("nan") if fine is None else true_error(result, fine), "time_s": wall}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loads", type=int, default=8)
    parser.add_argument("--json", default=None)
    parser.add_argument("--paper", action="store_true", help="the PAPER_LOADS, fixed mesh against the default")
    args = parser.parse_args(argv)
    cases = paper_loads() if args.paper else random_loads(args.loads)
    tolerances = (DEFAULT_TOL,) if args.paper else TOLERANCES

    def configurations(case):
        return configurations_for(case, tolerances)

    setup, first = {}, {}
    for k, case in enumerate(cases):  # first pass: builds every mesh's functions (the setup, cached per process)
        for name, options in configurations(case):
            first[k, name] = run_case(case, options)
            setup[name] = setup.get(name, 0.0) + first[k, name]["time_s"]
        print("first pass:", describe(case), {name: round(first[k, name]["time_s"], 2) for name, _ in
                                              configurations(case)}, flush=True)
    rows = []
    for k, case in enumerate(cases):  # second pass, warm; a configuration that failed is not repeated
        row = {"load": describe(case)}
        for name, options in configurations(case):
            row[name] = first[k, name] if "failed" in first[k, name] else run_case(case, options)
            row[name]["first_pass_time_s"] = first[k, name]["time_s"]
        rows.append(row)
        print(row["load"], {k: (v.get("intervals"), v.get("field_error"), round(v["time_s"], 3))
                            for k, v in row.items() if k != "load"}, flush=True)
    names = [name for name, _ in configurations(cases[0])]
    print(f"\nwarm wall time (s), chosen mesh, field_error, true error; default tol = {DEFAULT_TOL:g}")
    print("| load | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for row in rows:
        cells = []
        for name in names:
            cell = row[name]
            cells.append(cell["failed"] if "failed" in cell else
                         f"{cell['intervals']}: {cell['field_error']:.1e} / {cell['true_error']:.1e}, "
                         f"{cell['time_s']:.2f} s")
        print(f"| {row['load']} | " + " | ".join(cells) + " |")
    print("\nsummary over the loads solved by every configuration")
    solved = [row for row in rows if all("failed" not in row[name] for name in names)]
    print("| configuration | loads meeting 1e-6 (true error) | median time (s) | max time (s) | ratio to fixed |")
    print("|---|---|---|---|---|")
    base = statistics.median(row[names[0]]["time_s"] for row in solved) if solved else float("nan")
    for name in names:
        times = [row[name]["time_s"] for row in solved]
        within = sum(row[name]["true_error"] <= DEFAULT_TOL for row in solved)
        median = statistics.median(times) if times else float("nan")
        print(f"| {name} | {within} / {len(solved)} | {median:.3f} | {max(times, default=float('nan')):.3f} | "
              f"{median / base:.2f} |")
    print(f"\nloads failing in some configuration: {len(rows) - len(solved)} of {len(rows)}")
    print("first pass (setup included), total s per configuration: "
          + ", ".join(f"{k} {v:.1f}" for k, v in setup.items()))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"rows": rows, "setup_s": setup, "default_tol": DEFAULT_TOL}, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
