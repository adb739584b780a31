"""``symfold bistrip``: large deformations of the crease by the bistrip model (Section 4, Appendix B, Fig. 6)."""
from __future__ import annotations

import json
from pathlib import Path

from symfold import validate
from symfold.cli.options import check_png

NAME = "bistrip"
ORDER = 40
HELP = "large-deformation shape of the crease by the bistrip rod model (modes 1-6 of Fig. 6, or any load)"
DESCRIPTION = """\
Solve the bistrip boundary-value problem (eq:bvp) for the crease of a curved-crease origami modelled
as two anisotropic Kirchhoff rods (the strips) sharing the crease: state (kappa, kappa', tau, m12, m22,
N1, N2, N3) with the right-hand side derived symbolically from Appendix B, end conditions
kappa_a = kappa_b, kappa'_a = -kappa'_b, tau_a = +-tau_b, M1 = M2 = 0 at the start, and the applied force
N0 = (N1, N2, N3) at the start in the crease's Frenet frame (n, b, t). Direct collocation (Gauss-Legendre,
degree 5 by default), solved by IPOPT as a constrained NLP with kappa >= max|kappa_g| + margin as
bounds; --method newton solves the same square system by damped Newton instead, --method auto tries
IPOPT, then Newton. A solver that does not converge exits 2 naming its status.

  symfold bistrip --mode 3 --plot mode3.png --json
  symfold bistrip --force 0.1,0.01,0 --torsion-ends same --length 15 --geodesic-curvatures 0.3,-0.3

--mode N uses the documented preset of Fig. 6's mode N (force, end condition, parameters, initial
guess); any option given explicitly overrides the preset. The crease is rebuilt from kappa, tau by the
Frenet-Serret equations, the two strips are narrow developable surfaces (generator length
--strip-width) and their mutual intersection is tested (surfaces_intersect). --check-scipy also
solves the same equations with scipy's solve_bvp (started from the collocation solution, on its own
adaptive mesh) and reports the difference. Output: a summary (or
JSON with s, curvature, curvature_derivative, torsion, m12, m22, crease_xyz, surfaces_intersect,
parameters and solver status/iterations/wall time); --plot writes a PNG.
"""


def add_arguments(parser):
    parser.add_argument("--mode", type=int, default=None, choices=range(1, 7), metavar="N",
                        help="the preset of Fig. 6's mode N, 1 to 6")
    parser.add_argument("--force", default=None, help="applied force N0 = N1,N2,N3 in the crease frame (n, b, t)")
    parser.add_argument("--torsion-ends", default=None, choices=("same", "opposite"),
                        help="tau_a = tau_b (same) or tau_a = -tau_b (opposite)")
    parser.add_argument("--length", type=float, default=None, help="crease length")
    parser.add_argument("--geodesic-curvatures", default=None, help="kg1,kg2 of the two strips (constant)")
    parser.add_argument("--stiffness", default=None,
                        help="EI,GJ (both strips) or EI1,EI2,GJ1,GJ2 (default 1,1)")
    parser.add_argument("--crease-stiffness", type=float, default=None, help="K of the crease's rotational spring")
    parser.add_argument("--rest-angle", type=float, default=None, help="theta0: rest value of alpha1 - alpha2 (rad)")
    parser.add_argument("--strip-width", type=float, default=None, help="generator length of the narrow strips")
    parser.add_argument("--nodes", type=int, default=None,
                        help="collocation intervals (default: the preset's, else 40)")
    parser.add_argument("--degree", type=int, default=None,
                        help="collocation degree (Gauss-Legendre; default: the preset's, else 5)")
    parser.add_argument("--grading", type=float, default=None,
                        help="cluster the mesh points towards both ends, 0 (uniform) to <1 "
                             "(default: the preset's, else 0)")
    parser.add_argument("--method", choices=("ipopt", "newton", "auto"), default="ipopt",
                        help="ipopt: the collocation equations as a constrained NLP (default; converges "
                             "from more initial guesses); newton: damped Newton on the same equations "
                             "(1.2-2.8x faster than IPOPT on the Fig. 6 presets, same solution); auto: IPOPT, "
                             "then Newton if IPOPT fails")
    parser.add_argument("--exact-hessian", action="store_true",
                        help="give IPOPT CasADi's exact Lagrangian Hessian instead of the zero block the "
                             "square zero-objective NLP allows (same iterates, slower; docs/bistrip.md)")
    parser.add_argument("--guess-curvature", type=float, default=None, help="initial guess: mean curvature")
    parser.add_argument("--guess-torsion", type=float, default=None, help="initial guess: mean torsion")
    parser.add_argument("--guess-torsion-amplitude", type=float, default=None,
                        help="initial guess: amplitude of tau1 cos(pi s/L)")
    parser.add_argument("--check-scipy", action="store_true", help="also solve with scipy solve_bvp and compare")
    parser.add_argument("--plot", type=Path, default=None, help="write the crease, strips and fields to this PNG")


