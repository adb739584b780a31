"""Pseudo-arclength continuation of a parametric NLP, with stability and special-point detection.

The problem is ``min_w E(w)  s.t.  g(w, p) = 0`` (equality constraints, bounds inactive) with a
scalar parameter ``p`` (for the origami: the end shortening δy). Its equilibria are the zeros of
the first-order (KKT) system

    F(w, λ, p) = [ ∇_w E(w) + J_w(w, p)ᵀ λ ;  g(w, p) − lbg ] = 0,

a curve in ``z = (w, λ, p)``. The generalised force conjugate to ``p`` is, by the envelope theorem,
``P = dE*/dp = λᵀ ∂g/∂p`` (independent of how each constraint row is signed; λ is IPOPT's
multiplier of ``L = E + λᵀ g``). The curve is followed by a tangent predictor and either

* ``corrector="ipopt"``: IPOPT at the predicted ``p`` with a primal-dual warm start (the predicted
  ``w`` and ``λ``), which costs a few iterations per step where the path is stable and monotone
  in ``p``; near a limit point of ``p`` (|dp/ds| small), where the state is unstable, or when
  IPOPT fails, the step falls back to the Newton corrector;
* ``corrector="newton"``: Newton's method on ``F = 0`` bordered by the pseudo-arclength equation
  ``⟨z − z_pred, t⟩ = 0``, which passes limit points of ``p`` and follows unstable branches.

Stability of an equilibrium is the inertia of the reduced Hessian ``Zᵀ ∇²_ww L Z`` (Z a basis of
the null space of the constraint Jacobian ``A = ∂g/∂w``): by the inertia theorem for saddle-point
matrices its number of negative eigenvalues (the Morse index) equals the number of negative
eigenvalues of ``[[H, Aᵀ], [A, −εI]]`` minus the number of constraints, for small ε > 0, which a
sparse LDLᵀ factorisation gives without forming Z. A change of the Morse index along the path
together with a sign change of dp/ds is a limit point (fold) of ``p``; a change of the Morse index
without one is a bifurcation; a sign change of dP/ds is a limit point of the load.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from symfold.errors import SolverError, SpecError
from symfold.results import SolverInfo, jsonable

CORRECTORS = ("ipopt", "newton")


@dataclass(frozen=True)
class ParametricNLP:
    """``min_w energy(w) s.t. lbg <= g(w, parameter) <= ubg, lbw <= w <= ubw`` with lbg == ubg."""

    w: ca.SX
    parameter: ca.SX
    energy: ca.SX
    g: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray
    lbw: np.ndarray | None = None
    ubw: np.ndarray | None = None
    load_scale: float = 1.0  # reported load = load_scale · λᵀ ∂g/∂p

    def __post_init__(self):
        n, m = self.w.shape[0], self.g.shape[0]
        if self.parameter.shape != (1, 1) or not self.parameter.is_symbolic():
            raise SpecError("parameter", "must be one scalar CasADi symbol")
        for name, size in (("lbg", m), ("ubg", m)):
            value = np.asarray(getattr(self, name), dtype=float).ravel()
            if value.size != size:
                raise SpecError(name, f"has {value.size} entries, the constraints have {size}")
        if not np.allclose(np.asarray(self.lbg, float), np.asarray(self.ubg, float)):
            raise SpecError("lbg", "continuation supports equality constraints only (lbg == ubg)")
        for name in ("lbw", "ubw"):
            value = getattr(self, name)
            if value is not None and np.asarray(value).ravel().size != n:
                raise SpecError(name, f"has {np.asarray(value).size} entries, w has {n}")


@dataclass(frozen=True)
class PathPoint:
    """One equilibrium on the path: parameter, load, energy, stability, and the solver's effort."""

    arclength: float
    parameter: float
    load: float
    energy: float
    w: np.ndarray
    multipliers: np.ndarray
    tangent: np.ndarray  # unit tangent (dw, dλ, dp)/ds in the continuation metric
    morse_index: int  # negative eigenvalues of the reduced Hessian
    stable: bool
    iterations: int
    corrector: str

    @property
    def parameter_slope(self) -> float:
        """dp/ds along the path (its sign change marks a limit point of the parameter)."""
        return float(self.tangent[-1])

    def to_dict(self, with_state: bool = False) -> dict:
        out = {"arclength": self.arclength, "parameter": self.parameter, "load": self.load,
               "energy": self.energy, "morse_index": self.morse_index, "stable": self.stable,
               "parameter_slope": self.parameter_slope, "iterations": self.iterations,
               "corrector": self.corrector}
        if with_state:
            out["w"] = self.w
        return out


