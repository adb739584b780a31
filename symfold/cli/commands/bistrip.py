"""``symfold bistrip``: large deformations of the crease by the bistrip model (Section 4, Appendix B, Fig. 6)."""
from __future__ import annotations

import json

from symfold import validate
from symfold.cli.bistrip_arguments import DESCRIPTION, OPTION_FIELDS, add_arguments
from symfold.cli.options import check_bistrip_options, check_html, check_png
from symfold.errors import SpecError

__all__ = ["NAME", "ORDER", "HELP", "DESCRIPTION", "OPTION_FIELDS", "add_arguments", "configure", "run"]

NAME = "bistrip"
ORDER = 40
HELP = "large-deformation shape of the crease by the bistrip rod model (modes 1-6 of Fig. 6, or any load)"


def configure(args):
    """(force, torsion ends, parameters, solve options) from a preset and the explicit options."""
    from symfold.bistrip.presets import configure as from_options

    stiffness = None if args.stiffness is None else validate.numbers(args.stiffness, "--stiffness", (2, 4))
    parameter_changes = {"length": args.length, "crease_stiffness": args.crease_stiffness,
                         "crease_rest_angle": args.rest_angle, "strip_width": args.strip_width,
                         "geodesic_curvatures": None if args.geodesic_curvatures is None else
                         validate.numbers(args.geodesic_curvatures, "--geodesic-curvatures", 2), "stiffness": stiffness}
    guess_changes = {"curvature": args.guess_curvature, "torsion": args.guess_torsion,
                     "torsion_amplitude": args.guess_torsion_amplitude}
    mesh_changes = {"nodes": args.nodes, "degree": args.degree, "grading": args.grading}
    force = None if args.force is None else validate.numbers(args.force, "--force", 3)
    return from_options(args.mode, force, args.torsion_ends, parameter_changes, guess_changes, mesh_changes,
                        "paper" if args.ends in (None, "natural") else args.ends)


def run(args) -> int:
    from symfold import bistrip
    from symfold.bistrip.summary import result_lines

    check_png(args.plot, "--plot")
    check_bistrip_options(args)
    check_html(args.html)
    if args.html is not None:
        from symfold import view

        view.require("--html")
    if args.ends == "natural" and (not args.path or args.all_branches):
        raise SpecError("ends", "natural ends are traced with --path only (a single solve or --all-branches "
                                "takes the paper's, pinned or clamped ends)")
    if args.contact and not args.path:
        raise SpecError("contact", "--contact continues a path past its first contact: give --path too")
    force, torsion_ends, parameters, options = configure(args)
    end_kind = "paper" if args.ends in (None, "natural") else args.ends
    if args.in_plane_stiffness is not None:  # checked before the rigid solve it starts from
        validate.number(args.in_plane_stiffness, "in_plane_stiffness", positive=True)
        if end_kind != "paper" or args.path or args.all_branches:
            raise SpecError("in_plane_stiffness", "applies to a single solve with the paper's end conditions")
    if args.path:
        return _run_path(args, force, torsion_ends, parameters, options, end_kind)
    if args.all_branches:
        return _run_branches(args, force, torsion_ends, parameters, options, end_kind)
    from symfold.numerics.strategy import Collocation, SolverOptions

    solver = SolverOptions(method=args.method, tol=args.tol, hessian="exact" if args.exact_hessian else "zero")
    result = bistrip.solve_bistrip(force, torsion_ends=torsion_ends, parameters=parameters, ends=end_kind,
                                   load=args.load, shortening=args.shortening,
                                   collocation=Collocation.of(options), solver=solver,
                                   initial_guess=options["initial_guess"], continuation=args.continuation)
    if args.in_plane_stiffness is not None:
        from symfold.bistrip.inplane import with_in_plane

        result = with_in_plane(result, args.in_plane_stiffness)
    comparison = None
    if args.check_scipy and end_kind == "paper":
        # started from the collocation solution: solve_bvp then checks it on its own adaptive mesh
        reference = bistrip.solve_bistrip_scipy(force, torsion_ends, parameters, initial_guess=result,
                                                intervals=result.solver.nodes, stations=result.s)
        comparison = bistrip.compare(result, reference)
    if args.plot:
        from symfold.bistrip.plots import plot_results

        plot_results([result], [f"mode {args.mode}" if args.mode is not None else "bistrip"], args.plot)
    if args.html is not None:
        from symfold import view

        view.write_page(args.html, view.bistrip_page(result, "symfold bistrip" + (
            f" --mode {args.mode}" if args.mode is not None else "")))
    if args.json:
        payload = json.loads(result.to_json())
        if comparison is not None:
            payload["scipy_comparison"] = comparison
        print(json.dumps(payload, indent=2))
        return 0
    print("\n".join(result_lines(result, comparison)))
    if args.plot:
        print(f"  wrote {args.plot}")
    return 0


