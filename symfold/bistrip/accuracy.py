"""Accuracy of bistrip solutions: a field-error bound from a refined mesh, and meshes chosen for a tolerance.

``field_error`` bounds the max-norm error of κ(s) and τ(s) over the whole crease (the collocation
polynomial between the mesh points included). It is estimated a posteriori: the solution on N intervals
is refined to 2N intervals (Newton from it, on the same grading), and the two dense outputs are compared
on 8 stations per coarse interval. If the refinement at least halves the error (any convergent mesh
sequence beyond the first few meshes; degree 5 converges at order 6 between mesh points, 10 at them),
e(N) ≤ e(2N) + |u_N − u_2N| ≤ e(N)/2 + |u_N − u_2N|, so e(N) ≤ 2 |u_N − u_2N|: the bound reported for
the solution on N intervals. ``solve_to_tolerance`` doubles the mesh from a coarse start until the
bound is below ``tol``; when the differences stop falling (the round-off floor of the system, about
1e-13 for mode 2, reached at 64 intervals) before reaching ``tol`` it says so and reports the floor;
differences that grow, or stop falling far above the solver's tolerance, are not a floor: the solution is not
mesh-converged (``mesh_sequence_verdict``).

Every result is held to a tolerance: ``DEFAULT_TOL`` unless one is given (the choice is measured in
benchmarks/bench_bistrip_default_tol.py). ``report["accuracy"]`` says whether it is met, and why not.
The same refinement bounds the printed end quantities (end-to-end vector, end moments, energy, ...), so
each is printed to the digits its own bound supports (``format_with_error``).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from symfold.bistrip.assemble import torsion_flags
from symfold.bistrip.model import CURVATURE, TORSION, BistripResult
from symfold.bistrip.transcription import MAX_INTERVALS, solve_problem
from symfold.errors import SolverError, SymfoldError

#: the max-norm accuracy of κ(s), τ(s) every result meets unless told otherwise (``tol``, ``--tol``), as
#: ``symfold buckle``'s 1e-6 on c; benchmarks/bench_bistrip_default_tol.py measures its cost
DEFAULT_TOL = 1e-6
#: the coarsest mesh of the doubling (``nodes`` unset); a start that fails or does not persist on twice
#: the intervals is retried once on START_RETRY times the intervals
START_INTERVALS = 8
START_RETRY = 4
#: the grading of a mesh chosen for the tolerance (``nodes`` and ``grading`` unset): end layers need it; on
#: arbitrary loads of the paper's ends it halves the intervals needed (benchmarks/bench_bistrip_default_tol.py)
DEFAULT_GRADING = 0.5
#: the mesh of a solve without the estimate (``field_error=False`` and ``nodes`` unset)
UNCHECKED_INTERVALS = 40
#: the scalar and vector outputs bounded like the fields (2 |q_N - q_2N|), each printed to its bound
BOUNDED_QUANTITIES = ("end_to_end", "end_displacement", "energy", "force_fixed", "end_moments")


def sample_stations(result: BistripResult, per_interval: int = 8) -> np.ndarray:
    s = np.asarray(result.s, dtype=float)
    return np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(per_interval)[None, :] / per_interval).ravel(),
                     s[-1])


def field_difference(coarse: BistripResult, fine: BistripResult) -> float:
    """max |κ_N − κ_2N|, |τ_N − τ_2N| over 8 stations per coarse interval (each by its dense output)."""
    stations = sample_stations(coarse)
    a, b = coarse.states_at(stations), fine.states_at(stations)
    return float(max(np.max(np.abs(a[CURVATURE] - b[CURVATURE])), np.max(np.abs(a[TORSION] - b[TORSION]))))


def refine(result: BistripResult, options: dict, light: bool = False) -> BistripResult:
    """The same problem on twice the intervals, from ``result`` (Newton, then IPOPT if Newton fails). ``light``: a
    solution only compared and bounded, or rebuilt before it is returned (``solve_problem``'s ``light``). A route
    that reached ``result`` (the continuation's ``route`` and ``legs``) stays in the refined solution's record, with
    the intervals it was walked on (``route_intervals``)."""
    finer = dict(options, nodes=2 * options["nodes"])
    last = None
    for method in ("newton", "ipopt"):
        try:
            # at least one Newton step: a guess already below the residual tolerance would otherwise be
            # returned as it is, and the two meshes would agree by construction
            refined = solve_problem(result.problem, initial_guess=result, build_strips=False, light=light,
                                    min_newton_iterations=2 if method == "newton" else 0, **dict(finer, method=method))
            return with_route_of(refined, result)
        except SymfoldError as failure:
            last = failure
    raise last


def with_route_of(refined: BistripResult, start: BistripResult) -> BistripResult:
    """``refined`` with the route that reached ``start`` in its solver record (unchanged when there is none)."""
    extra = start.solver.extra
    if "route" not in extra or "route" in refined.solver.extra:
        return refined
    route = {"route": extra["route"], "route_intervals": extra.get("route_intervals", start.solver.nodes)}
    if "legs" in extra:
        route["legs"] = extra["legs"]
    return dataclasses.replace(refined, solver=dataclasses.replace(
        refined.solver, extra={**refined.solver.extra, **route}))


def quantity_bounds(coarse: BistripResult, fine: BistripResult, floor: float) -> dict:
    """2 |q_N − q_2N| (max over components) for each of ``BOUNDED_QUANTITIES`` and the implied end couples,
    at least ``floor`` (the solver's residual tolerance: the two solutions agree no better than it)."""
    def bound(a, b):
        return max(float(floor), 2.0 * float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))))

    bounds = {name: bound(getattr(coarse, name), getattr(fine, name)) for name in BOUNDED_QUANTITIES}
    couples = coarse.report.get("implied_end_couples"), fine.report.get("implied_end_couples")
    if couples[0] and couples[1]:
        keys = [k for k in couples[0] if isinstance(couples[0][k], (int, float))]
        bounds["implied_end_couples"] = bound([couples[0][k] for k in keys], [couples[1][k] for k in keys])
    return bounds


