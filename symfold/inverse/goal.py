"""GOAL.toml of ``symfold design``: the design variables, their bounds, the objective and the constraints.

Read and checked before any solve: every field is named in errors, and bounds that no member of the family
can meet (contradictory constraints, an empty family) are refused here (docs/design.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symfold import validate
from symfold.errors import SpecError
from symfold.geometry import tables
from symfold.inverse.family import BernsteinFamily
from symfold.units import LENGTH_UNITS_MM

FAMILIES = ("arc", "bezier")
MODES = ("overlaid", "symmetric", "circular")
OBJECTIVES = ("target", "max", "min")
MAX_COEFFICIENTS = 12
#: the total turning stays below 360° (the strips would overlap in the plane)
MAX_TURNING_DEG = 359.0
#: the largest end shortening of a path-load goal, as a fraction of the length
MAX_PATH_SHORTENING = 0.05


@dataclass(frozen=True)
class ModeBound:
    """A constraint min ≤ c ≤ max on the load coefficient of one mode."""

    mode: str
    low: float | None
    high: float | None
    where: str


@dataclass(frozen=True)
class DesignGoal:
    """A checked goal; coefficients and bounds dimensionless (b = L κg, radians)."""

    title: str
    length_unit: str
    family_name: str
    family: BernsteinFamily
    start: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    turning_min: float
    turning_max: float
    mode: str
    objective: str
    target: float | None
    shortening: float | None  # (b): the load coefficient at this end shortening on the mode's path
    tol: float
    constraints: tuple
    max_iterations: int
    source: str | None
    table: dict  # the goal as read (for the report)

    def describe(self) -> dict:
        return {"title": self.title, "family": self.family_name, "shortening": self.shortening,
                "coefficients": self.family.size,
                "length": self.family.length, "length_unit": self.length_unit, "mode": self.mode,
                "objective": self.objective, "target": self.target, "tol": self.tol,
                "turning_deg": [math.degrees(self.turning_min), math.degrees(self.turning_max)],
                "constraints": [{"mode": c.mode, "min": c.low, "max": c.high} for c in self.constraints],
                "source": self.source}


_TOP = {"title", "length_unit", "design", "goal", "constraint", "solver"}
_ARC = {"family", "length", "arc_angle_deg", "arc_angle_min_deg", "arc_angle_max_deg"}
_BEZIER = {"family", "length", "coefficients", "start_curvature", "curvature_min", "curvature_max", "turning_deg",
           "turning_min_deg", "turning_max_deg"}


def _degrees(table, key, where, default):
    value = tables.number(table, key, where, default=default)
    if not 0.0 < value <= MAX_TURNING_DEG:
        raise SpecError(f"{where}.{key}", f"must lie in (0, {MAX_TURNING_DEG:g}] degrees, got {value:g}")
    return math.radians(value)


def _variables(table, unit):
    """(family name, family, start b, lower b, upper b, turning min, turning max) from [design]."""
    where = "design"
    name = tables.string(table, "family", where, choices=FAMILIES)
    tables.check_keys(table, _ARC if name == "arc" else _BEZIER, {"family", "length"}, where)
    length = tables.number(table, "length", where, positive=True)
    if name == "arc":
        low = _degrees(table, "arc_angle_min_deg", where, 1.0)
        high = _degrees(table, "arc_angle_max_deg", where, MAX_TURNING_DEG)
        start = _degrees(table, "arc_angle_deg", where, None)
        if low > high:
            raise SpecError("design.arc_angle_min_deg", f"contradictory bounds: {math.degrees(low):g}° > "
                                                        f"design.arc_angle_max_deg = {math.degrees(high):g}°")
        if not low <= start <= high:
            raise SpecError("design.arc_angle_deg", f"the start {math.degrees(start):g}° lies outside the bounds "
                                                    f"[{math.degrees(low):g}°, {math.degrees(high):g}°]")
        family = BernsteinFamily(1, length)
        return name, family, np.array([start]), np.array([low]), np.array([high]), low, high
    size = tables.integer(table, "coefficients", where, 4, 2)
    if size > MAX_COEFFICIENTS:
        raise SpecError("design.coefficients", f"at most {MAX_COEFFICIENTS}, got {size}")
    family = BernsteinFamily(size, length)
    turning_min = _degrees(table, "turning_min_deg", where, 1.0)
    turning_max = _degrees(table, "turning_max_deg", where, MAX_TURNING_DEG)
    if "turning_deg" in table:
        if "turning_min_deg" in table or "turning_max_deg" in table:
            raise SpecError("design.turning_deg", "give either turning_deg or turning_min_deg/turning_max_deg")
        turning_min = turning_max = _degrees(table, "turning_deg", where, None)
    if turning_min > turning_max:
        raise SpecError("design.turning_min_deg", f"contradictory bounds: {math.degrees(turning_min):g}° > "
                                                  f"design.turning_max_deg = {math.degrees(turning_max):g}°")
    start_value = table.get("start_curvature", 0.5 * (turning_min + turning_max) / length)
    if isinstance(start_value, list):
        start = tables.array(start_value, "design.start_curvature", min_rows=1)
        if start.size != size:
            raise SpecError("design.start_curvature", f"has {start.size} values for {size} coefficients")
    else:
        start = np.full(size, validate.number(start_value, "design.start_curvature", positive=True))
    mean = float(np.mean(start))
    low = tables.number(table, "curvature_min", where, default=0.1 * mean, positive=True)
    high = tables.number(table, "curvature_max", where, default=10.0 * mean, positive=True)
    if low >= high:
        raise SpecError("design.curvature_min", f"contradictory bounds: {low:g} ≥ design.curvature_max = {high:g} "
                                                f"per {unit}")
    # Θ = L mean(a) lies in [L min a, L max a]: no member meets turning bounds outside that range
    if turning_max < low * length or turning_min > high * length:
        raise SpecError("design.turning_deg" if turning_min == turning_max else "design.turning_min_deg",
                        f"no member of the family is admissible: coefficients in [{low:g}, {high:g}] per {unit} on "
                        f"length {length:g} turn by {math.degrees(low * length):.4g}° to "
                        f"{math.degrees(high * length):.4g}°, the bounds ask {math.degrees(turning_min):.4g}° to "
                        f"{math.degrees(turning_max):.4g}°")
    if np.any(start < low) or np.any(start > high):
        raise SpecError("design.start_curvature", f"lies outside [curvature_min, curvature_max] = [{low:g}, {high:g}]")
    turning = float(np.mean(start)) * length
    if not turning_min - 1e-12 <= turning <= turning_max + 1e-12:
        if turning_min == turning_max:  # an exact turning: the start is scaled to it
            start = start * turning_min / turning
            if np.any(start < low) or np.any(start > high):
                raise SpecError("design.start_curvature", "scaled to turning_deg it leaves the curvature bounds")
        else:
            raise SpecError("design.start_curvature", f"turns by {math.degrees(turning):.4g}°, outside the turning "
                                                      "bounds")
    return name, family, start * length, np.full(size, low * length), np.full(size, high * length), \
        turning_min, turning_max


def _constraints(items, goal_mode, target) -> tuple:
    if not isinstance(items, list):
        raise SpecError("constraint", "must be an array of tables ([[constraint]])")
    out = []
    for k, table in enumerate(items):
        where = f"constraint[{k}]"
        tables.check_keys(table, {"mode", "min", "max"}, {"mode"}, where)
        mode = tables.string(table, "mode", where, choices=MODES)
        low = tables.number(table, "min", where, default=-math.inf)
        high = tables.number(table, "max", where, default=math.inf)
        if "min" not in table and "max" not in table:
            raise SpecError(where, "needs min, max or both")
        if low > high:
            raise SpecError(f"{where}.min", f"contradictory: min {low:g} > max {high:g}")
        if mode == goal_mode and target is not None and not low <= target <= high:
            raise SpecError(f"{where}.min" if target < low else f"{where}.max",
                            f"contradicts goal.target = {target:g} of the same mode")
        out.append(ModeBound(mode, low if math.isfinite(low) else None, high if math.isfinite(high) else None,
                             where))
    for k, a in enumerate(out):  # the same mode bounded twice, with no common value
        for b in out[k + 1:]:
            if a.mode == b.mode and max(a.low or -math.inf, b.low or -math.inf) > min(a.high or math.inf,
                                                                                      b.high or math.inf):
                raise SpecError(b.where, f"contradicts {a.where}: no {a.mode} load meets both")
    return tuple(out)


def parse_goal(data: dict, source: str | None = None) -> DesignGoal:
    """Check a goal given as a mapping (as TOML parses it)."""
    tables.check_keys(data, _TOP, {"design", "goal"}, "")
    title = tables.string(data, "title", "", default="design")
    unit = tables.string(data, "length_unit", "", choices=tuple(LENGTH_UNITS_MM), default="mm")
    name, family, start, lower, upper, turning_min, turning_max = _variables(data["design"], unit)
    goal = data["goal"]
    tables.check_keys(goal, {"mode", "target", "objective", "tol", "shortening"}, {"mode"}, "goal")
    mode = tables.string(goal, "mode", "goal", choices=MODES)
    if mode == "circular" and name != "arc":
        raise SpecError("goal.mode", "the circular mode exists only on arcs (family = \"arc\")")
    objective = tables.string(goal, "objective", "goal", choices=OBJECTIVES,
                              default="target" if "target" in goal else None)
    target = tables.number(goal, "target", "goal", positive=True) if objective == "target" else None
    if objective != "target" and "target" in goal:
        raise SpecError("goal.target", f"given with objective = {objective!r} (a target needs objective = "
                                       "\"target\" or none)")
    tol = validate.tolerance(goal.get("tol", 1e-6), "goal.tol", low=1e-10, high=1e-2)
    shortening = None
    if "shortening" in goal:  # on the path: the curve's chord is at least ~0.17 L below 360°; 5 % of L is safe
        shortening = tables.number(goal, "shortening", "goal", positive=True)
        if mode == "circular":
            raise SpecError("goal.shortening", "a path load is traced for the overlaid and symmetric modes only")
        if shortening > MAX_PATH_SHORTENING * family.length:
            raise SpecError("goal.shortening", f"at most {MAX_PATH_SHORTENING:g} of the length "
                                               f"({MAX_PATH_SHORTENING * family.length:g}), got {shortening:g}")
    constraints = _constraints(data.get("constraint", []), mode, target)
    if any(c.mode == "circular" for c in constraints) and name != "arc":
        raise SpecError("constraint", "the circular mode exists only on arcs (family = \"arc\")")
    solver = data.get("solver", {})
    tables.check_keys(solver, {"max_iterations"}, set(), "solver")
    iterations = tables.integer(solver, "max_iterations", "solver", 50, 1)
    return DesignGoal(title=title, length_unit=unit, family_name=name, family=family, start=start, lower=lower,
                      upper=upper, turning_min=turning_min, turning_max=turning_max, mode=mode, objective=objective,
                      target=target, shortening=shortening, tol=tol, constraints=constraints,
                      max_iterations=iterations, source=source,
                      table=data)


def read_goal(path) -> dict:
    """GOAL.toml as a mapping; SpecError("goal") when it cannot be read (``geometry.tables.read_toml``)."""
    return tables.read_toml(path, "goal")


def load_goal(path) -> DesignGoal:
    """Read and check a GOAL.toml file."""
    return parse_goal(read_goal(path), source=str(path))
