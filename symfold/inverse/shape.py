"""Design objective (c): the crease of the four-configuration geometry through given 3D points (docs/design.md).

The variables are the crease's curvature κ(s) and torsion τ(s), each a Bernstein polynomial on [0, L]
(:class:`symfold.inverse.family.BernsteinFamily`), the constant geodesic curvatures κg of the two interfaces
(arcs) and the arclengths s_j at which the crease passes the points. The crease starts where ``symfold fold``
starts it — at the origin with the Frenet frame (t, n, b) = (e1, e2, e3) — so the start frame is fixed, not
fitted: the points are given in that frame. r(s_j) comes from the Frenet–Serret equations (eq:frenet),
r' = t, t' = κ n, n' = −κ t + τ b, b' = −τ n (the generated ``crease_frenet_rhs`` of derivations/mechanics.py),
integrated by classical Runge–Kutta (RK4) with ``steps`` steps between consecutive points, written as a
CasADi SX expression: IPOPT gets the exact gradient and Hessian of the least-squares distance
½ Σ |r(s_j) − P_j|² by automatic differentiation.

Admissibility is linear in the coefficients (B_k ≥ 0, Σ B_k = 1 bound a polynomial by its coefficients):
every κ coefficient ≥ ``curvature_min`` > 0 (no inflection) and ≥ |κg| + ``curvature_margin`` of each
interface (the crease more curved in space than either interface in the plane, so all four configurations
σL, δL, σR, δR exist). The design is written as a fold spec; its crease is rebuilt by ``symfold fold``'s own
integrator and the distances to the points are measured on it (the forward check).
"""
from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from symfold.errors import SolverError, SpecError
from symfold.generated import mechanics as generated_mechanics
from symfold.geometry import tables
from symfold.geometry.spec import parse_branches, parse_spec
from symfold.inverse.family import BernsteinFamily, bernstein
from symfold.inverse.goal import read_goal
from symfold.results import Result
from symfold.units import LENGTH_UNITS_MM

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

MAX_COEFFICIENTS = 8
MAX_POINTS = 200
MAX_RK4_STEPS = 2000  # steps × points: the SX expression takes 1-3 s per 100 RK4 steps to build (measured)
_TOP = {"title", "length_unit", "design", "shape", "solver"}
_DESIGN = {"family", "length", "curvature_coefficients", "torsion_coefficients", "curvature_start", "torsion_start",
           "curvature_min", "curvature_max", "torsion_min", "torsion_max", "curvature_margin", "left", "right"}
#: an interface's keys: its κg and bounds (each still read under its old name, curvature...: docs/design.md)
_SIDE_KAPPA_G = ("geodesic_curvature", "geodesic_curvature_min", "geodesic_curvature_max")
_SIDE = {*_SIDE_KAPPA_G, *(key.removeprefix("geodesic_") for key in _SIDE_KAPPA_G), "distance"}
_SHAPE = {"points", "file", "configuration", "tol", "steps"}


@dataclass(frozen=True)
class ShapeGoal:
    """A checked shape goal, in the goal's length unit."""

    title: str
    length_unit: str
    length: float
    curvature_family: BernsteinFamily
    torsion_family: BernsteinFamily
    start: np.ndarray  # κ coefficients, τ coefficients, κg left, κg right (per length unit)
    lower: np.ndarray
    upper: np.ndarray
    requested: tuple  # the interfaces' κg as given (the design stays there when admissible)
    margin: float
    distances: tuple  # the outer boundaries' offsets (left, right)
    points: np.ndarray
    branches: list
    tol: float
    steps: int
    max_iterations: int
    source: str | None

    def describe(self) -> dict:
        return {"title": self.title, "objective": "shape", "length": self.length, "length_unit": self.length_unit,
                "curvature_coefficients": self.curvature_family.size,
                "torsion_coefficients": self.torsion_family.size, "points": self.points.tolist(),
                "configuration": self.branches, "tol": self.tol, "steps": self.steps, "source": self.source,
                "start_frame": "fixed: r(0) = 0, (t, n, b)(0) = (e1, e2, e3), as symfold fold builds the crease"}


