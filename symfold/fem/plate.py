"""A check of the shell pipeline on a closed form: a simply supported rectangular plate in uniaxial compression.

Plate a × b, thickness h, all four edges simply supported, compressed along x
by a uniform line load N: N_cr = k π² D / b² with k = min_m (m b/a + a/(m b))² and
D = E h³/(12(1 − ν²)) (Timoshenko & Gere, Theory of Elastic Stability, §9.2). The closed form is
Kirchhoff's "hard" simple support: w = 0 and no rotation about the edge's normal (the edge stays
straight, so w_t = 0 along it); a "soft" support (w = 0 only) lets the shell's edge twist and costs
an O(h/b) boundary layer (measured in docs/fem.md). In-plane: u_x = 0 on
x = 0, the load on x = a as consistent nodal forces, u_y = 0 at the middle of x = 0, so the
prebuckling stress is exactly uniform. The same deck writer, runner, certification and readers as
the origami (:func:`symfold.fem.buckling.solve_buckling`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symfold import validate
from symfold.errors import SpecError
from symfold.fem.buckling import (
    ACCURACY,
    MIN_THICKNESS_RATIO,
    RADIUS_RANGE,
    YOUNGS_RANGE,
    bending_stiffness,
    solve_buckling,
)
from symfold.fem.deck import Boundary, Deck, ElementBlock, Output, Step
from symfold.fem.mesh import ELEMENT_TYPES, check_element_count, edge_load_weights, rectangle_mesh
from symfold.fem.run import check_run_options
from symfold.results import Result


def closed_form_coefficient(length: float, width: float) -> tuple:
    """(k, m): the buckling coefficient of N_cr = k π² D / b² and its number of half-waves along x."""
    best = min(range(1, 50), key=lambda m: (m * width / length + length / (m * width)) ** 2)
    return (best * width / length + length / (best * width)) ** 2, best


@dataclass(frozen=True)
class PlateResult(Result):
    """The plate's lowest buckling line load from the shell model beside the closed form."""

    length: float
    width: float
    thickness: float
    poisson: float
    elements: str
    mesh: tuple
    line_load: float  # N_cr from the shell model
    closed_form_line_load: float
    buckling_coefficient: float  # k of the shell model, N_cr b² / (π² D)
    closed_form_coefficient: float
    relative_error: float
    half_waves: int
    hard_support: bool
    certified: bool
    wall_time_s: float

def plate_deck(length, width, thickness, youngs, poisson, nx, ny, elements, total_load, modes=3,
               hard_support=True) -> Deck:
    """The *BUCKLE deck of the simply supported plate under a total compressive force ``total_load``."""
    mesh = rectangle_mesh(length, width, nx, ny, elements)
    spc = set()
    for edge in ("x0", "x1", "y0", "y1"):
        spc.update((int(n), 3) for n in mesh.edges[edge])
    if hard_support:  # no rotation about the edge's normal: DOF 4 on x = const edges, DOF 5 on y = const
        for edge, dof in (("x0", 4), ("x1", 4), ("y0", 5), ("y1", 5)):
            spc.update((int(n), dof) for n in mesh.edges[edge])
    spc.update((int(n), 1) for n in mesh.edges["x0"])
    x0 = mesh.edges["x0"]
    spc.add((int(x0[len(x0) // 2]), 2))
    loaded = mesh.edges["x1"]
    weights = edge_load_weights(len(loaded), elements)
    step = Step(procedure="BUCKLE", data=(int(modes), ACCURACY),
                cloads=tuple((int(n), 1, -float(total_load * w)) for n, w in zip(loaded, weights)),
                outputs=(Output("NODE FILE", (("OUTPUT", "2D"),), ("U",)),))
    block = ElementBlock(elements, "PLATE", tuple(range(1, len(mesh.elements) + 1)), tuple(map(tuple, mesh.elements)))
    return Deck(heading=f"symfold plate check {length:g}x{width:g} {elements} {nx}x{ny}",
                node_ids=np.arange(1, mesh.xyz.shape[0] + 1), xyz=mesh.xyz, blocks=(block,), node_sets={},
                equations=(), material=("PLATE", float(youngs), float(poisson)),
                sections=(("PLATE", "PLATE", float(thickness)),),
                boundaries=tuple(Boundary(str(n), d, d) for n, d in sorted(spc)), steps=(step,))


def plate_buckling(length: float = 1.0, width: float = 1.0, thickness: float = 0.003, poisson: float = 0.3,
                   youngs: float = 1.0, mesh=(16, 16), elements: str = "S8R", hard_support: bool = True,
                   timeout_s: float = 300.0, threads: int | None = None) -> PlateResult:
    """Lowest buckling line load of the simply supported plate by CalculiX, beside k π² D / b²."""
    low, high = RADIUS_RANGE
    length = validate.number(length, "length", low=low, high=high)
    width = validate.number(width, "width", low=low, high=high)
    if not 1e-2 <= length / width <= 1e2:
        raise SpecError("width", f"the plate's sides must be within a factor 100 of each other, got "
                                 f"{length:g} x {width:g}")
    side = min(length, width)
    thickness = validate.number(thickness, "thickness", low=MIN_THICKNESS_RATIO * side, high=side / 4)
    youngs = validate.number(youngs, "youngs", low=YOUNGS_RANGE[0], high=YOUNGS_RANGE[1])
    poisson = validate.poisson(poisson)
    check_run_options(timeout_s, threads)
    if elements not in ELEMENT_TYPES:
        raise SpecError("elements", f"must be one of {', '.join(ELEMENT_TYPES)}, got {elements!r}")
    nx, ny = (int(v) for v in mesh)
    if nx < 2 or ny < 2 or ny % 2:
        raise SpecError("mesh", f"needs at least 2 x 2 elements and an even count across (y), got {nx},{ny}")
    check_element_count(nx, ny)
    D = bending_stiffness(youngs, thickness, poisson)
    k, m = closed_form_coefficient(length, width)
    expected = k * math.pi**2 * D / width**2
    run = solve_buckling(lambda load: plate_deck(length, width, thickness, youngs, poisson, nx, ny, elements, load,
                                                 hard_support=hard_support),
                         0.5 * expected * width, timeout_s=timeout_s, threads=threads)
    positive = np.sort(run.factors[run.factors > 0])
    line_load = float(positive[0] * run.reference_load / width)
    return PlateResult(length=length, width=width, thickness=thickness, poisson=poisson, elements=elements,
                       mesh=(nx, ny), line_load=line_load, closed_form_line_load=expected,
                       buckling_coefficient=line_load * width**2 / (math.pi**2 * D), closed_form_coefficient=k,
                       relative_error=line_load / expected - 1.0, half_waves=m, hard_support=hard_support,
                       certified=run.certified,
                       wall_time_s=sum(a["wall_time_s"] for a in run.attempts))
