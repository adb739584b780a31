"""The bistrip collocation system as a curve in the load factor λ, and how to follow it.

A :class:`LoadCurve` is G(w, λ) = 0 for the load moving from ``start`` to ``problem`` (by default
``problem.scaled(λ)``: λ N0, λ P or λ d) on one mesh, handed to
``symfold.numerics.arclength.PseudoArclength``. :func:`follow` walks the curve to a target λ, passing
limit points of λ and recording limit points and branch points. How the curve leaves the unloaded
state is ``symfold.bistrip.unloaded``; reaching a given load from zero, ``symfold.bistrip.reach``.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse

from symfold.bistrip.equations import collocation_system
from symfold.bistrip.formulation import REGULAR, STATE_SIZE
from symfold.bistrip.model import CURVATURE, BistripResult
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.regular import kinematics as regular_kinematics
from symfold.bistrip.transcription import nlp_inputs, result_from_vector
from symfold.errors import SolverError
from symfold.numerics.arclength import CurvePoint, PseudoArclength
from symfold.numerics.collocation import Mesh
from symfold.results import SolverInfo

#: |dλ/dσ| below which the unloaded state's curve is taken to be a family of unloaded equilibria
FAMILY_SLOPE = 1e-4
#: max κ / max|κgi| beyond which a walk that cannot go on is said to stop where the fold closes (κ → ∞ as θ → 0
#: or −2π; the folds of the random set's solved loads stay below 4, docs/bistrip.md)
FOLD_CLOSING = 10.0
#: |sin θ| below which a walk that cannot go on, with M1 ≠ 0 there, is said to stop at the rigid model's moment
#: singularity (the flat crossing of the mirror pair, where m12 + m22 = −M1 / sin α1)
FLAT_CROSSING = 0.05


@dataclass
class Event:
    """Something met along the curve: a limit point of λ, a branch point, a bound, the target."""

    kind: str  # "limit_point" | "branch_point" | "unloaded_branch_point" | "reached" | ...
    parameter: float
    arclength: float
    index: int = -1  # the path point after which it happened
    detail: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"kind": self.kind, "load_factor": float(self.parameter), "arclength": float(self.arclength),
                "after_point": int(self.index), **self.detail}


class LoadCurve:
    """G(w, λ) = 0: the collocation equations on one mesh for the load moving from ``start`` (λ = 0, default:
    the unloaded problem) to ``problem`` (λ = 1) along a straight line in load space; in the regular state
    (default) or, as a cross-check, Appendix B's (``state``, ``symfold.bistrip.formulation``)."""

    def __init__(self, problem: BistripProblem, *, nodes: int, degree: int = 5, scheme: str = "legendre",
                 grading: float = 0.0, tol: float = 1e-10, guess=None, start: BistripProblem | None = None,
                 ends=None, state: str = REGULAR):
        self.problem = problem
        self.start = start if start is not None else problem.scaled(0.0)
        self.mesh = Mesh(intervals=nodes, degree=degree, scheme=scheme, length=1.0, grading=grading)
        self.options = {"nodes": nodes, "degree": degree, "scheme": scheme, "grading": grading}
        w0, lower, p0, chosen = nlp_inputs(self.mesh, self.start, guess, ends.state if ends else state)
        self.ends = ends if ends is not None else chosen
        self.guess = w0
        self.lower = lower
        self.system = collocation_system(nodes, degree, scheme, grading, self.ends)
        self.p0 = p0
        self.p1 = problem.parameter_vector() - p0
        self.n = w0.size
        # natural column order: the collocation Jacobian is block-banded and the border adds one row and column
        # (SuperLU factorises the bordered matrix of 40 intervals in 1.9 ms, 6.9 ms with COLAMD)
        self.arclength = PseudoArclength(self.evaluate, self.n, lower=lower, tol=tol, residual=self.residual,
                                         column_order="NATURAL")

    def problem_at(self, factor: float) -> BistripProblem:
        """The problem at λ on this curve (the load interpolated between ``start`` and ``problem``)."""
        force = ((1.0 - factor) * np.asarray(self.start.applied_force)
                 + factor * np.asarray(self.problem.applied_force))
        value = (1.0 - factor) * self.start.value + factor * self.problem.value
        return dataclasses.replace(self.problem, applied_force=tuple(float(v) for v in force), value=float(value))

    def parameters_at(self, factor: float) -> np.ndarray:
        return self.p0 + factor * self.p1

    def residual(self, w, factor):
        return np.array(self.system.residual(w, self.parameters_at(factor))).ravel()

    def evaluate(self, w, factor):
        p = self.parameters_at(factor)
        g, nonzeros = self.system.residual_and_jacobian(w, p)
        jacobian = sparse.csc_matrix((np.array(nonzeros).ravel(), self.system.jacobian_indices,
                                      self.system.jacobian_pointers), shape=(self.n, self.n))
        along = np.array(self.system.parameter_derivative(w, p, self.p1)).ravel()
        return np.array(g).ravel(), jacobian, along

    def result(self, point: CurvePoint, build_strips: bool = False, info: SolverInfo | None = None,
               light: bool = False) -> BistripResult:
        info = info or SolverInfo(status="continuation", success=True, iterations=point.iterations,
                                  wall_time_s=0.0, nodes=self.mesh.intervals)
        return result_from_vector(point.w, self.mesh, self.problem_at(point.parameter), info, build_strips,
                                  light=light, state=self.ends.state)

    def _states(self, w):
        """The unknowns (8, points) at the mesh points, then the collocation points, and their stations s."""
        nx = self.system.nx
        n_nodes = self.mesh.intervals + 1
        states = np.hstack([w[: nx * n_nodes].reshape(n_nodes, nx).T, w[nx * n_nodes:].reshape(-1, nx).T])
        stations = np.concatenate([self.mesh.nodes, self.mesh.collocation_stations.ravel()])
        return states[:STATE_SIZE], stations * self.problem.parameters.length

    def curvature_margin(self, w):
        """(min κ − (max|κgi| + margin), the arclength station where it is smallest): Appendix B's bound (none,
        +inf, for the regular state)."""
        states, stations = self._states(w)
        if self.ends.state == REGULAR:
            return float("inf"), float(stations[0])
        k = int(np.argmin(states[CURVATURE]))
        return float(states[CURVATURE, k] - self.problem.parameters.minimum_curvature), float(stations[k])

    def nearest_flat_crossing(self, w):
        """Regular state: (min |sin θ|, its station, M1 there): how near a station is to sin θ = 0, where the rigid
        model's multipliers m12, m22 blow up unless M1 = 0 (None for Appendix B's state)."""
        if self.ends.state != REGULAR:
            return None
        states, stations = self._states(w)
        sine = np.abs(np.sin(states[0]))
        k = int(np.argmin(sine))
        return float(sine[k]), float(stations[k]), float(states[3, k])

    def largest_curvature(self, w):
        """(max κ, its station, max κ / max|κgi|): κ grows without bound where the fold closes (θ → 0 or −2π)."""
        states, stations = self._states(w)
        parameters = self.problem.parameters
        kappa = (regular_kinematics(states, parameters).curvature if self.ends.state == REGULAR
                 else states[CURVATURE])
        kappa = np.where(np.isfinite(kappa), kappa, np.inf)
        k = int(np.argmax(kappa))
        return float(kappa[k]), float(stations[k]), float(kappa[k] / max(map(abs, parameters.geodesic_curvatures)))


