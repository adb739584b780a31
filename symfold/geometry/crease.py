"""The deformed crease r(s): its stations, Frenet frame, curvature and torsion (eq:basis, eq:frenet, eq:torsion).

A :class:`Crease` is built either through sampled 3D points (a quintic arclength spline, eq:basis and
eq:torsion) or from curvature and torsion, integrated by the Frenet–Serret equations (eq:frenet,
``symfold.geometry.frenet``). Either way an inflection (κ ≈ 0), where the Frenet frame is
undefined, is refused with the station at fault.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from symfold.errors import GeometryError
from symfold.geometry.curves import ArclengthSpline
from symfold.geometry.frenet import integrate_frenet

__all__ = ["Crease", "crease_from_points", "crease_from_curvature_torsion"]


@dataclass(frozen=True, eq=False)
class Crease:
    """The deformed crease r(s) sampled at stations s, with its Frenet frame (eq:basis, eq:frenet).

    ``curvature_second_derivative`` (κ'') and ``torsion_derivative`` (τ') enter only β' of the crossing
    threshold (eq:threshold); when not given they are differentiated from the samples.
    """

    s: np.ndarray
    position: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray
    binormal: np.ndarray
    curvature: np.ndarray
    curvature_derivative: np.ndarray
    torsion: np.ndarray
    curvature_second_derivative: np.ndarray | None = None
    torsion_derivative: np.ndarray | None = None

    def __post_init__(self):
        s = np.asarray(self.s, dtype=float)
        if s.ndim != 1 or s.size < 3 or not np.all(np.diff(s) > 0):
            raise GeometryError("crease stations must be an increasing sequence of at least 3 values", field="crease.s")
        n = s.size
        for name in ("position", "tangent", "normal", "binormal"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (n, 3):
                raise GeometryError(f"{name} must have shape ({n}, 3), got {value.shape}", field=f"crease.{name}")
            object.__setattr__(self, name, value)
        for name in ("curvature", "curvature_derivative", "torsion", "curvature_second_derivative",
                     "torsion_derivative"):
            value = getattr(self, name)
            if value is None:
                continue
            value = np.asarray(value, dtype=float)
            if value.shape != (n,):
                raise GeometryError(f"{name} must have shape ({n},), got {value.shape}", field=f"crease.{name}")
            object.__setattr__(self, name, value)
        object.__setattr__(self, "s", s)
        for name in ("position", "tangent", "normal", "binormal", "curvature", "curvature_derivative", "torsion"):
            value = getattr(self, name)
            bad = ~np.all(np.isfinite(value.reshape(n, -1)), axis=1)
            if np.any(bad):
                raise GeometryError(f"{name} is not finite", station=float(s[np.argmax(bad)]), field=f"crease.{name}")

    @classmethod
    def from_frenet(cls, curve, curvature_derivative, curvature_second_derivative=None,
                    torsion_derivative=None) -> Crease:
        """A crease from an integrated :class:`symfold.geometry.frenet.FrenetCurve` and κ' at its stations."""
        return cls(s=curve.s, position=curve.position, tangent=curve.tangent, normal=curve.normal,
                   binormal=curve.binormal, curvature=curve.curvature,
                   curvature_derivative=np.asarray(curvature_derivative, dtype=float), torsion=curve.torsion,
                   curvature_second_derivative=curvature_second_derivative, torsion_derivative=torsion_derivative)

    @property
    def length(self) -> float:
        return float(self.s[-1] - self.s[0])

    def second_derivatives(self) -> tuple[np.ndarray, np.ndarray]:
        """(κ'', τ'): the given samples, else second-order finite differences of κ' and τ."""
        kpp = self.curvature_second_derivative
        if kpp is None:
            kpp = np.gradient(self.curvature_derivative, self.s, edge_order=2)
        tp = self.torsion_derivative
        if tp is None:
            tp = np.gradient(self.torsion, self.s, edge_order=2)
        return kpp, tp


#: Limits on what a crease may do over its length (checked before any integration):
#: at most this many full turns of its tangent, and of its binormal about the tangent ...
MAX_TURNS = 100
#: ... and at most this angle (rad) of either between neighbouring stations, so that the stations
#: (and the triangulated flanks built on them) resolve the crease.
MAX_TURNING_PER_STATION = 0.5
#: The most stations a crease may have (memory and time of the fold grow with them).
MAX_STATIONS = 20000


def check_resolution(s, curvature, torsion, stations: int, curvature_field: str = "crease.curvature",
                     torsion_field: str = "crease.torsion"):
    """Refuse a crease that turns or twists too much in all, or too much between stations (GeometryError)."""
    turning = float(np.trapezoid(np.abs(curvature), s))
    twisting = float(np.trapezoid(np.abs(torsion), s))
    for field, angle, what in ((curvature_field, turning, "turns (∫|κ| ds)"),
                               (torsion_field, twisting, "twists (∫|τ| ds)")):
        if not angle <= 2 * math.pi * MAX_TURNS:
            raise GeometryError(f"the crease {what} by {angle:.4g} rad ({angle / (2 * math.pi):.4g} full turns); at "
                                f"most {MAX_TURNS} turns can be folded and meshed", field=field)
    needed = int(math.ceil(max(turning, twisting) / MAX_TURNING_PER_STATION)) + 1
    if stations < needed:
        raise GeometryError(f"{stations} stations cannot resolve a crease that turns by {max(turning, twisting):.4g} "
                            f"rad: at most {MAX_TURNING_PER_STATION} rad between stations needs at least {needed} "
                            "stations", field="mesh.stations")


def check_stations(stations) -> int:
    """The number of crease stations, 3 to MAX_STATIONS."""
    stations = int(stations)
    if not 3 <= stations <= MAX_STATIONS:
        raise GeometryError(f"the crease needs from 3 to {MAX_STATIONS} stations (time and memory of the fold grow "
                            f"with them), got {stations}", field="mesh.stations")
    return stations


def _check_inflection(s, curvature, length, tolerance, field):
    """GeometryError at the first station where κ ≈ 0 (the Frenet frame is undefined there)."""
    threshold = tolerance / length
    low = ~(curvature > threshold)
    if np.all(low) and np.all(np.isfinite(curvature)):
        raise GeometryError(
            f"the crease is straight to within κ·length < {tolerance:g} everywhere (length {length:.6g}, largest "
            f"curvature {float(np.max(curvature)):.6g}): it is too short or too flat for a Frenet frame (eq:basis)",
            field=field)
    if np.any(low):
        bad = int(np.argmax(low))
        station = float(s[bad])
        if bad > 0 and np.isfinite(curvature[bad]):  # where κ crosses the threshold, linearly interpolated
            k0, k1 = curvature[bad - 1] - threshold, curvature[bad] - threshold
            station = float(s[bad - 1] + k0 / (k0 - k1) * (s[bad] - s[bad - 1])) if k0 != k1 else station
        raise GeometryError(
            f"the crease has an inflection (curvature reaches {min(float(curvature[bad]), threshold):.3g}, below "
            f"{tolerance:g}/length = {threshold:.3g}): the Frenet frame (eq:basis) is undefined there, so the "
            "generators cannot be built",
            station=station, field=field)


def _spline_crease_quantities(spline, sigma):
    """Position, Frenet frame, κ, κ', τ of a 3D arclength spline at arclengths σ (eq:basis, eq:torsion)."""
    t, _, d1, d2, d3 = spline.arclength_derivatives(sigma)
    speed = np.linalg.norm(d1, axis=1)
    c = np.cross(d1, d2)
    cnorm = np.linalg.norm(c, axis=1)
    curvature = cnorm / speed ** 3
    with np.errstate(invalid="ignore", divide="ignore"):
        binormal = c / cnorm[:, None]
        torsion = np.einsum("ij,ij->i", c, d3) / cnorm ** 2  # = −b'·n (eq:torsion)
        dspeed = np.einsum("ij,ij->i", d1, d2) / speed
        dcnorm = np.einsum("ij,ij->i", c, np.cross(d1, d3)) / cnorm
    curvature_derivative = (dcnorm / speed ** 3 - 3.0 * cnorm * dspeed / speed ** 4) / speed
    tangent = d1 / speed[:, None]
    return {"position": spline.derivative(t, 0), "tangent": tangent, "binormal": binormal,
            "normal": np.cross(binormal, tangent), "curvature": curvature,
            "curvature_derivative": curvature_derivative, "torsion": torsion}


def _station_derivative(function, s, length):
    """d/ds of function(σ) at stations s by second-order differences with a small step (one-sided at the ends)."""
    h = 1e-4 * length
    inner = (s - h >= 0.0) & (s + h <= length)
    out = np.empty_like(s)
    out[inner] = (function(s[inner] + h) - function(s[inner] - h)) / (2 * h)
    low = ~inner & (s - h < 0.0)
    high = ~inner & ~low
    if np.any(low):
        x = s[low]
        out[low] = (-3 * function(x) + 4 * function(x + h) - function(x + 2 * h)) / (2 * h)
    if np.any(high):
        x = s[high]
        out[high] = (3 * function(x) - 4 * function(x - h) + function(x - 2 * h)) / (2 * h)
    return out


def crease_from_points(points, stations: int = 200, smoothing: float = 0.0, degree: int = 5,
                       inflection_tolerance: float = 1e-6):
    """The crease r(s) through sampled 3D points: spline → arclength → Frenet frame, κ, κ', τ (eq:basis, eq:torsion).

    A quintic scipy spline (``make_interp_spline``; ``make_splprep`` when ``smoothing`` > 0) is
    reparameterised by arclength (Gauss–Legendre quadrature, Newton inversion). κ'' and τ' (needed by
    β' in eq:threshold) are differences of the spline's exact κ' and τ with a step of 1e-4·length.
    ``inflection_tolerance`` is the smallest admissible κ·length; below it (or where the binormal
    flips between neighbouring stations) a GeometryError names the station.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise GeometryError("crease points must be an (k, 3) array", field="points")
    stations = check_stations(stations)
    spline = ArclengthSpline(points, smoothing=smoothing, degree=degree)
    length = spline.length
    # dense check for an inflection between stations, then the stations themselves
    dense = np.linspace(0.0, length, max(4 * stations, 2001))
    s = np.linspace(0.0, length, stations)
    for grid in (dense, s):
        q = _spline_crease_quantities(spline, grid)
        _check_inflection(grid, q["curvature"], length, inflection_tolerance, "crease.points")
        if grid is dense:
            check_resolution(grid, q["curvature"], q["torsion"], stations, "crease.points", "crease.points")
        flips = np.einsum("ij,ij->i", q["binormal"][1:], q["binormal"][:-1]) < 0
        if np.any(flips):
            bad = int(np.argmax(flips))
            raise GeometryError(
                "the crease has an inflection (the binormal flips sign): the Frenet frame (eq:basis) is "
                "undefined there", station=float(0.5 * (grid[bad] + grid[bad + 1])), field="crease.points")
    curvature_second = _station_derivative(
        lambda x: _spline_crease_quantities(spline, x)["curvature_derivative"], s, length)
    torsion_derivative = _station_derivative(lambda x: _spline_crease_quantities(spline, x)["torsion"], s, length)
    return Crease(s=s, position=q["position"], tangent=q["tangent"], normal=q["normal"], binormal=q["binormal"],
                  curvature=q["curvature"], curvature_derivative=q["curvature_derivative"], torsion=q["torsion"],
                  curvature_second_derivative=curvature_second, torsion_derivative=torsion_derivative)


def _differentiate(function, s, length):
    """d/ds of a callable: complex step when it accepts complex input, else 4th-order central differences."""
    h = 1e-30 * max(length, 1.0)
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("error", np.exceptions.ComplexWarning)  # a callable that drops the imaginary part
            value = np.asarray(function(s + 1j * h))
        if np.iscomplexobj(value) and value.shape == s.shape and np.all(np.isfinite(value)):
            return value.imag / h
    except (TypeError, ValueError, np.exceptions.ComplexWarning):  # no complex support: use differences
        pass
    e = 1e-3 * length / max(s.size, 1)

    def f(x):
        return _vectorised(function, x)

    return (-f(s + 2 * e) + 8 * f(s + e) - 8 * f(s - e) + f(s - 2 * e)) / (12 * e)


def _vectorised(function, s):
    values = np.asarray(function(s), dtype=float)
    if values.shape != s.shape:
        values = np.array([float(function(x)) for x in s])
    return values


def crease_from_curvature_torsion(curvature, torsion, length: float, stations: int = 200,
                                  curvature_derivative=None, arclength=None,
                                  inflection_tolerance: float = 1e-6, frame0=None):
    """The crease r(s) from κ(s) and τ(s), integrated by the Frenet–Serret equations (eq:frenet).

    ``curvature``/``torsion`` are callables of s or samples at ``arclength`` (default: uniform on
    [0, length]); samples are interpolated by cubic splines. κ' is taken from ``curvature_derivative``
    when given, else by complex-step differentiation of a callable or from the spline of the samples.
    """
    length = float(length)
    if not (math.isfinite(length) and length > 0):
        raise GeometryError(f"crease length must be a positive finite number, got {length}", field="crease.length")
    stations = check_stations(stations)
    s = np.linspace(0.0, length, stations)

    def as_callable(values, name):
        if callable(values):
            return values, None
        values = np.asarray(values, dtype=float)
        grid = np.linspace(0.0, length, values.size) if arclength is None else np.asarray(arclength, dtype=float)
        if values.ndim != 1 or values.size < 2 or grid.shape != values.shape:
            raise GeometryError(f"{name} samples must be a 1D array matching the arclength samples",
                                field=f"crease.{name}")
        if not np.all(np.isfinite(values)):
            bad = int(np.flatnonzero(~np.isfinite(values))[0])
            raise GeometryError(f"{name} is not finite", station=float(grid[bad]), field=f"crease.{name}")
        if not np.all(np.diff(grid) > 0) or abs(grid[0]) > 1e-12 * length or abs(grid[-1] - length) > 1e-9 * length:
            raise GeometryError("arclength samples must increase from 0 to the crease length", field="crease.arclength")
        from scipy.interpolate import CubicSpline  # imported when needed: 0.5 s

        spline = CubicSpline(grid, values)
        return spline, spline

    kappa, kappa_spline = as_callable(curvature, "curvature")
    tau, tau_spline = as_callable(torsion, "torsion")
    for name, function in (("curvature", kappa), ("torsion", tau)):
        values = _vectorised(function, s)
        if not np.all(np.isfinite(values)):
            bad = int(np.flatnonzero(~np.isfinite(values))[0])
            raise GeometryError(f"{name} is not finite", station=float(s[bad]), field=f"crease.{name}")
    kappa_values = _vectorised(kappa, s)
    dense = np.linspace(0.0, length, max(4 * stations, 2001))
    dense_kappa = _vectorised(kappa, dense)
    check_resolution(dense, dense_kappa, _vectorised(tau, dense), stations)
    _check_inflection(dense, dense_kappa, length, inflection_tolerance, "crease.curvature")
    _check_inflection(s, kappa_values, length, inflection_tolerance, "crease.curvature")

    curve = integrate_frenet(s, kappa, tau, frame0=frame0)  # vectorised κ, τ: without SciPy (frenet "auto")
    if curvature_derivative is not None:
        if callable(curvature_derivative):
            dkappa = _vectorised(curvature_derivative, s)
            d2kappa = _differentiate(curvature_derivative, s, length)
        else:
            dkappa = np.asarray(curvature_derivative, dtype=float)
            if dkappa.shape != s.shape:
                raise GeometryError("curvature_derivative samples must match the stations",
                                    field="crease.curvature_derivative")
            d2kappa = None  # differentiated from the samples by the fold
    elif kappa_spline is not None:
        dkappa, d2kappa = kappa_spline(s, 1), kappa_spline(s, 2)
    else:
        dkappa = _differentiate(kappa, s, length)
        d2kappa = _differentiate(lambda x: _differentiate(kappa, np.atleast_1d(x), length), s, length)
    dtau = tau_spline(s, 1) if tau_spline is not None else _differentiate(tau, s, length)
    return Crease.from_frenet(curve, np.asarray(dkappa, dtype=float),
                              curvature_second_derivative=None if d2kappa is None else np.asarray(d2kappa, dtype=float),
                              torsion_derivative=np.asarray(dtau, dtype=float))
