"""Euler buckling of the degenerate curved-crease origami, to a requested accuracy (Section 3.2, eq:eP1, eq:eP2).

The critical load is lim δy→0 dE/dδy of the finite-shortening NLP of :mod:`symfold.mechanics.crease_nlp`
(any reference curve; the paper's two arcs by default). The multiplier of the shortening constraint is
λ = dE/dδy = P + α δy + β δy² + O(δy³): 2λ(δy/2) − λ(δy) = P − β δy²/2, and the same at δy/2, δy/4,
extrapolated once more in δy², gives P to O(δy³). (E/δy is not used: its round-off grows like 1/δy.)

Accuracy. ``critical_load`` returns the load with one error bound, ``load_coefficient_error``, the sum of

* the discretisation error: the grid convergence index of the finest of the last three meshes (meshes
  double from a coarse start until the bound meets ``tol``): 1.25 |c_N − c_{N/2}|/(2^p − 1) when the
  three meshes confirm an order p near the scheme's (capped at ORDER_CAP) with differences of one sign (on a
  sampled curve two successive triples, the smaller order used), else |c_N − c_{N/2}|;
* the shortening extrapolation: the removed δy² term (the remaining error is O(δy³)); δy is reduced
  until it is below 5 % of ``tol``;
* the solver: the multipliers' change in one Newton step on the KKT system at IPOPT's end point,
  propagated to c (the first-order error of IPOPT's stopping tolerance).

If refinement stops improving (differences at the level of the solver part) before ``tol`` is met, the
result says so (``tolerance_met`` false) and reports the floor reached.
Loads: P/(D ω) in the curve's length unit and the coefficient c = P/(π D ω κ̄g²), κ̄g = Θ/L the mean
geodesic curvature (for an arc, the paper's c of P = c π D ω κg²).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from symfold import validate
from symfold.errors import SolverError, SpecError, SymfoldError
from symfold.generated import buckling_extrapolation as generated_extrapolation
from symfold.mechanics import crease_nlp
from symfold.mechanics.borrowed_correction import borrowed_correction
from symfold.mechanics.crease_nlp import (  # noqa: F401  (the public names of the NLP, re-exported)
    FRAME,
    FRENET,
    FRENET_STATE,
    IPOPT_OPTIONS,
    MODES,
    NORMAL_CURVATURE,
    POSITION,
    START,
    STATE,
    STATE_SIZE,
    CreaseNLP,
    ShorteningSolve,
    build_problem,
    solve_shortening,
)
from symfold.mechanics.reference_curve import curve_or_arcs
from symfold.numerics import strategy
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.results import Result, SolverInfo

DEFAULT_TOLERANCE = 1e-6  # on c (absolute for |c| ≤ 1, relative above)
MAX_INTERVALS = crease_nlp.MAX_INTERVALS
#: the first shortening, δy/L, for a semicircle-like curve and tol = 1e-6 (scaled by Θ² for flat curves)
START_SHORTENING = 1e-3
SAFETY_VERIFIED = 1.25
ORDER_CAP = 6  # the highest order of convergence the error estimate trusts (docs/buckling.md)


def reference_chord(arc_angle_deg: float) -> float:
    """Chord 2 sin(θ/2)/κg of the reference arc (κg = 1)."""
    return 2.0 * math.sin(math.radians(arc_angle_deg) / 2.0)


def scheme_order(scheme: str, degree: int) -> int:
    """Order at the mesh points: Gauss–Legendre 2d, Gauss–Radau 2d − 1."""
    return 2 * degree if scheme == "legendre" else 2 * degree - 1


def start_intervals(degree: int) -> int:
    """The coarsest mesh of the adaptive refinement: 2 intervals from degree 3 up, 4 for degree 2, 8 for 1."""
    return {1: 8, 2: 4}.get(int(degree), 2)


@dataclass(frozen=True)
class BucklingResult(Result):
    """Critical load of one mode on one reference curve, its error bound, the crease at buckling, the solve."""

    mode: str
    arc_angle_deg: float  # total turning Θ of the reference curve (the arc angle of an arc)
    load_coefficient: float  # c = P/(π D ω κ̄g²)
    load_coefficient_error: float | None  # the bound on |c − c_exact|
    load: float  # P/(D ω), in 1/(length unit)²
    load_error: float | None
    normalised_load: float  # P L²/(D ω)
    tolerance: float | None
    tolerance_met: bool | None
    error_budget: dict  # discretisation, shortening, solver (in c), and how each was estimated
    mesh_study: tuple  # ({intervals, load_coefficient}, ...) of every mesh solved
    curve: dict
    s: np.ndarray
    normal_curvature: np.ndarray
    torsion: np.ndarray
    generator_cot_beta: np.ndarray
    curvature: np.ndarray
    crease_xyz: np.ndarray
    shortening: float  # δy of the crease shape (curve length unit)
    energy_ratio_coefficient: float
    multiplier_coefficient: float
    solver: SolverInfo
    width: float = 0.0  # strip width W (curve length unit; for arcs a multiple of 1/κg): 0 the narrow limit
    energy: str = "sadowsky"  # the flanks' energy: "sadowsky" (W = 0) or "finite_width"


@dataclass(frozen=True)
class _MeshLoad:
    intervals: int
    coefficient: float  # c from the δy extrapolation
    shortening_bias: float  # in c
    solver_error: float  # in c
    solves: tuple = field(repr=False)  # ShorteningSolve at δ, δ/2, δ/4
    nlp: CreaseNLP = field(repr=False)
    #: βh² + 2γh³ of this mesh's cubic in δ (two shortenings and slopes; else None): what a finer mesh borrows
    correction: float | None = None

    @property
    def first(self) -> ShorteningSolve:
        return self.solves[0]


#: The coarsest mesh (intervals) whose crease starts the next finer mesh's first solve.
TRANSFER_FROM = 8


@dataclass
class ChainStart:
    """What :func:`critical_load` leaves for the next call of the same mode and mesh options on a nearby curve (the
    points of a sweep's chain, :mod:`symfold.sweep.engine`): the meshes it solved, its shortening δ̃ and the
    crease of its first solve on each mesh. Passed as ``chain_start``, the next call starts its refinement at
    the last mesh / 4 (/ 8 on a sampled curve: the meshes its error estimate needs), from that shortening (or the
    default if smaller), and each mesh's first solve from that mesh's crease (rescaled to the shortening,
    extrapolated from the two calls before where both solved the mesh, integrated on the new curve); its finer
    meshes may be solved at one shortening (symfold.mechanics.borrowed_correction). The result then depends on the
    calls before it in the chain, within its error bound."""

    meshes: tuple = ()
    shortening: float | None = None  # δ̃ = δy/L of the last call
    creases: dict = field(default_factory=dict)  # intervals -> (δ̃, w) of the first solve on that mesh
    #: intervals -> (δ̃, w) of the call before the last, where both solved that mesh: with ``creases`` they
    #: extrapolate the next crease (linear in the swept number; 3 IPOPT iterations become 2 on the half ellipses)
    before: dict = field(default_factory=dict)

    def guess(self, nlp: CreaseNLP, shortening: float):
        """The crease of the last call on ``nlp``'s mesh, rescaled to ``shortening``, extrapolated from the call
        before it where that solved the mesh too (None if there is none)."""
        previous = self.creases.get(nlp.unit.intervals)
        if previous is None or not nlp.controls or previous[1].size != nlp.lbw.size:
            return None
        before = self.before.get(nlp.unit.intervals)
        if before is not None and before[1].size == previous[1].size:
            return nlp.extrapolated(previous[1], before[1], math.sqrt(shortening / previous[0]),
                                    math.sqrt(shortening / before[0]))
        return nlp.rescaled(previous[1], math.sqrt(shortening / previous[0]))

    def record(self, loads, relative: float) -> None:
        solved = {x.intervals: (x.first.shortening, x.first.w) for x in loads}
        self.before = {n: self.creases[n] for n in solved if n in self.creases and n in self.meshes}
        self.meshes, self.shortening = tuple(solved), float(relative)
        self.creases.update(solved)


def _load_at_mesh(mode, curve, nodes, degree, scheme, shortening, scale, tolerance, coarser=None,
                  width=0.0, chain_start=None, borrow=None) -> _MeshLoad:
    """The load on one mesh from the multipliers at δ̃, δ̃/2, δ̃/4, extrapolated twice; bias and solver parts.
    ``coarser``: the load on another mesh at the same shortenings, whose crease starts the first solve;
    ``chain_start`` (a ChainStart): the previous call's crease on this mesh starts it instead.

    IPOPT's convergence can hinge on the exact shortening (a 3° arc at degree 9 fails at δ̃ = 1.66667e-5 and
    converges at 1.666e-5 and 1.67e-5): if a solve fails, the three shortenings are moved by a few percent."""
    for attempt, factor in enumerate((1.0, 0.93, 1.07)):
        try:
            return _load_at_shortenings(mode, curve, nodes, degree, scheme, shortening * factor, scale, tolerance,
                                        coarser if attempt == 0 else None, width,
                                        chain_start if attempt == 0 else None, borrow if attempt == 0 else None)
        except SolverError:
            if attempt == 2:
                raise


def _load_at_shortenings(mode, curve, nodes, degree, scheme, shortening, scale, tolerance, coarser=None,
                         width=0.0, chain_start=None, borrow=None) -> _MeshLoad:
    nlp = build_problem(mode, curve, nodes, degree, scheme, width)
    solves = []
    # the first solve starts from the coarser mesh's crease once that has TRANSFER_FROM intervals (2-4 IPOPT
    # iterations instead of 4-10 from the generic guess; the cruder creases of 2 and 4 intervals are worse
    # starts than the generic guess), the next two from the previous one at half the shortening. Not for the
    # circular mode: its generic guess is already exact in shape (2 iterations either way), and a transferred
    # start moved its multiplier by 6e-11, enough to miss tol = 1e-10 (benchmarks/bench_buckling.py)
    first = chain_start.guess(nlp, shortening) if chain_start is not None else None
    if first is None and coarser is not None and coarser.intervals >= TRANSFER_FROM and nlp.controls:
        first = nlp.transferred(coarser.nlp, coarser.first.w)
    # a chain (a sweep) takes the slopes dλ/dδ from the KKT factorisations its error estimate makes anyway and
    # solves at δ and δ/2 only (narrow strips: the finite width's crossing part re-solves all three)
    slopes = chain_start is not None and not width
    for k in range(2 if slopes else 3):
        guess = nlp.rescaled(solves[-1].w, math.sqrt(0.5)) if solves else first
        solve = solve_shortening(nlp, shortening / 2**k, w0=guess, multiplier_tolerance=0.01 * tolerance / scale,
                                 derivative=slopes)
        _check_mode_shape(nlp, solve)
        _check_admissible(nlp, solve)
        solves.append(solve)
        if k == 0 and slopes and borrow is not None and borrow.shortening == shortening \
                and solve.multiplier_derivative is not None:  # a finer mesh at δ alone (borrowed_correction)
            coefficient, bias = borrow.load(shortening, solve.multiplier, solve.multiplier_derivative, scale)
            return _MeshLoad(intervals=int(nodes), coefficient=coefficient, shortening_bias=bias,
                             solver_error=float(scale * _stopping_errors([solve])[0]), solves=(solve,), nlp=nlp)
    if slopes and all(x.multiplier_derivative is not None for x in solves):
        return _hermite_load(nlp, solves, scale)
    if slopes:  # a KKT matrix that did not factorise: the third shortening after all
        solves.append(solve_shortening(nlp, shortening / 4, w0=nlp.rescaled(solves[-1].w, math.sqrt(0.5)),
                                       multiplier_tolerance=0.01 * tolerance / scale))
        _check_mode_shape(nlp, solves[-1])
    # λ = P + αδ + βδ² + O(δ³): 2λ(δ/2) − λ(δ) = P − βδ²/2, and once more in δ²
    lam = [x.multiplier for x in solves]
    first, second = 2.0 * lam[1] - lam[0], 2.0 * lam[2] - lam[1]
    coefficient = scale * (4.0 * second - first) / 3.0
    bias = scale * abs(second - first) / 3.0  # the δ² term removed (the remaining one is O(δ³))
    # the multipliers' stopping errors (a KKT Newton step each) through c = (8λ3 − 6λ2 + λ1)/3
    errors = _stopping_errors(solves)
    solver_error = scale * (8.0 * errors[2] + 6.0 * errors[1] + errors[0]) / 3.0
    return _MeshLoad(intervals=int(nodes), coefficient=float(coefficient), shortening_bias=float(bias),
                     solver_error=float(solver_error), solves=tuple(solves), nlp=nlp)


def _stopping_errors(solves) -> list:
    """Each solve's multiplier stopping error (a KKT Newton step), |λ| itself where that step failed."""
    return [x.multiplier_error if math.isfinite(x.multiplier_error) else abs(x.multiplier) for x in solves]


