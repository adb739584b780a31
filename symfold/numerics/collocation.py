"""Direct collocation on an arclength mesh, shared by every boundary-value solver.

A mesh of ``intervals`` intervals on ``[0, length]`` — equal, or graded towards both ends by
``grading`` g ∈ [0, 1): mesh point k at u_k = (1 − g) k/N + g (1 − cos(π k/N))/2 of the length,
which clusters points in end layers (g → 1: Chebyshev–Lobatto spacing); in each, a Lagrange polynomial of
``degree`` through the interval's start point and ``degree`` collocation points (Gauss–Legendre
or Gauss–Radau). State continuity, the ODE at the collocation points and the quadrature of a
running cost are expressed with the coefficient matrices of :func:`coefficients`. Gauss–Legendre
of degree d has order 2d at the mesh points, Radau 2d − 1.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property

import casadi as ca
import numpy as np

SCHEMES = ("legendre", "radau")


def coefficients(degree: int, scheme: str = "legendre"):
    """Collocation points ``tau`` (with 0 prepended) and matrices ``C`` (derivative), ``D``
    (end-point extrapolation) and ``B`` (quadrature weights) on the unit interval.

    Barycentric Lagrange formulas: ``C[j, r] = l_j'(tau_r)`` from the barycentric weights, with each
    column summing to zero exactly (the derivative of a constant); ``D_j = l_j(1)`` in the second
    (normalised) barycentric form, which sums to one; ``B_j = ∫ l_j`` by a Gauss rule exact for the
    degree. Products of ``numpy.poly1d`` factors and their derivatives lose accuracy with the degree
    (3e-10 in ``C`` at degree 9), enough to let the buckling NLP shorten the crease for free by
    5e-9 (docs/buckling.md); these formulas are accurate to ~1e-14 up to degree 9.
    """
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
    if not (isinstance(degree, (int, np.integer)) and 1 <= degree <= 9):
        raise ValueError(f"degree must be an integer from 1 to 9, got {degree!r}")
    return _coefficients(int(degree), scheme)


@cache
def _coefficients(d: int, scheme: str):
    """:func:`coefficients`, computed once per degree and scheme (a mesh is made per solve; read-only arrays)."""
    tau = np.append(0.0, np.sort(np.asarray(ca.collocation_points(d, scheme), dtype=float)))
    n = d + 1
    difference = tau[:, None] - tau[None, :]
    np.fill_diagonal(difference, 1.0)
    weights = 1.0 / np.prod(difference, axis=1)  # barycentric weights w_j = 1/Π_{k≠j}(τ_j − τ_k)
    derivative = np.zeros((n, n))  # derivative[i, j] = l_j'(τ_i)
    for i in range(n):
        others = np.arange(n) != i
        derivative[i, others] = weights[others] / weights[i] / (tau[i] - tau[others])
        derivative[i, i] = -np.sum(derivative[i, others])
    C = derivative.T
    at_end = np.isclose(tau, 1.0, rtol=0.0, atol=1e-14)
    if np.any(at_end):
        D = at_end.astype(float)
    else:
        ratio = weights / (1.0 - tau)
        D = ratio / np.sum(ratio)
    nodes, quadrature = np.polynomial.legendre.leggauss(n + 1)
    nodes, quadrature = 0.5 * (nodes + 1.0), 0.5 * quadrature
    gap = nodes[:, None] - tau[None, :]
    hit = np.abs(gap) < 1e-14
    ratio = weights[None, :] / np.where(hit, 1.0, gap)
    basis = ratio / np.sum(ratio, axis=1, keepdims=True)
    rows = np.any(hit, axis=1)
    basis[rows] = hit[rows].astype(float)  # a quadrature node on a collocation point: l_j there is δ_ij
    B = quadrature @ basis
    for array in (tau, C, D, B):
        array.setflags(write=False)
    return tau, C, D, B


@dataclass(frozen=True)
class Mesh:
    """A uniform collocation mesh on ``[0, length]``."""

    intervals: int
    degree: int = 3
    scheme: str = "legendre"
    length: float = 1.0
    grading: float = 0.0

    def __post_init__(self):
        if not (isinstance(self.intervals, (int, np.integer)) and self.intervals >= 2):
            raise ValueError(f"intervals must be an integer >= 2, got {self.intervals!r}")
        if not (np.isfinite(self.length) and self.length > 0):
            raise ValueError(f"length must be positive and finite, got {self.length!r}")
        if not (np.isfinite(self.grading) and 0.0 <= self.grading < 1.0):
            raise ValueError(f"grading must be in [0, 1), got {self.grading!r}")
        coefficients(self.degree, self.scheme)  # validates degree and scheme

    @cached_property
    def _coefficients(self):
        return coefficients(self.degree, self.scheme)

    @cached_property
    def _defect_matrices(self):
        # one product per interval with the (zero-free) coefficient matrices: the same sums in the same
        # order as the stage-by-stage expressions, so the same values and Jacobian pattern, built 2-5x faster
        return (ca.sparsify(ca.DM(self.C[:, 1:])), ca.sparsify(ca.DM(np.asarray(self.D, dtype=float).reshape(-1, 1))))

    @property
    def tau(self):
        return self._coefficients[0]

    @property
    def C(self):
        return self._coefficients[1]

    @property
    def D(self):
        return self._coefficients[2]

    @property
    def B(self):
        return self._coefficients[3]

    @property
    def h(self) -> float:
        """The interval width of a uniform mesh (graded meshes: see ``widths``)."""
        if self.grading:
            raise ValueError("a graded mesh has no single interval width: use Mesh.widths")
        return self.length / self.intervals

    @cached_property
    def nodes(self) -> np.ndarray:
        """Mesh points s_0 = 0, ..., s_N = length."""
        u = np.linspace(0.0, 1.0, self.intervals + 1)
        if self.grading:
            u = (1.0 - self.grading) * u + self.grading * 0.5 * (1.0 - np.cos(np.pi * u))
            u[0], u[-1] = 0.0, 1.0
        return self.length * u

    @cached_property
    def widths(self) -> np.ndarray:
        """Interval widths s_{k+1} − s_k, shape (intervals,)."""
        return np.diff(self.nodes)

    @property
    def collocation_stations(self) -> np.ndarray:
        """Arclength of every collocation point, shape (intervals, degree)."""
        return self.nodes[:-1, None] + self.widths[:, None] * self.tau[None, 1:]

    def defects(self, x_nodes, x_colloc, f_colloc):
        """Collocation and continuity equations (== 0).

        ``x_nodes`` is (nx, N+1); ``x_colloc`` (nx, N·d), column k·d + j the state at collocation
        point j of interval k; ``f_colloc`` the ODE right-hand side there (same shape).
        Returns a column of length nx·N·(d+1): per interval, the d stage equations, then continuity.
        """
        d = self.degree
        return ca.vertcat(*[self.interval_defects(x_nodes[:, k], x_colloc[:, k * d:(k + 1) * d], x_nodes[:, k + 1],
                                                  float(self.widths[k]), f_colloc[:, k * d:(k + 1) * d])
                            for k in range(self.intervals)])

    def interval_defects(self, start, stages, following, width, f_stages):
        """One interval's equations of :meth:`defects`: the d stage equations (column-major), then continuity.

        ``start`` and ``following`` are the states at the interval's mesh points (nx,), ``stages`` and
        ``f_stages`` the states and the right-hand side at its collocation points (nx, d), ``width`` its
        length (a number or a symbol: the same operations either way, so a per-interval Function mapped over
        the intervals gives the values of the whole-mesh expression)."""
        slopes, end = self._defect_matrices
        points = ca.horzcat(start, stages)
        return ca.vertcat(ca.vec(ca.mtimes(points, slopes) - width * f_stages), ca.mtimes(points, end) - following)

    def integral(self, values_colloc):
        """Quadrature of a running quantity given at the collocation points (1, N·d) or (m, N·d)."""
        weights = (self.B[1:][None, :] * self.widths[:, None]).reshape(-1)
        return ca.mtimes(values_colloc, ca.DM(weights))

    def solve_linear(self, matrices, start, forcing=None):
        """The collocation solution of the linear ODE x' = A(s) x + f(s), x(0) = ``start`` (numpy).

        ``matrices`` is (N·d, n, n): A at every collocation point (column order of ``defects``);
        ``forcing`` (n, N·d) or None. Each interval's collocation equations are one linear solve
        (all intervals at once), then the interval maps are chained. Returns ``(x_nodes, x_colloc)``
        of shapes (n, N+1) and (n, N·d), which satisfy ``defects`` to round-off.
        """
        matrices = np.asarray(matrices, dtype=float)
        N, d = self.intervals, self.degree
        n = matrices.shape[-1]
        if matrices.shape != (N * d, n, n):
            raise ValueError(f"matrices must have shape {(N * d, n, n)}, got {matrices.shape}")
        start = np.asarray(start, dtype=float).reshape(n)
        forcing = np.zeros((n, N * d)) if forcing is None else np.asarray(forcing, dtype=float).reshape(n, N * d)
        C, D, h = self.C, self.D, self.widths
        A = matrices.reshape(N, d, n, n)
        eye = np.eye(n)
        system = np.zeros((N, d, n, d, n))  # row block j (stage equation), column block r (stage value)
        for j in range(d):
            for r in range(d):
                system[:, j, :, r, :] = C[r + 1, j + 1] * eye
            system[:, j, :, j, :] -= h[:, None, None] * A[:, j]
        right = np.zeros((N, d, n, n + 1))
        for j in range(d):
            right[:, j, :, :n] = -C[0, j + 1] * eye
            right[:, j, :, n] = h[:, None] * forcing[:, np.arange(N) * d + j].T
        solved = np.linalg.solve(system.reshape(N, d * n, d * n), right.reshape(N, d * n, n + 1))
        solved = solved.reshape(N, d, n, n + 1)  # stage value j = solved[:, j, :, :n] x_k + solved[:, j, :, n]
        transfer = D[0] * eye + np.einsum("j,kjab->kab", D[1:], solved[..., :n])
        offset = np.einsum("j,kja->ka", D[1:], solved[..., n])
        x_nodes = np.zeros((n, N + 1))
        x_nodes[:, 0] = start
        for k in range(N):
            x_nodes[:, k + 1] = transfer[k] @ x_nodes[:, k] + offset[k]
        stages = np.einsum("kjab,bk->kja", solved[..., :n], x_nodes[:, :-1]) + solved[..., n]
        return x_nodes, stages.reshape(N * d, n).T

    def _lagrange(self, stations, points, column):
        """Σ_j column(k, j) ℓ_j(local) at ``stations``: in each station's interval k, the Lagrange polynomial
        through the local ``points`` (column(k, j) the values at point j, one row per component)."""
        stations = np.asarray(stations, dtype=float)
        k = np.clip(np.searchsorted(self.nodes, stations, side="right") - 1, 0, self.intervals - 1)
        local = (stations - self.nodes[k]) / self.widths[k]
        offsets = [local - point for point in points]  # local − τ_r, once for every basis polynomial
        out = 0.0
        for j in range(len(points)):
            # ℓ_j = Π_(r≠j) (local − τ_r)/(τ_j − τ_r), multiplied in the order of r (the first factor alone: 1·x = x)
            factors = [offsets[r] / (points[j] - points[r]) for r in range(len(points)) if r != j]
            basis = factors[0] if factors else np.ones_like(local)
            for factor in factors[1:]:
                basis = basis * factor
            out = out + column(k, j) * basis
        return np.atleast_2d(out)

    def interpolate_controls(self, values_colloc, stations):
        """Evaluate the piecewise polynomial of degree d − 1 through each interval's collocation values (a
        control's: it has no node values) at ``stations``."""
        values_colloc = np.atleast_2d(values_colloc)
        d = self.degree
        return self._lagrange(stations, self.tau[1:], lambda k, j: values_colloc[:, k * d + j])

    def interpolate(self, values_nodes, values_colloc, stations):
        """Evaluate the piecewise collocation polynomial (numpy arrays) at ``stations``."""
        values_nodes = np.atleast_2d(values_nodes)
        values_colloc = np.atleast_2d(values_colloc)
        d = self.degree
        return self._lagrange(stations, self.tau, lambda k, j: values_nodes[:, k] if j == 0
                              else values_colloc[:, k * d + j - 1])
