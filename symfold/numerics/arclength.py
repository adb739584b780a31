"""Pseudo-arclength continuation of a square system G(w, λ) = 0, with limit points and branch points.

The companion of ``symfold.numerics.continuation`` (which continues the KKT system of an NLP) for
boundary-value problems posed as a square system, such as the bistrip's collocation equations: the
solution curve z(σ) = (w, λ) of G(w, λ) = 0 is followed by a tangent predictor and a Newton corrector
on G bordered by the pseudo-arclength equation ⟨z − z_pred, t⟩ = 0 (Keller). Along the curve,

* a limit point (fold) of λ is a sign change of dλ/dσ;
* a simple branch point is a sign change of det [G_w  G_λ; tᵀ] (the bordered Jacobian stays regular at
  folds and is singular exactly where two branches cross); it is located by bisection on σ and the
  other branch is entered along the second null vector of [G_w  G_λ] (``switch_branch``).

The metric is ⟨a, b⟩ = a_w·b_w / n + a_λ b_λ (states in RMS terms). Lower bounds on w (e.g. κ ≥ |κg|)
are checked after each step; a step that would cross them is shortened.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from symfold.errors import SolverError


@dataclass
class CurvePoint:
    """One point of a traced curve: the state, the parameter, the unit tangent and the test functions."""

    w: np.ndarray
    parameter: float
    tangent: np.ndarray
    arclength: float = 0.0
    iterations: int = 0
    branch_test: int = 0  # sign of det [G_w G_λ; tᵀ]
    info: dict = field(default_factory=dict)


def _permutation_parity(perm) -> int:
    """+1 for an even permutation, −1 for an odd one: (−1)^(n − number of cycles), the cycles being the
    connected components of the graph i → perm[i]."""
    import scipy.sparse as sparse
    from scipy.sparse.csgraph import connected_components

    perm = np.asarray(perm)
    n = perm.size
    if n == 0:
        return 1
    graph = sparse.csr_matrix((np.ones(n), perm, np.arange(n + 1)), shape=(n, n))
    cycles, _ = connected_components(graph, directed=True, connection="weak")
    return -1 if (n - cycles) % 2 else 1


def determinant_sign(lu) -> int:
    """sign det A from a SuperLU factorisation Pr A Pc = L U (L unit lower triangular)."""
    diagonal = lu.U.diagonal()
    sign = int(np.prod(np.sign(diagonal)))
    return sign * _permutation_parity(lu.perm_r) * _permutation_parity(lu.perm_c)


class PseudoArclength:
    """Continuation of G(w, λ) = 0 given ``evaluate(w, λ) -> (G, G_w (sparse), G_λ)``."""

    def __init__(self, evaluate, n: int, *, lower=None, tol: float = 1e-10, max_newton: int = 12,
                 parameter_weight: float = 1.0, residual=None, column_order: str = "COLAMD"):
        self.evaluate = evaluate
        self.column_order = column_order  # SuperLU's permc_spec for the bordered matrix
        self.residual = residual if residual is not None else (lambda w, parameter: evaluate(w, parameter)[0])
        self.n = int(n)
        self.lower = None if lower is None else np.asarray(lower, dtype=float)
        self.tol = float(tol)
        self.max_newton = int(max_newton)
        self.weights = (1.0 / max(self.n, 1), float(parameter_weight))
        self.counters = {"newton_iterations": 0, "chord_iterations": 0, "factorisations": 0,
                         "residual_evaluations": 0}
        self._chord = None  # (the point's w, its bordered LU, the border row): the next step's chord matrix

    # -- linear algebra -----------------------------------------------------------------------
    def _unit_parameter(self) -> np.ndarray:
        out = np.zeros(self.n + 1)
        out[-1] = 1.0
        return out

    def metric(self, t) -> np.ndarray:
        out = np.array(t, dtype=float) * self.weights[0]
        out[-1] = t[-1] * self.weights[1]
        return out

    def norm(self, t) -> float:
        return float(np.sqrt(max(np.dot(self.metric(t), t), 0.0)))

    def bordered(self, jacobian, g_parameter, row):
        matrix = sparse.vstack([sparse.hstack([jacobian, sparse.csc_matrix(np.asarray(g_parameter)[:, None])]),
                                sparse.csr_matrix(np.asarray(row)[None, :])], format="csc")
        self.counters["factorisations"] += 1
        try:
            return sparse_linalg.splu(matrix, permc_spec=self.column_order)
        except RuntimeError:
            return None

    def tangent(self, w, parameter, previous=None, seed: int = 0) -> tuple[np.ndarray, int]:
        """The unit tangent at (w, λ), oriented along ``previous`` (else +λ), and the branch-test sign.

        One factorisation of [G_w G_λ; cᵀ] with c = M·previous: since cᵀt > 0 its determinant has the sign
        of det [G_w G_λ; (M t)ᵀ] (both are (c·t̂) times the same constant for the unit null vector t̂), so it
        gives the branch test too; it is kept as the chord matrix of the next step from this point.
        """
        _, jacobian, g_parameter = self.evaluate(w, parameter)
        rows = []
        if previous is not None:
            rows.append(self.metric(previous))
        rows.append(self._unit_parameter())
        rows.append(np.random.default_rng(seed).standard_normal(self.n + 1))
        rhs = np.zeros(self.n + 1)
        rhs[-1] = 1.0
        for row in rows:
            lu = self.bordered(jacobian, g_parameter, row)
            if lu is None:
                continue
            t = lu.solve(rhs)
            if not np.all(np.isfinite(t)):
                continue
            t = t / self.norm(t)
            flip = (np.dot(self.metric(previous), t) < 0) if previous is not None else (t[-1] < 0)
            if flip:
                t = -t
            sign = determinant_sign(lu) * (1 if np.dot(row, t) > 0 else -1)
            self._chord = (w, lu, row)
            return t, int(sign)
        raise SolverError("the tangent of the solution curve is undefined (the bordered Jacobian is singular)",
                          status="singular_tangent")

    # -- corrector ----------------------------------------------------------------------------
    def correct(self, w, parameter, t, section=None, fix_parameter: bool = False, chord=None):
        """Newton on G = 0 and ⟨z − z0, section⟩ = 0 from z0 = (w, λ) (or λ fixed); None if it fails.

        ``chord`` = (LU, row): first iterate with that factorisation (the bordered matrix at the previous
        point, whose border row is the section); a slow contraction switches to full Newton.
        """
        z0 = np.append(w, parameter)
        z = z0.copy()
        section = t if section is None else section
        row = self._unit_parameter() if fix_parameter else self.metric(section)
        if chord is not None and not fix_parameter:
            lu, row = chord
            previous = None
            for iteration in range(1, 9):
                g = self.residual(z[:-1], z[-1])
                self.counters["residual_evaluations"] += 1
                arc = float(row @ (z - z0))
                if not np.all(np.isfinite(g)):
                    return None
                if np.max(np.abs(g)) <= self.tol and abs(arc) <= self.tol:
                    return z[:-1], float(z[-1]), iteration - 1
                dz = lu.solve(-np.append(g, arc))
                self.counters["chord_iterations"] += 1
                size = float(np.max(np.abs(dz)))
                if not np.all(np.isfinite(dz)) or (previous is not None and size > 0.3 * previous):
                    break
                previous = size
                z = z + dz
        previous = None
        for iteration in range(1, self.max_newton + 1):
            g, jacobian, g_parameter = self.evaluate(z[:-1], z[-1])
            self.counters["residual_evaluations"] += 1
            arc = float(row @ (z - z0))
            if not np.all(np.isfinite(g)):
                return None
            if np.max(np.abs(g)) <= self.tol and abs(arc) <= self.tol:
                return z[:-1], float(z[-1]), iteration - 1
            lu = self.bordered(jacobian, g_parameter, row)
            if lu is None:
                return None
            dz = lu.solve(-np.append(g, arc))
            self.counters["newton_iterations"] += 1
            if not np.all(np.isfinite(dz)):
                return None
            size = float(np.max(np.abs(dz)))
            if previous is not None and size > 0.5 * previous and size > 1e3 * self.tol:
                return None  # not contracting: a shorter step will do better
            previous = size
            z = z + dz
        g = self.residual(z[:-1], z[-1])
        if np.max(np.abs(g)) <= max(self.tol, 1e-9):
            return z[:-1], float(z[-1]), self.max_newton
        return None

    def admissible(self, w) -> bool:
        return self.lower is None or bool(np.all(w >= self.lower))

    # -- one step -------------------------------------------------------------------------------
    def step(self, point: CurvePoint, ds: float, direction=None):
        """Predict along the tangent (or ``direction``) by ``ds`` and correct; the new point or None."""
        t = point.tangent if direction is None else direction
        z_pred = np.append(point.w, point.parameter) + ds * t
        chord = None
        if direction is None and self._chord is not None and self._chord[0] is point.w:
            chord = self._chord[1:]
        corrected = self.correct(z_pred[:-1], z_pred[-1], t, chord=chord)
        if corrected is None:
            return None
        w, parameter, iterations = corrected
        if not self.admissible(w):
            return None
        tangent, sign = self.tangent(w, parameter, previous=t)
        arclength = point.arclength + self.norm(np.append(w - point.w, parameter - point.parameter))
        return CurvePoint(w, parameter, tangent, arclength, iterations, sign)

    def land(self, point: CurvePoint, parameter: float):
        """The point of the curve at exactly ``parameter``, from a neighbouring point (λ-section Newton)."""
        t = point.tangent
        if abs(t[-1]) < 1e-14:
            return None
        ds = (parameter - point.parameter) / t[-1]
        z_pred = np.append(point.w, point.parameter) + ds * t
        corrected = self.correct(z_pred[:-1], parameter, t, fix_parameter=True)
        if corrected is None or not self.admissible(corrected[0]):
            return None
        w, value, iterations = corrected
        tangent, sign = self.tangent(w, value, previous=t)
        arclength = point.arclength + self.norm(np.append(w - point.w, value - point.parameter))
        return CurvePoint(w, value, tangent, arclength, iterations, sign)

    # -- branch points --------------------------------------------------------------------------
    def locate_branch_point(self, before: CurvePoint, after: CurvePoint, iterations: int = 30,
                            precision: float = 1e-7):
        """Bisection on the arclength between two points whose branch tests differ; returns the two
        points that bracket the branch point closest (the branch point is between them)."""
        low, high = before, after
        for _ in range(iterations):
            gap = high.arclength - low.arclength
            if gap <= precision:
                break
            middle = self.step(low, 0.5 * gap)
            if middle is None:
                break
            if middle.branch_test == low.branch_test:
                low = middle
            else:
                high = middle
        return low, high

    def switch_branch(self, low: CurvePoint, high: CurvePoint, ds: float, prefer_parameter_sign: float = 0.0,
                      direction=None):
        """Step onto the other branch through the branch point between ``low`` and ``high``.

        The null space of [G_w G_λ] at a simple branch point is spanned by the current tangent t1 and a
        second vector φ; φ is the null vector of the bordered matrix [G_w G_λ; t1ᵀ], found by inverse
        iteration at the midpoint. The predictor is z* ± ds φ, corrected on the section ⟨z − z_pred, φ⟩.
        ``prefer_parameter_sign``: take the direction along which λ grows (+1) or falls (−1) first.
        ``direction``: the second null vector when the caller knows it (e.g. from the bifurcation equation).
        """
        w = 0.5 * (low.w + high.w)
        parameter = 0.5 * (low.parameter + high.parameter)
        t1 = low.tangent / self.norm(low.tangent)
        if direction is None:
            _, jacobian, g_parameter = self.evaluate(w, parameter)
            lu = self.bordered(jacobian, g_parameter, self.metric(t1))
            if lu is None:
                raise SolverError("no factorisation at the branch point", status="branch_switch_failed")
            phi = np.random.default_rng(1).standard_normal(self.n + 1)
            for _ in range(3):
                phi = lu.solve(phi)
                phi = phi / self.norm(phi)
        else:
            phi = np.array(direction, dtype=float)
        phi = phi - np.dot(self.metric(t1), phi) * t1
        phi = phi / self.norm(phi)
        directions = [phi, -phi]
        if prefer_parameter_sign and np.sign(phi[-1]) != np.sign(prefer_parameter_sign) and phi[-1] != 0:
            directions = [-phi, phi]
        start = CurvePoint(w, parameter, t1, 0.5 * (low.arclength + high.arclength))
        for direction in directions:
            for scale in (1.0, 0.5, 0.25):
                z_pred = np.append(w, parameter) + scale * ds * direction
                corrected = self.correct(z_pred[:-1], z_pred[-1], direction)
                if corrected is None or not self.admissible(corrected[0]):
                    continue
                new_w, new_parameter, iterations = corrected
                offset = np.append(new_w - w, new_parameter - parameter)
                # on the other branch the step left along φ, not back along t1
                if abs(np.dot(self.metric(t1), offset)) > 0.5 * self.norm(offset):
                    continue
                tangent, sign = self.tangent(new_w, new_parameter, previous=direction)
                return CurvePoint(new_w, new_parameter, tangent, start.arclength + self.norm(offset), iterations,
                                  sign, {"switched_from": start})
        raise SolverError("could not step onto the branch that crosses at the branch point",
                          status="branch_switch_failed")