def _hermite_load(nlp: CreaseNLP, solves, scale: float) -> _MeshLoad:
    """The load from λ and λ' = dλ/dδ at δ and δ/2 (derivations/buckling_extrapolation.py): the cubic through
    them gives P to O(δ⁴); the bias is what the cubic term adds to the quadratic through λ(δ), λ(δ/2), λ'(δ/2)."""
    h = solves[0].shortening
    values = [solves[0].multiplier, solves[0].multiplier_derivative, solves[1].multiplier,
              solves[1].multiplier_derivative]
    load, removed, weights = (np.asarray(v, dtype=float).ravel()
                              for v in generated_extrapolation.hermite_load()(h, *values))
    errors = _stopping_errors(solves)
    solver_error = scale * (abs(weights[0]) * errors[0] + abs(weights[1]) * errors[1])
    correction = float(generated_extrapolation.shortening_correction()(h, *values))
    return _MeshLoad(intervals=nlp.unit.intervals, coefficient=float(scale * load[0]),
                     shortening_bias=float(scale * abs(removed[0])), solver_error=float(solver_error),
                     solves=tuple(solves), nlp=nlp, correction=correction)


def _check_mode_shape(nlp: CreaseNLP, solve: ShorteningSolve):

    """Reject solutions that are not a buckled crease of the requested mode."""
    ratio = solve.energy / solve.shortening
    # E = Pδy + O(δy²) and λ = P + O(δy): a physical branch has E/δy ≈ λ > 0; a spurious zero-energy
    # mode of the discretisation (κn vanishing at every quadrature point) has neither
    if not (ratio > 0 and abs(solve.multiplier - ratio) <= 0.05 * ratio):
        raise SolverError(f"the {nlp.mode} solve converged to a non-physical state (E/δy = {ratio:.3g}, "
                          f"multiplier {solve.multiplier:.3g}, units of the curve length)", status="invalid_mode_shape",
                          hint="the Gauss-Legendre scheme (Radau quadrature misses the end value of the "
                               "normal curvature), more nodes, or a smaller shortening")
    kn, torsion = nlp.mode_fields(solve.w)  # dimensionless: the ratios below are those of the decoded fields
    amplitude = float(np.max(np.abs(kn)))
    if not np.all(np.isfinite(kn)) or amplitude <= 0:
        raise SolverError(f"the {nlp.mode} solve returned no buckled crease", status="invalid_mode_shape",
                          hint="a smaller shortening or more nodes")
    if nlp.mode == "overlaid" and float(np.max(np.abs(torsion))) < 1e-3 * amplitude:
        raise SolverError("the overlaid solve converged to a torsion-free (planar) crease", status="invalid_mode_shape",
                          hint="another initial guess or more nodes")
    if nlp.mode == "circular" and float(np.ptp(kn)) > 1e-8 * amplitude:
        raise SolverError("the circular solve has a non-constant normal curvature", status="invalid_mode_shape")


