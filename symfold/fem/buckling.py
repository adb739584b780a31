"""Linear buckling of the degenerate origami as a shell model in CalculiX, beside ``symfold buckle``.

``buckle`` meshes the two coincident strips (:mod:`symfold.fem.mesh`), writes the *BUCKLE deck
(:mod:`symfold.fem.model`), runs ccx, reads the factors and mode shapes and classifies each mode
(:mod:`symfold.fem.classify`). Loads are reported as c = P/(π D ω κg²) (eq:eP1, eq:eP2), with
D = E h³/(12(1 − ν²)) and ω one strip's width, beside the reduced model's c.

CalculiX's *BUCKLE (ARPACK in buckling mode, shift 1) returns the factors nearest 1, not the lowest.
The reference load is therefore set to half the expected critical load, and the answer is
certified: the returned factors are all those within d = max|λ − 1| of 1, so none in (0, λ_min) was
missed once 1 − d ≤ 0; otherwise the reference load is halved and ccx run again.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from symfold import validate as validate_module
from symfold.atomic import write_atomically
from symfold.errors import SolverError, SpecError
from symfold.fem import reduced
from symfold.fem.classify import DEFAULT_TOLERANCE, classify
from symfold.fem.curve import RADIUS_RANGE
from symfold.fem.deck import write_deck
from symfold.fem.mesh import ELEMENT_TYPES, check_element_count, origami_mesh
from symfold.fem.model import buckling_deck
from symfold.fem.results import buckling_factors, frd_blocks
from symfold.fem.run import DEFAULT_TIMEOUT_S, check_run_options, run_ccx
from symfold.results import Result, SolverInfo, internal

DEFAULT_WIDTH = 1.0 / 3.0  # ω κg of the paper's specimen (Sec. 3.2)
DEFAULT_THICKNESS_RATIO = 1.0 / 30.0  # h / ω when no thickness is given
DEFAULT_MODES = 4
DEFAULT_ELEMENTS = "S8R"  # S4 (C3D8I once expanded) locks in the symmetric mode of thin sheets (docs/fem.md)
DEFAULT_ACROSS = 4  # elements across a strip (mesh study in docs/fem.md)
#: the ranges the shell model is run for besides the radius (RADIUS_RANGE): Young's modulus, strip width / radius,
#: thickness / width
YOUNGS_RANGE = (1e-9, 1e15)
MIN_WIDTH_RATIO = 1e-3
MIN_THICKNESS_RATIO = 1e-4
ELEMENTS_PER_RADIAN = 20  # along the crease: the mode varies on the scale of the radius, not the width
ACCURACY = 1e-7  # *BUCKLE accuracy (ARPACK tolerance); CalculiX's default 0.01 is too loose
MAX_ATTEMPTS = 4


def bending_stiffness(youngs: float, thickness: float, poisson: float) -> float:
    """D = E h³ / (12 (1 − ν²))."""
    return youngs * thickness**3 / (12.0 * (1.0 - poisson**2))


def default_mesh(arc_angle_deg: float, across: int = DEFAULT_ACROSS) -> tuple:
    """(across, along) elements per strip: ``across`` over the width, 20 per radian of arc along it (even)."""
    along = ELEMENTS_PER_RADIAN * math.radians(arc_angle_deg)
    return across, int(2 * math.ceil(max(along, 24) / 2))


@dataclass(frozen=True)
class FemMode(Result):
    """One buckling mode of the shell: its kind, load and, for the paper's two modes, the reduced model's c."""

    index: int
    kind: str
    load_factor: float  # of the reference load
    load: float  # P, the compressive force along the chord
    load_coefficient: float  # c = P / (π D ω κg²)
    load_coefficient_eh3: float  # P / (π (E h³/12) ω κg²) = c / (1 − ν²)
    load_per_d_omega: float  # P / (D ω)
    overlaid_residual: float
    symmetric_residual: float
    reduced_load_coefficient: float | None  # `symfold buckle`'s c, on the lowest mode of each kind only
    crease_displacement: np.ndarray  # strip A's crease nodes, first end to second, max |u| = 1

@dataclass(frozen=True)
class FemBucklingResult(Result):
    """Shell buckling modes of the degenerate origami, how the run went, and the reduced model beside them."""

    arc_angle_deg: float
    radius: float
    width: float
    thickness: float
    poisson: float
    youngs: float
    elements: str
    mesh: tuple  # (across, along) elements per strip
    bending_stiffness: float
    reference_load: float
    modes: tuple  # FemMode, compressive (positive factor), ascending
    negative_load_factors: tuple  # tension factors ccx returned as well
    lowest_certified: bool
    reduced: dict  # mode -> c of `symfold buckle`
    curve: dict | None
    solver: SolverInfo
    shapes: tuple = internal(default=(), repr=False, compare=False)  # (xyz, u_A, u_B) per mode, for plots

    def lowest(self, kind: str) -> FemMode | None:
        """The lowest mode of ``kind`` found (None if none was)."""
        return next((m for m in self.modes if m.kind == kind), None)


def _positive(name, value, upper=None):
    """A positive number (``validate.number``), below ``upper`` = (bound, its description) when given."""
    value = validate_module.number(value, name, positive=True)
    if upper is not None and value >= upper[0]:
        raise SpecError(name, f"must be below {upper[1]}, got {value!r}")
    return value


def validate(arc_angle_deg, radius, width, thickness, poisson, youngs, elements, mesh, modes, width_field="width"):
    """Checked inputs (SpecError naming the parameter; ``width_field`` where the width came from), defaults
    filled in. Ranges: radius within RADIUS_RANGE, width from MIN_WIDTH_RATIO R to below R, thickness from
    MIN_THICKNESS_RATIO of the width to a quarter of it, Poisson's ratio in (-1, 0.5)."""
    angle = _positive("arc_angle", arc_angle_deg, (360.0, "360 degrees"))
    radius = validate_module.number(radius, "radius", low=RADIUS_RANGE[0], high=RADIUS_RANGE[1])
    width = radius * DEFAULT_WIDTH if width is None else width
    width = _positive(width_field, width, (radius, f"the radius {radius:g} (the strip would reach the arc's centre)"))
    if width < MIN_WIDTH_RATIO * radius:
        raise SpecError(width_field, f"must be at least {MIN_WIDTH_RATIO:g} x the radius = "
                                     f"{MIN_WIDTH_RATIO * radius:g} (a narrower shell strip is beyond the reduced "
                                     f"model's limit), got {width:g}")
    thickness = width * DEFAULT_THICKNESS_RATIO if thickness is None else _positive("thickness", thickness)
    if thickness > width / 4:
        raise SpecError("thickness", f"must be well below the width for a shell model (at most width/4 = "
                                     f"{width / 4:g}), got {thickness:g}")
    if thickness < MIN_THICKNESS_RATIO * width:
        raise SpecError("thickness", f"must be at least {MIN_THICKNESS_RATIO:g} x the width = "
                                     f"{MIN_THICKNESS_RATIO * width:g} (thinner, ccx's stiffness matrix loses its "
                                     f"precision), got {thickness:g}")
    poisson = validate_module.poisson(poisson)
    youngs = validate_module.number(youngs, "youngs", low=YOUNGS_RANGE[0], high=YOUNGS_RANGE[1])
    if elements not in ELEMENT_TYPES:
        raise SpecError("elements", f"must be one of {', '.join(ELEMENT_TYPES)}, got {elements!r}")
    if mesh is None:
        mesh = default_mesh(angle)
    try:
        across, along = (int(v) for v in mesh)
    except (TypeError, ValueError):
        raise SpecError("mesh", f"must be two integers NA,NL (elements across, along), got {mesh!r}") from None
    if across < 1 or along < 4 or along % 2:
        raise SpecError("mesh", f"needs NA >= 1 and an even NL >= 4 (the crease apex must be a node), got "
                                f"{across},{along}")
    check_element_count(across, along)
    if elements == "S8R" and across < 2:
        raise SpecError("mesh", "S8R needs at least 2 elements across a strip (with one, the reduced-integration "
                                "bricks have spurious low modes: c = 0.28 and 0.50 at 1 x 16, classified other)")
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or not 1 <= modes <= 50:
        raise SpecError("modes", f"must be an integer from 1 to 50, got {modes!r}")
    return angle, radius, width, thickness, poisson, youngs, (across, along), int(modes)


