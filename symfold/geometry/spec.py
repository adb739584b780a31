"""The TOML specification of a two-strip curved-crease origami (the input of ``symfold fold``).

A spec describes the two reference strips (interface curves R1, R2 and outer boundaries R̄1, R̄2),
the deformed crease r(s), the branches (σL, δL, σR, δR) to build and the mesh resolution. The
format is documented field by field in ``docs/spec.md``. Every validation error is a ``SpecError``
naming the offending field (e.g. ``left.outer.distance``); geometric impossibilities found while
building the curves are ``GeometryError`` with the field and, where it applies, the station.
"""
from __future__ import annotations

import ast
import csv
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from symfold.geometry.curves import (Arc, Offset, PlanarCurve, Sampled, Segment, crease_from_curvature_torsion,
                            crease_from_points)
from symfold.errors import GeometryError, SpecError

__all__ = ["FoldSpec", "Expression", "load_spec", "parse_spec", "LENGTH_UNITS_MM"]

#: millimetres per length unit, for the true-scale SVG cutting pattern
LENGTH_UNITS_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}

DEFAULT_STATIONS = 200
DEFAULT_POINTS_PER_GENERATOR = 40
DEFAULT_LENGTH_TOLERANCE = 1e-6


# --------------------------------------------------------------------------------------------------
# A safe evaluator for functions of arclength s
# --------------------------------------------------------------------------------------------------

def _d_sqrt(u):
    return 0.5 / np.sqrt(u)


#: name -> (value, derivative of the value with respect to its argument)
_FUNCTIONS: dict[str, tuple[Callable, Callable]] = {
    "sin": (np.sin, np.cos),
    "cos": (np.cos, lambda u: -np.sin(u)),
    "tan": (np.tan, lambda u: 1.0 / np.cos(u) ** 2),
    "arcsin": (np.arcsin, lambda u: 1.0 / np.sqrt(1.0 - u * u)),
    "arccos": (np.arccos, lambda u: -1.0 / np.sqrt(1.0 - u * u)),
    "arctan": (np.arctan, lambda u: 1.0 / (1.0 + u * u)),
    "sinh": (np.sinh, np.cosh),
    "cosh": (np.cosh, np.sinh),
    "tanh": (np.tanh, lambda u: 1.0 / np.cosh(u) ** 2),
    "exp": (np.exp, np.exp),
    "log": (np.log, lambda u: 1.0 / u),
    "log10": (np.log10, lambda u: 1.0 / (u * math.log(10.0))),
    "sqrt": (np.sqrt, _d_sqrt),
    # abs keeps an imaginary perturbation (u·sign(Re u)) so complex-step differentiation stays exact
    "abs": (lambda u: u * np.sign(u.real) if np.iscomplexobj(u) else np.abs(u), lambda u: np.sign(np.real(u))),
}
_FUNCTIONS["asin"] = _FUNCTIONS["arcsin"]
_FUNCTIONS["acos"] = _FUNCTIONS["arccos"]
_FUNCTIONS["atan"] = _FUNCTIONS["arctan"]
_CONSTANTS = {"pi": math.pi, "e": math.e}
_MAX_EXPRESSION = 2000