def format_with_error(value: float, error: float | None, sign: bool = False, digits: int = 6) -> str:
    """``value`` to no more digits than its error bar supports: the last digit is the one of the error's
    leading digit (0.3981234 ± 2.6e-7 → 0.3981234, ± 0.014 → 0.40). Without a bar (None, 0, not finite),
    ``digits`` significant digits; never more than 12."""
    value = float(value)
    flag = "+" if sign else ""
    if not np.isfinite(value):
        return f"{value:{flag}g}"
    if error is None or not np.isfinite(error) or error <= 0:
        return f"{value:{flag}.{digits}g}"
    scale = max(abs(value), float(error))
    exponent = int(np.floor(np.log10(float(error))))
    exponent = max(exponent, int(np.floor(np.log10(scale))) - 11)  # at most 12 significant digits
    if exponent >= 0:
        return f"{round(value, -exponent):{flag}.0f}"
    return f"{value:{flag}.{-exponent}f}"


def accuracy_report(tol: float, met: bool, bound: float | None, reason: str, intervals: int) -> dict:
    """``report["accuracy"]``: the tolerance, whether the bound meets it, the bound and why not."""
    return {"tol": float(tol), "met": bool(met), "field_error": bound, "reason": reason, "intervals": int(intervals)}


def with_field_error(result: BistripResult, options: dict, build_strips: bool, tol: float = DEFAULT_TOL
                     ) -> BistripResult:
    """``result`` on its fixed mesh with its field-error bound (from one refinement), the tolerance-aware
    report flags and ``report["accuracy"]`` against ``tol`` (met or not, the fixed mesh named as the reason)."""
    detail = {"method": "refinement to twice the intervals (Newton from the solution); bound = 2 |u_N - u_2N|",
              "reference_intervals": 2 * options["nodes"]}
    if 2 * options["nodes"] > MAX_INTERVALS:
        reason = f"not estimated: the refinement would exceed {MAX_INTERVALS} intervals"
        return dataclasses.replace(result, field_error=None, field_error_detail={**detail, "note": reason},
                                   report={**result.report, "accuracy": accuracy_report(
                                       tol, False, None, reason, options["nodes"])})
    try:
        fine = refine(result, options, light=True)  # only compared and bounded: no crease rebuild
    except SymfoldError as failure:
        # a solution that does not persist on a mesh twice as fine is not a solution of the BVP (an end
        # layer the mesh does not resolve): refuse it rather than return an unverified shape
        raise SolverError(f"the solution on {options['nodes']} intervals does not persist on {2 * options['nodes']} "
                          f"intervals (Newton and IPOPT from it fail: {getattr(failure, 'status', failure)}): it is "
                          "not mesh-converged", status="not_mesh_converged",
                          hint="more --nodes, --tol for an adaptive mesh, or a smaller load") from None
    difference = field_difference(result, fine)
    bound = 2.0 * difference
    met = bound <= tol
    reason = "" if met else (f"the fixed mesh of {options['nodes']} intervals (nodes given): its field_error "
                             f"{bound:.2g} exceeds the tolerance; leave nodes unset, or give tol, to refine")
    errors = quantity_bounds(result, fine, options["solver_tol"])
    out = _with_bound(result, bound, {**detail, "difference": difference, "quantity_errors": errors}, build_strips)
    return dataclasses.replace(out, report={**out.report, "accuracy": accuracy_report(
        tol, met, bound, reason, options["nodes"])})


