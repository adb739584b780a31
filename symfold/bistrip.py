"""Bistrip model of a curved-crease origami at large deformation (Section 4, Appendix B, eq:bvp).

The crease is one rod made of two anisotropic Kirchhoff rods (the strips) that share its centreline.
Its state x = (κ, κ′, τ, m12, m22, N1, N2, N3) obeys the first-order system derived in
``derivations/bistrip.py`` (emitted as ``generated.bistrip.bistrip_rhs``). The two-point boundary-value
problem uses the paper's end conditions: κa = κb, κ′a = −κ′b, τa = ±τb, the global moments M1, M2
vanish at the start (this fixes m12, m22 there, eq:globalmoment) and the internal force at the start is
the applied force N0 in the crease's Frenet frame. It is transcribed by direct collocation
(``symfold.collocation.Mesh``, arclength scaled to [0, 1] so one set of equations serves every length)
and solved by IPOPT as a constrained NLP (κ ≥ max|κgi| + margin as bounds, zero objective); damped
Newton on the same square system is the second solver (``method="newton"``, or "auto" as a fallback). The crease is rebuilt by
integrating the Frenet–Serret equations; the strips are narrow developable surfaces from the
geometry pipeline, tested for mutual intersection.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold.collocation import Mesh
from symfold.errors import GeometryError, SolverError, SpecError
from symfold.generated import bistrip as generated_bistrip
from symfold.results import SolverInfo, to_json

STATE_NAMES = ("curvature", "curvature_derivative", "torsion", "m12", "m22", "N1", "N2", "N3")
TORSION_ENDS = {"same": 1.0, "opposite": -1.0}
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level", "Feasible_Point_Found")


@dataclass(frozen=True)
class BistripParameters:
    """Geometry and stiffness of the bistrip (Appendix B); the paper leaves all but EI = GJ = 1 open."""

    length: float = 7.9  # about a semicircle of the unloaded crease (κ ≈ 0.398 for these defaults)
    geodesic_curvatures: tuple = (0.3, -0.3)  # κg1, κg2 (frozen, constant along the crease)
    bending_stiffness: tuple = (1.0, 1.0)  # E1 I11, E2 I21
    torsional_stiffness: tuple = (1.0, 1.0)  # G1 J1, G2 J2
    crease_stiffness: float = 1.0  # K of the rotational spring
    crease_rest_angle: float = -1.5707963267948966  # θ0 (rest value of α1 − α2)
    rest_curvatures: tuple = (0.0, 0.0)  # ω10, ω20
    strip_width: float = 1.25  # generator length of the narrow developable strips
    curvature_margin: float = 1e-3  # κ ≥ max|κgi| + margin

    def __post_init__(self):
        def pair(name):
            value = getattr(self, name)
            try:
                value = tuple(float(v) for v in value)
            except TypeError:
                raise SpecError(name, f"must be a pair of numbers, got {value!r}") from None
            if len(value) != 2 or not all(np.isfinite(value)):
                raise SpecError(name, f"must be two finite numbers, got {value!r}")
            object.__setattr__(self, name, value)
            return value

        g = pair("geodesic_curvatures")
        for name in ("bending_stiffness", "torsional_stiffness"):
            if min(pair(name)) <= 0:
                raise SpecError(name, f"stiffnesses must be positive, got {getattr(self, name)}")
        pair("rest_curvatures")
        for name in ("length", "strip_width", "curvature_margin"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value > 0):
                raise SpecError(name, f"must be positive and finite, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        for name in ("crease_stiffness", "crease_rest_angle"):
            value = float(getattr(self, name))
            if not np.isfinite(value):
                raise SpecError(name, f"must be finite, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        if abs(g[0] - g[1]) < 1e-12:
            raise SpecError("geodesic_curvatures",
                            "equal geodesic curvatures give alpha1 = alpha2 at every station, where the "
                            "bistrip system is singular (it divides by sin(alpha2 - alpha1))")

    @property
    def vector(self) -> np.ndarray:
        """The generated functions' ``parameters`` input (order of derivations.bistrip.PARAMETERS)."""
        return np.array([*self.bending_stiffness, *self.torsional_stiffness, self.crease_stiffness,
                         self.crease_rest_angle, *self.rest_curvatures], dtype=float)

    @property
    def geodesic(self) -> np.ndarray:
        """The generated functions' ``geodesic`` input: κg1, κg2 and their (zero) derivatives."""
        return np.array([*self.geodesic_curvatures, 0.0, 0.0, 0.0, 0.0])

    @property
    def minimum_curvature(self) -> float:
        return max(abs(g) for g in self.geodesic_curvatures) + self.curvature_margin

    def to_dict(self):
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}