def _side(table, where, kappa_max):
    if not isinstance(table, dict):
        raise SpecError(where, "must be a table")
    key, key_min, key_max = (tables.renamed(table, name, name.removeprefix("geodesic_"), where)
                             for name in _SIDE_KAPPA_G)
    tables.check_keys(table, _SIDE, {key}, where)
    value = tables.number(table, key, where)
    low = tables.number(table, key_min, where, default=value)
    high = tables.number(table, key_max, where, default=value)
    if not low <= value <= high:
        raise SpecError(f"{where}.{key}", f"{value:g} lies outside [{key_min}, {key_max}] = [{low:g}, {high:g}]")
    if abs(float(np.clip(0.0, low, high))) >= kappa_max:  # the least |κg| the bounds allow
        raise SpecError(f"{where}.{key_min}", f"every admissible κg has |κg| ≥ design.curvature_max = "
                                              f"{kappa_max:g}: no crease is more curved than this interface")
    return value, low, high, (tables.number(table, "distance", where, positive=True)
                                 if "distance" in table else None)


def parse_shape_goal(data: dict, base_dir: Path | None = None, source: str | None = None) -> ShapeGoal:
    """Check a shape goal given as a mapping (as TOML parses it)."""
    tables.check_keys(data, _TOP, {"design", "shape"}, "")
    title = tables.string(data, "title", "", default="shape design")
    unit = tables.string(data, "length_unit", "", choices=tuple(LENGTH_UNITS_MM), default="mm")
    design = data["design"]
    if not isinstance(design, dict):
        raise SpecError("design", "must be a table")
    tables.check_keys(design, _DESIGN, {"family", "length", "left", "right"}, "design")
    tables.string(design, "family", "design", choices=("frenet",))
    length = tables.number(design, "length", "design", positive=True)
    sizes = [tables.integer(design, key, "design", 3, 1) for key in ("curvature_coefficients",
                                                                      "torsion_coefficients")]
    for key, size in zip(("curvature_coefficients", "torsion_coefficients"), sizes):
        if size > MAX_COEFFICIENTS:
            raise SpecError(f"design.{key}", f"at most {MAX_COEFFICIENTS}, got {size}")
    kappa0 = tables.number(design, "curvature_start", "design", positive=True) if "curvature_start" in design \
        else None  # None: estimated from the points
    tau0 = tables.number(design, "torsion_start", "design") if "torsion_start" in design else None
    kappa_min = tables.number(design, "curvature_min", "design", positive=True, default=1e-3 / length)
    kappa_max = tables.number(design, "curvature_max", "design", positive=True, default=100.0 / length)
    tau_min = tables.number(design, "torsion_min", "design", default=-100.0 / length)
    tau_max = tables.number(design, "torsion_max", "design", default=100.0 / length)
    margin = tables.number(design, "curvature_margin", "design", positive=True, default=kappa_min)
    for low, high, name in ((kappa_min, kappa_max, "curvature"), (tau_min, tau_max, "torsion")):
        if low > high:
            raise SpecError(f"design.{name}_min", f"contradictory bounds: {low:g} > design.{name}_max = {high:g}")
    if kappa0 is not None and not kappa_min <= kappa0 <= kappa_max:
        raise SpecError("design.curvature_start", f"{kappa0:g} lies outside [{kappa_min:g}, {kappa_max:g}]")
    if tau0 is not None and not tau_min <= tau0 <= tau_max:
        raise SpecError("design.torsion_start", f"{tau0:g} lies outside [{tau_min:g}, {tau_max:g}]")
    left = _side(design["left"], "design.left", kappa_max - margin)
    right = _side(design["right"], "design.right", kappa_max - margin)
    shape = data["shape"]
    if not isinstance(shape, dict):
        raise SpecError("shape", "must be a table")
    tables.check_keys(shape, _SHAPE, set(), "shape")
    if ("points" in shape) == ("file" in shape):
        raise SpecError("shape.points", "give exactly one of 'points' (inline list) or 'file' (CSV path)")
    if "points" in shape:
        points = tables.array(shape["points"], "shape.points", columns=3, min_rows=1)
    else:
        path = Path(tables.string(shape, "file", "shape"))
        points = tables.read_csv(path if path.is_absolute() else (base_dir or Path.cwd()) / path, 3, "shape.file")
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    unknowns = sum(sizes)
    needed = max(2, math.ceil(unknowns / 2))  # each point: 3 coordinates less its unknown arclength
    if len(points) < needed:
        raise SpecError("shape.points", f"too few points: {len(points)} point(s) fix at most {2 * len(points)} "
                                        f"of the family's {unknowns} κ, τ coefficients (3 coordinates each, less "
                                        f"its unknown arclength); give at least {needed}")
    if len(points) > MAX_POINTS:
        raise SpecError("shape.points", f"at most {MAX_POINTS} points, got {len(points)}")
    polyline = float(np.sum(np.linalg.norm(np.diff(np.vstack([np.zeros(3), points]), axis=0), axis=1)))
    if polyline > length * (1.0 + 1e-9):
        raise SpecError("shape.points", f"no crease of the family reaches them: the polyline from the crease's "
                                        f"start (the origin) through the points in order is {polyline:.6g} "
                                        f"{unit} long, longer than design.length = {length:g} {unit}")
    branches = [b.name for b in parse_branches([shape.get("configuration", "all")], "shape.configuration")]
    tol = tables.number(shape, "tol", "shape", positive=True, default=1e-4 * length)
    steps = tables.integer(shape, "steps", "shape", 16, 2)
    if steps * len(points) > MAX_RK4_STEPS:  # the SX expression grows with the RK4 steps
        raise SpecError("shape.steps", f"{steps} steps between each of {len(points)} points make "
                                       f"{steps * len(points)} RK4 steps; at most {MAX_RK4_STEPS}")
    solver = data.get("solver", {})
    tables.check_keys(solver, {"max_iterations"}, set(), "solver")
    iterations = tables.integer(solver, "max_iterations", "solver", 200, 1)
    nk, nt = sizes
    families = BernsteinFamily(nk, length), BernsteinFamily(nt, length)
    s_kappa, kappa_points, s_tau, tau_points = _discrete_frenet(points)
    kappa_start = np.full(nk, kappa0) if kappa0 is not None else \
        _fitted(families[0], s_kappa, kappa_points, kappa_min, kappa_max, kappa_min)
    tau_start = np.full(nt, tau0) if tau0 is not None else \
        _fitted(families[1], s_tau, tau_points, tau_min, tau_max, 0.0)
    start = np.concatenate([kappa_start, tau_start, [left[0], right[0]]])
    lower = np.concatenate([np.full(nk, kappa_min), np.full(nt, tau_min), [left[1], right[1]]])
    upper = np.concatenate([np.full(nk, kappa_max), np.full(nt, tau_max), [left[2], right[2]]])
    return ShapeGoal(title=title, length_unit=unit, length=length, curvature_family=families[0],
                     torsion_family=families[1], start=start, lower=lower, upper=upper,
                     requested=(left[0], right[0]), margin=margin,
                     distances=(left[3] or 0.1 * length, right[3] or 0.1 * length), points=points,
                     branches=branches, tol=tol, steps=steps, max_iterations=iterations, source=source)


