"""Solve the bistrip BVP (eq:bvp) at one load: the strategy as one sequence.

1. **Direct**: collocation of the regular state (``symfold.bistrip.formulation``) from the initial guess,
   by IPOPT, Newton or fatrop (``symfold.bistrip.transcription.solve_problem``);
2. **continuation from zero** when the direct solve fails (``continuation="auto"``) or always
   (``"always"``): the load factor walked from the unloaded state (``symfold.bistrip.reach``), ending, when
   it does not arrive, with the reason on every route tried (a limit point, the fold closing, the rigid
   model's moment singularity at a flat crossing, a corrector failure);
3. **the second route** (the paper's ends, ``continuation`` not "never"): when steps 1–2 and 4 give no
   solution within the tolerance, the straight load line from the paper's mode 2 (``reach.reach_from_anchor``),
   then step 4 from that solution; tried last, so a load solved by steps 1–2 keeps its answer;
4. **accuracy**: the mesh doubled until the field-error bound meets the tolerance, or the bound of a
   fixed mesh reported (``symfold.bistrip.accuracy``); each finer mesh starts from the coarser solution.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from symfold import validate
from symfold.bistrip import accuracy
from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import BistripParameters, BistripResult
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.reach import PHYSICAL_REASONS, Unreachable, reach_from_anchor, solve_by_continuation
from symfold.bistrip.transcription import CONTINUATION, solve_options, solve_problem
from symfold.errors import SolverError
from symfold.numerics import strategy
from symfold.numerics.strategy import Collocation, SolverOptions


def solve_bistrip(applied_force=None, torsion_ends: str = "same", parameters: BistripParameters | None = None, *,
                  ends: str = "paper", load: float | None = None, shortening: float | None = None,
                  collocation: Collocation | None = None, solver: SolverOptions | None = None,
                  initial_guess: InitialGuess | np.ndarray | None = None, continuation: str = "auto",
                  build_strips: bool = True, objective_weight: float = 0.0, **deprecated) -> BistripResult:
    """Solve the bistrip BVP (eq:bvp) by collocation.

    The problem: ``applied_force`` N0 with ``torsion_ends``, ``parameters``, ``ends``, ``load``, ``shortening``
    (checked by ``BistripProblem.build``), or a ready :class:`BistripProblem` as the first argument, the same
    object ``trace_bistrip_path`` and ``bistrip_branches`` take.
    ``ends``: "paper" (eq:bvp: N(0) = ``applied_force`` N0 in the crease frame, τa = ±τb by
    ``torsion_ends``), "pinned" (ball joints: zero resultant moment at both ends, free fold angle, the
    force along the chord) or "clamped" (both end frames held at the unloaded state's); pinned and
    clamped ends take a compressive ``load`` P or an end ``shortening`` d (``symfold.bistrip.ends``).
    ``collocation`` (:class:`~symfold.numerics.strategy.Collocation`; default degree 5, Gauss–Legendre) and
    ``solver`` (:class:`~symfold.numerics.strategy.SolverOptions`): the old keywords ``nodes``, ``degree``,
    ``scheme``, ``grading``, ``method``, ``tol``, ``solver_tol``, ``max_iterations``, ``hessian``, ``field_error``
    still work for one release (DeprecationWarning naming the new spelling).
    ``solver.tol``: the accuracy wanted for κ(s) and τ(s) in the max-norm, ``accuracy.DEFAULT_TOL`` (1e-6) unless
    given. With ``collocation.intervals`` unset the mesh is doubled from ``accuracy.START_INTERVALS`` (8) intervals
    until the field-error bound meets it (``symfold.bistrip.accuracy``); with ``tol`` given too the doubling starts
    from ``intervals``; with ``intervals`` alone the mesh is fixed and ``report["accuracy"]`` says whether its bound
    meets the tolerance. A tolerance not met (a fixed mesh, the mesh limit, the round-off floor) is
    reported there with the reason (``met`` False), never silently. ``solver.estimate_error=False`` skips the
    estimate: one solve on ``intervals`` (default 40) intervals, no accuracy claimed.
    ``solver.method``: "ipopt" (default: the collocation equations of the regular state as an NLP with a zero
    objective, no bounds), "newton" (damped Newton on the same square system),
    "auto" (IPOPT, then Newton from the same guess if IPOPT does not converge), "fatrop" (CasADi's
    structure-exploiting interior-point solver on the same equations in stage order,
    ``symfold.bistrip.backends.fatrop``). All stop at max|collocation residual| ≤ ``solver.solver_tol`` (default 1e-10;
    IPOPT, fatrop: their tol) within ``solver.max_iterations`` (default 300). ``solver.hessian``: "zero"
    (default, ``backends.ipopt.zero_hessian``) or "exact" (CasADi's exact Lagrangian Hessian; always used with
    ``objective_weight`` > 0).
    ``collocation.grading`` ∈ [0, 1) clusters the mesh points towards both ends (``Mesh.grading``); unset,
    ``accuracy.DEFAULT_GRADING`` (0.5) for a mesh chosen for the tolerance, 0 (uniform) for given ``intervals``.
    ``continuation``: "auto" (when the direct solve from the initial guess fails, continue in the load from
    zero, ``symfold.bistrip.reach``; for the paper's ends then, if still no solution within the tolerance, the
    load line from mode 2, ``reach.reach_from_anchor``), "never" or "always" (skip the direct solve).
    """
    collocation, solver = strategy.from_keywords("solve_bistrip", collocation, solver, deprecated, LEGACY_KEYWORDS)
    nodes, degree, scheme, grading = collocation.intervals, collocation.degree or 5, collocation.scheme, \
        collocation.grading
    method, tol, field_error = solver.method or "ipopt", solver.tol, solver.estimate_error
    solver_tol = 1e-10 if solver.solver_tol is None else solver.solver_tol
    max_iterations = 300 if solver.max_iterations is None else solver.max_iterations
    hessian = solver.hessian or "zero"
    if nodes is not None:
        validate.integer(nodes, "intervals", low=4, high=accuracy.MAX_INTERVALS)
    problem = applied_force if isinstance(applied_force, BistripProblem) else BistripProblem.build(
        applied_force, torsion_ends, parameters, ends, load, shortening)
    adaptive = field_error and (nodes is None or tol is not None)
    if grading is None:
        grading = accuracy.DEFAULT_GRADING if nodes is None else 0.0
    tol = accuracy.DEFAULT_TOL if tol is None else validate.number(tol, "tol", positive=True)
    solver_tol = min(solver_tol, max(1e-12, 1e-2 * tol))
    adaptive_start = accuracy.START_INTERVALS if nodes is None else nodes
    options = solve_options(accuracy.UNCHECKED_INTERVALS if nodes is None else nodes, degree, scheme, method,
                            hessian, solver_tol, max_iterations, objective_weight, grading)
    validate.choice(continuation, "continuation", CONTINUATION)

    # no iteration cap below max_iterations on the direct attempt: the seeded random set's kept direct solves take
    # up to 163 IPOPT iterations (load 23; 150 load 26), above load 0's wasted 143 (docs/bistrip.md)
    def direct(problem, options, guess, strips=False, light=False):  # steps 1 and 2 on one mesh
        if continuation == "always":
            return solve_by_continuation(problem, build_strips=strips, **options)
        try:
            return solve_problem(problem, initial_guess=guess, build_strips=strips, light=light, **options)
        except SolverError as failure:
            if continuation == "never":
                raise
            return solve_by_continuation(problem, build_strips=strips,
                                         direct_attempts=getattr(failure, "attempts", ()), **options)

    # step 4: the mesh for the tolerance (each mesh by steps 1 and 2), or the bound of the given mesh
    if adaptive:
        validate.integer(adaptive_start, "intervals", low=4, high=accuracy.MAX_INTERVALS)
        try:
            result = accuracy.solve_to_tolerance(problem, tol, options, initial_guess, build_strips, adaptive_start,
                                                 direct)
        except SolverError as failure:
            if problem.ends != "paper" or continuation == "never":
                raise
            return _second_route(problem, tol, options, build_strips, failure)
        if result.report.get("accuracy", {}).get("met", True) or problem.ends != "paper" or continuation == "never":
            return result
        try:
            return _second_route(problem, tol, options, build_strips, None)
        except SolverError:
            return result  # the first route's result, its unmet tolerance reported
    result = direct(problem, options, initial_guess, build_strips)
    return accuracy.with_field_error(result, options, build_strips, tol) if field_error else result


#: the loose keywords solve_bistrip took before the strategy objects (deprecated aliases, symfold.numerics.strategy)
LEGACY_KEYWORDS = ("nodes", "degree", "scheme", "grading", "method", "tol", "solver_tol", "max_iterations", "hessian",
                   "field_error")


def _second_route(problem, tol, options, build_strips, failure):
    """Step 3: from the paper's mode 2 along the load line, then the mesh for the tolerance from that solution.

    Returns a result meeting ``tol``; otherwise raises ``failure`` (the first route's error) with the second
    route's outcome appended, or, without a first failure, the second route's own error.
    """
    def newton_only(problem, options, guess, strips=False, light=False):
        return solve_problem(problem, initial_guess=guess, build_strips=strips, light=light, **options)

    try:
        anchored = reach_from_anchor(problem, degree=options["degree"], scheme=options["scheme"],
                                     solver_options=options)
        result = accuracy.solve_to_tolerance(problem, tol, options, anchored, build_strips, anchored.solver.nodes,
                                             newton_only, give_up_early=True)
        if not result.report.get("accuracy", {}).get("met", True):
            raise SolverError(f"the second route's solution does not meet the tolerance: "
                              f"{result.field_error_detail.get('note', '')}", status="not_mesh_converged")
    except SolverError as second:
        if failure is None:
            raise
        raise _with_second_route(failure, second) from None
    route = {"route": "from_mode_2", "first_route": None if failure is None else
             {"status": failure.status, "message": str(failure)[:300]}, "second_route": anchored.solver.extra}
    return dataclasses.replace(result, solver=dataclasses.replace(
        result.solver, extra={**result.solver.extra, **route}))


def _with_second_route(failure, second):
    message = f"{getattr(failure, 'message', failure)} | second route (from the paper's mode 2): " \
              f"{getattr(second, 'message', second)}"
    # the reason is the first route's when it is a physical one, else the second route's when that is
    status = failure.status if failure.status in PHYSICAL_REASONS or second.status not in PHYSICAL_REASONS \
        else second.status
    if isinstance(failure, Unreachable):
        return Unreachable(message, status, failure.legs)
    return SolverError(message, status=status, hint=failure.hint)
