"""Any load by continuation from zero: legs of the load path, diagnoses of the loads that cannot be reached."""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from symfold.bistrip.continuation import LoadCurve, Walk, follow
from symfold.bistrip.equations import collocation_residual
from symfold.bistrip.formulation import REGULAR
from symfold.bistrip.model import BistripResult
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.transcription import result_from_vector, solve_problem
from symfold.bistrip.unloaded import (
    Start,
    force_sensitivity,
    is_singular_start,
    leave_unloaded_state,
    near_null_space,
    unloaded_state,
)
from symfold.errors import SolverError
from symfold.numerics.arclength import CurvePoint
from symfold.results import SolverInfo

#: the stops that are physical limits of the load: a limit point, the fold
#: closing, the rigid model's moment singularity at a flat crossing, a solution the mesh does not resolve
PHYSICAL_REASONS = frozenset({"turned_back", "fold_closing", "moment_singularity", "not_mesh_converged"})


@dataclass
class Leg:
    """One straight stretch of the load path: from ``start_force``/value to ``end``, and how it went."""

    curve: LoadCurve
    start: Start | None
    walk: Walk

    def summary(self) -> dict:
        last = self.walk.points[-1]
        return {"from": self.curve.start.describe(), "to": self.curve.problem.describe(),
                "start": self.start.kind if self.start else "previous leg", "stop_reason": self.walk.stop_reason,
                "load_fraction_reached": float(last.parameter), "steps": len(self.walk.points) - 1,
                "events": [e.to_dict() for e in self.walk.events if e.kind != "reached"], **self.walk.detail}


class Unreachable(SolverError):
    """The continuation from zero load did not reach the load; carries the legs walked (for diagnosis)."""

    def __init__(self, message, status, legs):
        self.legs = legs
        self.reason = message
        super().__init__(message, status=status)


def _diagnosis(leg: Leg, fraction_offset: float = 0.0) -> str:
    walk, last = leg.walk, leg.walk.points[-1]
    reached = last.parameter
    limits = [e.parameter for e in walk.events if e.kind == "limit_point"]
    if "reason" in walk.detail:
        return f"on the leg {leg.curve.start.describe()} -> {leg.curve.problem.describe()}: {walk.detail['reason']}"
    if walk.stop_reason == "curvature_bound":
        station = walk.detail.get("station", float("nan"))
        why = (f"the crease curvature reaches |kappa_g| + margin at s = {station:.4g}: the bound of Appendix B's "
               "coordinates (alpha_i = arccos(kappa_g,i / kappa) in (0, pi)), where a strip's normal curvature "
               "passes zero, not a physical limit; the regular state (the solver's default, the signed fold "
               "angle theta) continues through it. Where that crossing is the "
               "mirror pair's flat state with M1 != 0 the rigid model's multipliers m12 + m22 = -M1 / sin(alpha_1) "
               "blow up: try --in-plane-stiffness")
    elif walk.stop_reason == "fold_closing":
        why = (f"the fold closes at s = {walk.detail['station']:.4g} (kappa = {walk.detail['curvature']:.4g}, beyond "
               f"{walk.detail['bound']:g} max|kappa_g|: theta -> 0 or -2 pi, the strips fold onto each other)")
    elif walk.stop_reason == "moment_singularity":
        why = (f"the walk stops at the flat crossing at s = {walk.detail['station']:.4g} (|sin theta| = "
               f"{walk.detail['sin_fold_angle']:.3g}) with M1 = {walk.detail['M1']:.3g} != 0: the rigid model's "
               "multipliers m12 + m22 = -M1 / sin(alpha_1) blow up there (its in-plane constraint's point "
               "singularity); try --in-plane-stiffness")
    elif walk.stop_reason == "turned_back":
        why = f"the branch turns back at a limit point (load fraction {max(limits, default=reached):.4g})"
    elif walk.stop_reason == "corrector_failed":
        why = "the Newton corrector failed at the smallest step"
    else:
        why = f"no arrival within {len(walk.points) - 1} steps"
    if limits and walk.stop_reason != "turned_back":
        why += f"; limit points of the load factor at {', '.join(f'{v:.4g}' for v in limits)}"
    return f"load fraction {reached:.4g} reached on the leg {leg.curve.start.describe()} -> " \
           f"{leg.curve.problem.describe()}: {why}"