def is_shape_goal(path) -> bool:
    """Whether GOAL.toml names a [shape] (objective (c)) rather than a load."""
    try:
        return "shape" in read_goal(path)
    except SpecError:
        return False  # the load goal's reader names the problem (read_goal)


def load_shape_goal(path) -> ShapeGoal:
    """Read and check a shape GOAL.toml (its CSV file of points relative to it)."""
    return parse_shape_goal(read_goal(path), base_dir=Path(path).parent, source=str(path))


# --------------------------------------------------------------------------------------------------
# The crease through the points as a CasADi expression (dimensionless: lengths in units of L)
# --------------------------------------------------------------------------------------------------

def _bernstein_sx(coefficients, u):
    n = len(coefficients) - 1
    return sum(c * math.comb(n, k) * u**k * (1 - u) ** (n - k) for k, c in enumerate(coefficients))


def _positions(y, kappa, tau, arclengths, steps):
    """r(s_j) (rows) by RK4 of the Frenet–Serret equations (eq:frenet; the right-hand side generated from
    derivations/mechanics.py) from the state ``y`` = (r, t, n, b) at s = 0, ``steps`` steps a gap. Symbolic
    (SX) or numeric (DM) alike."""
    frenet = generated_mechanics.crease_frenet_rhs()

    def rhs(s, y):
        return frenet(y, _bernstein_sx(kappa, s), _bernstein_sx(tau, s))

    s, out = 0, []
    for target in arclengths:
        h = (target - s) / steps
        for _ in range(steps):
            k1 = rhs(s, y)
            k2 = rhs(s + h / 2, y + h / 2 * k1)
            k3 = rhs(s + h / 2, y + h / 2 * k2)
            k4 = rhs(s + h, y + h * k3)
            y, s = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), s + h
        s = target
        out.append(y[0:3])
    return out


