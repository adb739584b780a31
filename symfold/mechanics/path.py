"""Load–shortening paths of the degenerate curved-crease origami far beyond buckling (Sec. 3.2, Fig. 5a).

The finite-shortening energy-minimisation NLP of :mod:`symfold.mechanics.crease_nlp` (no small-deformation
simplification; the paper's two arcs or any reference curve) is traced in the end shortening δy by
:mod:`symfold.numerics.continuation`: each step is warm-started (primal and dual), the load is the
generalised force conjugate to δy, P = dE/dδy = λᵀ ∂g/∂δy (the multiplier of the shortening
constraint), reported as the coefficient c = P/(π D ω κ̄g²) (κ̄g the mean geodesic curvature, κg for an
arc) and as P/(D ω), and checked against the finite difference of the energy along the path. The
loading branch lands exactly on the requested steps δy_k = k·max/steps (plus a few points close to
δy = 0 for the buckling limit, marked ``kind = "near_buckling"``). Each point carries its stability
(inertia of the reduced Hessian within the mode's own configuration space), an error bound on its load
(:mod:`symfold.mechanics.path_accuracy`; the mesh is refined until the bound is below ``tol``), and the
folded origami rebuilt through the geometry pipeline (:mod:`symfold.geometry.fold`) with its
admissible-domain check (generators crossing inside a strip, κ < |κg|). An NLP with inequality rows (the
finite-width overlaid mode's crossing rows) is traced by active sets (:mod:`symfold.numerics.active_set`).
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
from symfold.geometry import curves
from symfold.geometry import fold as fold_module
from symfold.geometry.crease import Crease
from symfold.geometry.intersection import flanks_intersect
from symfold.mechanics import buckling, path_accuracy
from symfold.mechanics.buckling import DEFAULT_TOLERANCE, ORDER_CAP, scheme_order
from symfold.mechanics.crease_nlp import MUMPS_ORDER, solve_shortening
from symfold.mechanics.intrinsic_curve import MirrorCurve, Window
from symfold.mechanics.reference_curve import ReferenceCurve, arc_curve, curve_or_arcs
from symfold.numerics import strategy
from symfold.numerics.active_set import ActiveSetContinuation, path_points
from symfold.numerics.continuation import Continuation, ContinuationResult, ParametricNLP, detect_special_points
from symfold.numerics.path_result import PathResult
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.progress import progress as progress_bar
from symfold.results import Result, SolverInfo

PATH_MODES = ("overlaid", "symmetric")
#: The branch (σL, δL, σR, δR) of each mode whose left flank has σL = +1, so that its κn = σL κ sin α
#: is the NLP's κn: from the derived table of the modes (generated/mechanics.py; Sec. 2.4, ERRATA
#: Geometry 1); tests/test_path.py checks D_R = D_L (overlaid) and the mirror relation (symmetric).
MODE_BRANCHES = {mode: next(b for b in branches if b[0] == 1)
                 for mode, branches in generated_mechanics.DEGENERATE_MODE_BRANCHES.items()}
#: The most continuation steps a path takes (each is an NLP solve and its error bound, about 50-80 ms).
MAX_STEPS = 2000
DEFAULT_PANEL_WIDTH = 1.0 / 3.0  # ω κ̄g of the paper's specimen (Sec. 3.2)
DEFAULT_INTERVALS = 20  # the first mesh (compared with 10 and 5 intervals): meets 1e-6 on the semicircle paths
#: the finest mesh --intervals may fix, and the finest the adaptive refinement (20, 40, 80, 96) reaches: at 96
#: intervals a 4-step path (with its near-buckling points and error bounds) took 28 s of one core and 0.41 GB,
#: at 384 more than 67 s and 1.5 GB without finishing (docs/path.md); a --tol not met there is reported as not
#: met (tolerance_met false), never refined further
MAX_FIXED_INTERVALS = 96
MAX_INTERVALS = MAX_FIXED_INTERVALS
NEAR_BUCKLING_POINTS = 7  # points at δ0, 2δ0, ..., 7δ0 for the δy → 0 limit


def refined_mesh(intervals: int) -> int | None:
    """The adaptive refinement's next mesh: twice the intervals, at most MAX_INTERVALS; None once there."""
    return None if intervals >= MAX_INTERVALS else min(2 * intervals, MAX_INTERVALS)