def buckle(arc_angle_deg: float = 180.0, *, radius: float = 1.0, width: float | None = None,
           thickness: float | None = None, poisson: float = 0.0, youngs: float = 1.0, elements: str = DEFAULT_ELEMENTS,
           mesh=None, modes: int = DEFAULT_MODES, curve=None, compare: bool = True, deck_path=None,
           timeout_s: float = DEFAULT_TIMEOUT_S, threads: int | None = None) -> FemBucklingResult:
    """Shell buckling modes of the two-arc origami; ``curve`` (a CreaseArc) overrides angle and radius.

    ``width`` is one strip's width ω (default R/3, the paper's specimen), ``thickness`` h (default ω/30).
    """
    width_field = "width"
    if curve is not None:
        arc_angle_deg, radius = curve.arc_angle_deg, curve.radius
        if width is None and curve.width is not None:
            width, width_field = curve.width, curve.width_field or "width"
    check_run_options(timeout_s, threads)
    angle, radius, width, thickness, poisson, youngs, (across, along), modes = validate(
        arc_angle_deg, radius, width, thickness, poisson, youngs, elements, mesh, modes, width_field)
    start = time.perf_counter()
    compared = reduced.critical_load_coefficients(angle) if compare else {}
    D = bending_stiffness(youngs, thickness, poisson)
    unit = math.pi * D * width / radius**2  # P for c = 1
    guess = min(compared.values()) if compared else 0.8
    reference = 0.5 * guess * unit
    grid = origami_mesh(radius, angle, width, across, along, elements)
    run = solve_buckling(lambda load: buckling_deck(grid, thickness, youngs, poisson, load, modes, ACCURACY),
                         reference, deck_path=deck_path, timeout_s=timeout_s, threads=threads)
    factors, blocks, reference, output = run.factors, run.blocks, run.reference_load, run.output
    ids_a, ids_b = grid.strip_a_ids(), grid.strip_b_ids()
    found, shapes, seen = [], [], set()
    for k in np.argsort(factors):
        if factors[k] <= 0:
            continue
        block = blocks[k]
        u_a, u_b = block.by_node(ids_a), block.by_node(ids_b)
        kind = classify(u_a, u_b, DEFAULT_TOLERANCE)
        crease = block.by_node(grid.crease_a)
        scale = max(float(np.abs(u_a).max()), float(np.abs(u_b).max()), 1e-300)
        load = float(factors[k] * reference)
        found.append(FemMode(index=len(found) + 1, kind=kind.kind, load_factor=float(factors[k]), load=load,
                             load_coefficient=load / unit, load_coefficient_eh3=load / unit / (1.0 - poisson**2),
                             load_per_d_omega=load / (D * width), overlaid_residual=kind.overlaid_residual,
                             symmetric_residual=kind.symmetric_residual,
                             reduced_load_coefficient=None if kind.kind in seen else compared.get(kind.kind),
                             crease_displacement=crease / scale))
        seen.add(kind.kind)
        shapes.append((grid.xyz, u_a / scale, u_b / scale))
    wall = time.perf_counter() - start
    attempts, certified = run.attempts, run.certified
    info = SolverInfo(status="certified" if certified else "uncertified", success=bool(found), iterations=len(attempts),
                      wall_time_s=wall, nodes=int(grid.xyz.shape[0]),
                      extra={"program": "CalculiX ccx", "ccx_version": output.version, "threads": output.threads,
                             "ccx_wall_time_s": sum(a["wall_time_s"] for a in attempts), "attempts": attempts,
                             "elements_per_strip": len(grid.elements_a), "accuracy": ACCURACY})
    return FemBucklingResult(arc_angle_deg=angle, radius=radius, width=width, thickness=thickness, poisson=poisson,
                             youngs=youngs, elements=elements, mesh=(across, along), bending_stiffness=D,
                             reference_load=reference, modes=tuple(found),
                             negative_load_factors=tuple(float(f) for f in np.sort(factors) if f <= 0),
                             lowest_certified=certified, reduced=compared,
                             curve=None if curve is None else curve.to_dict(), solver=info, shapes=tuple(shapes))