def _nlp(goal: ShapeGoal, steps: int):
    """(x, positions(x), objective, constraints g, bounds of g) of the shape NLP, dimensionless."""
    import casadi as ca

    nk, nt, m = goal.curvature_family.size, goal.torsion_family.size, len(goal.points)
    x = ca.SX.sym("x", nk + nt + 2 + m)
    kappa, tau = [x[i] for i in range(nk)], [x[nk + i] for i in range(nt)]
    left, right, sj = x[nk + nt], x[nk + nt + 1], [x[nk + nt + 2 + j] for j in range(m)]
    start = ca.DM([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])  # r = 0, (t, n, b) = (e1, e2, e3)
    r = ca.horzcat(*_positions(start, kappa, tau, sj, steps)).T
    residual = r - ca.DM(goal.points / goal.length)
    L = goal.length
    # in units of the tolerance: IPOPT's barrier (and its first push from the start) sees an O(1) misfit; the
    # interfaces' κg stay at the goal's values unless admissibility needs them to move: a pull that costs 1e-3
    # of a misfit of tol for a change of κg by 1/L
    pull = 1e-3 * ((left - goal.requested[0] * L) ** 2 + (right - goal.requested[1] * L) ** 2)
    objective = 0.5 * ca.sumsqr(residual) * (L / goal.tol) ** 2 + pull
    gaps = [sj[0]] + [sj[j] - sj[j - 1] for j in range(1, m)] + [1 - sj[-1]]
    admissible = [k - side * sign for k in kappa for side in (left, right) for sign in (1, -1)]
    g = ca.vertcat(*gaps, *admissible)
    g_low = np.concatenate([np.zeros(m + 1), np.full(len(admissible), goal.margin * L)])
    return x, ca.Function("positions", [x], [r]), objective, g, g_low


