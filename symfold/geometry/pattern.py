"""The cutting pattern of a fold as a maker needs it: two pieces at true scale, to cut, fold and glue.

``cutting_pattern(origami)`` lays out, in millimetres, each strip's outline (cut), its crease (the
interface R1 or R2, red = mountain, blue = valley, seen from the printed side), the generators,
numbered registration ticks at equal arclength s on both interfaces (R1(s) and R2(s) are glued to the
same crease point r(s), so tick k of one piece meets tick k of the other), optional glue tabs on the
right piece, strip labels, a legend, a title and a scale bar. ``write_flat_svg`` writes it as SVG
(one user unit = 1 mm), ``write_flat_pdf`` as PDF (matplotlib), tiled onto pages of a paper size
with overlaps, page labels and a 50 mm check bar when it does not fit on one page.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from symfold.geometry import export
from symfold.units import LENGTH_UNITS_MM

__all__ = ["Shape", "Label", "CuttingPattern", "cutting_pattern", "interface_points", "write_flat_svg",
           "write_flat_pdf", "page_layout", "PAPER_SIZES_MM"]

#: Paper sizes (width, height) in mm, portrait.
PAPER_SIZES_MM = {"A4": (210.0, 297.0), "A3": (297.0, 420.0), "letter": (215.9, 279.4)}

#: Registration ticks per piece at most (one every half millimetre of a metre-long crease); more are refused.
MAX_TICKS = 2000
#: Boundary samples per piece at most in the separation test, which compares every pair of samples: at a
#: 2 mm spacing alone a 30 m strip took minutes and gigabytes there.
MAX_BOUNDARY_SAMPLES = 2000

INK = {"cut": "#000000", "M": "#d62728", "V": "#1f77b4", "F": "#000000", "generator": "#9a9a9a",
       "tick": "#000000", "tab": "#6a6a6a", "text": "#000000"}


@dataclass(frozen=True)
class Shape:
    """A polyline (or closed polygon) in mm, y up; ``kind`` names its role (cut, crease-M, tick, ...)."""

    points: np.ndarray
    kind: str
    stroke: str
    width: float  # mm
    closed: bool = False
    fill: str = "none"
    dash: tuple = ()
    name: str = ""  # an id for the SVG element (the outlines: left-outline, right-outline)


@dataclass(frozen=True)
class Label:
    """A text at (x, y) mm, ``size`` mm high; ``anchor`` start | middle | end."""

    x: float
    y: float
    text: str
    size: float
    kind: str
    anchor: str = "start"
    bold: bool = False
    angle: float = 0.0  # degrees, counter-clockwise about (x, y)


@dataclass(frozen=True)
class CuttingPattern:
    """Everything drawn on the sheet, in mm (y up), grouped by id (left-strip, right-strip, glue-tabs, legend)."""

    width: float
    height: float
    groups: dict  # id -> list of Shape | Label
    title: str
    tick_arclengths: np.ndarray  # (K,) s of the registration ticks, in the spec's unit
    tick_spacing_mm: float
    fold_angle_range: tuple  # (min, max) crease fold angle in degrees, as in report.json
    unit: str


def _nice_step(value: float) -> float:
    """The 1-2-5 number nearest below ``value`` (> 0)."""
    exponent = math.floor(math.log10(value))
    base = value / 10 ** exponent
    return (5.0 if base >= 5 else 2.0 if base >= 2 else 1.0) * 10 ** exponent


def _interface_tangents(flank) -> np.ndarray:
    """T(s_i) of the flank's interface in the plane: the flat generator is Rot(ωβ)T (eq:udomain), so T = Rot(−ωβ)·it."""
    omega = 1.0 if flank.side == "left" else -1.0
    g = np.asarray(flank.flat_generator, dtype=float)
    c, sn = np.cos(flank.beta), -omega * np.sin(flank.beta)
    return np.stack([c * g[:, 0] - sn * g[:, 1], sn * g[:, 0] + c * g[:, 1]], axis=1)


