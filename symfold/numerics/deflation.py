"""Deflated Newton: more than one solution of a square system F(w) = 0 from the same starts.

Once solutions w*_1, …, w*_k are known, Newton's method is applied to the deflated system

    G(w) = M(w) F(w),    M(w) = Π_j (1/‖w − w*_j‖^p + σ)

(Farrell, Birkisson & Funke, SIAM J. Sci. Comput. 37, A2026, 2015): G has the same zeros as F except the
known ones, where M → ∞ removes them (for p ≥ 1 and nonsingular F_w), and σ > 0 keeps G ≈ σ^k F far from
them so the iteration is not drawn to infinity. Its Jacobian by the product rule is

    G_w = M F_w + F (∇M)ᵀ,

the sparse Jacobian plus a rank-one term. It is never formed: with d = −F_w⁻¹ F (the undeflated Newton
step), Sherman–Morrison gives the deflated step

    δ = d / (1 − (∇ ln M)ᵀ d),

so a deflated step costs one sparse factorisation, like an undeflated one. The norm is a weighted one,
‖v‖² = Σ ωi vi², so that a caller can make it mesh-independent (quadrature weights of a collocation mesh).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

#: the status of a converged solve
CONVERGED = "Solve_Succeeded"
#: ln of the largest float: a distance d with p ln d below −this has d^-p beyond it
_LOG_MAX = math.log(np.finfo(float).max)


@dataclass(frozen=True)
class Deflation:
    """The deflation operator M(w) of the known solutions (power p, shift σ, metric weights ω)."""

    solutions: tuple = ()
    power: float = 2.0
    shift: float = 1.0
    weights: np.ndarray | None = None  # ω; None: the plain Euclidean norm

    def __post_init__(self):
        if not (np.isfinite(self.power) and self.power >= 1.0):
            raise ValueError(f"deflation power must be >= 1, got {self.power!r}")
        if not (np.isfinite(self.shift) and self.shift >= 0.0):
            raise ValueError(f"deflation shift must be >= 0, got {self.shift!r}")

    def with_solution(self, w) -> Deflation:
        """The operator with one more solution deflated."""
        return Deflation(self.solutions + (np.array(w, dtype=float),), self.power, self.shift, self.weights)

    def distance(self, a, b) -> float:
        """‖a − b‖ in the operator's metric."""
        return self._norm(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))

    def _norm(self, difference) -> float:
        """The weighted norm, scaled by the largest entry first (no overflow far from a solution, where a
        diverging iterate may be)."""
        weights = 1.0 if self.weights is None else self.weights
        largest = float(np.max(np.abs(difference))) if np.size(difference) else 0.0
        if largest == 0.0 or not math.isfinite(largest):
            return largest
        return largest * float(np.sqrt(np.sum(weights * (difference / largest) ** 2)))

    def factors(self, w):
        """(M(w), ∇ ln M(w)); M = ∞ (and a zero gradient) at a deflated solution."""
        weights = 1.0 if self.weights is None else self.weights
        value, log_gradient = 1.0, np.zeros(np.size(w))
        for known in self.solutions:
            difference = np.asarray(w, dtype=float) - known
            d = self._norm(difference)
            # at a deflated solution, or so near one that d^-p overflows (then ∇ ln M would be ∞/∞)
            if d == 0.0 or self.power * math.log(d) < -_LOG_MAX:
                return np.inf, np.zeros(np.size(w))
            if d == math.inf:  # an iterate gone to infinity: the factor is the shift, its gradient zero
                value *= self.shift
                continue
            value *= d ** -self.power + self.shift  # (d^-p underflows to 0 far away)
            # ∂(d^-p)/∂w = −p d^(−p−2) ω (w − w*), over the factor: −p ω (w − w*)/(d² (1 + shift d^p)), with
            # (w − w*)/d of order one divided by d twice (d² underflows first)
            share = 1.0 / (1.0 + self.shift * math.exp(min(self.power * math.log(d), 700.0))) if self.shift else 1.0
            log_gradient += -self.power * weights * (difference / d) / d * share
        return value, log_gradient

    def jacobian(self, w, residual, jacobian) -> sparse_linalg.LinearOperator:
        """G_w = M F_w + F (∇M)ᵀ at w as a linear operator (the product rule on the sparse Jacobian)."""
        value, log_gradient = self.factors(w)
        gradient = value * log_gradient
        residual = np.asarray(residual, dtype=float)
        n = residual.size
        return sparse_linalg.LinearOperator(
            (n, n), matvec=lambda v: value * (jacobian @ np.ravel(v)) + residual * float(gradient @ np.ravel(v)),
            dtype=float)

    def step(self, w, undeflated_step) -> np.ndarray:
        """The deflated Newton step δ = d / (1 − (∇ ln M)ᵀ d) from the undeflated one d = −F_w⁻¹ F."""
        _, log_gradient = self.factors(w)
        denominator = 1.0 - float(log_gradient @ undeflated_step)
        if not np.isfinite(denominator) or abs(denominator) < 1e-14:
            return np.full_like(undeflated_step, np.nan)
        return undeflated_step / denominator