def _walk_legs(plan, nodes, degree, scheme, grading, parameter_step, max_steps, progress):
    """Follow the legs of a plan [(LoadCurve or None, start problem)]; returns the legs and the end point."""
    legs, point = [], None
    for leg_curve, leg_start_problem in plan:
        if leg_curve is None:  # a later leg: from the previous leg's end to this leg's load
            leg_curve = LoadCurve(leg_start_problem[1], nodes=nodes, degree=degree, scheme=scheme, grading=grading,
                                  start=leg_start_problem[0], ends=legs[-1].curve.ends)
            tangent, test = leg_curve.arclength.tangent(point.w, 0.0)
            start, first_point = None, CurvePoint(point.w, 0.0, tangent, 0.0, 0, test)
        else:
            try:
                start = leave_unloaded_state(leg_curve, sign=1.0)
            except SolverError as failure:
                walk = Walk([unloaded_state(leg_curve)], [], failure.status, {"reason": failure.message})
                legs.append(Leg(leg_curve, None, walk))
                return legs, None
            first_point = start.point
        walk = follow(leg_curve, first_point, target=1.0, parameter_step=parameter_step, max_steps=max_steps,
                      stop_below=0.0, progress=progress)
        legs.append(Leg(leg_curve, start, walk))
        if walk.stop_reason != "reached":
            return legs, None
        point = walk.points[-1]
    return legs, point


def reach(problem: BistripProblem, *, nodes: int, degree: int = 5, scheme: str = "legendre", grading: float = 0.0,
          parameter_step: float = 0.05, max_steps: int = 400, progress=None,
          state: str = REGULAR) -> tuple[CurvePoint, LoadCurve, list]:
    """Continue from the unloaded state to ``problem``'s load; returns (the point at the load, its curve, legs).

    Regular unloaded state: λ from 0 to 1 along the load. Singular unloaded state (the paper's ends):
    first the branch that leaves the unloaded family where the bifurcation equation s(a) · N0 = 0 holds
    (``symfold.bistrip.unloaded``); if it has no zero on the family, or that branch does not reach the load,
    two legs: the part N0′ of the load that the equation admits at the uniform state (N0 without its
    components along the sensitivities s(0) of the uniform state's null directions), then from N0′ to N0.
    Raises :class:`Unreachable` naming the load fraction reached and why on every route tried. ``state``: the
    unknowns, the regular y (default) or Appendix B's x (a cross-check, ``symfold.bistrip.formulation``).
    """
    options = {"nodes": nodes, "degree": degree, "scheme": scheme, "grading": grading, "state": state}
    curve = LoadCurve(problem, **options)
    unloaded = unloaded_state(curve)
    routes = [[(curve, None)]]
    if problem.ends == "paper" and is_singular_start(curve, unloaded):
        null = near_null_space(curve, unloaded)
        sensitivities = np.array([force_sensitivity(curve, unloaded.w, psi) for _, psi, _ in null])
        force = np.asarray(problem.applied_force, dtype=float)
        basis, _ = np.linalg.qr(sensitivities.T)
        admitted = force - basis @ (basis.T @ force)
        if np.linalg.norm(admitted) > 1e-9 * np.linalg.norm(force) and \
                np.linalg.norm(admitted - force) > 1e-9 * np.linalg.norm(force):
            first = dataclasses.replace(problem, applied_force=tuple(float(v) for v in admitted))
            routes.append([(LoadCurve(first, **options), None), (None, (first, problem))])
    tried = []
    for plan in routes:
        legs, point = _walk_legs(plan, nodes, degree, scheme, grading, parameter_step, max_steps, progress)
        if point is not None:
            return point, legs[-1].curve, legs
        tried.append(legs)
    reasons = ["; then ".join(_diagnosis(leg) for leg in legs) for legs in tried]
    message = reasons[0] if len(reasons) == 1 else " | ".join(
        f"route {k + 1}: {text}" for k, text in enumerate(reasons))
    raise Unreachable(message, tried[0][-1].walk.stop_reason, [leg for legs in tried for leg in legs])