@dataclass(frozen=True)
class BistripResult:
    """A solved bistrip: fields at the mesh nodes, the rebuilt crease, the strips' intersection test."""

    s: np.ndarray
    curvature: np.ndarray
    curvature_derivative: np.ndarray
    torsion: np.ndarray
    m12: np.ndarray
    m22: np.ndarray
    force: np.ndarray  # (n, 3) N in the crease frame
    global_moment: np.ndarray  # (n, 3) M in the crease frame
    alpha: np.ndarray  # (n, 2)
    crease_xyz: np.ndarray  # (n, 3)
    surfaces_intersect: bool
    applied_force: tuple
    torsion_ends: str
    parameters: BistripParameters
    solver: SolverInfo
    report: dict = field(default_factory=dict)
    strips: tuple = ()  # (left, right) vertex arrays (n, m, 3); not serialised
    interpolant: object = None  # the solver's own dense output: stations -> (8, m); not serialised

    def to_dict(self):
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name not in ("strips", "interpolant")}
        return out

    def states_at(self, stations) -> np.ndarray:
        """The state (8, m) at other stations, e.g. to start a finer mesh: the solver's own dense
        output (the collocation polynomial, or solve_bvp's C1 spline) when there is one, else a cubic
        spline through the mesh points."""
        stations = np.asarray(stations, dtype=float)
        if self.interpolant is not None:
            return np.asarray(self.interpolant(stations), dtype=float)
        from scipy.interpolate import CubicSpline

        X = np.vstack([self.curvature, self.curvature_derivative, self.torsion, self.m12, self.m22, self.force.T])
        return CubicSpline(self.s, X, axis=1)(stations)

    def to_json(self, indent=2) -> str:
        return to_json(self, indent=indent)


# --------------------------------------------------------------------------------------------
# numeric wrappers of the generated functions
# --------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _mapped(name: str, count: int):
    return getattr(generated_bistrip, name)().map(count)


def rhs(states, parameters: BistripParameters) -> np.ndarray:
    """x′ at each column of ``states`` (8, m) (the derived eq:bvp)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    return np.array(_mapped("bistrip_rhs", m)(states, np.tile(parameters.vector[:, None], m),
                                              np.tile(parameters.geodesic[:, None], m)))


def global_moment(states, parameters: BistripParameters) -> np.ndarray:
    """(M1, M2, M3) at each column of ``states`` (eq:globalmoment), shape (3, m)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    return np.array(_mapped("bistrip_global_moment", m)(states, np.tile(parameters.vector[:, None], m),
                                                        np.tile(parameters.geodesic[:, None], m)))