def _discrete_frenet(points) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(s, κ) and (s, τ) estimated from the polyline origin → points: κ of the circle through three consecutive
    points, τ from the turn of their binormals between consecutive triples (signed by the tangent)."""
    q = np.vstack([np.zeros(3), points])
    edges = np.diff(q, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(edges, axis=1))])
    a, b = edges[:-1], edges[1:]
    cross = np.cross(a, b)
    area2 = np.linalg.norm(cross, axis=1)
    kappa = 2 * area2 / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1) * np.linalg.norm(a + b, axis=1))
    binormal = cross / np.maximum(area2, 1e-300)[:, None]
    turn = np.arctan2(np.einsum("ij,ij->i", np.cross(binormal[:-1], binormal[1:]), edges[1:-1]) /
                      np.linalg.norm(edges[1:-1], axis=1), np.einsum("ij,ij->i", binormal[:-1], binormal[1:]))
    return s[1:-1], kappa, 0.5 * (s[1:-2] + s[2:-1]), turn / np.diff(s[1:-1])


def _fitted(family, s, values, low, high, fallback):
    """Bernstein coefficients (per length unit) fitting values at s by least squares, clipped to the bounds."""
    if len(s) < family.size:
        return np.full(family.size, fallback)
    basis, _ = bernstein(family.degree, s / family.length)
    coefficients = np.linalg.lstsq(basis, values, rcond=None)[0]
    return np.clip(coefficients, low, high)


def _start_arclengths(goal: ShapeGoal) -> np.ndarray:
    """s_j/L from the polyline origin → points in order (a lower bound of the crease's arclength)."""
    chord = np.cumsum(np.linalg.norm(np.diff(np.vstack([np.zeros(3), goal.points]), axis=0), axis=1))
    return np.minimum(chord / goal.length, 1.0)  # the arclength is at least the chord


def _interfaces(goal, xs) -> np.ndarray:
    """The interfaces' κg (dimensionless) nearest the goal's values that the designed κ admits: κg does not enter
    the distance, so the NLP's κg (a feasible point) is replaced by the goal's value projected onto
    [curvature_min, curvature_max] ∩ [−(min κ_k − margin), min κ_k − margin] (the solver's value if that is
    empty, up to the solver's tolerance)."""
    L, nk, nt = goal.length, goal.curvature_family.size, goal.torsion_family.size
    reach = (float(np.min(xs[:nk])) - goal.margin * L)
    out = np.array(xs[nk + nt:nk + nt + 2], dtype=float)
    for k, requested in enumerate(goal.requested):
        low, high = max(goal.lower[nk + nt + k] * L, -reach), min(goal.upper[nk + nt + k] * L, reach)
        if low <= high:
            out[k] = min(max(requested * L, low), high)
    return out


def _numeric_positions(goal, xs, steps) -> np.ndarray:
    """r(s_j) (length unit) of the design variables by the same RK4 in floating point, ``steps`` a gap."""
    import casadi as ca

    nk, nt = goal.curvature_family.size, goal.torsion_family.size
    start = ca.DM([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])
    rows = _positions(start, [float(v) for v in xs[:nk]], [float(v) for v in xs[nk:nk + nt]],
                      [float(v) for v in xs[nk + nt + 2:]], max(int(steps), 1))
    return np.array([np.asarray(row).ravel() for row in rows]) * goal.length


@dataclass(frozen=True)
class ShapeDesignResult(Result):
    """A shape design: the crease's κ, τ and the interfaces' κg, its distance to the points re-measured on the
    crease that ``symfold fold`` builds from the written spec, the design mesh's error, the cost."""

    goal: dict
    objective: str
    residual_rms: float  # RMS distance of the points to the folded spec's crease (length unit), forward
    residual_max: float
    design_mesh_residual_rms: float  # the same on the design's RK4 mesh
    mesh_error: float  # largest change of r(s_j) when the RK4 steps double (length unit): the design mesh's error bar
    observed_order: float | None  # of RK4 from steps/2, steps, 2 steps (4 expected)
    tol: float
    curvature_coefficients: np.ndarray  # κ's Bernstein coefficients, per length unit
    torsion_coefficients: np.ndarray
    left_curvature: float  # κg of the left interface (an arc)
    right_curvature: float
    arclengths: np.ndarray  # s_j at which the crease passes the points
    configuration: list
    active: list
    status: str
    converged: bool
    iterations: int
    length: float
    length_unit: str
    wall_time_s: float
    spec_toml: str


def _active(goal, xs, names, gap: float = 1e-7) -> list:
    """The bounds and admissibility constraints within ``gap`` (dimensionless) of equality at the design."""
    L, nk, nt = goal.length, goal.curvature_family.size, goal.torsion_family.size
    out = [names[i] for i in range(len(goal.start))
           if min(xs[i] - goal.lower[i] * L, goal.upper[i] * L - xs[i]) < gap]
    for k in range(nk):
        for side, value in zip(("left", "right"), xs[nk + nt:nk + nt + 2]):
            if xs[k] - abs(value) - goal.margin * L < gap:
                out.append(f"kappa[{k}] >= |kappa_g {side}| + margin")
    return out


def design_shape(goal, progress=None) -> ShapeDesignResult:
    """Solve a shape goal (a ShapeGoal or a GOAL.toml path); SpecError naming shape.points when unmet."""
    import casadi as ca

    goal = goal if isinstance(goal, ShapeGoal) else load_shape_goal(goal)
    say = progress or (lambda text: None)
    started = time.perf_counter()
    L, nk, nt, m = goal.length, goal.curvature_family.size, goal.torsion_family.size, len(goal.points)
    x, positions, objective, g, g_low = _nlp(goal, goal.steps)
    say(f"shape design: {nk} κ and {nt} τ coefficients, {m} points, RK4 with {goal.steps} steps a gap")
    solver = ca.nlpsol("shape", "ipopt", {"x": x, "f": objective, "g": g},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                        "ipopt.max_iter": goal.max_iterations, "ipopt.tol": 1e-10, "ipopt.mu_init": 1e-6,
                        "ipopt.bound_push": 1e-6, "ipopt.bound_frac": 1e-6})  # a start from the points: kept
    x0 = np.concatenate([goal.start * L, _start_arclengths(goal)])
    lbx = np.concatenate([goal.lower * L, np.zeros(m)])
    ubx = np.concatenate([goal.upper * L, np.ones(m)])
    solution = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=g_low, ubg=np.inf)
    stats = solver.stats()
    status = str(stats.get("return_status"))
    xs = np.asarray(solution["x"]).ravel()
    if not np.all(np.isfinite(xs)) or status in ("Invalid_Number_Detected", "Internal_Error",
                                                 "Insufficient_Memory", "Error_In_Step_Computation"):
        raise SolverError(f"the shape NLP failed: IPOPT status {status}", status=status)
    # any other unsuccessful status (iteration limit, infeasible, a stalled step) is judged by the residual
    design_r = np.asarray(positions(xs)) * L
    runs = [_numeric_positions(goal, xs, goal.steps * factor) for factor in (0.5, 1, 2)]
    differences = [float(np.max(np.linalg.norm(a - b, axis=1))) for a, b in ((runs[0], runs[1]), (runs[1], runs[2]))]
    order = math.log2(differences[0] / differences[1]) if min(differences) > 1e-13 * L else None
    xs[nk + nt:nk + nt + 2] = _interfaces(goal, xs)
    kappa, tau = xs[:nk] / L, xs[nk:nk + nt] / L
    left, right, sj = xs[nk + nt] / L, xs[nk + nt + 1] / L, xs[nk + nt + 2:] * L
    text = spec_toml(goal, xs)
    spec = parse_spec(tomllib.loads(text))
    distance = distances_to_crease(spec.crease(), goal.points)
    design_rms = float(np.sqrt(np.mean(np.sum((design_r - goal.points) ** 2, axis=1))))
    rms, worst = float(np.sqrt(np.mean(distance**2))), int(np.argmax(distance))
    say(f"  IPOPT {status} after {stats.get('iter_count')} iterations: RMS distance {rms:.3g} {goal.length_unit}")
    if rms > goal.tol:
        raise SpecError("shape.points", f"no admissible crease of the family reaches them within shape.tol = "
                                        f"{goal.tol:g} {goal.length_unit}: the best point found (IPOPT {status}) "
                                        f"has RMS distance {rms:.4g}, worst at point {worst} "
                                        f"({distance[worst]:.4g}); κ coefficients "
                                        f"{', '.join(f'{k:.5g}' for k in kappa)}, τ "
                                        f"{', '.join(f'{t:.5g}' for t in tau)} per {goal.length_unit}")
    names = [f"kappa[{i}]" for i in range(nk)] + [f"tau[{i}]" for i in range(nt)] + ["kappa_g left",
                                                                                      "kappa_g right"]
    return ShapeDesignResult(
        goal=goal.describe(), objective="shape", residual_rms=rms, residual_max=float(distance.max()),
        design_mesh_residual_rms=design_rms, mesh_error=differences[1], observed_order=order, tol=goal.tol,
        curvature_coefficients=kappa, torsion_coefficients=tau, left_curvature=float(left),
        right_curvature=float(right), arclengths=sj, configuration=goal.branches,
        active=_active(goal, xs, names), status=status,
        converged=bool(stats.get("success")), iterations=int(stats.get("iter_count", 0)), length=L,
        length_unit=goal.length_unit, wall_time_s=time.perf_counter() - started, spec_toml=text)