def interface_points(flank, s) -> tuple[np.ndarray, np.ndarray]:
    """R(s) and T(s) of the flank's interface at arclengths ``s`` (cubic Hermite through the stations, O(h⁴))."""
    stations = np.asarray(flank.s, dtype=float)
    points = np.asarray(flank.flat_vertices, dtype=float)[:, 0]
    tangents = _interface_tangents(flank)
    s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), stations[0], stations[-1])
    i = np.clip(np.searchsorted(stations, s, side="right") - 1, 0, len(stations) - 2)
    h = stations[i + 1] - stations[i]
    t = ((s - stations[i]) / h)[:, None]
    h = h[:, None]
    p = ((2 * t ** 3 - 3 * t ** 2 + 1) * points[i] + (t ** 3 - 2 * t ** 2 + t) * h * tangents[i]
         + (-2 * t ** 3 + 3 * t ** 2) * points[i + 1] + (t ** 3 - t ** 2) * h * tangents[i + 1])
    d = ((6 * t ** 2 - 6 * t) * points[i] / h + (3 * t ** 2 - 4 * t + 1) * tangents[i]
         + (-6 * t ** 2 + 6 * t) * points[i + 1] / h + (3 * t ** 2 - 2 * t) * tangents[i + 1])
    return p, d / np.linalg.norm(d, axis=1)[:, None]


def _inward(flank, tangent):
    """The unit normal pointing into the strip: N̂ × T on the left of R1, T × N̂ on the right of R2."""
    left = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
    return left if flank.side == "left" else -left


def _outline(flat_grid):
    """The boundary of a flank's flat domain: crease, last generator, far ends (reversed), first generator."""
    return np.concatenate([flat_grid[:, 0], flat_grid[-1, 1:], flat_grid[-2::-1, -1], flat_grid[0, -2:0:-1]])


def _crease_runs(origami, side):
    """The crease polyline of one piece split into runs of one assignment (M, V or F)."""
    arrays = export.fold_arrays(origami)
    ids, stations = arrays["crease_vertices"], arrays["crease_stations"]
    kind_of = {}
    for edge in arrays["crease_edges"]:
        a, b = arrays["edges"][edge]
        kind_of[(int(min(a, b)), int(max(a, b)))] = arrays["assignment"][edge]
    kinds = []
    for k in range(len(stations) - 1):
        key = (int(min(ids[k], ids[k + 1])), int(max(ids[k], ids[k + 1])))
        kinds.append(kind_of.get(key, "F") if stations[k + 1] == stations[k] + 1 else "F")
    runs, start = [], 0
    for k in range(1, len(kinds) + 1):
        if k == len(kinds) or kinds[k] != kinds[start]:
            runs.append((kinds[start], np.arange(stations[start], stations[k] + 1)))
            start = k
    return runs


def _tab_polygons(flank, scale, tick_s, width):
    """Trapezoidal glue tabs outside the flank's interface, one per interval between registration ticks."""
    length = float(flank.s[-1])
    edges = np.unique(np.concatenate([[0.0], tick_s, [length]]))
    polygons = []
    for a, b in zip(edges[:-1], edges[1:]):
        span = (b - a) * scale
        gap, slant = min(1.0, 0.12 * span), min(0.6 * width, 0.3 * span)  # the gap keeps a tick off the tabs
        if span - 2 * (gap + slant) <= 0.5:
            continue
        s_inner = np.linspace(a + (gap + slant) / scale, b - (gap + slant) / scale, 12)
        base, _ = interface_points(flank, [a + gap / scale, b - gap / scale])
        p, t = interface_points(flank, s_inner)
        out = p * scale - width * _inward(flank, t)
        polygons.append(np.concatenate([base[:1] * scale, out, base[1:] * scale]))
    return polygons