@dataclass(frozen=True)
class PathPointResult(Result):
    """One equilibrium of the origami: δy, c (with its bound), energy, stability, crease, admissibility."""

    shortening: float
    load_coefficient: float
    load_coefficient_error: float | None
    load: float  # P/(D ω), 1/(length unit)²
    energy: float  # E/(D ω), 1/(length unit)
    stable: bool
    morse_index: int
    iterations: int
    corrector: str
    kind: str  # "step" (k·max/steps) or "near_buckling"
    crease: dict
    admissible: bool | None = None
    admissibility: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LoadPath(PathResult):
    """The traced load–shortening path of one mode, loading and optionally unloading."""

    COLUMNS = ("shortening", "load_coefficient", "load", "energy", "stable")
    BRANCHES = ("points", "unloading")

    mode: str
    arc_angle_deg: float
    nodes: int
    curve: dict
    steps: int
    points: tuple  # loading branch, increasing δy
    unloading: tuple  # unloading branch (empty if not traced)
    bifurcations: tuple
    limit_points: tuple
    critical_load_coefficient: float  # lim δy→0 of c (polynomial extrapolation of the path)
    critical_load_coefficient_error: float | None
    energy_slope_at_zero: float  # dE/dδy at δy → 0, as a load coefficient
    energy_check: dict  # max |ΔE/Δδy − c̄| along the path
    loading_unloading_difference: float | None
    first_inadmissible_step: int | None
    first_inadmissible_shortening: float | None
    first_inadmissible_step_away_from_ends: int | None
    tolerance: float | None
    tolerance_met: bool | None
    max_load_coefficient_error: float | None
    mesh_study: tuple
    solver: SolverInfo
    width: float = 0.0  # strip width W of the finite-width energy (0: the narrow limit)
    energy_model: str = "sadowsky"  # "sadowsky" or "finite_width" (``energy`` in to_dict/JSON)
    #: the inequality rows' active sets along the path, their switches, the least active multiplier and inactive
    #: slack (both ≥ 0: every point a KKT point of the full problem) and the crossing guard's largest part; empty
    #: without inequality rows (symfold.numerics.active_set)
    active_set: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        out = super().to_dict()
        out["energy"] = out.pop("energy_model")
        return out

    @property
    def shortening(self) -> np.ndarray:
        return self.sample("shortening")["shortening"]

    @property
    def load_coefficient(self) -> np.ndarray:
        return self.sample("load_coefficient")["load_coefficient"]


def _scale(crease_nlp) -> float:
    """c = P̃/(π Θ²): the load coefficient of the dimensionless load P̃ = dẼ/dδ̃."""
    return 1.0 / (math.pi * crease_nlp.curve.turning_angle**2)


def parametric_problem(crease_nlp) -> ParametricNLP:
    """The (dimensionless) CreaseNLP as a ParametricNLP in δ̃ = δy/L; loads come out as c."""
    lbg = np.asarray(crease_nlp.lbg, dtype=float).ravel()
    ubg = np.asarray(crease_nlp.ubg, dtype=float).ravel()
    if not np.allclose(lbg, ubg):
        raise SpecError("CreaseNLP.lbg", "the path tracer needs equality constraints only (lbg == ubg)")
    return ParametricNLP(w=crease_nlp.w, parameter=crease_nlp.shortening, energy=crease_nlp.energy,
                         g=crease_nlp.g, lbg=lbg, ubg=ubg, lbw=np.asarray(crease_nlp.lbw, dtype=float),
                         ubw=np.asarray(crease_nlp.ubw, dtype=float), load_scale=_scale(crease_nlp))


def _crease_shape(crease_nlp, w) -> dict:
    decoded = crease_nlp.decode(np.asarray(w))
    keys = ("s", "normal_curvature", "torsion", "generator_cot_beta", "curvature", "curvature_derivative",
            "geodesic_curvature", "crease_xyz", "frame")
    out = {k: np.asarray(decoded[k]) for k in keys}
    out["length"] = float(crease_nlp.mesh.length)
    # the first and last mesh interval, where κn → 0 at the pinned ends and the generator field
    # (cot β = (τ − σα')/(κ sin α), 0/0 at κn = 0) is weakly determined: crossings there are
    # reported separately (admissibility()["admissible_away_from_ends"])
    out["end_zone"] = float(crease_nlp.mesh.widths[0])
    return out


