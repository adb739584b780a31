"""``symfold design``: the crease curve whose buckling load meets a goal (inverse design, docs/design.md)."""
from __future__ import annotations

import sys
from pathlib import Path

from symfold.atomic import check_output, write_atomically

NAME = "design"
ORDER = 32
HELP = ("inverse design: the crease curve whose buckling load coefficient meets a target, or is largest/smallest; "
        "or the folded crease through given 3D points")
DESCRIPTION = """\
Design the reference curve of a degenerate curved-crease origami for its Euler buckling load.
GOAL.toml (docs/design.md; examples/design_*.toml) names

  [design]      the family: "arc" (the arc angle, with bounds) or "bezier" (kg(s) a Bernstein polynomial
                of `coefficients` coefficients on `length`, bounded by curvature_min/curvature_max, which
                also excludes inflections, and the total turning: turning_deg or turning_min/max_deg);
  [goal]        mode (overlaid, symmetric, circular) and target = c, or objective = "max" / "min";
                shortening = dy (length unit): the load on the mode's path at that end shortening
                (symfold path) instead of the critical load; tol (default 1e-6) of the loads;
  [[constraint]] mode and min / max of another mode's load coefficient (e.g. symmetric c >= 0.9).

The outer problem is solved by SLSQP over the coefficients with exact gradients of the loads from the
buckling NLP's parametric sensitivity (one KKT solve per shortening); every inner IPOPT solve starts
from the previous iterate's crease. A target is met as the design nearest the start.

Writes into --out: design.toml (the curve, for symfold buckle --curve and symfold path --curve),
design.json (the report), history.png (convergence) and curvature.png (kg(s)). The design's loads are
re-solved forward from design.toml with their error bars; --json prints the goal, the mode, that
achieved value and its load_coefficient_error, the optimality evidence (KKT residual, active bounds)
and the cost (outer iterations, inner solves, time). A goal that cannot be met (out of the family's
reach, contradictory constraints, no admissible member) exits 2 naming the field, with the best point
found; nothing is written then.
Example: symfold design examples/design_target_arc.toml --out design/

A goal with a [shape] table (objective (c), examples/design_shape.toml) designs instead the folded
crease through given 3D points: [design] family = "frenet" with κ(s), τ(s) Bernstein polynomials
(curvature_coefficients, torsion_coefficients, curvature_start, curvature_min > 0: no inflection) and
the interfaces [design.left]/[design.right] as arcs of geodesic curvature kg (key geodesic_curvature, bounds
geodesic_curvature_min/max; every κ coefficient stays >= |kg| + curvature_margin, so all four configurations
exist); [shape] points (or
file), optional configuration (a branch name), tol (RMS distance), steps (RK4 steps between points).
The start frame is fixed (r(0) = 0, (t, n, b) = (e1, e2, e3), as symfold fold builds a crease); IPOPT
minimises the least-squares distance with exact derivatives (CasADi). Writes fold.toml (a spec for
symfold fold), design.json and shape.png; the distance is re-measured on the crease that symfold fold
builds from fold.toml. Points too few for the family's coefficients, or out of reach of every
admissible crease, exit 2 naming shape.points.
Example: symfold design examples/design_shape.toml --out shape/
"""


def add_arguments(parser):
    parser.add_argument("goal", type=Path, help="GOAL.toml (docs/design.md)")
    parser.add_argument("--out", type=Path, default=None, help="output folder (created if missing)")


def _summary(result) -> dict:
    keys = ("goal", "mode", "shortening", "objective", "target", "achieved", "load_coefficient_error", "converged",
            "design_mesh_value", "coefficients", "turning_deg", "length", "length_unit", "load", "constraints",
            "optimality",
            "outer_iterations", "inner_solves", "inner_iterations", "evaluations", "rounds", "wall_time_s")
    out = {key: getattr(result, key) for key in keys}
    out["history"] = result.history
    return out