@dataclass(frozen=True)
class SpecialPoint:
    """A limit point of the parameter or of the load, or a bifurcation, between two path points."""

    kind: str  # "limit_point" | "load_limit_point" | "bifurcation"
    after_index: int  # between points[after_index] and points[after_index + 1]
    arclength: float
    parameter: float
    load: float
    morse_index_before: int
    morse_index_after: int

    def to_dict(self) -> dict:
        return jsonable({k: getattr(self, k) for k in self.__dataclass_fields__})


@dataclass(frozen=True)
class ContinuationResult:
    """A traced path: its points, detected special points and how the solver did."""

    points: tuple
    special_points: tuple
    solver: SolverInfo
    stop_reason: str = ""

    @property
    def parameter(self) -> np.ndarray:
        return np.array([p.parameter for p in self.points])

    @property
    def load(self) -> np.ndarray:
        return np.array([p.load for p in self.points])

    @property
    def energy(self) -> np.ndarray:
        return np.array([p.energy for p in self.points])

    @property
    def stable(self) -> np.ndarray:
        return np.array([p.stable for p in self.points])

    def to_dict(self) -> dict:
        return {"points": [p.to_dict() for p in self.points],
                "special_points": [s.to_dict() for s in self.special_points],
                "solver": self.solver, "stop_reason": self.stop_reason}

    def to_json(self, indent: int | None = 2) -> str:
        from symfold.results import to_json

        return to_json(self, indent=indent)


def _to_scipy(matrix: ca.DM) -> sparse.csc_matrix:
    """A CasADi sparse DM as a SciPy CSC matrix (no densification)."""
    sp = matrix.sparsity()
    colind, row = sp.get_ccs()
    return sparse.csc_matrix((np.array(matrix.nonzeros()), np.array(row), np.array(colind)), shape=matrix.shape)


DEFAULT_IPOPT = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                 "ipopt.tol": 1e-10, "ipopt.max_iter": 500}
WARM_IPOPT = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
              "ipopt.warm_start_mult_bound_push": 1e-9, "ipopt.mu_init": 1e-9,
              # a warm start that wanders is abandoned early for the Newton corrector
              "ipopt.max_iter": 30}
WARM_STARTS = ("primal-dual", "primal", "none")