def frame_angles(states, parameters: BistripParameters) -> np.ndarray:
    """α1, α2 at each column of ``states`` (eq:framerela), shape (2, m)."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    alpha, _ = _mapped("bistrip_alpha", m)(states, np.tile(parameters.geodesic[:, None], m))
    return np.array(alpha)


def boundary_residual(xa, xb, applied_force, torsion_sign, parameters: BistripParameters) -> np.ndarray:
    """The eight end conditions of eq:bvp as residuals (numpy)."""
    M = global_moment(np.asarray(xa)[:, None], parameters)[:, 0]
    return np.array([xa[0] - xb[0], xa[1] + xb[1], xa[2] - torsion_sign * xb[2],
                     M[0], M[1], xa[5] - applied_force[0], xa[6] - applied_force[1], xa[7] - applied_force[2]])


# --------------------------------------------------------------------------------------------
# initial guesses
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class InitialGuess:
    """A smooth starting shape: κ = κ0 + κ1 cos(π s/L), τ = τ0 + τ1 cos(π s/L) + τ2 cos(2π s/L)."""

    curvature: float | None = None  # κ0; default: the uniform unloaded state
    curvature_amplitude: float = 0.0
    torsion: float = 0.0
    torsion_amplitude: float = 0.0
    torsion_second: float = 0.0

    def states(self, stations, parameters: BistripParameters, applied_force) -> np.ndarray:
        stations = np.asarray(stations, dtype=float)
        L = parameters.length
        k0 = uniform_state_curvature(parameters) if self.curvature is None else float(self.curvature)
        phase = np.pi * stations / L
        kappa = k0 + self.curvature_amplitude * np.cos(phase)
        kappa_p = -self.curvature_amplitude * np.pi / L * np.sin(phase)
        tau = self.torsion + self.torsion_amplitude * np.cos(phase) + self.torsion_second * np.cos(2 * phase)
        bad = np.flatnonzero(kappa <= parameters.minimum_curvature - parameters.curvature_margin)
        if bad.size:
            raise GeometryError(
                f"initial curvature {kappa[bad[0]]:.6g} is not above the largest |geodesic curvature| "
                f"{parameters.minimum_curvature - parameters.curvature_margin:.6g}",
                station=float(stations[bad[0]]), field="initial_guess.curvature")
        x = np.zeros((8, stations.size))
        x[0], x[1], x[2] = kappa, kappa_p, tau
        x[5:8] = np.asarray(applied_force, dtype=float)[:, None]
        # multipliers from vanishing M1, M2 along the guess (linear in m12, m22)
        x[3:5] = _multipliers_for_zero_moment(x, parameters)
        return x


def _multipliers_for_zero_moment(x, parameters):
    """m12, m22 making M1 = M2 = 0 for the given κ, κ′, τ (M is affine in m12, m22)."""
    base = x.copy()
    base[3:5] = 0.0
    M0 = global_moment(base, parameters)[:2]
    columns = []
    for j in (3, 4):
        unit = base.copy()
        unit[j] = 1.0
        columns.append(global_moment(unit, parameters)[:2] - M0)
    out = np.zeros((2, x.shape[1]))
    for i in range(x.shape[1]):
        A = np.column_stack([columns[0][:, i], columns[1][:, i]])
        out[:, i] = np.linalg.solve(A, -M0[:, i])
    return out


@lru_cache(maxsize=64)
def uniform_state_curvature(parameters: BistripParameters) -> float:
    """κ of the unloaded uniform state (N = 0, τ = 0, κ constant) of the derived system, by bisection."""
    lo = parameters.minimum_curvature
    hi = 50.0 * lo + 10.0

    def residual(k):
        x = np.zeros((8, 1))
        x[0] = k
        x[3:5] = _multipliers_for_zero_moment(x, parameters)
        return rhs(x, parameters)[1, 0]  # κ″ must vanish

    a, b = residual(lo), residual(hi)
    if not (np.isfinite(a) and np.isfinite(b)) or a * b > 0:
        return 1.2 * lo
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        r = residual(mid)
        if r * a > 0:
            lo, a = mid, r
        else:
            hi = mid
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------------------------
# the collocation NLP
# --------------------------------------------------------------------------------------------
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
    bc = ca.vertcat(xa[0] - xb[0], xa[1] + xb[1], xa[2] - sign * xb[2], Ma[0], Ma[1], xa[5:8] - force0)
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
    objective = (objective_weight * eq.mesh.integral(eq.F[1, :] ** 2 / eq.length ** 2) if objective_weight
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
    lbw[0] = parameters.minimum_curvature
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
    kappa = X[0]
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
    from symfold.frenet import integrate_frenet

    alpha = check_admissible(s, X, parameters)
    M = global_moment(X, parameters).T
    if dense is None:
        curve = integrate_frenet(s, X[0], X[2])
        shape_points = curve.position
    else:  # integrate on a finer grid sampled from the solution's own interpolant
        refine = 8  # every interval [s_k, s_k+1] in 8 equal parts: the mesh points are every 8th point
        s = np.asarray(s, dtype=float)
        fine = np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(refine)[None, :] / refine).ravel(), s[-1])
        values = dense(fine)
        fine_curve = integrate_frenet(fine, values[0], values[2])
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
        "torsion_range": [float(X[2].min()), float(X[2].max())],
        "torsion_changes_sign": bool(X[2].min() < 0 < X[2].max()),
        "curvature_range": [float(X[0].min()), float(X[0].max())],
        "min_curvature_margin": float(X[0].min() - max(abs(g) for g in parameters.geodesic_curvatures)),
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
            strip_curve = integrate_frenet(strip_s, strip_X[0], strip_X[2])
        surfaces_intersect, strips, strip_report = build_and_test_strips(strip_curve, strip_X, strip_alpha,
                                                                         parameters)
        report.update(strip_report)
    return BistripResult(
        s=np.asarray(s), curvature=X[0].copy(), curvature_derivative=X[1].copy(), torsion=X[2].copy(),
        m12=X[3].copy(), m22=X[4].copy(), force=X[5:8].T.copy(), global_moment=M, alpha=alpha.T,
        crease_xyz=curve.position, surfaces_intersect=bool(surfaces_intersect),
        applied_force=tuple(float(v) for v in applied_force), torsion_ends=torsion_ends,
        parameters=parameters, solver=info, report=report, strips=strips, interpolant=dense)


# --------------------------------------------------------------------------------------------
# shape features: S-shape (inflection of the projected crease)
# --------------------------------------------------------------------------------------------
def projected_inflections(points, minimum_turning: float = 0.1) -> int:
    """Inflections of the crease projected on its best-fit plane (an S-shape has exactly one).

    The projection's tangent angle θ is split into lobes of one turning direction; lobes turning by
    less than ``minimum_turning`` (rad) are ignored (wiggles at the free ends, round-off), and the
    inflections are the sign changes between the remaining lobes.
    """
    points = np.asarray(points, dtype=float)
    centred = points - points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    xy = centred @ vt[:2].T
    step = np.diff(xy, axis=0)
    theta = np.unwrap(np.arctan2(step[:, 1], step[:, 0]))
    turning = np.diff(theta)
    if turning.size == 0:
        return 0
    signs = np.sign(turning)
    lobes, start = [], 0
    for i in range(1, turning.size + 1):
        if i == turning.size or signs[i] != signs[start]:
            lobes.append(float(np.sum(turning[start:i])))
            start = i
    kept = [np.sign(v) for v in lobes if abs(v) >= minimum_turning]
    return int(np.count_nonzero(np.diff(kept) != 0)) if len(kept) > 1 else 0


# --------------------------------------------------------------------------------------------
# strips and their intersection
# --------------------------------------------------------------------------------------------
def build_and_test_strips(curve, X, alpha, parameters):
    """The two strips as narrow developable surfaces (symfold.fold.fold_flank); do they intersect?"""
    from symfold import fold as fold_module
    from symfold.curves import Arc

    crease = fold_module.Crease.from_frenet(curve, X[1])
    frame = np.stack([curve.normal, curve.binormal, curve.tangent], axis=1)  # rows D1, D2, D3
    flanks = []
    chosen = []
    for index, side in enumerate(("left", "right")):
        interface = Arc(curvature=parameters.geodesic_curvatures[index], length=parameters.length)
        # the strip's surface normal d_i2 = −sin αi D1 + cos αi D2 (eq:framerela)
        d2 = (-np.sin(alpha[index])[:, None] * frame[:, 0] + np.cos(alpha[index])[:, None] * frame[:, 1])
        best = None
        for sigma in (1, -1):
            delta = -sigma if side == "left" else sigma
            try:
                flank = fold_module.fold_flank(crease, interface, None, side, sigma, delta,
                                               points_per_generator=6, generator_length=parameters.strip_width)
            except GeometryError:
                continue
            off_plane = float(np.max(np.abs(np.einsum("ij,ij->i", flank.generator, d2))))
            if best is None or off_plane < best[0]:
                best = (off_plane, flank, sigma, delta)
        if best is None:
            raise GeometryError(f"no admissible {side} strip for the solved crease", field="strip")
        flanks.append(best[1])
        chosen.append({"side": side, "sigma": best[2], "delta": best[3],
                       "generator_off_tangent_plane": best[0]})
    # where a strip is cut at its generators' crossing threshold it ends on its edge of regression;
    # contacts there within one strip width of arclength are the two sheets touching, not crossing
    edges = [(flank.s, flank.length_used < parameters.strip_width * (1.0 - 1e-9), parameters.strip_width)
             for flank in flanks]
    for entry, (_, cut, _) in zip(chosen, edges):
        entry["stations_cut_at_crossing_threshold"] = int(np.count_nonzero(cut))
    tests = surfaces_intersect(flanks[0].vertices, flanks[1].vertices, *edges)
    return any(tests.values()), (flanks[0].vertices, flanks[1].vertices), {"strips": chosen, "intersection": tests}


def _triangles(vertices):
    """Triangles of a structured (n, m, 3) grid: two per quad; also the (i, j) index of each quad."""
    n, m, _ = vertices.shape
    i, j = np.meshgrid(np.arange(n - 1), np.arange(m - 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    a, b, c, d = vertices[i, j], vertices[i + 1, j], vertices[i + 1, j + 1], vertices[i, j + 1]
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    rows = np.concatenate([i, i])
    cols = np.concatenate([j, j])
    return tris, rows, cols


def _segment_hits_triangle(p0, p1, tri, eps=1e-12):
    """Möller–Trumbore for many segments against many triangles (broadcast); boolean array."""
    v0, v1, v2 = tri[..., 0, :], tri[..., 1, :], tri[..., 2, :]
    e1, e2 = v1 - v0, v2 - v0
    direction = p1 - p0
    h = np.cross(direction, e2)
    a = np.einsum("...k,...k->...", e1, h)
    ok = np.abs(a) > eps
    f = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    svec = p0 - v0
    u = f * np.einsum("...k,...k->...", svec, h)
    q = np.cross(svec, e1)
    v = f * np.einsum("...k,...k->...", direction, q)
    t = f * np.einsum("...k,...k->...", e2, q)
    return ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)


def flanks_intersect(left, right=None, crease_band: int = 1, regression_edge=None) -> bool:
    """True if the strip ``left`` (n, m, 3) crosses ``right`` anywhere away from the shared crease, or,
    with ``right=None``, crosses itself (triangles of neighbouring stations excluded).

    Edges of each triangle are tested against the other triangles (a proper triangle-triangle
    intersection always has an edge of one triangle crossing the other). Between the two strips,
    pairs of triangles both touching the crease row (j < crease_band) at neighbouring stations are
    skipped: there the strips meet by construction.

    ``regression_edge`` = (s, cut, window), self-test only: s (n,) the stations' arclength, cut (n,)
    True where the strip is cut at its generators' crossing threshold ũ < width (eq:threshold), and
    an arclength window. Pairs of outer-row triangles at cut stations closer than ``window`` are then
    skipped. There the strip ends on its edge of regression: neighbouring generators meet, the two
    sheets only touch, and the polygonal strip reports spurious crossings (docs/bistrip.md).
    """
    same = right is None
    tl, il, jl = _triangles(left)
    tr_, ir, jr = (tl, il, jl) if same else _triangles(right)
    at_edge = None
    if same and regression_edge is not None:
        stations, cut, window = regression_edge
        stations, cut = np.asarray(stations, dtype=float), np.asarray(cut, dtype=bool)
        # a quad (i, j) spans stations i, i+1; it touches the cut edge if it is in the outer row there
        at_edge = (jl == left.shape[1] - 2) & (cut[il] | cut[il + 1])
    lo_l, hi_l = tl.min(axis=1), tl.max(axis=1)
    lo_r, hi_r = tr_.min(axis=1), tr_.max(axis=1)
    for start in range(0, tl.shape[0], 512):
        sl = slice(start, start + 512)
        overlap = np.all((lo_l[sl, None, :] <= hi_r[None, :, :]) & (lo_r[None, :, :] <= hi_l[sl, None, :]), axis=2)
        neighbours = np.abs(il[sl, None] - ir[None, :]) <= 1
        if same:
            excluded = neighbours
            if at_edge is not None:
                close = np.abs(stations[il[sl], None] - stations[None, ir]) < window
                excluded = excluded | (at_edge[sl, None] & at_edge[None, :] & close)
        else:
            excluded = (jl[sl, None] < crease_band) & (jr[None, :] < crease_band) & neighbours
        candidates = np.argwhere(overlap & ~excluded)
        if candidates.size == 0:
            continue
        A = tl[sl][candidates[:, 0]]
        B = tr_[candidates[:, 1]]
        for k in range(3):
            if np.any(_segment_hits_triangle(A[:, k], A[:, (k + 1) % 3], B)):
                return True
            if np.any(_segment_hits_triangle(B[:, k], B[:, (k + 1) % 3], A)):
                return True
    return False


def surfaces_intersect(left, right, left_edge=None, right_edge=None) -> dict:
    """Whether the folded origami (both strips) intersects itself: each pair and each strip alone.
    ``left_edge``, ``right_edge``: each strip's ``regression_edge`` for :func:`flanks_intersect`."""
    return {"strips_cross_each_other": flanks_intersect(left, right),
            "left_strip_crosses_itself": flanks_intersect(left, regression_edge=left_edge),
            "right_strip_crosses_itself": flanks_intersect(right, regression_edge=right_edge)}


