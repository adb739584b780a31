"""Curves of the reference plane (interfaces R1, R2 and outer boundaries R̄1, R̄2) and the deformed crease.

Every planar curve is parameterised by arclength s ∈ [0, length] and gives its point, unit tangent,
signed geodesic curvature κg = N̂·(R'×R'') with N̂ = e3, the derivative dκg/ds, and the ray
intersection of eq:udomain. Sampled curves are smooth scipy splines reparameterised by arclength
(Gauss–Legendre quadrature for the arclength, Newton's method for its inverse). The deformed crease
r(s) is built either from sampled points (eq:basis, eq:torsion) or from curvature and torsion
(eq:frenet, through ``symfold.geometry.frenet.integrate_frenet``).
"""
from __future__ import annotations

import math

import numpy as np

from symfold.errors import GeometryError

__all__ = ["PlanarCurve", "Arc", "Segment", "Offset", "Sampled", "Window"]

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(12)
_TABLE_RULE = np.polynomial.legendre.leggauss(5)  # the arclength table of Newton's start (ArclengthSpline)
_GAUSS6_NODES, _GAUSS6_WEIGHTS = np.polynomial.legendre.leggauss(6)  # for the short intervals of offset tables


#: lengths and coordinates a curve may have, in its own unit: beyond them double precision loses the curve
#: (a length of 1e300 overflows the squares of the arclength integrals; 1e-300 underflows them)
LENGTH_RANGE = (1e-9, 1e9)


def _check_scale(value: float, field: str, what: str, low: float | None = None, high: float | None = None) -> None:
    """``value`` (a length, a coordinate) within LENGTH_RANGE (or [low, high]); else a GeometryError naming it."""
    low = LENGTH_RANGE[0] if low is None else low
    high = LENGTH_RANGE[1] if high is None else high
    if not low <= value <= high:
        bounds = f"be at most {high:g}" if low == 0 else f"lie between {low:g} and {high:g}"
        raise GeometryError(f"{what} must {bounds} (in the length unit; choose another unit), got {value:.3g}",
                            field=field)


