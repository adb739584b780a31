"""Geometrically nonlinear load–shortening path of the shell origami, beside ``symfold path`` (Fig. 5a).

The sliding end is moved towards the fixed end (*STATIC, NLGEOM, displacement control) from a
shape perturbed by the lowest buckling mode of the chosen kind (amplitude ``imperfection`` × h at
the largest displacement). The load lies below the perfect sheet's by about 0.1 × (amplitude / h)
of c even far beyond buckling (docs/fem.md), so ``extrapolate`` runs a second imperfection twice
as large and reports 2 c(ξ) − c(2ξ), the linear extrapolation to a perfect sheet. The load is the
reaction along the chord summed over both strips' end nodes (the hinge equation passes strip B's
share to strip A's node, which ccx does not add to A's reaction), reported as c = P/(π D ω κg²)
against the shortening δy κg of the chord.
The symmetric mode is run in its own configuration space by default (u_B = M u_A, crease in the
mirror plane), as the reduced model is: its path lies above the overlaid mode's critical load,
where an unconstrained shell may leave it.
"""
from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field

import numpy as np

from symfold.errors import SolverError, SpecError
from symfold.fem import reduced
from symfold.fem.buckling import DEFAULT_ELEMENTS, bending_stiffness, buckle, validate
from symfold.fem.deck import write_deck
from symfold.fem.interpenetration import first_interpenetration
from symfold.fem.mesh import origami_mesh
from symfold.fem.model import path_deck
from symfold.fem.results import frd_blocks, history, node_print_tables
from symfold.fem.run import DEFAULT_TIMEOUT_S, run_ccx
from symfold.numerics.path_result import PathResult
from symfold.progress import progress
from symfold.results import SolverInfo, internal

PATH_MODES = ("overlaid", "symmetric")
CONSTRAINTS = ("auto", "none", "mode")
DEFAULT_MAX_SHORTENING = 0.5  # δy κg, as `symfold path`
DEFAULT_INCREMENTS = 50
DEFAULT_IMPERFECTION = 0.05  # largest initial displacement / h (docs/fem.md: the path's error is ~0.1 ξ/h)
NO_BUCKLING_FACTOR = 1.5  # a path above 1.5 × the linear buckling load never left the flat branch
INITIAL_SHORTENING = 2e-4  # δy κg of the first increment
COMPARISON_SHORTENINGS = (0.02, 0.05, 0.1, 0.25, 0.5, 1.0)


@dataclass(frozen=True)
class FemPathResult(PathResult):
    """The shell's load–shortening path of one mode and the reduced model's path at the same shortenings."""

    COLUMNS = ("shortening", "load_coefficient")  # arrays of the result itself, one entry per increment
    BRANCHES = ()

    mode: str
    arc_angle_deg: float
    radius: float
    width: float
    thickness: float
    poisson: float
    youngs: float
    elements: str
    mesh: tuple
    imperfection: float  # amplitude / h (of the first run when extrapolated)
    extrapolated: bool  # load_coefficient is 2 c(ξ) − c(2ξ)
    constraint: str | None
    shortening: np.ndarray  # δy κg at every converged increment
    load_coefficient: np.ndarray  # c = P / (π D ω κg²)
    linear_buckling_load_coefficient: float  # the imperfection mode's c from *BUCKLE on the same mesh
    reduced: dict  # `symfold path`: shortening, load_coefficient, critical_load_coefficient (empty if not run)
    comparison: tuple  # rows: shortening, c (shell), c (reduced), difference
    solver: SolverInfo
    runs: tuple = ()  # per imperfection: {"imperfection", "shortening", "load_coefficient"}
    crease: np.ndarray = internal(default=None, repr=False, compare=False)  # strip A's crease at the last increment
    contact: dict = field(default_factory=dict)  # check_contact: the strips' crossings per increment, the first

def _constraint(mode: str, constraint: str):
    if constraint not in CONSTRAINTS:
        raise SpecError("constraint", f"must be one of {', '.join(CONSTRAINTS)}, got {constraint!r}")
    if constraint == "auto":
        return "symmetric" if mode == "symmetric" else None
    return None if constraint == "none" else mode


