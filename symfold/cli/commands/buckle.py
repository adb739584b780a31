"""``symfold buckle``: the Euler buckling load of the degenerate curved-crease origami (Section 3.2)."""
from __future__ import annotations

from pathlib import Path

from symfold.cli.options import check_png

NAME = "buckle"
ORDER = 30
HELP = "critical Euler buckling load c (P = c pi D omega kg^2) of the two-arc origami, by collocation + IPOPT"
DESCRIPTION = """\
Critical load of the degenerate curved-crease origami made of two mirror-image arcs (geodesic
curvature kg, arc angle --arc-angle, default the paper's semicircle) compressed between its pinned
ends. The crease's Sadowsky energy is minimised at a prescribed small end shortening dy subject to the
Frenet-Serret kinematics (direct collocation, IPOPT with exact Hessian); the load is lim dE/ddy.

Modes: overlaid (torsion free, the crease may leave its plane), symmetric (planar crease, torsion 0),
circular (normal curvature constant; closed form 2 theta / (pi (2 sin(theta/2) - theta cos(theta/2)))).

Prints the load coefficient c with its estimated discretisation error; --json adds the crease at
buckling (s, normal_curvature, torsion, generator_cot_beta) and the solver report. --plot writes a
PNG of the crease shape (normal curvature and torsion along the crease).
"""


def add_arguments(parser):
    parser.add_argument("--mode", default="overlaid", choices=("overlaid", "symmetric", "circular"),
                        help="the buckling mode (default overlaid)")
    parser.add_argument("--arc-angle", type=float, default=180.0,
                        help="arc angle of the reference arcs, degrees, in (0, 360) (default 180)")
    parser.add_argument("--nodes", type=int, default=None, help="number of collocation mesh intervals (default 40)")
    parser.add_argument("--degree", type=int, default=3, help="collocation degree (default 3)")
    parser.add_argument("--scheme", default="legendre", choices=("legendre", "radau"),
                        help="collocation points (default legendre)")
    parser.add_argument("--plot", type=Path, default=None, help="write the crease shape at buckling to this PNG")


def run(args) -> int:
    from symfold.mechanics import buckling
    from symfold.mechanics.plots import plot_shapes

    check_png(args.plot, "--plot")
    nodes = buckling.DEFAULT_NODES if args.nodes is None else args.nodes
    result = buckling.critical_load(args.mode, args.arc_angle, nodes=nodes, degree=args.degree, scheme=args.scheme)
    if args.plot is not None:
        plot_shapes([result], args.plot)
    if args.json:
        print(result.to_json())
    else:
        err = result.solver.extra.get("discretisation_error_estimate")
        err_text = f" ± {err:.1e} (discretisation)" if err is not None else ""
        print(f"{result.mode} mode, arc angle {result.arc_angle_deg:g}°: P = c π D ω κg² with c = "
              f"{result.load_coefficient:.6f}{err_text}")
        print(f"  IPOPT {result.solver.status}, {result.solver.iterations} iterations, "
              f"{result.solver.wall_time_s:.2f} s, {nodes} intervals of degree {args.degree} ({args.scheme})")
        if args.plot is not None:
            print(f"  crease shape written to {args.plot}")
    return 0