def cutting_pattern(origami, length_unit: str = "mm", title: str = "", tick_spacing: float | None = None,
                    glue_tabs: bool = False, tab_width_mm: float = 6.0, max_generators: int = 60) -> CuttingPattern:
    """The pieces, ticks, labels and legend of the branch's cutting pattern, in mm (see the module docstring).

    ``tick_spacing`` is in the spec's unit (default: a 1-2-5 step giving about 15 ticks).
    """
    if length_unit not in LENGTH_UNITS_MM:
        raise ValueError(f"unknown length unit {length_unit!r}")
    scale = LENGTH_UNITS_MM[length_unit]
    flanks = {"left": origami.left, "right": origami.right}
    length = float(origami.left.s[-1])
    step = float(tick_spacing) if tick_spacing else _nice_step(length * scale / 15.0) / scale
    if not step > 0:
        raise ValueError("tick_spacing must be positive")
    check_tick_spacing(length, step, length_unit)
    tick_s = np.arange(0.0, length * (1 + 1e-12) + 1e-12, step)
    low, high = export.crease_fold_angle_range(origami)
    runs_kinds = set()
    groups = {}
    text_size = 2.6
    tab_width = 0.0
    if glue_tabs:
        curvature = float(np.max(np.abs(origami.right.geodesic_curvature))) / scale
        tab_width = min(tab_width_mm, 0.4 / curvature) if curvature > 0 else tab_width_mm
    for side, flank in flanks.items():
        grid = np.asarray(flank.flat_vertices, dtype=float) * scale
        items = [Shape(_outline(grid), "cut", INK["cut"], 0.3, closed=True, name=f"{side}-outline")]
        n_st = grid.shape[0]
        k = max(1, int(math.ceil(n_st / max_generators)))
        for i in range(0, n_st, k):
            if flank.length_used[i] > 0:
                items.append(Shape(grid[i, [0, -1]], "generator", INK["generator"], 0.15))
        for kind, stations in _crease_runs(origami, side):
            runs_kinds.add(kind)
            items.append(Shape(grid[stations, 0], f"crease-{kind}", INK[kind], 0.5))
        # registration ticks at equal arclength, into the piece, numbered
        p, t = interface_points(flank, tick_s)
        inward = _inward(flank, t)
        room = np.interp(tick_s, flank.s, flank.length_used * np.sin(flank.beta)) * scale
        tick_length = np.minimum(3.0, 0.4 * np.maximum(room, 1e-9))
        for number, (point, normal, size, tangent, s) in enumerate(zip(p * scale, inward, tick_length, t, tick_s)):
            items.append(Shape(np.stack([point, point + size * normal]), "tick", INK["tick"], 0.25))
            where = point + (size + 0.45 * text_size + 0.6) * normal
            # a number near an end of the piece is moved along the interface, off the end's outline
            # (by half its width, and by how far the end's generator leans over at the number's distance)
            lean = (size + 0.45 * text_size + 0.6) / max(abs(math.tan(float(np.interp(s, flank.s, flank.beta)))), 0.2)
            half = 0.5 * 0.6 * text_size * len(str(number)) + 1.5 + lean
            into = max(0.0, half - s * scale) - max(0.0, half - (length - s) * scale)
            where = where + into * np.asarray(tangent) / max(float(np.linalg.norm(tangent)), 1e-12)
            items.append(Label(float(where[0]), float(where[1] - 0.35 * text_size), str(number), text_size,
                               "tick-label", "middle"))
        # the strip's label along the interface, where the strip is widest in its middle 60 %: beyond the
        # tick numbers if there is room, else just outside the piece's outer edge
        middle = (flank.s >= 0.2 * length) & (flank.s <= 0.8 * length)
        s_mid = float(flank.s[middle][np.argmax(flank.length_used[middle])]) if np.any(middle) else 0.5 * length
        point, tangent = interface_points(flank, [s_mid])
        room = float(np.interp(s_mid, flank.s, flank.length_used * np.sin(flank.beta))) * scale  # ⟂ width
        zone = float(np.max(tick_length)) + text_size + 1.0  # the ticks and their numbers
        size = float(np.clip((room - zone - 0.5) / 1.2, 1.5, 4.0))
        offset = zone + 0.6 * size if room >= zone + 1.2 * size + 0.5 else room + 0.6 * 3.0 + 1.5
        size = size if room >= zone + 1.2 * size + 0.5 else 3.0
        where = point[0] * scale + offset * _inward(flank, tangent)[0]
        angle = math.degrees(math.atan2(tangent[0, 1], tangent[0, 0]))
        angle = angle - 180.0 if angle > 90.0 else angle + 180.0 if angle < -90.0 else angle  # never upside down
        name = "left strip (R1)" if side == "left" else "right strip (R2)"
        direction = np.array([-math.sin(math.radians(angle)), math.cos(math.radians(angle))])
        base = where - 0.35 * size * direction  # centre the text's height on the point
        items.append(Label(float(base[0]), float(base[1]), name, size, "strip-label", "middle", bold=True,
                           angle=angle))
        groups[f"{side}-strip"] = items
    if glue_tabs:  # drawn first, under the right piece's crease; outlined on their free sides only
        tabs = []
        for polygon in _tab_polygons(origami.right, scale, tick_s, tab_width):
            tabs.append(Shape(polygon, "tab", "none", 0.0, closed=True, fill="#eeeeee"))
            tabs.append(Shape(polygon, "tab-cut", INK["tab"], 0.3, dash=(1.5, 1.0)))
        p, t = interface_points(origami.right, tick_s)
        outward = -_inward(origami.right, t)
        # short ticks in the gaps between the tabs, below the tabs' tops (not across them)
        tabs += [Shape(np.stack([q, q + 0.6 * tab_width * o]), "tick", INK["tick"], 0.25)
                 for q, o in zip(p * scale, outward)]
        groups = {"glue-tabs": tabs, **groups}
    moved = _separate(groups, gap=8.0)
    # layout: the pieces with a margin, the legend above them (as wide as its longest line)
    everything = np.concatenate([s.points for items in groups.values() for s in items if isinstance(s, Shape)])
    margin = 10.0
    lo = everything.min(axis=0) - margin
    hi = everything.max(axis=0) + margin
    entries = _legend_entries(origami, title, runs_kinds, low, high, step * scale, len(tick_s), glue_tabs,
                              length_unit, moved)
    legend_height = 6.0 + 4.4 * (len(entries) - 1) + 8.0
    legend_width = 20.0 + max(_text_width(text, 4.0 if kind == "title" else 2.8) + (0 if kind == "title" else 13.0)
                              for kind, text in entries)
    width = max(float(hi[0] - lo[0]), legend_width)
    height = float(hi[1] - lo[1]) + legend_height
    shift = np.array([-lo[0] + 0.5 * (width - (hi[0] - lo[0])), -lo[1]])
    groups = {key: [_moved(item, shift) for item in items] for key, items in groups.items()}
    groups["legend"] = _legend_items(entries, 10.0, height - 8.0)
    return CuttingPattern(width=width, height=height, groups=groups, title=entries[0][1],
                          tick_arclengths=tick_s, tick_spacing_mm=step * scale, fold_angle_range=(low, high),
                          unit=length_unit)


