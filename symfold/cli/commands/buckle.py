"""``symfold buckle``: the Euler buckling load of a degenerate curved-crease origami (Section 3.2)."""
from __future__ import annotations

from pathlib import Path

from symfold.cli.options import arc_angle_option, check_png, output_path

NAME = "buckle"
ORDER = 30
#: library fields named by another option than their destination's last spelling (--nodes, the old name)
OPTION_FIELDS = {"nodes": "--intervals", "intervals": "--intervals"}
HELP = "critical Euler buckling load of the degenerate origami (two arcs, or any curve), to a tolerance"
DESCRIPTION = """\
Critical load of the degenerate curved-crease origami: two mirror-image strips stitched along a curve
and compressed between the pinned ends of the crease. By default the strips are the paper's two arcs
(geodesic curvature kg, arc angle --arc-angle, the semicircle); --curve CURVE.toml takes any planar
curve of one-signed geodesic curvature ([curve] type = "arc", "sampled" points inline or from CSV,
or "geodesic_curvature" = kg(s) and length; docs/buckling.md). The crease's Sadowsky energy is minimised at a
prescribed small end shortening dy subject to the Frenet-Serret kinematics (direct collocation,
IPOPT with exact Hessian); the load is lim dE/ddy.

Modes: overlaid (torsion free, the crease may leave its plane), symmetric (planar crease, torsion 0),
circular (normal curvature constant, arcs only; closed form
2 theta / (pi (2 sin(theta/2) - theta cos(theta/2)))).

Accuracy: the mesh is refined (doubling from 2 intervals) until the error bound on c is below --tol
(default 1e-6, i.e. 8 intervals for the semicircle; absolute for |c| <= 1, relative above; 1e-12 to
0.1). The printed +- is that bound: discretisation (grid convergence index of the last three meshes),
the dy -> 0 extrapolation and the solver's stopping error. --intervals N fixes the mesh instead (the bound
then uses N/2 and N/4, or 2N and 4N below 16). If round-off stops the refinement above --tol, the
output says so and gives the floor reached.

Prints c = P/(pi D omega kg^2) (for a general curve kg is its mean geodesic curvature, total turning /
length) and P/(D omega) in the curve's length unit; --json adds the error budget, the mesh study,
the crease at buckling (s, normal_curvature, torsion, generator_cot_beta) and the solver report.
--plot writes a PNG of the crease shape (normal curvature and torsion along the crease).

--width W: flanks of width W (perpendicular to the crease in the flat sheet, on its concave side, as the
shell model's strips; for the default arcs a multiple of the radius 1/kg, for --curve in the curve's
length unit) instead of the narrow limit W -> 0: the bending energy of developable flanks integrated
exactly across the width (the Wunderlich logarithm), the rulings' ends perpendicular to the crease.
c is then P/(pi D W kg^2). A width whose rulings would meet inside the flank is refused naming the
station. The JSON gains width and energy ("sadowsky" or "finite_width").

Examples:
  symfold buckle --json
  symfold buckle --mode symmetric --arc-angle 120
  symfold buckle --curve examples/curve_spiral.toml
"""


def add_arguments(parser):
    parser.add_argument("--mode", default="overlaid", choices=("overlaid", "symmetric", "circular"),
                        help="the buckling mode (default overlaid)")
    parser.add_argument("--arc-angle", type=float, default=None,
                        help="arc angle of the reference arcs, degrees, in (0, 360); 0.1 to 359.99 tested "
                             "(default 180)")
    parser.add_argument("--curve", type=Path, default=None,
                        help="CURVE.toml: any reference curve instead of the two arcs (docs/buckling.md)")
    parser.add_argument("--tol", type=float, default=None,
                        help="tolerance on c for the adaptive mesh (default 1e-6)")
    parser.add_argument("--intervals", "--nodes", dest="nodes", metavar="N", type=int, default=None,
                        help="fix the number of collocation mesh intervals, 4 to 512 up to degree 3 and to "
                             "4608/degree^2 above (56 at degree 9); at the limit 15-26 s of one core and "
                             "0.3-0.5 GB (default: adaptive) "
                             "(--nodes: its old name, deprecated, removed in the next release)")
    parser.add_argument("--degree", type=int, default=3, help="collocation degree, 1 to 9 (default 3)")
    parser.add_argument("--scheme", default="legendre", choices=("legendre", "radau"),
                        help="collocation points (default legendre; radau fails for the overlaid mode)")
    parser.add_argument("--plot", type=output_path, default=None, help="write the crease shape at buckling to this PNG")
    parser.add_argument("--width", type=float, default=0.0,
                        help="strip width W (arcs: a multiple of the radius; --curve: its length unit); default 0, "
                             "the narrow (Sadowsky) limit")