def _moment_singularity(curve: LoadCurve, w) -> bool:
    """The last point has a station within FLAT_CROSSING of sin θ = 0 with M1 ≠ 0 (the rigid model's multipliers
    grow like M1 / sin θ there)."""
    near = curve.nearest_flat_crossing(w)
    if near is None:
        return False
    parameters = curve.problem.parameters
    scale = max(parameters.bending_stiffness) * max(map(abs, parameters.geodesic_curvatures))
    return near[0] < FLAT_CROSSING and abs(near[2]) > 1e-6 * scale


def unloaded_point(curve: LoadCurve) -> CurvePoint:
    """The unloaded uniform state on ``curve``'s mesh, solved at λ = 0 by Newton from the uniform guess:
    (w, corrector iterations)."""
    arclength = curve.arclength
    unit_parameter = np.zeros(curve.n + 1)
    unit_parameter[-1] = 1.0
    corrected = arclength.correct(curve.guess, 0.0, unit_parameter, fix_parameter=True)
    if corrected is None:
        raise SolverError("the unloaded uniform state does not solve the collocation equations at zero load",
                          status="unloaded_state_failed")
    w, _, iterations = corrected
    return w, iterations


@dataclass
class Walk:
    """Points along the curve from a start, what was met, and why the walk stopped."""

    points: list
    events: list
    stop_reason: str
    detail: dict = field(default_factory=dict)


