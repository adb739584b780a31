"""Studies on the shell model: mesh convergence at one width, the width sweep and its ω → 0 extrapolation.

The reduced (Sadowsky) model is the narrow-strip limit ω κg → 0 at fixed thickness ratio h/ω ≪ 1.
The sweep keeps h/ω fixed (the linear-buckling c depends on h only through an O(h/ω) edge effect,
measured in docs/fem.md) and the mesh fixed (the modes vary along the crease on the scale 1/κg, so
the resolution along it does not depend on ω), then fits c(ω) = c0 + c1 ω (+ c2 ω²).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symfold.fem import reduced
from symfold.fem.buckling import DEFAULT_ELEMENTS, DEFAULT_THICKNESS_RATIO, buckle, default_mesh
from symfold.progress import progress
from symfold.results import Result, internal

KINDS = ("overlaid", "symmetric")
SWEEP_WIDTHS = (1 / 3, 1 / 6, 1 / 12, 1 / 24, 1 / 48)  # ω κg, the paper's specimen down to 1/48


@dataclass(frozen=True)
class MeshStudy(Result):
    """c of the lowest overlaid and symmetric modes on meshes refined by 2 in both directions."""

    width: float
    thickness: float
    elements: str
    meshes: tuple
    load_coefficients: dict  # kind -> tuple of c per mesh
    observed_order: dict  # kind -> log2 of the ratio of the last two differences (None if not monotone)
    extrapolated: dict  # kind -> Richardson extrapolation with the observed order (or the finest value)
    error_estimate: dict  # kind -> |finest − extrapolated|
    wall_times_s: tuple

def refined_meshes(base=None, levels: int = 3, arc_angle_deg: float = 180.0) -> tuple:
    """``levels`` meshes from ``base`` (default: half the default mesh), each refined by 2 both ways."""
    across, along = base if base is not None else tuple(max(1, v // 2) for v in default_mesh(arc_angle_deg))
    along += along % 2
    return tuple((across * 2**k, along * 2**k) for k in range(levels))


def half_mesh(mesh) -> tuple:
    """Half the elements in both directions (along kept even, at least 4; at least 2 across)."""
    across, along = mesh
    along = max(4, along // 2)
    return max(2, across // 2), along + along % 2


def half_mesh_check(result, **options) -> dict:
    """The lowest overlaid and symmetric c of ``result`` again on the half mesh, and the differences.

    A conservative error bar for the default mesh: the observed orders of the mesh study (docs/fem.md)
    make the error of the finer mesh at most about a third of this difference.
    """
    coarse_mesh = half_mesh(result.mesh)
    coarse = buckle(result.arc_angle_deg, radius=result.radius, width=result.width, thickness=result.thickness,
                    poisson=result.poisson, youngs=result.youngs, elements=result.elements, mesh=coarse_mesh,
                    modes=len(result.modes) or 2, compare=False, **options)
    out = {}
    for kind in KINDS:
        fine, rough = result.lowest(kind), coarse.lowest(kind)
        if fine is not None and rough is not None:
            out[kind] = {"mesh": coarse_mesh, "half_mesh": rough.load_coefficient,
                         "difference": fine.load_coefficient - rough.load_coefficient}
    return out


def _richardson(values):
    if len(values) < 3 or not np.all(np.isfinite(values)):
        return None, values[-1], None
    d1, d2 = values[-2] - values[-3], values[-1] - values[-2]
    if d1 == 0 or d2 == 0 or d1 * d2 < 0 or abs(d2) >= abs(d1):
        return None, values[-1], abs(d2)
    order = math.log2(abs(d1 / d2))
    limit = values[-1] + d2 / (2**order - 1)
    return order, limit, abs(values[-1] - limit)


def mesh_convergence(width: float = 1 / 3, thickness: float | None = None, meshes=None, arc_angle_deg: float = 180.0,
                     elements: str = DEFAULT_ELEMENTS, poisson: float = 0.0, show_progress: bool = False,
                     **options) -> MeshStudy:
    """Refine the mesh at one width; the observed order and a Richardson estimate of the error per mode."""
    meshes = refined_meshes(arc_angle_deg=arc_angle_deg) if meshes is None else tuple(tuple(m) for m in meshes)
    thickness = width * DEFAULT_THICKNESS_RATIO if thickness is None else thickness
    values = {k: [] for k in KINDS}
    times = []
    for mesh in progress(meshes, desc="fem: mesh study", enabled=show_progress):
        result = buckle(arc_angle_deg, width=width, thickness=thickness, mesh=mesh, elements=elements,
                        poisson=poisson, compare=False, **options)
        for kind in KINDS:
            mode = result.lowest(kind)
            values[kind].append(float("nan") if mode is None else mode.load_coefficient)
        times.append(result.solver.extra["ccx_wall_time_s"])
    order, limit, error = {}, {}, {}
    for kind in KINDS:
        order[kind], limit[kind], error[kind] = _richardson(values[kind])
    return MeshStudy(width=width, thickness=thickness, elements=elements, meshes=meshes,
                     load_coefficients={k: tuple(v) for k, v in values.items()}, observed_order=order,
                     extrapolated=limit, error_estimate=error, wall_times_s=tuple(times))


#: the estimates of c(ω → 0) whose spread is the extrapolation's error bar: (polynomial degree, narrowest widths used)
EXTRAPOLATION_FITS = ((1, 2), (2, 3), (2, 4), (2, 5), (3, 4), (3, 5))


def extrapolate_to_zero_width(widths, values) -> dict:
    """c0 of c(ω) = c0 + c1 ω + c2 ω² (least squares over all the widths) with an honest error bar.

    The bar is the spread of several estimates of c0, the largest distance of any from the value:
    polynomial fits of degree 1 to 3 through the narrowest 2 to 5 widths (``EXTRAPOLATION_FITS``, those
    the widths allow) and Richardson extrapolation of the narrowest three with their observed order
    p = log2((c3 − c2)/(c2 − c1)) (widths halving). A bar from one pair of fits understated it (issue 31:
    the symmetric limit sat twice its old bar from ``symfold buckle``)."""
    widths = np.asarray(widths, dtype=float)
    values = np.asarray(values, dtype=float)
    keep = np.isfinite(values)
    widths, values = widths[keep], values[keep]
    order = np.argsort(widths)
    widths, values = widths[order], values[order]
    if widths.size < 3:
        return {"value": None, "linear": None, "quadratic": None, "error_estimate": None, "slope": None}
    quadratic = np.polyfit(widths, values, 2)
    linear = np.polyfit(widths[:3], values[:3], 1)
    estimates = {f"degree {degree}, narrowest {count}": float(np.polyfit(widths[:count], values[:count], degree)[-1])
                 for degree, count in EXTRAPOLATION_FITS if count <= widths.size}
    observed_order = None
    ratios = widths[1:3] / widths[:2]
    if np.allclose(ratios, ratios[0]) and (values[2] - values[1]) * (values[1] - values[0]) > 0:
        observed_order = float(np.log((values[2] - values[1]) / (values[1] - values[0])) / np.log(ratios[0]))
        if observed_order > 0:
            factor = ratios[0] ** observed_order
            estimates["Richardson, observed order"] = float(values[0] - (values[1] - values[0]) / (factor - 1.0))
    value = float(quadratic[-1])
    spread = max(abs(v - value) for v in estimates.values())
    return {"value": value, "quadratic": value, "linear": float(linear[-1]), "error_estimate": float(spread),
            "error_method": "largest distance of the estimates (polynomial fits of degree 1-3 through the narrowest "
                            "2-5 widths, Richardson with the observed order) from the value",
            "estimates": estimates, "observed_order": observed_order, "slope": float(quadratic[-2]),
            "fit": [float(c) for c in quadratic]}


@dataclass(frozen=True)
class WidthSweep(Result):
    """c against ω κg for both modes, the ω → 0 extrapolations and `symfold buckle`'s c beside them."""

    arc_angle_deg: float
    widths: tuple  # ω κg
    thickness_ratio: float  # h / ω
    elements: str
    mesh: tuple
    poisson: float
    load_coefficients: dict  # kind -> tuple of c per width
    extrapolation: dict  # kind -> extrapolate_to_zero_width(...)
    reduced: dict  # kind -> c of the reduced model
    difference: dict  # kind -> extrapolated − reduced
    wall_times_s: tuple
    results: tuple = internal(default=())  # the FemBucklingResult per width (not in the JSON)

