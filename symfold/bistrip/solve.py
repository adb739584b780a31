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


def solve_bistrip(applied_force=None, torsion_ends: str = "same", parameters: BistripParameters | None = None,
                  nodes: int | None = None, degree: int = 5, scheme: str = "legendre",
                  initial_guess: InitialGuess | np.ndarray | None = None, objective_weight: float = 0.0,
                  build_strips: bool = True, max_iterations: int = 300, method: str = "ipopt",
                  tol: float | None = None, hessian: str = "zero", grading: float | None = None, ends: str = "paper",
                  load: float | None = None, shortening: float | None = None,
                  continuation: str = "auto", solver_tol: float = 1e-10, field_error: bool = True) -> BistripResult:
    """Solve the bistrip BVP (eq:bvp) by collocation.

    ``ends``: "paper" (eq:bvp: N(0) = ``applied_force`` N0 in the crease frame, τa = ±τb by
    ``torsion_ends``), "pinned" (ball joints: zero resultant moment at both ends, free fold angle, the
    force along the chord) or "clamped" (both end frames held at the unloaded state's); pinned and
    clamped ends take a compressive ``load`` P or an end ``shortening`` d (``symfold.bistrip.ends``).
    ``tol``: the accuracy wanted for κ(s) and τ(s) in the max-norm, ``accuracy.DEFAULT_TOL`` (1e-6) unless
    given. With ``nodes`` unset the mesh is doubled from ``accuracy.START_INTERVALS`` (8) intervals until the
    field-error bound meets it (``symfold.bistrip.accuracy``); with ``tol`` given too the doubling starts
    from ``nodes``; with ``nodes`` alone the mesh is fixed and ``report["accuracy"]`` says whether its bound
    meets the tolerance. A tolerance not met (a fixed mesh, the mesh limit, the round-off floor) is
    reported there with the reason (``met`` False), never silently. ``field_error=False`` skips the
    estimate: one solve on ``nodes`` (default 40) intervals, no accuracy claimed.
    ``method``: "ipopt" (default: the collocation equations of the regular state as an NLP with a zero
    objective, no bounds), "newton" (damped Newton on the same square system),
    "auto" (IPOPT, then Newton from the same guess if IPOPT does not converge), "fatrop" (CasADi's
    structure-exploiting interior-point solver on the same equations in stage order,
    ``symfold.bistrip.fatrop``). All stop at max|collocation residual| ≤ ``solver_tol`` (IPOPT, fatrop:
    their tol). ``hessian``: "zero" (``transcription._zero_hessian``) or
    "exact" (CasADi's exact Lagrangian Hessian; always used with ``objective_weight`` > 0).
    ``grading`` ∈ [0, 1) clusters the mesh points towards both ends (``Mesh.grading``); unset,
    ``accuracy.DEFAULT_GRADING`` (0.5) for a mesh chosen for the tolerance, 0 (uniform) for a given ``nodes``.
    ``continuation``: "auto" (when the direct solve from the initial guess fails, continue in the load from
    zero, ``symfold.bistrip.reach``; for the paper's ends then, if still no solution within the tolerance, the
    load line from mode 2, ``reach.reach_from_anchor``), "never" or "always" (skip the direct solve).
    """
    problem = BistripProblem.build(applied_force, torsion_ends, parameters, ends, load, shortening)
    adaptive = field_error and (nodes is None or tol is not None)
    if grading is None:
        grading = accuracy.DEFAULT_GRADING if nodes is None else 0.0
    tol = accuracy.DEFAULT_TOL if tol is None else validate.number(tol, "tol", positive=True)
    solver_tol = min(solver_tol, max(1e-12, 1e-2 * tol))
    adaptive_start = accuracy.START_INTERVALS if nodes is None else nodes
    options = solve_options(accuracy.UNCHECKED_INTERVALS if nodes is None else nodes, degree, scheme, method,
                            hessian, solver_tol, max_iterations, objective_weight, grading)
    validate.choice(continuation, "continuation", CONTINUATION)

    def direct(problem, options, guess, strips=False):  # steps 1 and 2 on one mesh
        if continuation == "always":
            return solve_by_continuation(problem, build_strips=strips, **options)
        try:
            return solve_problem(problem, initial_guess=guess, build_strips=strips, **options)
        except SolverError as failure:
            if continuation == "never":
                raise
            return solve_by_continuation(problem, build_strips=strips,
                                         direct_attempts=getattr(failure, "attempts", ()), **options)

    # step 4: the mesh for the tolerance (each mesh by steps 1 and 2), or the bound of the given mesh
    if adaptive:
        validate.integer(adaptive_start, "nodes", low=4, high=accuracy.MAX_INTERVALS)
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


def _second_route(problem, tol, options, build_strips, failure):
    """Step 3: from the paper's mode 2 along the load line, then the mesh for the tolerance from that solution.

    Returns a result meeting ``tol``; otherwise raises ``failure`` (the first route's error) with the second
    route's outcome appended, or, without a first failure, the second route's own error.
    """
    def newton_only(problem, options, guess, strips=False):
        return solve_problem(problem, initial_guess=guess, build_strips=strips, **options)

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
