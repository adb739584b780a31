"""Error bounds of a traced load–shortening path, point by point (the accuracy issue, for ``symfold path``).

Each point's load carries one bound, ``load_coefficient_error``, the sum of

* the discretisation error: the same problem solved on the mesh of half the intervals at exactly the
  point's shortening (IPOPT, warm-started from the previous point on that mesh), turned into a grid
  convergence index 3 |c_N − c_{N/2}|/(2^p − 1), p the scheme's order capped at
  :data:`symfold.mechanics.buckling.ORDER_CAP` (two meshes: Roache's safety factor 3);
* the solver's stopping error: each point is polished by Newton steps on the KKT system at its
  shortening (δz = −K⁻¹F); the load change of the last step, load_scale · (∂g/∂p)ᵀ δλ, is the
  first-order error left.

No shortening extrapolation enters: the load at a point is the multiplier at that shortening.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse.linalg as sparse_linalg

from symfold.errors import SolverError


def polish(continuation, points, steps: int = 3):
    """Newton steps on the KKT system at fixed shortening at each point (the continuation's correctors stop at
    ~1e-9); returns the polished points and, per point, the load change of the last step (its remaining
    first-order error; None where the KKT matrix is singular, e.g. at a bifurcation)."""
    import dataclasses

    out, errors = [], []
    n, m = continuation.n, continuation.m
    for point in points:
        z = continuation.pack(point.w, point.multipliers, point.parameter)
        change = None
        for _ in range(steps):
            try:
                step = sparse_linalg.splu(continuation.jacobian(z)[:, : n + m].tocsc()).solve(
                    -continuation.residual(z))
            except RuntimeError:
                change = None
                break
            w = z[:n]
            gp = continuation.parameter_jacobian(w, point.parameter)
            change = abs(float(continuation.problem.load_scale * gp @ step[n:n + m]))
            z = z.copy()
            z[: n + m] += step
            if change < 1e-14 * max(1.0, abs(point.load)):
                break
        if change is None:
            out.append(point)
            errors.append(None)
            continue
        w, lam, _ = continuation.unpack(z)
        out.append(dataclasses.replace(point, w=w, multipliers=lam, load=continuation.load(z),
                                       energy=float(continuation._energy(w))))
        errors.append(change)
    return out, errors


def coarse_loads(mode, curve, intervals, degree, scheme, shortenings, scale) -> list:
    """Load coefficients on ``intervals`` at the given dimensionless shortenings (in order), each solve
    warm-started from the previous one; None where a solve fails."""
    from symfold.mechanics.crease_nlp import build_problem, solve_shortening

    nlp = build_problem(mode, curve, intervals, degree, scheme)
    out, w = [], None
    for shortening in shortenings:
        try:
            solve = solve_shortening(nlp, float(shortening), w0=w)
        except SolverError:
            out.append(None)
            w = None
            continue
        w = solve.w
        out.append(scale * solve.multiplier)
    return out


def discretisation_errors(fine, coarse, order_used) -> list:
    """Grid convergence index of each point from its fine and half-mesh loads (two meshes: Fs = 3)."""
    factor = 3.0 / (2.0**order_used - 1.0)
    return [None if c is None else factor * abs(f - c) for f, c in zip(fine, coarse)]


def combine(discretisation, solver) -> list:
    """The bound of each point: discretisation + solver (None if either is unknown)."""
    return [None if (d is None or s is None) else d + s for d, s in zip(discretisation, solver)]


def extrapolation_error(shortening, load, count=7) -> float:
    """|quadratic − cubic| fit at δy = 0 over the first ``count`` points: the error of c(δy → 0)."""
    x, y = np.asarray(shortening)[:count], np.asarray(load)[:count]
    if x.size < 5:
        return math.nan
    return float(abs(np.polyval(np.polyfit(x, y, 2), 0.0) - np.polyval(np.polyfit(x, y, 3), 0.0)))