def check_tick_spacing(length: float, spacing: float, unit: str = "") -> None:
    """ValueError unless ``spacing`` puts at most MAX_TICKS registration ticks on a crease ``length`` long."""
    if length / spacing > MAX_TICKS:
        raise ValueError(f"{spacing:g} {unit} puts {length / spacing:.3g} ticks on a crease {length:g} {unit} long; "
                         f"at most {MAX_TICKS} (a spacing of at least {length / MAX_TICKS:.3g} {unit})")


def _text_width(text: str, size: float) -> float:
    """A generous estimate of a sans-serif text's width (mm) at ``size`` mm (0.55 em per character)."""
    return 0.55 * size * len(text)


def _outline_of(items):
    return next(item.points for item in items if isinstance(item, Shape) and item.kind == "cut")


def _closed_arclength(polygon):
    """The polygon closed on its first vertex and the arclength at each of its vertices."""
    closed = np.concatenate([polygon, polygon[:1]])
    return closed, np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])


def _perimeter(polygon) -> float:
    return float(_closed_arclength(polygon)[1][-1])


def _densified(polygon, spacing):
    """The closed polygon's boundary sampled every ``spacing`` mm or closer (at least as many samples as it
    has vertices, up to MAX_BOUNDARY_SAMPLES)."""
    closed, arc = _closed_arclength(polygon)
    s = np.linspace(0.0, arc[-1], max(int(math.ceil(arc[-1] / spacing)) + 1, min(len(closed), MAX_BOUNDARY_SAMPLES)))
    return np.stack([np.interp(s, arc, closed[:, 0]), np.interp(s, arc, closed[:, 1])], axis=1)