@dataclass(frozen=True)
class DeflatedSolve:
    """One deflated Newton solve: the last iterate, its status, iterations and residual."""

    w: np.ndarray
    status: str
    iterations: int
    residual: float  # max|F(w)| (undeflated)

    @property
    def success(self) -> bool:
        return self.status == CONVERGED


def fraction_to_boundary(w, step, lower, fraction: float = 0.99) -> float:
    """The largest t ≤ 1 (times ``fraction``) keeping w + t step ≥ ``lower`` where the bound is finite."""
    moving_down = np.isfinite(lower) & (step < 0)
    if not np.any(moving_down):
        return 1.0
    room = (w[moving_down] - lower[moving_down]) / -step[moving_down]
    return min(1.0, fraction * float(np.min(room)))


def _factor_solve(matrix, rhs, column_order):
    try:
        with np.errstate(all="ignore"):
            return sparse_linalg.splu(sparse.csc_matrix(matrix), permc_spec=column_order).solve(rhs)
    except RuntimeError:
        return None


def deflated_newton(evaluate, w0, deflation: Deflation, *, tol: float = 1e-10, max_iterations: int = 60,
                    lower=None, column_order: str = "COLAMD", min_distance: float = 0.0,
                    damping: str = "none") -> DeflatedSolve:
    """Newton's method on G = M F from ``w0``; ``evaluate(w) -> (F, F_w sparse)``.

    Each step is the deflated one (Sherman–Morrison on the sparse LU of F_w), kept inside ``lower``
    (fraction to the boundary) and, with ``damping="merit"``, halved until ‖G‖ decreases; the default
    ``"none"`` takes the full step (as Farrell et al. do: a monotone ‖G‖ stops the iteration at the ridges
    M raises around each deflated solution, and on the test system it finds half as many roots). Converged when
    max|F| ≤ ``tol`` at a point farther than ``min_distance`` from every deflated solution (status
    "Solve_Succeeded"); otherwise "Converged_To_Deflated_Solution", "Singular_Jacobian",
    "Line_Search_Failed", "Invalid_Number_Detected" or "Maximum_Iterations_Exceeded".
    """
    w = np.array(w0, dtype=float)
    lower = None if lower is None else np.asarray(lower, dtype=float)
    F, J = evaluate(w)
    F = np.asarray(F, dtype=float)

    def merit(w, F):
        value, _ = deflation.factors(w)
        with np.errstate(over="ignore", invalid="ignore"):  # a diverging trial point: an infinite merit
            return value * float(np.linalg.norm(F))

    current = merit(w, F)
    for iteration in range(max_iterations + 1):
        largest = float(np.max(np.abs(F))) if F.size else 0.0
        if not np.isfinite(largest):
            return DeflatedSolve(w, "Invalid_Number_Detected", iteration, largest)
        if largest <= tol:
            near = min((deflation.distance(w, known) for known in deflation.solutions), default=np.inf)
            status = CONVERGED if near > min_distance else "Converged_To_Deflated_Solution"
            return DeflatedSolve(w, status, iteration, largest)
        if iteration == max_iterations:
            break
        d = _factor_solve(J, -F, column_order)
        if d is None or not np.all(np.isfinite(d)):
            return DeflatedSolve(w, "Singular_Jacobian", iteration, largest)
        delta = deflation.step(w, d)
        if not np.all(np.isfinite(delta)):
            return DeflatedSolve(w, "Singular_Jacobian", iteration, largest)
        t = 1.0 if lower is None else fraction_to_boundary(w, delta, lower)
        while t > 1e-8:
            trial = w + t * delta
            trial_F, trial_J = evaluate(trial)
            trial_F = np.asarray(trial_F, dtype=float)
            trial_merit = merit(trial, trial_F)
            if np.isfinite(trial_merit) and (trial_merit < current or damping == "none"):
                break
            t *= 0.5
        else:
            return DeflatedSolve(w, "Line_Search_Failed", iteration, largest)
        w, F, J, current = trial, trial_F, trial_J, trial_merit
    return DeflatedSolve(w, "Maximum_Iterations_Exceeded", max_iterations, float(np.max(np.abs(F))))


