"""``symfold path``: load–shortening paths of the degenerate origami beyond buckling (Sec. 3.2, Fig. 5a)."""
from __future__ import annotations

import json
import math
from pathlib import Path

from symfold.atomic import write_atomically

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
    parser.add_argument("--mode", default="overlaid", help="overlaid | symmetric (default overlaid)")
    parser.add_argument("--max-shortening", type=float, default=0.5,
                        help="largest end shortening dy, units 1/kg (default 0.5)")
    parser.add_argument("--steps", type=int, default=100, help="continuation steps up to --max-shortening (default 100)")
    parser.add_argument("--unload", action="store_true", help="also trace the path back (unloading)")
    parser.add_argument("--arc-angle", type=float, default=180.0, help="arc angle of the reference arcs, degrees (default 180)")
    parser.add_argument("--nodes", type=int, default=None, help="collocation mesh intervals (default 12; c converges at order 6)")
    parser.add_argument("--corrector", default="ipopt", help="ipopt (warm-started, default) | newton (pseudo-arclength Newton)")
    parser.add_argument("--panel-width", type=float, default=None, help="strip width omega kg for the fold check (default 1/3)")
    parser.add_argument("--no-geometry", action="store_true", help="skip the fold and admissible-domain check along the path")
    parser.add_argument("--plot", type=Path, default=None, help="write the load-shortening path to this PNG")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")




def buckling_loads(modes, arc_angle_deg, nodes=None) -> dict:
    """The critical loads of `symfold buckle` for the plot marks (missing if it fails)."""
    from symfold import buckling

    out = {}
    options = {} if nodes is None else {"nodes": nodes}
    for mode in modes:
        try:
            out[mode] = float(buckling.critical_load(mode, arc_angle_deg, **options).load_coefficient)
        except Exception:  # a mark on a plot must not sink the path  # noqa: BLE001
            continue
    return out


def summary(path) -> dict:
    """The JSON of a path: every point with its crease, plus special points and checks."""
    from symfold.results import jsonable

    def point(p):
        return {"shortening": p.shortening, "load_coefficient": p.load_coefficient, "energy": p.energy,
                "stable": p.stable, "morse_index": p.morse_index, "iterations": p.iterations,
                "corrector": p.corrector, "admissible": p.admissible, "admissibility": p.admissibility,
                "crease": p.crease}

    return jsonable({
        "mode": path.mode, "arc_angle_deg": path.arc_angle_deg, "nodes": path.nodes,
        "points": [point(p) for p in path.points],
        "unloading": [point(p) for p in path.unloading],
        "bifurcations": list(path.bifurcations), "limit_points": list(path.limit_points),
        "critical_load_coefficient": path.critical_load_coefficient,
        "energy_slope_at_zero": path.energy_slope_at_zero,
        "energy_check": path.energy_check,
        "loading_unloading_difference": path.loading_unloading_difference,
        "first_inadmissible_step": path.first_inadmissible_step,
        "first_inadmissible_shortening": path.first_inadmissible_shortening,
        "first_inadmissible_step_away_from_ends": path.first_inadmissible_step_away_from_ends,
        "solver": path.solver,
    })


def run(args) -> int:
    from symfold import path as path_module
    from symfold.errors import SpecError

    if args.mode not in path_module.PATH_MODES:
        raise SpecError("--mode", f"must be one of {', '.join(path_module.PATH_MODES)}, got {args.mode!r}")
    if args.corrector not in ("ipopt", "newton"):
        raise SpecError("--corrector", f"must be ipopt or newton, got {args.corrector!r}")
    if not (math.isfinite(args.max_shortening) and args.max_shortening > 0):
        raise SpecError("--max-shortening", f"must be a positive number (units 1/kg), got {args.max_shortening!r}")
    if not (2 <= args.steps <= 100000):
        raise SpecError("--steps", f"must be an integer from 2 to 100000, got {args.steps!r}")
    if args.plot is not None and args.plot.suffix.lower() != ".png":
        raise SpecError("--plot", f"must name a .png file, got {str(args.plot)!r}")
    options = {}
    if args.nodes is not None:
        options["nodes"] = args.nodes
    if args.panel_width is not None:
        options["panel_width"] = args.panel_width
    try:
        result = path_module.trace_path(args.mode, args.max_shortening, args.steps, arc_angle_deg=args.arc_angle,
                                        unload=args.unload, corrector=args.corrector, geometry=not args.no_geometry,
                                        show_progress=not args.quiet, **options)
    except SpecError as error:
        raise SpecError(f"--{error.field.replace('_', '-')}", str(error).split(": ", 1)[-1]) from None
    if args.plot is not None:
        marks = buckling_loads([args.mode], args.arc_angle)
        write_atomically(args.plot, lambda target: path_module.plot_paths([result], target, marks))
    if args.json:
        print(json.dumps(summary(result), indent=2))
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


