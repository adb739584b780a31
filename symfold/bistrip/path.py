"""Force–displacement paths of the bistrip: the load factor λ walked from zero by pseudo-arclength continuation.

A path follows the solutions of ``problem.scaled(λ)`` (λ N0 for the paper's ends, λ P or λ d for pinned
and clamped ends) for λ from 0 to ``max_load_factor``, through limit points of λ. Each point carries the
load, its work-conjugate end displacement, the end-to-end vector, the stored energy, the crease fields and
(pinned, clamped) its stability: the Morse index of the second variation of the potential on the
constraint tangent space (``symfold.bistrip.stability``). Limit points (dλ/dσ changes sign) and branch
points (det [G_w G_λ; tᵀ] changes sign) are listed; ``switch_branch`` follows the branch that crosses at
the first branch point. With the paper's end conditions the unloaded state is singular
(``symfold.bistrip.continuation``): a load that its bifurcation equation admits leaves it at the uniform
state; otherwise the path is the branch through the solution at λ = 1 (reached by ``reach``), traced down
to where it ends and up to ``max_load_factor``. A walk whose load never leaves zero (it followed a second
family of unloaded equilibria, as for Fig. 6's mode 6) is refused: SolverError ``stayed_on_unloaded_family``.

Accuracy: every point's field-error bound (``symfold.bistrip.accuracy``: Newton from the point on twice
the intervals at its load, bound 2 |u_N − u_2N|) is checked against ``tol`` (default
``accuracy.DEFAULT_TOL``). With ``nodes`` unset the path is traced on ``PATH_START_INTERVALS`` and a
point that misses it is refined where it fails (doubled meshes at its load); ``path.accuracy`` gives the
tolerance, the worst bound and where, and, when it is not met, why.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from symfold import validate
from symfold.bistrip import accuracy as bounds
from symfold.bistrip.contact import check_path as check_contact_on_path
from symfold.bistrip.continuation import Event, LoadCurve, follow
from symfold.bistrip.model import BistripParameters
from symfold.bistrip.problem import BistripProblem, check_load_size
from symfold.bistrip.reach import Unreachable, reach
from symfold.bistrip.stability import stability as point_stability
from symfold.bistrip.transcription import result_from_vector, solve_options, solve_problem
from symfold.bistrip.unloaded import leave_unloaded_state
from symfold.errors import SolverError, SpecError, SymfoldError
from symfold.numerics import strategy
from symfold.numerics.arclength import CurvePoint
from symfold.numerics.collocation import Mesh
from symfold.numerics.path_result import PathResult
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.results import Result, SolverInfo, internal


@dataclass(frozen=True)
class BistripPathPoint(Result):
    """One equilibrium on a bistrip path."""

    load_factor: float
    applied_force: tuple  # the paper's ends: λ N0 (crease frame at s = 0); pinned/clamped: (P,) the axial load
    load: float  # the load along its direction: λ|N0|, or P
    end_displacement: float  # work-conjugate of the load (the change of the end-to-end vector along the force)
    end_to_end: np.ndarray  # r(L) - r(0), fixed frame
    energy: float  # stored energy ∫ W ds
    stable: bool | None
    morse_index: int | None
    arclength: float
    s: np.ndarray
    curvature: np.ndarray
    torsion: np.ndarray
    curvature_derivative: np.ndarray
    end_moments: np.ndarray
    force_fixed: np.ndarray
    w: np.ndarray = internal(default=None)
    tangent: np.ndarray = internal(default=None)
    field_error: float | None = None  # bound on max|Δκ|, |Δτ| at this point (None: its refinement failed)
    intervals: int | None = None  # the mesh of its fields: the path's, or finer where the point was refined
    admissible: bool | None = None  # no strip crosses the other or itself (symfold.bistrip.contact); None: untested
    gap: float | None = None  # the strips' smallest gap (negative: penetration depth; None: beyond reach)
    contact: dict = field(default_factory=dict)  # symfold.bistrip.contact.StripContact of this point


@dataclass(frozen=True)
class BistripPath(PathResult):
    """A traced force–displacement path."""

    COLUMNS = ("load_factor", "load", "end_displacement", "energy", "stable", "admissible")
    BRANCHES = ("points", "unloading")

    ends: str
    control: str
    applied_force: tuple
    torsion_ends: str
    value: float
    parameters: BistripParameters
    max_load_factor: float
    points: tuple
    special_points: tuple  # dicts: kind, load_factor, load, end_displacement, after_point
    start: dict
    stop_reason: str
    solver: SolverInfo
    unloading: tuple = ()
    loading_unloading_difference: float | None = None
    switched_branch: tuple = ()
    direct_comparison: dict = field(default_factory=dict)
    stability_note: str = ""
    accuracy: dict = field(default_factory=dict)  # tol, met, worst_field_error, its load factor, meshes, reason
    fold_ends: str = "paper"  # the paper's ends: eq:bvp's κa = κb, κ′a = −κ′b, or "natural" (θ′ = 0)
    first_contact: dict = field(default_factory=dict)  # where the strips first touch (symfold.bistrip.contact)

    @property
    def end_displacement(self) -> np.ndarray:
        return self.sample("end_displacement")["end_displacement"]

    @property
    def admissible(self) -> np.ndarray:
        return self.sample("admissible")["admissible"]


def _point(curve: LoadCurve, point: CurvePoint, mesh_options: dict, with_stability: bool) -> BistripPathPoint:
    result = curve.result(point, light=True)
    problem = result.problem
    if problem.ends == "paper":
        force = tuple(float(v) for v in problem.applied_force)
        load = float(np.linalg.norm(force)) * (1.0 if point.parameter >= 0 else -1.0)
    else:
        force, load = (float(problem.value),), float(result.load)
    verdict = point_stability(result, **mesh_options) if with_stability else {"stable": None, "morse_index": None}
    return BistripPathPoint(
        load_factor=float(point.parameter), applied_force=force, load=load,
            end_displacement=float(result.end_displacement),
        end_to_end=result.end_to_end, energy=float(result.energy), stable=verdict["stable"],
        morse_index=verdict["morse_index"], arclength=float(point.arclength), s=result.s, curvature=result.curvature,
        torsion=result.torsion, curvature_derivative=result.curvature_derivative, end_moments=result.end_moments,
        force_fixed=result.force_fixed, w=point.w, tangent=point.tangent)


def _special(events, points) -> list:
    out = []
    for event in events:
        if event.kind not in ("limit_point", "branch_point"):
            continue
        k = min(max(event.index, 0), len(points) - 1)
        neighbour = points[min(k + 1, len(points) - 1)]
        out.append({"kind": "bifurcation" if event.kind == "branch_point" else "limit_point",
                    "load_factor": float(event.parameter), "after_point": int(k),
                    "load": float(0.5 * (points[k].load + neighbour.load)),
                    "end_displacement": float(0.5 * (points[k].end_displacement + neighbour.end_displacement)),
                    "morse_index_before": points[k].morse_index, "morse_index_after": neighbour.morse_index})
    return out


#: the first mesh of a path traced for a tolerance (``nodes`` unset); the documented paths' mesh
PATH_START_INTERVALS = 24


def trace_bistrip_path(applied_force=None, torsion_ends: str = "same", parameters: BistripParameters | None = None,
                       *, ends: str = "paper", load: float | None = None, shortening: float | None = None,
                       steps: int = 50, max_load_factor: float = 1.0, collocation: Collocation | None = None,
                       solver: SolverOptions | None = None, unload: bool = False, switch_branch: bool = False,
                       with_stability: bool = True, compare_direct: bool = True, progress=None,
                       check_contact: bool = True, **deprecated) -> BistripPath:
    """The path λ ↦ solution at λ times the load, for λ from 0 to ``max_load_factor`` in about ``steps`` steps.

    The problem is given as to :func:`symfold.solve_bistrip` (``applied_force``, ``torsion_ends``,
    ``parameters``, ``ends``, ``load``, ``shortening``), or as a ready ``BistripProblem`` in place of
    ``applied_force``. ``solver.tol`` (default ``accuracy.DEFAULT_TOL``): the field-error bound every point must
    meet. The path is traced on ``collocation.intervals`` intervals (default ``PATH_START_INTERVALS``; degree 5,
    graded ``accuracy.DEFAULT_GRADING`` unless given). With ``intervals`` unset, or
    ``tol`` given, a point whose bound misses ``tol`` is refined where it fails: re-solved (Newton at its load)
    on doubled meshes until its bound meets it, and its fields replaced by the refined solution's (its
    stability stays the traced mesh's). ``intervals`` alone: the points are checked, not refined. The old keywords
    ``nodes``, ``degree``, ``scheme``, ``grading``, ``tol`` still work for one release (DeprecationWarning).
    ``check_contact``: every point tested for the strips' contact (``symfold.bistrip.contact``: ``admissible``,
    ``gap``; an inadmissible point's ``stable`` is None) and the first contact located (``first_contact``).
    """
    if isinstance(applied_force, BistripProblem):
        problem = applied_force
    else:
        problem = BistripProblem.build(applied_force, torsion_ends, parameters, ends, load, shortening)
    collocation, solver = strategy.from_keywords("trace_bistrip_path", collocation, solver, deprecated,
                                                 ("nodes", "degree", "scheme", "grading", "tol"))
    solver.check_unused("trace_bistrip_path", "method", "solver_tol", "max_iterations", "hessian", "estimate_error")
    nodes, degree, scheme, grading = collocation.intervals, collocation.degree or 5, collocation.scheme, \
        collocation.grading
    tol = solver.tol
    steps = validate.integer(steps, "steps", low=1, high=100000)
    max_load_factor = validate.number(max_load_factor, "max_load_factor", positive=True)
    adaptive = nodes is None or tol is not None
    grading = bounds.DEFAULT_GRADING if grading is None else grading
    tol = bounds.DEFAULT_TOL if tol is None else validate.number(tol, "tol", positive=True)
    nodes = PATH_START_INTERVALS if nodes is None else validate.integer(nodes, "intervals", low=4,
                                                                          high=bounds.MAX_INTERVALS // 2)
    begin = time.perf_counter()
    path = _trace_on_mesh(problem, steps, max_load_factor, nodes, degree, scheme, grading, unload, switch_branch,
                          with_stability, compare_direct, progress)
    traced = path.solver.wall_time_s
    path, summary = _checked(path, problem, nodes, degree, scheme, grading, tol, adaptive)
    if not summary["met"]:
        summary["reason"] = (f"the fixed mesh of {nodes} intervals (nodes given)" if not adaptive else
                             f"the mesh limit of {bounds.MAX_INTERVALS} intervals") + ": " + summary["reason"]
    if check_contact:
        mesh_options = {"nodes": nodes, "degree": degree, "scheme": scheme, "grading": grading}
        path = check_contact_on_path(path, problem, mesh_options)
    info = dataclasses.replace(path.solver, wall_time_s=time.perf_counter() - begin)
    return dataclasses.replace(path, solver=info, accuracy={**summary, "trace_time_s": traced})


#: the fields of a path point that a refined solution replaces
REFINED_FIELDS = ("s", "curvature", "torsion", "curvature_derivative", "end_moments", "force_fixed", "end_to_end",
                  "energy", "end_displacement")


def _checked(path: BistripPath, problem, nodes, degree, scheme, grading, tol, refine_points):
    """The path with each point's field-error bound (refined where it misses ``tol`` when ``refine_points``), on
    the loading path, the unloading path and the switched branch alike, and the accuracy summary (worst bound,
    where, met)."""
    begin = time.perf_counter()
    options = solve_options(nodes, degree, scheme, "newton", grading=grading)
    mesh = Mesh(intervals=nodes, degree=degree, scheme=scheme, length=1.0, grading=grading)
    tally = {"failed": 0, "refined": 0}
    branches = {name: tuple(_checked_point(point, problem, mesh, path.solver, options, nodes, tol, refine_points,
                                           tally)
                            for point in getattr(path, name))
                for name in ("points", "unloading", "switched_branch")}
    checked = [p for name in branches for p in branches[name]]
    failed, refined = tally["failed"], tally["refined"]
    known = [(p.field_error, p.load_factor) for p in checked if p.field_error is not None]
    worst, where = max(known) if known else (None, None)
    met = failed == 0 and worst is not None and worst <= tol
    reason = "" if met else (f"{failed} point(s) do not persist on twice their intervals" if failed else
                             f"the worst field_error {worst:.2g} (at load factor {where:.4g}) exceeds the tolerance")
    summary = {"tol": float(tol), "met": bool(met), "worst_field_error": worst, "at_load_factor": where,
               "intervals": int(nodes), "refined_points": refined,
               "finest_intervals": max((p.intervals for p in checked), default=nodes), "unverified_points": failed,
               "reason": reason, "checked": "every point: the loading path, the unloading path, the switched branch",
               "check_time_s": time.perf_counter() - begin}
    return dataclasses.replace(path, **branches), summary


def _checked_point(point, problem, mesh, info, options, nodes, tol, refine_points, tally):
    """One path point with its field-error bound, re-solved on doubled meshes until it meets ``tol`` when
    ``refine_points`` (its fields then replaced by the refined solution's); ``tally`` counts the refined points
    and those that do not persist on twice their intervals."""
    current = result_from_vector(point.w, mesh, problem.scaled(point.load_factor), info,
                                 build_strips=False, light=True)
    here, bound = dict(options), None
    try:
        while True:
            fine = bounds.refine(current, here)
            bound = 2.0 * bounds.field_difference(current, fine)
            if bound <= tol or not refine_points or 4 * here["nodes"] > bounds.MAX_INTERVALS:
                break
            current, here = fine, dict(here, nodes=2 * here["nodes"])
    except SymfoldError:
        bound = None
        tally["failed"] += 1
    changes = {"field_error": bound, "intervals": here["nodes"]}
    if here["nodes"] != nodes:
        tally["refined"] += 1
        changes.update({name: getattr(current, name) for name in REFINED_FIELDS})
        if problem.ends != "paper":
            changes["load"] = float(current.load)
    return dataclasses.replace(point, **changes)


def _trace_on_mesh(problem, steps, max_load_factor, nodes, degree, scheme, grading, unload, switch_branch,
                   with_stability, compare_direct, progress) -> BistripPath:
    begin = time.perf_counter()
    mesh_options = {"nodes": nodes, "degree": degree, "scheme": scheme, "grading": grading}
    target = problem.scaled(max_load_factor)
    check_load_size(target, "max_load_factor")
    curve = LoadCurve(target, **mesh_options)
    parameter_step = 1.0 / steps  # λ on this curve is the fraction of max_load_factor
    first, start_info = None, {}
    try:
        start = leave_unloaded_state(curve)
        first = start.point
        start_info = {"kind": start.kind, "from": "the unloaded uniform state" if start.kind == "regular" else
                      "a branch point on the family of unloaded equilibria", **start.detail}
    except SolverError as failure:
        start_info = {"kind": "not_from_zero", "reason": str(failure)}
    if first is not None:
        walk = follow(curve, first, target=1.0, parameter_step=parameter_step, max_steps=4 * steps + 20,
                      stop_below=-parameter_step, progress=progress)
        _refuse_if_unloaded(walk, start_info, max_load_factor)
        crossing = [start.branch_point] if start_info["kind"] == "branch_point" else []
        points_raw = crossing + walk.points
        events, stop = walk.events, walk.stop_reason
    else:
        # the branch through the solution at λ = 1 (max_load_factor), reached via the admitted part of the load
        point, reached_curve, legs = reach(problem.scaled(1.0), **mesh_options)
        through = CurvePoint(point.w, 1.0 / max_load_factor, np.zeros(curve.n + 1))
        tangent, test = curve.arclength.tangent(through.w, through.parameter)
        down = follow(curve, CurvePoint(through.w, through.parameter, -tangent, 0.0, 0, -test), target=0.0,
                      parameter_step=parameter_step, max_steps=4 * steps + 20)
        start_info.update({"kind": "branch_through_the_load", "from": f"{down.stop_reason} at load fraction "
                           f"{down.points[-1].parameter * max_load_factor:.4g}",
                           "legs": [leg.summary() for leg in legs]})
        lowest = down.points[-1]
        up = follow(curve, CurvePoint(lowest.w, lowest.parameter, -lowest.tangent, 0.0, 0, -lowest.branch_test),
                    target=1.0, parameter_step=parameter_step, max_steps=8 * steps + 40, progress=progress)
        points_raw, events, stop = up.points, up.events, up.stop_reason
    points = [_point(curve, p, mesh_options, with_stability and problem.ends != "paper") for p in points_raw]
    points = [_rescale(p, max_load_factor) for p in points]
    special = _special(events, points)
    for item in special:
        item["load_factor"] *= max_load_factor
    unloading, difference = (), None
    if unload and len(points_raw) > 1:
        unloading, difference = _unload(curve, points_raw, parameter_step, mesh_options, with_stability and
                                        problem.ends != "paper", max_load_factor)
    switched = ()
    if switch_branch:
        switched = _switch(curve, events, parameter_step, steps, mesh_options, with_stability and
                           problem.ends != "paper", max_load_factor)
    comparison = _compare_direct(problem, points_raw, curve, max_load_factor, mesh_options) if compare_direct else {}
    counters = curve.arclength.counters
    info = SolverInfo(status=stop, success=stop == "reached", iterations=counters["newton_iterations"],
                      wall_time_s=time.perf_counter() - begin, nodes=nodes,
                      extra={"method": f"collocation (degree {degree}) + pseudo-arclength continuation in the load "
                                       "factor", **counters, "steps": len(points) - 1})
    note = ("" if problem.ends != "paper" else "the paper's end conditions derive from no potential: stability "
            "(the second variation of an energy) is not defined; branch points are still detected")
    return BistripPath(ends=problem.ends, control=problem.control if problem.ends != "paper" else "force",
                       applied_force=tuple(problem.applied_force), torsion_ends=problem.torsion_ends,
                       value=problem.value, parameters=problem.parameters, max_load_factor=float(max_load_factor),
                       points=tuple(points), special_points=tuple(special), start=start_info, stop_reason=stop,
                       solver=info, unloading=tuple(unloading), loading_unloading_difference=difference,
                       switched_branch=tuple(switched), direct_comparison=comparison, stability_note=note,
                       fold_ends=problem.fold_ends)


#: a path whose load factor never exceeds this fraction of the target load has not left zero load
UNLOADED_FRACTION = 1e-8


def _refuse_if_unloaded(walk, start_info: dict, max_load_factor: float) -> None:
    """Raise SolverError (status ``stayed_on_unloaded_family``) when the walk's load never left zero: every
    point's |λ| at most ``UNLOADED_FRACTION`` of the target load. Such a walk follows equilibria of zero load
    (the family of unloaded equilibria the paper's ends admit, see ``symfold.bistrip.unloaded``), not a path."""
    largest = max(abs(p.parameter) for p in walk.points)
    if len(walk.points) < 2 or largest > UNLOADED_FRACTION:
        return
    entered = (f"the branch entered at the branch point on the family at offset {start_info['family_offset']:.3g} "
               "(the first-order bifurcation equation's zero nearest the uniform state)"
               if start_info.get("kind") == "branch_point" else "the curve through the unloaded uniform state")
    raise SolverError(
        f"the path did not leave zero load: {len(walk.points) - 1} steps along {entered} stayed at load factor "
        f"|lambda| <= {largest * max_load_factor:.2g} (stop: {walk.stop_reason}), i.e. they walked along a family of "
        "unloaded equilibria and no branch left it on the route tried (the paper's ends kappa'a = -kappa'b admit "
        "a family of unloaded states; where a second family crosses it, the first-order bifurcation equation "
        "does not select the loaded branch)", status="stayed_on_unloaded_family",
        hint="solve the load itself (without --path) or list its equilibria with --all-branches")


def _rescale(point: BistripPathPoint, factor: float) -> BistripPathPoint:
    return dataclasses.replace(point, load_factor=point.load_factor * factor)


def _unload(curve, points_raw, parameter_step, mesh_options, with_stability, factor):
    """Trace back from the last point to λ = 0 and compare with the loading path at its own load factors."""
    last = points_raw[-1]
    back = follow(curve, CurvePoint(last.w, last.parameter, -last.tangent, 0.0, 0, -last.branch_test), target=0.0,
                  parameter_step=parameter_step, max_steps=4 * len(points_raw) + 20)
    unloading = [_rescale(_point(curve, p, mesh_options, with_stability), factor) for p in back.points]
    # compare: land the unloading curve on each loading point's λ from the nearest unloading point (same
    # branch, same discrete system), then the states must agree to the corrector's tolerance
    difference = 0.0
    for p in points_raw[1:-1]:
        nearest = min(back.points, key=lambda q: abs(q.parameter - p.parameter) + abs(
            float(np.linalg.norm(q.w - p.w))) / np.sqrt(p.w.size))
        landed = curve.arclength.land(nearest, p.parameter)
        if landed is None:
            continue
        difference = max(difference, float(np.max(np.abs(landed.w - p.w))))
    return unloading, difference


def _switch(curve, events, parameter_step, steps, mesh_options, with_stability, factor):
    branch = next((e for e in events if e.kind == "branch_point" and "bracket" in e.detail), None)
    if branch is None:
        return ()
    low, high = branch.detail["bracket"]
    switched = curve.arclength.switch_branch(low, high, 2 * parameter_step, prefer_parameter_sign=1.0)
    walk = follow(curve, switched, target=1.0, parameter_step=parameter_step, max_steps=2 * steps)
    return [_rescale(_point(curve, p, mesh_options, with_stability), factor) for p in walk.points]


def _compare_direct(problem, points_raw, curve, factor, mesh_options) -> dict:
    """The path's end against the direct solve of the same load (λ = max_load_factor), when both exist."""
    last = points_raw[-1]
    if abs(last.parameter - 1.0) > 1e-9:
        return {"note": "the path did not reach max_load_factor"}
    try:
        direct = solve_problem(problem.scaled(factor), build_strips=False, **solve_options(**mesh_options))
    except SymfoldError as failure:
        return {"note": f"the direct solve from the default guess fails ({failure.__class__.__name__})"}
    end = curve.result(last)
    return {"max_curvature_difference": float(np.max(np.abs(end.curvature - direct.curvature))),
            "max_torsion_difference": float(np.max(np.abs(end.torsion - direct.torsion))),
            "direct_status": direct.solver.status}


def check_path_problem(problem: BistripProblem):
    if problem.load_size == 0:
        raise SpecError("force" if problem.ends == "paper" else problem.control,
                        "a path needs a non-zero load to scale")


__all__ = ["BistripPath", "BistripPathPoint", "Event", "Unreachable", "check_path_problem", "trace_bistrip_path"]
