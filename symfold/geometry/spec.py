"""The TOML specification of a two-strip curved-crease origami (the input of ``symfold fold``).

A spec describes the two reference strips (interface curves R1, R2 and outer boundaries R̄1, R̄2),
the deformed crease r(s), the branches (σL, δL, σR, δR) to build and the mesh resolution. The
format is documented field by field in ``docs/spec.md``. Every validation error is a ``SpecError``
naming the offending field (e.g. ``left.outer.distance``); geometric impossibilities found while
building the curves are ``GeometryError`` with the field and, where it applies, the station.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from symfold import validate
from symfold.errors import SpecError
from symfold.geometry import tables
from symfold.geometry.crease import MAX_STATIONS, crease_from_curvature_torsion, crease_from_points
from symfold.geometry.curves import Arc, Offset, PlanarCurve, Sampled, Segment, Window
from symfold.geometry.expressions import Expression
from symfold.geometry.fold import ALL_BRANCHES
from symfold.geometry.tables import MAX_SPEC_BYTES, read_toml
from symfold.units import LENGTH_UNITS_MM

__all__ = ["FoldSpec", "Expression", "load_spec", "parse_spec", "planar_curve", "function_of_s", "read_toml",
           "MAX_SPEC_BYTES", "LENGTH_UNITS_MM"]

DEFAULT_STATIONS = 200
#: Mesh limits, so that a fold finishes in reasonable time and memory: points along each generator,
#: and vertices per flank (stations × points per generator; the OBJ/FOLD files grow with it).
MAX_POINTS_PER_GENERATOR = 1000
MAX_FLANK_VERTICES = 1_000_000
MAX_TITLE = 200  # characters: the title is printed on the figures
DEFAULT_POINTS_PER_GENERATOR = 40
DEFAULT_LENGTH_TOLERANCE = 1e-6


# --------------------------------------------------------------------------------------------------
# Curves
# --------------------------------------------------------------------------------------------------

_CURVE_KEYS = {
    "arc": ({"type", "geodesic_curvature", "curvature", "length", "start", "heading_deg"}, {"type"}),
    "segment": ({"type", "length", "start", "heading_deg"}, {"type"}),
    "sampled": ({"type", "points", "file", "smoothing"}, {"type"}),
    "offset": ({"type", "distance"}, {"type", "distance"}),
}


def planar_curve(table, where, side, base_dir, default_length, interface=None) -> PlanarCurve:
    """One planar curve of a strip from its table (an interface, or an outer boundary if ``interface``): the one
    reader of ``arc``, ``segment``, ``sampled`` and ``offset`` tables (fold specs and ``--curve`` files)."""
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    kinds = ("arc", "segment", "sampled", "offset") if interface is not None else ("arc", "segment", "sampled")
    kind = tables.string(table, "type", where, choices=kinds)
    allowed, required = _CURVE_KEYS[kind]
    if interface is not None and kind in ("arc", "segment"):
        required = required | {"length"}
    tables.check_keys(table, allowed, required, where)
    if kind == "offset":
        width = tables.number(table, "distance", where, positive=True)
        signed = width if side == "left" else -width
        return tables.with_field(f"{where}", lambda: Offset(interface, signed))
    if kind == "sampled":
        points, name = tables.points(table, where, 2, base_dir)
        smoothing = tables.number(table, "smoothing", where, default=0.0, nonnegative=True)
        return tables.with_field(name, lambda: Sampled(points, smoothing=smoothing))
    start = (0.0, 0.0)
    if "start" in table:
        start = tuple(tables.array(table["start"], f"{where}.start", min_rows=2))
        if len(start) != 2:
            raise SpecError(f"{where}.start", "must be a list of 2 numbers [x, y]")
    heading = math.radians(tables.number(table, "heading_deg", where, default=0.0))
    length = tables.number(table, "length", where, default=default_length, positive=True)
    if kind == "arc":
        key = tables.renamed(table, "geodesic_curvature", "curvature", where)  # curvature: the old name
        geodesic_curvature = tables.number(table, key, where)
        return tables.with_field(where, lambda: Arc(geodesic_curvature, length, start, heading))
    return tables.with_field(where, lambda: Segment(length, start, heading))


class _MatchedLength(Window):
    """An interface whose length differs from the crease's within ``length_tolerance``, cut (or held) to it.

    Stations beyond the interface's own end are evaluated at its end point (an error of at most the
    tolerated length difference).
    """

    def __init__(self, base: PlanarCurve, length: float):
        super().__init__(base, 0.0, length)

    def __repr__(self):
        return repr(self.base)

    def intersect_rays(self, origins, directions):
        return self.base.intersect_rays(origins, directions)


# --------------------------------------------------------------------------------------------------
# The crease
# --------------------------------------------------------------------------------------------------

def function_of_s(value, name, length, arclength):
    """(f, f') on [0, length] from a number, an expression of s (exact derivative) or samples on ``arclength``
    (a cubic spline; evenly spaced when None): the one reader of κ(s), τ(s) and κg(s) fields."""
    if isinstance(value, bool):
        raise SpecError(name, f"must be a number, an expression of s or a list of samples, got {value!r}")
    if isinstance(value, (int, float)):
        constant = validate.number(value, name)
        return (lambda s: np.full(np.shape(np.atleast_1d(s)),
                                  constant)), (lambda s: np.zeros(np.shape(np.atleast_1d(s))))
    if isinstance(value, str):
        expression = Expression(value, name)
        return expression, expression.derivative
    if isinstance(value, list):
        samples = tables.array(value, name, min_rows=4)
        grid = arclength if arclength is not None else np.linspace(0.0, length, samples.size)
        if grid.shape != samples.shape:
            raise SpecError(name, f"has {samples.size} samples but crease.arclength has {grid.size}")
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(grid, samples)
        return (lambda s: spline(np.atleast_1d(s))), (lambda s: spline(np.atleast_1d(s), 1))
    raise SpecError(name, f"must be a number, an expression of s or a list of samples, got {type(value).__name__}")


def _crease_builder(table, base_dir):
    """(crease length, builder(stations) -> Crease) from the [crease] table."""
    where = "crease"
    if not isinstance(table, dict):
        raise SpecError(where, "must be a table")
    kind = tables.string(table, "type", where, choices=("points", "curvature_torsion"))
    if kind == "points":
        tables.check_keys(table, {"type", "points", "file", "smoothing"}, {"type"}, where)
        points, name = tables.points(table, where, 3, base_dir)
        smoothing = tables.number(table, "smoothing", where, default=0.0, nonnegative=True)

        def build(stations):
            return tables.with_field(name, lambda: crease_from_points(points, stations, smoothing=smoothing))

        return build
    tables.check_keys(table, {"type", "length", "curvature", "torsion", "arclength"},
                {"type", "length", "curvature", "torsion"}, where)
    length = tables.number(table, "length", where, positive=True)
    arclength = tables.arclength(table, where, length)
    curvature, curvature_derivative = function_of_s(table["curvature"], "crease.curvature", length, arclength)
    torsion, _ = function_of_s(table["torsion"], "crease.torsion", length, arclength)

    def build(stations):
        s = np.linspace(0.0, length, stations)
        curvature(s), torsion(s)  # non-finite values raise SpecError naming the field and station
        return tables.with_field("crease.curvature", lambda: crease_from_curvature_torsion(
            curvature, torsion, length, stations, curvature_derivative=curvature_derivative))

    return build


# --------------------------------------------------------------------------------------------------
# The whole spec
# --------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class FoldSpec:
    """A validated spec: the four planar curves, a crease builder, the branches and the mesh."""

    title: str
    length_unit: str
    left_interface: PlanarCurve
    left_outer: PlanarCurve
    right_interface: PlanarCurve
    right_outer: PlanarCurve
    branches: tuple
    stations: int
    points_per_generator: int
    length_tolerance: float
    crease_length: float
    source: str | None = None
    build_crease: Callable[[int], Any] = field(default=None, repr=False, compare=False)

    def crease(self, stations: int | None = None):
        """The deformed crease sampled at ``stations`` stations (default: the spec's mesh.stations)."""
        return self.build_crease(int(stations or self.stations))

    def with_mesh(self, stations: int | None = None, points_per_generator: int | None = None,
                  branches=None) -> FoldSpec:
        """A copy with another resolution or set of branches (command-line overrides)."""
        changes = {}
        if stations is not None or points_per_generator is not None:
            changes["stations"], changes["points_per_generator"] = check_mesh(
                self.stations if stations is None else stations,
                self.points_per_generator if points_per_generator is None else points_per_generator)
        if branches:
            changes["branches"] = parse_branches(list(branches), "branches")
        return replace(self, **changes)

    def to_dict(self):
        return {
            "title": self.title, "length_unit": self.length_unit, "source": self.source,
            "crease_length": self.crease_length, "stations": self.stations,
            "points_per_generator": self.points_per_generator,
            "branches": [b.name for b in self.branches],
            "left_interface": repr(self.left_interface), "left_outer": repr(self.left_outer),
            "right_interface": repr(self.right_interface), "right_outer": repr(self.right_outer),
        }


def check_mesh(stations, points_per_generator) -> tuple[int, int]:
    """Stations and points per generator within the mesh limits (SpecError naming mesh.* otherwise)."""
    stations = validate.integer(stations, "mesh.stations", low=3, high=MAX_STATIONS)
    points = validate.integer(points_per_generator, "mesh.points_per_generator", low=2, high=MAX_POINTS_PER_GENERATOR)
    if stations * points > MAX_FLANK_VERTICES:
        raise SpecError("mesh.stations", f"{stations} stations × {points} points per generator = {stations * points} "
                        f"vertices per flank; at most {MAX_FLANK_VERTICES} (time, memory and file sizes grow with "
                        "them)")
    return stations, points


def parse_branches(value, name="branches"):
    """Branches from names (``Branch.name``), 4-lists [σL, δL, σR, δR], or ["all"]."""
    if not isinstance(value, list) or not value:
        raise SpecError(name, "must be a non-empty list of branch names, [σL, δL, σR, δR] lists, or [\"all\"]")
    by_name = {b.name: b for b in ALL_BRANCHES}
    by_signs = {(b.sigma_left, b.delta_left, b.sigma_right, b.delta_right): b for b in ALL_BRANCHES}
    known = ", ".join(by_name)
    chosen = []
    for i, item in enumerate(value):
        where = f"{name}[{i}]"
        if item == "all":
            chosen.extend(ALL_BRANCHES)
            continue
        if isinstance(item, str):
            if item not in by_name:
                raise SpecError(where, f"unknown branch {item!r} (known: all, {known})")
            chosen.append(by_name[item])
            continue
        if isinstance(item, list) and len(item) == 4 and all(
                isinstance(x, int) and not isinstance(x, bool) for x in item):
            if tuple(item) not in by_signs:
                raise SpecError(where, f"{item} is not an admissible branch [σL, δL, σR, δR]: the sign rules "
                                       f"need σL·δL < 0 and σR·δR > 0 (known: {known})")
            chosen.append(by_signs[tuple(item)])
            continue
        raise SpecError(where, f"must be a branch name or a list [σL, δL, σR, δR], got {item!r}")
    unique = []
    for branch in chosen:
        if branch not in unique:
            unique.append(branch)
    return tuple(unique)


_TOP_KEYS = {"title", "length_unit", "length_tolerance", "branches", "crease", "left", "right", "mesh"}


def parse_spec(data: dict, base_dir: Path | None = None, source: str | None = None) -> FoldSpec:
    """Validate a spec given as a mapping (as TOML parses it); ``base_dir`` resolves CSV paths."""
    tables.check_keys(data, _TOP_KEYS, {"crease", "left", "right"}, "")
    title = tables.string(data, "title", "", default="curved-crease origami")
    if len(title) > MAX_TITLE:
        raise SpecError("title", f"{len(title)} characters; at most {MAX_TITLE} (it is printed on the figures)")
    unit = tables.string(data, "length_unit", "", choices=tuple(LENGTH_UNITS_MM), default="mm")
    tolerance = tables.number(data, "length_tolerance", "", default=DEFAULT_LENGTH_TOLERANCE, positive=True)
    mesh = data.get("mesh", {})
    tables.check_keys(mesh, {"stations", "points_per_generator"}, set(), "mesh")
    stations, points_per_generator = check_mesh(
        tables.integer(mesh, "stations", "mesh", DEFAULT_STATIONS, 3),
        tables.integer(mesh, "points_per_generator", "mesh", DEFAULT_POINTS_PER_GENERATOR, 2))
    branches = parse_branches(data["branches"], "branches") if "branches" in data else tuple(ALL_BRANCHES)

    build_crease = _crease_builder(data["crease"], base_dir)
    crease = build_crease(stations)  # validates the crease (finite, no inflection) once
    crease_length = float(crease.s[-1])

    curves = {}
    for side in ("left", "right"):
        strip = data[side]
        tables.check_keys(strip, {"interface", "outer"}, {"interface", "outer"}, side)
        interface = planar_curve(strip["interface"], f"{side}.interface", side, base_dir, crease_length)
        mismatch = abs(interface.length - crease_length)
        if mismatch > tolerance * crease_length:
            table = strip["interface"]
            key = "length" if "length" in table else ("points" if "points" in table else
                                                      ("file" if "file" in table else "length"))
            raise SpecError(f"{side}.interface.{key}",
                            f"interface length {interface.length:.6g} differs from the crease length "
                            f"{crease_length:.6g} by {mismatch:.3g} (more than length_tolerance = {tolerance:g} "
                            f"relative): the interface must map isometrically onto the crease")
        outer = planar_curve(strip["outer"], f"{side}.outer", side, base_dir, crease_length, interface=interface)
        if interface.length != crease_length:
            interface = _MatchedLength(interface, crease_length)
        curves[side] = (interface, outer)
    return FoldSpec(title=title, length_unit=unit, left_interface=curves["left"][0], left_outer=curves["left"][1],
                    right_interface=curves["right"][0], right_outer=curves["right"][1], branches=branches,
                    stations=stations, points_per_generator=points_per_generator, length_tolerance=tolerance,
                    crease_length=crease_length, source=source, build_crease=build_crease)


def load_spec(path) -> FoldSpec:
    """Read and validate a TOML spec file (CSV paths inside are relative to the spec's folder)."""
    path = Path(path)
    return parse_spec(read_toml(path), base_dir=path.parent, source=str(path))
