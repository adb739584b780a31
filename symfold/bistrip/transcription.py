"""The bistrip BVP (eq:bvp) solved on one collocation mesh: the options, the NLP inputs, the back ends in turn.

The two-point boundary-value problem uses the paper's end conditions: κa = κb, κ′a = −κ′b,
τa = ±τb, the global moments M1, M2 vanish at the start (this fixes m12, m22 there,
eq:globalmoment) and the internal force at the start is the applied force N0 in the crease's
Frenet frame. Its collocation equations are ``symfold.bistrip.equations``; :func:`solve_problem` solves
them from an initial guess by the back ends a method names (``symfold.bistrip.backends``: IPOPT as a
constrained NLP with a zero objective, damped Newton on the same square system, fatrop in stage order),
checks the residual and packages the result (:func:`result_from_vector`). The crease is rebuilt by
integrating the Frenet–Serret equations; the strips are narrow developable surfaces from the
geometry pipeline, tested for mutual intersection (``symfold.bistrip.strips``).
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from symfold import validate
from symfold.bistrip import formulation
from symfold.bistrip.assemble import CollocationPolynomial, assemble_result, check_admissible, collocation_frames
from symfold.bistrip.backends.fatrop import solve_stage, stage_nlp
from symfold.bistrip.backends.ipopt import HESSIANS, ipopt_transcription, solve_ipopt
from symfold.bistrip.backends.newton import damped_newton
from symfold.bistrip.ends import FRAME_SIZE, STATE_SIZE
from symfold.bistrip.equations import collocation_residual, collocation_system
from symfold.bistrip.model import SUCCESS, BistripResult
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.regular import AppendixInterpolant, appendix_state
from symfold.errors import SolverError, SpecError
from symfold.numerics.collocation import SCHEMES, Mesh
from symfold.results import SolverInfo

#: the largest mesh the solvers build (SX construction grows superlinearly: 320 intervals take 12-18 s)
MAX_INTERVALS = 640


#: meshes from this many intervals are first solved on a quarter of them (``solve_problem``'s coarse start and retry)
COARSE_INTERVALS = 32


METHODS = ("ipopt", "newton", "auto", "fatrop")
CONTINUATION = ("auto", "never", "always")


def _stations(mesh: Mesh, length: float):
    return mesh.nodes * length, mesh.collocation_stations.reshape(-1) * length


def solve_options(nodes=40, degree=5, scheme="legendre", method="ipopt", hessian="zero", solver_tol=1e-10,
                  max_iterations=300, objective_weight=0.0, grading=0.0) -> dict:
    """The checked mesh and solver options of :func:`solve_problem`."""
    if not (isinstance(nodes, (int, np.integer)) and not isinstance(nodes, bool) and nodes >= 4):
        raise SpecError("nodes", f"must be an integer >= 4, got {nodes!r}")
    if nodes > MAX_INTERVALS:
        raise SpecError("nodes", f"at most {MAX_INTERVALS} intervals: building the collocation functions grows "
                                 f"faster than the mesh (320 intervals take 12-18 s); ask for an accuracy with "
                                 f"--tol instead, or a higher --degree; got {nodes}")
    if not (isinstance(degree, (int, np.integer)) and not isinstance(degree, bool) and 1 <= degree <= 9):
        raise SpecError("degree", f"must be an integer from 1 to 9 (Gauss-Legendre or Radau collocation points "
                                  f"of that degree), got {degree!r}")
    validate.choice(scheme, "scheme", SCHEMES)
    if method not in METHODS:
        raise SpecError("method", f"must be one of {', '.join(METHODS)}, got {method!r}")
    if hessian not in HESSIANS:
        raise SpecError("hessian", f"must be one of {', '.join(HESSIANS)}, got {hessian!r}")
    if not (np.isfinite(solver_tol) and solver_tol > 0):
        raise SpecError("solver_tol", f"must be positive, got {solver_tol!r}")
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise SpecError("max_iterations", f"must be a positive integer, got {max_iterations!r}")
    if objective_weight and method == "newton":
        raise SpecError("method", "a regularised objective (objective_weight > 0) needs method 'ipopt'")
    if objective_weight:
        method, hessian = "ipopt", "exact"
    if not (isinstance(grading, (int, float, np.floating)) and np.isfinite(grading) and 0.0 <= grading < 1.0):
        raise SpecError("grading", f"must be a number in [0, 1), got {grading!r}")
    return {"nodes": int(nodes), "degree": int(degree), "scheme": scheme, "method": method, "hessian": hessian,
            "solver_tol": float(solver_tol), "max_iterations": int(max_iterations),
            "objective_weight": float(objective_weight),
            "grading": float(grading)}


def solve_problem(problem: BistripProblem, *, nodes, degree, scheme, method, hessian, solver_tol, max_iterations,
                  objective_weight, grading, initial_guess=None, build_strips=True, coarse_retry=True,
                  min_newton_iterations=0, state: str = formulation.REGULAR, light: bool = False,
                  coarse_start: bool = True) -> BistripResult:
    """Solve a :class:`BistripProblem` on one collocation mesh from ``initial_guess`` (checked options).

    An acceptable (not optimal) IPOPT stop is kept only when the collocation residual meets the limit
    (max(100 solver_tol, 1e-7)); otherwise Newton polishes from it. When every attempt fails on a mesh of
    32 or more intervals, the problem is solved on a quarter of the intervals and Newton refines that
    solution to this mesh (``coarse_retry``). From a shape (not a solution) on such a mesh, by IPOPT with the zero
    Hessian and no objective, that is the first route tried (``coarse_start``): IPOPT's filter line search takes
    as many damped steps on the quarter mesh as on the whole one (mode 5: 30 against 26) at a quarter of the cost,
    and Newton from the interpolated coarse solution converges in two steps; when either fails, the direct solve
    on this mesh follows. ``state``: the unknowns, the regular y (default) or Appendix B's
    x (``symfold.bistrip.formulation``; kept as a cross-check of the regular solver). ``light``: the result's crease
    from the collocation's own kinematics, without the Frenet–Serret rebuild, the projected inflections and the
    strips (``assemble_result``): for solutions that are only compared, bounded or started from.
    """
    formulation.check_state(state)
    coarse_nodes = max(8, nodes // 4)
    options = {"nodes": coarse_nodes, "degree": degree, "scheme": scheme, "method": method, "hessian": hessian,
               "solver_tol": solver_tol, "max_iterations": max_iterations,
               "objective_weight": objective_weight, "grading": grading}
    started_coarse = (coarse_start and coarse_retry and nodes >= COARSE_INTERVALS and method in ("ipopt", "auto")
                      and hessian == "zero" and not objective_weight and state == formulation.REGULAR
                      and not isinstance(initial_guess, (np.ndarray, BistripResult)))
    if started_coarse:
        try:
            return _coarse_then_newton(problem, options, nodes, initial_guess, build_strips, state, light)
        except SolverError:
            pass  # the direct solve on this mesh
    try:
        return _solve_on_mesh(problem, nodes, degree, scheme, method, hessian, solver_tol, max_iterations,
                              objective_weight, grading, initial_guess, build_strips, min_newton_iterations, state,
                              light)
    except SolverError as failure:
        if not coarse_retry or nodes < COARSE_INTERVALS or started_coarse:  # the retry would repeat the coarse start
            raise
        try:
            coarse = solve_problem(problem, initial_guess=initial_guess, build_strips=False, state=state, **options)
            result = _solve_on_mesh(problem, nodes, degree, scheme, "newton", hessian, solver_tol, max_iterations,
                                    objective_weight, grading, coarse, build_strips, state=state, light=light)
        except SolverError:
            raise failure from None
        attempts = list(getattr(failure, "attempts", [])) + [
            {"method": f"{coarse_nodes} intervals, then newton", "status": result.solver.status,
             "iterations": result.solver.iterations, "wall_time_s": result.solver.wall_time_s}]
        method_text = result.solver.extra["method"] + f" from a {coarse_nodes}-interval solution"
        return dataclasses.replace(result, solver=dataclasses.replace(
            result.solver, extra={**result.solver.extra, "attempts": attempts, "method": method_text}))


def _coarse_then_newton(problem, coarse_options, nodes, initial_guess, build_strips, state, light) -> BistripResult:
    """IPOPT on the quarter mesh from the shape ``initial_guess``, then Newton on ``nodes`` intervals from it."""
    coarse = _solve_on_mesh(problem, initial_guess=initial_guess, build_strips=False, state=state, light=True,
                            **_mesh_arguments(coarse_options))
    fine = _solve_on_mesh(problem, initial_guess=coarse, build_strips=build_strips, state=state, light=light,
                          **_mesh_arguments(dict(coarse_options, nodes=nodes, method="newton")))
    coarse_nodes = coarse_options["nodes"]
    attempts = [{**attempt, "method": f"{attempt['method']} on {coarse_nodes} intervals"}
                for attempt in coarse.solver.extra["attempts"]] + list(fine.solver.extra["attempts"])
    method_text = coarse.solver.extra["method"] + f" on {coarse_nodes} intervals, then Newton"
    return dataclasses.replace(fine, solver=dataclasses.replace(
        fine.solver, wall_time_s=coarse.solver.wall_time_s + fine.solver.wall_time_s,
        extra={**fine.solver.extra, "attempts": attempts, "method": method_text,
               "setup_time_s": coarse.solver.extra["setup_time_s"] + fine.solver.extra["setup_time_s"]}))


def _mesh_arguments(options: dict) -> dict:
    """solve_options' dictionary as _solve_on_mesh's keywords."""
    return {"nodes": options["nodes"], "degree": options["degree"], "scheme": options["scheme"],
            "method": options["method"], "hessian": options["hessian"], "tol": options["solver_tol"],
            "max_iterations": options["max_iterations"], "objective_weight": options["objective_weight"],
            "grading": options["grading"]}


def _solve_on_mesh(problem, nodes, degree, scheme, method, hessian, tol, max_iterations, objective_weight, grading,
                   initial_guess, build_strips, min_newton_iterations=0, state=formulation.REGULAR,
                   light: bool = False) -> BistripResult:
    mesh = Mesh(intervals=nodes, degree=degree, scheme=scheme, length=1.0, grading=grading)
    w0, lower, p, ends = nlp_inputs(mesh, problem, initial_guess, state)
    order = {"ipopt": ("ipopt",), "newton": ("newton",), "auto": ("ipopt", "newton"), "fatrop": ("fatrop",)}[method]
    attempts, setup, wall, w, used = [], 0.0, 0.0, None, ""
    for attempt in order:
        t_build = time.perf_counter()
        if attempt == "ipopt":  # SX functions and the nlpsol are built once per mesh and cached
            tr = ipopt_transcription(nodes, degree, scheme, objective_weight, max_iterations, hessian, tol, grading,
                                     ends)
        elif attempt == "fatrop":
            staged = stage_nlp(nodes, degree, scheme, grading, ends, max_iterations, tol)
        else:
            system = collocation_system(nodes, degree, scheme, grading, ends)
        start = time.perf_counter()
        setup += start - t_build
        if attempt == "ipopt":
            w_try, iterations, status = solve_ipopt(tr, w0, p, lower)
        elif attempt == "fatrop":
            w_try, iterations, status = solve_stage(staged, w0, p, lower, nodes, degree)
        else:
            w_try, iterations, status = damped_newton(system, w0, p, lower, tol=tol,
                                                        max_iterations=min(max_iterations, 60),
                                                        min_iterations=min_newton_iterations)
        elapsed = time.perf_counter() - start
        wall += elapsed
        attempts.append({"method": attempt, "status": status, "iterations": iterations, "wall_time_s": elapsed})
        if status in SUCCESS and status != "Solve_Succeeded" and attempt != "newton":
            # an acceptable or feasible stop is not an optimal one: Newton polishes it (at least two steps:
            # on fine meshes the system is ill-conditioned, and a residual of 1e-11 left errors of 7e-7 in κ
            # on 320 intervals of mode 6); kept only if Newton then meets the result's own tolerance
            start = time.perf_counter()
            polish = collocation_system(nodes, degree, scheme, grading, ends)
            w_try, iterations, status = damped_newton(polish, w_try, p, lower, tol=tol, max_iterations=30,
                                                       min_iterations=2)
            elapsed = time.perf_counter() - start
            wall += elapsed
            attempts.append({"method": "newton polish", "status": status, "iterations": iterations,
                             "wall_time_s": elapsed})
            if status == "Solve_Succeeded":
                attempt = "newton"
        if status in SUCCESS:
            w, used = w_try, {"ipopt": f"IPOPT ({hessian} Hessian)", "newton": "Newton", "fatrop": "fatrop"}[attempt]
            break
    if w is None:
        error = SolverError("the bistrip boundary-value problem did not converge ("
                            + "; ".join(f"{a['method']}: {a['status']}" for a in attempts) + ")",
                            status=attempts[-1]["status"], iterations=attempts[-1]["iterations"],
                            hint="another initial guess (--guess-torsion, --guess-curvature), more --nodes, "
                                 "or a smaller force")
        error.attempts = attempts
        raise error
    residual = np.asarray(collocation_residual(nodes, degree, scheme, grading, ends)(w, p)).ravel()
    violation = float(np.max(np.abs(residual)))
    if not violation <= max(100 * tol, 1e-7):  # IPOPT's acceptable level at most; never a loose shape
        error = SolverError(f"the solver reported {attempts[-1]['status']} but the collocation residual is "
                            f"{violation:.3g}", status="residual_too_large", iterations=attempts[-1]["iterations"])
        error.attempts = attempts + [{"method": "check", "status": f"residual {violation:.3g}", "iterations": 0,
                                      "wall_time_s": 0.0}]
        raise error
    if ends.state == formulation.REGULAR:
        check_fold_open(w, mesh, problem, attempts)
    info = SolverInfo(status=attempts[-1]["status"], success=True, iterations=attempts[-1]["iterations"],
                      wall_time_s=wall, nodes=nodes,
                      extra={"method": f"collocation ({scheme}, degree {degree}) + {used}", "degree": degree,
                             "grading": grading, "constraint_violation": violation, "end_conditions": ends.kind,
                             "state": ends.state,
                             "attempts": attempts, "solver_tol": tol, "setup_time_s": setup})
    return result_from_vector(w, mesh, problem, info, build_strips, light=light, state=ends.state)


def check_fold_open(w, mesh: Mesh, problem: BistripProblem, attempts=()) -> None:
    """Raise SolverError ``fold_closing`` when the fold angle θ of a regular-state vector crosses a multiple of 2π
    between two stations (mesh and collocation points, in order along s).

    κn,i has cot(θ/2) in it (``derivations/bistrip_regular.normal_curvatures``): κ → ∞ at θ = 2πk, where the two
    strips' tangent planes meet (the fold closed). A crease whose θ passes there is not a solution of the BVP; on a
    coarse mesh the collocation equations can still hold at every station with θ stepping over the singularity
    between them (seeded random load 0 on 8 intervals: θ from −1.8 down to −27.6, through −2π four times at each
    end, with κ ≤ 0.38 at the stations)."""
    nx = STATE_SIZE if problem.ends == "paper" else STATE_SIZE + FRAME_SIZE
    n_nodes = mesh.intervals + 1
    node_theta = w[: nx * n_nodes].reshape(n_nodes, nx)[:, formulation.FOLD_ANGLE]
    stage_theta = w[nx * n_nodes:].reshape(mesh.intervals, mesh.degree, nx)[:, :, formulation.FOLD_ANGLE]
    theta = np.concatenate([np.concatenate([node_theta[:-1, None], stage_theta], axis=1).ravel(), node_theta[-1:]])
    stations = np.concatenate([np.concatenate([mesh.nodes[:-1, None], mesh.collocation_stations], axis=1).ravel(),
                               mesh.nodes[-1:]])
    turn = np.floor(theta / (2.0 * np.pi))
    crossed = np.flatnonzero(turn[1:] != turn[:-1])
    if crossed.size:
        k = int(crossed[0])
        length = problem.parameters.length
        error = SolverError(f"the fold closes: the fold angle crosses {2 * np.pi * max(turn[k], turn[k + 1]):.6g} "
                            f"(kappa -> infinity) between s = {stations[k] * length:.6g} and "
                            f"{stations[k + 1] * length:.6g} ({crossed.size} crossings of a multiple of 2 pi, the fold "
                            f"angle from {theta.min():.4g} to {theta.max():.4g}): the collocation equations hold "
                            f"at the stations only", status="fold_closing",
                            iterations=attempts[-1]["iterations"] if attempts else 0)
        error.attempts = list(attempts) + [{"method": "check", "status": "fold_closing", "iterations": 0,
                                            "wall_time_s": 0.0}]
        raise error


def result_from_vector(w, mesh: Mesh, problem: BistripProblem, info: SolverInfo, build_strips=True,
                       field_tolerance: float = 0.0, light: bool = False,
                       state: str = formulation.REGULAR) -> BistripResult:
    """The result of a collocation vector w (node values, then collocation values, in ``state``) on ``mesh``."""
    nx = STATE_SIZE if problem.ends == "paper" else STATE_SIZE + FRAME_SIZE
    n_nodes, n_colloc = mesh.intervals + 1, mesh.intervals * mesh.degree
    Xn = w[: nx * n_nodes].reshape(n_nodes, nx).T
    Xc = w[nx * n_nodes:].reshape(n_colloc, nx).T
    L = problem.parameters.length
    regular = None
    if state == formulation.REGULAR:  # κ, τ, m12, m22 from y; the strips' sides from the regular state
        regular = CollocationPolynomial(mesh, Xn, Xc, L)
        Xn = np.vstack([appendix_state(Xn[:STATE_SIZE], problem.parameters)[0], Xn[STATE_SIZE:]])
        Xc = np.vstack([appendix_state(Xc[:STATE_SIZE], problem.parameters)[0], Xc[STATE_SIZE:]])
        dense = AppendixInterpolant(regular, problem.parameters)
    else:
        dense = CollocationPolynomial(mesh, Xn, Xc, L)
    frame_dense = None
    if nx > STATE_SIZE:
        frames = Xn[STATE_SIZE:]
        frame_dense = CollocationPolynomial(mesh, Xn, Xc, L, rows=slice(STATE_SIZE, nx))
    else:  # the frames by the same collocation, for the end quantities in the fixed frame
        frames = collocation_frames(mesh, Xc, L)
    return assemble_result(mesh.nodes * L, Xn, problem, info, build_strips, dense=dense, frames=frames,
                           frame_dense=frame_dense, field_tolerance=field_tolerance, light=light, regular=regular)


def nlp_inputs(mesh: Mesh, problem: BistripProblem, initial_guess, state: str = formulation.REGULAR):
    """(w0, lower, p, ends) of the collocation NLP on ``mesh`` from a shape, a solution or an array: the initial
    point, the lower bounds (Appendix B: κ ≥ max|κgi| + margin; none for the regular state), the parameter
    vector and the end conditions (in ``state``)."""
    n_nodes, n_colloc = mesh.intervals + 1, mesh.intervals * mesh.degree
    s_nodes, s_colloc = _stations(mesh, problem.parameters.length)
    if isinstance(initial_guess, np.ndarray):  # in the state of the transcription
        guess = np.asarray(initial_guess, dtype=float)
        if guess.ndim != 2 or guess.shape[1] != n_nodes + n_colloc:
            raise SpecError("initial_guess", f"must have shape (8 or 20, {n_nodes + n_colloc}), got {guess.shape}")
        xn, xc = guess[:, :n_nodes], guess[:, n_nodes:]
    else:
        both = problem.guess_states(np.concatenate([s_nodes, s_colloc]), initial_guess, state)
        xn, xc = both[:, :n_nodes], both[:, n_nodes:]
    nx = STATE_SIZE if problem.ends == "paper" else STATE_SIZE + FRAME_SIZE
    if xn.shape[0] != nx:
        raise SpecError("initial_guess", f"has {xn.shape[0]} state entries, {problem.ends} ends need {nx}")
    ends = dataclasses.replace(problem.end_conditions(xn[:STATE_SIZE], xn[STATE_SIZE:] if nx > STATE_SIZE else None),
                               state=state)
    w0 = np.concatenate([xn.ravel(order="F"), xc.ravel(order="F")])
    lbw = formulation.lower_bounds(state, problem.parameters, nx, n_nodes + n_colloc)
    lower = np.concatenate([lbw[:, :n_nodes].ravel(order="F"), lbw[:, n_nodes:].ravel(order="F")])
    return w0, lower, problem.parameter_vector(), ends


# assemble_result and check_admissible: kept for callers that still import them from here
__all__ = ["MAX_INTERVALS", "METHODS", "assemble_result", "check_admissible", "nlp_inputs", "result_from_vector",
           "solve_options", "solve_problem"]


