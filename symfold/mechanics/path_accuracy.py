"""Error bounds of a traced load–shortening path, point by point (the accuracy issue, for ``symfold path``).

Each point's load carries one bound, ``load_coefficient_error``, the sum of

* the discretisation error: the same problem solved on the meshes of half and a quarter of the
  intervals at exactly the point's shortening (IPOPT, warm-started from the previous point on that
  mesh), turned into a grid convergence index 1.25 |c_N − c_{N/2}|/(2^p − 1) where the three loads
  confirm an order p near the scheme's (capped at :data:`symfold.mechanics.buckling.ORDER_CAP`), else
  |c_N − c_{N/2}| itself;
* the solver's stopping error: each point is polished by two chord-Newton steps on the KKT system at
  its shortening (δz = −K⁻¹F); the load change of the second, load_scale · (∂g/∂p)ᵀ δλ, is the error
  left.

No shortening extrapolation enters: the load at a point is the multiplier at that shortening.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from symfold.errors import SolverError
from symfold.mechanics.buckling import CROSSING_CHECK
from symfold.mechanics.crease_nlp import build_problem, factorise, solve_shortening
from symfold.numerics.active_set import ActivePoint, ActiveSetContinuation


def polish(continuation, points, mode: str):
    """Two chord-Newton steps on the KKT system at fixed shortening at each point (one factorisation; the
    continuation's correctors stop at ~1e-9): the first corrects the point, the load change of the second
    is the error left. Returns the polished points and those changes (None where the KKT matrix is
    singular, e.g. at a bifurcation: the point is then left as it was). ``mode`` chooses the faster
    factorisation order (symfold.mechanics.crease_nlp.factorise)."""
    out, errors = [], []
    n, m = continuation.n, continuation.m
    for point in points:
        z = continuation.pack(point.w, point.multipliers, point.parameter)
        try:
            lu = factorise(continuation.jacobian(z)[:, : n + m].tocsc(), mode)
        except RuntimeError:
            out.append(point)
            errors.append(None)
            continue
        change = None
        for _ in range(2):
            step = lu.solve(-continuation.residual(z))
            gp = continuation.parameter_jacobian(z[:n], point.parameter)
            change = abs(float(continuation.problem.load_scale * gp @ step[n:n + m]))
            z = z.copy()
            z[: n + m] += step
        w, lam, _ = continuation.unpack(z)
        out.append(dataclasses.replace(point, w=w, multipliers=lam, load=continuation.load(z),
                                       energy=float(continuation._energy(w))))
        errors.append(change)
    return out, errors


def polish_path(continuation, points, mode: str):
    """:func:`polish` on a traced path: a Continuation's PathPoints, or an ActiveSetContinuation's ActivePoints,
    each polished by its own active set's continuation (they stay ActivePoints)."""
    if not isinstance(continuation, ActiveSetContinuation):
        return polish(continuation, points, mode)
    out, errors = list(points), [None] * len(points)
    for active in dict.fromkeys(item.active for item in points):
        indices = [k for k, item in enumerate(points) if item.active == active]
        polished, changes = polish(continuation.continuation(active), [points[k].point for k in indices], mode)
        for k, point, change in zip(indices, polished, changes):
            out[k], errors[k] = ActivePoint(point, active), change
    return out, errors


def coarse_loads(mode, curve, intervals, degree, scheme, shortenings, scale, width=0.0) -> list:
    """Load coefficients on ``intervals`` at the given dimensionless shortenings (in order), each solve
    started from the secant through the two previous solutions (from the previous one after a restart;
    ~20 % fewer IPOPT iterations); None where a solve fails."""

    nlp = build_problem(mode, curve, intervals, degree, scheme, width)
    out, solved = [], []  # solved: (shortening, w) of the last two solves since the last failure
    for shortening in shortenings:
        shortening = float(shortening)
        guess = solved[-1][1] if solved else None
        if len(solved) == 2 and solved[1][0] != solved[0][0]:
            (s0, w0), (s1, w1) = solved
            guess = w1 + (w1 - w0) * ((shortening - s1) / (s1 - s0))
        try:
            solve = solve_shortening(nlp, shortening, w0=guess, estimate_error=False)  # the load only
        except SolverError:
            out.append(None)
            solved = []
            continue
        solved = (solved + [(shortening, solve.w)])[-2:]
        out.append(scale * solve.multiplier)
    return out


def crossing_guard_errors(crease_nlp, points) -> list:
    """|c(a ≤ CROSSING_GUARD) − c(a ≤ CROSSING_CHECK)| at each point's shortening on the point's mesh: the load's
    dependence on the crossing rows' bound (the finite-width overlaid mode, whose load is an infimum the end
    rulings approach; docs/buckling.md, "Finite width"), each solve warm-started from the point."""

    start, count, _, _ = crease_nlp.transcription["inequalities"][0]
    upper = np.asarray(crease_nlp.ubg, dtype=float).copy()
    upper[start:start + count] = CROSSING_CHECK
    looser = dataclasses.replace(crease_nlp, ubg=upper)
    scale = 1.0 / (math.pi * crease_nlp.curve.turning_angle**2)
    return [abs(scale * solve_shortening(looser, point.parameter, w0=point.w, estimate_error=False).multiplier
                - point.load) for point in points]


def discretisation_errors(fine, coarse, coarser, order) -> list:
    """Grid convergence index of each point from its loads on N, N/2 and N/4 intervals (as for buckling):
    Fs = 1.25 and the observed order (at most ``order``) where it lies in [order/2, 3 order/2], else the
    difference |c_N − c_{N/2}| itself (non-monotone or pre-asymptotic convergence)."""
    out = []
    for f, c, cc in zip(fine, coarse, coarser):
        if c is None:
            out.append(None)
            continue
        difference = abs(f - c)
        observed = None
        if cc is not None and difference > 0 and abs(c - cc) > 0:
            observed = math.log2(abs(c - cc) / difference)
        if observed is not None and 0.5 * order <= observed <= 1.5 * order:
            out.append(1.25 * difference / (2.0 ** min(order, observed) - 1.0))
        else:
            out.append(difference)
    return out


def combine(discretisation, solver) -> list:
    """The bound of each point: discretisation + solver (None if either is unknown)."""
    return [None if (d is None or s is None) else d + s for d, s in zip(discretisation, solver)]


def extrapolation_error(shortening, load, count=7) -> float:
    """|quadratic − cubic| fit at δy = 0 over the first ``count`` points: the error of c(δy → 0)."""
    x, y = np.asarray(shortening)[:count], np.asarray(load)[:count]
    if x.size < 5:
        return math.nan
    return float(abs(np.polyval(np.polyfit(x, y, 2), 0.0) - np.polyval(np.polyfit(x, y, 3), 0.0)))