def _inside(point, polygon) -> bool:
    x, y = point
    x0, y0 = polygon[:, 0], polygon[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = ((y0 > y) != (y1 > y)) & (x < x0 + (y - y0) * (x1 - x0) / np.where(y1 == y0, 1e-300, y1 - y0))
    return bool(np.count_nonzero(crosses) % 2)


def _least_distance(a, b, chunk: int = 1024) -> float:
    """min |a_i - b_j| over two point sets, in row blocks (no k-d tree: importing one costs more than this)."""
    best = np.inf
    for start in range(0, len(a), chunk):
        block = a[start:start + chunk]
        squared = (np.sum(block * block, axis=1)[:, None] - 2.0 * block @ b.T + np.sum(b * b, axis=1)[None, :])
        best = min(best, float(squared.min()))
    return float(np.sqrt(max(best, 0.0)))


def _separate(groups, gap: float):
    """Move the right piece (and its tabs) away from the left one until they are ``gap`` mm apart; the move (mm).

    The spec may place the strips so that they touch or overlap in the plane (both interfaces often
    start at the origin); a maker needs them apart. Moving a piece keeps it at true scale. The
    boundaries are sampled every gap/4, so their least sampled distance is within gap/8 of the true one;
    a piece too long for MAX_BOUNDARY_SAMPLES at that spacing is sampled more coarsely, and the pieces are
    then moved apart by the coarser spacing's excess more, so that the guarantee stays.
    """
    left = _outline_of(groups["left-strip"])
    right = [_outline_of(groups["right-strip"])] + [item.points for item in groups.get("glue-tabs", ())
                                                     if isinstance(item, Shape) and item.kind == "tab"]
    spacing = max(gap / 4, max(_perimeter(left), _perimeter(right[0])) / MAX_BOUNDARY_SAMPLES)
    required = gap + (spacing - gap / 4)
    left_points = _densified(left, spacing)
    right_points = np.concatenate([_densified(polygon, spacing) for polygon in right])
    direction = right[0].mean(axis=0) - left.mean(axis=0)
    direction = direction / np.linalg.norm(direction) if np.linalg.norm(direction) > 0 else np.array([0.0, -1.0])
    size = float(np.ptp(np.concatenate([left] + right), axis=0).max())
    shift = np.zeros(2)
    for _ in range(200):
        distance = _least_distance(left_points, right_points + shift)
        nested = _inside(right[0][0] + shift, left) or any(_inside(left[0], polygon + shift) for polygon in right)
        if distance >= required and not nested:
            break
        shift = shift + direction * max(0.5 * (required - distance), 0.02 * size, 0.5)
    if np.any(shift):
        for key in ("right-strip", "glue-tabs"):
            if key in groups:
                groups[key] = [_moved(item, shift) for item in groups[key]]
    return shift


def _moved(item, shift):
    if isinstance(item, Shape):
        return Shape(item.points + shift, item.kind, item.stroke, item.width, item.closed, item.fill, item.dash,
                     item.name)
    return Label(item.x + shift[0], item.y + shift[1], item.text, item.size, item.kind, item.anchor, item.bold,
                 item.angle)


def fold_angle_text(low, high) -> str:
    """The crease's fold angle as the report states it: one value if constant (to 0.01°), else the range."""
    if low is None:
        return "no crease edge"
    if abs(high - low) < 0.01:
        return f"{0.5 * (low + high):.2f}° (constant)"
    return f"from {low:.2f}° to {high:.2f}°"


def _legend_entries(origami, title, kinds, low, high, spacing_mm, ticks, glue_tabs, unit, moved=(0.0, 0.0)):
    """(kind, text) lines of the legend; the first is the title."""
    b = origami.branch
    heading = (title or "curved-crease origami") + (f" — cutting pattern, branch (σL, δL, σR, δR) = "
                                                     f"({b.sigma_left:+d}, {b.delta_left:+d}, {b.sigma_right:+d}, "
                                                     f"{b.delta_right:+d})")
    folds = " / ".join(name for kind, name in (("V", "valley"), ("M", "mountain")) if kind in kinds) or "flat"
    entries = [("title", heading),
               ("cut", "cut along the black outlines (two pieces: left strip R1, right strip R2)"),
               ("crease", f"crease, {folds} fold seen from this side (blue valley, red mountain); "
                          f"fold angle {fold_angle_text(low, high)}"),
               ("generator", "generators: straight lines of the folded surface (do not fold)"),
               ("tick", f"registration ticks every {spacing_mm:g} mm of crease arclength, numbered 0–{ticks - 1}: "
                        "glue tick k of one piece to tick k of the other")]
    if glue_tabs:
        entries.append(("tab", "glue tabs on the right piece: fold under along the crease, glue the left piece on"))
    if np.any(moved):
        entries.append(("note", f"the right piece is drawn moved by ({moved[0]:.1f}, {moved[1]:.1f}) mm from where "
                                "the spec places it, so the pieces do not overlap"))
    entries.append(("scale", f"true scale: 1 unit = 1 mm (spec lengths in {unit}); print at 100 %, "
                             "this bar is 10 mm"))
    return entries


def _legend_items(entries, x, y):
    items = []
    for kind, text in entries:
        if kind == "title":
            items.append(Label(x, y, text, 4.0, "title", bold=True))
            y -= 6.0
            continue
        sample = np.array([[x, y + 1.0], [x + 10.0, y + 1.0]])
        if kind == "crease":  # half valley blue, half mountain red
            middle = sample.mean(axis=0)
            items.append(Shape(np.stack([sample[0], middle]), "legend-V", INK["V"], 0.5))
            items.append(Shape(np.stack([middle, sample[1]]), "legend-M", INK["M"], 0.5))
        elif kind == "tick":
            items.append(Shape(np.array([[x + 5, y - 0.5], [x + 5, y + 2.5]]), "legend-tick", INK["tick"], 0.25))
        elif kind == "tab":
            items.append(Shape(np.array([[x, y - 0.5], [x + 2, y + 2.2], [x + 8, y + 2.2], [x + 10, y - 0.5]]),
                               "legend-tab", INK["tab"], 0.3, closed=True, fill="#eeeeee", dash=(1.5, 1.0)))
        elif kind == "scale":
            items.append(Shape(np.array([[x, y + 1.0], [x + 10.0, y + 1.0]]), "scale-bar", "#000000", 0.5))
            items += [Shape(np.array([[x + d, y], [x + d, y + 2.0]]), "scale-bar", "#000000", 0.3) for d in (0, 10)]
        elif kind in INK:
            items.append(Shape(sample, f"legend-{kind}", INK[kind], 0.5 if kind == "cut" else 0.3))
        items.append(Label(x + 13.0, y, text, 2.8, "legend-text"))
        y -= 4.4
    return items


# --------------------------------------------------------------------------------------------------
# SVG
# --------------------------------------------------------------------------------------------------

def _svg_item(item, height):
    if isinstance(item, Label):
        weight = ' font-weight="bold"' if item.bold else ""
        x, y = item.x, height - item.y
        turn = f' transform="rotate({-item.angle:.2f} {x:.3f} {y:.3f})"' if item.angle else ""
        return (f'<text class="{item.kind}" x="{x:.3f}" y="{y:.3f}" font-size="{item.size:g}" '
                f'font-family="sans-serif" text-anchor="{item.anchor}"{weight}{turn}>{escape(item.text)}</text>')
    points = " ".join(f"{x:.4f},{height - y:.4f}" for x, y in item.points)
    dash = f' stroke-dasharray="{" ".join(f"{d:g}" for d in item.dash)}"' if item.dash else ""
    tag = "polygon" if item.closed else "polyline"
    name = f' id="{item.name}"' if item.name else ""
    return (f'<{tag}{name} class="{item.kind}" points="{points}" fill="{item.fill}" stroke="{item.stroke}" '
            f'stroke-width="{item.width:g}"{dash}/>')


def write_flat_svg(origami, path, length_unit: str = "mm", title: str = "", tick_spacing: float | None = None,
                   glue_tabs: bool = False, max_generators: int = 60) -> CuttingPattern:
    """flat.svg: the cutting pattern at true scale (width and height in mm, one user unit = 1 mm)."""
    pattern = cutting_pattern(origami, length_unit, title, tick_spacing, glue_tabs, max_generators=max_generators)
    w, h = pattern.width, pattern.height
    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w:.4f}mm" height="{h:.4f}mm" '
             f'viewBox="0 0 {w:.4f} {h:.4f}">',
             f"<title>{escape(pattern.title)}</title>",
             "<desc>" + escape(f"True scale: 1 user unit = 1 mm (spec length unit: {length_unit}). Registration "
                               f"ticks at s = k * {pattern.tick_spacing_mm:g} mm on both interfaces. Crease fold "
                               f"angle {fold_angle_text(*pattern.fold_angle_range)}.") + "</desc>"]
    for group, items in pattern.groups.items():
        parts.append(f'<g id="{group}">')
        parts += [_svg_item(item, h) for item in items]
        parts.append("</g>")
    parts.append("</svg>")
    Path(path).write_text("\n".join(parts) + "\n")
    return pattern


