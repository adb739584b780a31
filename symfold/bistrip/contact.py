"""Contact of the two strips: admissibility of a bistrip state and the first contact on a path.

Paper strips cannot pass through each other, so a state whose strips cross (each other, or a strip itself)
is not physical. For a solved state (:func:`strip_contact`) the strips built by ``symfold.bistrip.strips``
(ruled developable strips of width ``strip_width`` on the crease, sampled at 4x the mesh) are tested by
the exact segment-triangle test there (``surfaces_intersect``, the yes/no), and the gap between them is
measured (``symfold.geometry.intersection.surface_gap``): the smallest distance between points whose
crease stations are at least ``window`` apart (default twice the strip width; nearer pairs are the
strips' own neighbourhood, where they meet on the shared crease), minus the penetration depth where
they cross. For a path (:func:`check_path`) every point is tested, inadmissible points lose their
stability verdict (``stable = None``: an unphysical state is not claimed stable), and the first contact
is located between the last admissible and the first inadmissible point by bisection on the path's
arclength (each midpoint re-solved by the path's own pseudo-arclength corrector).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from symfold.bistrip.continuation import LoadCurve
from symfold.bistrip.transcription import result_from_vector
from symfold.errors import GeometryError
from symfold.geometry.intersection import surface_gap
from symfold.numerics.arclength import CurvePoint
from symfold.numerics.collocation import Mesh
from symfold.results import Result, SolverInfo

#: the three yes/no tests of ``symfold.bistrip.strips.surfaces_intersect``, and the gap of each
PAIRS = {"strips_cross_each_other": ("left", "right"), "left_strip_crosses_itself": ("left", "left"),
         "right_strip_crosses_itself": ("right", "right")}
#: the arclength window, in strip widths, inside which two points are a strip's own neighbourhood
WINDOW_WIDTHS = 2.0
#: gaps are measured out to this many strip widths (farther: reported as None, "beyond reach")
REACH_WIDTHS = 2.0
#: bisection stops when the bracket on the path's arclength is below this fraction of the path's step there
BISECTION_FRACTION = 1.0 / 256


@dataclass(frozen=True)
class StripContact(Result):
    """Whether a bistrip state is admissible (no strip crosses the other or itself), and its gap."""

    admissible: bool
    crossings: dict  # the three yes/no tests (strips_cross_each_other, left/right_strip_crosses_itself)
    gap: float | None  # the smallest of the three gaps (negative: penetration depth); None: beyond reach
    gap_pair: str | None  # which of the three it is
    station: float | None  # the crease station of the closest (or deepest) point on the first surface
    other_station: float | None  # and on the second
    gaps: dict = field(default_factory=dict)  # each pair: distance, stations
    window: float = 0.0
    reach: float = 0.0


def strip_contact(result, window: float | None = None, reach: float | None = None) -> StripContact:
    """Admissibility and gap of a solved state whose strips were built (``result.strips``)."""
    if not result.strips:
        raise GeometryError("the result carries no strips (solved with build_strips=False or light)", field="strips")
    width = result.parameters.strip_width
    window = WINDOW_WIDTHS * width if window is None else float(window)
    reach = REACH_WIDTHS * width if reach is None else float(reach)
    crossings = {key: bool(value) for key, value in result.report.get("intersection", {}).items()}
    surfaces = dict(zip(("left", "right"), result.strips))
    stations = np.linspace(float(result.s[0]), float(result.s[-1]), surfaces["left"].shape[0])
    gaps, best = {}, None
    for key, (first, second) in PAIRS.items():
        gap = surface_gap(surfaces[first], surfaces[second], stations, stations, window,
                          crossings.get(key, False), reach)
        distance = None if not np.isfinite(gap.distance) else float(gap.distance)
        gaps[key] = {"distance": distance, "station": gap.station_a, "other_station": gap.station_b}
        if distance is not None and (best is None or distance < best[0]):
            best = (distance, key, gap.station_a, gap.station_b)
    best = best or (None, None, None, None)
    return StripContact(admissible=not any(crossings.values()), crossings=crossings, gap=best[0], gap_pair=best[1],
                        station=best[2], other_station=best[3], gaps=gaps, window=window, reach=reach)


def _result(problem, mesh, w, load_factor):
    info = SolverInfo(status="path point", success=True, iterations=0, wall_time_s=0.0, nodes=mesh.intervals)
    return result_from_vector(w, mesh, problem.scaled(load_factor), info, build_strips=True)


def _marked(point, contact: StripContact):
    changes = {"admissible": contact.admissible, "gap": contact.gap, "contact": contact.to_dict()}
    if not contact.admissible:
        changes["stable"] = None
    return dataclasses.replace(point, **changes)


def check_path(path, problem, mesh_options: dict):
    """The path with every point's admissibility and gap (loading, unloading, switched branch) and its
    ``first_contact``: where the strips first touch on the loading path, located by bisection on the
    arclength between the last admissible and the first inadmissible point."""
    mesh = Mesh(intervals=mesh_options["nodes"], degree=mesh_options["degree"], scheme=mesh_options["scheme"],
                length=1.0, grading=mesh_options["grading"])
    branches = {}
    for name in ("points", "unloading", "switched_branch"):
        branches[name] = tuple(_marked(p, strip_contact(_result(problem, mesh, p.w, p.load_factor)))
                               for p in getattr(path, name))
    first = _first_contact(branches["points"], path, problem, mesh, mesh_options)
    return dataclasses.replace(path, **branches, first_contact=first)


def _first_contact(points, path, problem, mesh, mesh_options) -> dict:
    bad = next((k for k, p in enumerate(points) if p.admissible is False), None)
    if bad is None:
        return {"found": False, "note": "every point of the loading path is admissible"}
    if bad == 0:
        return {"found": True, "bisected": False, "note": "the path's first point is already inadmissible",
                **_where(points[0], points[0].contact)}
    low, high = points[bad - 1], points[bad]
    located = _bisect(low, high, path, problem, mesh, mesh_options)
    return {"found": True, "after_point": bad - 1, **located}


def _where(point, contact: dict) -> dict:
    return {"load_factor": float(point.load_factor), "load": float(point.load),
            "end_displacement": float(point.end_displacement), "gap": contact["gap"],
            "gap_pair": contact["gap_pair"], "station": contact["station"], "other_station": contact["other_station"]}


def _bisect(low, high, path, problem, mesh, mesh_options) -> dict:
    """Bisection on the path's arclength between an admissible and an inadmissible point."""
    scale = path.max_load_factor
    curve = LoadCurve(problem.scaled(scale), **mesh_options)
    inside = CurvePoint(low.w, low.load_factor / scale, low.tangent, low.arclength)
    outside_arclength = high.arclength
    step = outside_arclength - inside.arclength
    last_good = (low, low.contact)
    first_bad = (high, high.contact)
    halvings = 0
    while outside_arclength - inside.arclength > BISECTION_FRACTION * step:
        middle = curve.arclength.step(inside, 0.5 * (outside_arclength - inside.arclength))
        if middle is None:
            return {"bisected": False, "note": "the corrector failed inside the bracket; the bracket is the two "
                    "path points", "halvings": halvings, **_bracket(_measured(last_good), _measured(first_bad))}
        result = _result(problem, mesh, middle.w, middle.parameter * scale)
        summary = {"load_factor": middle.parameter * scale, "load": float(result.load if problem.ends != "paper"
                                                                            else np.linalg.norm(
                                                                                result.applied_force)),
                   "end_displacement": float(result.end_displacement)}
        record = (_Probe(**summary), result)  # the gap is measured only for the bracket's final ends
        if not any(result.report.get("intersection", {}).values()):  # admissible (strip_contact's verdict)
            inside, last_good = middle, record
        else:
            outside_arclength, first_bad = middle.arclength, record
        halvings += 1
    last_good, first_bad = (_measured(record) for record in (last_good, first_bad))
    return {"bisected": True, "halvings": halvings, "arclength_bracket": float(outside_arclength - inside.arclength),
            **_bracket(last_good, first_bad)}


def _measured(record):
    """A bracket end as (point, contact dict): a path point's own, or a bisection probe's strips measured."""
    point, contact = record
    return record if isinstance(contact, dict) else (point, strip_contact(contact).to_dict())


@dataclass(frozen=True)
class _Probe:
    load_factor: float
    load: float
    end_displacement: float


def _bracket(last_good, first_bad) -> dict:
    good, bad = _where(*last_good), _where(*first_bad)
    return {**bad, "last_admissible": good, "load_bracket": [good["load"], bad["load"]],
            "displacement_bracket": [good["end_displacement"], bad["end_displacement"]]}


__all__ = ["StripContact", "check_path", "strip_contact"]
