"""The crease arc of a shell model from a curve file in the fold spec's interface format (docs/spec.md).

A curve file is a TOML table of one interface — ``type = "arc"``, ``geodesic_curvature`` (κg, signed;
``curvature``, its old name, is still read),
``length``, optional ``start`` and ``heading_deg`` (the position does not matter here) — either at the
top level or as ``[interface]``; or a whole fold spec, whose ``[left.interface]`` is taken (its
length defaults to the crease's, its ``[left.outer]`` offset distance is the strip width) and whose
``[right.interface]`` must be its mirror image. Only
``arc`` interfaces can be meshed as the degenerate origami; anything else is refused by name.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from symfold.errors import SpecError
from symfold.geometry import tables
from symfold.results import Result

ARC_KEYS = {"type", "geodesic_curvature", "curvature", "length", "start", "heading_deg"}
MAX_FILE_BYTES = 1 << 20
#: the radii R = 1/|κg| the shell model is run for (it is scale-free; beyond them ccx's fixed-format deck and
#: its solver lose digits)
RADIUS_RANGE = (1e-6, 1e6)


@dataclass(frozen=True)
class CreaseArc(Result):
    """A circular crease of radius 1/|κg| and arc angle L |κg|."""

    radius: float
    arc_angle_deg: float
    length: float
    geodesic_curvature: float  # κg, signed
    source: str
    width: float | None = None  # a fold spec's left.outer offset distance, the strip's width
    width_field: str | None = field(default=None, metadata={"serialise": False})  # where the width came from


def arc_from_table(table: dict, where: str = "curve", default_length: float | None = None) -> CreaseArc:
    """Validate one interface table and return its arc."""
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    kind = table.get("type")
    if kind != "arc":
        raise SpecError(f"{where}.type", f"the shell model meshes circular creases only (type = \"arc\"), "
                                         f"got {kind!r}; general curves are not supported by `symfold fem`")
    tables.check_keys(table, ARC_KEYS, {"type"}, where)
    key = tables.renamed(table, "geodesic_curvature", "curvature", where)  # curvature: the old name
    geodesic_curvature = tables.number(table, key, where)
    if geodesic_curvature == 0.0:
        raise SpecError(f"{where}.{key}", "must be nonzero: a straight crease has no geodesic curvature")
    low, high = (1.0 / bound for bound in reversed(RADIUS_RANGE))
    if not low <= abs(geodesic_curvature) <= high:
        raise SpecError(f"{where}.{key}", f"|{key}| = 1/R must lie between {low:g} and {high:g} (the radii the "
                                          f"shell model is run for), got {geodesic_curvature:g}")
    length = tables.number(table, "length", where, positive=True,
                           default=None if default_length is None else float(default_length))
    angle = math.degrees(length * abs(geodesic_curvature))
    if not 0.0 < angle < 360.0:
        raise SpecError(f"{where}.length", f"length × |{key}| must be an arc angle below 360°, got {angle:.6g}°")
    return CreaseArc(radius=1.0 / abs(geodesic_curvature), arc_angle_deg=angle, length=length,
                     geodesic_curvature=geodesic_curvature, source=where)


def load_curve(path) -> CreaseArc:
    """Read a curve file (see the module docstring)."""
    data = tables.read_toml(path, "--curve", MAX_FILE_BYTES)
    if "left" in data:
        left = data["left"].get("interface") if isinstance(data["left"], dict) else None
        crease = data.get("crease", {})
        default = crease.get("length") if isinstance(crease, dict) else None
        arc = arc_from_table(left, "left.interface", default_length=default)
        right = data.get("right", {}).get("interface") if isinstance(data.get("right"), dict) else None
        if right is not None:
            mirror = arc_from_table(right, "right.interface", default_length=arc.length)
            if not math.isclose(mirror.geodesic_curvature, -arc.geodesic_curvature, rel_tol=1e-9) or \
                    not math.isclose(mirror.length, arc.length, rel_tol=1e-9):
                key = tables.renamed(right, "geodesic_curvature", "curvature", "right.interface")
                raise SpecError(f"right.interface.{key}", "the degenerate origami needs the right interface to "
                                                             "mirror the left one (curvature −κg, same length)")
        outer = data["left"].get("outer")
        if isinstance(outer, dict) and outer.get("type") == "offset":
            arc = replace(arc, width=tables.number(outer, "distance", "left.outer"), width_field="left.outer.distance")
        return arc
    if "interface" in data:
        return arc_from_table(data["interface"], "interface")
    if isinstance(data.get("curve"), dict):  # a CURVE.toml of `symfold buckle --curve` (title, length_unit, [curve])
        unknown = sorted(set(data) - {"title", "length_unit", "curve"})
        if unknown:
            raise SpecError(unknown[0], "unknown key (allowed here: curve, length_unit, title)")
        return arc_from_table(data["curve"], "curve")
    return arc_from_table(data, "curve")