#: the looser crossing bound a ≤ CROSSING_CHECK against which the finite-width overlaid load's dependence on the
#: NLP's bound a ≤ CROSSING_GUARD is measured (docs/buckling.md, "Finite width")
CROSSING_CHECK = 0.9


def _crossing_guard_part(head: _MeshLoad, scale: float) -> float:
    """The part of the bound from the crossing rows (the finite-width overlaid mode): its load is an infimum
    approached as the end rulings converge onto the far edge (a → 1), so the bound adds |c(a ≤ 0.99) − c(a ≤ 0.9)|
    on the finest mesh (the measured approach shrinks: 1.1e-3, 4.7e-4, 1.6e-4 from a ≤ 0.5, 0.7, 0.9 to 0.99 at
    W κg = 1/3); 0 when the rows are inactive or absent."""
    nlp = head.nlp
    rows = nlp.transcription["inequalities"] if nlp.transcription else ()
    if not rows:
        return 0.0
    start, count, _, _ = rows[0]
    upper = nlp.ubg.copy()
    upper[start:start + count] = CROSSING_CHECK
    looser = dataclasses.replace(nlp, ubg=upper)
    lam = []
    for solve in head.solves:
        lam.append(solve_shortening(looser, solve.shortening, w0=solve.w, estimate_error=False).multiplier)
    first, second = 2.0 * lam[1] - lam[0], 2.0 * lam[2] - lam[1]
    return float(abs(scale * (4.0 * second - first) / 3.0 - head.coefficient))