class Expression:
    """A function of arclength parsed from text with ``ast``: numbers, ``s``, + − * / **, and numpy functions.

    Nothing else is accepted (no attribute access, no other names, no keywords), so evaluating a spec
    never runs arbitrary code. Evaluation carries the exact derivative along (forward mode).
    """

    def __init__(self, text: str, field: str, variable: str = "s"):
        self.text = text
        self.field = field
        self.variable = variable
        if len(text) > _MAX_EXPRESSION:
            raise SpecError(field, f"expression longer than {_MAX_EXPRESSION} characters")
        try:
            tree = ast.parse(text.strip(), mode="eval")
        except SyntaxError as error:
            raise SpecError(field, f"cannot parse expression {text!r}: {error.msg}") from None
        self._check(tree.body)
        self._tree = tree.body

    def _check(self, node):
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise SpecError(self.field, f"only numbers are allowed as constants, got {node.value!r}")
        elif isinstance(node, ast.Name):
            if node.id != self.variable and node.id not in _CONSTANTS:
                raise SpecError(self.field, f"unknown name {node.id!r} (allowed: {self.variable}, pi, e and "
                                            f"the functions {', '.join(sorted(_FUNCTIONS))})")
        elif isinstance(node, ast.BinOp):
            if not isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)):
                raise SpecError(self.field, f"operator {type(node.op).__name__} is not allowed (use + - * / **)")
            self._check(node.left)
            self._check(node.right)
        elif isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, (ast.UAdd, ast.USub)):
                raise SpecError(self.field, f"operator {type(node.op).__name__} is not allowed")
            self._check(node.operand)
        elif isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in _FUNCTIONS:
                name = node.func.id if isinstance(node.func, ast.Name) else ast.unparse(node.func)
                raise SpecError(self.field, f"function {name!r} is not allowed (allowed: {', '.join(sorted(_FUNCTIONS))})")
            if node.keywords or len(node.args) != 1:
                raise SpecError(self.field, f"{node.func.id}() takes exactly one argument")
            self._check(node.args[0])
        else:
            raise SpecError(self.field, f"{type(node).__name__} is not allowed in an expression "
                                        f"(only numbers, {self.variable}, + - * / ** and functions)")

    def _eval(self, node, s):
        """(value, d value / ds) of a checked node."""
        if isinstance(node, ast.Constant):
            return np.full(s.shape, float(node.value)), np.zeros(s.shape)
        if isinstance(node, ast.Name):
            if node.id == self.variable:
                return s.copy(), np.ones(s.shape)
            return np.full(s.shape, _CONSTANTS[node.id]), np.zeros(s.shape)
        if isinstance(node, ast.UnaryOp):
            v, d = self._eval(node.operand, s)
            return (-v, -d) if isinstance(node.op, ast.USub) else (v, d)
        if isinstance(node, ast.Call):
            v, d = self._eval(node.args[0], s)
            value, slope = _FUNCTIONS[node.func.id]
            return value(v), slope(v) * d
        a, da = self._eval(node.left, s)
        b, db = self._eval(node.right, s)
        op = node.op
        if isinstance(op, ast.Add):
            return a + b, da + db
        if isinstance(op, ast.Sub):
            return a - b, da - db
        if isinstance(op, ast.Mult):
            return a * b, da * b + a * db
        if isinstance(op, ast.Div):
            return a / b, (da * b - a * db) / (b * b)
        value = a ** b
        derivative = b * a ** (b - 1.0) * da
        if np.any(db != 0):
            derivative = derivative + value * np.log(a) * db
        return value, derivative

    def evaluate(self, s, derivative: bool = False):
        """Values (and d/ds if asked) at stations s; SpecError naming the station if not finite."""
        s = np.atleast_1d(np.asarray(s))
        s = s if np.iscomplexobj(s) else s.astype(float)  # complex input: complex-step differentiation
        with np.errstate(all="ignore"):
            value, slope = self._eval(self._tree, s)
        for name, array in (("value", value), ("derivative", slope)) if derivative else (("value", value),):
            bad = ~np.isfinite(array)
            if np.any(bad):
                station = float(s[int(np.argmax(bad))])
                raise SpecError(self.field, f"{self.text!r} is not finite ({name}) at s = {station:.6g}")
        return (value, slope) if derivative else value

    def __call__(self, s):
        return self.evaluate(s)

    def derivative(self, s):
        return self.evaluate(s, derivative=True)[1]


# --------------------------------------------------------------------------------------------------
# Field checks
# --------------------------------------------------------------------------------------------------

def _check_keys(table: dict, allowed: set[str], required: set[str], where: str):
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise SpecError(f"{where}.{key}" if where else key,
                            f"unknown key (allowed here: {', '.join(sorted(allowed))})")
    for key in sorted(required):
        if key not in table:
            raise SpecError(f"{where}.{key}" if where else key, "missing required field")


