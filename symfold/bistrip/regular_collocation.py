"""Newton and load steps on the regular bistrip system (y = (θ, θ′, τ, M1, M2, N)) with the paper's ends.

The collocation system is the solver's own (``symfold.bistrip.equations.collocation_system`` with the
end conditions in the regular state, ``symfold.bistrip.formulation``): ends θa = θb, θ′a = −θ′b,
τa = ±τb, M1(0) = M2(0) = 0 (plain state entries) and N(0) = N0. No bound on κ: a strip's normal
curvature may change sign. A step in the load (``continue_load``) solves the system at λ N0 from the
previous solution, halving the step where Newton fails.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symfold.bistrip.backends.newton import damped_newton
from symfold.bistrip.ends import PAPER
from symfold.bistrip.equations import collocation_system
from symfold.bistrip.jacobian import P_SIZES
from symfold.bistrip.regular import FOLD_ANGLE, kinematics, regular_states_at
from symfold.numerics.collocation import Mesh
from symfold.results import Result

STATE_SIZE = 8


@dataclass(frozen=True)
class RegularSolution(Result):
    """A solution of the regular collocation system (or the last iterate, with ``converged`` False)."""

    s: np.ndarray
    states: np.ndarray  # (8, n) y at the mesh points
    converged: bool
    residual: float
    iterations: int
    load_factor: float
    min_normal_curvature: tuple  # per strip, over the mesh points
    multipliers_blow_up: bool


def stations(intervals: int, degree: int, scheme: str, grading: float, length: float):
    """Mesh points and collocation stations (in that order) of the regular system's unknowns."""
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    return np.concatenate([mesh.nodes, mesh.collocation_stations.reshape(-1)]) * length


def vector_from_solution(result, intervals: int, degree: int, scheme: str = "legendre", grading: float = 0.0):
    """The regular unknowns w of a ``BistripResult`` (its regular dense output, or its Appendix-B one mapped to y)."""
    y = regular_states_at(result, stations(intervals, degree, scheme, grading, result.parameters.length))
    n_nodes = intervals + 1
    return np.concatenate([y[:, :n_nodes].ravel(order="F"), y[:, n_nodes:].ravel(order="F")])


def newton(w0, p, intervals, degree, scheme="legendre", grading=0.0, tol=1e-10, max_iterations=30):
    """Damped Newton on the regular collocation system; returns (w, max|g|, iterations, converged)."""
    system = collocation_system(intervals, degree, scheme, grading, PAPER)
    w0 = np.asarray(w0, dtype=float)
    w, iterations, status = damped_newton(system, w0, p, np.full(w0.size, -np.inf), tol=tol,
                                          max_iterations=max_iterations)
    norm = float(np.max(np.abs(np.asarray(system.residual(w, p)).ravel())))
    return w, norm, iterations, status == "Solve_Succeeded"


def solution(w, p, problem, intervals, degree, scheme, grading, converged, norm, iterations, factor) -> RegularSolution:
    """The solution's fields at the mesh points, with the normal curvatures and the multipliers' flag."""
    n_nodes = intervals + 1
    y = w[: STATE_SIZE * n_nodes].reshape(n_nodes, STATE_SIZE).T
    k = kinematics(y, problem.parameters)
    s = stations(intervals, degree, scheme, grading, problem.parameters.length)[:n_nodes]
    return RegularSolution(s=s, states=y, converged=bool(converged), residual=float(norm), iterations=int(iterations),
                           load_factor=float(factor),
                           min_normal_curvature=tuple(float(v) for v in k.normal_curvature.min(axis=0)),
                           multipliers_blow_up=k.multipliers_blow_up)


def continue_load(problem, w_start, force_start, intervals, degree, scheme="legendre", grading=0.0,
                  step=0.05, min_step=1e-4, tol=1e-10):
    """Natural-parameter continuation of N(λ) = N_start + λ (N0 − N_start) from λ = 0 (w_start solves
    N_start) to λ = 1, the step halved where Newton fails or a station reaches sin θ = 0 (the fold closes).

    Returns (RegularSolution at the last λ reached, list of the λ reached)."""
    p0 = problem.parameter_vector()
    first = P_SIZES["length"] + P_SIZES["parameters"] + P_SIZES["geodesic"]
    force_slice = slice(first, first + P_SIZES["applied_force"])
    start, end = np.asarray(force_start, dtype=float), p0[force_slice].copy()
    factor, w, reached = 0.0, np.asarray(w_start, dtype=float), [0.0]
    norm, iterations = 0.0, 0
    while factor < 1.0 and step >= min_step:
        target = min(1.0, factor + step)
        p = p0.copy()
        p[force_slice] = start + target * (end - start)
        w_new, norm_new, it, ok = newton(w, p, intervals, degree, scheme, grading, tol)
        if ok and np.all(np.abs(np.sin(w_new[FOLD_ANGLE::STATE_SIZE])) > 1e-6):
            factor, w, norm, iterations = target, w_new, norm_new, it
            reached.append(factor)
            step *= 1.5
        else:
            step /= 2
    p = p0.copy()
    p[force_slice] = start + factor * (end - start)
    return (solution(w, p, problem, intervals, degree, scheme, grading, factor >= 1.0, norm, iterations, factor),
            reached)