def run(args) -> int:
    from symfold.mechanics import buckling
    from symfold.mechanics.plots import plot_shapes

    check_png(args.plot, "--plot")
    args.arc_angle = arc_angle_option(args)
    from symfold.numerics.strategy import Collocation, SolverOptions

    result = buckling.critical_load(args.mode, args.arc_angle, collocation=Collocation(
        intervals=args.nodes, degree=args.degree, scheme=args.scheme), solver=SolverOptions(tol=args.tol),
        curve=args.curve, width=args.width)
    if args.plot is not None:
        plot_shapes([result], args.plot)
    if args.json:
        print(result.to_json())
        return 0
    curve = result.curve
    unit = curve["length_unit"]
    where = (f"arc angle {result.arc_angle_deg:g}°" if args.curve is None else
             f"curve {curve['title'] or args.curve} ({curve['kind']}, length {curve['length']:.6g} {unit}, "
             f"turning {curve['turning_angle_deg']:.4g}°)")
    bar = result.load_coefficient_error
    bar_text = f" ± {bar:.1e}" if bar is not None else " (error not estimated)"
    strip = f", width {result.width:g} (finite-width flanks)" if result.width else ""
    print(f"{result.mode} mode, {where}{strip}: P = c π D ω κg² with c = {result.load_coefficient:.9g}{bar_text}")
    if not curve["is_arc"]:
        print(f"  (κg is the mean geodesic curvature {curve['mean_geodesic_curvature']:.6g} per {unit})")
    if unit != "1/κg":
        load_bar = f" ± {result.load_error:.2e}" if result.load_error is not None else ""
        print(f"  P/(D ω) = {result.load:.9g}{load_bar} per {unit}², P L²/(D ω) = {result.normalised_load:.9g}")
    budget = result.error_budget
    if bar is not None:
        crossing = f" + crossing guard {budget['crossing_guard']:.1e}" if budget.get("crossing_guard") else ""
        print(f"  bound = discretisation {budget['discretisation']:.1e} + shortening {budget['shortening']:.1e} "
              f"+ solver {budget['solver']:.1e}{crossing}")
    if result.tolerance_met is False:
        floor = budget.get("round_off_floor")
        guard = budget.get("crossing_guard") or 0.0
        reason = ("the load is an infimum the end rulings approach (the crossing guard part; docs/buckling.md, "
                  "\"Finite width\")" if guard > result.tolerance * max(1.0, abs(result.load_coefficient)) else
                  f"round-off sets a floor of about {floor:.1e}" if floor is not None else
                  "the finest mesh allowed was reached" if args.nodes is None else "the mesh is fixed by --intervals")
        print(f"  NOTE: the bound is above the requested tolerance {result.tolerance:g}: {reason}")
    meshes = result.solver.extra["meshes"]
    print(f"  IPOPT {result.solver.status}, {result.solver.iterations} iterations, {result.solver.wall_time_s:.2f} s; "
          f"meshes {', '.join(map(str, meshes))} intervals of degree {args.degree} ({args.scheme})")
    if args.plot is not None:
        print(f"  crease shape written to {args.plot}")
    return 0