#: library fields whose option has another name (errors name the option)
OPTION_FIELDS = {"crease_rest_angle": "--rest-angle", "bending_stiffness": "--stiffness",
                 "torsional_stiffness": "--stiffness", "applied_force": "--force",
                 "initial_guess.curvature": "--guess-curvature", "initial_guess": "--guess-curvature"}


def configure(args):
    """(force, torsion ends, parameters, solve options) from a preset and the explicit options."""
    import dataclasses

    from symfold import bistrip
    from symfold.errors import SpecError

    if args.mode is not None:
        preset = bistrip.MODES[args.mode]
        force, ends, parameters = preset.force, preset.torsion_ends, preset.parameters
        options = {"initial_guess": preset.guess, "nodes": preset.nodes, "degree": preset.degree,
                   "grading": preset.grading}
    else:
        if args.force is None:
            raise SpecError("--force", "give --mode N or --force N1,N2,N3")
        force, ends, parameters = None, "same", bistrip.BistripParameters()
        options = {"initial_guess": bistrip.InitialGuess(), "nodes": 40, "degree": 5, "grading": 0.0}
    if args.force is not None:
        force = validate.numbers(args.force, "--force", 3)
    if args.torsion_ends is not None:
        ends = args.torsion_ends
    changes = {}
    if args.length is not None:
        changes["length"] = args.length
    if args.geodesic_curvatures is not None:
        changes["geodesic_curvatures"] = validate.numbers(args.geodesic_curvatures, "--geodesic-curvatures", 2)
    if args.stiffness is not None:
        values = validate.numbers(args.stiffness, "--stiffness", (2, 4))
        if len(values) == 2:
            values = (values[0], values[0], values[1], values[1])
        changes["bending_stiffness"], changes["torsional_stiffness"] = values[:2], values[2:]
    for option, name in (("crease_stiffness", "crease_stiffness"), ("rest_angle", "crease_rest_angle"),
                         ("strip_width", "strip_width")):
        if getattr(args, option) is not None:
            changes[name] = getattr(args, option)
    if changes:
        parameters = dataclasses.replace(parameters, **changes)
    guess_changes = {name: getattr(args, option) for option, name in
                     (("guess_curvature", "curvature"), ("guess_torsion", "torsion"),
                      ("guess_torsion_amplitude", "torsion_amplitude")) if getattr(args, option) is not None}
    if guess_changes:
        options["initial_guess"] = dataclasses.replace(options["initial_guess"], **guess_changes)
    for name in ("nodes", "degree", "grading"):
        if getattr(args, name) is not None:
            options[name] = getattr(args, name)
    return force, ends, parameters, options


def run(args) -> int:
    from symfold import bistrip

    check_png(args.plot, "--plot")
    force, ends, parameters, options = configure(args)
    result = bistrip.solve_bistrip(force, ends, parameters, method=args.method,
                                   hessian="exact" if args.exact_hessian else "zero", **options)
    comparison = None
    if args.check_scipy:
        # started from the collocation solution: solve_bvp then checks it on its own adaptive mesh
        reference = bistrip.solve_bistrip_scipy(force, ends, parameters, initial_guess=result,
                                                nodes=options["nodes"], stations=result.s)
        comparison = bistrip.compare(result, reference)
    if args.plot:
        from symfold.bistrip.plots import plot_results

        plot_results([result], [f"mode {args.mode}" if args.mode is not None else "bistrip"], args.plot)
    if args.json:
        payload = json.loads(result.to_json())
        if comparison is not None:
            payload["scipy_comparison"] = comparison
        print(json.dumps(payload, indent=2))
        return 0
    info, report = result.solver, result.report
    print(f"bistrip: N0 = {result.applied_force}, torsion ends {ends}, length {parameters.length:.6g}, "
          f"kg = {parameters.geodesic_curvatures}")
    print(f"  solver: {info.extra.get('method', '')}: {info.status}, {info.iterations} iterations, "
          f"{info.wall_time_s:.3f} s, {info.nodes} intervals")
    for key in ("torsion_range", "torsion_changes_sign", "curvature_range", "projected_inflections",
                "global_moment_end"):
        print(f"  {key}: {report[key]}")
    print(f"  surfaces_intersect: {result.surfaces_intersect}")
    if comparison is not None:
        print(f"  scipy solve_bvp: max |dκ| = {comparison['max_curvature_difference']:.3g}, "
              f"max |dτ| = {comparison['max_torsion_difference']:.3g}")
    if args.plot:
        print(f"  wrote {args.plot}")
    return 0
