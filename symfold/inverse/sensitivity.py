"""The load coefficient of one mode on a fixed mesh and shortening, and its gradient from the NLP's sensitivity.

On a fixed mesh and shortenings δ̃, δ̃/2, δ̃/4 the load is c = (8λ₃ − 6λ₂ + λ₁)/(3 π Θ²)
(:mod:`symfold.mechanics.buckling`), λ_k the multiplier of the shortening constraint. Its derivative with
respect to the curve data p = (chord c̃0, κ̃g, κ̃g' at the collocation points) follows from the value
function Ẽ*(δ̃, p) of the NLP (docs/design.md): ∂Ẽ*/∂δ̃ = λ and ∂Ẽ*/∂p = ∂ℒ/∂p (the envelope theorem,
ℒ = Ẽ + λᵀg), so

    dλ/dp = ∂²Ẽ*/∂p∂δ̃ = d/dδ̃ (∂ℒ/∂p) = F_pᵀ dz/dδ̃,   K dz/dδ̃ = −∂F/∂δ̃ = −e,

with F = (∇_w ℒ, g) the KKT conditions, z = (w, λ), K = ∂F/∂z the KKT matrix at the solution and e the unit
vector of the shortening constraint (only g depends on δ̃, with ∂g/∂δ̃ = e). One sparse solve per shortening,
whatever the number of design variables. The chord's derivative (a linear collocation solve of the flat
curve) is taken by central differences in the design coefficients (accurate to ~1e-10, far below the rest).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from symfold.errors import SolverError
from symfold.inverse.family import bernstein
from symfold.mechanics.crease_nlp import POSITION, build_problem, flat_state, solve_shortening

CHORD_STEP = 1e-6  # central-difference step of the flat chord in the dimensionless coefficients
#: an evaluation starts from the previous one's creases if no coefficient moved by more than this fraction of the
#: largest (else from the generic guess)
WARM_STEP = 0.1
DIFFERENCE_STEP = 1e-4  # of the finite-difference gradient (method "differences"), relative to max(1, |b_k|)


_SENSITIVITY = {}


def _kkt_and_mixed(nlp):
    """CasADi (w, p, λ) -> (K on the free variables, ∂F/∂p) of the NLP's transcription (one per mesh)."""
    key = (nlp.mode, nlp.unit.intervals, nlp.unit.degree, nlp.unit.scheme)
    if key not in _SENSITIVITY:
        _SENSITIVITY[key] = _build_sensitivity(nlp)
    return _SENSITIVITY[key]


def _build_sensitivity(nlp):
    tr = nlp.transcription
    w, p, curve_p = tr["w"], tr["p"], tr["curve_parameters"]
    lam = ca.SX.sym("lam", tr["g"].shape[0])
    free = np.flatnonzero(~(np.isfinite(nlp.lbw) & (nlp.lbw == nlp.ubw))).tolist()
    lagrangian = tr["energy"] + ca.dot(lam, tr["g"])
    gradient = ca.gradient(lagrangian, w)[free]
    conditions = ca.vertcat(gradient, tr["g"])
    kkt = ca.horzcat(ca.jacobian(conditions, w)[:, free], ca.jacobian(conditions, lam))
    mixed = ca.jacobian(conditions, curve_p)
    function = ca.Function("design_sensitivity", [w, p, lam], [kkt, mixed])
    return function, len(free)