def _cross2(a, b):
    """z-component of the cross product of 2D vectors (rows)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _signed_curvature(d1, d2):
    """κg = (P' × P'')/|P'|³ of a plane curve in any parameter, from its first and second derivatives (rows)."""
    return _cross2(d1, d2) / np.linalg.norm(d1, axis=1) ** 3


def _left_normal(tangent):
    """N̂ × T: the tangent rotated by +90° (the side of the left strip)."""
    return np.stack([-tangent[..., 1], tangent[..., 0]], axis=-1)


def _as_stations(s):
    return np.atleast_1d(np.asarray(s, dtype=float))


class PlanarCurve:
    """An arclength-parameterised curve R(s), s ∈ [0, length], in the reference plane (z = 0)."""

    length: float

    def point(self, s) -> np.ndarray:
        """R(s) as an (n, 2) array."""
        raise NotImplementedError

    def tangent(self, s) -> np.ndarray:
        """Unit tangent T = R'(s) as an (n, 2) array."""
        raise NotImplementedError

    def curvature(self, s) -> np.ndarray:
        """Signed geodesic curvature κg = N̂·(R'×R'') (positive when turning left)."""
        raise NotImplementedError

    def curvature_derivative(self, s) -> np.ndarray:
        """dκg/ds."""
        raise NotImplementedError

    def curvature_second_derivative(self, s) -> np.ndarray:
        """d²κg/ds² (β' of eq:threshold needs α'', hence κg'')."""
        raise NotImplementedError

    def curvature_scan(self, count: int) -> tuple[np.ndarray, np.ndarray, float]:
        """(s, κg(s), ∫ κg ds) at ``count`` stations from 0 to the length, about evenly spaced, the integral by
        Simpson's rule on them: what the checks of a reference curve scan (sign, inflections, turning)."""
        from scipy.integrate import simpson

        stations = np.linspace(0.0, float(self.length), int(count))
        values = np.asarray(self.curvature(stations), dtype=float)
        return stations, values, float(simpson(values, x=stations))

    def normal(self, s) -> np.ndarray:
        """Left unit normal N̂ × T (the left strip lies on this side of its interface)."""
        return _left_normal(self.tangent(s))

    def _point_and_tangent(self, s):
        return self.point(s), self.tangent(s)

    def _polyline_segments(self) -> int:
        """Number of chords for the coarse ray search: enough that each chord turns < 0.04 rad."""
        probe = np.linspace(0.0, self.length, 1025)
        turning = float(np.trapezoid(np.abs(self.curvature(probe)), probe))
        return int(min(20000, max(64, math.ceil(turning / 0.04))))

    def intersect_rays(self, origins, directions):
        """Smallest u > 0 with origin + u·direction = R(s̃), for each ray (eq:udomain).

        Returns ``(u, s_tilde)``, each (n,), NaN where the ray misses the curve. ``u`` is measured in
        units of |direction| (pass unit directions to get lengths). A coarse search over chords of
        the curve finds the first crossing; Newton's method on (u, s̃) then solves the exact equation.
        """
        origins, directions = self._check_rays(origins, directions)
        return self._generic_intersect(origins, directions)

    # -- shared machinery -------------------------------------------------------------------------
    @staticmethod
    def _check_rays(origins, directions):
        origins = np.atleast_2d(np.asarray(origins, dtype=float))
        directions = np.atleast_2d(np.asarray(directions, dtype=float))
        if origins.shape[-1] != 2 or directions.shape[-1] != 2:
            raise GeometryError("ray origins and directions must be (n, 2) arrays", field="rays")
        origins, directions = np.broadcast_arrays(origins, directions)
        return origins, directions

    def _generic_intersect(self, origins, directions):
        n = origins.shape[0]
        u_out = np.full(n, np.nan)
        s_out = np.full(n, np.nan)
        if n == 0:
            return u_out, s_out
        polyline = self.__dict__.get("_polyline_cache")
        if polyline is None:  # the chords depend only on the curve: build them once
            segments = self._polyline_segments()
            s_nodes = np.linspace(0.0, self.length, segments + 1)
            polyline = (segments, s_nodes, self.point(s_nodes))
            self.__dict__["_polyline_cache"] = polyline
        segments, s_nodes, nodes = polyline
        start, edge = nodes[:-1], np.diff(nodes, axis=0)
        scale = max(self.length, float(np.max(np.abs(nodes))), 1e-300)
        chunk = max(1, int(2_000_000 // segments))
        for lo in range(0, n, chunk):
            o = origins[lo:lo + chunk, None, :]
            d = directions[lo:lo + chunk, None, :]
            denom = _cross2(d, edge[None])
            rel = start[None] - o
            with np.errstate(divide="ignore", invalid="ignore"):
                u = _cross2(rel, edge[None]) / denom
                lam = _cross2(rel, d) / denom
            dnorm = np.linalg.norm(d, axis=-1)
            ok = (np.abs(denom) > 1e-300) & (lam >= -1e-12) & (lam <= 1 + 1e-12) & (u * dnorm > 1e-12 * scale)
            u = np.where(ok, u, np.inf)
            j = np.argmin(u, axis=1)
            u_best = u[np.arange(u.shape[0]), j]
            hit = np.isfinite(u_best)
            lam_best = np.clip(lam[np.arange(u.shape[0]), j], 0.0, 1.0)
            s_guess = s_nodes[j] + lam_best * (s_nodes[j + 1] - s_nodes[j])
            u_new, s_new = self._newton_rays(origins[lo:lo + chunk][hit], directions[lo:lo + chunk][hit],
                                             u_best[hit], s_guess[hit], scale)
            idx = np.arange(lo, lo + u.shape[0])[hit]
            u_out[idx], s_out[idx] = u_new, s_new
        return u_out, s_out

    def _newton_rays(self, o, d, u, s, scale):
        """Solve o + u d − R(s) = 0 for (u, s) from a close guess; keeps s in [0, length]."""
        u = u.copy()
        s = s.copy()
        for _ in range(12):
            p, t = self._point_and_tangent(s)
            residual = o + u[:, None] * d - p
            det = _cross2(d, -t)  # Jacobian [d, −T]
            safe = np.abs(det) > 1e-14
            du = np.where(safe, _cross2(-residual, -t) / np.where(safe, det, 1.0), 0.0)
            ds = np.where(safe, _cross2(d, -residual) / np.where(safe, det, 1.0), 0.0)
            u += du
            s = np.clip(s + ds, 0.0, self.length)
            if np.all(np.abs(du) + np.abs(ds) < 1e-12 * scale):
                break
        residual = np.linalg.norm(o + u[:, None] * d - self.point(s), axis=1)
        bad = (residual > 1e-9 * scale) | (u <= 0)
        u[bad] = np.nan
        s[bad] = np.nan
        return u, s


class Arc(PlanarCurve):
    """A circular arc of signed curvature κg (κg = 0: a straight segment) from ``start`` at ``heading``."""

    def __init__(self, curvature: float, length: float, start=(0.0, 0.0), heading: float = 0.0):
        self.geodesic_curvature = float(curvature)
        self.length = float(length)
        self.start = np.asarray(start, dtype=float).reshape(2)
        self.heading = float(heading)
        if not (math.isfinite(self.geodesic_curvature) and math.isfinite(self.length) and math.isfinite(self.heading)
                and np.all(np.isfinite(self.start))):
            raise GeometryError("arc parameters must be finite numbers", field="arc")
        if self.length <= 0:
            raise GeometryError(f"arc length must be positive, got {self.length}", field="length")
        _check_scale(self.length, "length", "the arc's length")
        _check_scale(abs(self.geodesic_curvature), "curvature", "|curvature|", low=0.0, high=1.0 / LENGTH_RANGE[0])
        _check_scale(float(np.max(np.abs(self.start))), "start", "the start's coordinates", low=0.0)

    @property
    def kappa(self) -> float:
        """κg: the old name of :attr:`geodesic_curvature`."""
        return self.geodesic_curvature

    def __repr__(self):
        return (f"Arc(curvature={self.geodesic_curvature:g}, length={self.length:g}, start=({self.start[0]:g}, "
                f"{self.start[1]:g}), heading={self.heading:g})")

    def point(self, s):
        s = _as_stations(s)
        half = 0.5 * self.geodesic_curvature * s
        chord = s * np.sinc(half / np.pi)  # s·sin(κs/2)/(κs/2), exact also for κ = 0
        angle = self.heading + half
        return self.start + chord[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)

    def tangent(self, s):
        angle = self.heading + self.geodesic_curvature * _as_stations(s)
        return np.stack([np.cos(angle), np.sin(angle)], axis=-1)

    def curvature(self, s):
        return np.full(_as_stations(s).shape, self.geodesic_curvature)

    def curvature_derivative(self, s):
        return np.zeros(_as_stations(s).shape)

    def curvature_second_derivative(self, s):
        return np.zeros(_as_stations(s).shape)

    def intersect_rays(self, origins, directions):
        """Closed-form ray–circle (or ray–line) intersection, the first one with 0 ≤ s̃ ≤ length."""
        origins, directions = self._check_rays(origins, directions)
        if abs(self.geodesic_curvature) * self.length < 1e-3:
            return self._generic_intersect(origins, directions)
        radius = 1.0 / abs(self.geodesic_curvature)
        centre = self.start + self.normal(0.0)[0] / self.geodesic_curvature
        rel = origins - centre
        a = np.einsum("ij,ij->i", directions, directions)
        b = np.einsum("ij,ij->i", directions, rel)
        c = np.einsum("ij,ij->i", rel, rel) - radius ** 2
        disc = b * b - a * c
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        with np.errstate(invalid="ignore", divide="ignore"):
            # numerically stable pair of roots
            q = -(b + np.copysign(root, b))
            candidates = np.stack([q / a, c / q], axis=1)
        v0 = self.start - centre
        best_u = np.full(origins.shape[0], np.nan)
        best_s = np.full(origins.shape[0], np.nan)
        tol = 1e-10 * self.length
        for k in range(2):
            u = candidates[:, k]
            p = origins + u[:, None] * directions - centre
            swept = np.arctan2(_cross2(v0, p), np.einsum("j,ij->i", v0, p))
            if self.geodesic_curvature < 0:
                swept = -swept
            swept = np.mod(swept, 2 * np.pi)
            # points just before the start map to ~2π: treat them as s slightly negative
            swept = np.where(swept > 2 * np.pi - tol / radius, swept - 2 * np.pi, swept)
            s = swept * radius
            dnorm = np.sqrt(a)
            ok = np.isfinite(u) & (u * dnorm > 1e-12 * self.length) & (s >= -tol) & (s <= self.length + tol)
            better = ok & ~(best_u <= u)
            best_u = np.where(better, u, best_u)
            best_s = np.where(better, np.clip(s, 0.0, self.length), best_s)
        return best_u, best_s


class Segment(Arc):
    """A straight segment of the given length from ``start`` at ``heading``."""

    def __init__(self, length: float, start=(0.0, 0.0), heading: float = 0.0):
        super().__init__(0.0, length, start, heading)

    def __repr__(self):
        return (f"Segment(length={self.length:g}, start=({self.start[0]:g}, {self.start[1]:g}), "
                f"heading={self.heading:g})")

    def intersect_rays(self, origins, directions):
        """Closed-form ray–segment intersection."""
        origins, directions = self._check_rays(origins, directions)
        t0 = self.tangent(0.0)[0]
        rel = self.start - origins
        denom = _cross2(directions, np.broadcast_to(t0, directions.shape))
        with np.errstate(divide="ignore", invalid="ignore"):
            u = _cross2(rel, np.broadcast_to(t0, rel.shape)) / denom
            s = _cross2(rel, directions) / denom
        tol = 1e-10 * self.length
        ok = (np.abs(denom) > 1e-14) & (u * np.linalg.norm(directions, axis=1) > 1e-12 * self.length) \
            & (s >= -tol) & (s <= self.length + tol)
        return np.where(ok, u, np.nan), np.where(ok, np.clip(s, 0.0, self.length), np.nan)


class ArclengthSpline:
    """A parametric scipy spline P(t) in d dimensions with its arclength σ(t) and the inverse t(σ) (the sampled
    planar curves here, the sampled crease in symfold.geometry.crease)."""

    def __init__(self, points, smoothing: float = 0.0, degree: int = 5, field: str = "points"):
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[0] < 4:
            raise GeometryError("need at least 4 sampled points as an (k, d) array", field=field)
        if not np.all(np.isfinite(points)):
            bad = int(np.flatnonzero(~np.all(np.isfinite(points), axis=1))[0])
            raise GeometryError(f"sampled point {bad} is not finite", field=field)
        _check_scale(float(np.max(np.abs(points))), field, "the sampled points' coordinates", low=0.0)
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        scale = float(np.max(chords)) if chords.size else 0.0
        _check_scale(scale, field, "the distance between neighbouring sampled points")
        if np.any(chords <= 1e-12 * max(scale, 1e-300)):
            bad = int(np.flatnonzero(chords <= 1e-12 * max(scale, 1e-300))[0])
            raise GeometryError(f"sampled points {bad} and {bad + 1} coincide", field=field)
        degree = int(degree)
        if points.shape[0] <= degree:
            degree = 3
        t = np.concatenate([[0.0], np.cumsum(chords)])
        # scipy.interpolate is imported here, when a sampled curve is used: it takes about 0.5 s
        from scipy.interpolate import CubicHermiteSpline, make_interp_spline, make_splprep

        if smoothing and smoothing > 0:
            spline, t = make_splprep(points.T, u=t, k=degree, s=float(smoothing))
            self._spline = spline
        else:
            spline = make_interp_spline(t, points, k=degree)
            self._spline = spline
        self.degree = degree
        self.smoothing = float(smoothing or 0.0)
        self.dim = points.shape[1]
        self.t_end = float(t[-1])
        # arclength at the distinct knots by Gauss–Legendre quadrature of |P'(t)|
        knots = np.unique(np.concatenate([self._spline.t, t]))
        knots = knots[(knots >= 0.0) & (knots <= self.t_end)]
        self._knots = knots
        self._sigma_knots = np.concatenate([[0.0], np.cumsum(self._quad(knots[:-1], knots[1:]))])
        self.length = float(self._sigma_knots[-1])
        # t(σ) as a cubic Hermite interpolant (dt/dσ = 1/|P'|) on 8 sub-points per knot interval: the
        # starting guess of the Newton polish in parameter()
        # (the sub-points' arclengths summed from 5-point Gauss rules on the sub-intervals: for 321 points 12,800
        # speed evaluations instead of the 30,700 of integrating each from its knot with the 12-point rule)
        sub = np.linspace(0.0, 1.0, 9)
        ends = knots[:-1, None] + sub[None, :] * np.diff(knots)[:, None]  # (intervals, 9): sub-interval ends
        pieces = self._quad(ends[:, :-1].ravel(), ends[:, 1:].ravel(), rule=_TABLE_RULE).reshape(-1, 8)
        sigma_dense = np.concatenate([(self._sigma_knots[:-1, None] + np.cumsum(pieces, axis=1)
                                       - pieces).ravel(), self._sigma_knots[-1:]])
        t_dense = np.concatenate([ends[:, :-1].ravel(), knots[-1:]])
        self._inverse = CubicHermiteSpline(sigma_dense, t_dense, 1.0 / self.speed(t_dense))

    def derivative(self, t, order=0):
        """d^order P / dt^order at parameters t, as (n, d)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.smoothing:
            return np.asarray(self._spline(t, order)).T.reshape(t.size, self.dim)
        return np.asarray(self._spline(t, order)).reshape(t.size, self.dim)

    def speed(self, t):
        return np.linalg.norm(self.derivative(t, 1), axis=1)

    def _quad(self, a, b, rule=None):
        """∫_a^b |P'(t)| dt for arrays of interval ends (12-point Gauss–Legendre, or ``rule`` (nodes, weights))."""
        nodes, weights = (_GAUSS_NODES, _GAUSS_WEIGHTS) if rule is None else rule
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        half = 0.5 * (b - a)
        mid = 0.5 * (b + a)
        x = mid[:, None] + half[:, None] * nodes[None, :]
        v = self.speed(x.ravel()).reshape(x.shape)
        return half * (v @ weights)

    def arclength(self, t):
        """σ(t): arclength from t = 0."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.t_end)
        j = np.clip(np.searchsorted(self._knots, t, side="right") - 1, 0, self._knots.size - 2)
        return self._sigma_knots[j] + self._quad(self._knots[j], t)

    def parameter(self, sigma):
        """t(σ): the inverse of the arclength, by Newton's method from the knot-table interpolant."""
        sigma = np.clip(np.atleast_1d(np.asarray(sigma, dtype=float)), 0.0, self.length)
        t = np.clip(self._inverse(sigma), 0.0, self.t_end)
        for _ in range(20):
            step = (self.arclength(t) - sigma) / np.maximum(self.speed(t), 1e-300)
            t = np.clip(t - step, 0.0, self.t_end)
            if np.all(np.abs(step) < 1e-13 * self.t_end):
                break
        return t

    def arclength_derivatives(self, sigma):
        """Position and d/dσ, d²/dσ² ... expressed through P', P'', P''' at t(σ)."""
        t = self.parameter(sigma)
        return t, self.derivative(t, 0), self.derivative(t, 1), self.derivative(t, 2), self.derivative(t, 3)


class Sampled(PlanarCurve):
    """A planar curve through (or, with ``smoothing`` > 0, near) sampled points, reparameterised by arclength.

    A quintic scipy B-spline (cubic for fewer than six points) in the chord-length parameter is
    fitted with ``make_interp_spline`` (interpolating) or ``make_splprep`` (smoothing, where
    ``smoothing`` bounds the sum of squared residuals); its arclength is integrated by Gauss–Legendre
    quadrature and inverted by Newton's method.
    """

    def __init__(self, points, smoothing: float = 0.0, degree: int = 5):
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2:
            raise GeometryError("sampled planar points must be an (k, 2) array", field="points")
        self._spline = ArclengthSpline(points, smoothing=smoothing, degree=degree)
        self.length = self._spline.length
        self.points = points

    def __repr__(self):
        return f"Sampled({self.points.shape[0]} points, length={self.length:.6g})"

    def _parameter(self, s):
        """t(s), remembered for the last few station arrays (point, tangent, κg, κg', κg'' share them)."""
        s = _as_stations(s)
        key = (s.size, s.tobytes())
        cache = self.__dict__.setdefault("_parameter_cache", {})
        t = cache.get(key)
        if t is None:
            t = self._spline.parameter(s)
            if len(cache) >= 8:
                cache.pop(next(iter(cache)))
            cache[key] = t
        return t

    def _derivs(self, s):
        t = self._parameter(s)
        return [self._spline.derivative(t, k) for k in range(4)]

    def point(self, s):
        return self._spline.derivative(self._parameter(s), 0)

    def tangent(self, s):
        d1 = self._spline.derivative(self._parameter(s), 1)
        return d1 / np.linalg.norm(d1, axis=1)[:, None]

    def _newton_rays(self, o, d, u, s, scale):
        """As PlanarCurve._newton_rays, iterating on the spline parameter t (no arclength inversion per step)."""
        spline = self._spline
        u = u.copy()
        t = spline.parameter(s) if s.size else s.copy()
        for _ in range(12):
            residual = o + u[:, None] * d - spline.derivative(t, 0)
            dp = spline.derivative(t, 1)
            det = _cross2(d, -dp)  # Jacobian [d, −P'(t)]
            safe = np.abs(det) > 1e-14 * np.linalg.norm(dp, axis=1)
            du = np.where(safe, _cross2(-residual, -dp) / np.where(safe, det, 1.0), 0.0)
            dt = np.where(safe, _cross2(d, -residual) / np.where(safe, det, 1.0), 0.0)
            u += du
            t = np.clip(t + dt, 0.0, spline.t_end)
            if np.all(np.abs(du) + np.abs(dt) < 1e-12 * scale):
                break
        residual = np.linalg.norm(o + u[:, None] * d - spline.derivative(t, 0), axis=1)
        s_new = spline.arclength(t) if t.size else t
        bad = (residual > 1e-9 * scale) | (u <= 0)
        u[bad] = np.nan
        s_new[bad] = np.nan
        return u, s_new

    def curvature(self, s):
        _, d1, d2, _ = self._derivs(s)
        return _signed_curvature(d1, d2)

    def curvature_scan(self, count: int) -> tuple[np.ndarray, np.ndarray, float]:
        """As PlanarCurve.curvature_scan, evenly spaced in the spline's chord-length parameter t (within a few
        per cent of even in s) so that no arclength is inverted: ∫ κg ds = ∫ κg |P'| dt by Simpson's rule in t,
        the stations s(t) (where a check names one) by the trapezoidal rule, scaled to the length (a 321-point
        half ellipse scanned at 4,001 stations in 4 ms of CPU rather than 11)."""
        from scipy.integrate import cumulative_trapezoid, simpson

        spline = self._spline
        t = np.linspace(0.0, spline.t_end, int(count))
        d1, d2 = spline.derivative(t, 1), spline.derivative(t, 2)
        speed = np.linalg.norm(d1, axis=1)
        values = _signed_curvature(d1, d2)
        stations = cumulative_trapezoid(speed, t, initial=0.0)
        stations *= self.length / stations[-1]
        return stations, values, float(simpson(values * speed, x=t))

    def curvature_derivative(self, s):
        _, d1, d2, d3 = self._derivs(s)
        speed = np.linalg.norm(d1, axis=1)
        cross12 = _cross2(d1, d2)
        dkappa_dt = _cross2(d1, d3) / speed ** 3 - 3.0 * cross12 * np.einsum("ij,ij->i", d1, d2) / speed ** 5
        return dkappa_dt / speed

    def curvature_second_derivative(self, s):
        t = self._parameter(s)
        d1, d2, d3, d4 = (self._spline.derivative(t, k) for k in (1, 2, 3, 4))
        v = np.linalg.norm(d1, axis=1)
        dot12 = np.einsum("ij,ij->i", d1, d2)
        v_t = dot12 / v
        v_tt = (np.einsum("ij,ij->i", d2, d2) + np.einsum("ij,ij->i", d1, d3)) / v - dot12 ** 2 / v ** 3
        c, c_t = _cross2(d1, d2), _cross2(d1, d3)
        c_tt = _cross2(d1, d4) + _cross2(d2, d3)
        kappa_t = c_t / v ** 3 - 3.0 * c * v_t / v ** 4
        kappa_tt = c_tt / v ** 3 - 6.0 * c_t * v_t / v ** 4 - 3.0 * c * v_tt / v ** 4 + 12.0 * c * v_t ** 2 / v ** 5
        return kappa_tt / v ** 2 - kappa_t * v_t / v ** 3


class Offset(PlanarCurve):
    """The parallel curve R(σ) + d·N̂×T at distance ``distance`` (positive to the left), by its own arclength.

    Its arclength is ∫(1 − d κg) dσ and its curvature κg/(1 − d κg); an offset reaching or passing a
    centre of curvature (d κg ≥ 1) has a cusp and is rejected with the station at fault.
    """

    def __init__(self, base: PlanarCurve, distance: float, probe_points: int = 2049):
        self.base = base
        self.distance = float(distance)
        if not math.isfinite(self.distance):
            raise GeometryError("offset distance must be finite", field="distance")
        probe = np.linspace(0.0, base.length, probe_points)
        stretch = 1.0 - self.distance * base.curvature(probe)
        if np.any(stretch <= 1e-9):
            bad = int(np.argmin(stretch))
            radius = 1.0 / abs(float(base.curvature(probe[bad])[0]))
            raise GeometryError(
                f"offset distance {self.distance:g} reaches the centre of curvature of the base curve "
                f"(radius of curvature {radius:.6g}); the parallel curve would have a cusp",
                station=float(probe[bad]), field="distance")
        self._uniform = isinstance(base, Arc)
        if self._uniform:
            self.length = base.length * float(stretch[0])
        else:
            # arclength table of the offset against the base parameter, by Gauss–Legendre per interval
            half = 0.5 * np.diff(probe)
            mid = 0.5 * (probe[1:] + probe[:-1])
            x = mid[:, None] + half[:, None] * _GAUSS6_NODES[None, :]
            w = 1.0 - self.distance * base.curvature(x.ravel()).reshape(x.shape)
            self._probe = probe
            self._table = np.concatenate([[0.0], np.cumsum(half * (w @ _GAUSS6_WEIGHTS))])
            self.length = float(self._table[-1])
            # base station of the offset's own arclength: cubic Hermite with d s_base/ds = 1/(1 − dκ)
            from scipy.interpolate import CubicHermiteSpline

            self._inverse = CubicHermiteSpline(self._table, probe, 1.0 / stretch)

    def __repr__(self):
        return f"Offset({self.base!r}, distance={self.distance})"

    def _own_arclength(self, sb):
        """Arclength of the offset up to base station sb."""
        j = np.clip(np.searchsorted(self._probe, sb, side="right") - 1, 0, self._probe.size - 2)
        a = self._probe[j]
        half = 0.5 * (sb - a)
        x = (0.5 * (sb + a))[:, None] + half[:, None] * _GAUSS6_NODES[None, :]
        w = 1.0 - self.distance * self.base.curvature(x.ravel()).reshape(x.shape)
        return self._table[j] + half * (w @ _GAUSS6_WEIGHTS)

    def base_station(self, s):
        """The base curve's arclength at the offset's own arclength s."""
        s = np.clip(_as_stations(s), 0.0, self.length)
        if self._uniform:
            return s * (self.base.length / self.length)
        return np.clip(self._inverse(s), 0.0, self.base.length)

    def point(self, s):
        sb = self.base_station(s)
        return self.base.point(sb) + self.distance * self.base.normal(sb)

    def tangent(self, s):
        return self.base.tangent(self.base_station(s))

    def curvature(self, s):
        k = self.base.curvature(self.base_station(s))
        return k / (1.0 - self.distance * k)

    def curvature_derivative(self, s):
        sb = self.base_station(s)
        k = self.base.curvature(sb)
        return self.base.curvature_derivative(sb) / (1.0 - self.distance * k) ** 3

    def curvature_second_derivative(self, s):
        sb = self.base_station(s)
        k = self.base.curvature(sb)
        stretch = 1.0 - self.distance * k
        return (self.base.curvature_second_derivative(sb) / stretch ** 4
                + 3.0 * self.distance * self.base.curvature_derivative(sb) ** 2 / stretch ** 5)

    def intersect_rays(self, origins, directions):
        """Closed form for the offset of an arc (itself an arc); the general search otherwise."""
        if isinstance(self.base, Arc):
            base = self.base
            stretch = 1.0 - self.distance * base.geodesic_curvature
            start = self.point(0.0)[0]
            arc = (Segment(self.length, start, base.heading) if base.geodesic_curvature == 0
                   else Arc(base.geodesic_curvature / stretch, self.length, start, base.heading))
            return arc.intersect_rays(origins, directions)
        origins, directions = self._check_rays(origins, directions)
        return self._generic_intersect(origins, directions)


class Window(PlanarCurve):
    """The part [a, b] of a planar curve, re-parameterised from 0 (the span of a crease's flanks)."""

    def __init__(self, base, a: float, b: float):
        self.base, self.start, self.length = base, float(a), float(b - a)

    def __repr__(self):
        return f"Window({self.base!r}, {self.start:g}, {self.start + self.length:g})"

    def _s(self, s):
        return np.clip(np.atleast_1d(np.asarray(s, dtype=float)) + self.start, 0.0, self.base.length)

    def point(self, s):
        return self.base.point(self._s(s))

    def tangent(self, s):
        return self.base.tangent(self._s(s))

    def curvature(self, s):
        return self.base.curvature(self._s(s))

    def curvature_derivative(self, s):
        return self.base.curvature_derivative(self._s(s))

    def curvature_second_derivative(self, s):
        return self.base.curvature_second_derivative(self._s(s))