def admissibility(crease: dict, mode: str, curve=180.0, panel_width: float = DEFAULT_PANEL_WIDTH,
                  points_per_generator: int = 4):
    """Fold the flanks on the crease (geometry pipeline) and check the admissible domain.

    ``curve`` is the ReferenceCurve (or an arc angle in degrees: arcs of κg = 1); ``panel_width`` is
    ω κ̄g. Returns (admissible, report, folded). Not admissible: κ < |κg| somewhere, or generators that
    would cross inside a strip (crossing threshold ũ shorter than the generator ū, eq:threshold).
    """
    curve = curve if isinstance(curve, ReferenceCurve) else arc_curve(curve)
    s = np.asarray(crease["s"], dtype=float)
    report = {}
    kappa = np.asarray(crease["curvature"], dtype=float)
    geodesic = np.asarray(crease.get("geodesic_curvature", np.ones_like(kappa)), dtype=float)
    report["min_curvature_excess"] = float(np.min(kappa - np.abs(geodesic)))  # κ − |κg|
    # The crease is the NLP's own: position, Frenet frame, κ, κ' and τ at the collocation stations (the
    # collocation polynomials' values; nothing is re-integrated). The pinned ends of the overlaid mode
    # carry κn = 0, i.e. κ = |κg| exactly, where the fold construction (which needs κ > |κg|, eq:alpha)
    # is singular: the collocation stations lie strictly inside the crease (a margin of about a tenth of
    # a mesh interval at each end).
    report["end_margin"] = float(s[0])
    width = panel_width / curve.mean_geodesic_curvature
    try:
        frame = np.asarray(crease["frame"], dtype=float)
        built = Crease(s=s - s[0], position=np.asarray(crease["crease_xyz"], dtype=float), tangent=frame[:, 0],
                       normal=frame[:, 1], binormal=frame[:, 2], curvature=kappa,
                       curvature_derivative=np.asarray(crease["curvature_derivative"], dtype=float),
                       torsion=np.asarray(crease["torsion"], dtype=float))
        left_interface, right_interface = _interfaces(curve, s[0], s[-1])
        left_outer = curves.Offset(left_interface, width)
        right_outer = curves.Offset(right_interface, -width)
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
                                "min_threshold_over_length": float(np.min(threshold[reach > 0] / reach[reach > 0],
                                                                          initial=np.inf))}
    report["crossing"] = crossing
    report["end_zone"] = end_zone
    report["flanks_intersect"] = _flanks_intersect(folded, mode)
    curvature_ok = report["min_curvature_excess"] >= -1e-9
    ok = curvature_ok and all(v["stations"] == 0 for v in crossing.values()) and not any(
        v for v in report["flanks_intersect"].values() if isinstance(v, bool))
    report["admissible_away_from_ends"] = bool(curvature_ok and all(v["interior_stations"] == 0
                                                                     for v in crossing.values()))
    return bool(ok), report, folded


def _flanks_intersect(folded, mode: str) -> dict:
    """Whether the folded flanks pass through each other or themselves (symfold.geometry.intersection, exact
    segment-triangle tests). The overlaid mode's flanks lie on top of each other by its definition (D_R = D_L):
    they touch over their whole width, so only each flank's self-crossing is tested there."""
    out = {"left_strip_crosses_itself": flanks_intersect(folded.left.vertices),
           "right_strip_crosses_itself": flanks_intersect(folded.right.vertices)}
    if mode == "overlaid":
        out["strips_cross_each_other"] = "not tested: the overlaid flanks coincide (stacked sheets in contact)"
    else:
        out["strips_cross_each_other"] = flanks_intersect(folded.left.vertices, folded.right.vertices)
    return out


def _interfaces(curve, a, b):
    """Left interface (the reference curve) and right interface (its mirror image) on [a, b], from s = 0."""
    if curve.is_arc:  # where the arcs lie in the plane does not matter for the fold
        kg = curve.mean_geodesic_curvature
        return curves.Arc(kg, b - a), curves.Arc(-kg, b - a)
    left = Window(curve.planar, a, b)
    return left, MirrorCurve(left)


