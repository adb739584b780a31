"""Every branch at a load: deflated Newton on the bistrip collocation system (``symfold.numerics.deflation``).

The solution ``solve_bistrip`` returns (the direct solve from the initial guess, else the continuation from
zero load) is found first and deflated. Deflated Newton then runs from each start in turn: the initial guess,
the states of the continuation from zero load (the nearest solved loads on the way, closest to the load
first), and smooth shapes around the unloaded state; every solution found is deflated before the next solve.
Two solutions are the same when their distance in the L2 norm over s/L ∈ [0, 1] (Gauss weights of the
collocation points: the same norm on every mesh) is at most 1e-6 of their size. A solution that does not
persist on twice the intervals (``accuracy.with_field_error``), or whose field-error bound exceeds
``MESH_TOLERANCE`` of max|κ| + max|τ|, is a mesh artefact: deflated, but not listed (``rejected``).
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse

from symfold.bistrip import accuracy
from symfold.bistrip.ends import STATE_SIZE
from symfold.bistrip.equations import collocation_system
from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import BistripResult
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.reach import Unreachable, reach
from symfold.bistrip.regular import regular_states_at
from symfold.bistrip.stability import stability
from symfold.bistrip.transcription import nlp_inputs, result_from_vector, solve_problem
from symfold.errors import SolverError, SymfoldError
from symfold.numerics.collocation import Mesh
from symfold.numerics.deflation import Deflation, find_solutions
from symfold.results import Result, SolverInfo, internal

#: a branch whose field-error bound exceeds this fraction of max|κ| + max|τ| is not mesh-converged
MESH_TOLERANCE = 1e-2

#: smooth starting shapes beside the initial guess: (label, InitialGuess changes)
SHAPES = (("curvature amplitude +0.15", {"curvature_amplitude": 0.15}),
          ("curvature amplitude -0.15", {"curvature_amplitude": -0.15}),
          ("torsion +0.2", {"torsion": 0.2}), ("torsion -0.2", {"torsion": -0.2}),
          ("torsion amplitude +0.2", {"torsion_amplitude": 0.2}),
          ("torsion amplitude -0.2", {"torsion_amplitude": -0.2}))


@dataclass(frozen=True)
class Branch(Result):
    """One equilibrium at the load."""

    index: int
    origin: str  # the start whose deflated Newton solve found it ("default: ..." for the default solution)
    default: bool  # the solution solve_bistrip returns
    energy: float
    end_moments: np.ndarray  # (2, 3) resultant M at s = 0 and s = L, fixed frame
    curvature_range: tuple
    torsion_range: tuple
    stable: bool | None  # pinned/clamped: Morse index 0; the paper's ends: None (no potential)
    morse_index: int | None
    field_error: float | None
    distance_to_default: float  # L2 over s/L of the state difference
    result: BistripResult = internal(default=None)


@dataclass(frozen=True)
class BistripBranches(Result):
    """The distinct equilibria found at one load, and how the search went."""

    load: str
    branches: tuple
    default_index: int | None
    default_route: str  # how solve_bistrip reaches the default ("direct solve" or "continuation from zero load")
    attempts: list
    rejected: list  # converged points that are not mesh-converged
    solver: SolverInfo


def _metric(mesh: Mesh, nx: int) -> np.ndarray:
    """Weights ω of the deflation norm: ‖v‖² = Σ ω v² ≈ ∫₀¹ |x(u)|² du over the rod's eight states."""
    n_nodes = mesh.intervals + 1
    gauss = (mesh.B[1:][None, :] * mesh.widths[:, None]).reshape(-1)
    colloc = np.zeros((gauss.size, nx))
    colloc[:, :STATE_SIZE] = gauss[:, None]
    return np.concatenate([np.zeros(n_nodes * nx), colloc.ravel()])


def _evaluator(system, p):
    """w -> (g, dg/dw as a sparse matrix) at the parameters p."""
    def evaluate(w):
        g, nonzeros = system.residual_and_jacobian(w, p)
        size = w.size
        return g, sparse.csc_matrix((np.asarray(nonzeros).ravel(), system.jacobian_indices,
                                     system.jacobian_pointers), shape=(size, size))
    return evaluate


