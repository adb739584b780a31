"""Initial guesses of the bistrip BVP: smooth shapes around the unloaded uniform state."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from symfold.bistrip.model import (
    CURVATURE,
    CURVATURE_DERIVATIVE,
    FORCE,
    MULTIPLIERS,
    TORSION,
    BistripParameters,
    global_moment,
    rhs,
)
from symfold.errors import GeometryError, SpecError


# --------------------------------------------------------------------------------------------
# initial guesses
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class InitialGuess:
    """A smooth starting shape: κ = κ0 + κ1 cos(π s/L), τ = τ0 + τ1 cos(π s/L) + τ2 cos(2π s/L)."""

    curvature: float | None = None  # κ0; default: curvature_factor × the uniform unloaded state's κ
    curvature_amplitude: float = 0.0
    torsion: float = 0.0
    torsion_amplitude: float = 0.0
    torsion_second: float = 0.0
    curvature_factor: float = 1.0  # used when curvature is None

    def states(self, stations, parameters: BistripParameters, applied_force) -> np.ndarray:
        stations = np.asarray(stations, dtype=float)
        L = parameters.length
        k0 = (self.curvature_factor * uniform_state_curvature(parameters) if self.curvature is None
              else float(self.curvature))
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
        x[CURVATURE], x[CURVATURE_DERIVATIVE], x[TORSION] = kappa, kappa_p, tau
        x[FORCE] = np.asarray(applied_force, dtype=float)[:, None]
        # multipliers from vanishing M1, M2 along the guess (linear in m12, m22)
        x[MULTIPLIERS] = _multipliers_for_zero_moment(x, parameters)
        return x


def _multipliers_for_zero_moment(x, parameters):
    """m12, m22 making M1 = M2 = 0 for the given κ, κ′, τ (M is affine in m12, m22)."""
    base = x.copy()
    base[MULTIPLIERS] = 0.0
    M0 = global_moment(base, parameters)[:2]
    columns = []
    for j in MULTIPLIERS:
        unit = base.copy()
        unit[j] = 1.0
        columns.append(global_moment(unit, parameters)[:2] - M0)
    # one 2 x 2 system a station, all solved in one call (LAPACK's solve of each, as one by one)
    A = np.stack([columns[0].T, columns[1].T], axis=2)  # (m, 2, 2): row i = M_i, column j = m_j2
    return np.linalg.solve(A, -M0.T[:, :, None])[:, :, 0].T


@lru_cache(maxsize=64)
def uniform_state_curvature(parameters: BistripParameters) -> float:
    """κ of the unloaded uniform state (N = 0, τ = 0, κ constant) of the derived system, by multisection: 16
    rounds of 32 sub-intervals (the 2^80 narrowing of 80 bisections, one vectorised evaluation a round)."""
    lo = parameters.minimum_curvature
    hi = 50.0 * lo + 10.0

    def residual(k):
        k = np.atleast_1d(np.asarray(k, dtype=float))
        x = np.zeros((8, k.size))
        x[CURVATURE] = k
        x[MULTIPLIERS] = _multipliers_for_zero_moment(x, parameters)
        return np.asarray(rhs(x, parameters))[CURVATURE_DERIVATIVE]  # κ″ must vanish

    a, b = residual([lo, hi])
    if not (np.isfinite(a) and np.isfinite(b)) or a * b > 0:
        raise SpecError("crease_stiffness", "the unloaded uniform state (the crease spring balancing the strips' "
                                            f"bending) has no curvature in [{lo:.6g}, {hi:.6g}]: above the largest "
                                            "|geodesic curvature| + margin it needs a stiffer crease spring or a "
                                            "rest angle further from zero")
    for _ in range(16):
        grid = np.linspace(lo, hi, 33)
        inner = residual(grid[1:-1])
        change = int(np.argmax(np.append(inner * a <= 0, True)))  # the first sub-interval whose sign changes
        lo, hi = grid[change], grid[change + 1]
        a = a if change == 0 else inner[change - 1]
    return float(0.5 * (lo + hi))