def _number(table, key, where, default=None, positive=False, nonnegative=False):
    name = f"{where}.{key}" if where else key
    if key not in table:
        if default is None:
            raise SpecError(name, "missing required field")
        return default
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(name, f"must be a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(name, f"must be a finite number, got {value}")
    if positive and value <= 0:
        raise SpecError(name, f"must be positive, got {value:g}")
    if nonnegative and value < 0:
        raise SpecError(name, f"must not be negative, got {value:g}")
    return value


def _integer(table, key, where, default, minimum):
    name = f"{where}.{key}" if where else key
    if key not in table:
        return default
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(name, f"must be an integer, got {type(value).__name__} {value!r}")
    if value < minimum:
        raise SpecError(name, f"must be at least {minimum}, got {value}")
    return value


def _string(table, key, where, choices=None, default=None):
    name = f"{where}.{key}" if where else key
    if key not in table:
        if default is None:
            raise SpecError(name, "missing required field")
        return default
    value = table[key]
    if not isinstance(value, str):
        raise SpecError(name, f"must be a string, got {type(value).__name__} {value!r}")
    if choices is not None and value not in choices:
        raise SpecError(name, f"must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
    return value


def _array(value, name, columns=None, min_rows=2):
    """A finite float array from a TOML list (of numbers, or of rows of ``columns`` numbers)."""
    if not isinstance(value, list):
        raise SpecError(name, f"must be a list, got {type(value).__name__}")
    for i, row in enumerate(value):
        items = row if columns is not None else [row]
        if columns is not None and (not isinstance(row, list) or len(row) != columns):
            raise SpecError(f"{name}[{i}]", f"must be a list of {columns} numbers, got {row!r}")
        for item in items:
            if isinstance(item, bool) or not isinstance(item, (int, float)):
                raise SpecError(f"{name}[{i}]", f"must contain numbers only, got {item!r}")
            if not math.isfinite(float(item)):
                raise SpecError(f"{name}[{i}]", f"must be finite, got {item}")
    array = np.asarray(value, dtype=float)
    if array.shape[0] < min_rows:
        raise SpecError(name, f"needs at least {min_rows} entries, got {array.shape[0]}")
    return array


def _read_csv(path: Path, columns: int, name: str) -> np.ndarray:
    """Rows of ``columns`` numbers from a CSV file (a non-numeric first line is a header; # comments)."""
    if not path.is_file():
        raise SpecError(name, f"file not found: {path}")
    rows = []
    with path.open(newline="") as handle:
        for number, row in enumerate(csv.reader(handle), start=1):
            cells = [c.strip() for c in row]
            if not cells or all(not c for c in cells) or cells[0].startswith("#"):
                continue
            try:
                values = [float(c) for c in cells if c]
            except ValueError:
                if not rows:
                    continue  # header line
                raise SpecError(name, f"{path.name} line {number}: not a number in {row!r}") from None
            if len(values) != columns:
                raise SpecError(name, f"{path.name} line {number}: expected {columns} columns, got {len(values)}")
            if not all(math.isfinite(v) for v in values):
                raise SpecError(name, f"{path.name} line {number}: non-finite number")
            rows.append(values)
    if len(rows) < 4:
        raise SpecError(name, f"{path.name}: needs at least 4 points, got {len(rows)}")
    return np.asarray(rows, dtype=float)


def _points(table, where, columns, base_dir):
    has_points, has_file = "points" in table, "file" in table
    if has_points == has_file:
        raise SpecError(f"{where}.points", "give exactly one of 'points' (inline list) or 'file' (CSV path)")
    if has_points:
        return _array(table["points"], f"{where}.points", columns=columns, min_rows=4), f"{where}.points"
    file = _string(table, "file", where)
    path = Path(file)
    if not path.is_absolute():
        path = (base_dir or Path.cwd()) / path
    return _read_csv(path, columns, f"{where}.file"), f"{where}.file"


def _geometry(where: str, build: Callable):
    """Run a curve constructor, re-raising its GeometryError with the spec's field path."""
    try:
        return build()
    except GeometryError as error:
        text = str(error)
        prefix = []
        if error.field:
            prefix.append(error.field)
        if error.station is not None:
            prefix.append(f"at s = {error.station:.6g}")
        if prefix and text.startswith(" ".join(prefix) + ": "):
            text = text[len(" ".join(prefix)) + 2:]
        sub = error.field
        if sub and "." in sub:
            field_name = sub
        elif not sub or sub in ("arc", "rays") or where.endswith("." + sub):
            field_name = where
        else:
            field_name = f"{where}.{sub}"
        raise GeometryError(text, station=error.station, field=field_name) from None


# --------------------------------------------------------------------------------------------------
# Curves
# --------------------------------------------------------------------------------------------------

_CURVE_KEYS = {
    "arc": ({"type", "curvature", "length", "start", "heading_deg"}, {"type", "curvature"}),
    "segment": ({"type", "length", "start", "heading_deg"}, {"type"}),
    "sampled": ({"type", "points", "file", "smoothing"}, {"type"}),
    "offset": ({"type", "distance"}, {"type", "distance"}),
}


def _planar_curve(table, where, side, base_dir, default_length, interface=None) -> PlanarCurve:
    """One planar curve of a strip from its table (an interface, or an outer boundary if ``interface``)."""
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    kinds = ("arc", "segment", "sampled", "offset") if interface is not None else ("arc", "segment", "sampled")
    kind = _string(table, "type", where, choices=kinds)
    allowed, required = _CURVE_KEYS[kind]
    if interface is not None and kind in ("arc", "segment"):
        required = required | {"length"}
    _check_keys(table, allowed, required, where)
    if kind == "offset":
        width = _number(table, "distance", where, positive=True)
        signed = width if side == "left" else -width
        return _geometry(f"{where}", lambda: Offset(interface, signed))
    if kind == "sampled":
        points, name = _points(table, where, 2, base_dir)
        smoothing = _number(table, "smoothing", where, default=0.0, nonnegative=True)
        return _geometry(name, lambda: Sampled(points, smoothing=smoothing))
    start = (0.0, 0.0)
    if "start" in table:
        start = tuple(_array(table["start"], f"{where}.start", min_rows=2))
        if len(start) != 2:
            raise SpecError(f"{where}.start", "must be a list of 2 numbers [x, y]")
    heading = math.radians(_number(table, "heading_deg", where, default=0.0))
    length = _number(table, "length", where, default=default_length, positive=True)
    if kind == "arc":
        curvature = _number(table, "curvature", where)
        return _geometry(where, lambda: Arc(curvature, length, start, heading))
    return _geometry(where, lambda: Segment(length, start, heading))


class _MatchedLength(PlanarCurve):
    """An interface whose length differs from the crease's within ``length_tolerance``, cut (or held) to it.

    Stations beyond the interface's own end are evaluated at its end point (an error of at most the
    tolerated length difference).
    """

    def __init__(self, base: PlanarCurve, length: float):
        self.base = base
        self.length = float(length)

    def __repr__(self):
        return repr(self.base)

    def _s(self, s):
        return np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.base.length)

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

    def intersect_rays(self, origins, directions):
        return self.base.intersect_rays(origins, directions)


# --------------------------------------------------------------------------------------------------
# The crease
# --------------------------------------------------------------------------------------------------

def _function_of_s(value, name, length, arclength):
    """A callable (with exact derivative when an expression) from a number, an expression or samples."""
    if isinstance(value, bool):
        raise SpecError(name, f"must be a number, an expression of s or a list of samples, got {value!r}")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise SpecError(name, f"must be finite, got {value}")
        constant = float(value)
        return (lambda s: np.full(np.shape(np.atleast_1d(s)), constant)), (lambda s: np.zeros(np.shape(np.atleast_1d(s))))
    if isinstance(value, str):
        expression = Expression(value, name)
        return expression, expression.derivative
    if isinstance(value, list):
        samples = _array(value, name, min_rows=4)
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
    kind = _string(table, "type", where, choices=("points", "curvature_torsion"))
    if kind == "points":
        _check_keys(table, {"type", "points", "file", "smoothing"}, {"type"}, where)
        points, name = _points(table, where, 3, base_dir)
        smoothing = _number(table, "smoothing", where, default=0.0, nonnegative=True)

        def build(stations):
            return _geometry(name, lambda: crease_from_points(points, stations, smoothing=smoothing))

        return build
    _check_keys(table, {"type", "length", "curvature", "torsion", "arclength"},
                {"type", "length", "curvature", "torsion"}, where)
    length = _number(table, "length", where, positive=True)
    arclength = None
    if "arclength" in table:
        arclength = _array(table["arclength"], "crease.arclength", min_rows=4)
        if not np.all(np.diff(arclength) > 0) or abs(arclength[0]) > 1e-12 * length \
                or abs(arclength[-1] - length) > 1e-9 * length:
            raise SpecError("crease.arclength", "must increase from 0 to crease.length")
    curvature, curvature_derivative = _function_of_s(table["curvature"], "crease.curvature", length, arclength)
    torsion, _ = _function_of_s(table["torsion"], "crease.torsion", length, arclength)

    def build(stations):
        s = np.linspace(0.0, length, stations)
        curvature(s), torsion(s)  # non-finite values raise SpecError naming the field and station
        return _geometry("crease.curvature", lambda: crease_from_curvature_torsion(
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
                  branches=None) -> "FoldSpec":
        """A copy with another resolution or set of branches (command-line overrides)."""
        from dataclasses import replace

        changes = {}
        if stations is not None:
            if int(stations) < 3:
                raise SpecError("mesh.stations", f"must be at least 3, got {stations}")
            changes["stations"] = int(stations)
        if points_per_generator is not None:
            if int(points_per_generator) < 2:
                raise SpecError("mesh.points_per_generator", f"must be at least 2, got {points_per_generator}")
            changes["points_per_generator"] = int(points_per_generator)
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


def parse_branches(value, name="branches"):
    """Branches from names (``Branch.name``), 4-lists [σL, δL, σR, δR], or ["all"]."""
    from symfold.geometry.fold import ALL_BRANCHES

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
    from symfold.geometry.fold import ALL_BRANCHES

    _check_keys(data, _TOP_KEYS, {"crease", "left", "right"}, "")
    title = _string(data, "title", "", default="curved-crease origami")
    unit = _string(data, "length_unit", "", choices=tuple(LENGTH_UNITS_MM), default="mm")
    tolerance = _number(data, "length_tolerance", "", default=DEFAULT_LENGTH_TOLERANCE, positive=True)
    mesh = data.get("mesh", {})
    _check_keys(mesh, {"stations", "points_per_generator"}, set(), "mesh")
    stations = _integer(mesh, "stations", "mesh", DEFAULT_STATIONS, 3)
    points_per_generator = _integer(mesh, "points_per_generator", "mesh", DEFAULT_POINTS_PER_GENERATOR, 2)
    branches = parse_branches(data["branches"], "branches") if "branches" in data else tuple(ALL_BRANCHES)

    build_crease = _crease_builder(data["crease"], base_dir)
    crease = build_crease(stations)  # validates the crease (finite, no inflection) once
    crease_length = float(crease.s[-1])

    curves = {}
    for side in ("left", "right"):
        strip = data[side]
        _check_keys(strip, {"interface", "outer"}, {"interface", "outer"}, side)
        interface = _planar_curve(strip["interface"], f"{side}.interface", side, base_dir, crease_length)
        mismatch = abs(interface.length - crease_length)
        if mismatch > tolerance * crease_length:
            table = strip["interface"]
            key = "length" if "length" in table else ("points" if "points" in table else
                                                      ("file" if "file" in table else "length"))
            raise SpecError(f"{side}.interface.{key}",
                            f"interface length {interface.length:.6g} differs from the crease length "
                            f"{crease_length:.6g} by {mismatch:.3g} (more than length_tolerance = {tolerance:g} "
                            f"relative): the interface must map isometrically onto the crease")
        outer = _planar_curve(strip["outer"], f"{side}.outer", side, base_dir, crease_length, interface=interface)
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
    if not path.is_file():
        raise SpecError("spec", f"file not found: {path}")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise SpecError("spec", f"{path.name} is not valid TOML: {error}") from None
    except UnicodeDecodeError as error:
        raise SpecError("spec", f"{path.name} is not UTF-8 text: {error}") from None
    return parse_spec(data, base_dir=path.parent, source=str(path))
