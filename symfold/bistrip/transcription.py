"""Direct collocation of the bistrip BVP (eq:bvp) and its two solvers: IPOPT and damped Newton.

The two-point boundary-value problem uses the paper's end conditions: κa = κb, κ′a = −κ′b,
τa = ±τb, the global moments M1, M2 vanish at the start (this fixes m12, m22 there,
eq:globalmoment) and the internal force at the start is the applied force N0 in the crease's
Frenet frame. It is transcribed by direct collocation (``symfold.numerics.collocation.Mesh``,
arclength scaled to [0, 1] so one set of equations serves every length) and solved by IPOPT as a
constrained NLP (κ ≥ max|κgi| + margin as bounds, zero objective); damped Newton on the same square
system is the second solver (``method="newton"``, or "auto" as a fallback). The crease is rebuilt by
integrating the Frenet–Serret equations; the strips are narrow developable surfaces from the
geometry pipeline, tested for mutual intersection (``symfold.bistrip.strips``).
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold import validate
from symfold.bistrip import formulation
from symfold.bistrip.assemble import CollocationPolynomial, assemble_result, check_admissible, collocation_frames
from symfold.bistrip.ends import FRAME_SIZE, PAPER, STATE_SIZE, EndConditions
from symfold.bistrip.ends import conditions as end_conditions
from symfold.bistrip.jacobian import CollocationJacobian, parameter_symbols
from symfold.bistrip.model import (
    CURVATURE_DERIVATIVE,
    SUCCESS,
    BistripResult,
)
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.regular import AppendixInterpolant, appendix_state
from symfold.errors import SolverError, SpecError
from symfold.numerics.collocation import SCHEMES, Mesh
from symfold.numerics.deflation import fraction_to_boundary
from symfold.results import SolverInfo


@dataclass(frozen=True)
class _Equations:
    """The collocation equations g(w; p) = 0 on s/L ∈ [0, 1] (symbolic, built once per mesh)."""

    mesh: Mesh
    w: object
    p: object
    g: object
    F: object
    length: object
    nx: int
    n_nodes: int
    n_colloc: int


@lru_cache(maxsize=32)
def _equations(intervals: int, degree: int, scheme: str, grading: float = 0.0,
               ends: EndConditions = PAPER) -> _Equations:
    """Collocation of eq:bvp with the given end conditions (``symfold.bistrip.ends``) in their state
    (``ends.state``: the regular y or Appendix B's x, ``symfold.bistrip.formulation``); p = (L, stiffnesses,
    geodesic data, N0, torsion sign, end data) are NLP parameters. Pinned and clamped ends carry the
    fixed-frame kinematics (frame and position, 12 more states) along the crease."""
    nx = ends.state_size
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    w = ca.SX.sym("w", nx * (n_nodes + n_colloc))
    Xn = ca.reshape(w[: nx * n_nodes], nx, n_nodes)
    Xc = ca.reshape(w[nx * n_nodes:], nx, n_colloc)
    p, part = parameter_symbols()
    length, params, geodesic, force0 = part["length"], part["parameters"], part["geodesic"], part["force0"]
    sign, data = part["torsion_sign"], part["end_data"]
    f = formulation.mapped_rhs(ends.state, nx, n_colloc)
    F = length * f(Xc, ca.repmat(params, 1, n_colloc), ca.repmat(geodesic, 1, n_colloc))
    defects = mesh.defects(Xn, Xc, F)
    bc = end_conditions(ends, Xn[:, 0], Xn[:, -1], params, geodesic, force0, sign, data)
    g = ca.vertcat(defects, bc)
    return _Equations(mesh, w, p, g, F, length, nx, n_nodes, n_colloc)


@dataclass(frozen=True)
class _Transcription:
    mesh: Mesh
    solver: object
    nx: int
    n_nodes: int
    n_colloc: int
    n_constraints: int


HESSIANS = ("zero", "exact")


#: IPOPT settings for the square collocation system (measured in docs/bistrip.md, "Why these settings"):
#: * ``max_soc = 0``: second-order corrections, computed where the Jacobian is nearly singular (far
#:   guesses), were cut by the fraction-to-boundary rule to steps of ~1e-7 and sent IPOPT into
#:   restoration (mode 4 failed from its preset guess; converges in 10 iterations without them);
#: * ``theta_max_fact = 1``: with a zero objective the filter accepts a step that raises the constraint
#:   violation whenever the barrier term decreases; capping the violation at max(1, θ0) stops the
#:   drift (modes 3 and 6 failed without it);
#: * ``mumps_scaling = 0``: MUMPS's default scaling degraded the factorisation (as for buckling.py).
IPOPT_OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-10,
                 "ipopt.acceptable_tol": 1e-7, "ipopt.mu_strategy": "monotone", "ipopt.mu_init": 0.1,
                 "ipopt.max_soc": 0, "ipopt.theta_max_fact": 1.0, "ipopt.mumps_scaling": 0}


def _zero_hessian(eq: _Equations) -> ca.Function:
    """A structurally empty Lagrangian Hessian for the zero-objective collocation NLP.

    The NLP is square (as many equations as unknowns) with a zero objective, so IPOPT's primal step
    solves J dw = −g whatever the Hessian block of its KKT matrix; at a solution with inactive bounds
    the multipliers of J^T λ = z vanish, so the exact Hessian Σ λi ∇²gi is zero there as well. Leaving
    it out halves the cost of an iteration (docs/bistrip.md) and changes no iterate's primal part.
    """
    n = int(eq.w.shape[0])
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", int(eq.g.shape[0]))
    return ca.Function("nlp_hess_l", [eq.w, eq.p, lam_f, lam_g], [ca.SX(n, n)],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])


@lru_cache(maxsize=16)
def _residual_and_blocks(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                         ends: EndConditions = PAPER) -> tuple:
    """The collocation residual g(w; p) as an SX Function and its block-assembled Jacobian (once per mesh)."""
    eq = _equations(intervals, degree, scheme, grading, ends)
    return (ca.Function("bistrip_collocation_residual", [eq.w, eq.p], [eq.g]),
            CollocationJacobian(eq.mesh, eq.nx, ends))


@lru_cache(maxsize=16)
def _transcription(intervals: int, degree: int, scheme: str, objective_weight: float,
                   max_iterations: int = 300, hessian: str = "zero", tol: float = 1e-10,
                   grading: float = 0.0, ends: EndConditions = PAPER) -> _Transcription:
    """IPOPT on the collocation NLP (built once per mesh and options; loads and lengths are parameters)."""
    eq = _equations(intervals, degree, scheme, grading, ends)
    # a small regularisation selects the smoothest of nearby solutions (zero weight: pure feasibility)
    curvature_slope = eq.F[CURVATURE_DERIVATIVE, :] / eq.length  # κ″ at the collocation points
    objective = (objective_weight * eq.mesh.integral(curvature_slope ** 2) if objective_weight
                 else ca.SX(0))
    nlp = {"x": eq.w, "p": eq.p, "f": objective, "g": eq.g}
    options = dict(IPOPT_OPTIONS, **{"ipopt.max_iter": int(max_iterations), "ipopt.tol": float(tol),
                                     "ipopt.acceptable_tol": max(float(tol), 1e-7)})
    if hessian == "zero" and not objective_weight:
        # the feasibility NLP over a call of the residual function, with the constraint Jacobian from
        # per-point blocks (symfold.bistrip.jacobian): the symbolic Jacobian of the whole mesh that nlpsol
        # forms for an SX problem took most of the set-up (0.97 s at 40 intervals, now 0.43 s)
        residual, jacobian = _residual_and_blocks(intervals, degree, scheme, grading, ends)
        w, p = ca.MX.sym("x", eq.w.shape[0]), ca.MX.sym("p", eq.p.shape[0])
        nlp = {"x": w, "p": p, "f": ca.MX(0), "g": residual(w, p)}
        options["jac_g"] = jacobian.function(residual)
        options["hess_lag"] = _zero_hessian(eq)
    solver = ca.nlpsol("bistrip", "ipopt", nlp, options)
    return _Transcription(eq.mesh, solver, eq.nx, eq.n_nodes, eq.n_colloc, int(eq.g.shape[0]))


@dataclass(frozen=True)
class _NewtonSystem:
    mesh: Mesh
    residual: object  # ca.Function (w, p) -> g
    residual_and_jacobian: object  # (w, p) -> (g, nonzeros of dg/dw), numpy
    jacobian_indices: np.ndarray  # CCS row indices of dg/dw
    jacobian_pointers: np.ndarray  # CCS column pointers
    nx: int
    n_nodes: int
    n_colloc: int
    parameter_derivative: object = None  # (w, p, dp) -> (dg/dp) dp, for continuation in the load
    jacobian: CollocationJacobian | None = None  # (w, p) -> the nonzeros of dg/dw alone


@lru_cache(maxsize=16)
def _newton_system(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                   ends: EndConditions = PAPER) -> _NewtonSystem:
    """The square collocation system (an SX Function) and its sparse Jacobian assembled from per-point blocks
    (``symfold.bistrip.jacobian``), built once per mesh."""
    eq = _equations(intervals, degree, scheme, grading, ends)
    if eq.g.shape[0] != eq.w.shape[0]:  # pragma: no cover - the transcription is square by construction
        raise SolverError("the collocation system is not square", status="not_square")
    residual, jacobian = _residual_and_blocks(intervals, degree, scheme, grading, ends)
    return _NewtonSystem(eq.mesh, residual, _ResidualAndJacobian(residual, jacobian), jacobian.indices,
                         jacobian.pointers, eq.nx, eq.n_nodes, eq.n_colloc, _LoadDerivative(eq), jacobian)


class _LoadDerivative:
    """(w, p, dp) -> (dg/dp) dp, built on first use (only continuation needs it; 0.16 s at 80 intervals)."""

    def __init__(self, eq: _Equations):
        self._eq, self._function = eq, None

    def __call__(self, w, p, direction):
        if self._function is None:
            eq = self._eq
            dp = ca.SX.sym("dp", eq.p.shape[0])
            self._function = ca.Function("bistrip_collocation_load_derivative", [eq.w, eq.p, dp],
                                         [ca.jtimes(eq.g, eq.p, dp)])
        return self._function(w, p, direction)


class _ResidualAndJacobian:
    """(w, p) -> (g, the nonzeros of dg/dw in compressed-column order), as numpy arrays."""

    def __init__(self, residual: ca.Function, jacobian: CollocationJacobian):
        self.residual, self.jacobian = residual, jacobian

    def __call__(self, w, p):
        return np.asarray(self.residual(w, p)).ravel(), self.jacobian(w, p)


def collocation_system(intervals: int, degree: int, scheme: str = "legendre", grading: float = 0.0,
                       ends: EndConditions = PAPER) -> _NewtonSystem:
    """The square collocation system g(w; p) = 0 of these end conditions (and their state) with its sparse
    Jacobian, built once per mesh: what damped Newton, the load continuation and deflation solve."""
    return _newton_system(intervals, degree, scheme, float(grading), ends)


def damped_newton(system: _NewtonSystem, w0, p, lower, tol=1e-10, max_iterations=60, min_iterations=0):
    """Newton's method on g(w) = 0 with a backtracking line search on |g| that keeps w ≥ lower.

    Returns (w, iterations, status); status "Solve_Succeeded" when max|g| ≤ tol.
    """
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu

    n = w0.size

    def residual(w):
        return np.asarray(system.residual(w, p)).ravel()

    w = np.array(w0, dtype=float)
    g = residual(w)
    norm = float(np.linalg.norm(g))
    for iteration in range(max_iterations + 1):
        if not np.isfinite(norm):
            return w, iteration, "Invalid_Number_Detected"
        if np.max(np.abs(g)) <= tol and iteration >= min_iterations:
            return w, iteration, "Solve_Succeeded"
        if iteration == max_iterations:
            break
        nonzeros = system.jacobian(w, p)
        matrix = csc_matrix((nonzeros, system.jacobian_indices, system.jacobian_pointers), shape=(n, n))
        try:
            with np.errstate(all="ignore"):
                # natural column order: the collocation Jacobian is nearly block-banded (little fill-in)
                step = splu(matrix, permc_spec="NATURAL").solve(-g)
        except RuntimeError:
            return w, iteration, "Singular_Jacobian"
        if not np.all(np.isfinite(step)):
            return w, iteration, "Singular_Jacobian"
        # the largest step keeping the bounded states (κ) inside κ ≥ lower (fraction to the boundary)
        t = fraction_to_boundary(w, step, lower)
        while t > 1e-6:
            trial = w + t * step
            trial_g = residual(trial)
            trial_norm = float(np.linalg.norm(trial_g))
            if np.isfinite(trial_norm) and trial_norm <= (1.0 - 1e-4 * t) * norm:
                break
            t *= 0.5
        else:
            return w, iteration, "Line_Search_Failed"
        w, g, norm = trial, trial_g, trial_norm
    return w, max_iterations, "Maximum_Iterations_Exceeded"


METHODS = ("ipopt", "newton", "auto", "fatrop")
CONTINUATION = ("auto", "never", "always")


def _stations(mesh: Mesh, length: float):
    return mesh.nodes * length, mesh.collocation_stations.reshape(-1) * length


def solve_options(nodes=40, degree=5, scheme="legendre", method="ipopt", hessian="zero", solver_tol=1e-10,
                  max_iterations=300, objective_weight=0.0, grading=0.0) -> dict:
    """The checked mesh and solver options of :func:`solve_problem`."""
    from symfold.bistrip.accuracy import MAX_INTERVALS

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
                  min_newton_iterations=0, state: str = formulation.REGULAR) -> BistripResult:
    """Solve a :class:`BistripProblem` on one collocation mesh from ``initial_guess`` (checked options).

    An acceptable (not optimal) IPOPT stop is kept only when the collocation residual meets the limit
    (max(100 solver_tol, 1e-7)); otherwise Newton polishes from it. When every attempt fails on a mesh of
    32 or more intervals, the problem is solved on a quarter of the intervals and Newton refines that
    solution to this mesh (``coarse_retry``). ``state``: the unknowns, the regular y (default) or Appendix B's
    x (``symfold.bistrip.formulation``; kept as a cross-check of the regular solver).
    """
    formulation.check_state(state)
    try:
        return _solve_on_mesh(problem, nodes, degree, scheme, method, hessian, solver_tol, max_iterations,
                              objective_weight, grading, initial_guess, build_strips, min_newton_iterations, state)
    except SolverError as failure:
        if not coarse_retry or nodes < 32:
            raise
        coarse_nodes = max(8, nodes // 4)
        options = {"nodes": coarse_nodes, "degree": degree, "scheme": scheme, "method": method, "hessian": hessian,
                   "solver_tol": solver_tol, "max_iterations": max_iterations,
                   "objective_weight": objective_weight, "grading": grading}
        try:
            coarse = solve_problem(problem, initial_guess=initial_guess, build_strips=False, state=state, **options)
            result = _solve_on_mesh(problem, nodes, degree, scheme, "newton", hessian, solver_tol, max_iterations,
                                    objective_weight, grading, coarse, build_strips, state=state)
        except SolverError:
            raise failure from None
        attempts = list(getattr(failure, "attempts", [])) + [
            {"method": f"{coarse_nodes} intervals, then newton", "status": result.solver.status,
             "iterations": result.solver.iterations, "wall_time_s": result.solver.wall_time_s}]
        method_text = result.solver.extra["method"] + f" from a {coarse_nodes}-interval solution"
        return dataclasses.replace(result, solver=dataclasses.replace(
            result.solver, extra={**result.solver.extra, "attempts": attempts, "method": method_text}))


def _solve_on_mesh(problem, nodes, degree, scheme, method, hessian, tol, max_iterations, objective_weight, grading,
                   initial_guess, build_strips, min_newton_iterations=0, state=formulation.REGULAR) -> BistripResult:
    mesh = Mesh(intervals=nodes, degree=degree, scheme=scheme, length=1.0, grading=grading)
    w0, lower, p, ends = _nlp_inputs(mesh, problem, initial_guess, state)
    order = {"ipopt": ("ipopt",), "newton": ("newton",), "auto": ("ipopt", "newton"), "fatrop": ("fatrop",)}[method]
    attempts, setup, wall, w, used = [], 0.0, 0.0, None, ""
    for attempt in order:
        t_build = time.perf_counter()
        if attempt == "ipopt":  # SX functions and the nlpsol are built once per mesh and cached
            tr = _transcription(nodes, degree, scheme, objective_weight, max_iterations, hessian, tol, grading, ends)
        elif attempt == "fatrop":
            from symfold.bistrip.fatrop import solve_stage, stage_nlp

            staged = stage_nlp(nodes, degree, scheme, grading, ends, max_iterations, tol)
        else:
            system = _newton_system(nodes, degree, scheme, grading, ends)
        start = time.perf_counter()
        setup += start - t_build
        if attempt == "ipopt":
            sol = tr.solver(x0=w0, p=p, lbx=lower, ubx=np.inf, lbg=0.0, ubg=0.0)
            stats = tr.solver.stats()
            status = stats.get("return_status", "unknown")
            iterations = int(stats.get("iter_count", -1))
            w_try = np.array(sol["x"]).ravel()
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
            polish = _newton_system(nodes, degree, scheme, grading, ends)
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
    residual = np.asarray(_newton_residual(nodes, degree, scheme, grading, ends)(w, p)).ravel()
    violation = float(np.max(np.abs(residual)))
    if not violation <= max(100 * tol, 1e-7):  # IPOPT's acceptable level at most; never a loose shape
        error = SolverError(f"the solver reported {attempts[-1]['status']} but the collocation residual is "
                            f"{violation:.3g}", status="residual_too_large", iterations=attempts[-1]["iterations"])
        error.attempts = attempts + [{"method": "check", "status": f"residual {violation:.3g}", "iterations": 0,
                                      "wall_time_s": 0.0}]
        raise error
    info = SolverInfo(status=attempts[-1]["status"], success=True, iterations=attempts[-1]["iterations"],
                      wall_time_s=wall, nodes=nodes,
                      extra={"method": f"collocation ({scheme}, degree {degree}) + {used}", "degree": degree,
                             "grading": grading, "constraint_violation": violation, "end_conditions": ends.kind,
                             "state": ends.state,
                             "attempts": attempts, "solver_tol": tol, "setup_time_s": setup})
    return result_from_vector(w, mesh, problem, info, build_strips, state=ends.state)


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


def _nlp_inputs(mesh: Mesh, problem: BistripProblem, initial_guess, state: str = formulation.REGULAR):
    """The initial point w0, the lower bounds (Appendix B: κ ≥ max|κgi| + margin; none for the regular
    state), the parameter vector p and the end conditions of the collocation NLP on ``mesh``."""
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


@lru_cache(maxsize=16)
def _newton_residual(intervals: int, degree: int, scheme: str, grading: float = 0.0, ends: EndConditions = PAPER):
    eq = _equations(intervals, degree, scheme, grading, ends)
    return ca.Function("bistrip_collocation_residual", [eq.w, eq.p], [eq.g])


# kept for callers that still import them from here
__all__ = ["METHODS", "assemble_result", "check_admissible", "solve_problem"]


