"""Independent method: scipy ``solve_bvp`` on the same generated bistrip equations (cross-check)."""
from __future__ import annotations

import time
import warnings
from functools import cache, lru_cache

import casadi as ca
import numpy as np

from symfold.bistrip.assemble import assemble_result
from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import (
    CURVATURE,
    MULTIPLIERS,
    TORSION,
    TORSION_ENDS,
    BistripParameters,
    BistripResult,
    boundary_residual,
    rhs,
)
from symfold.bistrip.problem import BistripProblem
from symfold.errors import SolverError
from symfold.generated import bistrip as generated_bistrip
from symfold.results import SolverInfo


# --------------------------------------------------------------------------------------------
# independent method: scipy solve_bvp on the same generated equations
# --------------------------------------------------------------------------------------------
@cache
def _rhs_jacobian():
    f = generated_bistrip.bistrip_rhs()
    x, p, g = ca.SX.sym("x", 8), ca.SX.sym("p", 8), ca.SX.sym("g", 6)
    return ca.Function("bistrip_rhs_jacobian", [x, p, g], [ca.jacobian(f(x, p, g), x)])


@lru_cache(maxsize=64)
def _mapped_jacobian(count: int):
    return _rhs_jacobian().map(count)


def solve_bistrip_scipy(applied_force, torsion_ends: str = "same", parameters: BistripParameters | None = None,
                        intervals: int = 40, initial_guess: InitialGuess | BistripResult | None = None,
                        tol: float = 1e-8,
                        max_nodes: int = 20000, analytic_jacobian: bool = True, stations=None,
                        build_strips: bool = False, nodes: int | None = None) -> BistripResult:
    """The same BVP (derived eq:bvp, the paper's end conditions) solved by scipy's solve_bvp (cross-check), started
    on ``intervals`` uniform intervals; ``max_nodes`` is solve_bvp's own cap on its mesh points. ``nodes``, the old
    name of ``intervals``, still works for one release (DeprecationWarning)."""
    from scipy.integrate import solve_bvp

    if nodes is not None:
        warnings.warn("solve_bistrip_scipy(nodes=...) is deprecated and will be removed in the next release: use "
                      "intervals=...", DeprecationWarning, stacklevel=2)
        intervals = nodes

    problem = BistripProblem.build(applied_force, torsion_ends, parameters)
    parameters, applied_force = problem.parameters, np.asarray(problem.applied_force)
    sign = TORSION_ENDS[torsion_ends]
    L = parameters.length
    mesh = np.linspace(0.0, L, int(intervals) + 1)
    if isinstance(initial_guess, BistripResult):
        y0 = initial_guess.states_at(mesh)
    else:
        y0 = (initial_guess or InitialGuess()).states(mesh, parameters, applied_force)
    pv, gv = parameters.vector, parameters.geodesic

    def fun(_, y):
        return rhs(y, parameters)

    def jac(_, y):
        m = y.shape[1]
        J = np.array(_mapped_jacobian(m)(y, np.tile(pv[:, None], m), np.tile(gv[:, None], m)))
        return J.reshape(8, m, 8).transpose(0, 2, 1)  # (8, 8·m) column blocks -> (8, 8, m)

    def bc(ya, yb):
        return boundary_residual(ya, yb, applied_force, sign, parameters)

    start = time.perf_counter()
    with np.errstate(all="ignore"):
        sol = solve_bvp(fun, bc, mesh, y0, fun_jac=jac if analytic_jacobian else None, tol=tol,
                        max_nodes=max_nodes)
    wall = time.perf_counter() - start
    status = {0: "converged", 1: "max_nodes_exceeded", 2: "singular_jacobian", 3: "bc_tolerance_not_met"}.get(
        sol.status, str(sol.status))
    if not sol.success:
        raise SolverError(f"solve_bvp did not converge: {sol.message}", status=status, iterations=int(sol.niter))
    s = np.linspace(0.0, L, int(intervals) + 1) if stations is None else np.asarray(stations, dtype=float)
    X = sol.sol(s)
    info = SolverInfo(status=status, success=True, iterations=int(sol.niter), wall_time_s=wall,
                      nodes=int(sol.x.size), extra={"method": "scipy solve_bvp", "tol": tol,
                                                    "max_rms_residual": float(np.max(sol.rms_residuals))})
    return assemble_result(s, X, problem, info, build_strips, dense=lambda st: sol.sol(np.asarray(st)))


def compare(result: BistripResult, reference: BistripResult) -> dict:
    """Max differences of κ, τ, m12, m22 between two solutions at the first one's stations."""
    X = reference.states() if np.array_equal(reference.s, result.s) else reference.states_at(result.s)
    return {
        "max_curvature_difference": float(np.max(np.abs(X[CURVATURE] - result.curvature))),
        "max_torsion_difference": float(np.max(np.abs(X[TORSION] - result.torsion))),
        "max_multiplier_difference": float(max(np.max(np.abs(X[MULTIPLIERS[0]] - result.m12)),
                                               np.max(np.abs(X[MULTIPLIERS[1]] - result.m22)))),
        "reference_method": reference.solver.extra.get("method", ""),
        "reference_wall_time_s": reference.solver.wall_time_s,
        "wall_time_s": result.solver.wall_time_s,
    }

