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
from functools import cached_property

import casadi as ca
import numpy as np

SCHEMES = ("legendre", "radau")


def coefficients(degree: int, scheme: str = "legendre"):
    """Collocation points ``tau`` (with 0 prepended) and matrices ``C`` (derivative), ``D``
    (end-point extrapolation) and ``B`` (quadrature weights) on the unit interval."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
    if not (isinstance(degree, (int, np.integer)) and 1 <= degree <= 9):
        raise ValueError(f"degree must be an integer from 1 to 9, got {degree!r}")
    tau = np.append(0.0, ca.collocation_points(int(degree), scheme))
    d = int(degree)
    C = np.zeros((d + 1, d + 1))
    D = np.zeros(d + 1)
    B = np.zeros(d + 1)
    for j in range(d + 1):
        basis = np.poly1d([1.0])
        for r in range(d + 1):
            if r != j:
                basis *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
        D[j] = basis(1.0)
        derivative = np.polyder(basis)
        for r in range(d + 1):
            C[j, r] = derivative(tau[r])
        B[j] = np.polyint(basis)(1.0)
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
        Returns a column of length nx·N·(d+1).
        """
        d, C, D = self.degree, self.C, self.D
        out = []
        for k in range(self.intervals):
            h = float(self.widths[k])
            points = [x_nodes[:, k]] + [x_colloc[:, k * d + j] for j in range(d)]
            end = D[0] * points[0]
            for j in range(1, d + 1):
                slope = C[0, j] * points[0]
                for r in range(1, d + 1):
                    slope = slope + C[r, j] * points[r]
                out.append(slope - h * f_colloc[:, k * d + j - 1])
                end = end + D[j] * points[j]
            out.append(end - x_nodes[:, k + 1])
        return ca.vertcat(*out)

    def integral(self, values_colloc):
        """Quadrature of a running quantity given at the collocation points (1, N·d) or (m, N·d)."""
        weights = (self.B[1:][None, :] * self.widths[:, None]).reshape(-1)
        return ca.mtimes(values_colloc, ca.DM(weights))

    def interpolate(self, values_nodes, values_colloc, stations):
        """Evaluate the piecewise collocation polynomial (numpy arrays) at ``stations``."""
        values_nodes = np.atleast_2d(values_nodes)
        values_colloc = np.atleast_2d(values_colloc)
        stations = np.asarray(stations, dtype=float)
        d, tau = self.degree, self.tau
        k = np.clip(np.searchsorted(self.nodes, stations, side="right") - 1, 0, self.intervals - 1)
        local = (stations - self.nodes[k]) / self.widths[k]
        out = np.zeros((values_nodes.shape[0], stations.size))
        for j in range(d + 1):
            basis = np.ones_like(local)
            for r in range(d + 1):
                if r != j:
                    basis *= (local - tau[r]) / (tau[j] - tau[r])
            column = values_nodes[:, k] if j == 0 else values_colloc[:, k * d + j - 1]
            out += column * basis
        return out