def _check_admissible(nlp: CreaseNLP, solve: ShorteningSolve):
    """A finite width the flank cannot carry is refused naming the station: its ruling misses the far edge
    (Q < 0) or meets its neighbours inside the flank (a ≥ 1) (derivations/finite_width.py, eq:threshold); also
    within the guards where the NLP's density is continued rather than exact (Q < 0.01, a > 0.9)."""
    check = nlp.admissibility(solve.w)
    if not check:
        return
    guards = crease_nlp.generated_width
    slack = 1e-6  # the overlaid mode's inequality rows hold the guards to IPOPT's constraint tolerance
    low_discriminant = check["far_edge_discriminant"] < guards.DISCRIMINANT_GUARD - slack
    for name, bad, what in (("far_edge_discriminant", low_discriminant,
                             "the ruling (nearly) misses the far edge"),
                            ("crossing_ratio", check["crossing_ratio"] > guards.CROSSING_GUARD + slack,
                             "neighbouring rulings (nearly) meet inside the flank")):
        if np.any(bad):
            index = int(np.flatnonzero(bad)[0])
            raise SpecError("width", f"{nlp.width:g} is more than the {nlp.mode} flank can carry: at the station "
                                     f"s = {check['s'][index]:.6g} {what} ({name} = {check[name][index]:.4g})")