# --------------------------------------------------------------------------------------------
# independent method: scipy solve_bvp on the same generated equations
# --------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _rhs_jacobian():
    f = generated_bistrip.bistrip_rhs()
    x, p, g = ca.SX.sym("x", 8), ca.SX.sym("p", 8), ca.SX.sym("g", 6)
    return ca.Function("bistrip_rhs_jacobian", [x, p, g], [ca.jacobian(f(x, p, g), x)])


@lru_cache(maxsize=64)
def _mapped_jacobian(count: int):
    return _rhs_jacobian().map(count)


def solve_bistrip_scipy(applied_force, torsion_ends: str = "same", parameters: BistripParameters | None = None,
                        nodes: int = 40, initial_guess: "InitialGuess | BistripResult | None" = None,
                        tol: float = 1e-8,
                        max_nodes: int = 20000, analytic_jacobian: bool = True, stations=None,
                        build_strips: bool = False) -> BistripResult:
    """The same BVP (derived eq:bvp, same end conditions) solved by scipy's solve_bvp (cross-check)."""
    from scipy.integrate import solve_bvp

    parameters = parameters or BistripParameters()
    applied_force = _check_force(applied_force)
    if torsion_ends not in TORSION_ENDS:
        raise SpecError("torsion_ends", f"must be 'same' or 'opposite', got {torsion_ends!r}")
    sign = TORSION_ENDS[torsion_ends]
    L = parameters.length
    mesh = np.linspace(0.0, L, int(nodes) + 1)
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
    s = np.linspace(0.0, L, int(nodes) + 1) if stations is None else np.asarray(stations, dtype=float)
    X = sol.sol(s)
    info = SolverInfo(status=status, success=True, iterations=int(sol.niter), wall_time_s=wall,
                      nodes=int(sol.x.size), extra={"method": "scipy solve_bvp", "tol": tol,
                                                    "max_rms_residual": float(np.max(sol.rms_residuals))})
    return assemble_result(s, X, applied_force, torsion_ends, parameters, info, build_strips,
                           dense=lambda st: sol.sol(np.asarray(st)))


