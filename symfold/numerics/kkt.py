"""The first-order (KKT) system of a parametric, equality-constrained NLP and the stability of its solutions.

The problem is ``min_w E(w)  s.t.  g(w, p) = 0`` (equality constraints, bounds inactive) with a
scalar parameter ``p`` (for the origami: the end shortening δy). Its equilibria are the zeros of

    F(w, λ, p) = [ ∇_w E(w) + J_w(w, p)ᵀ λ ;  g(w, p) − lbg ] = 0,

a curve in ``z = (w, λ, p)``. The generalised force conjugate to ``p`` is, by the envelope theorem,
``P = dE*/dp = λᵀ ∂g/∂p`` (independent of how each constraint row is signed; λ is IPOPT's
multiplier of ``L = E + λᵀ g``).

Stability of an equilibrium is the inertia of the reduced Hessian ``Zᵀ ∇²_ww L Z`` (Z a basis of
the null space of the constraint Jacobian ``A = ∂g/∂w``): by the inertia theorem for saddle-point
matrices its number of negative eigenvalues (the Morse index) equals the number of negative
eigenvalues of ``[[H, Aᵀ], [A, −εI]]`` minus the number of constraints, for small ε > 0, which a
sparse LDLᵀ factorisation gives without forming Z.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from symfold.errors import SolverError, SpecError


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



class KKTSystem:
    """F(w, λ, p) = 0 of a :class:`ParametricNLP`: residual, sparse Jacobian, load, metric, tangent, inertia."""

    def __init__(self, problem: ParametricNLP, *, state_weight: float = 1.0, load_weight: float | None = None,
                 parameter_weight: float = 1.0, inertia_regularisation: float = 1e-9):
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
        jacobian = ca.jacobian(residual, z)
        # the Jacobian's nonzeros as a dense vector (SciPy reads it without a Python list) and its fixed pattern
        self._jacobian = ca.Function("kkt_jacobian_nonzeros", [z], [jacobian.nz[:]])
        colind, row = jacobian.sparsity().get_ccs()
        self._jacobian_pattern = (np.asarray(row, dtype=np.int32), np.asarray(colind, dtype=np.int32), jacobian.shape)
        self._energy = ca.Function("energy", [w], [problem.energy])
        self._g_parameter = ca.Function("g_parameter", [w, p], [ca.jacobian(g, p)])
        self.inertia_regularisation = inertia_regularisation
        # load_weight None: 1/P² of the first start point, so that the load enters in relative terms
        self._weights = (state_weight / max(self.n, 1), load_weight, parameter_weight)
        self._nlp = {"x": w, "p": p, "f": problem.energy, "g": g}
        self._kkt_linsol = None
        self._kkt_pattern = None
        self._kkt_sparsity = None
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
        row, colind, shape = self._jacobian_pattern
        # (copies of the pattern: a caller's in-place SciPy operation must not change the cached one)
        return sparse.csc_matrix((self._jacobian(z).full().ravel(), row.copy(), colind.copy()), shape=shape)

    def parameter_jacobian(self, w, parameter) -> np.ndarray:
        """∂g/∂p at (w, p), one entry per constraint."""
        return np.array(self._g_parameter(w, parameter)).ravel()

    def load(self, z) -> float:
        """P = dE*/dp = λᵀ ∂g/∂p (envelope theorem), times ``load_scale``."""
        w, lam, p = self.unpack(z)
        gp = self.parameter_jacobian(w, p)
        return float(self.problem.load_scale * gp @ lam)

    def inner(self, a, b, z) -> float:
        """The continuation metric: states, the load functional λᵀ ∂g/∂p, and the parameter."""
        ws, wl, wp = self._metric_weights()
        w, _, p = self.unpack(z)
        gp = self.parameter_jacobian(w, p)
        n, m = self.n, self.m
        return float(ws * a[:n] @ b[:n] + wl * (gp @ a[n:n + m]) * (gp @ b[n:n + m]) + wp * a[-1] * b[-1])

    def _metric_weights(self):
        ws, wl, wp = self._weights
        return ws, (1.0 if wl is None else wl), wp

    def metric_vector(self, t, z) -> np.ndarray:
        """The row M t such that ⟨x, t⟩ = (M t) · x."""
        ws, wl, wp = self._metric_weights()
        w, _, p = self.unpack(z)
        gp = self.parameter_jacobian(w, p)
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
        penalised = 0.5 * (hessian + hessian.T) + penalty * (constraint_jacobian.T @ constraint_jacobian)
        matrix = sparse.csc_matrix(penalised)
        matrix.sum_duplicates()
        matrix.sort_indices()
        # the pattern repeats along a path: its Sparsity and symbolic factorisation are made once (a new
        # Sparsity from lists each time cost 1.5 of the 10 ms of a 2,126-row call)
        pattern = (matrix.indptr.tobytes(), matrix.indices.tobytes())
        new_pattern = self._kkt_linsol is None or self._kkt_pattern != pattern
        if new_pattern:
            self._kkt_pattern = pattern
            self._kkt_sparsity = ca.Sparsity(n, n, matrix.indptr.tolist(), matrix.indices.tolist())
            self._kkt_linsol = ca.Linsol("reduced_inertia", "ldl", self._kkt_sparsity)
        dm = ca.DM(self._kkt_sparsity, matrix.data.tolist())
        if new_pattern:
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
            guess[self.n: self.n + self.m] = self.parameter_jacobian(w, p)
            row = self.metric_vector(guess, z)
            bordered = sparse.vstack([jac, sparse.csr_matrix(row[None, :])]).tocsc()
            t = self._solve(bordered, rhs)
            if t is None:
                raise SolverError("tangent of the path is undefined (singular bordered Jacobian)",
                                  status="singular_tangent", hint="the KKT system is degenerate here: fix the "
                                  "rigid-body modes or move off the singular point")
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