def _discretisation(loads, order, target=-1, confirm=1):
    """Grid convergence index of ``loads[target]`` from the meshes of a doubling sequence (sorted by
    intervals): Fs |c_N − c_M|/((N/M)^p − 1) for the finest (target −1); for the coarsest (target 0) its
    distance to the finest plus the finest's bound (no assumption on how the coarse mesh converges).
    ``confirm``: how many successive mesh triples must each show the asymptotic range (2 for a sampled curve)."""
    if len(loads) < 2:
        return None, {"method": "not estimated (one mesh)"}
    if target == 0:
        finest, info = _discretisation(loads, order, -1, confirm)
        distance = abs(loads[0].coefficient - loads[-1].coefficient)
        info.update({"mesh": loads[0].intervals, "distance_to_finest": distance,
                     "method": "|c_N − c_4N| + the grid convergence index of c_4N"})
        return distance + finest, info
    fine, coarse = loads[-1], loads[-2]
    ratio = fine.intervals / coarse.intervals
    difference = abs(fine.coefficient - coarse.coefficient)
    info = {"difference": difference, "ratio": ratio, "scheme_order": order}
    # the order is at most ORDER_CAP: the overlaid mode converges at only 7-9 for degrees 4-6, not 2d (its
    # generator field is weakly determined at the pinned ends). Roache's Fs = 1.25 needs the observed order to
    # confirm the asymptotic range: successive differences of one sign (the leading error term dominates) and
    # an order within [p/2, 3p/2]; otherwise the difference itself is the estimate (as for order 1).
    # Convergence can be non-monotone before the asymptotic range (a 2:1 ellipse, overlaid: c_16 − c_32 =
    # 3.8e-7 while c_32 is 5.3e-8 from the converged value; the 1.25 ellipse, symmetric: c_4 − c_2 < 0 < c_8 − c_4
    # gave an order 6.6 and a bar 5e-7 under an error 3.4e-6)
    capped = min(order, ORDER_CAP)
    orders = _observed_orders(loads, ratio, confirm)
    info["observed_order"] = orders[-1] if orders else None
    verified = len(orders) == confirm and all(0.5 * capped <= x <= 1.5 * capped for x in orders)
    if verified:
        # a sampled curve's spline limits the solution's smoothness: its observed order falls with refinement
        # (ellipse 1.625, overlaid: 7.5 from 4, 8, 16 and 3.9 from 8, 16, 32), so the smallest one confirmed is used
        used, safety = min(capped, *orders), SAFETY_VERIFIED
    else:
        used, safety = 1.0, 1.0
    info["order_verified"] = verified
    growth = ratio**used
    info.update({"order_used": used, "safety_factor": safety, "mesh": fine.intervals,
                 "method": "grid convergence index Fs |c_N − c_M|/((N/M)^p − 1)"})
    return safety * difference / (growth - 1.0), info


def _observed_orders(loads, ratio, count) -> list:
    """The observed orders log(|d_k|/|d_k+1|)/log(ratio) of the last ``count`` triples of a doubling sequence,
    d_k = c_k+1 − c_k; shorter (empty) where a triple is missing, its differences change sign or are at the
    level of the solver's noise (no order can be read there)."""
    orders = []
    for end in range(len(loads), len(loads) - count, -1):
        three = loads[end - 3:end] if end >= 3 else []
        if len(three) < 3 or three[0].intervals * ratio != three[1].intervals \
                or three[1].intervals * ratio != three[2].intervals:
            break
        first = three[1].coefficient - three[0].coefficient
        second = three[2].coefficient - three[1].coefficient
        noise = max(x.solver_error for x in three)
        if second == 0 or first * second < 0 or abs(first) <= 10.0 * noise:
            break
        orders.insert(0, math.log(abs(first) / abs(second)) / math.log(ratio))
    return orders