def compare(result: BistripResult, reference: BistripResult) -> dict:
    """Max differences of κ, τ, m12, m22 between two solutions at the first one's stations."""
    X = reference.states_at(result.s) if not np.array_equal(reference.s, result.s) else np.vstack(
        [reference.curvature, reference.curvature_derivative, reference.torsion, reference.m12, reference.m22,
         reference.force.T])
    return {
        "max_curvature_difference": float(np.max(np.abs(X[0] - result.curvature))),
        "max_torsion_difference": float(np.max(np.abs(X[2] - result.torsion))),
        "max_multiplier_difference": float(max(np.max(np.abs(X[3] - result.m12)), np.max(np.abs(X[4] - result.m22)))),
        "reference_method": reference.solver.extra.get("method", ""),
        "reference_wall_time_s": reference.solver.wall_time_s,
        "wall_time_s": result.solver.wall_time_s,
    }


# --------------------------------------------------------------------------------------------
# the six modes of Fig. 6: the paper's forces and end conditions; the rest are documented choices
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModePreset:
    """One mode of Fig. 6: the paper's N0 and end condition, and the (undocumented in the paper) rest."""

    number: int
    force: tuple
    torsion_ends: str
    paper_feature: str
    parameters: BistripParameters
    guess: InitialGuess
    nodes: int = 40
    degree: int = 5
    grading: float = 0.0  # Mesh.grading: mesh points clustered towards the free ends' layers


