"""``symfold path``: load–shortening paths of the degenerate origami beyond buckling (Sec. 3.2, Fig. 5a)."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.atomic import write_atomically
from symfold.cli.options import check_png

NAME = "path"
ORDER = 40
HELP = "trace the load-shortening path P(dy) of a buckling mode by pseudo-arclength continuation"
DESCRIPTION = """\
Trace the load P against the end shortening dy of the two-arc origami far beyond the small-
deformation limit: the finite-shortening energy-minimisation NLP of `symfold buckle` (no small-
deformation simplification) is continued in dy by pseudo-arclength continuation, each step
warm-started (primal and dual) from the predicted point; Newton's method on the KKT system takes over
near limit points of dy and on unstable branches. Shortening is in units of 1/kg, the load is the
coefficient c of P = c pi D omega kg^2 (the multiplier of the shortening constraint, checked against
the finite difference of the energy along the path).

Each point is classified stable or unstable by the inertia of the reduced Hessian (within the mode's
own configuration space), limit points and bifurcations are detected along the path, and the folded
origami is rebuilt on the crease at each point to check its admissible domain (generators crossing
inside a strip, kappa < |kg|); the first failing step is reported.

--unload traces the path back from --max-shortening; --plot writes the path as a PNG with the
critical loads of `symfold buckle` marked; --json prints every point (shortening, load_coefficient,
energy, stable, the crease shape) with the detected bifurcations and limit points.
"""


def add_arguments(parser):
    parser.add_argument("--mode", default="overlaid", choices=("overlaid", "symmetric"),
                        help="the buckling mode (default overlaid)")
    parser.add_argument("--max-shortening", type=float, default=0.5,
                        help="largest end shortening dy, units 1/kg (default 0.5)")
    parser.add_argument("--steps", type=int, default=100,
                        help="continuation steps up to --max-shortening (default 100)")
    parser.add_argument("--unload", action="store_true", help="also trace the path back (unloading)")
    parser.add_argument("--arc-angle", type=float, default=180.0,
                        help="arc angle of the reference arcs, degrees (default 180)")
    parser.add_argument("--nodes", type=int, default=None,
                        help="collocation mesh intervals (default 12; c converges at order 6)")
    parser.add_argument("--corrector", default="ipopt", choices=("ipopt", "newton"),
                        help="ipopt (warm-started, default) or newton (pseudo-arclength Newton)")
    parser.add_argument("--panel-width", type=float, default=None,
                        help="strip width omega kg for the fold check (default 1/3)")
    parser.add_argument("--no-geometry", action="store_true",
                        help="skip the fold and admissible-domain check along the path")
    parser.add_argument("--plot", type=Path, default=None, help="write the load-shortening path to this PNG")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args) -> int:
    from symfold.mechanics import path as path_module
    from symfold.mechanics.buckling import critical_loads
    from symfold.mechanics.plots import plot_paths
    from symfold.results import jsonable

    check_png(args.plot, "--plot")
    options = {}
    if args.nodes is not None:
        options["nodes"] = args.nodes
    if args.panel_width is not None:
        options["panel_width"] = args.panel_width
    result = path_module.trace_path(args.mode, args.max_shortening, args.steps, arc_angle_deg=args.arc_angle,
                                    unload=args.unload, corrector=args.corrector, geometry=not args.no_geometry,
                                    show_progress=not args.quiet, **options)
    if args.plot is not None:
        marks = critical_loads([args.mode], args.arc_angle)
        write_atomically(args.plot, lambda target: plot_paths([result], target, marks))
    if args.json:
        print(json.dumps(jsonable(result.to_dict()), indent=2))
        return 0
    print(f"{result.mode} mode, arc angle {result.arc_angle_deg:g}°, {result.nodes} intervals: "
          f"{len(result.points) - 1} steps to δy = {result.points[-1].shortening:.4g}/κg")
    print(f"  c(δy → 0) = {result.critical_load_coefficient:.6f}   (energy slope: {result.energy_slope_at_zero:.6f})")
    print(f"  c(δy = {result.points[-1].shortening:.4g}) = {result.points[-1].load_coefficient:.6f}, "
          f"{'stable' if result.points[-1].stable else 'unstable'}")
    check = result.energy_check
    print(f"  multiplier load vs energy finite difference: max rel. difference {check['max_rel_difference']:.1e}")
    if result.unloading:
        diff = result.loading_unloading_difference
        print(f"  unloading: {len(result.unloading) - 1} steps, max |c_unload − c_load| on the stable path "
              f"{diff:.1e}" if diff is not None else "  unloading: no overlap with the stable loading path")
    along = result.limit_points + tuple(b for b in result.bifurcations
                                        if b["kind"] != "bifurcation_from_trivial_branch")
    for special in along:
        print(f"  {special['kind']} at δy = {special['parameter']:.5g}, c = {special['load']:.5g} "
              f"(Morse index {special['morse_index_before']} → {special['morse_index_after']})")
    if not along:
        print("  no limit point or bifurcation along the traced path (beyond the one from the flat state at δy = 0)")
    if not args.no_geometry:
        if result.first_inadmissible_step is None:
            print("  admissible domain: satisfied at every checked step")
        else:
            report = result.points[result.first_inadmissible_step].admissibility
            print(f"  admissible domain first fails at step {result.first_inadmissible_step} "
                  f"(δy = {result.first_inadmissible_shortening:.4g}): {_describe(report)}")
            away = result.first_inadmissible_step_away_from_ends
            print("  away from the end intervals (where κn → 0 and cot β is 0/0): "
                  + ("admissible at every checked step" if away is None else
                     f"first fails at step {away} (δy = {result.points[away].shortening:.4g})"))
    print(f"  {result.solver.iterations} solver iterations, {result.solver.wall_time_s:.2f} s")
    if args.plot is not None:
        print(f"  path written to {args.plot}")
    return 0


def _describe(report: dict) -> str:
    if "error" in report:
        return report["error"]
    parts = []
    for side, info in report.get("crossing", {}).items():
        if info["stations"]:
            parts.append(f"{side} generators cross inside the strip at {info['stations']} station(s) from "
                         f"s = {info['first_station']:.4g}")
    if report.get("min_curvature_excess", 0.0) < 0:
        parts.append(f"κ − |κg| = {report['min_curvature_excess']:.2e} < 0")
    return "; ".join(parts) or "see the JSON report"