@dataclass(frozen=True)
class BucklingRun:
    """The factors and mode shapes of the last ccx run, and every attempt's reference load and window."""

    factors: np.ndarray
    blocks: list
    reference_load: float
    attempts: list
    certified: bool
    output: object


def solve_buckling(make_deck, reference_load: float, deck_path=None, timeout_s: float = DEFAULT_TIMEOUT_S,
                   threads: int | None = None) -> BucklingRun:
    """Run ``make_deck(reference_load)`` through ccx until the lowest positive factor is certified.

    The factors returned are all those within d = max|λ − 1| of 1; if 1 − d > 0 some factor in
    (0, 1 − d) might be missing, so the reference load is halved (at most MAX_ATTEMPTS runs).
    """
    attempts, certified = [], False
    reference = float(reference_load)
    for _ in range(MAX_ATTEMPTS):
        text = write_deck(make_deck(reference))
        output = run_ccx(text, timeout_s=timeout_s, threads=threads)
        factors = _factors(output)
        window = float(np.max(np.abs(factors - 1.0)))
        attempts.append({"reference_load": reference, "factors": factors.tolist(), "window": window,
                         "wall_time_s": output.wall_time_s})
        if 1.0 - window <= 0.0:
            certified = True
            break
        reference *= 0.5
    if deck_path is not None:
        write_atomically(deck_path, lambda target: target.write_text(text))
    blocks = frd_blocks(output.frd, "DISP")[-len(factors):]
    if len(blocks) != len(factors) or not np.allclose([b.value for b in blocks], factors, rtol=1e-5, atol=1e-9):
        raise SolverError("the .frd mode shapes do not match the .dat buckling factors", status="ccx_mode_mismatch")
    return BucklingRun(factors=factors, blocks=blocks, reference_load=reference, attempts=attempts,
                       certified=certified, output=output)


def _factors(output) -> np.ndarray:
    """Buckling factors at full precision (the .frd headers) checked against the .dat table."""
    listed = buckling_factors(output.dat)
    blocks = frd_blocks(output.frd, "DISP")
    precise = np.array([b.value for b in blocks[-len(listed):]]) if len(blocks) >= len(listed) else listed
    if listed.size == 0:
        raise SolverError(f"ccx returned no buckling factors; last output:\n{output.log_tail()}",
                          status="ccx_no_buckling_output")
    return precise if np.allclose(precise, listed, rtol=1e-5, atol=1e-12) else listed
