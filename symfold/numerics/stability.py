"""Stability along a path: special points, and where a trivial state loses stability.

A change of the Morse index along the path together with a sign change of dp/ds is a limit point
(fold) of ``p``; a change of the Morse index without one is a bifurcation; a sign change of dP/ds
is a limit point of the load. On a trivial branch (a state that is an equilibrium for every load)
the loads at which it loses stability are the linearised (Euler) buckling loads.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symfold.errors import SolverError
from symfold.results import Result


@dataclass(frozen=True)
class SpecialPoint(Result):
    """A limit point of the parameter or of the load, or a bifurcation, between two path points."""

    kind: str  # "limit_point" | "load_limit_point" | "bifurcation"
    after_index: int  # between points[after_index] and points[after_index + 1]
    arclength: float
    parameter: float
    load: float
    morse_index_before: int
    morse_index_after: int


def trivial_branch_multipliers(system, w, parameter, load) -> np.ndarray:
    """λ on a trivial state for a given load: J_wᵀ λ = −∇E with λᵀ ∂g/∂p = load (least norm)."""
    z = system.pack(w, np.zeros(system.m), parameter)
    jac = system.jacobian(z).toarray()
    constraint_jacobian = jac[system.n: system.n + system.m, : system.n]
    gradient = system.residual(z)[: system.n]
    gp = system.parameter_jacobian(w, parameter)
    matrix = np.vstack([constraint_jacobian.T, gp[None, :]])
    rhs = np.concatenate([-gradient, [load / system.problem.load_scale]])
    lam, *_ = np.linalg.lstsq(matrix, rhs, rcond=None)
    if np.max(np.abs(matrix @ lam - rhs)) > 1e-8 * (1 + abs(load)):
        raise SolverError("the given state is not an equilibrium for any load", status="not_an_equilibrium")
    return lam


def trivial_branch_bifurcation(system, w, parameter, load_low, load_high, tolerance=1e-10):
    """Smallest load in [low, high] where the trivial state loses stability (Morse index 0 → ≥ 1), by
    bisection on the sparse inertia (for reduced Hessians without zero modes)."""
    def index(load):
        lam = trivial_branch_multipliers(system, w, parameter, load)
        return system.morse_index(system.pack(w, lam, parameter))
    if index(load_low) != 0:
        raise SolverError(f"the trivial state is already unstable at load {load_low}", status="unstable_at_low")
    if index(load_high) == 0:
        return None
    low, high = float(load_low), float(load_high)
    while high - low > tolerance * max(1.0, abs(high)):
        mid = 0.5 * (low + high)
        if index(mid) == 0:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)

def trivial_branch_critical_loads(system, w, parameter, count: int = 3, zero_tolerance: float = 1e-9):
    """The loads at which the trivial state w (an equilibrium for every load) loses stability.

    On the trivial branch λ(P) is affine in P, so the reduced Hessian is R0 + P R1 (Z fixed, A does not
    depend on λ). Modes on which both vanish (degrees of freedom without stiffness at the trivial
    state, e.g. a generator field where κn = 0) are projected out; the rest is the symmetric-definite
    eigenproblem R1 v = −μ R0 v with R0 = L Lᵀ, and the critical loads are P = 1/μ for μ > 0, the
    linearised (Euler) buckling loads of the discretisation. Dense; for small meshes.
    """
    from scipy.linalg import cholesky, eigh, null_space, solve_triangular

    lam0 = trivial_branch_multipliers(system, w, parameter, 0.0)
    lam1 = trivial_branch_multipliers(system, w, parameter, 1.0) - lam0
    n = system.n
    jac0 = system.jacobian(system.pack(w, lam0, parameter)).toarray()
    jac1 = system.jacobian(system.pack(w, lam0 + lam1, parameter)).toarray()
    basis = null_space(jac0[n:n + system.m, :n])
    r0 = basis.T @ jac0[:n, :n] @ basis
    r1 = basis.T @ (jac1[:n, :n] - jac0[:n, :n]) @ basis
    r0, r1 = 0.5 * (r0 + r0.T), 0.5 * (r1 + r1.T)
    scale = max(np.abs(r0).max(), np.abs(r1).max(), 1e-300)
    stacked = np.vstack([r0, r1]) / scale
    u, sv, vt = np.linalg.svd(stacked, full_matrices=True)
    rank = int(np.sum(sv > zero_tolerance))
    keep = vt[:rank].T  # orthogonal complement of the common null space
    k0, k1 = keep.T @ r0 @ keep, keep.T @ r1 @ keep
    try:
        chol = cholesky(k0, lower=True)
    except np.linalg.LinAlgError:
        raise SolverError("the trivial state is not stable at zero load", status="unstable_at_zero_load") from None
    middle = solve_triangular(chol, solve_triangular(chol, k1, lower=True).T, lower=True)
    mu = eigh(0.5 * (middle + middle.T), eigvals_only=True)
    negative = np.sort(-mu[mu < 0])[::-1]  # R0 + P R1 singular at P = 1/(−μ)
    loads = np.sort(1.0 / negative)[:count] * system.problem.load_scale
    return loads, {"null_space_dimension": int(basis.shape[1]), "zero_modes": int(basis.shape[1] - rank)}



def _quadratic_extremum(x, y):
    """Abscissa and value of the extremum of the parabola through three points."""
    a, b, c = np.polyfit(x, y, 2)
    if a == 0:
        return None
    xe = -b / (2 * a)
    return xe, np.polyval([a, b, c], xe)


def detect_special_points(points) -> list:
    """Limit points of p and of the load (extrema along the path) and bifurcations.

    A limit point of p is an interior extremum of p(s) (dp/ds changes sign), located by the
    parabola through the three points around it; likewise for the load. A bifurcation is a change
    of the Morse index away from any limit point of p.
    """
    out = []
    s = np.array([p.arclength for p in points])
    par = np.array([p.parameter for p in points])
    load = np.array([p.load for p in points])
    index = np.array([p.morse_index for p in points])
    fold_at = set()
    for k in range(1, len(points) - 1):
        window = slice(k - 1, k + 2)
        for kind, values in (("limit_point", par), ("load_limit_point", load)):
            if (values[k] - values[k - 1]) * (values[k + 1] - values[k]) < 0:
                xe = _quadratic_extremum(s[window], values[window])
                if xe is None or not (s[k - 1] <= xe[0] <= s[k + 1]):
                    xe = (s[k], values[k])
                sk = float(xe[0])
                other = load if kind == "limit_point" else par
                pk, lk = (float(xe[1]), float(np.interp(sk, s[window], other[window]))) if kind == "limit_point" \
                    else (float(np.interp(sk, s[window], other[window])), float(xe[1]))
                out.append(SpecialPoint(kind, k, sk, pk, lk, int(index[k - 1]), int(index[k + 1])))
                if kind == "limit_point":
                    fold_at.update((k - 1, k))
    for k in range(len(points) - 1):
        if index[k] != index[k + 1] and k not in fold_at:
            sk = 0.5 * (s[k] + s[k + 1])
            out.append(SpecialPoint("bifurcation", k, float(sk), float(0.5 * (par[k] + par[k + 1])),
                                    float(0.5 * (load[k] + load[k + 1])), int(index[k]), int(index[k + 1])))
    return sorted(out, key=lambda sp: sp.arclength)