# ---------------------------------------------------------------------- reproduction
def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """The load–shortening paths of both modes, loading and unloading (Fig. 5a analog)."""
    from symfold import path as path_module

    outdir = Path(outdir)
    folder = outdir / "path"
    folder.mkdir(parents=True, exist_ok=True)
    max_shortening, steps = 0.5, 50
    paths = {}
    for mode in path_module.PATH_MODES:
        paths[mode] = path_module.trace_path(mode, max_shortening, steps, unload=True, geometry=True,
                                             geometry_every=5, show_progress=show_progress)
    marks = buckling_loads(path_module.PATH_MODES, 180.0, nodes=24)
    write_atomically(folder / "load_shortening.png",
                      lambda target: path_module.plot_paths(list(paths.values()), target, marks))
    data = {mode: summary(p) for mode, p in paths.items()}
    write_atomically(folder / "path.json", lambda target: target.write_text(json.dumps(data) + "\n"))

    lines = [f"Load–shortening paths P = c π D ω κg² against δy (units 1/κg) of the semicircular two-arc origami, "
             f"traced by pseudo-arclength continuation of the finite-shortening NLP ({paths['overlaid'].nodes} "
             f"intervals of degree 3), {steps} steps to δy = {max_shortening}, loading and unloading. "
             "The paper's Fig. 5a shows finite-element curves only (no printed values), so the comparison is with "
             "the critical loads of the buckling section.", "",
             "| mode | c(δy→0) from the path | `symfold buckle` | c at δy = 0.25 | c at δy = 0.5 | stable | "
             "energy check | load/unload | first inadmissible δy (all / away from ends) |",
             "|---|---|---|---|---|---|---|---|---|"]
    import numpy as np

    for mode, p in paths.items():
        d, c = p.shortening, p.load_coefficient
        buckle = marks.get(mode)
        first = "none" if p.first_inadmissible_shortening is None else f"{p.first_inadmissible_shortening:.3g}"
        away = p.first_inadmissible_step_away_from_ends
        first += " / " + ("none" if away is None else f"{p.points[away].shortening:.3g}")
        lines.append(f"| {mode} | {p.critical_load_coefficient:.6f} | "
                     f"{'n/a' if buckle is None else f'{buckle:.6f}'} | {np.interp(0.25, d, c):.5f} | {c[-1]:.5f} | "
                     f"{'all' if np.all(p.stable) else f'{int(np.sum(p.stable))}/{len(p.stable)}'} | "
                     f"{p.energy_check['max_rel_difference']:.1e} | "
                     f"{'n/a' if p.loading_unloading_difference is None else f'{p.loading_unloading_difference:.1e}'} "
                     f"| {first} |")
    specials = [f"{mode}: {s['kind']} at δy = {s['parameter']:.4g}" for mode, p in paths.items()
                for s in p.limit_points + p.bifurcations if s["kind"] != "bifurcation_from_trivial_branch"]
    lines += ["", "Energy check: largest relative difference between ΔE/Δδy along the path and the multiplier load "
              "(the O(Δδy²) truncation of the finite difference). Load/unload: largest |c_unload − c_load| on the "
              "stable loading path.",
              "Special points on the traced paths: " + ("; ".join(specials) if specials else "none (no limit point "
              "of δy or of the load, no change of stability within either mode)") + ".",
              "Stability is within each mode's own configuration space (the symmetric mode's NLP keeps τ ≡ 0).",
              "Admissible domain (ω κg = 1/3): the fold of the overlaid mode shows generators crossing inside the "
              "strips only in the first and last mesh interval, where κn → 0 at the pinned ends and the generator "
              "field cot β is 0/0; those crossings change with the mesh (not converged) and are reported separately. "
              "Where the check is made (every 5th step, refined before the first failure) the crease never has "
              "κ < |κg|.",
              "", "Figure: `path/load_shortening.png`; data `path/path.json`."]
    return {"title": "Load–shortening paths beyond buckling (Section 3.2, Fig. 5a)", "markdown": "\n".join(lines),
            "files": ["path/load_shortening.png", "path/path.json"],
            "critical_load_coefficients": {m: p.critical_load_coefficient for m, p in paths.items()},
            "buckle_load_coefficients": marks}