def run(args) -> int:
    from symfold.inverse.optimise import design
    from symfold.inverse.plots import plot_curvature, plot_history
    from symfold.inverse.shape import is_shape_goal
    from symfold.results import to_json

    if args.out is not None:
        check_output(args.out, "--out", folder=True)  # before any work
    say = None if args.json else (lambda text: print(text, file=sys.stderr, flush=True))
    if is_shape_goal(args.goal):
        return _run_shape(args, say)
    result = design(args.goal, progress=say)
    files = []
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        summary = _summary(result)
        for name, writer in (("design.toml", lambda p: p.write_text(result.curve_toml)),
                             ("design.json", lambda p: p.write_text(to_json(summary) + "\n"))):
            files.append(str(write_atomically(args.out / name, writer, "--out")))
        plot_history(result, args.out / "history.png")
        plot_curvature(result, args.out / "curvature.png")
        files += [str(args.out / "history.png"), str(args.out / "curvature.png")]
    if args.json:
        summary = _summary(result)
        summary["files"] = files
        print(to_json(summary))
        return 0
    bar = result.load_coefficient_error
    goal = f"target {result.target:g}" if result.target is not None else result.objective
    if result.shortening is not None:
        goal += f", the path's load at shortening {result.shortening:g} {result.length_unit}"
    print(f"{result.mode} mode, {goal}: c = {result.achieved:.9g} ± {bar:.1e} (re-solved forward from the "
          f"design's curve; {result.design_mesh_value:.9g} on the design mesh)")
    unit = result.length_unit
    print(f"  κg coefficients {', '.join(f'{a:.6g}' for a in result.coefficients)} per {unit}, length "
          f"{result.length:g} {unit}, turning {result.turning_deg:.6g}°; P/(D ω) = {result.load:.6g} per {unit}²")
    for c in result.constraints:
        print(f"  {c['where']}: {c['mode']} c = {c['achieved']:.7g} ± {c['load_coefficient_error']:.1e} "
              f"(min {c['min']}, max {c['max']}): {'met' if c['met'] else 'NOT met'}")
    if not result.converged:
        print(f"  NOTE: the outer solver did not report convergence ({result.rounds[-1]['status']}); see the KKT "
              "residual")
    opt = result.optimality
    print(f"  KKT residual {opt['kkt_residual']:.1e}, active: {', '.join(opt['active']) or 'none'}")
    print(f"  {result.outer_iterations} outer iterations, {result.inner_solves} inner solves "
          f"({result.inner_iterations} IPOPT iterations), {result.wall_time_s:.1f} s")
    if files:
        print(f"  wrote {', '.join(Path(f).name for f in files)} into {args.out}")
    return 0


_SHAPE_KEYS = ("goal", "objective", "residual_rms", "residual_max", "design_mesh_residual_rms", "mesh_error",
               "observed_order", "tol", "curvature_coefficients", "torsion_coefficients", "left_curvature",
               "right_curvature", "arclengths", "configuration", "active", "status", "converged", "iterations",
               "length", "length_unit", "wall_time_s")


def _run_shape(args, say) -> int:
    """Objective (c): the crease through the goal's points, written as a fold spec."""
    from symfold.inverse.plots import plot_shape
    from symfold.inverse.shape import design_shape
    from symfold.results import to_json

    result = design_shape(args.goal, progress=say)
    summary = {key: getattr(result, key) for key in _SHAPE_KEYS}
    files = []
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        for name, writer in (("fold.toml", lambda p: p.write_text(result.spec_toml)),
                             ("design.json", lambda p: p.write_text(to_json(summary) + "\n"))):
            files.append(str(write_atomically(args.out / name, writer, "--out")))
        plot_shape(result, args.out / "shape.png")
        files.append(str(args.out / "shape.png"))
    if args.json:
        print(to_json({**summary, "files": files}))
        return 0
    unit = result.length_unit
    print(f"shape: RMS distance {result.residual_rms:.3g} {unit} (max {result.residual_max:.3g}; re-measured on the "
          f"crease symfold fold builds from the spec; tol {result.tol:g}), design mesh error {result.mesh_error:.1e}")
    print(f"  κ coefficients {', '.join(f'{a:.6g}' for a in result.curvature_coefficients)}, τ "
          f"{', '.join(f'{a:.6g}' for a in result.torsion_coefficients)} per {unit}; interfaces κg "
          f"{result.left_curvature:.6g} (left), {result.right_curvature:.6g} (right)")
    print(f"  IPOPT {result.status}, {result.iterations} iterations, {result.wall_time_s:.1f} s; active: "
          f"{', '.join(result.active) or 'none'}")
    if files:
        print(f"  wrote {', '.join(Path(f).name for f in files)} into {args.out}")
    return 0
