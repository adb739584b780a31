"""Direct collocation of the bistrip BVP (eq:bvp) and its two solvers: IPOPT and damped Newton.

The two-point boundary-value problem uses the paper's end conditions: κa = κb, κ′a = −κ′b,
τa = ±τb, the global moments M1, M2 vanish at the start (this fixes m12, m22 there,
eq:globalmoment) and the internal force at the start is the applied force N0 in the crease's
Frenet frame. It is transcribed by direct collocation (``symfold.mechanics.collocation.Mesh``,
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

from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import (
    CURVATURE,
    CURVATURE_DERIVATIVE,
    FORCE,
    MULTIPLIERS,
    SUCCESS,
    TORSION,
    TORSION_ENDS,
    BistripParameters,
    BistripResult,
    frame_angles,
    global_moment,
)
from symfold.bistrip.strips import build_and_test_strips, projected_inflections
from symfold.errors import GeometryError, SolverError, SpecError
from symfold.generated import bistrip as generated_bistrip
from symfold.mechanics.collocation import Mesh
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


@lru_cache(maxsize=16)
def _equations(intervals: int, degree: int, scheme: str, grading: float = 0.0) -> _Equations:
    """Collocation of eq:bvp; p = (L, stiffnesses, geodesic data, N0, torsion sign) are NLP parameters."""
    nx = 8
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    w = ca.SX.sym("w", nx * (n_nodes + n_colloc))
    Xn = ca.reshape(w[: nx * n_nodes], nx, n_nodes)
    Xc = ca.reshape(w[nx * n_nodes:], nx, n_colloc)
    length = ca.SX.sym("length")
    params = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    force0 = ca.SX.sym("force0", 3)
    sign = ca.SX.sym("torsion_sign")
    p = ca.vertcat(length, params, geodesic, force0, sign)
    f = generated_bistrip.bistrip_rhs().map(n_colloc)
    F = length * f(Xc, ca.repmat(params, 1, n_colloc), ca.repmat(geodesic, 1, n_colloc))
    defects = mesh.defects(Xn, Xc, F)
    xa, xb = Xn[:, 0], Xn[:, -1]
    Ma = generated_bistrip.bistrip_global_moment()(xa, params, geodesic)
    bc = ca.vertcat(xa[CURVATURE] - xb[CURVATURE], xa[CURVATURE_DERIVATIVE] + xb[CURVATURE_DERIVATIVE],
                    xa[TORSION] - sign * xb[TORSION], Ma[0], Ma[1], xa[FORCE] - force0)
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
def _transcription(intervals: int, degree: int, scheme: str, objective_weight: float,
                   max_iterations: int = 300, hessian: str = "zero", tol: float = 1e-10,
                   grading: float = 0.0) -> _Transcription:
    """IPOPT on the collocation NLP (built once per mesh and options; loads and lengths are parameters)."""
    eq = _equations(intervals, degree, scheme, grading)
    # a small regularisation selects the smoothest of nearby solutions (zero weight: pure feasibility)
    curvature_slope = eq.F[CURVATURE_DERIVATIVE, :] / eq.length  # κ″ at the collocation points
    objective = (objective_weight * eq.mesh.integral(curvature_slope ** 2) if objective_weight
                 else ca.SX(0))
    nlp = {"x": eq.w, "p": eq.p, "f": objective, "g": eq.g}
    options = dict(IPOPT_OPTIONS, **{"ipopt.max_iter": int(max_iterations), "ipopt.tol": float(tol),
                                     "ipopt.acceptable_tol": max(float(tol), 1e-7)})
    if hessian == "zero" and not objective_weight:
        options["hess_lag"] = _zero_hessian(eq)
    solver = ca.nlpsol("bistrip", "ipopt", nlp, options)
    return _Transcription(eq.mesh, solver, eq.nx, eq.n_nodes, eq.n_colloc, int(eq.g.shape[0]))


@dataclass(frozen=True)
class _NewtonSystem:
    mesh: Mesh
    residual: object  # ca.Function (w, p) -> g
    residual_and_jacobian: object  # ca.Function (w, p) -> (g, dg/dw)
    jacobian_indices: np.ndarray  # CCS row indices of dg/dw
    jacobian_pointers: np.ndarray  # CCS column pointers
    nx: int
    n_nodes: int
    n_colloc: int


@lru_cache(maxsize=16)
def _newton_system(intervals: int, degree: int, scheme: str, grading: float = 0.0) -> _NewtonSystem:
    """The square collocation system and its sparse Jacobian as SX Functions (built once per mesh)."""
    eq = _equations(intervals, degree, scheme, grading)
    if eq.g.shape[0] != eq.w.shape[0]:  # pragma: no cover - the transcription is square by construction
        raise SolverError("the collocation system is not square", status="not_square")
    jacobian = ca.jacobian(eq.g, eq.w)
    pattern = jacobian.sparsity()
    colind, row = pattern.get_ccs()
    residual = ca.Function("bistrip_collocation_residual", [eq.w, eq.p], [eq.g])
    # the Jacobian's nonzeros as one dense column (CCS order): cheap to hand to scipy's sparse LU
    both = ca.Function("bistrip_collocation_newton", [eq.w, eq.p], [eq.g, ca.vertcat(*jacobian.nonzeros())])
    return _NewtonSystem(eq.mesh, residual, both, np.asarray(row), np.asarray(colind), eq.nx, eq.n_nodes,
                         eq.n_colloc)


def _damped_newton(system: _NewtonSystem, w0, p, lower, tol=1e-10, max_iterations=60):
    """Newton's method on g(w) = 0 with a backtracking line search on |g| that keeps w ≥ lower.

    Returns (w, iterations, status); status "Solve_Succeeded" when max|g| ≤ tol.
    """
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu

    n = w0.size
    finite_lower = np.isfinite(lower)

    # evaluate through CasADi's buffer interface: inputs and outputs are numpy arrays, no DM copies
    arg_w, arg_p = np.zeros(n), np.ascontiguousarray(p, dtype=float)
    out_g, out_nz = np.zeros(n), np.zeros(system.jacobian_indices.size)
    buffer, trigger = system.residual_and_jacobian.buffer()
    buffer.set_arg(0, memoryview(arg_w))
    buffer.set_arg(1, memoryview(arg_p))
    buffer.set_res(0, memoryview(out_g))
    buffer.set_res(1, memoryview(out_nz))

    def evaluate(w):
        arg_w[:] = w
        trigger()
        return out_g.copy(), out_nz.copy()

    w = np.array(w0, dtype=float)
    g, nonzeros = evaluate(w)
    norm = float(np.linalg.norm(g))
    for iteration in range(max_iterations + 1):
        if not np.isfinite(norm):
            return w, iteration, "Invalid_Number_Detected"
        if np.max(np.abs(g)) <= tol:
            return w, iteration, "Solve_Succeeded"
        if iteration == max_iterations:
            break
        matrix = csc_matrix((nonzeros, system.jacobian_indices, system.jacobian_pointers), shape=(n, n))
        try:
            with np.errstate(all="ignore"):
                # natural column order: the collocation Jacobian is nearly block-banded (little fill-in)
                step = splu(matrix, permc_spec="NATURAL").solve(-g)
        except RuntimeError:
            return w, iteration, "Singular_Jacobian"
        if not np.all(np.isfinite(step)):
            return w, iteration, "Singular_Jacobian"
        t = 1.0
        # the largest step keeping the bounded states (κ) inside κ ≥ lower (fraction to the boundary)
        moving_down = finite_lower & (step < 0)
        if np.any(moving_down):
            room = (w[moving_down] - lower[moving_down]) / -step[moving_down]
            t = min(1.0, 0.99 * float(np.min(room)))
        while t > 1e-6:
            trial = w + t * step
            trial_g, trial_nonzeros = evaluate(trial)
            trial_norm = float(np.linalg.norm(trial_g))
            if np.isfinite(trial_norm) and trial_norm <= (1.0 - 1e-4 * t) * norm:
                break
            t *= 0.5
        else:
            return w, iteration, "Line_Search_Failed"
        w, g, nonzeros, norm = trial, trial_g, trial_nonzeros, trial_norm
    return w, max_iterations, "Maximum_Iterations_Exceeded"


METHODS = ("ipopt", "newton", "auto")


def _stations(mesh: Mesh, length: float):
    return mesh.nodes * length, mesh.collocation_stations.reshape(-1) * length


def solve_bistrip(applied_force, torsion_ends: str = "same", parameters: BistripParameters | None = None,
                  nodes: int = 40, degree: int = 5, scheme: str = "legendre",
                  initial_guess: InitialGuess | np.ndarray | None = None, objective_weight: float = 0.0,
                  build_strips: bool = True, max_iterations: int = 300, method: str = "ipopt",
                  tol: float = 1e-10, hessian: str = "zero", grading: float = 0.0) -> BistripResult:
    """Solve the bistrip BVP (eq:bvp) with N(0) = N0 in the crease frame, by collocation.

    ``method``: "ipopt" (default: the collocation equations as a constrained NLP, κ ≥ max|κgi| +
    margin as bounds), "newton" (damped Newton on the same square system, κ kept above its bound),
    "auto" (IPOPT, then Newton from the same guess if IPOPT does not converge). Both stop at
    max|collocation residual| ≤ ``tol`` (IPOPT: its tol). ``hessian``: "zero" (see _zero_hessian) or
    "exact" (CasADi's exact Lagrangian Hessian; always used with ``objective_weight`` > 0).
    ``grading`` ∈ [0, 1) clusters the mesh points towards both ends (``Mesh.grading``).
    """
    parameters = parameters or BistripParameters()
    applied_force = _check_force(applied_force)
    if torsion_ends not in TORSION_ENDS:
        raise SpecError("torsion_ends", f"must be 'same' or 'opposite', got {torsion_ends!r}")
    if not (isinstance(nodes, (int, np.integer)) and nodes >= 4):
        raise SpecError("nodes", f"must be an integer >= 4, got {nodes!r}")
    if method not in METHODS:
        raise SpecError("method", f"must be one of {', '.join(METHODS)}, got {method!r}")
    if hessian not in HESSIANS:
        raise SpecError("hessian", f"must be one of {', '.join(HESSIANS)}, got {hessian!r}")
    if not (np.isfinite(tol) and tol > 0):
        raise SpecError("tol", f"must be positive, got {tol!r}")
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise SpecError("max_iterations", f"must be a positive integer, got {max_iterations!r}")
    if objective_weight and method == "newton":
        raise SpecError("method", "a regularised objective (objective_weight > 0) needs method 'ipopt'")
    if objective_weight:
        method, hessian = "ipopt", "exact"
    if not (isinstance(grading, (int, float, np.floating)) and np.isfinite(grading) and 0.0 <= grading < 1.0):
        raise SpecError("grading", f"must be a number in [0, 1), got {grading!r}")
    grading = float(grading)
    eq = _equations(int(nodes), int(degree), scheme, grading)
    mesh = eq.mesh
    L = parameters.length
    s_nodes, _ = _stations(mesh, L)
    w0, lower, p = _nlp_inputs(eq, applied_force, torsion_ends, parameters, initial_guess)
    order = {"ipopt": ("ipopt",), "newton": ("newton",), "auto": ("ipopt", "newton")}[method]
    attempts, setup, wall, w, used = [], 0.0, 0.0, None, ""
    for attempt in order:
        t_build = time.perf_counter()
        if attempt == "ipopt":  # SX functions and the nlpsol are built once per mesh and cached
            tr = _transcription(int(nodes), int(degree), scheme, float(objective_weight), int(max_iterations),
                                hessian, float(tol), grading)
        else:
            system = _newton_system(int(nodes), int(degree), scheme, grading)
        start = time.perf_counter()
        setup += start - t_build
        if attempt == "ipopt":
            sol = tr.solver(x0=w0, p=p, lbx=lower, ubx=np.inf, lbg=0.0, ubg=0.0)
            stats = tr.solver.stats()
            status = stats.get("return_status", "unknown")
            iterations = int(stats.get("iter_count", -1))
            w_try = np.array(sol["x"]).ravel()
        else:
            w_try, iterations, status = _damped_newton(system, w0, p, lower, tol=tol,
                                                        max_iterations=min(int(max_iterations), 60))
        elapsed = time.perf_counter() - start
        wall += elapsed
        attempts.append({"method": attempt, "status": status, "iterations": iterations, "wall_time_s": elapsed})
        if status in SUCCESS:
            w, used = w_try, {"ipopt": f"IPOPT ({hessian} Hessian)", "newton": "Newton"}[attempt]
            break
    if w is None:
        raise SolverError("the bistrip boundary-value problem did not converge ("
                          + "; ".join(f"{a['method']}: {a['status']}" for a in attempts) + ")",
                          status=attempts[-1]["status"], iterations=attempts[-1]["iterations"],
                          hint="another initial guess (--guess-torsion, --guess-curvature), more --nodes, "
                               "or a smaller force")
    residual = np.asarray(_newton_residual(int(nodes), int(degree), scheme, grading)(w, p)).ravel()
    violation = float(np.max(np.abs(residual)))
    if not violation <= max(100 * tol, 1e-7):  # IPOPT's acceptable level at most; never a loose shape
        raise SolverError(f"the solver reported {attempts[-1]['status']} but the collocation residual is "
                          f"{violation:.3g}", status="residual_too_large", iterations=attempts[-1]["iterations"])
    Xn = w[: eq.nx * eq.n_nodes].reshape(eq.n_nodes, eq.nx).T
    Xc = w[eq.nx * eq.n_nodes:].reshape(eq.n_colloc, eq.nx).T
    info = SolverInfo(status=attempts[-1]["status"], success=True, iterations=attempts[-1]["iterations"],
                      wall_time_s=wall, nodes=int(nodes),
                      extra={"method": f"collocation ({scheme}, degree {degree}) + {used}",
                             "constraint_violation": violation,
                             "attempts": attempts, "tol": tol, "setup_time_s": setup})
    return assemble_result(s_nodes, Xn, applied_force, torsion_ends, parameters, info, build_strips,
                           dense=lambda st: mesh.interpolate(Xn, Xc, np.asarray(st) / L))


def _nlp_inputs(eq: _Equations, applied_force, torsion_ends, parameters: BistripParameters, initial_guess):
    """The initial point w0, the lower bounds (κ ≥ max|κgi| + margin) and the parameter vector p of the
    collocation NLP on the mesh of ``eq``."""
    s_nodes, s_colloc = _stations(eq.mesh, parameters.length)
    if isinstance(initial_guess, BistripResult):  # continuation from another solution (e.g. a coarser mesh)
        xn, xc = initial_guess.states_at(s_nodes), initial_guess.states_at(s_colloc)
    elif isinstance(initial_guess, np.ndarray):
        guess = np.asarray(initial_guess, dtype=float)
        if guess.shape != (8, eq.n_nodes + eq.n_colloc):
            raise SpecError("initial_guess", f"must have shape (8, {eq.n_nodes + eq.n_colloc}), got {guess.shape}")
        xn, xc = guess[:, : eq.n_nodes], guess[:, eq.n_nodes:]
    else:
        guess_shape = initial_guess or InitialGuess()
        xn = guess_shape.states(s_nodes, parameters, applied_force)
        xc = guess_shape.states(s_colloc, parameters, applied_force)
    w0 = np.concatenate([xn.ravel(order="F"), xc.ravel(order="F")])
    lbw = np.full((eq.nx, eq.n_nodes + eq.n_colloc), -np.inf)
    lbw[CURVATURE] = parameters.minimum_curvature
    lower = _flatten_bounds(lbw, eq)
    p = np.concatenate([[parameters.length], parameters.vector, parameters.geodesic, applied_force,
                        [TORSION_ENDS[torsion_ends]]])
    return w0, lower, p


@lru_cache(maxsize=16)
def _newton_residual(intervals: int, degree: int, scheme: str, grading: float = 0.0):
    eq = _equations(intervals, degree, scheme, grading)
    return ca.Function("bistrip_collocation_residual", [eq.w, eq.p], [eq.g])


def _flatten_bounds(lb, tr):
    return np.concatenate([lb[:, : tr.n_nodes].ravel(order="F"), lb[:, tr.n_nodes:].ravel(order="F")])


def _check_force(applied_force):
    try:
        force = np.array([float(v) for v in applied_force], dtype=float)
    except (TypeError, ValueError):
        raise SpecError("force", f"must be three numbers N1,N2,N3, got {applied_force!r}") from None
    if force.shape != (3,) or not np.all(np.isfinite(force)):
        raise SpecError("force", f"must be three finite numbers N1,N2,N3, got {applied_force!r}")
    return force


def check_admissible(s, X, parameters: BistripParameters):
    """Raise GeometryError at the first station with κ ≤ |κgi| or α1 ≈ α2 (singular system)."""
    kappa = X[CURVATURE]
    for i, g in enumerate(parameters.geodesic_curvatures):
        bad = np.flatnonzero(kappa <= abs(g))
        if bad.size:
            raise GeometryError(f"geodesic curvature |kappa_g{i + 1}| = {abs(g):.6g} is above the crease "
                                f"curvature {kappa[bad[0]]:.6g}", station=float(s[bad[0]]), field="curvature")
    alpha = frame_angles(X, parameters)
    gap = np.abs(np.sin(alpha[1] - alpha[0]))
    bad = np.flatnonzero(gap < 1e-8)
    if bad.size:
        raise GeometryError("alpha1 = alpha2: the bistrip system is singular (it divides by sin(alpha2 - alpha1))",
                            station=float(s[bad[0]]), field="geodesic_curvatures")
    return alpha


def assemble_result(s, X, applied_force, torsion_ends, parameters, info, build_strips=True, dense=None):
    """Package a solved state X (8, n) at stations s: rebuild the crease and the strips."""
    from symfold.geometry.frenet import integrate_frenet

    alpha = check_admissible(s, X, parameters)
    M = global_moment(X, parameters).T
    if dense is None:
        curve = integrate_frenet(s, X[CURVATURE], X[TORSION])
        shape_points = curve.position
    else:  # integrate on a finer grid sampled from the solution's own interpolant
        refine = 8  # every interval [s_k, s_k+1] in 8 equal parts: the mesh points are every 8th point
        s = np.asarray(s, dtype=float)
        fine = np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(refine)[None, :] / refine).ravel(), s[-1])
        values = dense(fine)
        fine_curve = integrate_frenet(fine, values[CURVATURE], values[TORSION])
        shape_points = fine_curve.position  # the shape test uses the finely sampled crease
        pick = np.arange(0, fine.size, refine)
        curve = dataclasses.replace(
            fine_curve, s=fine[pick], position=fine_curve.position[pick], tangent=fine_curve.tangent[pick],
            normal=fine_curve.normal[pick], binormal=fine_curve.binormal[pick],
            curvature=fine_curve.curvature[pick], torsion=fine_curve.torsion[pick])
        curve = dataclasses.replace(curve, s=np.asarray(s, dtype=float))
    report = {
        "global_moment_start": M[0].tolist(),
        "global_moment_end": M[-1].tolist(),
        "torsion_range": [float(X[TORSION].min()), float(X[TORSION].max())],
        "torsion_changes_sign": bool(X[TORSION].min() < 0 < X[TORSION].max()),
        "curvature_range": [float(X[CURVATURE].min()), float(X[CURVATURE].max())],
        "min_curvature_margin": float(X[CURVATURE].min() - max(abs(g) for g in parameters.geodesic_curvatures)),
        "projected_inflections": projected_inflections(shape_points),
    }
    surfaces_intersect, strips = False, ()
    if build_strips:
        strip_curve, strip_X, strip_alpha = curve, X, alpha
        if dense is not None:
            # strips on a uniform grid 4x finer than the mesh, sampled from the solution's own
            # interpolant: the intersection test then does not depend on how the mesh is graded
            strip_s = np.linspace(float(s[0]), float(s[-1]), 4 * (len(s) - 1) + 1)
            strip_X = np.asarray(dense(strip_s), dtype=float)
            strip_alpha = check_admissible(strip_s, strip_X, parameters)
            strip_curve = integrate_frenet(strip_s, strip_X[CURVATURE], strip_X[TORSION])
        surfaces_intersect, strips, strip_report = build_and_test_strips(strip_curve, strip_X, strip_alpha,
                                                                         parameters)
        report.update(strip_report)
    return BistripResult(
        s=np.asarray(s), curvature=X[CURVATURE].copy(), curvature_derivative=X[CURVATURE_DERIVATIVE].copy(),
        torsion=X[TORSION].copy(), m12=X[MULTIPLIERS[0]].copy(), m22=X[MULTIPLIERS[1]].copy(),
        force=X[FORCE].T.copy(), global_moment=M, alpha=alpha.T,
        crease_xyz=curve.position, surfaces_intersect=bool(surfaces_intersect),
        applied_force=tuple(float(v) for v in applied_force), torsion_ends=torsion_ends,
        parameters=parameters, solver=info, report=report, strips=strips, interpolant=dense)