def mode_features(result: BistripResult) -> dict:
    """The qualitative features Fig. 6 names: torsion sign, S-shape, intersection, size of the deformation."""
    kappa, tau = result.curvature, result.torsion
    reference = uniform_state_curvature(result.parameters)
    scale = max(abs(reference), 1e-12)
    return {
        "torsion_min": float(tau.min()), "torsion_max": float(tau.max()),
        "max_abs_torsion_over_curvature": float(np.max(np.abs(tau)) / scale),
        "torsion_changes_sign": bool(tau.min() < -1e-6 * scale and tau.max() > 1e-6 * scale),
        "torsion_free": bool(np.max(np.abs(tau)) < 1e-6 * scale),
        "projected_inflections": int(result.report["projected_inflections"]),
        "s_shaped": bool(result.report["projected_inflections"] == 1),  # an S: exactly one inflection
        "surfaces_intersect": bool(result.surfaces_intersect),
        "max_relative_curvature_change": float(np.max(np.abs(kappa - reference)) / scale),
        "small_deformation": bool(np.max(np.abs(kappa - reference)) / scale < 0.1),
    }


#: The features of Fig. 6's text, per mode, as predicates on mode_features().
PAPER_FEATURES = {
    1: ("small deformation, non-zero torsion", lambda f: f["small_deformation"] and not f["torsion_free"]),
    2: ("small deformation, zero torsion", lambda f: f["small_deformation"] and f["torsion_free"]),
    3: ("tau_a = tau_b, S-shaped", lambda f: f["s_shaped"]),
    4: ("tau_a = tau_b, S-shaped", lambda f: f["s_shaped"]),
    5: ("torsion-free, surfaces intersect", lambda f: f["torsion_free"] and f["surfaces_intersect"]),
    6: ("tau_a = -tau_b, torsion changes sign", lambda f: f["torsion_changes_sign"]),
}


