"""What a sweep can run: one adapter per command (``buckle``, ``path``, ``bistrip``, ``fem``, ``design``), from a
point's options to one row.

An adapter names its options (the command's long options, as identifiers), those naming a file (whose
content is part of a point's key), its outputs with the output that is each one's error bar, the options
that fix the mesh (points equal in them share one chain: the NLP built for the first point serves the
rest, :mod:`symfold.sweep.engine`), and ``solve(options, base_dir)``: the library call and {outputs,
errors, status}. A library error raises; the engine turns it into the point's row.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

from symfold import validate
from symfold.errors import SpecError, SymfoldError
from symfold.mechanics.reference_curve import load_curve, parse_curve
from symfold.numerics.strategy import Collocation, SolverOptions

#: points of the half ellipse of an ``ellipse_aspect`` curve (a sampled curve: a quintic spline by arclength)
ELLIPSE_POINTS = 321
ELLIPSE_SEMI_MAJOR_MM = 50.0


def half_ellipse(aspect, points: int = ELLIPSE_POINTS) -> dict:
    """The CURVE.toml table of the half ellipse x = a cos φ, y = b sin φ, φ ∈ [0, π], b = aspect · a (a = 50 mm)."""
    aspect = validate.number(aspect, "ellipse_aspect", positive=True)
    if not 0.05 <= aspect <= 20.0:
        raise SpecError("ellipse_aspect", f"must be from 0.05 to 20, got {aspect:g}")
    phi = np.linspace(0.0, math.pi, int(points))
    a = ELLIPSE_SEMI_MAJOR_MM
    xy = np.c_[a * np.cos(phi), aspect * a * np.sin(phi)]
    return {"title": f"half ellipse, aspect {aspect:g}", "length_unit": "mm",
            "curve": {"type": "sampled", "points": xy.tolist()}}


def reference_curve(options: dict, base_dir=None):
    """The ReferenceCurve of ``curve`` (a CURVE.toml path or table) or ``ellipse_aspect``; None: the arcs."""
    curve = options.get("curve")
    if options.get("ellipse_aspect") is not None:
        if curve is not None or options.get("arc_angle") is not None:
            raise SpecError("ellipse_aspect", "gives the curve: leave out curve and arc_angle")
        return parse_curve(half_ellipse(options["ellipse_aspect"]))
    if curve is not None and options.get("arc_angle") is not None:
        raise SpecError("arc_angle", "does not apply with curve (the curve sets the arc); give one of them")
    if isinstance(curve, dict):
        return parse_curve(curve, base_dir=None if base_dir is None else Path(base_dir))
    if curve is not None:
        path = Path(curve)
        return load_curve(path if path.is_absolute() or base_dir is None else Path(base_dir) / path)
    return None


class Buckle:
    """``symfold buckle``: the critical load c ± its bound (symfold.mechanics.buckling.critical_load)."""

    NAME = "buckle"
    OPTIONS = {"mode", "arc_angle", "curve", "ellipse_aspect", "tol", "nodes", "degree", "scheme"}
    OUTPUTS = {"load_coefficient": "load_coefficient_error", "load": "load_error", "normalised_load": None,
               "iterations": None}
    MESH = ("mode", "degree", "scheme", "nodes")
    FILE_OPTIONS = ("curve",)  # a file's content is part of the point's key

    @staticmethod
    def solve(options: dict, base_dir=None, state: dict | None = None) -> dict:
        """``state``: the chain's :class:`~symfold.mechanics.buckling.ChainStart` (the previous point's meshes,
        shortening and creases start this one)."""
        from symfold.mechanics import buckling

        curve = reference_curve(options, base_dir)
        start = None if state is None else state.setdefault("chain_start", buckling.ChainStart())
        result = buckling.critical_load(options.get("mode", "overlaid"), options.get("arc_angle", 180.0),
                                        collocation=Collocation.of({"degree": 3, **options}),
                                        solver=SolverOptions(tol=options.get("tol")), curve=curve, chain_start=start)
        outputs = {"load_coefficient": result.load_coefficient, "load": result.load,
                   "normalised_load": result.normalised_load, "iterations": result.solver.iterations}
        errors = {"load_coefficient_error": result.load_coefficient_error, "load_error": result.load_error}
        return {"outputs": outputs, "errors": errors, "status": result.solver.status,
                "tolerance_met": result.tolerance_met}


class PathTarget:
    """``symfold path``: the load-shortening path of one mode (symfold.mechanics.path.trace_path), summarised:
    the critical load c from the path ± its bound, the last point's c ± its bound, limit points, bifurcations,
    the first inadmissible shortening."""

    NAME = "path"
    OPTIONS = {"mode", "arc_angle", "curve", "ellipse_aspect", "max_shortening", "steps", "nodes", "tol"}
    OUTPUTS = {"critical_load_coefficient": "critical_load_coefficient_error",
               "final_load_coefficient": "final_load_coefficient_error", "final_shortening": None,
               "limit_points": None, "bifurcations": None, "first_inadmissible_shortening": None}
    MESH = ("mode", "nodes", "tol", "steps")
    FILE_OPTIONS = ("curve",)

    @staticmethod
    def solve(options: dict, base_dir=None, state: dict | None = None) -> dict:
        from symfold.mechanics.path import trace_path

        curve = reference_curve(options, base_dir)
        path = trace_path(options.get("mode", "overlaid"), options.get("max_shortening"), options.get("steps", 100),
                          arc_angle_deg=options.get("arc_angle", 180.0), collocation=Collocation.of(options),
                          curve=curve, solver=SolverOptions(tol=options.get("tol")), geometry=False)
        last = path.points[-1]
        outputs = {"critical_load_coefficient": path.critical_load_coefficient,
                   "final_load_coefficient": last.load_coefficient, "final_shortening": last.shortening,
                   "limit_points": len(path.limit_points), "bifurcations": len(path.bifurcations),
                   "first_inadmissible_shortening": path.first_inadmissible_shortening}
        errors = {"critical_load_coefficient_error": path.critical_load_coefficient_error,
                  "final_load_coefficient_error": last.load_coefficient_error}
        return {"outputs": outputs, "errors": errors, "status": path.solver.status,
                "tolerance_met": path.tolerance_met}


def _numbers(options, name, count):
    value = options.get(name)
    return None if value is None else validate.numbers(value, name, count)


class Bistrip:
    """``symfold bistrip`` at one load: the crease's extreme curvature and torsion ± the field-error bound,
    the end displacement and the energy (symfold.bistrip.solve_bistrip)."""

    NAME = "bistrip"
    OPTIONS = {"mode", "force", "torsion_ends", "length", "geodesic_curvatures", "stiffness", "crease_stiffness",
               "rest_angle", "strip_width", "nodes", "degree", "tol", "grading", "method", "guess_curvature",
               "guess_torsion", "guess_torsion_amplitude", "ends", "load", "shortening", "continuation"}
    OUTPUTS = {"curvature_max": "field_error", "torsion_max": "field_error", "end_displacement": None,
               "energy": None, "iterations": None}
    MESH = ("mode", "ends", "nodes", "degree", "grading", "method", "tol")
    FILE_OPTIONS = ()
    #: the options a warm start may change: a point differing from the previous one in the chain only in these
    #: starts from its solution (continuation along the branch); otherwise it starts from its own guess
    NUMBERS = ("force", "length", "geodesic_curvatures", "stiffness", "crease_stiffness", "rest_angle",
               "strip_width", "load", "shortening")

    @staticmethod
    def solve(options: dict, base_dir=None, state: dict | None = None) -> dict:
        """``state``: the chain's previous solution, which starts this point when only NUMBERS differ (and the
        same of load or shortening is given); a start that fails is retried from the point's own guess."""
        from symfold.bistrip import solve_bistrip
        from symfold.bistrip.presets import configure

        ends = options.get("ends", "paper")
        parameter_changes = {"length": options.get("length"), "crease_stiffness": options.get("crease_stiffness"),
                             "crease_rest_angle": options.get("rest_angle"), "strip_width": options.get("strip_width"),
                             "geodesic_curvatures": _numbers(options, "geodesic_curvatures", 2),
                             "stiffness": _numbers(options, "stiffness", (2, 4))}
        guess_changes = {"curvature": options.get("guess_curvature"), "torsion": options.get("guess_torsion"),
                         "torsion_amplitude": options.get("guess_torsion_amplitude")}
        mesh_changes = {k: options.get(k) for k in ("nodes", "degree", "grading")}
        force, torsion, parameters, solve_options = configure(
            options.get("mode"), _numbers(options, "force", 3), options.get("torsion_ends"), parameter_changes,
            guess_changes, mesh_changes, ends)
        family = repr(sorted((k, v if k not in Bistrip.NUMBERS else v is None) for k, v in options.items()))
        previous = None if state is None else state.get("bistrip")
        starts = ([previous[1]] if previous and previous[0] == family else []) + [solve_options["initial_guess"]]
        solver = SolverOptions(method=options.get("method", "ipopt"), tol=options.get("tol"))
        for attempt, guess in enumerate(starts):
            try:
                result = solve_bistrip(force, torsion, parameters, ends=ends, load=options.get("load"),
                                       shortening=options.get("shortening"), collocation=Collocation.of(solve_options),
                                       solver=solver, initial_guess=guess,
                                       continuation=options.get("continuation", "auto"), build_strips=False)
                break
            except SymfoldError:
                if attempt == len(starts) - 1:
                    raise
        if state is not None:
            state["bistrip"] = (family, result)

        outputs = {"curvature_max": float(np.max(result.curvature)),
                   "torsion_max": float(np.max(np.abs(result.torsion))),
                   "end_displacement": result.end_displacement, "energy": result.energy,
                   "iterations": result.solver.iterations}
        return {"outputs": outputs, "errors": {"field_error": result.field_error}, "status": result.solver.status,
                "tolerance_met": None}