def solve_by_continuation(problem: BistripProblem, *, nodes: int, degree: int, scheme: str, grading: float,
                          solver_tol: float = 1e-10, build_strips: bool = True, direct_attempts=(),
                          **_) -> BistripResult:
    """The load reached by continuation from zero (``reach``), as a result whose solver info lists the legs."""
    begin = time.perf_counter()
    try:
        point, curve, legs = reach(problem, nodes=nodes, degree=degree, scheme=scheme, grading=grading)
    except Unreachable as failure:
        attempts = "; ".join(f"{a['method']}: {a['status']}" for a in direct_attempts)
        prefix = f"the direct solve failed ({attempts}) and " if attempts else ""
        raise Unreachable(f"{prefix}the continuation from zero load did not reach {problem.describe()}: "
                          f"{failure.reason}", failure.status, failure.legs) from None
    residual = np.asarray(collocation_residual(nodes, degree, scheme, grading, curve.ends)(
        point.w, curve.parameters_at(1.0))).ravel()
    info = SolverInfo(status="Solve_Succeeded", success=True,
                      iterations=sum(leg.curve.arclength.counters["newton_iterations"] for leg in legs),
                      wall_time_s=time.perf_counter() - begin, nodes=nodes,
                      extra={"method": f"collocation ({scheme}, degree {degree}) + continuation from zero load "
                                       f"(pseudo-arclength, {len(legs)} leg{'s' if len(legs) > 1 else ''})",
                             "degree": degree, "grading": grading,
                             "route": "continuation", "constraint_violation": float(np.max(np.abs(residual))),
                             "end_conditions": curve.ends.kind, "attempts": list(direct_attempts),
                             "legs": [leg.summary() for leg in legs], "solver_tol": solver_tol})
    return result_from_vector(point.w, curve.mesh, problem, info, build_strips, state=curve.ends.state)


#: the second route's anchor: the paper's mode 2 load (Fig. 6), τ ≡ 0 there, so both torsion conditions hold
ANCHOR_FORCE = (-0.08, 0.0, 0.0)
#: the second route's mesh (the mode-2 solution and the walk to the load): 24 intervals graded 0.5
ANCHOR_MESH = {"nodes": 24, "grading": 0.5}


def reach_from_anchor(problem: BistripProblem, *, degree: int = 5, scheme: str = "legendre", solver_options=None,
                      parameter_step: float = 0.05, max_steps: int = 400) -> BistripResult:
    """The second route: the straight load line from the paper's mode 2 (N0 = (−0.08, 0, 0)) to ``problem``.

    For the paper's ends only (mode 2 solves both torsion conditions). Mode 2 is solved directly on
    ``ANCHOR_MESH`` and the load walked from it by pseudo-arclength; returns the solution at the load on that
    mesh, or raises :class:`Unreachable` with where the walk stopped.
    """
    if problem.ends != "paper":
        raise SolverError("the second route (from the paper's mode 2) is for the paper's end conditions",
                          status="not_applicable")
    anchor = dataclasses.replace(problem, applied_force=ANCHOR_FORCE)
    mesh = dict(ANCHOR_MESH, degree=degree, scheme=scheme)
    options = dict(solver_options or {}, **mesh)
    begin = time.perf_counter()
    anchor_result = solve_problem(anchor, build_strips=False, **options)
    curve = LoadCurve(problem, start=anchor, guess=anchor_result, **mesh)
    corrected = curve.arclength.correct(curve.guess, 0.0, np.append(np.zeros(curve.n), 1.0), fix_parameter=True)
    if corrected is None:
        raise Unreachable("the mode-2 solution is not a solution of the load line's equations", "corrector_failed", [])
    tangent, test = curve.arclength.tangent(corrected[0], 0.0)
    tangent = tangent if tangent[-1] > 0 else -tangent
    walk = follow(curve, CurvePoint(corrected[0], 0.0, tangent, 0.0, 0, test), target=1.0,
                  parameter_step=parameter_step, max_steps=max_steps, stop_below=0.0)
    leg = Leg(curve, None, walk)
    if walk.stop_reason != "reached":
        raise Unreachable(_diagnosis(leg), walk.stop_reason, [leg])
    info = SolverInfo(status="Solve_Succeeded", success=True,
                      iterations=curve.arclength.counters["newton_iterations"],
                      wall_time_s=time.perf_counter() - begin, nodes=mesh["nodes"],
                      extra={"method": f"collocation ({scheme}, degree {degree}) + continuation from the paper's "
                                       "mode 2 (pseudo-arclength, the straight load line)",
                             "degree": degree, "grading": mesh["grading"], "route": "from_mode_2",
                             "end_conditions": curve.ends.kind, "legs": [leg.summary()]})
    return curve.result(walk.points[-1], info=info)