def _tune_shortening(loads, relative, solve_at, absolute_tol, curve_chord, rounds=4):
    """Choose δ̃ on the first mesh: the removed δ² term (≈ β δ²) at most 5% of tol; ``loads[-1]`` is replaced."""
    for _ in range(rounds):
        head = loads[-1]
        allowed = absolute_tol(head.coefficient)
        if head.shortening_bias <= 0.1 * allowed or relative <= 1e-7 * curve_chord:
            break
        target = max(relative * min(0.5, math.sqrt(0.05 * allowed / head.shortening_bias)), 1e-7 * curve_chord)
        trial = solve_at(target)
        if trial.shortening_bias >= head.shortening_bias:
            break
        relative, loads[-1] = target, trial
    return relative


def validate_width(width, curve) -> float:
    """W ≥ 0 in the curve's length unit; refused (naming the station) where W κg ≥ 1: the flank would reach the
    centre of curvature, where its rulings meet (the flat-state crossing ratio a = W κg)."""
    width = validate.number(width, "width", low=0.0, unit="(curve length unit)")
    if width > 0.0:
        stations = np.linspace(0.0, curve.length, 401)
        kg, _ = curve.dimensionless(stations / curve.length)
        reach = width / curve.length * np.abs(np.asarray(kg))
        if np.max(reach) >= 1.0:
            index = int(np.argmax(reach))
            raise SpecError("width", f"{width:g} reaches the centre of curvature at the station s = "
                                     f"{stations[index]:.6g} (W κg = {reach[index]:.4g} ≥ 1: the rulings meet there)")
    return float(width)