def spec_toml(goal: ShapeGoal, xs) -> str:
    """The design as a fold spec (``symfold fold``): the crease by κ(s), τ(s), arc interfaces, offset outers."""
    def _quoted(text):
        return json.dumps(text, ensure_ascii=False)

    L, nk, nt = goal.length, goal.curvature_family.size, goal.torsion_family.size
    left, right = float(xs[nk + nt] / L), float(xs[nk + nt + 1] / L)
    branches = ", ".join(_quoted(b) for b in goal.branches)
    return (f"# written by symfold design (objective: shape): the crease through {len(goal.points)} points\n"
            f"title = {_quoted(goal.title)}\nlength_unit = {_quoted(goal.length_unit)}\nbranches = [{branches}]\n\n"
            f"[crease]\ntype = \"curvature_torsion\"\nlength = {L!r}\n"
            f"curvature = \"{goal.curvature_family.expression(xs[:nk])}\"\n"
            f"torsion = \"{goal.torsion_family.expression(xs[nk:nk + nt])}\"\n\n"
            f"[left.interface]\ntype = \"arc\"\ngeodesic_curvature = {left!r}\nlength = {L!r}\n\n"
            f"[left.outer]\ntype = \"offset\"\ndistance = {float(goal.distances[0])!r}\n\n"
            f"[right.interface]\ntype = \"arc\"\ngeodesic_curvature = {right!r}\nlength = {L!r}\n\n"
            f"[right.outer]\ntype = \"offset\"\ndistance = {float(goal.distances[1])!r}\n")


