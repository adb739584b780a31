"""The reference curve of a degenerate origami: a planar curve and its mirror image, stitched (Section 2.4).

The paper's degenerate origami is two mirror-image circular arcs. Here the left strip's interface is
any planar curve of geodesic curvature κg(s) > 0, s ∈ [0, L], and the right strip's is its mirror
image (κg_R = −κg). :class:`ReferenceCurve` holds what the buckling NLP needs — κg(s), κg'(s), the
length, the chord |R(L) − R(0)| of the flat curve (the direction of the end load) and its total
turning Θ = ∫ κg ds — and the planar curve itself for folding the flanks.

Sources: :func:`arc_curve` (the two-arc origami of arc angle θ in units κg = 1), :func:`from_planar`
(any :class:`symfold.geometry.curves.PlanarCurve`), :func:`from_geodesic_curvature` (κg(s) given as a
function) and :func:`load_curve` / :func:`parse_curve` (a CURVE.toml file with one ``[curve]`` table
in the fold spec's interface formats, ``arc`` or ``sampled``, or ``type = "geodesic_curvature"``; docs/buckling.md).
A curve turning clockwise (κg < 0 everywhere) is replaced by its mirror image, which has the same
buckling load. Curves that admit no degenerate origami raise errors naming the field and station: an
inflection (κg changes sign), κg = 0, non-finite values, no chord to compress.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from symfold import validate
from symfold.errors import GeometryError, SpecError
from symfold.geometry import spec, tables
from symfold.geometry.curves import LENGTH_RANGE, Arc
from symfold.mechanics.intrinsic_curve import IntrinsicCurve, MirrorCurve
from symfold.units import LENGTH_UNITS_MM

#: κg may not fall below this fraction of its largest value (κg = 0: the flat crease has an inflection)
ZERO_CURVATURE = 1e-6
#: the chord must be at least this fraction of the length (the ends are compressed along it)
MIN_CHORD = 1e-2
PROBE_STATIONS = 4001
#: the [curve] types: an arc, sampled points, or κg(s) given (``type = "curvature"``, its old name, still read)
CURVE_TYPES = ("arc", "sampled", "geodesic_curvature", "curvature")
MAX_FILE_BYTES = 1 << 20


@dataclass(frozen=True)
class ReferenceCurve:
    """The left reference curve of a degenerate origami (κg > 0), in its own length unit."""

    kind: str  # "arc", "sampled" or "curvature"
    length: float
    chord: float  # |R(L) − R(0)| of the flat curve
    turning_angle: float  # Θ = ∫ κg ds, radians
    is_arc: bool  # κg constant: the paper's two-arc origami, for which the load coefficient is c
    length_unit: str = "1/κg"
    where: str = "curve"  # the field that errors at a station name
    mirrored: bool = False  # the given curve turned clockwise; its mirror image is used
    title: str = ""
    source: str | None = None
    geodesic_curvature: Callable = field(default=None, repr=False, compare=False)  # κg(s) > 0
    geodesic_curvature_derivative: Callable = field(default=None, repr=False, compare=False)  # κg'(s)
    planar_curve: object = field(default=None, repr=False, compare=False)  # the PlanarCurve (κg > 0), or None

    @property
    def curvature(self) -> Callable:
        """κg(s): the old name of :attr:`geodesic_curvature` (a planar curve's curvature is its κg)."""
        return self.geodesic_curvature

    @property
    def curvature_derivative(self) -> Callable:
        """κg'(s): the old name of :attr:`geodesic_curvature_derivative`."""
        return self.geodesic_curvature_derivative

    @property
    def planar(self):
        """The left interface as a PlanarCurve (κg > 0), for folding the flanks (built on first use for arcs)."""
        if self.planar_curve is not None:
            return self.planar_curve

        return Arc(1.0, self.length)

    @property
    def mean_geodesic_curvature(self) -> float:
        """κ̄g = Θ/L: the κg of the load coefficient P/(π D ω κ̄g²) (the arc's own κg for an arc)."""
        return self.turning_angle / self.length

    @property
    def arc_angle_deg(self) -> float:
        """Total turning Θ in degrees (the arc angle of an arc)."""
        return math.degrees(self.turning_angle)

    def dimensionless(self, sigma):
        """(L κg(Lσ), L² κg'(Lσ)) at σ ∈ [0, 1]: the NLP's mesh data (lengths in units of L)."""
        s = self.length * np.asarray(sigma, dtype=float)
        kg = np.asarray(self.geodesic_curvature(s), dtype=float) * self.length
        kgp = np.asarray(self.geodesic_curvature_derivative(s), dtype=float) * self.length**2
        for name, values in (("geodesic curvature", kg), ("its derivative", kgp)):
            bad = ~np.isfinite(values)
            if np.any(bad):
                raise GeometryError(f"the {name} is not finite", station=float(s[np.argmax(bad)]), field=self.where)
        if np.any(kg <= 0):
            station = float(s[np.argmax(kg <= 0)])
            raise GeometryError("κg ≤ 0 at a mesh station: the curve has an inflection or a straight piece there",
                                station=station, field=self.where)
        return kg, kgp

    def describe(self) -> dict:
        """JSON-ready description (kind, length, chord, turning angle, unit, source)."""
        return {"kind": self.kind, "length": self.length, "chord": self.chord,
                "turning_angle_deg": self.arc_angle_deg, "mean_geodesic_curvature": self.mean_geodesic_curvature,
                "is_arc": self.is_arc, "length_unit": self.length_unit, "mirrored": self.mirrored,
                "title": self.title, "source": self.source}


def arc_curve(arc_angle_deg: float) -> ReferenceCurve:
    """The paper's two-arc origami: arcs of κg = 1 and arc angle θ, length θ (units 1/κg)."""
    angle = validate.arc_angle(arc_angle_deg)
    theta = math.radians(angle)
    return ReferenceCurve(kind="arc", length=theta, chord=2.0 * math.sin(theta / 2.0), turning_angle=theta,
                          is_arc=True, length_unit="1/κg", where="arc_angle",
                          geodesic_curvature=lambda s: np.ones(np.shape(np.atleast_1d(s))),
                          geodesic_curvature_derivative=lambda s: np.zeros(np.shape(np.atleast_1d(s))))


def _turning(values, stations, where) -> float:
    """The total turning |∫ κg ds| (Simpson on the stations); GeometryError at 360° or more."""
    from scipy.integrate import simpson

    return _turning_angle(float(simpson(values, x=stations)), float(stations[-1]), where)


def _turning_angle(integral: float, length: float, where) -> float:
    """|∫ κg ds|; GeometryError at 360° or more."""
    turning = abs(integral)
    if turning >= 2.0 * math.pi:
        raise GeometryError(f"the curve turns by {math.degrees(turning):.5g}° ≥ 360°: the strips would overlap "
                            "in the plane", station=length, field=where)
    return turning


def _check_curvature(values, stations, where):
    """κg finite and of one sign, nowhere zero; returns the sign (+1 or −1)."""
    bad = ~np.isfinite(values)
    if np.any(bad):
        raise GeometryError("the geodesic curvature is not finite", station=float(stations[np.argmax(bad)]),
                            field=where)
    scale = float(np.max(np.abs(values)))
    if scale == 0.0:
        raise GeometryError("κg = 0 everywhere: a straight strip has no curved crease to buckle", station=0.0,
                            field=where)
    small = np.abs(values) <= ZERO_CURVATURE * scale
    sign = np.sign(np.where(small, 0.0, values))
    signed = np.flatnonzero(sign != 0)
    changes = signed[1:][sign[signed[1:]] != sign[signed[:-1]]]
    if changes.size:
        k = int(changes[0])
        before = int(signed[np.searchsorted(signed, k) - 1])
        raise GeometryError(f"inflection: κg changes sign between s = {stations[before]:.6g} and s = {stations[k]:.6g} "
                            "(the degenerate origami needs a curve turning one way)", station=float(stations[k]),
                            field=where)
    if np.any(small):
        raise GeometryError(f"κg = 0 (|κg| ≤ {ZERO_CURVATURE:g} of its largest value {scale:.4g}): the reference "
                            "curve must turn one way everywhere", station=float(stations[np.argmax(small)]),
                            field=where)
    sign = sign[signed]
    return int(sign[0])


class _Mirrored:
    """κg → −κg of a callable pair (the mirror image of a clockwise curve)."""

    def __init__(self, function):
        self.function = function

    def __call__(self, s):
        return -np.asarray(self.function(s), dtype=float)


def from_planar(curve, kind: str = "sampled", where: str = "curve", length_unit: str = "",
                title: str = "", source: str | None = None) -> ReferenceCurve:
    """A ReferenceCurve from a PlanarCurve (its own κg and κg'); a clockwise curve is mirrored."""
    length = float(curve.length)
    if not (math.isfinite(length) and length > 0):
        raise SpecError(where, f"the curve's length must be positive, got {length!r}")
    stations, values, turning = curve.curvature_scan(PROBE_STATIONS)
    sign = _check_curvature(values, stations, where)
    ends = np.asarray(curve.point(np.array([0.0, length])), dtype=float)
    chord = float(np.linalg.norm(ends[1] - ends[0]))
    if chord < MIN_CHORD * length:
        raise GeometryError(f"the ends are {chord:.4g} apart, less than {MIN_CHORD:g} of the length {length:.6g}: "
                            "no chord to compress (a closed or nearly closed curve)", station=length, field=where)
    turning = _turning_angle(turning, length, where)
    curvature, derivative = curve.curvature, curve.curvature_derivative
    planar = curve
    if sign < 0:
        curvature, derivative = _Mirrored(curvature), _Mirrored(derivative)

        planar = MirrorCurve(curve)
    is_arc = bool(np.ptp(values) <= 1e-12 * np.max(np.abs(values)))
    return ReferenceCurve(kind=kind, length=length, chord=chord, turning_angle=turning, is_arc=is_arc,
                          length_unit=length_unit, where=where, mirrored=sign < 0, title=title, source=source,
                          geodesic_curvature=curvature, geodesic_curvature_derivative=derivative, planar_curve=planar)


def from_geodesic_curvature(geodesic_curvature: Callable, derivative: Callable, length: float,
                            where: str = "curve.geodesic_curvature", length_unit: str = "", title: str = "",
                            source: str | None = None) -> ReferenceCurve:
    """A ReferenceCurve from κg(s) and κg'(s) on [0, length]: the flat curve is integrated from them."""
    low, high = LENGTH_RANGE
    length = validate.number(length, where.rsplit(".", 1)[0] + ".length", low=low, high=high)
    stations = np.linspace(0.0, length, PROBE_STATIONS)
    values = np.asarray(geodesic_curvature(stations), dtype=float)
    _check_curvature(values, stations, where)  # expressions name stations
    _turning(values, stations, where)  # refused before the flat curve is integrated (its cost grows with the turns)

    return from_planar(IntrinsicCurve(geodesic_curvature, derivative, length), kind="curvature", where=where,
                       length_unit=length_unit, title=title, source=source)


# ---------------------------------------------------------------------- CURVE.toml
_TOP_KEYS = {"title", "length_unit", "curve"}


def parse_curve(data: dict, base_dir: Path | None = None, source: str | None = None) -> ReferenceCurve:
    """Validate a curve file given as a mapping (as TOML parses it): one ``[curve]`` table (docs/buckling.md)."""
    tables.check_keys(data, _TOP_KEYS, {"curve"}, "")
    title = tables.string(data, "title", "", default="reference curve")
    unit = tables.string(data, "length_unit", "", choices=tuple(LENGTH_UNITS_MM), default="mm")
    table = data["curve"]
    where = "curve"
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    kind = tables.string(table, "type", where, choices=CURVE_TYPES + ("segment",))
    if kind == "segment":
        raise SpecError("curve.type", "a segment has κg = 0: a straight strip has no curved crease to buckle "
                                      "(use arc, sampled or geodesic_curvature)")
    common = {"length_unit": unit, "title": title, "source": source}
    key = tables.renamed(table, "geodesic_curvature", "curvature", where)  # curvature: the old name
    if kind in ("geodesic_curvature", "curvature"):
        tables.check_keys(table, {"type", "geodesic_curvature", "curvature", "length", "arclength"}, {"type", "length"},
                          where)
        if key not in table:
            raise SpecError(f"curve.{key}", "missing required field (κg(s): a number, an expression of s or samples)")
        length = tables.number(table, "length", where, positive=True)
        arclength = tables.arclength(table, where, length)
        kappa_g, derivative = spec.function_of_s(table[key], f"curve.{key}", length, arclength)
        return from_geodesic_curvature(kappa_g, derivative, length, where=f"curve.{key}", **common)
    if kind == "arc" and "length" not in table:
        raise SpecError("curve.length", "missing required field (the arc's length)")
    curve = spec.planar_curve(table, where, "left", base_dir, None)
    if kind == "arc":
        return from_planar(curve, kind="arc", where=f"curve.{key}", **common)
    name = "curve.points" if "points" in table else "curve.file"
    return tables.with_field(name, lambda: from_planar(curve, kind="sampled", where=name, **common))


def load_curve(path) -> ReferenceCurve:
    """Read and validate a CURVE.toml file (CSV paths inside are relative to its folder). Errors name the
    field: ``curve.length``, a top-level key such as ``title``, or ``curve`` for the file itself."""
    path = Path(path)
    data = tables.read_toml(path, "curve", MAX_FILE_BYTES)
    try:
        return parse_curve(data, base_dir=path.parent, source=str(path))
    except (SpecError, GeometryError) as error:
        if error.field and error.field.split(".")[0] in ("curve", ""):
            raise
        raise SpecError("curve", str(error)) from None  # a top-level key (title, length_unit, an unknown one)


def curve_or_arcs(curve, arc_angle_deg: float) -> ReferenceCurve:
    """The reference curve a solver is given: ``curve`` itself (a ReferenceCurve), read from a CURVE.toml path
    (:func:`load_curve`), or, when ``curve`` is None, the paper's two arcs of ``arc_angle_deg`` (:func:`arc_curve`,
    units κg = 1)."""
    if curve is None:
        return arc_curve(arc_angle_deg)
    if isinstance(curve, ReferenceCurve):
        return curve
    return load_curve(curve)