def feature_check(number: int, features: dict) -> bool:
    """Whether the solved mode shows the feature the paper names for it."""
    return bool(PAPER_FEATURES[number][1](features))


BASE = BistripParameters()
#: Slightly unequal geodesic curvatures (a non-Euclidean pair): no planar solution, so torsion appears.
ASYMMETRIC = dataclasses.replace(BASE, geodesic_curvatures=(0.3, -0.27), length=8.26)
#: A longer crease (about 2.1 half-turns of the unloaded crease): the ring closes over itself under load.
LONG = dataclasses.replace(BASE, length=16.6)

#: Collocation meshes (degree 5, order 10 at the mesh points) chosen by the convergence study in
#: docs/bistrip.md: each mode's κ, τ within about 1e-9 of a 4x finer mesh at the mesh points and
#: 1e-7 between them. The modes vary fastest near the free ends: meshes graded towards both ends
#: (grading 0.5-0.7) reach that with half the intervals a uniform mesh needs for modes 4 and 5.
#: Modes 3 and 4 (S-shapes) need a softer crease spring with a positive rest angle: found by a scan
#: over length, κg, K, θ0 and initial guesses (docs/bistrip.md). With K = 1, θ0 = −π/2 every
#: mesh-converged solution found was C-shaped or coiled; continuation from these sets towards those
#: values loses the single inflection.
S_SHAPE_MODE3 = dataclasses.replace(BASE, length=8.733431266, geodesic_curvatures=(0.3109943908, -0.2743455588),
                                    crease_stiffness=0.4811352373, crease_rest_angle=0.7285256409)
S_SHAPE_MODE4 = dataclasses.replace(BASE, length=9.248093331, geodesic_curvatures=(0.2870903931, -0.2511442750),
                                    crease_stiffness=0.3210210157, crease_rest_angle=2.865976522)

MODES = {
    1: ModePreset(1, (-0.05, 0.0, 0.0), "same", PAPER_FEATURES[1][0], ASYMMETRIC, InitialGuess(), nodes=12,
                  grading=0.5),
    2: ModePreset(2, (-0.08, 0.0, 0.0), "same", PAPER_FEATURES[2][0], BASE, InitialGuess(), nodes=12, grading=0.5),
    3: ModePreset(3, (0.1, 0.01, 0.0), "same", PAPER_FEATURES[3][0], S_SHAPE_MODE3,
                  InitialGuess(curvature=1.0224658398 * uniform_state_curvature(S_SHAPE_MODE3),
                               curvature_amplitude=-0.1319414959, torsion=0.2053533200), nodes=24, grading=0.5),
    4: ModePreset(4, (-0.12, -0.01, -0.02), "same", PAPER_FEATURES[4][0], S_SHAPE_MODE4,
                  InitialGuess(curvature=0.9 * uniform_state_curvature(S_SHAPE_MODE4), curvature_amplitude=-0.15,
                               torsion=-0.2, torsion_amplitude=-0.3), nodes=24, grading=0.5),
    5: ModePreset(5, (0.08, 0.0, 0.0), "same", PAPER_FEATURES[5][0], LONG, InitialGuess(), nodes=40, grading=0.7),
    6: ModePreset(6, (0.23, 0.0, 0.02), "opposite", PAPER_FEATURES[6][0], ASYMMETRIC,
                  InitialGuess(torsion_amplitude=0.05), nodes=40, grading=0.7),
}

#: Modes whose feature these presets do not reproduce, with the reason (reported, tested as xfail).
NOT_REPRODUCED: dict = {}