class Continuation:
    """Pseudo-arclength continuation, stability and special points for a :class:`ParametricNLP`."""

    def __init__(self, problem: ParametricNLP, *, ipopt_options: dict | None = None,
                 state_weight: float = 1.0, load_weight: float | None = None, parameter_weight: float = 1.0,
                 newton_tolerance: float = 1e-9, max_newton_iterations: int = 15,
                 inertia_regularisation: float = 1e-9):
        self.problem = problem
        w, p, g = problem.w, problem.parameter, problem.g
        n = w.shape[0]
        lbw = -np.inf * np.ones(n) if problem.lbw is None else np.asarray(problem.lbw, float).ravel().copy()
        ubw = np.inf * np.ones(n) if problem.ubw is None else np.asarray(problem.ubw, float).ravel().copy()
        # variables fixed by equal bounds become equality constraints (appended to g), so that IPOPT
        # and the Newton corrector see the same constraints and the same multipliers
        fixed = np.flatnonzero(np.isfinite(lbw) & (lbw == ubw))
        self.fixed_variables = fixed
        if fixed.size:
            g = ca.vertcat(g, w[fixed.tolist()])
            lbg_all = np.concatenate([np.asarray(problem.lbg, float).ravel(), lbw[fixed]])
            lbw[fixed], ubw[fixed] = -np.inf, np.inf
        else:
            lbg_all = np.asarray(problem.lbg, float).ravel()
        self.n, self.m = n, g.shape[0]
        self.lbg = lbg_all
        self.lbw = lbw if np.any(np.isfinite(lbw)) else None
        self.ubw = ubw if np.any(np.isfinite(ubw)) else None
        lam = ca.SX.sym("multiplier", self.m)
        lagrangian = problem.energy + ca.dot(lam, g)
        gradient = ca.gradient(lagrangian, w)
        residual = ca.vertcat(gradient, g - self.lbg)
        z = ca.vertcat(w, lam, p)
        self._residual = ca.Function("kkt_residual", [z], [residual])
        self._jacobian = ca.Function("kkt_jacobian", [z], [ca.jacobian(residual, z)])
        self._energy = ca.Function("energy", [w], [problem.energy])
        self._g_parameter = ca.Function("g_parameter", [w, p], [ca.jacobian(g, p)])
        self.newton_tolerance = newton_tolerance
        self.max_newton_iterations = max_newton_iterations
        self.inertia_regularisation = inertia_regularisation
        # load_weight None: 1/P² of the first start point, so that the load enters in relative terms
        self._weights = (state_weight / max(self.n, 1), load_weight, parameter_weight)
        nlp = {"x": w, "p": p, "f": problem.energy, "g": g}
        options = dict(DEFAULT_IPOPT)
        options.update(ipopt_options or {})
        self._cold = ca.nlpsol("continuation_cold", "ipopt", nlp, options)
        warm = dict(options)
        warm.update(WARM_IPOPT)
        self._warm = ca.nlpsol("continuation_warm", "ipopt", nlp, warm)
        self._kkt_linsol = None
        self._kkt_pattern = None
        self._chord = None
        self.counters = {"ipopt_solves": 0, "ipopt_iterations": 0, "newton_iterations": 0,
                         "lu_factorisations": 0, "inertia_factorisations": 0}

    # -- evaluation helpers -------------------------------------------------------------------
    def pack(self, w, multipliers, parameter) -> np.ndarray:
        return np.concatenate([np.ravel(w), np.ravel(multipliers), [float(parameter)]])

    def unpack(self, z):
        return z[: self.n], z[self.n: self.n + self.m], float(z[-1])

    def residual(self, z) -> np.ndarray:
        return np.array(self._residual(z)).ravel()

    def jacobian(self, z) -> sparse.csc_matrix:
        return _to_scipy(self._jacobian(z))

    def load(self, z) -> float:
        """P = dE*/dp = λᵀ ∂g/∂p (envelope theorem), times ``load_scale``."""
        w, lam, p = self.unpack(z)
        gp = np.array(self._g_parameter(w, p)).ravel()
        return float(self.problem.load_scale * gp @ lam)

    def inner(self, a, b, z) -> float:
        """The continuation metric: states, the load functional λᵀ ∂g/∂p, and the parameter."""
        ws, wl, wp = self._metric_weights()
        w, _, p = self.unpack(z)
        gp = np.array(self._g_parameter(w, p)).ravel()
        n, m = self.n, self.m
        return float(ws * a[:n] @ b[:n] + wl * (gp @ a[n:n + m]) * (gp @ b[n:n + m]) + wp * a[-1] * b[-1])

    def _metric_weights(self):
        ws, wl, wp = self._weights
        return ws, (1.0 if wl is None else wl), wp

    def metric_vector(self, t, z) -> np.ndarray:
        """The row M t such that ⟨x, t⟩ = (M t) · x."""
        ws, wl, wp = self._metric_weights()
        w, _, p = self.unpack(z)
        gp = np.array(self._g_parameter(w, p)).ravel()
        n, m = self.n, self.m
        out = np.zeros_like(t)
        out[:n] = ws * t[:n]
        out[n:n + m] = wl * (gp @ t[n:n + m]) * gp
        out[-1] = wp * t[-1]
        return out

    # -- stability ----------------------------------------------------------------------------
    def morse_index(self, z, jac: sparse.csc_matrix | None = None) -> int:
        """Negative eigenvalues of the reduced Hessian Zᵀ H Z.

        Eliminating the multipliers of the regularised KKT matrix ``[[H, Aᵀ], [A, −εI]]`` (pivots
        −ε) leaves ``H + AᵀA/ε``, whose inertia equals that of Zᵀ H Z once 1/ε dominates H on the
        range of Aᵀ; a sparse LDLᵀ of it counts the negative pivots.
        """
        jac = self.jacobian(z) if jac is None else jac
        n, m = self.n, self.m
        hessian = jac[:n, :n]
        constraint_jacobian = jac[n:n + m, :n]
        h_scale = max(1.0, float(abs(hessian).max()) if hessian.nnz else 1.0)
        a_scale = max(1e-300, float(abs(constraint_jacobian).max()) if constraint_jacobian.nnz else 1.0)
        penalty = h_scale / (self.inertia_regularisation * a_scale ** 2)
        matrix = sparse.csc_matrix(0.5 * (hessian + hessian.T) + penalty * (constraint_jacobian.T @ constraint_jacobian))
        matrix.sum_duplicates()
        matrix.sort_indices()
        dm = ca.DM(ca.Sparsity(n, n, matrix.indptr.tolist(), matrix.indices.tolist()), matrix.data.tolist())
        pattern = (matrix.indptr.tobytes(), matrix.indices.tobytes())
        if self._kkt_linsol is None or self._kkt_pattern != pattern:
            self._kkt_pattern = pattern
            self._kkt_linsol = ca.Linsol("reduced_inertia", "ldl", dm.sparsity())
            self._kkt_linsol.sfact(dm)
        self._kkt_linsol.nfact(dm)
        self.counters["inertia_factorisations"] += 1
        return int(self._kkt_linsol.neig(dm))

    def reduced_hessian(self, z) -> np.ndarray:
        """The dense reduced Hessian Zᵀ H Z (orthonormal null-space basis; small problems only)."""
        from scipy.linalg import null_space

        jac = self.jacobian(z).toarray()
        hessian = jac[: self.n, : self.n]
        constraint_jacobian = jac[self.n: self.n + self.m, : self.n]
        basis = null_space(constraint_jacobian)
        return basis.T @ hessian @ basis

    # -- tangent ------------------------------------------------------------------------------
    def tangent(self, z, previous: np.ndarray | None = None, jac=None) -> np.ndarray:
        """Unit tangent of the solution curve at z, oriented along ``previous`` (or +p)."""
        jac = self.jacobian(z) if jac is None else jac
        size = self.n + self.m + 1
        if previous is None:
            # normalise on the parameter component first (⟨t, e_p⟩ = 1); fall back to the load below
            guess = np.zeros(size)
            guess[-1] = 1.0
        else:
            guess = previous
        row = self.metric_vector(guess, z)
        bordered = sparse.vstack([jac, sparse.csr_matrix(row[None, :])]).tocsc()
        rhs = np.zeros(size)
        rhs[-1] = 1.0
        t = self._solve(bordered, rhs)
        if t is None or not np.all(np.isfinite(t)):
            # parameter fixed is singular (e.g. a vertical branch): orient along the load instead
            guess = np.zeros(size)
            w, _, p = self.unpack(z)
            guess[self.n: self.n + self.m] = np.array(self._g_parameter(w, p)).ravel()
            row = self.metric_vector(guess, z)
            bordered = sparse.vstack([jac, sparse.csr_matrix(row[None, :])]).tocsc()
            t = self._solve(bordered, rhs)
            if t is None:
                raise SolverError("tangent of the path is undefined (singular bordered Jacobian)", status="singular_tangent",
                                  hint="the KKT system is degenerate here: fix the rigid-body modes or move off the singular point")
        t = t / np.sqrt(max(self.inner(t, t, z), 1e-300))
        if previous is not None and self.inner(t, previous, z) < 0:
            t = -t
        return t

    @staticmethod
    def _solve(matrix, rhs):
        try:
            lu = sparse_linalg.splu(matrix.tocsc())
        except RuntimeError:
            return None
        x = lu.solve(rhs)
        return x if np.all(np.isfinite(x)) else None

    # -- correctors ---------------------------------------------------------------------------
    def solve_at(self, parameter: float, w0, multipliers0=None, warm: bool = True):
        """IPOPT at fixed parameter; returns z = (w, λ, p) and the iteration count."""
        solver = self._warm if (warm and multipliers0 is not None) else self._cold
        args = {"x0": np.ravel(w0), "p": float(parameter), "lbg": self.lbg, "ubg": self.lbg}
        if self.lbw is not None:
            args["lbx"] = self.lbw
        if self.ubw is not None:
            args["ubx"] = self.ubw
        if multipliers0 is not None:
            args["lam_g0"] = np.ravel(multipliers0)
        sol = solver(**args)
        stats = solver.stats()
        iterations = int(stats.get("iter_count", 0))
        self.counters["ipopt_solves"] += 1
        self.counters["ipopt_iterations"] += iterations
        if not stats.get("success", False):
            raise SolverError(f"IPOPT failed at parameter {parameter:.6g}", status=stats.get("return_status", "unknown"),
                              iterations=iterations, hint="a smaller continuation step or a better initial guess")
        z = self.pack(np.array(sol["x"]).ravel(), np.array(sol["lam_g"]).ravel(), parameter)
        return z, iterations

    def newton(self, z_predicted, t, fix_parameter: bool = False):
        """Chord-Newton on F(z) = 0, ⟨z − z_pred, t_ref⟩ = 0 (the pseudo-arclength corrector).

        The bordered matrix [J(z_ref); (M t_ref)ᵀ] and its sparse LU are reused from step to step
        while the iteration contracts fast; the hyperplane uses the same t_ref, which is a valid
        transversal section of the path for moderate steps. A slow contraction refactors at the
        current iterate (plain Newton from there on). ``fix_parameter``: the section p = p_pred
        instead (to land exactly on a prescribed parameter value).
        """
        z = z_predicted.copy()
        cache = self._chord
        stale = cache is None or not cache.get("valid", False) or cache.get("fixed", False) != fix_parameter
        if not stale and not fix_parameter:
            # the frozen section must stay transversal to the path: refactor when the tangent turned
            row_norm = np.sqrt(max(cache["row"] @ cache["t"], 1e-300))
            stale = abs(cache["row"] @ t) / row_norm < 0.9
        if stale:
            cache = self._factor_chord(z, t, fix_parameter)
        refactored = cache["z"] is z
        previous_norm = None
        for iteration in range(1, self.max_newton_iterations + 1):
            f = self.residual(z)
            arc = cache["row"] @ (z - z_predicted)
            dz = cache["lu"].solve(-np.concatenate([f, [arc]]))
            self.counters["newton_iterations"] += 1
            if not np.all(np.isfinite(dz)):
                return None, iteration
            z = z + dz
            norm = float(np.max(np.abs(dz)))
            if np.max(np.abs(self.residual(z))) < self.newton_tolerance and norm < 1e-6 * (1 + np.max(np.abs(z))):
                return z, iteration
            if previous_norm is not None and norm > 0.25 * previous_norm:
                if refactored and norm > previous_norm:
                    break  # diverging even with a fresh Jacobian
                cache = self._factor_chord(z, t, fix_parameter)
                refactored = True
            previous_norm = norm
        # failed: the cached factorisation is stale for the next attempt
        if self._chord is not None:
            self._chord["valid"] = False
        return None, self.max_newton_iterations

    def _factor_chord(self, z, t, fix_parameter: bool = False):
        if fix_parameter:
            row = np.zeros_like(t)
            row[-1] = 1.0
        else:
            row = self.metric_vector(t, z)
        matrix = sparse.vstack([self.jacobian(z), sparse.csr_matrix(row[None, :])]).tocsc()
        try:
            lu = sparse_linalg.splu(matrix)
        except RuntimeError:
            lu = None
        self.counters["lu_factorisations"] += 1
        if lu is None:
            self._chord = None
            raise SolverError("singular bordered Jacobian in the continuation corrector", status="singular_jacobian",
                              hint="the path is degenerate here (rigid-body mode or a singular point)")
        self._chord = {"lu": lu, "row": row, "t": t.copy(), "z": z, "valid": True, "fixed": fix_parameter}
        return self._chord

    def _bounds_ok(self, z) -> bool:
        w = z[: self.n]
        if self.lbw is not None and np.any(w < self.lbw - 1e-9):
            return False
        if self.ubw is not None and np.any(w > self.ubw + 1e-9):
            return False
        return True

    def point(self, z, arclength, t, iterations, corrector, jac=None) -> PathPoint:
        jac = self.jacobian(z) if jac is None else jac
        index = self.morse_index(z, jac)
        w, lam, p = self.unpack(z)
        return PathPoint(arclength=float(arclength), parameter=p, load=self.load(z),
                         energy=float(self._energy(w)), w=w.copy(), multipliers=lam.copy(), tangent=t.copy(),
                         morse_index=index, stable=index == 0, iterations=int(iterations), corrector=corrector)

    def start(self, parameter: float, w0, multipliers0=None, direction: float = +1.0) -> PathPoint:
        """Solve at ``parameter`` from the guess ``w0`` (cold IPOPT) and make the first path point."""
        z, iterations = self.solve_at(parameter, w0, multipliers0, warm=multipliers0 is not None)
        if self._weights[1] is None:
            self._weights = (self._weights[0], 1.0 / max(1.0, abs(self.load(z))) ** 2, self._weights[2])
        t = self.tangent(z)
        if np.sign(t[-1]) != np.sign(direction) and t[-1] != 0:
            t = -t
        return self.point(z, 0.0, t, iterations, "ipopt")

    # -- the path -----------------------------------------------------------------------------
    def trace(self, start: PathPoint, *, steps: int, parameter_step: float | None = None,
              arclength_step: float | None = None, max_arclength_step: float | None = None,
              parameter_stop: tuple | None = None, corrector: str = "ipopt", warm_start: str = "primal-dual",
              cold_guess=None,
              fold_threshold: float = 0.1, exact_tangent: bool = False, progress=None) -> ContinuationResult:
        """Follow the path from ``start`` for at most ``steps`` steps.

        ``parameter_step``: aim each step at this change of p (arclength = Δp/|dp/ds|, capped by
        ``max_arclength_step``); otherwise a fixed ``arclength_step``. The path stops when p leaves
        ``parameter_stop = (low, high)``; the last point is then corrected onto the bound.
        ``warm_start``: "primal-dual" (IPOPT from the predicted w and λ), "primal" (from the
        predicted w, IPOPT estimating λ) or "none" (from ``cold_guess(p)``, the no-warm-start
        baseline; the Newton fallback is then disabled).
        ``exact_tangent``: the tangent from the bordered Jacobian at every point (one more sparse
        factorisation per step) instead of the secant through the last two points.
        """
        if warm_start not in WARM_STARTS:
            raise SpecError("warm_start", f"must be one of {WARM_STARTS}, got {warm_start!r}")
        if warm_start == "none" and cold_guess is None:
            raise SpecError("cold_guess", "warm_start='none' needs cold_guess(p), the initial guess at each step")
        if corrector not in CORRECTORS:
            raise SpecError("corrector", f"must be one of {CORRECTORS}, got {corrector!r}")
        if not (isinstance(steps, (int, np.integer)) and steps >= 1):
            raise SpecError("steps", f"must be a positive integer, got {steps!r}")
        if parameter_step is None and arclength_step is None:
            raise SpecError("parameter_step", "give parameter_step or arclength_step")
        begin = time.perf_counter()
        counters0 = dict(self.counters)
        points = [start]
        z = self.pack(start.w, start.multipliers, start.parameter)
        t = start.tangent
        cap = max_arclength_step if max_arclength_step is not None else np.inf
        stop_reason = "steps"
        failures = 0
        k = 0
        while k < steps:
            if parameter_step is not None:
                slope = abs(t[-1]) * np.sqrt(self._weights[2])
                ds = min(parameter_step / max(slope, 1e-12), cap)
            else:
                ds = min(arclength_step, cap)
            ds *= 0.5 ** failures
            z_pred = z + ds * t
            clamped = False
            if parameter_stop is not None:
                low, high = parameter_stop
                if not (low - 1e-12 <= z_pred[-1] <= high + 1e-12) and abs(t[-1]) > 1e-3:
                    clamped = True
                    bound = high if z_pred[-1] > high else low
                    fraction = (bound - z[-1]) / (z_pred[-1] - z[-1])
                    z_pred = z + fraction * ds * t
                    z_pred[-1] = bound
            new_z, iterations, used = None, 0, corrector
            near_fold = abs(t[-1]) * np.sqrt(self._weights[2]) < fold_threshold
            if corrector == "ipopt" and not near_fold and points[-1].stable:
                try:
                    w_pred, lam_pred, p_pred = self.unpack(z_pred)
                    if warm_start == "primal-dual":
                        new_z, iterations = self.solve_at(p_pred, w_pred, lam_pred, warm=True)
                    elif warm_start == "primal":
                        new_z, iterations = self.solve_at(p_pred, w_pred, None, warm=False)
                    else:
                        new_z, iterations = self.solve_at(p_pred, cold_guess(p_pred), None, warm=False)
                    # IPOPT must stay on this branch: reject a jump away from the prediction
                    if warm_start != "none" and self.inner(new_z - z_pred, new_z - z_pred, z) > (0.5 * ds) ** 2 + 1e-14:
                        new_z = None
                except SolverError:
                    new_z = None
                used = "ipopt"
            if new_z is None and not (corrector == "ipopt" and warm_start == "none"):
                new_z, newton_iterations = self.newton(z_pred, t, fix_parameter=clamped)
                iterations += newton_iterations
                used = "newton"
            if new_z is None or not self._bounds_ok(new_z):
                failures += 1
                if failures > 8:
                    stop_reason = "corrector_failed"
                    break
                continue
            failures = 0
            jac = self.jacobian(new_z)
            if exact_tangent:
                new_t = self.tangent(new_z, previous=t, jac=jac)
            else:
                # secant direction: no extra factorisation; orientation follows the path
                chord = new_z - z
                new_t = chord / np.sqrt(max(self.inner(chord, chord, z), 1e-300))
            arclength = points[-1].arclength + np.sqrt(max(self.inner(new_z - z, new_z - z, z), 0.0))
            points.append(self.point(new_z, arclength, new_t, iterations, used, jac))
            z, t = new_z, new_t
            k += 1
            if progress is not None:
                progress(k)
            if parameter_stop is not None:
                low, high = parameter_stop
                if z[-1] >= high - 1e-12 or z[-1] <= low + 1e-12:
                    stop_reason = "parameter_bound"
                    break
        elapsed = time.perf_counter() - begin
        used = {key: self.counters[key] - counters0[key] for key in self.counters}
        info = SolverInfo(status=stop_reason, success=stop_reason in ("steps", "parameter_bound"),
                          iterations=used["ipopt_iterations"] + used["newton_iterations"], wall_time_s=elapsed,
                          nodes=self.n, extra={"steps": len(points) - 1, **used, "corrector": corrector,
                                               "warm_start": warm_start})
        return ContinuationResult(points=tuple(points), special_points=tuple(detect_special_points(points)),
                                  solver=info, stop_reason=stop_reason)

    # -- the trivial branch -------------------------------------------------------------------
    def trivial_branch_multipliers(self, w, parameter, load) -> np.ndarray:
        """λ on a trivial state for a given load: J_wᵀ λ = −∇E with λᵀ ∂g/∂p = load (least norm)."""
        z = self.pack(w, np.zeros(self.m), parameter)
        jac = self.jacobian(z).toarray()
        constraint_jacobian = jac[self.n: self.n + self.m, : self.n]
        gradient = self.residual(z)[: self.n]
        gp = np.array(self._g_parameter(w, parameter)).ravel()
        system = np.vstack([constraint_jacobian.T, gp[None, :]])
        rhs = np.concatenate([-gradient, [load / self.problem.load_scale]])
        lam, *_ = np.linalg.lstsq(system, rhs, rcond=None)
        if np.max(np.abs(system @ lam - rhs)) > 1e-8 * (1 + abs(load)):
            raise SolverError("the given state is not an equilibrium for any load", status="not_an_equilibrium")
        return lam

    def trivial_branch_bifurcation(self, w, parameter, load_low, load_high, tolerance=1e-10):
        """Smallest load in [low, high] where the trivial state loses stability (Morse index 0 → ≥ 1), by
        bisection on the sparse inertia (for reduced Hessians without zero modes)."""
        def index(load):
            lam = self.trivial_branch_multipliers(w, parameter, load)
            return self.morse_index(self.pack(w, lam, parameter))
        if index(load_low) != 0:
            raise SolverError(f"the trivial state is already unstable at load {load_low}", status="unstable_at_low")
        if index(load_high) == 0:
            return None
        low, high = float(load_low), float(load_high)
        while high - low > tolerance * max(1.0, abs(high)):
            mid = 0.5 * (low + high)
            if index(mid) == 0:
                low = mid
            else:
                high = mid
        return 0.5 * (low + high)

    def trivial_branch_critical_loads(self, w, parameter, count: int = 3, zero_tolerance: float = 1e-9):
        """The loads at which the trivial state w (an equilibrium for every load) loses stability.

        On the trivial branch λ(P) is affine in P, so the reduced Hessian is R0 + P R1 (Z fixed, A does not
        depend on λ). Modes on which both vanish (degrees of freedom without stiffness at the trivial
        state, e.g. a generator field where κn = 0) are projected out; the rest is the symmetric-definite
        eigenproblem R1 v = −μ R0 v with R0 = L Lᵀ, and the critical loads are P = 1/μ for μ > 0, the
        linearised (Euler) buckling loads of the discretisation. Dense; for small meshes.
        """
        from scipy.linalg import cholesky, eigh, null_space, solve_triangular

        lam0 = self.trivial_branch_multipliers(w, parameter, 0.0)
        lam1 = self.trivial_branch_multipliers(w, parameter, 1.0) - lam0
        n = self.n
        jac0 = self.jacobian(self.pack(w, lam0, parameter)).toarray()
        jac1 = self.jacobian(self.pack(w, lam0 + lam1, parameter)).toarray()
        basis = null_space(jac0[n:n + self.m, :n])
        r0 = basis.T @ jac0[:n, :n] @ basis
        r1 = basis.T @ (jac1[:n, :n] - jac0[:n, :n]) @ basis
        r0, r1 = 0.5 * (r0 + r0.T), 0.5 * (r1 + r1.T)
        scale = max(np.abs(r0).max(), np.abs(r1).max(), 1e-300)
        stacked = np.vstack([r0, r1]) / scale
        u, sv, vt = np.linalg.svd(stacked, full_matrices=True)
        rank = int(np.sum(sv > zero_tolerance))
        keep = vt[:rank].T  # orthogonal complement of the common null space
        k0, k1 = keep.T @ r0 @ keep, keep.T @ r1 @ keep
        try:
            chol = cholesky(k0, lower=True)
        except np.linalg.LinAlgError:
            raise SolverError("the trivial state is not stable at zero load", status="unstable_at_zero_load") from None
        middle = solve_triangular(chol, solve_triangular(chol, k1, lower=True).T, lower=True)
        mu = eigh(0.5 * (middle + middle.T), eigvals_only=True)
        negative = np.sort(-mu[mu < 0])[::-1]  # R0 + P R1 singular at P = 1/(−μ)
        loads = np.sort(1.0 / negative)[:count] * self.problem.load_scale
        return loads, {"null_space_dimension": int(basis.shape[1]), "zero_modes": int(basis.shape[1] - rank)}


