"""Bistrip work-precision: solve time against accuracy, collocation + IPOPT (and Newton) vs scipy solve_bvp.

``bench_bistrip.py`` compares the solvers at one setting each (the presets' meshes, solve_bvp at
tol 1e-8), where the two reach similar but not equal accuracy. This script compares them at equal
accuracy instead: collocation on a range of meshes (Gauss-Legendre degree 5 graded as the preset's
mesh, IPOPT tol 1e-10, so
the error is the discretisation's) and solve_bvp over a range of tolerances, each point's error being
max |dκ|, |dτ| over 401 uniform stations against collocation on a mesh 4 times finer than the
preset's, every solution evaluated by its own dense output (the collocation polynomial, which is
less accurate between the mesh points than at them, and solve_bvp's C1 cubic spline).
For every collocation point the solve_bvp time at the same error is interpolated (log-log) between
its two neighbouring tolerances; the ratio of the two times is "speed-up at equal accuracy".

Same initial guess (the preset's) for all; medians of ``--repeats`` warm runs; setup excluded.

    python benchmarks/bench_bistrip_precision.py [--modes 1,2,3,5] [--repeats 5] [--plot FILE] [--json FILE]
"""
from __future__ import annotations

import argparse
import json

import numpy as np
from bench_bistrip import timed  # this folder is on sys.path when the script is run

from symfold import bistrip
from symfold.errors import SymfoldError
from symfold.numerics.strategy import Collocation, SolverOptions

MESHES = {1: (6, 8, 10, 12, 16), 2: (6, 8, 10, 12, 16), 3: (12, 16, 20, 24, 32), 4: (12, 16, 24, 32),
          5: (16, 20, 24, 32, 40), 6: (16, 20, 24, 32, 40)}
TOLERANCES = (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10)


def error(result, reference, count=401):
    """max |dκ|, |dτ| over ``count`` uniform stations, each solution evaluated by its own dense output
    (collocation polynomial, solve_bvp's C1 spline): the error of the function a user gets."""
    stations = np.linspace(0.0, reference.s[-1], count)
    X, Y = reference.states_at(stations), result.states_at(stations)
    return float(max(np.max(np.abs(X[0] - Y[0])), np.max(np.abs(X[2] - Y[2]))))


def at_equal_error(target, points):
    """solve_bvp's time at error ``target`` by log-log interpolation of (error, time) points; None
    outside their range."""
    points = sorted(points)
    for (e0, t0), (e1, t1) in zip(points, points[1:]):
        if e0 <= target <= e1:
            if e1 == e0:
                return t0
            w = (np.log(target) - np.log(e0)) / (np.log(e1) - np.log(e0))
            return float(np.exp((1 - w) * np.log(t0) + w * np.log(t1)))
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--modes", default="1,2,3,5", help="comma-separated mode numbers")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--plot", default=None, help="write the work-precision diagram to this PNG")
    parser.add_argument("--json", default=None, help="write the measured points to this JSON file")
    args = parser.parse_args(argv)
    modes = [int(m) for m in args.modes.split(",")]
    out = {}
    for number in modes:
        preset = bistrip.MODES[number]
        common = dict(torsion_ends=preset.torsion_ends, parameters=preset.parameters, initial_guess=preset.guess)
        reference = bistrip.solve_bistrip(preset.applied_force,
                                          collocation=Collocation(intervals=4 * preset.nodes, degree=preset.degree,
                                                                  grading=preset.grading),
                                          solver=SolverOptions(method="auto"), build_strips=False, **common)
        rows = {"ipopt": [], "newton": [], "solve_bvp": []}
        for nodes in MESHES[number]:
            for method in ("ipopt", "newton"):
                def solve(nodes=nodes, method=method):
                    return bistrip.solve_bistrip(preset.applied_force,
                                                 collocation=Collocation(intervals=nodes, degree=preset.degree,
                                                                         grading=preset.grading),
                                                 solver=SolverOptions(method=method), build_strips=False, **common)
                try:
                    solve()  # warm: builds and caches the mesh's functions
                    t, _, result = timed(solve, args.repeats)
                    rows[method].append({"intervals": nodes, "error": error(result, reference), "time_s": t,
                                         "iterations": result.solver.iterations})
                except SymfoldError as failure:
                    rows[method].append({"intervals": nodes, "failed": str(failure)})
        for tol in TOLERANCES:
            def solve_scipy(tol=tol):
                return bistrip.solve_bistrip_scipy(preset.applied_force, intervals=max(40, preset.nodes), tol=tol,
                                                   **common)
            try:
                solve_scipy()
                t, _, result = timed(solve_scipy, args.repeats)
                rows["solve_bvp"].append({"tol": tol, "error": error(result, reference), "time_s": t,
                                          "mesh_points": result.solver.nodes})
            except SymfoldError as failure:
                rows["solve_bvp"].append({"tol": tol, "failed": str(failure)})
        bvp_points = [(r["error"], r["time_s"]) for r in rows["solve_bvp"] if "error" in r]
        print(f"mode {number} (reference: {4 * preset.nodes} intervals)")
        print("  solve_bvp: " + ", ".join(
            f"tol {r['tol']:.0e}: {r['error']:.1e} in {r['time_s'] * 1e3:.1f} ms" if "error" in r
            else f"tol {r['tol']:.0e}: failed" for r in rows["solve_bvp"]))
        for method in ("ipopt", "newton"):
            for r in rows[method]:
                if "error" not in r:
                    print(f"  {method:6s} {r['intervals']:>3} intervals: failed")
                    continue
                t_bvp = at_equal_error(r["error"], bvp_points)
                r["solve_bvp_time_at_equal_error_s"] = t_bvp
                r["speedup_at_equal_error"] = None if t_bvp is None else t_bvp / r["time_s"]
                ratio = "outside solve_bvp's range" if t_bvp is None else f"{t_bvp / r['time_s']:.1f}x"
                print(f"  {method:6s} {r['intervals']:>3} intervals: error {r['error']:.1e} in "
                      f"{r['time_s'] * 1e3:6.1f} ms ({r['iterations']} it.); solve_bvp at that error: {ratio}")
        out[number] = rows
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(out, handle, indent=2)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, len(modes), figsize=(4 * len(modes), 3.6), squeeze=False)
        for ax, number in zip(axes[0], modes):
            for method, style in (("ipopt", "o-"), ("newton", "s--"), ("solve_bvp", "^-")):
                pts = [(r["time_s"], r["error"]) for r in out[number][method] if "error" in r]
                if pts:
                    ax.loglog(*zip(*pts), style, label=method)
            ax.set_title(f"mode {number}")
            ax.set_xlabel("solve time (s)")
            ax.set_ylabel("max |dκ|, |dτ|")
            ax.grid(True, which="both", alpha=0.3)
        axes[0][0].legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")
    return out


if __name__ == "__main__":
    main()
