"""Collocation of the regular bistrip system (y = (θ, θ′, τ, M1, M2, N)) with the paper's ends, solved by Newton.

The same Gauss collocation as ``symfold.bistrip.transcription`` on the right-hand side of
``generated.bistrip_regular``; the end conditions of eq:bvp in these coordinates are κ(θa) = κ(θb),
κ′a = −κ′b, τa = ±τb, M1(0) = M2(0) = 0 (now plain state entries) and N(0) = N0. No bound on κ: a strip's
normal curvature may change sign. A step in the load (``continue_load``) solves the system at λ N0
from the previous solution, halving the step where Newton fails.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import splu

from symfold.bistrip.jacobian import parameter_symbols
from symfold.bistrip.regular import FOLD_ANGLE, MOMENT, REGULAR_FORCE, REGULAR_TORSION, kinematics, regular_state
from symfold.generated import bistrip_regular as generated_regular
from symfold.mechanics.collocation import Mesh
from symfold.results import Result

STATE_SIZE = 8


@lru_cache(maxsize=8)
def _system(intervals: int, degree: int, scheme: str, grading: float):
    """(mesh, residual Function g(w, p), Jacobian Function dg/dw) of the regular collocation system."""
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    w = ca.SX.sym("w", STATE_SIZE * (n_nodes + n_colloc))
    Xn = ca.reshape(w[: STATE_SIZE * n_nodes], STATE_SIZE, n_nodes)
    Xc = ca.reshape(w[STATE_SIZE * n_nodes:], STATE_SIZE, n_colloc)
    p, part = parameter_symbols()
    length, params, geodesic = part["length"], part["parameters"], part["geodesic"]
    f = generated_regular.bistrip_regular_rhs().map(n_colloc)
    F = length * f(Xc, ca.repmat(params, 1, n_colloc), ca.repmat(geodesic, 1, n_colloc))
    kin = generated_regular.bistrip_regular_kinematics()
    ka = kin(Xn[:, 0], params, geodesic)[0]
    kb = kin(Xn[:, -1], params, geodesic)[0]
    xa, xb = Xn[:, 0], Xn[:, -1]
    ends = ca.vertcat(ka[0] - kb[0], ka[1] + kb[1], xa[REGULAR_TORSION] - part["torsion_sign"] * xb[REGULAR_TORSION],
                      xa[MOMENT[0]], xa[MOMENT[1]], xa[REGULAR_FORCE] - part["force0"])
    g = ca.vertcat(mesh.defects(Xn, Xc, F), ends)
    return (mesh, ca.Function("bistrip_regular_residual", [w, p], [g]),
            ca.Function("bistrip_regular_jacobian", [w, p], [ca.jacobian(g, w)]))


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
    mesh = _system(intervals, degree, scheme, grading)[0]
    return np.concatenate([mesh.nodes, mesh.collocation_stations.reshape(-1)]) * length


def vector_from_solution(result, intervals: int, degree: int, scheme: str = "legendre", grading: float = 0.0):
    """The regular unknowns w of an Appendix-B ``BistripResult`` (its dense output mapped to y)."""
    s = stations(intervals, degree, scheme, grading, result.parameters.length)
    y = regular_state(result.states_at(s), result.parameters)
    n_nodes = intervals + 1
    return np.concatenate([y[:, :n_nodes].ravel(order="F"), y[:, n_nodes:].ravel(order="F")])


def newton(w0, p, intervals, degree, scheme="legendre", grading=0.0, tol=1e-10, max_iterations=30):
    """Damped Newton on the regular collocation system; returns (w, max|g|, iterations, converged)."""
    _, residual, jacobian = _system(intervals, degree, scheme, grading)
    w = np.asarray(w0, dtype=float).copy()
    g = np.asarray(residual(w, p)).ravel()
    norm = np.max(np.abs(g))
    for iteration in range(1, max_iterations + 1):
        if norm <= tol:
            return w, norm, iteration - 1, True
        J = sps.csc_matrix(jacobian(w, p).sparse())
        try:
            step = splu(J).solve(-g)
        except RuntimeError:  # singular Jacobian
            return w, norm, iteration, False
        t = 1.0
        while t > 1e-4:
            trial = w + t * step
            g_trial = np.asarray(residual(trial, p)).ravel()
            n_trial = np.max(np.abs(g_trial))
            if np.isfinite(n_trial) and n_trial < (1 - 1e-4 * t) * norm:
                break
            t /= 2
        else:
            return w, norm, iteration, False
        w, g, norm = trial, g_trial, n_trial
    return w, norm, max_iterations, norm <= tol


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
    force_slice = slice(1 + 8 + 6, 1 + 8 + 6 + 3)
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