def _with_bound(result, bound, detail, build_strips):
    report = dict(result.report)
    report.update(torsion_flags(result.torsion, bound, result.curvature))
    return dataclasses.replace(result, field_error=float(bound), field_error_detail=detail, report=report)


def solve_to_tolerance(problem, tol: float, options: dict, initial_guess=None, build_strips: bool = True,
                       start: int = START_INTERVALS, direct=None, give_up_early: bool = False) -> BistripResult:
    """Double the mesh from ``start`` intervals until the field-error bound is below ``tol``.

    ``direct(problem, options, guess, light=False)`` solves on one mesh (the direct solve with the continuation
    fallback). Returns the solution on the mesh whose bound first meets ``tol``, or, when the
    differences stop falling first at the solver's level (the round-off floor, :func:`mesh_sequence_verdict`) or
    the mesh limit is reached, the best one with ``report["accuracy"]["met"]`` False and the reason; differences
    that grow, or stop falling far above the solver's tolerance, raise SolverError ``not_mesh_converged``. A start
    mesh that does not solve, or whose solution
    does not persist on twice the intervals (a coarse-mesh artefact), is retried once on ``START_RETRY``
    times the intervals; the attempt is listed in ``field_error_detail["start_retry"]``. ``give_up_early``:
    raise SolverError ``not_mesh_converged`` as soon as the observed order predicts that the tolerance is out
    of reach within ``MAX_INTERVALS`` (:func:`beyond_the_mesh_limit`), instead of solving the finest meshes.
    """
    try:
        return _double(problem, tol, dict(options, nodes=int(start)), initial_guess, build_strips, direct,
                       give_up_early)
    except SolverError as failure:
        if getattr(failure, "beyond_the_mesh_limit", False):  # given up by the observed order: no retry
            raise
        retry = START_RETRY * int(start)
        if retry > MAX_INTERVALS // 2:
            raise
        first = {"intervals": int(start), "status": getattr(failure, "status", type(failure).__name__),
                 "message": str(failure)[:300]}
    result = _double(problem, tol, dict(options, nodes=retry), initial_guess, build_strips, direct, give_up_early)
    detail = {**result.field_error_detail, "start_retry": first}
    return dataclasses.replace(result, field_error_detail=detail)


def beyond_the_mesh_limit(history: list, tol: float, factor: float = 10.0) -> str | None:
    """Why the tolerance is out of reach within ``MAX_INTERVALS``, or None: from three or more doublings, the
    larger of the last two observed orders p (|u_N − u_2N| falling like 2^−p a doubling) extrapolates the last
    difference over the doublings left; out of reach when twice that is still ``factor`` × ``tol``."""
    if len(history) < 3:
        return None
    d = [entry["difference"] for entry in history[-3:]]
    if not all(value > 0 for value in d):
        return None
    order = max(np.log2(d[0] / d[1]), np.log2(d[1] / d[2]))
    if order <= 0:
        return None
    left, intervals = 0, history[-1]["intervals"]
    while 4 * intervals <= MAX_INTERVALS:
        intervals, left = 2 * intervals, left + 1
    predicted = d[2] / 2.0 ** (order * left)
    if 2.0 * predicted <= factor * tol:
        return None
    needed = history[-1]["intervals"] * (2.0 * d[2] / tol) ** (1.0 / order)
    return (f"the differences {', '.join(f'{v:.2g}' for v in d)} on {history[-3]['intervals']}, "
            f"{history[-2]['intervals']}, {history[-1]['intervals']} intervals fall at order {order:.2g}: the "
            f"tolerance {tol:g} needs about {needed:.0f} intervals, beyond the mesh limit of {MAX_INTERVALS}")


#: differences that stop falling at no more than this many times the solver's residual tolerance are its
#: round-off floor (measured: mode 2 asked for tol 1e-14, solver_tol 1e-12, stops at 1.4e-13, 0.14 of it; the factor
#: leaves room for a worse-conditioned system); differences that stop falling far above it are not round-off (random
#: load 0's 11, 33, 1311 on 8, 16, 32 intervals before the fold-closing check, at solver_tol 1e-10)
ROUND_OFF_FACTOR = 100.0