def _run(grid, perturbed, thickness, youngs, poisson, width, radius, max_shortening, increments, constraint,
         timeout_s, threads, label, show_progress, field_output=False):
    """One displacement-controlled ccx run: (shortening δy κg, c, crease displacement, times, output)."""
    # ccx's convergence tests have absolute floors (a thin sheet with E = 1 has forces ~1e-9 and
    # "average force = 0"), so the deck's modulus makes π D ω κg² = 1; with the shortening
    # prescribed, the shape does not depend on E and the load scales with it
    deck_youngs = youngs / (math.pi * bending_stiffness(youngs, thickness, poisson) * width / radius**2)
    # start small (the in-plane prebuckling shortening of the arch is O((h/ω)²)/κg, and a first increment
    # beyond the bifurcation can jump to a distant equilibrium); ccx lengthens the increments itself
    first = min(1.0 / increments, INITIAL_SHORTENING / max_shortening)
    deck = path_deck(grid, perturbed, thickness, deck_youngs, poisson, max_shortening * radius,
                     initial_increment=first, max_increment=1.0 / increments, constraint=constraint,
                     max_increments=50 * increments, field_output=field_output)
    with progress(total=100, desc=label, enabled=show_progress) as bar:
        def advance(line):
            if "actual step time" in line:
                with contextlib.suppress(ValueError):
                    bar.update(max(0, int(100 * float(line.split("=")[-1])) - bar.n))

        output = run_ccx(write_deck(deck), timeout_s=timeout_s, threads=threads, on_line=advance)
    tables = node_print_tables(output.dat)
    times, force = history(tables, "force", "LOADEND", total=True)
    _, displacement = history(tables, "displacement", "LOADEND", total=False)
    _, crease = history(tables, "displacement", "CREASEA", total=False)
    if times.size == 0:
        raise SolverError("ccx wrote no load–shortening history", status="ccx_no_output")
    unit = math.pi * bending_stiffness(deck_youngs, thickness, poisson) * width / radius**2
    shortening = np.concatenate([[0.0], -displacement[:, 0, 0] / radius])
    load = np.concatenate([[0.0], -force[:, 0] / unit])
    return shortening, load, crease[-1], times, output


