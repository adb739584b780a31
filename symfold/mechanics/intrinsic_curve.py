"""Planar curves for the reference curve of a degenerate origami: from κg(s), and the mirror image of a curve.

Both are :class:`symfold.geometry.curves.PlanarCurve` (point, tangent, κg, κg', κg'', ray intersection),
so that the flanks of a buckled crease can be folded on them (``symfold path``'s admissible-domain check).
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from symfold.errors import GeometryError
from symfold.geometry.curves import PlanarCurve, Window

__all__ = ["EllipseArc", "IntrinsicCurve", "MirrorCurve", "Window"]


class IntrinsicCurve(PlanarCurve):
    """The planar curve of geodesic curvature κg(s) from the origin along e1 (heading and position integrated).

    A PlanarCurve (point, tangent, κg, κg', κg'', rays), integrated by scipy's DOP853 with dense output
    (relative tolerance 1e-12); κg'' by a central difference of κg' (used only by the fold check).
    """

    def __init__(self, curvature: Callable, derivative: Callable, length: float):
        from scipy.integrate import solve_ivp

        self._kappa, self._kappa_prime, self.length = curvature, derivative, float(length)

        def rhs(s, y):
            return [math.cos(y[2]), math.sin(y[2]), float(np.asarray(curvature(np.array([s])))[0])]

        solution = solve_ivp(rhs, (0.0, self.length), [0.0, 0.0, 0.0], method="DOP853", rtol=1e-12,
                             atol=1e-14 * self.length, dense_output=True)
        if not solution.success:
            raise GeometryError(f"could not integrate the curve from its curvature: {solution.message}",
                                field="curve.curvature")
        self._solution = solution.sol

    def __repr__(self):
        return f"IntrinsicCurve(length={self.length:g})"

    def _state(self, s):
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length)
        return np.atleast_2d(self._solution(s).T).reshape(s.size, 3)

    def point(self, s):
        return self._state(s)[:, :2]

    def tangent(self, s):
        heading = self._state(s)[:, 2]
        return np.stack([np.cos(heading), np.sin(heading)], axis=-1)

    def curvature(self, s):
        return np.asarray(self._kappa(np.atleast_1d(np.asarray(s, dtype=float))), dtype=float)

    def curvature_derivative(self, s):
        return np.asarray(self._kappa_prime(np.atleast_1d(np.asarray(s, dtype=float))), dtype=float)

    def curvature_second_derivative(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        h = 1e-5 * self.length
        lo, hi = np.clip(s - h, 0.0, self.length), np.clip(s + h, 0.0, self.length)
        return (self.curvature_derivative(hi) - self.curvature_derivative(lo)) / (hi - lo)


class MirrorCurve(PlanarCurve):
    """The mirror image (x, y) → (x, −y) of a planar curve: κg → −κg."""

    def __init__(self, base):
        self.base, self.length = base, float(base.length)

    def __repr__(self):
        return f"Mirror({self.base!r})"

    def point(self, s):
        return self.base.point(s) * np.array([1.0, -1.0])

    def tangent(self, s):
        return self.base.tangent(s) * np.array([1.0, -1.0])

    def curvature(self, s):
        return -np.asarray(self.base.curvature(s))

    def curvature_derivative(self, s):
        return -np.asarray(self.base.curvature_derivative(s))

    def curvature_second_derivative(self, s):
        return -np.asarray(self.base.curvature_second_derivative(s))


class EllipseArc(PlanarCurve):
    """The arc (a cos φ, b sin φ), φ ∈ [φ0, φ1], of an ellipse, counter-clockwise (κg > 0), by arclength.

    κg = a b/(a² sin²φ + b² cos²φ)^{3/2} exactly; the arclength's inverse φ(s) is integrated (DOP853,
    dφ/ds = 1/|R'(φ)|, relative tolerance 1e-13). For the family of curves in ``symfold reproduce``.
    """

    def __init__(self, a: float, b: float, start: float = 0.0, stop: float = math.pi):
        from scipy.integrate import solve_ivp

        if not (a > 0 and b > 0 and stop > start):
            raise GeometryError("an ellipse arc needs a, b > 0 and stop > start", field="ellipse")
        self.a, self.b, self.start, self.stop = float(a), float(b), float(start), float(stop)
        length = solve_ivp(lambda phi, y: [self._speed(phi)], (start, stop), [0.0], method="DOP853",
                           rtol=1e-13, atol=1e-15).y[0, -1]
        self.length = float(length)
        inverse = solve_ivp(lambda s, y: [1.0 / self._speed(y[0])], (0.0, self.length), [start], method="DOP853",
                            rtol=1e-13, atol=1e-15, dense_output=True)
        self._phi = inverse.sol

    def __repr__(self):
        return f"EllipseArc(a={self.a:g}, b={self.b:g}, φ from {self.start:g} to {self.stop:g})"

    def _speed(self, phi):
        return np.hypot(self.a * np.sin(phi), self.b * np.cos(phi))

    def phi(self, s):
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length)
        return np.clip(np.atleast_1d(self._phi(s)).reshape(-1)[: s.size], self.start, self.stop)

    def point(self, s):
        phi = self.phi(s)
        return np.stack([self.a * np.cos(phi), self.b * np.sin(phi)], axis=-1)

    def tangent(self, s):
        phi = self.phi(s)
        d = np.stack([-self.a * np.sin(phi), self.b * np.cos(phi)], axis=-1)
        return d / np.linalg.norm(d, axis=1)[:, None]

    def _kappa_phi(self, phi):
        q = self.a**2 * np.sin(phi) ** 2 + self.b**2 * np.cos(phi) ** 2
        kappa = self.a * self.b / q**1.5
        dq = 2.0 * (self.a**2 - self.b**2) * np.sin(phi) * np.cos(phi)
        return kappa, -1.5 * kappa * dq / q, q, dq

    def curvature(self, s):
        return self._kappa_phi(self.phi(s))[0]

    def curvature_derivative(self, s):
        phi = self.phi(s)
        return self._kappa_phi(phi)[1] / self._speed(phi)

    def curvature_second_derivative(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        h = 1e-5 * self.length
        lo, hi = np.clip(s - h, 0.0, self.length), np.clip(s + h, 0.0, self.length)
        return (self.curvature_derivative(hi) - self.curvature_derivative(lo)) / (hi - lo)