def _points(crease_nlp, result: ContinuationResult, kinds, errors, mode, curve, geometry: bool, panel_width,
            geometry_every: int = 1, show_progress: bool = False) -> list:
    """Path points in the curve's units with crease shapes; the fold and its admissible-domain check every
    ``geometry_every`` points, and at every point between the last admissible and the first
    inadmissible checked one (so the first failing step is exact)."""
    raw = list(result.points)
    creases = [_crease_shape(crease_nlp, p.w) for p in raw]
    checks = {}

    def check(k):
        if k not in checks:
            ok, report, _ = admissibility(creases[k], mode, curve, panel_width)
            if crease_nlp.energy_model == "finite_width":
                ok, report = _finite_width_admissibility(crease_nlp, raw[k].w, report)
            checks[k] = (ok, report)
        return checks[k][0]

    if geometry and raw:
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
    L = crease_nlp.length
    to_load = 1.0 / (_scale(crease_nlp) * L**2)
    out = []
    for k, p in enumerate(raw):
        ok, report = checks.get(k, (None, {}))
        out.append(PathPointResult(shortening=p.parameter * L, load_coefficient=p.load,
                                   load_coefficient_error=errors[k], load=p.load * to_load, energy=p.energy / L,
                                   stable=p.stable, morse_index=p.morse_index, iterations=p.iterations,
                                   corrector=p.corrector, kind=kinds[k], crease=creases[k], admissible=ok,
                                   admissibility=report))
    return out


def _finite_width_admissibility(crease_nlp, w, report: dict):
    """A strip width W > 0: the flank's own check in place of the fold's crossing check — Q ≥ 0 and a < 1 at every
    collocation station from the NLP's t and t' (derivations/finite_width.py), as symfold buckle --width checks. The
    fold's β' is a finite difference of κ' and τ, which is ill-conditioned where κn → 0 (the overlaid mode's pinned
    ends: at s κg = 0.17 of the W κg = 1/3 path it gives β' = 57 against the collocation's 0.42); its crossing
    count is kept as ``fold_crossing``. The curvature condition κ ≥ |κg| stays."""
    check = crease_nlp.admissibility(w)
    discriminant, ratio, s = check["far_edge_discriminant"], check["crossing_ratio"], check["s"]
    bad = (discriminant < 0) | (ratio >= 1)
    report = dict(report)
    report["fold_crossing"] = report.pop("crossing", None)
    report["finite_width"] = {"min_far_edge_discriminant": float(np.min(discriminant)),
                              "max_crossing_ratio": float(np.max(ratio)), "stations": int(np.count_nonzero(bad)),
                              "first_station": float(s[bad][0]) if np.any(bad) else None}
    ok = "error" not in report and report["min_curvature_excess"] >= -1e-9 and not np.any(bad)
    report["admissible_away_from_ends"] = bool(ok)
    return bool(ok), report


def extrapolate_to_zero(shortening, values, count: int = 6, degree: int = 2) -> float:
    """Value at δy = 0 of the least-squares polynomial through the first ``count`` points."""
    shortening = np.asarray(shortening)[:count]
    values = np.asarray(values)[:count]
    return float(np.polyval(np.polyfit(shortening, values, min(degree, len(shortening) - 1)), 0.0))


def energy_check(shortening, energy, load_coefficient, normalisation: float = math.pi) -> dict:
    """Compare the finite difference of the energy along the path with the multiplier load
    (ΔE/Δδy/normalisation against the mean c of the step; normalisation π κ̄g², π for κg = 1)."""
    shortening, energy, load = map(np.asarray, (shortening, energy, load_coefficient))
    if shortening.size < 2:
        return {"max_abs_difference": None, "max_rel_difference": None}
    slope = np.diff(energy) / np.diff(shortening) / normalisation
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