# --------------------------------------------------------------------------------------------------
# PDF (matplotlib), tiled onto pages
# --------------------------------------------------------------------------------------------------

def page_layout(width: float, height: float, paper: str | None = "A4", margin: float = 10.0, overlap: float = 10.0):
    """Page size (mm) and the windows (x0, y0, x1, y1) of the pattern shown on each page, row by row from the top.

    ``paper=None``: one page of the pattern's own size. Otherwise the orientation needing fewer pages;
    neighbouring windows overlap by ``overlap`` mm so the pages can be aligned and taped.
    """
    if paper is None:
        return (width, height), [(0.0, 0.0, width, height)], 0.0
    if paper not in PAPER_SIZES_MM:
        raise ValueError(f"unknown paper size {paper!r} (choose from {', '.join(PAPER_SIZES_MM)})")
    best = None
    for page in (PAPER_SIZES_MM[paper], PAPER_SIZES_MM[paper][::-1]):
        inner = (page[0] - 2 * margin, page[1] - 2 * margin - 8.0)  # 8 mm for the page's own label and check bar
        columns = 1 if width <= inner[0] else math.ceil((width - overlap) / (inner[0] - overlap))
        rows = 1 if height <= inner[1] else math.ceil((height - overlap) / (inner[1] - overlap))
        if best is None or columns * rows < best[0]:
            best = (columns * rows, page, inner, columns, rows)
    _, page, inner, columns, rows = best
    windows = []
    for r in range(rows):
        for c in range(columns):
            x0 = c * (inner[0] - overlap)
            y1 = height - r * (inner[1] - overlap)
            windows.append((x0, y1 - inner[1], x0 + inner[0], y1))
    return page, windows, margin