def _file(options: dict, name: str, base_dir=None) -> Path:
    path = Path(options[name])
    return path if path.is_absolute() or base_dir is None else Path(base_dir) / path


class Fem:
    """``symfold fem buckle``: the shell model's lowest overlaid and symmetric load coefficients beside the
    reduced model's (symfold.fem.buckle; CalculiX). The shells' c carries no error bar (docs/fem.md)."""

    NAME = "fem"
    OPTIONS = {"arc_angle", "curve", "radius", "width", "thickness", "poisson", "youngs", "elements", "mesh", "modes",
               "timeout", "threads", "compare"}
    OUTPUTS = {"overlaid_load_coefficient": None, "symmetric_load_coefficient": None,
               "lowest_load_coefficient": None, "reduced_overlaid_load_coefficient": None,
               "reduced_symmetric_load_coefficient": None, "modes_found": None}
    MESH = ("elements", "mesh")
    FILE_OPTIONS = ("curve",)

    @staticmethod
    def solve(options: dict, base_dir=None, state: dict | None = None) -> dict:
        import symfold.fem as fem

        curve = fem.load_curve(_file(options, "curve", base_dir)) if options.get("curve") is not None else None
        mesh = options.get("mesh")
        if isinstance(mesh, str):
            mesh = tuple(validate.numbers(mesh, "mesh", 2))
        given = {k: options[k] for k in ("radius", "width", "thickness", "elements", "modes", "threads")
                 if options.get(k) is not None}
        if options.get("timeout") is not None:
            given["timeout_s"] = options["timeout"]
        result = fem.buckle(options.get("arc_angle", 180.0), curve=curve, mesh=None if mesh is None else
                            tuple(int(v) for v in mesh), poisson=options.get("poisson", 0.0),
                            youngs=options.get("youngs", 1.0), compare=options.get("compare", True), **given)

        def c(mode):
            return None if mode is None else mode.load_coefficient

        outputs = {"overlaid_load_coefficient": c(result.lowest("overlaid")),
                   "symmetric_load_coefficient": c(result.lowest("symmetric")),
                   "lowest_load_coefficient": c(result.modes[0]) if result.modes else None,
                   "reduced_overlaid_load_coefficient": result.reduced.get("overlaid"),
                   "reduced_symmetric_load_coefficient": result.reduced.get("symmetric"),
                   "modes_found": len(result.modes)}
        return {"outputs": outputs, "errors": {}, "status": result.solver.status,
                "tolerance_met": result.lowest_certified}