def build_continuation(mode: str, arc_angle_deg: float = 180.0, *, collocation: Collocation | None = None, curve=None,
                       width=0.0, **deprecated):
    """The CreaseNLP of ``mode`` (on ``curve``, default the arcs of ``arc_angle_deg``; ``collocation`` default
    DEFAULT_INTERVALS intervals of degree 3) and its Continuation; an ActiveSetContinuation where the NLP has inequality
    rows (the overlaid mode at a strip ``width``)."""
    collocation, _ = strategy.from_keywords("build_continuation", collocation, None, deprecated,
                                            ("nodes", "degree", "scheme"))
    validate.choice(mode, "mode", PATH_MODES)
    crease_nlp = buckling.build_crease_nlp(mode, arc_angle_deg, collocation=collocation.with_defaults(
        intervals=DEFAULT_INTERVALS), curve=curve, width=width)
    options = {"ipopt_options": {"ipopt.mumps_scaling": 0, **MUMPS_ORDER},
               "parameter_weight": crease_nlp.length**2, "state_weight": 0.1}
    if np.any(np.asarray(crease_nlp.lbg) != np.asarray(crease_nlp.ubg)):
        # the finite-width overlaid mode's crossing rows: continued by active sets (symfold.numerics.active_set)
        return crease_nlp, ActiveSetContinuation(
            crease_nlp.w, crease_nlp.shortening, crease_nlp.energy, crease_nlp.g, crease_nlp.lbg, crease_nlp.ubg,
            lbw=np.asarray(crease_nlp.lbw, dtype=float), ubw=np.asarray(crease_nlp.ubw, dtype=float),
            load_scale=_scale(crease_nlp), continuation_options=options)
    # MUMPS unscaled and in AMD order, as for the buckling solves (its default scaling fails on fine meshes;
    # the order is faster); the parameter is δy/L, so its metric weight L² keeps the continuation's steps in
    # δy; the state weight 0.1 keeps the dimensionless state (κ̃n' = L² κn') from making the first steps look
    # like a limit point (|dp/ds| < 0.1)
    return crease_nlp, Continuation(parametric_problem(crease_nlp), **options)


def _advance(continuation, point, target, common, progress=None):
    """Continue from ``point`` to the shortening ``target`` exactly (the step overshoots and is clamped)."""
    current = point
    for _ in range(30):
        gap = target - current.parameter
        stop = (0.0, target) if gap > 0 else (target, np.inf)
        # trace's parameter_step is measured in the metric (weight L² on δ̃): the step in δy
        step = 1.5 * abs(gap) * math.sqrt(continuation._weights[2])
        traced = continuation.trace(current, steps=4, parameter_step=step, parameter_stop=stop, **common)
        current = traced.points[-1]
        if traced.stop_reason == "parameter_bound" and abs(current.parameter - target) <= 1e-12 * max(1.0, target):
            if progress is not None:
                progress(1)
            return current
        if traced.stop_reason not in ("steps", "parameter_bound"):
            break
    raise SolverError(f"continuation could not reach the shortening {target:.6g} (units of the curve length)",
                      status="continuation_stalled", hint="more steps, more nodes, or a smaller max_shortening")


def _trace(crease_nlp, continuation, targets, unload_targets, start_at, corrector, warm_start, bar):
    common = dict(corrector=corrector, warm_start=warm_start, cold_guess=crease_nlp.initial_guess)
    # the first point by the buckling solver (its retries), then the continuation's own solver from there
    first = solve_shortening(crease_nlp, start_at, estimate_error=False).w
    if isinstance(continuation, ActiveSetContinuation):
        def advance(system, point, target):  # (a switch retraces pieces: the bar counts the targets reached)
            return _advance(system, point, target, common)

        points, unloading = [continuation.identify(start_at, first)], []
        try:
            for target in targets:
                points.append(continuation.advance(points[-1], target, advance))
                bar.update(1)
            if unload_targets:
                last = points[-1]
                unloading = [dataclasses.replace(last, point=dataclasses.replace(last.point,
                                                                                 tangent=-last.point.tangent))]
                for target in unload_targets:
                    unloading.append(continuation.advance(unloading[-1], target, advance))
                    bar.update(1)
        except SolverError as error:
            if continuation.stalled_at is None:
                raise
            where = continuation.stalled_at * crease_nlp.length
            unit = crease_nlp.curve.length_unit
            raise SolverError(f"{error.message}, i.e. at the shortening δy = {where:.6g} ({unit})",
                              status=error.status, hint=error.hint) from error
        return points, unloading
    start = continuation.start(start_at, first)
    points = [start]
    for target in targets:
        points.append(_advance(continuation, points[-1], target, common, bar.update))
    unloading = []
    if unload_targets:
        last = points[-1]
        unloading = [dataclasses.replace(last, tangent=-last.tangent)]
        for target in unload_targets:
            unloading.append(_advance(continuation, unloading[-1], target, common, bar.update))
    return points, unloading


