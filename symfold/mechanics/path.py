"""Load–shortening paths of the degenerate curved-crease origami far beyond buckling (Sec. 3.2, Fig. 5a).

The finite-shortening energy-minimisation NLP of :mod:`symfold.mechanics.buckling` (no small-deformation
simplification) is traced in the end shortening δy by :mod:`symfold.mechanics.continuation`: each step is
warm-started (primal and dual), the load is the generalised force conjugate to δy,
P = dE/dδy = λᵀ ∂g/∂δy (the multiplier of the shortening constraint), reported as the coefficient
c of P = c·π·D·ω·κg² (D ω = κg = 1 inside the NLP), and checked against the finite difference of
the energy along the path. Each point carries its stability (inertia of the reduced Hessian, within
the mode's own configuration space), and the folded origami along the path is rebuilt through the
geometry pipeline (:mod:`symfold.geometry.fold`) with its admissible-domain check (generators crossing inside
a strip, κ < |κg|); the first step where the check fails is reported.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from symfold import validate
from symfold.errors import GeometryError, SolverError, SpecError
from symfold.generated import mechanics as generated_mechanics
from symfold.mechanics.continuation import Continuation, ContinuationResult, ParametricNLP
from symfold.results import Result, SolverInfo

PATH_MODES = ("overlaid", "symmetric")
#: The branch (σL, δL, σR, δR) of each mode whose left flank has σL = +1, so that its κn = σL κ sin α
#: is the NLP's κn: from the derived table of the modes (generated/mechanics.py; Sec. 2.4, ERRATA
#: Geometry 1); tests/test_path.py checks D_R = D_L (overlaid) and the mirror relation (symmetric).
MODE_BRANCHES = {mode: next(b for b in branches if b[0] == 1)
                 for mode, branches in generated_mechanics.DEGENERATE_MODE_BRANCHES.items()}
DEFAULT_PANEL_WIDTH = 1.0 / 3.0  # ω κg of the paper's specimen (Sec. 3.2)
DEFAULT_NODES = 12  # mesh intervals: c converges at order 6, ~1e-7 relative at 10 intervals (docs/path.md)


@dataclass(frozen=True)
class PathPointResult(Result):
    """One equilibrium of the origami: δy, c, energy, stability, crease shape and admissibility."""

    shortening: float
    load_coefficient: float
    energy: float
    stable: bool
    morse_index: int
    iterations: int
    corrector: str
    crease: dict
    admissible: bool | None = None
    admissibility: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LoadPath(Result):
    """The traced load–shortening path of one mode, loading and optionally unloading."""

    mode: str
    arc_angle_deg: float
    nodes: int
    points: tuple  # loading branch, increasing δy
    unloading: tuple  # unloading branch (empty if not traced)
    bifurcations: tuple
    limit_points: tuple
    critical_load_coefficient: float  # lim δy→0 of c (polynomial extrapolation of the path)
    energy_slope_at_zero: float  # dE/dδy at δy → 0, divided by π
    energy_check: dict  # max |ΔE/Δδy − c̄·π| along the path
    loading_unloading_difference: float | None
    first_inadmissible_step: int | None
    first_inadmissible_shortening: float | None
    first_inadmissible_step_away_from_ends: int | None
    solver: SolverInfo

    @property
    def shortening(self) -> np.ndarray:
        return self.column("shortening")

    @property
    def load_coefficient(self) -> np.ndarray:
        return self.column("load_coefficient")

    @property
    def energy(self) -> np.ndarray:
        return self.column("energy")

    @property
    def stable(self) -> np.ndarray:
        return self.column("stable")


def parametric_problem(crease_nlp) -> ParametricNLP:
    """The CreaseNLP as a ParametricNLP in δy; loads come out as c = P/π."""
    lbg = np.asarray(crease_nlp.lbg, dtype=float).ravel()
    ubg = np.asarray(crease_nlp.ubg, dtype=float).ravel()
    if not np.allclose(lbg, ubg):
        raise SpecError("CreaseNLP.lbg", "the path tracer needs equality constraints only (lbg == ubg)")
    lbw = None if crease_nlp.lbw is None else np.asarray(crease_nlp.lbw, dtype=float)
    ubw = None if crease_nlp.ubw is None else np.asarray(crease_nlp.ubw, dtype=float)
    return ParametricNLP(w=crease_nlp.w, parameter=crease_nlp.shortening, energy=crease_nlp.energy,
                         g=crease_nlp.g, lbg=lbg, ubg=ubg, lbw=lbw, ubw=ubw, load_scale=1.0 / math.pi)


def _crease_shape(crease_nlp, w) -> dict:
    decoded = crease_nlp.decode(np.asarray(w))
    keys = ("s", "normal_curvature", "torsion", "generator_cot_beta", "curvature", "crease_xyz")
    out = {k: np.asarray(decoded[k]) for k in keys if k in decoded}
    if "normal_curvature_derivative" in decoded:
        # κ' = κn κn' / κ from κ² = κg² + κn² (κg constant), exact at the collocation stations
        out["curvature_derivative"] = (np.asarray(decoded["normal_curvature"])
                                       * np.asarray(decoded["normal_curvature_derivative"]) / out["curvature"])
    out["length"] = float(crease_nlp.mesh.length)
    # the first and last mesh interval, where κn → 0 at the pinned ends and the generator field
    # (cot β = (τ − σα')/(κ sin α), 0/0 at κn = 0) is weakly determined: crossings there are
    # reported separately (admissibility()["admissible_away_from_ends"])
    out["end_zone"] = float(crease_nlp.mesh.h)
    return out


def admissibility(crease: dict, mode: str, arc_angle_deg: float, panel_width: float = DEFAULT_PANEL_WIDTH,
                  stations: int = 61, points_per_generator: int = 4):
    """Fold the flanks on the crease (geometry pipeline) and check the admissible domain.

    Returns (admissible, report, folded). Not admissible: κ < |κg| somewhere, or generators that
    would cross inside a strip (crossing threshold ũ shorter than the generator ū, eq:threshold).
    """
    from symfold.geometry import crease as crease_module
    from symfold.geometry import curves
    from symfold.geometry import fold as fold_module

    s = np.asarray(crease["s"], dtype=float)
    report = {}
    curvature = np.asarray(crease["curvature"], dtype=float)
    report["min_curvature_excess"] = float(np.min(curvature - 1.0))  # κ − |κg| with κg = 1
    # The pinned ends carry κn = 0, i.e. κ = |κg| exactly, where the fold construction (which needs
    # κ > |κg|, eq:alpha) is singular: the flanks are built on the crease between the first and the
    # last collocation station (a margin of about a tenth of a mesh interval at each end).
    grid = s - s[0]
    length = float(grid[-1])
    kappa = curvature
    torsion = np.asarray(crease["torsion"], dtype=float)
    report["end_margin"] = float(s[0])
    derivative = None
    if "curvature_derivative" in crease:
        # the NLP's exact κ' (differentiating the κ samples instead is unstable where κn → 0)
        from scipy.interpolate import CubicSpline

        derivative = CubicSpline(grid, np.asarray(crease["curvature_derivative"], dtype=float))
    try:
        built = crease_module.crease_from_curvature_torsion(kappa, torsion, length, stations=stations, arclength=grid,
                                                     curvature_derivative=derivative)
        left_interface = curves.Arc(1.0, length)
        right_interface = curves.Arc(-1.0, length)
        left_outer = curves.Offset(left_interface, panel_width)
        right_outer = curves.Offset(right_interface, -panel_width)
        branch = fold_module.Branch(*MODE_BRANCHES[mode])
        folded = fold_module.fold(built, left_interface, left_outer, right_interface, right_outer, branch,
                                  points_per_generator=points_per_generator)
    except GeometryError as error:
        report["error"] = str(error)
        report["station"] = error.station
        return False, report, None
    crossing = {}
    end_zone = float(crease.get("end_zone", 0.0))  # arclength from each pinned end (original stations)
    for flank in (folded.left, folded.right):
        reach = np.asarray(flank.generator_length, dtype=float)
        threshold = np.asarray(flank.crossing_threshold, dtype=float)
        original = np.asarray(flank.s, dtype=float) + s[0]
        bad = np.flatnonzero(threshold < reach * (1 - 1e-9))
        interior = bad[(original[bad] > end_zone) & (original[bad] < s[-1] + s[0] - end_zone)]
        crossing[flank.side] = {"stations": int(bad.size), "interior_stations": int(interior.size),
                                "first_station": float(original[bad[0]]) if bad.size else None,
                                "min_threshold_over_length": float(np.min(threshold / reach))}
    report["crossing"] = crossing
    report["end_zone"] = end_zone
    curvature_ok = report["min_curvature_excess"] >= -1e-9
    ok = curvature_ok and all(v["stations"] == 0 for v in crossing.values())
    report["admissible_away_from_ends"] = bool(curvature_ok and all(v["interior_stations"] == 0
                                                                     for v in crossing.values()))
    return bool(ok), report, folded


def _points(crease_nlp, result: ContinuationResult, mode, arc_angle_deg, geometry: bool, panel_width,
            geometry_every: int = 1, show_progress: bool = False) -> list:
    """Path points with crease shapes; the fold and its admissible-domain check every
    ``geometry_every`` points, and at every point between the last admissible and the first
    inadmissible checked one (so the first failing step is exact)."""
    raw = list(result.points)
    creases = [_crease_shape(crease_nlp, p.w) for p in raw]
    checks = {}

    def check(k):
        if k not in checks:
            try:
                ok, report, _ = admissibility(creases[k], mode, arc_angle_deg, panel_width)
            except ImportError as error:  # the geometry pipeline is not installed
                ok, report = None, {"error": f"geometry pipeline unavailable: {error}"}
            checks[k] = (ok, report)
        return checks[k][0]

    if geometry and raw:
        from symfold.progress import progress as progress_bar

        every = max(1, int(geometry_every))
        sampled = sorted(set(range(0, len(raw), every)) | {len(raw) - 1})
        previous = 0
        refined = False
        for k in progress_bar(sampled, desc=f"fold check {mode}", enabled=show_progress):
            if check(k) is False and not refined:
                refined = True
                for j in range(previous + 1, k):
                    if check(j) is False:
                        break
            previous = k
    out = []
    for k, p in enumerate(raw):
        ok, report = checks.get(k, (None, {}))
        out.append(PathPointResult(shortening=p.parameter, load_coefficient=p.load, energy=p.energy,
                                   stable=p.stable, morse_index=p.morse_index, iterations=p.iterations,
                                   corrector=p.corrector, crease=creases[k], admissible=ok,
                                   admissibility=report))
    return out


def extrapolate_to_zero(shortening, values, count: int = 6, degree: int = 2) -> float:
    """Value at δy = 0 of the least-squares polynomial through the first ``count`` points."""
    shortening = np.asarray(shortening)[:count]
    values = np.asarray(values)[:count]
    return float(np.polyval(np.polyfit(shortening, values, min(degree, len(shortening) - 1)), 0.0))


def energy_check(shortening, energy, load_coefficient) -> dict:
    """Compare the finite difference of the energy along the path with the multiplier load."""
    shortening, energy, load = map(np.asarray, (shortening, energy, load_coefficient))
    if shortening.size < 2:
        return {"max_abs_difference": None, "max_rel_difference": None}
    slope = np.diff(energy) / np.diff(shortening) / math.pi
    mean_load = 0.5 * (load[1:] + load[:-1])
    diff = np.abs(slope - mean_load)
    return {"max_abs_difference": float(np.max(diff)),
            "max_rel_difference": float(np.max(diff / np.maximum(np.abs(mean_load), 1e-300)))}


def _interpolated_difference(loading, unloading) -> float | None:
    """Max |c_unload − c_load| over the stable loading points inside the unloading range (the
    unloading branch interpolated by a cubic spline, error O(Δδy⁴))."""
    from scipy.interpolate import CubicSpline

    if len(unloading) < 4:
        return None
    d_u = np.array([p.shortening for p in unloading])
    c_u = np.array([p.load_coefficient for p in unloading])
    order = np.argsort(d_u)
    d_u, c_u = d_u[order], c_u[order]
    if np.any(np.diff(d_u) <= 0):  # unloading through a limit point: compare nothing rather than guess
        return None
    spline = CubicSpline(d_u, c_u)
    diffs = [abs(float(spline(p.shortening)) - p.load_coefficient) for p in loading
             if p.stable and d_u[0] <= p.shortening <= d_u[-1]]
    return float(max(diffs)) if diffs else None


def build_continuation(mode: str, arc_angle_deg: float = 180.0, nodes: int | None = DEFAULT_NODES, **nlp_options):
    """The CreaseNLP of ``mode`` and its Continuation."""
    from symfold.mechanics import buckling

    validate.choice(mode, "mode", PATH_MODES)
    kwargs = dict(nlp_options)
    if nodes is not None:
        kwargs["nodes"] = nodes
    crease_nlp = buckling.build_crease_nlp(mode, arc_angle_deg=arc_angle_deg, **kwargs)
    return crease_nlp, Continuation(parametric_problem(crease_nlp))


def trace_path(mode: str, max_shortening: float = 0.5, steps: int = 100, *, arc_angle_deg: float = 180.0,
               nodes: int | None = DEFAULT_NODES, unload: bool = False, start_shortening: float | None = None,
               corrector: str = "ipopt", warm_start: str = "primal-dual", geometry: bool = True,
               panel_width: float = DEFAULT_PANEL_WIDTH, geometry_every: int = 1, show_progress: bool = False,
               prepared=None, **nlp_options) -> LoadPath:
    """Trace c(δy) of ``mode`` from near buckling up to ``max_shortening`` (and back with ``unload``)."""
    from symfold.progress import progress as progress_bar

    validate.choice(mode, "mode", PATH_MODES)
    max_shortening = validate.number(max_shortening, "max_shortening", positive=True, unit="(units 1/κg)")
    validate.integer(steps, "steps", low=2, high=100000)
    validate.choice(corrector, "corrector", ("ipopt", "newton"))
    validate.number(panel_width, "panel_width", positive=True)
    arc_angle_deg = validate.arc_angle(arc_angle_deg)
    from symfold.mechanics.buckling import reference_chord

    chord = reference_chord(arc_angle_deg)
    if max_shortening >= chord:
        raise SpecError("max_shortening", f"must be below the reference chord 2 sin(θ/2)/κg = {chord:.6g} "
                        f"(the ends would meet), got {max_shortening!r}")
    begin = time.perf_counter()
    crease_nlp, continuation = prepared if prepared is not None else build_continuation(
        mode, arc_angle_deg, nodes, **nlp_options)
    step = max_shortening / steps
    start_at = start_shortening if start_shortening is not None else min(0.25 * step, 1e-3)
    if not (0 < start_at < max_shortening):
        raise SpecError("start_shortening", f"must lie in (0, max_shortening), got {start_at!r}")
    total = steps * (2 if unload else 1) + 2
    bar = progress_bar(total=total, desc=f"path {mode}", enabled=show_progress)
    common = dict(corrector=corrector, warm_start=warm_start, cold_guess=crease_nlp.initial_guess)
    try:
        start = continuation.start(start_at, crease_nlp.initial_guess(start_at))
        # first steps small, to resolve the δy → 0 limit of the load, then uniform ones
        first = continuation.trace(start, steps=6, parameter_step=start_at, parameter_stop=(0.0, max_shortening),
                                   **common)
        points = list(first.points)
        if first.stop_reason != "parameter_bound":
            loading = continuation.trace(first.points[-1], steps=int(1.5 * steps) + 10, parameter_step=step,
                                         parameter_stop=(0.0, max_shortening), progress=lambda k: bar.update(1),
                                         **common)
            points += list(loading.points[1:])
            if loading.stop_reason != "parameter_bound":
                raise SolverError(f"continuation of the {mode} path stopped at δy = {points[-1].parameter:.6g}",
                                  status=loading.stop_reason,
                                  hint="more nodes, more steps, or a smaller max_shortening")
        unloading_points = []
        if unload:
            last = points[-1]
            reversed_start = dataclasses.replace(last, tangent=-last.tangent)
            back = continuation.trace(reversed_start, steps=int(1.5 * steps) + 10, parameter_step=step,
                                      parameter_stop=(start_at, max_shortening), progress=lambda k: bar.update(1),
                                      **common)
            if back.stop_reason != "parameter_bound":
                raise SolverError(f"unloading of the {mode} path stopped at δy = {back.points[-1].parameter:.6g}",
                                  status=back.stop_reason, hint="more nodes or more steps")
            unloading_points = list(back.points)
    finally:
        bar.close()
    from symfold.mechanics.continuation import detect_special_points

    special = detect_special_points(points)
    load_pts = _points(crease_nlp, ContinuationResult(tuple(points), (), None), mode, arc_angle_deg,
                       geometry, panel_width, geometry_every, show_progress)
    unload_pts = (_points(crease_nlp, ContinuationResult(tuple(unloading_points), (), None), mode,
                          arc_angle_deg, False, panel_width) if unloading_points else [])
    d = np.array([p.shortening for p in load_pts])
    c = np.array([p.load_coefficient for p in load_pts])
    e = np.array([p.energy for p in load_pts])
    critical = extrapolate_to_zero(d, c, count=7, degree=2)
    head = slice(0, 7)
    energy_fit = np.polyfit(d[head], e[head], 3)
    first_bad = next((k for k, p in enumerate(load_pts) if p.admissible is False), None)
    iterations = sum(p.iterations for p in load_pts + unload_pts)
    info = SolverInfo(status="ok", success=True, iterations=iterations, wall_time_s=time.perf_counter() - begin,
                      nodes=int(crease_nlp.mesh.intervals),
                      extra={"variables": continuation.n, "constraints": continuation.m,
                             "steps": len(load_pts) - 1 + max(len(unload_pts) - 1, 0), "corrector": corrector,
                             "warm_start": warm_start, **continuation.counters})
    return LoadPath(
        mode=mode, arc_angle_deg=float(arc_angle_deg), nodes=int(crease_nlp.mesh.intervals),
        points=tuple(load_pts), unloading=tuple(unload_pts),
        # the buckled branch leaves the trivial (flat, δy = 0) branch at the critical load: the end
        # point of the path, located by extrapolating c(δy) to δy = 0
        bifurcations=({"kind": "bifurcation_from_trivial_branch", "parameter": 0.0, "load": critical,
                       "method": "quadratic extrapolation of c(δy) over the first 7 points to δy = 0"},)
        + tuple(s.to_dict() for s in special if s.kind == "bifurcation"),
        limit_points=tuple(s.to_dict() for s in special if s.kind in ("limit_point", "load_limit_point")),
        critical_load_coefficient=critical, energy_slope_at_zero=float(energy_fit[2] / math.pi),
        energy_check=energy_check(d, e, c),
        loading_unloading_difference=_interpolated_difference(load_pts, unload_pts),
        first_inadmissible_step=first_bad,
        first_inadmissible_step_away_from_ends=next(
            (k for k, p in enumerate(load_pts)
             if p.admissible is False and not p.admissibility.get("admissible_away_from_ends", False)), None),
        first_inadmissible_shortening=None if first_bad is None else float(load_pts[first_bad].shortening),
        solver=info)