def _quadratic_extremum(x, y):
    """Abscissa and value of the extremum of the parabola through three points."""
    a, b, c = np.polyfit(x, y, 2)
    if a == 0:
        return None
    xe = -b / (2 * a)
    return xe, np.polyval([a, b, c], xe)


def detect_special_points(points) -> list:
    """Limit points of p and of the load (extrema along the path) and bifurcations.

    A limit point of p is an interior extremum of p(s) (dp/ds changes sign), located by the
    parabola through the three points around it; likewise for the load. A bifurcation is a change
    of the Morse index away from any limit point of p.
    """
    out = []
    s = np.array([p.arclength for p in points])
    par = np.array([p.parameter for p in points])
    load = np.array([p.load for p in points])
    index = np.array([p.morse_index for p in points])
    fold_at = set()
    for k in range(1, len(points) - 1):
        window = slice(k - 1, k + 2)
        for kind, values in (("limit_point", par), ("load_limit_point", load)):
            if (values[k] - values[k - 1]) * (values[k + 1] - values[k]) < 0:
                xe = _quadratic_extremum(s[window], values[window])
                if xe is None or not (s[k - 1] <= xe[0] <= s[k + 1]):
                    xe = (s[k], values[k])
                sk = float(xe[0])
                other = load if kind == "limit_point" else par
                pk, lk = (float(xe[1]), float(np.interp(sk, s[window], other[window]))) if kind == "limit_point" \
                    else (float(np.interp(sk, s[window], other[window])), float(xe[1]))
                out.append(SpecialPoint(kind, k, sk, pk, lk, int(index[k - 1]), int(index[k + 1])))
                if kind == "limit_point":
                    fold_at.update((k - 1, k))
    for k in range(len(points) - 1):
        if index[k] != index[k + 1] and k not in fold_at:
            sk = 0.5 * (s[k] + s[k + 1])
            out.append(SpecialPoint("bifurcation", k, float(sk), float(0.5 * (par[k] + par[k + 1])),
                                    float(0.5 * (load[k] + load[k + 1])), int(index[k]), int(index[k + 1])))
    return sorted(out, key=lambda sp: sp.arclength)