def trace_path(mode: str, max_shortening: float | None = None, steps: int = 100, *, arc_angle_deg: float = 180.0,
               collocation: Collocation | None = None, solver: SolverOptions | None = None, curve=None,
               width=0.0, unload: bool = False, start_shortening: float | None = None, warm_start: str = "primal-dual",
               geometry: bool = True, panel_width: float | None = None, geometry_every: int = 1,
               show_progress: bool = False, prepared=None, **deprecated) -> LoadPath:
    """Trace c(δy) of ``mode`` from near buckling to ``max_shortening`` (curve length unit; default a quarter of
    the chord) in exactly ``steps`` steps (and back with ``unload``), each load with an error bound.

    ``collocation.intervals`` None: the mesh doubles from 20 intervals until every point's bound is below
    ``solver.tol`` (default 1e-6, absolute for |c| ≤ 1, relative above); an integer fixes it (degree 3 unless
    given). ``solver.method``: the corrector, "ipopt" (default) or "newton"; ``solver.estimate_error`` False: no
    bounds. The old keywords ``nodes``, ``degree``, ``scheme``, ``tol``, ``estimate_error``, ``corrector`` still
    work for one release (DeprecationWarning). ``curve``: a ReferenceCurve or a
    CURVE.toml path (default: the arcs of ``arc_angle_deg``, units κg = 1). ``panel_width`` (ω κ̄g of the fold
    check) defaults to the strip width W κ̄g of a finite-width energy (``width``), else 1/3.
    """
    collocation, solver = strategy.from_keywords("trace_path", collocation, solver, deprecated,
                                                 ("nodes", "degree", "scheme", "tol", "estimate_error", "corrector"))
    solver.check_unused("trace_path", "solver_tol", "max_iterations", "hessian")
    if collocation.grading:
        raise SpecError("grading", f"trace_path collocates on a uniform mesh (leave grading unset or 0), "
                                   f"got {collocation.grading!r}")
    nodes, tol, estimate_error = collocation.intervals, solver.tol, solver.estimate_error
    corrector = "ipopt" if solver.method is None else solver.method
    nlp_options = {"width": width}
    validate.choice(mode, "mode", PATH_MODES)
    curve = prepared[0].curve if prepared is not None else curve_or_arcs(curve, arc_angle_deg)
    validate.integer(steps, "steps", low=2, high=MAX_STEPS)
    validate.choice(corrector, "method", ("ipopt", "newton"))
    width = nlp_options.get("width") or 0.0  # checked with the NLP (symfold.mechanics.buckling)
    strip = width * curve.mean_geodesic_curvature if isinstance(width, (int, float)) and width > 0 else 0.0
    if panel_width is None:
        panel_width = strip or DEFAULT_PANEL_WIDTH
    validate.number(panel_width, "panel_width", positive=True)
    if strip and abs(panel_width - strip) > 1e-12 * strip:
        raise SpecError("panel_width", f"the fold check's strip is the energy's: with width {nlp_options['width']:g} "
                                       f"it is W κ̄g = {strip:.6g}, got {panel_width:g} (leave --panel-width out)")
    if geometry:
        reach = panel_width / curve.mean_geodesic_curvature * float(np.max(curve.curvature(np.linspace(
            0.0, curve.length, 401))))
        if reach >= 1.0:
            raise SpecError("panel_width", f"a strip {panel_width:g}/κ̄g wide reaches past the centre of curvature "
                                           "of its interface (width × max κg must be below 1): no strip to fold")
    tol = DEFAULT_TOLERANCE if tol is None else validate.tolerance(tol)
    if nodes is not None:
        validate.integer(nodes, "intervals", low=4, high=MAX_FIXED_INTERVALS,
                         what="an integer number of mesh intervals")
    if max_shortening is None:
        max_shortening = 0.25 * curve.chord
    max_shortening = validate.number(max_shortening, "max_shortening", positive=True, unit=f"({curve.length_unit})")
    if max_shortening >= curve.chord:
        raise SpecError("max_shortening", f"must be below the chord of the reference curve, {curve.chord:.6g} "
                        f"{curve.length_unit} (the ends would meet), got {max_shortening!r}")
    begin = time.perf_counter()
    L = curve.length
    step = max_shortening / steps
    start_at = start_shortening if start_shortening is not None else min(0.25 * step, 5e-4 * curve.chord)
    if not (0 < start_at < max_shortening):
        raise SpecError("start_shortening", f"must lie in (0, max_shortening), got {start_at!r}")
    uniform = [k * step for k in range(1, steps + 1)]
    near = [j * start_at for j in range(2, NEAR_BUCKLING_POINTS + 1)]
    targets = sorted(uniform + [d for d in near if min(abs(d - u) for u in uniform) > 1e-9 * max_shortening])
    kinds = ["near_buckling"] + ["step" if any(abs(d - u) <= 1e-9 * max_shortening for u in uniform)
                                 else "near_buckling" for d in targets]
    unload_targets = [d for d in reversed([start_at] + targets[:-1])] if unload else []
    fixed = prepared is not None or nodes is not None
    intervals = prepared[0].unit.intervals if prepared is not None else (nodes or DEFAULT_INTERVALS)
    mesh_study = []
    while True:
        crease_nlp, continuation = prepared if (prepared is not None and not mesh_study) else build_continuation(
            mode, collocation=collocation.replace(intervals=intervals), curve=curve, width=nlp_options["width"])
        total = len(targets) + len(unload_targets)
        bar = progress_bar(total=total, desc=f"path {mode} ({intervals} intervals)", enabled=show_progress)
        try:
            points, unloading = _trace(crease_nlp, continuation, [d / L for d in targets],
                                       [d / L for d in unload_targets], start_at / L, corrector, warm_start, bar)
        finally:
            bar.close()
        points, solver_errors = path_accuracy.polish_path(continuation, points, mode)
        unloading, unload_solver = path_accuracy.polish_path(continuation, unloading, mode)
        active_points = points
        points, unloading = path_points(points), path_points(unloading)
        fine = [p.load for p in points]
        errors = [None] * len(points)
        if estimate_error:
            order = min(scheme_order(crease_nlp.unit.scheme, crease_nlp.unit.degree), ORDER_CAP)
            coarse, coarser = (path_accuracy.coarse_loads(mode, curve, max(2, intervals // k), crease_nlp.unit.degree,
                                                          crease_nlp.unit.scheme, [p.parameter for p in points],
                                                          _scale(crease_nlp), crease_nlp.width) for k in (2, 4))
            errors = path_accuracy.combine(path_accuracy.discretisation_errors(fine, coarse, coarser, order),
                                           solver_errors)
        known = [e for e in errors if e is not None]
        worst = max(known) if known else None
        ok = bool(known) and len(known) == len(errors) and all(
            e <= tol * max(1.0, abs(c)) for e, c in zip(errors, fine))
        mesh_study.append({"intervals": intervals, "max_load_coefficient_error": worst,
                           "load_coefficient_at_max_shortening": fine[-1]})
        if fixed or not estimate_error or ok or refined_mesh(intervals) is None:
            break
        intervals = refined_mesh(intervals)
    active_set = {}
    if isinstance(continuation, ActiveSetContinuation):
        # the crossing rows' bound a ≤ 0.99: each point's load also carries |c(a ≤ 0.99) − c(a ≤ 0.9)| (as
        # symfold buckle --width's does); refining the mesh does not shrink it, so it enters after the refinement
        active_set = continuation.report(active_points)
        if estimate_error:
            guard = path_accuracy.crossing_guard_errors(crease_nlp, points)
            errors = [None if e is None else e + g for e, g in zip(errors, guard)]
            known = [e for e in errors if e is not None]
            worst = max(known) if known else None
            ok = bool(known) and len(known) == len(errors) and all(
                e <= tol * max(1.0, abs(c)) for e, c in zip(errors, fine))
            active_set["max_crossing_guard"] = max(guard)
    unload_errors = []
    for p in unloading:
        match = [e for q, e in zip(points, errors) if abs(q.parameter - p.parameter) <= 1e-12]
        unload_errors.append(match[0] if match else None)
    return _path_result(mode, curve, crease_nlp, continuation, points, unloading, kinds, errors, unload_errors,
                        tol if estimate_error else None, ok if estimate_error else None, worst, mesh_study,
                        geometry, panel_width, geometry_every, show_progress, corrector, warm_start, steps, begin,
                        active_set)


def _path_result(mode, curve, crease_nlp, continuation, points, unloading, kinds, errors, unload_errors, tol, ok,
                 worst, mesh_study, geometry, panel_width, geometry_every, show_progress, corrector, warm_start,
                 steps, begin, active_set=None) -> LoadPath:
    L = curve.length
    special = detect_special_points(points)
    load_pts = _points(crease_nlp, ContinuationResult(tuple(points), (), None), kinds, errors, mode, curve,
                       geometry, panel_width, geometry_every, show_progress)
    unload_pts = (_points(crease_nlp, ContinuationResult(tuple(unloading), (), None), ["step"] * len(unloading),
                          unload_errors, mode, curve, False, panel_width) if unloading else [])
    d = np.array([p.parameter for p in points])  # dimensionless δ̃, Ẽ
    c = np.array([p.load for p in points])
    e = np.array([p.energy for p in points])
    head = slice(0, NEAR_BUCKLING_POINTS)
    critical = extrapolate_to_zero(d, c, count=NEAR_BUCKLING_POINTS, degree=2)
    point_error = max((x for x in errors[head] if x is not None), default=None)
    extrapolation = path_accuracy.extrapolation_error(d, c, NEAR_BUCKLING_POINTS)
    critical_error = None if point_error is None else point_error + extrapolation
    energy_fit = np.polyfit(d[head], e[head], 3)
    scale = _scale(crease_nlp)
    first_bad = next((k for k, p in enumerate(load_pts) if p.admissible is False), None)
    iterations = sum(p.iterations for p in load_pts + unload_pts)
    info = SolverInfo(status="ok", success=True, iterations=iterations, wall_time_s=time.perf_counter() - begin,
                      nodes=int(crease_nlp.unit.intervals),
                      extra={"variables": continuation.n, "constraints": continuation.m,
                             "steps": len(load_pts) - 1 + max(len(unload_pts) - 1, 0), "corrector": corrector,
                             "warm_start": warm_start, **getattr(continuation, "all_counters",
                                                                 continuation.counters)})

    def special_dict(sp):
        out = sp.to_dict()
        out["parameter"] = float(out["parameter"]) * L  # δy in the curve's unit
        return out

    return LoadPath(
        mode=mode, arc_angle_deg=curve.arc_angle_deg, nodes=int(crease_nlp.unit.intervals), curve=curve.describe(),
        steps=int(steps), points=tuple(load_pts), unloading=tuple(unload_pts),
        # the buckled branch leaves the trivial (flat, δy = 0) branch at the critical load: the end
        # point of the path, located by extrapolating c(δy) to δy = 0
        bifurcations=({"kind": "bifurcation_from_trivial_branch", "parameter": 0.0, "load": critical,
                       "method": f"quadratic extrapolation of c(δy) over the first {NEAR_BUCKLING_POINTS} points "
                                 "to δy = 0"},)
        + tuple(special_dict(s) for s in special if s.kind == "bifurcation"),
        limit_points=tuple(special_dict(s) for s in special if s.kind in ("limit_point", "load_limit_point")),
        critical_load_coefficient=critical, critical_load_coefficient_error=critical_error,
        energy_slope_at_zero=float(scale * energy_fit[2]),
        energy_check=energy_check(d, e, c, normalisation=1.0 / scale),
        loading_unloading_difference=_interpolated_difference(load_pts, unload_pts),
        first_inadmissible_step=first_bad,
        first_inadmissible_step_away_from_ends=next(
            (k for k, p in enumerate(load_pts)
             if p.admissible is False and not p.admissibility.get("admissible_away_from_ends", False)), None),
        first_inadmissible_shortening=None if first_bad is None else float(load_pts[first_bad].shortening),
        tolerance=tol, tolerance_met=ok, max_load_coefficient_error=worst, mesh_study=tuple(mesh_study),
        solver=info, width=crease_nlp.width, energy_model=crease_nlp.energy_model, active_set=active_set or {})