def trace_path(mode: str = "overlaid", arc_angle_deg: float = 180.0, *, radius: float = 1.0,
               width: float | None = None, thickness: float | None = None, poisson: float = 0.0,
               youngs: float = 1.0, elements: str = DEFAULT_ELEMENTS, mesh=None,
               max_shortening: float = DEFAULT_MAX_SHORTENING, increments: int = DEFAULT_INCREMENTS,
               imperfection: float = DEFAULT_IMPERFECTION, extrapolate: bool = False, constraint: str = "auto",
               compare: bool = True, reduced_steps: int = 50, timeout_s: float = DEFAULT_TIMEOUT_S,
               threads: int | None = None, show_progress: bool = False, curve=None,
               check_contact: bool = False) -> FemPathResult:
    """Shell load–shortening path of ``mode`` up to ``max_shortening`` (units 1/κg), and `symfold path`'s.
    ``check_contact``: the deformed strips tested for crossings at every increment (``contact``;
    symfold.fem.interpenetration)."""
    if mode not in PATH_MODES:
        raise SpecError("mode", f"must be one of {', '.join(PATH_MODES)}, got {mode!r}")
    if curve is not None:
        arc_angle_deg, radius = curve.arc_angle_deg, curve.radius
        width = curve.width if width is None else width
    angle, radius, width, thickness, poisson, youngs, (across, along), _ = validate(
        arc_angle_deg, radius, width, thickness, poisson, youngs, elements, mesh, 2)
    chord = 2.0 * math.sin(math.radians(angle) / 2.0)
    if not (isinstance(max_shortening, (int, float)) and 0.0 < max_shortening < 0.9 * chord):
        raise SpecError("max_shortening", f"must lie between 0 and 90% of the chord ({0.9 * chord:.4g}/κg), "
                                          f"got {max_shortening!r}")
    if isinstance(increments, bool) or not isinstance(increments, (int, np.integer)) or not 5 <= increments <= 2000:
        raise SpecError("increments", f"must be an integer from 5 to 2000, got {increments!r}")
    if not (isinstance(imperfection, (int, float)) and 0.0 < imperfection <= 10.0):
        raise SpecError("imperfection", f"must lie in (0, 10] (largest initial displacement / thickness), "
                                        f"got {imperfection!r}")
    chosen = _constraint(mode, constraint)
    start = time.perf_counter()
    linear = buckle(angle, radius=radius, width=width, thickness=thickness, poisson=poisson, youngs=youngs,
                    elements=elements, mesh=(across, along), modes=4, compare=False, timeout_s=timeout_s,
                    threads=threads)
    found = [k for k, m in enumerate(linear.modes) if m.kind == mode]
    if not found:
        raise SolverError(f"no {mode} mode among the lowest {len(linear.modes)} buckling modes",
                          status="no_imperfection_mode", hint="another mesh or width")
    c_linear = linear.modes[found[0]].load_coefficient
    xyz, u_a, u_b = linear.shapes[found[0]]
    grid = origami_mesh(radius, angle, width, across, along, elements)
    runs, outputs, increments_done = [], [], 0
    for factor in ((1.0, 2.0) if extrapolate else (1.0,)):
        perturbed = xyz + factor * imperfection * thickness * np.vstack([u_a, u_b])
        s_run, c_run, crease, times, output = _run(grid, perturbed, thickness, youngs, poisson, width, radius,
                                                   max_shortening, increments, chosen, timeout_s, threads,
                                                   f"fem path ({mode}, ξ = {factor * imperfection:g} h)",
                                                   show_progress, field_output=check_contact and factor == 1.0)
        # judged at the default shortening at most: far beyond it a buckled path rises past 1.5 c_linear too
        c_judged = float(np.interp(min(max_shortening, DEFAULT_MAX_SHORTENING), s_run, c_run))
        if c_judged > NO_BUCKLING_FACTOR * max(c_linear, 0.0):
            raise SolverError(f"the shell did not buckle: c = {c_judged:.3g} at dy kg = "
                              f"{min(max_shortening, DEFAULT_MAX_SHORTENING):.3g} against the linear "
                              f"buckling load {c_linear:.3g} (it stayed on the flat branch)", status="no_buckling",
                              hint="a larger --imperfection")
        runs.append({"imperfection": factor * imperfection, "shortening": s_run, "load_coefficient": c_run})
        outputs.append(output)
        increments_done += int(times.size)
        if factor == 1.0:
            shortening, load, final_crease, final_time = s_run, c_run, crease, float(times[-1])
            contact = _contact(grid, perturbed, output, max_shortening) if check_contact else {}
    if extrapolate:
        load = 2.0 * load - np.interp(shortening, runs[1]["shortening"], runs[1]["load_coefficient"])
    compared, rows = {}, []
    if compare:
        s_red, c_red, c0 = reduced.load_path(mode, angle, max_shortening, reduced_steps, show_progress=show_progress)
        compared = {"shortening": s_red, "load_coefficient": c_red, "critical_load_coefficient": c0}
    for s in COMPARISON_SHORTENINGS:
        if s > max_shortening + 1e-12:
            continue
        c_fem = float(np.interp(s, shortening, load))
        c_red = float(np.interp(s, compared["shortening"], compared["load_coefficient"])) if compared and \
            compared["shortening"][0] <= s else None
        rows.append({"shortening": s, "fem": c_fem, "reduced": c_red,
                     "difference": None if c_red is None else c_fem - c_red})
    info = SolverInfo(status="converged", success=True, iterations=increments_done,
                      wall_time_s=time.perf_counter() - start, nodes=int(grid.xyz.shape[0]),
                      extra={"program": "CalculiX ccx", "ccx_version": outputs[0].version,
                             "threads": outputs[0].threads,
                             "ccx_wall_time_s": sum(o.wall_time_s for o in outputs)
                             + linear.solver.extra["ccx_wall_time_s"],
                             "increments": increments_done, "final_time": final_time})
    return FemPathResult(mode=mode, arc_angle_deg=angle, radius=radius, width=width, thickness=thickness,
                         poisson=poisson, youngs=youngs, elements=elements, mesh=(across, along),
                         imperfection=float(imperfection), extrapolated=bool(extrapolate), constraint=chosen,
                         shortening=shortening, load_coefficient=load, linear_buckling_load_coefficient=c_linear,
                         reduced=compared, comparison=tuple(rows), solver=info, runs=tuple(runs),
                         crease=grid.xyz[grid.crease_a - 1] + final_crease, contact=contact)


def _contact(grid, perturbed, output, max_shortening) -> dict:
    """The strips' crossings at every increment of one run (its .frd displacements; the shortening is the step
    time × ``max_shortening``, the boundary's linear ramp)."""
    blocks = frd_blocks(output.frd, "DISP")
    ids = np.arange(1, grid.xyz.shape[0] + 1)
    displacements = [block.by_node(ids)[:, :3] for block in blocks]
    return first_interpenetration(grid, perturbed, displacements, [b.value * max_shortening for b in blocks])