@dataclass
class Search:
    """Distinct solutions found from a list of starts, and every solve tried."""

    solutions: list = field(default_factory=list)  # arrays, in the order found
    origins: list = field(default_factory=list)  # per solution: the label of the start that found it
    attempts: list = field(default_factory=list)  # per solve: {"start", "status", "iterations", "found"}


def find_solutions(evaluate, starts, *, deflation: Deflation | None = None, tol: float = 1e-10,
                   max_iterations: int = 60, lower=None, column_order: str = "COLAMD", max_solutions: int = 16,
                   max_per_start: int = 8, same: float = 1e-6, accept=None, known=()) -> Search:
    """Deflated Newton from each start in turn, deflating every solution found, until each start fails
    (undamped, then damped by backtracking on ‖G‖).

    ``starts``: iterable of (label, w0). Two solutions are the same when their distance in the deflation
    metric is at most ``same`` × (1 + the larger norm). ``accept(w) -> bool`` can refuse a converged point
    (e.g. a mesh artefact); a refused point is deflated too, so the search moves on, but not returned.
    ``known``: (label, w) solutions found before (listed first, deflated from the start).
    """
    deflation = deflation or Deflation()
    search = Search()
    for label, w in known:
        deflation = deflation.with_solution(w)
        search.solutions.append(np.array(w, dtype=float))
        search.origins.append(label)
    refused: list = []
    zero = None
    for label, w0 in starts:
        for _ in range(max_per_start):
            if len(search.solutions) >= max_solutions:
                return search
            if zero is None:
                zero = np.zeros(np.size(w0))
            for damping in ("none", "merit"):  # the full step first, then backtracking on ‖G‖
                solve = deflated_newton(evaluate, w0, deflation, tol=tol, max_iterations=max_iterations,
                                        lower=lower, column_order=column_order, damping=damping)
                if solve.success:
                    break
            record = {"start": label, "status": solve.status, "iterations": solve.iterations, "found": None}
            search.attempts.append(record)
            if not solve.success:
                break
            scale = 1.0 + max([deflation.distance(solve.w, zero)]
                              + [deflation.distance(k, zero) for k in search.solutions + refused])
            known = [deflation.distance(solve.w, k) for k in search.solutions + refused]
            if known and min(known) <= same * scale:  # a known solution reached despite the deflation
                record["status"] = "Converged_To_Deflated_Solution"
                break
            deflation = deflation.with_solution(solve.w)
            if accept is not None and not accept(solve.w):
                record["status"] = "refused"
                refused.append(solve.w)
                continue
            record["found"] = len(search.solutions)
            search.solutions.append(solve.w)
            search.origins.append(label)
    return search


__all__ = ["CONVERGED", "Deflation", "DeflatedSolve", "Search", "deflated_newton", "find_solutions",
           "fraction_to_boundary"]
