"""``symfold path``: load–shortening paths of the degenerate origami beyond buckling (Sec. 3.2, Fig. 5a)."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.atomic import write_atomically
from symfold.cli.options import arc_angle_option, check_html, check_png, output_path

NAME = "path"
ORDER = 40
HELP = "trace the load-shortening path P(dy) of a buckling mode by pseudo-arclength continuation"
DESCRIPTION = """\
Trace the load P against the end shortening dy of the degenerate origami (the paper's two arcs, or
any reference curve with --curve CURVE.toml, as for `symfold buckle`) far beyond the small-
deformation limit: the finite-shortening energy-minimisation NLP of `symfold buckle` (no small-
deformation simplification) is continued in dy by pseudo-arclength continuation, each step
warm-started (primal and dual) from the predicted point; Newton's method on the KKT system takes over
near limit points of dy and on unstable branches. Shortening is in the curve's length unit (1/kg
for the arcs), the load is the coefficient c of P = c pi D omega kg^2 (kg the mean geodesic curvature
of a general curve) and P/(D omega); it is the multiplier of the shortening constraint, checked
against the finite difference of the energy along the path.

Steps: the loading branch lands exactly on dy = k * max/steps, k = 1..steps, and adds a few points
close to dy = 0 (kind "near_buckling" in the JSON) from which the critical load is extrapolated.

Accuracy: every point's load has an error bound (the same problem on the mesh of half the intervals
at that shortening, and the corrector's remaining error); the mesh doubles from 20 intervals until
every bound is below --tol (default 1e-6), at most to 96 intervals (20, 40, 80, 96; at 96 a 4-step
path takes about 30 s of one core): a tolerance not met there is reported as not met
(tolerance_met false in the JSON, "ABOVE the tolerance" in the text). --nodes N fixes the mesh.

Each point is classified stable or unstable by the inertia of the reduced Hessian (within the mode's
own configuration space), limit points and bifurcations are detected along the path, and the folded
origami is rebuilt on the crease at each point to check its admissible domain (generators crossing
inside a strip, kappa < |kg|).

--unload traces the path back from --max-shortening; --plot writes the path as a PNG with the
critical loads of `symfold buckle` marked; --json prints every point (shortening, load_coefficient,
load_coefficient_error, energy, stable, kind, the crease shape) with bifurcations and limit points.