@dataclass
class ModeLoad:
    """c of ``mode`` for dimensionless Bernstein coefficients b on one mesh and shortening, with dc/db.

    Every evaluation starts its three solves from the previous evaluation's creases (warm start);
    ``solves`` and ``iterations`` count the inner IPOPT solves and their iterations."""

    mode: str
    family: object  # BernsteinFamily
    nodes: int
    shortening: float  # δ̃ of the first solve (units of L)
    tolerance: float
    degree: int = 3
    scheme: str = "legendre"
    method: str = "sensitivity"  # or "differences": central differences of c (the benchmarks' baseline)
    single: bool = False  # one solve at ``shortening``: the path's load λ(δ̃)/(π Θ²) there, not the critical load
    solves: int = 0
    iterations: int = 0
    _warm: list = field(default_factory=list, repr=False)
    _warm_from: np.ndarray = field(default=None, repr=False)
    _cache: dict = field(default_factory=dict, repr=False)

    def __call__(self, b, gradient: bool = True):
        """(c, dc/db or None) at b."""
        key = (np.asarray(b, dtype=float).tobytes(), gradient)
        if key not in self._cache:
            self._cache.clear()
            self._cache[key] = self._evaluate(np.asarray(b, dtype=float), gradient)
        return self._cache[key]

    def _evaluate(self, b, gradient):
        nlp = build_problem(self.mode, self.family.unit_curve(b), self.nodes, self.degree, self.scheme)
        turning = self.family.turning(b)
        scale = 1.0 / (math.pi * turning**2)
        solves = []
        # warm starts only from a nearby iterate: after a long step a crease of another branch (a higher mode)
        # could carry over, so the solve starts from the generic guess as the forward solve does
        near = self._warm_from is not None and self._warm_from.shape == b.shape and \
            np.max(np.abs(b - self._warm_from)) <= WARM_STEP * np.max(np.abs(self._warm_from))
        count = 1 if self.single else 3
        for k in range(count):
            warm = self._warm[k] if len(self._warm) == count and near else None
            if warm is None:
                guess = nlp.rescaled(solves[-1].w, math.sqrt(0.5)) if solves else None
                lam0 = None
            else:
                guess, lam0 = warm
            solve = solve_shortening(nlp, self.shortening / 2**k, w0=guess, lam0=lam0,
                                     multiplier_tolerance=0.01 * self.tolerance / scale, estimate_error=False)
            self.solves += 1
            self.iterations += max(solve.iterations, 0)
            ratio = solve.energy / solve.shortening
            if not (ratio > 0 and abs(solve.multiplier - ratio) <= 0.05 * ratio):
                raise SolverError(f"the {self.mode} solve of a design iterate converged to a non-physical state "
                                  f"(E/δy = {ratio:.3g}, multiplier {solve.multiplier:.3g})",
                                  status="invalid_mode_shape")
            solves.append(solve)
        self._warm, self._warm_from = [(s.w, s.multipliers) for s in solves], b.copy()
        lam = np.array([s.multiplier for s in solves])
        weights = np.array([1.0]) if self.single else np.array([1.0, -6.0, 8.0]) / 3.0
        combined = float(weights @ lam)
        value = scale * combined
        if not gradient:
            return value, None
        if self.method == "differences":
            return value, self._differences(b, value)
        dlam = np.array([self._multiplier_gradient(nlp, s, b) for s in solves])
        return value, scale * (weights @ dlam) - 2.0 * value / turning * self.family.turning_gradient()

    def take_warm_start(self, other: ModeLoad):
        """Start from ``other``'s last creases where they fit this mesh (the same mesh only)."""
        if other.nodes == self.nodes and other.single == self.single and other.shortening == self.shortening:
            self._warm, self._warm_from = other._warm, other._warm_from

    def _differences(self, b, value) -> np.ndarray:
        """dc/db by central differences (step DIFFERENCE_STEP max(1, |b_k|)): 2 n more evaluations."""
        warm, start, out = self._warm, self._warm_from, np.empty(b.size)
        for k in range(b.size):
            step = np.zeros(b.size)
            step[k] = DIFFERENCE_STEP * max(1.0, abs(b[k]))
            up, down = (self._evaluate(b + sign * step, False)[0] for sign in (1.0, -1.0))
            out[k] = (up - down) / (2.0 * step[k])
        self._warm, self._warm_from = warm, start
        return out

    def _multiplier_gradient(self, nlp, solve, b) -> np.ndarray:
        """dλ/db of one solve: F_pᵀ dz/dδ̃ (module docstring), chained through p(b)."""
        import scipy.sparse as sparse
        import scipy.sparse.linalg as linalg

        function, nfree = _kkt_and_mixed(nlp)
        p = np.concatenate([[solve.shortening], nlp.parameters])
        kkt, mixed = function(solve.w, p, solve.multipliers)
        K = _scipy(kkt, sparse)
        rhs = np.zeros(K.shape[0])
        rhs[nfree + nlp.shortening_constraint_index] = -1.0
        tangent = linalg.spsolve(K, rhs)
        if not np.all(np.isfinite(tangent)):
            raise SolverError("the KKT matrix of a design iterate is singular: no load sensitivity",
                              status="singular_kkt")
        dlam_dp = _scipy(mixed, sparse).T @ tangent  # (chord, κ̃g at the points, κ̃g' there)
        points = nlp.unit.collocation_stations.ravel()
        values, slopes = _basis(self.family, points)
        n = points.size
        return dlam_dp[0] * self._chord_gradient(nlp, b) + dlam_dp[1:1 + n] @ values + dlam_dp[1 + n:] @ slopes

    def _chord_gradient(self, nlp, b) -> np.ndarray:
        points = nlp.unit.collocation_stations.ravel()
        out = np.empty(b.size)
        for k in range(b.size):
            step = np.zeros(b.size)
            step[k] = CHORD_STEP * max(1.0, abs(b[k]))
            flat = [flat_state(nlp.unit, self.family.profile(b + sign * step, points)[0])[0] for sign in (1.0, -1.0)]
            chords = [np.linalg.norm(x[POSITION, -1]) for x in flat]
            out[k] = (chords[0] - chords[1]) / (2.0 * step[k])
        return out


def _basis(family, points):
    return bernstein(family.degree, points)


def _scipy(matrix: ca.DM, sparse):
    sp = matrix.sparsity()
    colind, row = sp.get_ccs()
    return sparse.csc_matrix((np.array(matrix.nonzeros()), row, colind), shape=(sp.size1(), sp.size2()))