def _hermite(u, r0, m0, r1, m1):
    """(c, c', c'') at u ∈ [0, 1] of the cubic Hermite segment with ends r0, r1 and end slopes m0, m1."""
    c = (2 * u**3 - 3 * u**2 + 1) * r0 + (u**3 - 2 * u**2 + u) * m0 + (-2 * u**3 + 3 * u**2) * r1 + (u**3 - u**2) * m1
    d = (6 * u**2 - 6 * u) * r0 + (3 * u**2 - 4 * u + 1) * m0 + (-6 * u**2 + 6 * u) * r1 + (3 * u**2 - 2 * u) * m1
    dd = (12 * u - 6) * r0 + (6 * u - 4) * m0 + (-12 * u + 6) * r1 + (6 * u - 2) * m1
    return c, d, dd


def distances_to_crease(crease, points, samples: int = 16) -> np.ndarray:
    """Distance of each point to a sampled crease's cubic Hermite interpolant (r, t at the stations): the
    nearest of ``samples`` points a segment, then Newton on (c − p)·c' = 0."""
    points = np.asarray(points, dtype=float)
    s, r, t = crease.s, crease.position, crease.tangent
    grid = np.linspace(0.0, 1.0, samples)[:, None]
    out = np.empty(len(points))
    for j, p in enumerate(points):
        nearest = int(np.argmin(np.linalg.norm(r - p, axis=1)))
        best = math.inf
        for i in range(max(0, nearest - 1), min(len(s) - 1, nearest + 1)):
            h = s[i + 1] - s[i]
            ends = (r[i], h * t[i], r[i + 1], h * t[i + 1])
            u = float(grid[np.argmin(np.linalg.norm(_hermite(grid, *ends)[0] - p, axis=1)), 0])
            for _ in range(30):
                c, d, dd = _hermite(u, *ends)
                slope = float(d @ d + (c - p) @ dd)
                step = float((c - p) @ d) / slope if slope > 0 else 0.0
                u = min(max(u - step, 0.0), 1.0)
                if abs(step) < 1e-15:
                    break
            best = min(best, float(np.linalg.norm(_hermite(u, *ends)[0] - p)))
        out[j] = best
    return out