def _run_path(args, force, torsion_ends, parameters, options, end_kind) -> int:
    from symfold.bistrip.path import trace_bistrip_path
    from symfold.bistrip.problem import BistripProblem
    from symfold.bistrip.summary import path_lines
    from symfold.progress import progress

    problem = BistripProblem.build(force, torsion_ends, parameters, ends=end_kind, load=args.load,
                                   shortening=args.shortening,
                                   fold_ends="natural" if args.ends == "natural" else "paper")
    if args.contact and (end_kind != "pinned" or args.shortening is None):
        raise SpecError("contact", "--contact is built for pinned ends under displacement control: give --ends "
                                   "pinned --shortening D")
    from symfold.numerics.strategy import Collocation, SolverOptions

    steps = 50 if args.steps is None else args.steps
    factor = 1.0 if args.max_load_factor is None else args.max_load_factor
    with progress(total=steps, desc="bistrip path", enabled=not args.json) as bar:
        path = trace_bistrip_path(problem, steps=steps, max_load_factor=factor,
                                  unload=args.unload, switch_branch=args.switch_branch,
                                  collocation=Collocation.of(options), solver=SolverOptions(tol=args.tol),
                                  progress=lambda k: bar.update(1))
    contact = _contact_path(path, problem, options) if args.contact else None
    if args.plot:
        from symfold.bistrip.path_plots import plot_path

        plot_path(path, args.plot, contact=contact)
    if args.html is not None:
        from symfold import view

        view.write_page(args.html, view.path_page(path, "symfold bistrip --path"))
    if args.json:
        print(path.to_json() if contact is None else f'{{"path": {path.to_json()}, "contact": {contact.to_json()}}}')
        return 0
    print("\n".join(path_lines(path)))
    if contact is not None:
        from symfold.bistrip.summary import contact_path_lines

        print("\n".join(contact_path_lines(contact)))
    if args.plot:
        print(f"  wrote {args.plot}")
    return 0


def _contact_path(path, problem, options):
    """--contact: the path continued past its first contact with non-penetration (symfold.bistrip.contact_nlp), the
    sliding gaps and the corner pair's separating plane (symfold.bistrip.contact_surface)."""
    from symfold.bistrip.accuracy import DEFAULT_GRADING
    from symfold.bistrip.contact_nlp import continue_with_contact
    from symfold.bistrip.contact_surface import surface_attempt

    grading = DEFAULT_GRADING if options["grading"] is None else options["grading"]
    return continue_with_contact(path, problem, nodes=path.solver.nodes, degree=options["degree"], grading=grading,
                                 attempt=surface_attempt)


def _run_branches(args, force, torsion_ends, parameters, options, end_kind) -> int:
    from symfold.bistrip.branches import bistrip_branches
    from symfold.bistrip.problem import BistripProblem, default_mesh
    from symfold.bistrip.summary import branches_lines
    from symfold.bistrip.transcription import solve_options

    problem = BistripProblem.build(force, torsion_ends, parameters, ends=end_kind, load=args.load,
                                   shortening=args.shortening)
    # deflation searches one fixed mesh: without --nodes the one the branches were studied on (docs/bistrip.md)
    nodes, grading = default_mesh(end_kind, options["nodes"], options["grading"])
    checked = solve_options(nodes, options["degree"], method=args.method, grading=grading)
    found = bistrip_branches(problem, checked, options["initial_guess"])
    if args.json:
        print(found.to_json())
        return 0
    print("\n".join(branches_lines(found)))
    return 0