--width W: the finite-width energy of flanks of width W (docs/buckling.md, "Finite width"; arcs: a multiple
of the radius, --curve: its length unit); default 0, the narrow (Sadowsky) limit. Both modes: the overlaid
mode's NLP keeps its end rulings apart by inequality rows, which are continued by active sets (the rows at
their bound found at the start, every point checked against the full problem, a change of the set located
and reported); its bounds add the crossing guard's part, as `symfold buckle --width`'s do. The fold check
then uses the strip's own width (--panel-width must be left out or equal W kg) and the flank's own
admissibility (rulings meeting inside the flank or missing its far edge). The JSON gains width, energy and,
for the overlaid mode, active_set.
"""


def add_arguments(parser):
    parser.add_argument("--mode", default="overlaid", choices=("overlaid", "symmetric"),
                        help="the buckling mode (default overlaid)")
    parser.add_argument("--max-shortening", type=float, default=None,
                        help="largest end shortening dy, curve length unit (default a quarter of the chord: "
                             "0.5/kg for the semicircle)")
    parser.add_argument("--steps", type=int, default=100,
                        help="uniform continuation steps up to --max-shortening (default 100)")
    parser.add_argument("--unload", action="store_true", help="also trace the path back (unloading)")
    parser.add_argument("--arc-angle", type=float, default=None,
                        help="arc angle of the reference arcs, degrees (default 180)")
    parser.add_argument("--curve", type=Path, default=None,
                        help="CURVE.toml: any reference curve instead of the two arcs (docs/buckling.md)")
    parser.add_argument("--tol", type=float, default=None,
                        help="tolerance on the load coefficient at every point (default 1e-6)")
    parser.add_argument("--nodes", type=int, default=None,
                        help="fix the collocation mesh intervals, 4 to 96 (at 96 a 4-step path takes about 30 s "
                             "of one core and 0.4 GB, more with more --steps; default: adaptive from 20)")
    parser.add_argument("--corrector", default="ipopt", choices=("ipopt", "newton"),
                        help="ipopt (warm-started, default) or newton (pseudo-arclength Newton)")
    parser.add_argument("--width", type=float, default=0.0,
                        help="strip width W of the finite-width energy (arcs: a multiple of the radius; default 0, "
                             "the narrow limit)")
    parser.add_argument("--panel-width", type=float, default=None,
                        help="strip width omega kg for the fold check (default 1/3; with --width, W kg)")
    parser.add_argument("--no-geometry", action="store_true",
                        help="skip the fold and admissible-domain check along the path")
    parser.add_argument("--plot", type=output_path, default=None, help="write the load-shortening path to this PNG")
    parser.add_argument("--html", type=output_path, default=None,
                        help="write an interactive page here: c against dy, the crease at the point under the pointer "
                             "(self-contained; needs plotly)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args) -> int:
    from symfold.mechanics import path as path_module
    from symfold.mechanics.buckling import critical_load, critical_loads
    from symfold.mechanics.plots import plot_paths
    from symfold.results import jsonable

    check_png(args.plot, "--plot")
    args.arc_angle = arc_angle_option(args)
    check_html(args.html)
    if args.html is not None:
        from symfold import view

        view.require("--html")
    options = {}
    if args.panel_width is not None:
        options["panel_width"] = args.panel_width
    if args.width:
        options["width"] = args.width
    result = path_module.trace_path(args.mode, args.max_shortening, args.steps, arc_angle_deg=args.arc_angle,
                                    curve=args.curve, tol=args.tol, nodes=args.nodes, unload=args.unload,
                                    corrector=args.corrector, geometry=not args.no_geometry,
                                    show_progress=not args.quiet, **options)
    if args.plot is not None:
        marks = critical_loads([args.mode], args.arc_angle, curve=args.curve) if not args.width else \
            {args.mode: critical_load(args.mode, args.arc_angle, curve=args.curve, width=args.width).load_coefficient}
        write_atomically(args.plot, lambda target: plot_paths([result], target, marks))
    if args.html is not None:
        view.write_page(args.html, view.path_page(result, f"symfold path --mode {args.mode}"))
    if args.json:
        print(json.dumps(jsonable(result.to_dict()), indent=2))
        return 0
    for line in summary(result, geometry=not args.no_geometry):
        print(line)
    if args.plot is not None:
        print(f"  path written to {args.plot}")
    if args.html is not None:
        print(f"  interactive page written to {args.html}")
    return 0


def summary(result, geometry: bool = True) -> list:
    """The text report of a LoadPath."""
    unit = result.curve["length_unit"]
    near = sum(p.kind == "near_buckling" for p in result.points)
    last = result.points[-1]
    where = f"arc angle {result.arc_angle_deg:g}°" if result.curve["is_arc"] else \
        f"curve {result.curve['title'] or result.curve['source']}"
    bound = result.max_load_coefficient_error
    strip = f", finite-width flanks W = {result.width:g}" if result.width else ""
    lines = [f"{result.mode} mode, {where}{strip}, {result.nodes} intervals: {result.steps} steps of Δδy = "
             f"{last.shortening / result.steps:.4g} to δy = {last.shortening:.4g} ({unit}), plus {near} points "
             f"near δy → 0 for the buckling limit",
             f"  c(δy → 0) = {result.critical_load_coefficient:.7f}"
             + (f" ± {result.critical_load_coefficient_error:.1e}" if result.critical_load_coefficient_error else "")
             + f"   (energy slope: {result.energy_slope_at_zero:.7f})",
             f"  c(δy = {last.shortening:.4g}) = {last.load_coefficient:.7f}, "
             f"{'stable' if last.stable else 'unstable'}"]
    if bound is not None:
        status = "within" if result.tolerance_met else "ABOVE"
        meshes = ", ".join(str(m["intervals"]) for m in result.mesh_study)
        lines.append(f"  largest error bound on c along the path {bound:.1e}, {status} the tolerance "
                     f"{result.tolerance:g} (meshes {meshes})")
    if result.active_set:
        active = result.active_set
        sets = active["active_sets"]
        guard = active.get("max_crossing_guard")
        lines.append(f"  inequality rows: {len(sets[0]['rows']) if sets else 0} of {active['inequality_rows']} active "
                     f"at the start, {len(active['switches'])} change(s) of the active set along the path"
                     + (f"; crossing guard part of the bound up to {guard:.1e}" if guard is not None else ""))
        if guard is not None and result.tolerance is not None and guard > result.tolerance:
            lines.append("  NOTE: the bound is above the tolerance by its crossing guard part: the load is an infimum "
                         "the end rulings approach, which a finer mesh does not change (docs/buckling.md, \"Finite "
                         "width\")")
    check = result.energy_check
    lines.append("  multiplier load vs energy finite difference: max rel. difference "
                 f"{check['max_rel_difference']:.1e}")
    if result.unloading:
        diff = result.loading_unloading_difference
        lines.append(f"  unloading: {len(result.unloading) - 1} steps, max |c_unload − c_load| on the stable path "
                     f"{diff:.1e}" if diff is not None else "  unloading: no overlap with the stable loading path")
    along = result.limit_points + tuple(b for b in result.bifurcations
                                        if b["kind"] != "bifurcation_from_trivial_branch")
    for special in along:
        lines.append(f"  {special['kind']} at δy = {special['parameter']:.5g}, c = {special['load']:.5g} "
                     f"(Morse index {special['morse_index_before']} → {special['morse_index_after']})")
    if not along:
        lines.append("  no limit point or bifurcation along the traced path (beyond the one from the flat state at "
                     "δy = 0)")
    if geometry:
        lines += _admissibility_lines(result)
    lines.append(f"  {result.solver.iterations} solver iterations, {result.solver.wall_time_s:.2f} s")
    return lines


def _admissibility_lines(result) -> list:
    """The fold check: first away from the pinned ends, then what happens in the end intervals (and why)."""
    away = result.first_inadmissible_step_away_from_ends
    first = result.first_inadmissible_step
    if result.width:  # the flank's own check at every station (the finite-width energy's rulings)
        return ["  admissible domain (the flank's rulings at every station, and κ ≥ |κg|): "
                + ("satisfied at every checked point" if first is None else
                   f"first fails at point {first} (δy = {result.points[first].shortening:.4g}): "
                   f"{_describe(result.points[first].admissibility)}")]
    lines = ["  admissible domain away from the pinned ends (all but the first and last mesh interval): "
             + ("satisfied at every checked point" if away is None else
                f"first fails at point {away} (δy = {result.points[away].shortening:.4g}): "
                f"{_describe(result.points[away].admissibility)}")]
    if first is not None and first != away:
        lines.append(f"  within the end intervals, where κn → 0 at the pinned ends and cot β is 0/0 (not mesh-"
                     f"converged, docs/path.md): generators cross from point {first} (δy = "
                     f"{result.first_inadmissible_shortening:.4g}): {_describe(result.points[first].admissibility)}")
    return lines


def _describe(report: dict) -> str:
    if "error" in report:
        return report["error"]
    parts = []
    strip = report.get("finite_width") or {}
    if strip.get("stations"):
        parts.append(f"the flank's rulings meet inside it or miss its far edge at {strip['stations']} station(s) from "
                     f"s = {strip['first_station']:.4g} (max crossing ratio {strip['max_crossing_ratio']:.4g}, min "
                     f"far-edge discriminant {strip['min_far_edge_discriminant']:.4g})")
    for side, info in (report.get("crossing") or {}).items():
        if info["stations"]:
            parts.append(f"{side} generators cross inside the strip at {info['stations']} station(s) from "
                         f"s = {info['first_station']:.4g}")
    if report.get("min_curvature_excess", 0.0) < 0:
        parts.append(f"κ − |κg| = {report['min_curvature_excess']:.2e} < 0")
    return "; ".join(parts) or "see the JSON report"