def mesh_sequence_verdict(history: list, solver_tol: float) -> str | None:
    """Whether the mesh doubling goes on: None while the differences |u_N − u_2N| still fall (or fewer than three).

    When the last three differences each fail to halve: "round_off_floor" if the smallest difference so far is at
    the level of the solver's residual tolerance (at most ``ROUND_OFF_FACTOR`` × ``solver_tol``), the floor of
    the discrete system; otherwise the sequence is not converging and the reason is returned as a sentence
    naming the differences: they grow (each larger than the one before), or they stop falling far above the
    solver's tolerance."""
    if len(history) < 3:
        return None
    d = [entry["difference"] for entry in history[-3:]]
    if not (d[2] > 0.5 * d[1] and d[1] > 0.5 * d[0]):
        return None
    smallest = min(entry["difference"] for entry in history)
    if smallest <= ROUND_OFF_FACTOR * solver_tol:
        return "round_off_floor"
    named = (f"{', '.join(f'{v:.2g}' for v in d)} on {history[-3]['intervals']}, {history[-2]['intervals']}, "
             f"{history[-1]['intervals']} intervals")
    if d[2] > d[1] > d[0]:
        return f"the mesh sequence diverges: the differences |u_N - u_2N| grow ({named})"
    return (f"the differences |u_N - u_2N| stop falling ({named}) far above the solver's tolerance "
            f"{solver_tol:g}: not its round-off floor")


def _double(problem, tol, options, initial_guess, build_strips, direct, give_up_early=False) -> BistripResult:
    # with the strips asked for, the solution returned is rebuilt on its mesh with them (_finish): the solutions of
    # the doubling are then only compared, bounded and started from, and need no crease of their own (light)
    light = build_strips
    current = direct(problem, options, initial_guess, light=light and 2 * options["nodes"] <= MAX_INTERVALS)
    history, solutions = [], []
    while True:
        if 2 * options["nodes"] > MAX_INTERVALS:
            if not solutions:
                return with_field_error(current, options, build_strips, tol)
            k = min(range(len(history)), key=lambda i: history[i]["difference"])
            return _finish(*solutions[k], history[: k + 1], tol, False,
                           f"the mesh limit of {MAX_INTERVALS} intervals", build_strips, full_history=history)
        try:
            fine = refine(current, options, light=light)
        except SymfoldError as failure:
            raise SolverError(f"the refinement from {options['nodes']} to {2 * options['nodes']} intervals does not "
                              f"solve: the solution is not mesh-converged ({getattr(failure, 'message', failure)})",
                              status="not_mesh_converged") from None
        difference = field_difference(current, fine)
        history.append({"intervals": options["nodes"], "difference": difference})
        solutions.append((current, dict(options), fine))
        if 2.0 * difference <= tol:
            return _finish(current, dict(options), fine, history, tol, True, "", build_strips)
        verdict = mesh_sequence_verdict(history, options["solver_tol"])
        if verdict == "round_off_floor":
            # the differences stopped falling at the solver's level: the mesh with the smallest one, its bound the floor
            k = min(range(len(history)), key=lambda i: history[i]["difference"])
            return _finish(*solutions[k], history[: k + 1], tol, False,
                           f"the round-off floor of about {2 * history[k]['difference']:.2g}", build_strips,
                           full_history=history)
        if verdict is not None:
            raise SolverError(f"the solution is not mesh-converged: {verdict}", status="not_mesh_converged")
        hopeless = beyond_the_mesh_limit(history, tol) if give_up_early else None
        if hopeless:
            failure = SolverError(f"the solution is not mesh-converged within the mesh limit: {hopeless}",
                                  status="not_mesh_converged")
            failure.beyond_the_mesh_limit = True
            raise failure
        options = dict(options, nodes=2 * options["nodes"])
        current = fine


def _finish(result, options, fine, history, tol, met, reason, build_strips, full_history=None):
    bound = 2.0 * history[-1]["difference"]
    detail = {"method": "mesh doubling until 2 |u_N - u_2N| <= tol", "tol": tol, "tolerance_met": met,
              "history": full_history or history, "reference_intervals": 2 * options["nodes"]}
    if not met:
        detail["note"] = f"the tolerance {tol:g} is not reached: {reason}"
    if build_strips:  # rebuild with the strips on the chosen mesh
        rebuilt = solve_problem(result.problem, initial_guess=result, build_strips=True,
                                **dict(options, method="newton"))
        result = dataclasses.replace(rebuilt, solver=result.solver)  # the solve's own record, not the rebuild's
    detail["quantity_errors"] = quantity_bounds(result, fine, options["solver_tol"])
    out = _with_bound(result, bound, detail, build_strips)
    return dataclasses.replace(out, report={**out.report, "accuracy": accuracy_report(
        tol, met, bound, reason, options["nodes"])})
