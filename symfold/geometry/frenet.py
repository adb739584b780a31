"""Space curves from curvature and torsion: integration of the Frenet–Serret equations (eq:frenet).

Shared by the fold builder (a crease given as κ(s), τ(s)), the buckling and bistrip solvers
(reconstructing the crease from the solved κ, τ) and the path tracer.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from symfold.errors import GeometryError


@dataclass(frozen=True)
class FrenetCurve:
    """A space curve sampled at arclength stations ``s`` with its Frenet frame (rows are vectors)."""

    s: np.ndarray
    position: np.ndarray  # (n, 3)
    tangent: np.ndarray  # (n, 3)
    normal: np.ndarray  # (n, 3)
    binormal: np.ndarray  # (n, 3)
    curvature: np.ndarray  # (n,)
    torsion: np.ndarray  # (n,)


def _as_function(s, values, name):
    if callable(values):
        return values
    values = np.asarray(values, dtype=float)
    if values.shape != s.shape:
        raise GeometryError(f"{name} has {values.size} samples but there are {s.size} stations", field=name)
    if not np.all(np.isfinite(values)):
        bad = int(np.flatnonzero(~np.isfinite(values))[0])
        raise GeometryError(f"{name} is not finite", station=float(s[bad]), field=name)
    return CubicSpline(s, values)


def integrate_frenet(s, curvature, torsion, position0=(0.0, 0.0, 0.0), frame0=None, rtol=1e-11, atol=1e-12) -> FrenetCurve:
    """Integrate r' = t, t' = κ n, n' = −κ t + τ b, b' = −τ n (eq:frenet) over stations ``s``.

    ``curvature`` and ``torsion`` are callables of s or samples at ``s`` (interpolated by a cubic
    spline). ``frame0`` is the 3×3 matrix whose rows are t, n, b at s[0] (default: the identity).
    """
    s = np.asarray(s, dtype=float)
    if s.ndim != 1 or s.size < 2 or not np.all(np.diff(s) > 0):
        raise GeometryError("arclength stations must be an increasing sequence of at least two values", field="s")
    kappa = _as_function(s, curvature, "curvature")
    tau = _as_function(s, torsion, "torsion")
    frame0 = np.eye(3) if frame0 is None else np.asarray(frame0, dtype=float)
    if frame0.shape != (3, 3) or not np.allclose(frame0 @ frame0.T, np.eye(3), atol=1e-9):
        raise GeometryError("frame0 must be a 3x3 orthonormal matrix (rows t, n, b)", field="frame0")

    def rhs(si, y):
        t, n, b = y[3:6], y[6:9], y[9:12]
        k, w = float(kappa(si)), float(tau(si))
        return np.concatenate([t, k * n, -k * t + w * b, -w * n])

    y0 = np.concatenate([np.asarray(position0, dtype=float), frame0.ravel()])
    sol = solve_ivp(rhs, (s[0], s[-1]), y0, t_eval=s, method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:
        raise GeometryError(f"Frenet–Serret integration failed: {sol.message}")
    y = sol.y.T
    return FrenetCurve(
        s=s,
        position=y[:, 0:3],
        tangent=y[:, 3:6],
        normal=y[:, 6:9],
        binormal=y[:, 9:12],
        curvature=np.array([float(kappa(si)) for si in s]),
        torsion=np.array([float(tau(si)) for si in s]),
    )
