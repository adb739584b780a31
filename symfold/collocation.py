"""Direct collocation on a uniform arclength mesh, shared by every boundary-value solver.

A mesh of ``intervals`` equal intervals on ``[0, length]``; in each, a Lagrange polynomial of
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

    def __post_init__(self):
        if not (isinstance(self.intervals, (int, np.integer)) and self.intervals >= 2):
            raise ValueError(f"intervals must be an integer >= 2, got {self.intervals!r}")
        if not (np.isfinite(self.length) and self.length > 0):
            raise ValueError(f"length must be positive and finite, got {self.length!r}")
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
        return self.length / self.intervals

    @property
    def nodes(self) -> np.ndarray:
        """Mesh points s_0 = 0, ..., s_N = length."""
        return np.linspace(0.0, self.length, self.intervals + 1)

    @property
    def collocation_stations(self) -> np.ndarray:
        """Arclength of every collocation point, shape (intervals, degree)."""
        return self.nodes[:-1, None] + self.h * self.tau[None, 1:]

    def defects(self, x_nodes, x_colloc, f_colloc):
        """Collocation and continuity equations (== 0).

        ``x_nodes`` is (nx, N+1); ``x_colloc`` (nx, N·d), column k·d + j the state at collocation
        point j of interval k; ``f_colloc`` the ODE right-hand side there (same shape).
        Returns a column of length nx·N·(d+1).
        """
        d, h, C, D = self.degree, self.h, self.C, self.D
        out = []
        for k in range(self.intervals):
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
        weights = np.tile(self.B[1:], self.intervals) * self.h
        return ca.mtimes(values_colloc, ca.DM(weights))

    def interpolate(self, values_nodes, values_colloc, stations):
        """Evaluate the piecewise collocation polynomial (numpy arrays) at ``stations``."""
        values_nodes = np.atleast_2d(values_nodes)
        values_colloc = np.atleast_2d(values_colloc)
        stations = np.asarray(stations, dtype=float)
        d, tau = self.degree, self.tau
        k = np.clip((stations / self.h).astype(int), 0, self.intervals - 1)
        local = stations / self.h - k
        out = np.zeros((values_nodes.shape[0], stations.size))
        for j in range(d + 1):
            basis = np.ones_like(local)
            for r in range(d + 1):
                if r != j:
                    basis *= (local - tau[r]) / (tau[j] - tau[r])
            column = values_nodes[:, k] if j == 0 else values_colloc[:, k * d + j - 1]
            out += column * basis
        return out
