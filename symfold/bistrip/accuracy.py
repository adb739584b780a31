"""Accuracy of bistrip solutions: a field-error bound from a refined mesh, and meshes chosen for a tolerance.

``field_error`` bounds the max-norm error of κ(s) and τ(s) over the whole crease (the collocation
polynomial between the mesh points included). It is estimated a posteriori: the solution on N intervals
is refined to 2N intervals (Newton from it, on the same grading), and the two dense outputs are compared
on 8 stations per coarse interval. If the refinement at least halves the error (any convergent mesh
sequence beyond the first few meshes; degree 5 converges at order 6 between mesh points, 10 at them),
e(N) ≤ e(2N) + |u_N − u_2N| ≤ e(N)/2 + |u_N − u_2N|, so e(N) ≤ 2 |u_N − u_2N|: the bound reported for
the solution on N intervals. ``solve_to_tolerance`` doubles the mesh from a coarse start until the
bound is below ``tol``; when the differences stop falling (the round-off floor of the system, about
1e-13 for mode 2, reached at 64 intervals) before reaching ``tol`` it says so and reports the floor.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from symfold.bistrip.model import CURVATURE, TORSION, BistripResult
from symfold.errors import SolverError, SymfoldError

#: the largest mesh the solvers build (SX construction grows superlinearly: 320 intervals take 12-18 s)
MAX_INTERVALS = 640


def sample_stations(result: BistripResult, per_interval: int = 8) -> np.ndarray:
    s = np.asarray(result.s, dtype=float)
    return np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(per_interval)[None, :] / per_interval).ravel(),
                     s[-1])


def field_difference(coarse: BistripResult, fine: BistripResult) -> float:
    """max |κ_N − κ_2N|, |τ_N − τ_2N| over 8 stations per coarse interval (each by its dense output)."""
    stations = sample_stations(coarse)
    a, b = coarse.states_at(stations), fine.states_at(stations)
    return float(max(np.max(np.abs(a[CURVATURE] - b[CURVATURE])), np.max(np.abs(a[TORSION] - b[TORSION]))))


def refine(result: BistripResult, options: dict) -> BistripResult:
    """The same problem on twice the intervals, from ``result`` (Newton, then IPOPT if Newton fails)."""
    from symfold.bistrip.transcription import solve_problem

    finer = dict(options, nodes=2 * options["nodes"])
    last = None
    for method in ("newton", "ipopt"):
        try:
            # at least one Newton step: a guess already below the residual tolerance would otherwise be
            # returned as it is, and the two meshes would agree by construction
            return solve_problem(result.problem, initial_guess=result, build_strips=False,
                                 min_newton_iterations=2 if method == "newton" else 0, **dict(finer, method=method))
        except SymfoldError as failure:
            last = failure
    raise last


def with_field_error(result: BistripResult, options: dict, build_strips: bool) -> BistripResult:
    """``result`` with its field-error bound (from one refinement) and the tolerance-aware report flags."""
    detail = {"method": "refinement to twice the intervals (Newton from the solution); bound = 2 |u_N - u_2N|",
              "reference_intervals": 2 * options["nodes"]}
    if 2 * options["nodes"] > MAX_INTERVALS:
        return dataclasses.replace(result, field_error=None, field_error_detail={
            **detail, "note": f"not estimated: the refinement would exceed {MAX_INTERVALS} intervals"})
    try:
        fine = refine(result, options)
    except SymfoldError as failure:
        # a solution that does not persist on a mesh twice as fine is not a solution of the BVP (an end
        # layer the mesh does not resolve): refuse it rather than return an unverified shape
        raise SolverError(f"the solution on {options['nodes']} intervals does not persist on {2 * options['nodes']} "
                          f"intervals (Newton and IPOPT from it fail: {getattr(failure, 'status', failure)}): it is "
                          "not mesh-converged", status="not_mesh_converged",
                          hint="more --nodes, --tol for an adaptive mesh, or a smaller load") from None
    difference = field_difference(result, fine)
    return _with_bound(result, 2.0 * difference, {**detail, "difference": difference}, build_strips)


def _with_bound(result, bound, detail, build_strips):
    from symfold.bistrip.assemble import torsion_flags

    report = dict(result.report)
    report.update(torsion_flags(result.torsion, bound, result.curvature))
    return dataclasses.replace(result, field_error=float(bound), field_error_detail=detail, report=report)


def solve_to_tolerance(problem, tol: float, options: dict, initial_guess=None, build_strips: bool = True,
                       start: int = 8, direct=None) -> BistripResult:
    """Double the mesh from ``start`` intervals until the field-error bound is below ``tol``.

    ``direct(problem, options, guess)`` solves on one mesh (the direct solve with the continuation
    fallback). Returns the solution on the mesh whose bound first meets ``tol``, or, when the
    differences stop falling first (the round-off floor), the best one with ``tolerance_met`` False.
    """
    options = dict(options, nodes=int(start))
    current = direct(problem, options, initial_guess)
    history, solutions = [], []
    while True:
        if 2 * options["nodes"] > MAX_INTERVALS:
            return _finish(current, history, tol, False, f"the mesh limit of {MAX_INTERVALS} intervals", build_strips)
        try:
            fine = refine(current, options)
        except SymfoldError as failure:
            raise SolverError(f"the refinement from {options['nodes']} to {2 * options['nodes']} intervals does not "
                              f"solve: the solution is not mesh-converged ({getattr(failure, 'message', failure)})",
                              status=getattr(failure, "status", "refinement_failed")) from None
        difference = field_difference(current, fine)
        history.append({"intervals": options["nodes"], "difference": difference})
        solutions.append((current, dict(options)))
        if 2.0 * difference <= tol:
            return _finish(current, history, tol, True, "", build_strips, options)
        if len(history) >= 3 and history[-1]["difference"] > 0.5 * history[-2]["difference"] \
                and history[-2]["difference"] > 0.5 * history[-3]["difference"]:
            # the differences stopped falling: return the mesh with the smallest one, its bound the floor
            k = min(range(len(history)), key=lambda i: history[i]["difference"])
            best, best_options = solutions[k]
            return _finish(best, history[: k + 1], tol, False,
                           f"the round-off floor of about {2 * history[k]['difference']:.2g}", build_strips,
                           best_options, full_history=history)
        options = dict(options, nodes=2 * options["nodes"])
        current = fine


def _finish(result, history, tol, met, reason, build_strips, options=None, full_history=None):
    bound = 2.0 * history[-1]["difference"] if history else None
    detail = {"method": "mesh doubling until 2 |u_N - u_2N| <= tol", "tol": tol, "tolerance_met": met,
              "history": full_history or history}
    if not met:
        detail["note"] = f"the tolerance {tol:g} is not reached: {reason}"
    if build_strips and options is not None:  # rebuild with the strips on the chosen mesh
        from symfold.bistrip.transcription import solve_problem

        result = solve_problem(result.problem, initial_guess=result, build_strips=True,
                               **dict(options, method="newton"))
    out = _with_bound(result, bound, detail, build_strips) if bound is not None else result
    return dataclasses.replace(out, report={**out.report, "accuracy": {"tol": tol, "met": met,
                                                                        "field_error": bound, "reason": reason}})