def follow(curve: LoadCurve, start: CurvePoint, *, target: float, parameter_step: float, max_steps: int = 400,
           min_step: float = 1e-7, stop_below: float | None = None, locate: bool = True, progress=None) -> Walk:
    """Walk the curve from ``start`` until λ reaches ``target`` (landing exactly), passing limit points.

    Each step aims at a change of λ of ``parameter_step`` (arclength Δλ/|dλ/dσ|, capped at 4 Δλ in the
    metric); failed corrections halve the step. Stops: "reached", "turned_back" (λ crossed
    ``stop_below`` after a limit point), "fold_closing" (the step that failed has κ above ``FOLD_CLOSING``
    times max|κgi|: the fold closes, θ → 0 or −2π), "moment_singularity" (a station within ``FLAT_CROSSING``
    of sin θ = 0 with M1 ≠ 0: the rigid model's multipliers blow up), "curvature_bound" (Appendix B's state only: κ at
    |κg| + margin, the bound of its coordinates, not of the physics, detail cause "coordinate_bound"; the
    regular state, the default, has no such bound), "corrector_failed", "max_steps". Limit points (sign
    change of dλ/dσ) and branch
    points (sign change of the branch test, located by bisection when ``locate``) are recorded as events.
    """
    arclength = curve.arclength
    points, events = [start], []
    point = start
    direction = np.sign(target - start.parameter) or 1.0
    cap = 4.0 * abs(parameter_step)
    scale = 1.0
    reason, detail = "max_steps", {}
    for _ in range(max_steps):
        slope = abs(point.tangent[-1]) * np.sqrt(arclength.weights[1])
        ds = min(abs(parameter_step) / max(slope, 1e-12), cap) * scale
        new = arclength.step(point, ds)
        if new is None:
            margin, station = curve.curvature_margin(point.w + ds * point.tangent[:-1])
            scale *= 0.5
            if ds * 0.5 < min_step:
                margin_now, station_now = curve.curvature_margin(point.w)
                kappa, kappa_station, ratio = curve.largest_curvature(point.w + ds * point.tangent[:-1])
                if ratio > FOLD_CLOSING:
                    reason, detail = "fold_closing", {"station": kappa_station, "curvature": kappa,
                                                      "bound": FOLD_CLOSING, "cause": "fold_closing"}
                elif _moment_singularity(curve, point.w):
                    sine, station, moment = curve.nearest_flat_crossing(point.w)
                    reason, detail = "moment_singularity", {"station": station, "sin_fold_angle": sine, "M1": moment,
                                                            "cause": "moment_singularity"}
                elif margin < 0 or margin_now < 1e-3 * curve.problem.parameters.minimum_curvature:
                    reason, detail = "curvature_bound", {"station": station, "margin": margin_now,
                                                         "cause": "coordinate_bound"}
                else:
                    reason = "corrector_failed"
                break
            continue
        scale = min(1.0, scale * 2.0) if new.iterations <= 3 else scale
        index = len(points) - 1
        if np.sign(new.tangent[-1]) != np.sign(point.tangent[-1]):
            events.append(Event("limit_point", max(point.parameter, new.parameter, key=lambda v: direction * v),
                                new.arclength, index))
        if new.branch_test != point.branch_test and point.branch_test != 0 and new.branch_test != 0:
            low, high = arclength.locate_branch_point(point, new) if locate else (point, new)
            events.append(Event("branch_point", 0.5 * (low.parameter + high.parameter),
                                0.5 * (low.arclength + high.arclength), index,
                                detail={"bracket": (low, high)}))
        crossed = (new.parameter - target) * (point.parameter - target) <= 0
        if crossed:
            landed = arclength.land(new if abs(new.parameter - target) < abs(point.parameter - target) else point,
                                    target)
            if landed is not None:
                points.append(landed)
                reason = "reached"
                break
        points.append(new)
        if progress is not None:
            progress(len(points) - 1)
        if stop_below is not None and direction * (new.parameter - stop_below) < 0:
            reason = "turned_back"
            break
        point = new
    return Walk(points, events, reason, detail)


