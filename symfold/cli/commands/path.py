"""``symfold path``: load–shortening paths of the degenerate origami beyond buckling (Sec. 3.2, Fig. 5a)."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.atomic import write_atomically
from symfold.cli.options import arc_angle_option, check_html, check_png, output_path

NAME = "path"
ORDER = 40
#: library fields named by another option than their destination's last spelling (--nodes, the old name)
OPTION_FIELDS = {"nodes": "--intervals", "intervals": "--intervals", "method": "--corrector"}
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
(tolerance_met false in the JSON, "ABOVE the tolerance" in the text). --intervals N fixes the mesh.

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
    parser.add_argument("--intervals", "--nodes", dest="nodes", metavar="N", type=int, default=None,
                        help="fix the collocation mesh intervals, 4 to 96 (at 96 a 4-step path takes about 30 s "
                             "of one core and 0.4 GB, more with more --steps; default: adaptive from 20) "
                             "(--nodes: its old name, deprecated, removed in the next release)")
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
    from symfold.mechanics.path_summary import summary
    from symfold.mechanics.plots import plot_paths
    from symfold.numerics.strategy import Collocation, SolverOptions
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
                                    curve=args.curve, collocation=Collocation(intervals=args.nodes),
                                    solver=SolverOptions(tol=args.tol, method=args.corrector), unload=args.unload,
                                    geometry=not args.no_geometry,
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