def critical_load(mode="overlaid", arc_angle_deg=180.0, *, collocation: Collocation | None = None,
                  solver: SolverOptions | None = None, shortening=None, curve=None, width=0.0, chain_start=None,
                  **deprecated) -> BucklingResult:
    """Critical load of ``mode`` (eq:eP1, eq:eP2) with an error bound, on ``curve`` (a ReferenceCurve or a
    CURVE.toml path; default: two arcs of arc angle ``arc_angle_deg``, units κg = 1).

    ``collocation`` (:class:`~symfold.numerics.strategy.Collocation`; default degree 3, Gauss–Legendre, uniform):
    ``intervals`` None: meshes double from a coarse start until the bound on c is below ``solver.tol`` (default
    1e-6, absolute for |c| ≤ 1, relative above); an integer fixes the mesh (its error estimated from
    the halved mesh when ``solver.estimate_error``). The old keywords ``nodes``, ``degree``, ``scheme``, ``tol``,
    ``estimate_error`` still work for one release (DeprecationWarning). ``shortening`` δy (curve length unit) fixes the
    shortening; by default it is chosen so that its extrapolation error is below tol/10. ``width`` W > 0 (curve
    length unit; for the default arcs a multiple of the radius 1/κg) solves the finite-width energy of flanks of
    that width instead of the narrow (Sadowsky) limit; c is then P/(π D W κ̄g²). ``chain_start`` (a
    :class:`ChainStart`, updated in place): start from the previous call of a chain (a sweep's reuse).
    """
    collocation, solver = strategy.from_keywords("critical_load", collocation, solver, deprecated, LEGACY_KEYWORDS)
    nodes, degree, scheme, tol, estimate_error = crease_strategy("critical_load", collocation, solver)
    validate.choice(mode, "mode", MODES)
    curve = curve_or_arcs(curve, arc_angle_deg)
    width = validate_width(width, curve)
    finest = crease_nlp.max_intervals(int(degree))
    tol = DEFAULT_TOLERANCE if tol is None else validate.tolerance(tol)
    if mode == "circular" and not curve.is_arc:
        raise SpecError("mode", "the circular mode (κn constant) exists only on a circular arc")
    if mode == "overlaid" and scheme == "radau":
        raise SpecError("scheme", "Gauss-Radau collocation cannot represent the overlaid mode: its quadrature never "
                                  "sees the normal curvature at s = 0, and IPOPT finds a spurious zero-energy state "
                                  "(use legendre)")
    scale = 1.0 / (math.pi * curve.turning_angle**2)  # c = scale · P̃, P̃ = dẼ/dδ̃ (dimensionless load)
    order = scheme_order(scheme, int(degree))
    confirm = 2 if curve.kind == "sampled" else 1  # mesh triples that must confirm the order (_discretisation)
    start = time.perf_counter()
    fixed_shortening = shortening is not None
    if fixed_shortening:
        shortening = validate.number(shortening, "shortening", positive=True, unit="(curve length unit)")
        if shortening > 0.05 * curve.chord:
            raise SpecError("shortening", f"must be at most 5% of the chord {curve.chord:.6g}, got {shortening:g}")
        relative = shortening / curve.length
    else:
        relative = START_SHORTENING * min(1.0, curve.turning_angle / math.pi, curve.chord / curve.length) \
            * min(1.0, (tol / 1e-6) ** 0.25)
    first_nodes = int(nodes) if nodes is not None else start_intervals(int(degree))
    if chain_start is not None and chain_start.meshes and nodes is None and not fixed_shortening:
        # the previous call's last mesh / 4 (/ 8 on a sampled curve: the meshes its order check needs, in the
        # doubling sequence) and its shortening
        while 2 ** (confirm + 1) * first_nodes <= chain_start.meshes[-1] // 2 and first_nodes < 32:
            first_nodes *= 2
        relative = min(relative, chain_start.shortening)

    def load_at_mesh(*args, borrow=None):
        return _load_at_mesh(*args, width=width, chain_start=chain_start, borrow=borrow)

    def absolute_tol(c):
        return tol * max(1.0, abs(c))

    if nodes is None:  # a start mesh too coarse to hold the mode (e.g. 2 intervals) is skipped
        while True:
            try:
                loads = [load_at_mesh(mode, curve, first_nodes, degree, scheme, relative, scale, tol)]
                break
            except SolverError:
                if 4 * first_nodes > finest or first_nodes >= 32:
                    raise
                first_nodes *= 2
    else:
        loads = [load_at_mesh(mode, curve, first_nodes, degree, scheme, relative, scale, tol)]
    if not fixed_shortening:
        relative = _tune_shortening(loads, relative, lambda d: load_at_mesh(mode, curve, first_nodes, degree, scheme,
                                                                             d, scale, tol), absolute_tol,
                                    curve.chord / curve.length)
    floor, target = None, -1
    if nodes is not None:
        if estimate_error and first_nodes >= 16:  # the two coarser meshes N/2, N/4
            coarse = [load_at_mesh(mode, curve, n, degree, scheme, relative, scale, tol)
                      for n in (first_nodes // 4, first_nodes // 2)]
            loads = coarse + loads
        elif estimate_error:  # N < 16: N/4 would be below 4 intervals, far from asymptotic; 2N and 4N instead
            for n in (2 * first_nodes, 4 * first_nodes):
                loads.append(load_at_mesh(mode, curve, n, degree, scheme, relative, scale, tol, loads[-1]))
            target = 0
    else:
        while True:
            if len(loads) >= 2:
                estimate, _ = _discretisation(loads, order, confirm=confirm)
                head = loads[-1]
                total = estimate + head.shortening_bias + head.solver_error
                if total <= absolute_tol(head.coefficient):
                    break
                if len(loads) >= 3:
                    noise = max(head.solver_error, loads[-2].solver_error)
                    difference = abs(head.coefficient - loads[-2].coefficient)
                    previous = abs(loads[-2].coefficient - loads[-3].coefficient)
                    stalled = difference >= 0.7 * previous and difference <= 1e-7 * max(1.0, abs(head.coefficient))
                    if difference <= 10.0 * noise or stalled:
                        floor = difference + head.solver_error  # refinement no longer pays: round-off
                        break
            if 2 * loads[-1].intervals > finest:
                break
            borrow = borrowed_correction(loads, scale, absolute_tol(loads[-1].coefficient))
            loads.append(load_at_mesh(mode, curve, 2 * loads[-1].intervals, degree, scheme, relative, scale, tol,
                                       loads[-1], borrow=borrow))
    head = loads[target]
    estimated = nodes is None or estimate_error
    discretisation, disc_info = _discretisation(loads, order, target, confirm) if estimated else \
        (None, {"method": "not estimated (estimate_error=False)"})
    if floor is not None and discretisation is not None:
        discretisation = max(discretisation, abs(head.coefficient - loads[-2].coefficient))
        disc_info["round_off_floor"] = floor
    if chain_start is not None:
        chain_start.record(loads, relative)
    crossing = _crossing_guard_part(head, scale)

    bound = None if discretisation is None else discretisation + head.shortening_bias + head.solver_error + crossing
    met = None if bound is None else bool(bound <= absolute_tol(head.coefficient))
    budget = {"discretisation": discretisation, "shortening": head.shortening_bias, "solver": head.solver_error,
              "discretisation_estimate": disc_info, "shortening_relative_to_length": relative,
              "round_off_floor": floor, "crossing_guard": crossing,
              "single_shortening_meshes": [x.intervals for x in loads if len(x.solves) == 1]}
    return _result(mode, curve, head, loads, bound, tol, met, budget, scale, time.perf_counter() - start)


#: the loose keywords critical_load took before the strategy objects (deprecated aliases, symfold.numerics.strategy)
LEGACY_KEYWORDS = ("nodes", "degree", "scheme", "estimate_error", "tol")


def crease_strategy(function: str, collocation: Collocation, solver: SolverOptions) -> tuple:
    """(intervals, degree, scheme, tol, estimate_error) of the crease NLP's collocation and solver options, checked:
    degree 3 unless given, a uniform mesh (no grading), IPOPT, its stopping tolerance and limits its own."""
    solver.check_unused(function, "solver_tol", "max_iterations", "hessian")
    if solver.method is not None:
        validate.choice(solver.method, "method", ("ipopt",))
    if collocation.grading:
        raise SpecError("grading", f"{function} collocates on a uniform mesh (leave grading unset or 0), "
                                   f"got {collocation.grading!r}")
    degree = 3 if collocation.degree is None else collocation.degree
    intervals = collocation.intervals
    if intervals is not None:
        crease_nlp.validate_intervals(intervals, degree, field="intervals")
    return intervals, degree, collocation.scheme, solver.tol, solver.estimate_error


def _result(mode, curve, head, loads, bound, tol, met, budget, scale, wall) -> BucklingResult:
    nlp, first = head.nlp, head.first
    decoded = nlp.decode(first.w)
    L = curve.length
    to_load = 1.0 / (scale * L**2)  # P/(D ω) = P̃/L² = c/(scale L²)
    iterations = sum(solve.iterations for x in loads for solve in x.solves)
    extra = {"degree": nlp.unit.degree, "scheme": nlp.unit.scheme, "mesh_intervals": head.intervals,
             "meshes": [x.intervals for x in loads],
             "attempts": sum(solve.attempts for x in loads for solve in x.solves),
             "constraint_violation": max(solve.constraint_violation for solve in head.solves),
             "dual_infeasibility": max(solve.dual_infeasibility for solve in head.solves),
             "discretisation_error_estimate": budget["discretisation"],
             "shortening_bias_estimate": head.shortening_bias}
    info = SolverInfo(status=first.status, success=True, iterations=iterations, wall_time_s=wall,
                      nodes=head.intervals, extra=extra)
    return BucklingResult(
        mode=mode, arc_angle_deg=curve.arc_angle_deg, load_coefficient=head.coefficient,
        load_coefficient_error=bound, load=head.coefficient * to_load,
        load_error=None if bound is None else bound * to_load, normalised_load=head.coefficient / scale,
        tolerance=tol, tolerance_met=met, error_budget=budget,
        mesh_study=tuple({"intervals": x.intervals, "load_coefficient": x.coefficient} for x in loads),
        curve=curve.describe(), s=decoded["s"], normal_curvature=decoded["normal_curvature"],
        torsion=decoded["torsion"], generator_cot_beta=decoded["generator_cot_beta"], curvature=decoded["curvature"],
        crease_xyz=decoded["crease_xyz"], shortening=first.shortening * L,
        energy_ratio_coefficient=scale * first.energy / first.shortening,
        multiplier_coefficient=scale * first.multiplier, solver=info, width=nlp.width, energy=nlp.energy_model)


def build_crease_nlp(mode, arc_angle_deg=180.0, *, collocation: Collocation | None = None, curve=None, width=0.0,
                     **deprecated) -> CreaseNLP:
    """The finite-shortening NLP of ``mode`` on ``curve`` (default: the arcs of ``arc_angle_deg``), for continuation,
    on ``collocation`` (default 12 intervals of degree 3); ``width`` W > 0 the finite-width energy."""
    collocation, _ = strategy.from_keywords("build_crease_nlp", collocation, None, deprecated,
                                            ("nodes", "degree", "scheme"))
    nodes, degree, scheme, _, _ = crease_strategy("build_crease_nlp", collocation.with_defaults(intervals=12),
                                                  SolverOptions())
    curve = curve_or_arcs(curve, arc_angle_deg)
    return build_problem(mode, curve, nodes, degree, scheme, validate_width(width, curve))


def critical_loads(modes, arc_angle_deg: float = 180.0, *, collocation: Collocation | None = None, curve=None,
                   **deprecated) -> dict:
    """{mode: c} of :func:`critical_load` for several modes, leaving out any mode whose solve fails
    (for marks on a plot, where one failed mode must not sink the figure)."""
    collocation, _ = strategy.from_keywords("critical_loads", collocation, None, deprecated, ("nodes",))
    out = {}
    for mode in modes:
        try:
            out[mode] = float(critical_load(mode, arc_angle_deg, collocation=collocation, curve=curve).load_coefficient)
        except SymfoldError:
            continue
    return out