class Design:
    """``symfold design``: a goal's design, the goal's [goal] entries (target, objective, mode, tol) swept over
    one GOAL.toml (``goal``: a path relative to the sweep file, or the goal's tables inline); the achieved c ± the
    forward solve's bound, the design's turning and the cost (symfold.inverse.optimise.design)."""

    NAME = "design"
    OPTIONS = {"goal", "target", "objective", "mode", "tol"}
    OUTPUTS = {"achieved": "load_coefficient_error", "turning_deg": None, "outer_iterations": None,
               "inner_solves": None}
    MESH = ("goal",)
    FILE_OPTIONS = ("goal",)

    @staticmethod
    def solve(options: dict, base_dir=None, state: dict | None = None) -> dict:
        from symfold.inverse.goal import parse_goal, read_goal
        from symfold.inverse.optimise import design

        if options.get("goal") is None:
            raise SpecError("goal", "a design sweep needs goal (a GOAL.toml path or its tables inline)")
        goal = options["goal"]
        data = copy.deepcopy(goal) if isinstance(goal, dict) else read_goal(_file(options, "goal", base_dir))
        table = data.setdefault("goal", {})
        if not isinstance(table, dict):
            raise SpecError("goal.goal", "must be a table")
        if options.get("target") is not None:
            table.pop("objective", None)
        if options.get("objective") is not None:
            table.pop("target", None)
        table.update({k: options[k] for k in ("target", "objective", "mode", "tol") if options.get(k) is not None})
        result = design(parse_goal(data, source=None if isinstance(goal, dict) else str(goal)))
        outputs = {"achieved": result.achieved, "turning_deg": result.turning_deg,
                   "outer_iterations": result.outer_iterations, "inner_solves": result.inner_solves}
        met = result.converged and all(c.get("met", True) for c in result.constraints)
        return {"outputs": outputs, "errors": {"load_coefficient_error": result.load_coefficient_error},
                "status": "converged" if result.converged else "not_converged", "tolerance_met": bool(met)}


TARGETS = {"buckle": Buckle, "path": PathTarget, "bistrip": Bistrip, "fem": Fem, "design": Design}