def _draw(ax, pattern, mm_to_pt):
    from matplotlib.patches import Polygon

    for items in pattern.groups.values():
        for item in items:
            if isinstance(item, Label):
                ax.text(item.x, item.y, item.text, fontsize=item.size * mm_to_pt, ha={
                    "start": "left", "middle": "center", "end": "right"}[item.anchor], va="baseline",
                    fontweight="bold" if item.bold else "normal", family="sans-serif", rotation=item.angle,
                    rotation_mode="anchor")
            else:
                # matplotlib scales dash lengths by the line width: pattern in mm / width in mm
                style = (0, tuple(d / item.width for d in item.dash)) if item.dash and item.width else "-"
                if item.closed:
                    ax.add_patch(Polygon(item.points, closed=True, fill=item.fill != "none",
                                         facecolor=None if item.fill == "none" else item.fill,
                                         edgecolor=item.stroke, lw=item.width * mm_to_pt, ls=style))
                else:
                    ax.plot(item.points[:, 0], item.points[:, 1], color=item.stroke, lw=item.width * mm_to_pt,
                            ls=style, solid_capstyle="butt")


def write_flat_pdf(origami, path, length_unit: str = "mm", paper: str | None = "A4", title: str = "",
                   tick_spacing: float | None = None, glue_tabs: bool = False) -> dict:
    """flat.pdf: the cutting pattern at true scale, on one page or tiled over pages of ``paper`` (A4, A3, letter).

    Every page carries its number, row and column and a 50 mm bar to check the printer's scale; the
    corners of each page's window are marked so neighbouring pages can be overlapped exactly.
    Returns the layout: page size, windows, pages.
    """
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure

    pattern = cutting_pattern(origami, length_unit, title, tick_spacing, glue_tabs)
    page, windows, margin = page_layout(pattern.width, pattern.height, paper)
    overlap = 10.0
    columns = max(1, sum(1 for w in windows if w[3] == windows[0][3]))
    mm = 1.0 / 25.4
    mm_to_pt = 72.0 / 25.4
    with PdfPages(path, metadata={"Title": pattern.title, "Creator": "symfold"}) as pdf:
        for number, (x0, y0, x1, y1) in enumerate(windows, start=1):
            fig = Figure(figsize=(page[0] * mm, page[1] * mm))
            ax = fig.add_axes((margin / page[0], (margin + (8.0 if paper else 0.0)) / page[1],
                               (x1 - x0) / page[0], (y1 - y0) / page[1]))
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_axis_off()
            _draw(ax, pattern, mm_to_pt)
            if paper is not None:
                for x, y in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)):  # window corners: overlap marks
                    ax.plot([x - 3, x + 3], [y, y], color="#888888", lw=0.3, clip_on=False)
                    ax.plot([x, x], [y - 3, y + 3], color="#888888", lw=0.3, clip_on=False)
                foot = fig.add_axes((margin / page[0], margin / page[1], 1 - 2 * margin / page[0], 6.0 / page[1]))
                foot.set_xlim(0, page[0] - 2 * margin)
                foot.set_ylim(0, 6.0)
                foot.set_axis_off()
                foot.plot([0, 50], [3, 3], color="black", lw=0.5 * mm_to_pt, solid_capstyle="butt")
                foot.plot([0, 0], [1.5, 4.5], color="black", lw=0.3 * mm_to_pt)
                foot.plot([50, 50], [1.5, 4.5], color="black", lw=0.3 * mm_to_pt)
                row, column = divmod(number - 1, columns)
                foot.text(53, 2.2, f"this bar is 50 mm at true scale · page {number} of {len(windows)} (row "
                          f"{row + 1}, column {column + 1}; overlap {overlap:g} mm, match the corner marks) · "
                          f"{pattern.title}", fontsize=6.5)
            pdf.savefig(fig)
    return {"paper": paper, "page_mm": page, "windows": windows, "pages": len(windows)}