def _continuation_starts(problem, options, limit=6):
    """States along the continuation from zero load (closest to the load first), and the point at the load."""
    try:
        point, _, legs = reach(problem, nodes=options["nodes"], degree=options["degree"], scheme=options["scheme"],
                               grading=options["grading"])
    except Unreachable as failure:
        point, legs = None, failure.legs
    points = [p for leg in legs for p in leg.walk.points[1:]]
    points.sort(key=lambda p: -p.parameter)
    chosen = points[:: max(1, len(points) // limit)][:limit] if points else []
    return point, [(f"continuation state at load fraction {p.parameter:.3g}", p.w) for p in chosen]


def bistrip_branches(problem: BistripProblem, options: dict, initial_guess=None, *, power: float = 2.0,
                     shift: float = 1.0, max_branches: int = 12, continuation_starts: bool = True,
                     shapes=SHAPES, max_iterations: int = 25) -> BistripBranches:
    """The distinct equilibria of ``problem`` at its load (``options``: checked ``solve_options``).

    ``power``, ``shift``: the deflation operator's p and σ; ``max_iterations`` per deflated solve (a solve
    that converges does so in under 20 on the presets); ``continuation_starts``: whether the continuation's
    states are starts; ``shapes``: the smooth shapes tried, (label, changes of the initial guess) pairs.
    """
    begin = time.perf_counter()
    mesh = Mesh(intervals=options["nodes"], degree=options["degree"], scheme=options["scheme"], length=1.0,
                grading=options["grading"])
    w0, lower, p, ends = nlp_inputs(mesh, problem, initial_guess)
    system = collocation_system(options["nodes"], options["degree"], options["scheme"], options["grading"], ends)
    evaluate = _evaluator(system, p)
    known, route = [], "none found"
    try:
        default = solve_problem(problem, initial_guess=initial_guess, build_strips=False, coarse_retry=False,
                                **options)
        known, route = [("default: direct solve", _vector(default, mesh))], "direct solve"
    except SolverError:
        default = None
    starts = [("initial guess", w0)]
    if continuation_starts:
        reached, states = _continuation_starts(problem, options)
        if default is None and reached is not None:
            known, route = [("default: continuation from zero load", reached.w)], "continuation from zero load"
        starts += states
    if shapes:
        base = initial_guess if isinstance(initial_guess, InitialGuess) else InitialGuess()
        for label, change in shapes:
            shape = dataclasses.replace(base, **{k: getattr(base, k) + v for k, v in change.items()})
            try:
                starts.append((label, nlp_inputs(mesh, problem, shape)[0]))
            except SymfoldError:  # a shape below the curvature bound is not a start
                continue
    deflation = Deflation(power=power, shift=shift, weights=_metric(mesh, system.nx))
    search = find_solutions(evaluate, starts, deflation=deflation, tol=options["solver_tol"], lower=lower,
                            max_iterations=max_iterations,
                            column_order="NATURAL", max_solutions=max_branches, known=known)
    branches, rejected = [], []
    default_w = search.solutions[0] if known else None
    info = SolverInfo(status="Solve_Succeeded", success=True, iterations=0, wall_time_s=0.0, nodes=options["nodes"],
                      extra={"method": "deflated Newton on the collocation system", "degree": options["degree"],
                             "grading": options["grading"], "end_conditions": ends.kind})
    for w, origin in zip(search.solutions, search.origins):
        result, reason = _mesh_converged(result_from_vector(w, mesh, problem, info, build_strips=False), options)
        if reason is not None:
            rejected.append({"origin": origin, "reason": reason})
            if origin.startswith("default"):
                route, default_w = f"{route} (not mesh-converged)", None
            continue
        check = stability(result, nodes=options["nodes"], degree=options["degree"], scheme=options["scheme"],
                          grading=options["grading"]) if problem.ends != "paper" else {}
        distance = np.nan if default_w is None else deflation.distance(w, default_w)
        branches.append(Branch(
            index=len(branches), origin=origin, default=origin.startswith("default"), energy=float(result.energy),
            end_moments=np.asarray(result.end_moments), curvature_range=_range(result.curvature),
            torsion_range=_range(result.torsion), stable=check.get("stable"), morse_index=check.get("morse_index"),
            field_error=result.field_error, distance_to_default=float(distance), result=result))
    default_index = next((b.index for b in branches if b.default), None)
    wall = time.perf_counter() - begin
    summary = SolverInfo(status="Solve_Succeeded" if branches else "no_branch_found", success=bool(branches),
                         iterations=sum(a["iterations"] for a in search.attempts), wall_time_s=wall,
                         nodes=options["nodes"],
                         extra={"method": f"deflated Newton (power {power:g}, shift {shift:g}) on the collocation "
                                          f"system, degree {options['degree']}", "starts": len(starts),
                                "solves": len(search.attempts)})
    return BistripBranches(problem.describe(), tuple(branches), default_index, route, search.attempts, rejected,
                           summary)


def _mesh_converged(result: BistripResult, options: dict):
    """(the result with its field-error bound, None) or (result, why it is a mesh artefact)."""
    try:
        result = accuracy.with_field_error(result, options, False)
    except SolverError as failure:
        return result, failure.message
    size = float(np.max(np.abs(result.curvature)) + np.max(np.abs(result.torsion)))
    if result.field_error is None or result.field_error > MESH_TOLERANCE * size:
        return result, (f"field-error bound {result.field_error} exceeds {MESH_TOLERANCE:g} of max|kappa| + "
                        f"max|tau| = {size:.4g}")
    return result, None


def _vector(result: BistripResult, mesh: Mesh) -> np.ndarray:
    """The collocation vector w (the regular state) of a result on its own mesh (node values, then collocation
    values)."""
    L = result.parameters.length
    nodes = regular_states_at(result, mesh.nodes * L)
    colloc = regular_states_at(result, mesh.collocation_stations.reshape(-1) * L)
    if result.frame_interpolant is not None:
        nodes = np.vstack([nodes, result.frames_at(mesh.nodes * L)])
        colloc = np.vstack([colloc, result.frames_at(mesh.collocation_stations.reshape(-1) * L)])
    return np.concatenate([nodes.ravel(order="F"), colloc.ravel(order="F")])


def _range(values) -> tuple:
    return (float(np.min(values)), float(np.max(values)))


__all__ = ["Branch", "BistripBranches", "SHAPES", "bistrip_branches"]