def width_sweep(widths=SWEEP_WIDTHS, arc_angle_deg: float = 180.0, thickness_ratio: float = DEFAULT_THICKNESS_RATIO,
                mesh=None, elements: str = DEFAULT_ELEMENTS, poisson: float = 0.0, radius: float = 1.0,
                compare: bool = True, show_progress: bool = False, computed=(), **options) -> WidthSweep:
    """Shell buckling loads from ω κg = 1/3 down to 1/48 and their extrapolation to ω → 0.

    ``computed``: results of :func:`buckle` (same ``options``) already at hand; a width whose run one of
    them is (same arc, radius, width, thickness, elements, mesh, ν) is not run again."""
    widths = tuple(float(w) for w in widths)
    mesh = default_mesh(arc_angle_deg) if mesh is None else tuple(mesh)
    values = {k: [] for k in KINDS}
    times, results = [], []
    for w in progress(widths, desc="fem: width sweep", enabled=show_progress):
        width = w * radius
        wanted = (float(arc_angle_deg), float(radius), width, thickness_ratio * width, float(poisson))
        result = next((r for r in computed if r.curve is None and r.elements == elements and
                       tuple(r.mesh) == mesh and np.allclose((r.arc_angle_deg, r.radius, r.width, r.thickness,
                                                              r.poisson), wanted, rtol=1e-12, atol=0.0)), None)
        if result is None:
            result = buckle(arc_angle_deg, radius=radius, width=width, thickness=thickness_ratio * width,
                            mesh=mesh, elements=elements, poisson=poisson, compare=False, **options)
        for kind in KINDS:
            mode = result.lowest(kind)
            values[kind].append(float("nan") if mode is None else mode.load_coefficient)
        times.append(result.solver.extra["ccx_wall_time_s"])
        results.append(result)
    compared = reduced.critical_load_coefficients(arc_angle_deg) if compare else {}
    extrapolation = {k: extrapolate_to_zero_width(widths, values[k]) for k in KINDS}
    difference = {k: (extrapolation[k]["value"] - compared[k]) if k in compared and
                  extrapolation[k]["value"] is not None else None for k in KINDS}
    return WidthSweep(arc_angle_deg=float(arc_angle_deg), widths=widths, thickness_ratio=float(thickness_ratio),
                      elements=elements, mesh=tuple(mesh), poisson=float(poisson),
                      load_coefficients={k: tuple(v) for k, v in values.items()}, extrapolation=extrapolation,
                      reduced=compared, difference=difference, wall_times_s=tuple(times), results=tuple(results))
