"""Design families of the reference curve: κg(s) a Bernstein polynomial of n + 1 coefficients (docs/design.md).

κg(s) = Σ_k a_k B_k(s/L), B_k(u) = C(n, k) u^k (1 − u)^(n−k), on s ∈ [0, L]: a one-piece spline whose
coefficients bound it (B_k ≥ 0 and Σ B_k = 1, so min a_k ≤ κg(s) ≤ max a_k: positive coefficients mean
no inflection) and whose total turning is linear in them, Θ = ∫ κg ds = L Σ a_k/(n + 1) (∫ B_k du =
1/(n + 1)). One coefficient is the circular arc of arc angle Θ = L a_0.

The buckling NLP sees only κ̃g(σ) = L κg(Lσ) (lengths in units of L), and the load coefficient
c = P L²/(π D ω Θ²) is the same for every length: the designs work with the dimensionless coefficients
b_k = L a_k, and the length sets only P = c π D ω Θ²/L².
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from symfold.mechanics.reference_curve import ReferenceCurve


def bernstein(n: int, u) -> tuple[np.ndarray, np.ndarray]:
    """(B, dB/du) of the degree-n Bernstein basis at ``u``: arrays of shape (len(u), n + 1)."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    values = np.empty((u.size, n + 1))
    slopes = np.zeros((u.size, n + 1))
    for k in range(n + 1):
        values[:, k] = math.comb(n, k) * u**k * (1.0 - u) ** (n - k)
    if n > 0:  # B'_k = n (B^{n−1}_{k−1} − B^{n−1}_k)
        lower, _ = bernstein(n - 1, u)
        for k in range(n + 1):
            slopes[:, k] = n * ((lower[:, k - 1] if k >= 1 else 0.0) - (lower[:, k] if k <= n - 1 else 0.0))
    return values, slopes


@dataclass(frozen=True)
class BernsteinFamily:
    """κg(s) of ``size`` Bernstein coefficients on a curve of ``length`` (the arc when size is 1)."""

    size: int
    length: float

    @property
    def degree(self) -> int:
        return self.size - 1

    def turning(self, b) -> float:
        """Θ (radians) of the dimensionless coefficients b = L a."""
        return float(np.sum(b)) / self.size

    def turning_gradient(self) -> np.ndarray:
        return np.full(self.size, 1.0 / self.size)

    def profile(self, b, sigma) -> tuple[np.ndarray, np.ndarray]:
        """(κ̃g, dκ̃g/dσ) at σ of the dimensionless coefficients b."""
        values, slopes = bernstein(self.degree, sigma)
        return values @ np.asarray(b, dtype=float), slopes @ np.asarray(b, dtype=float)

    def unit_curve(self, b) -> ReferenceCurve:
        """The dimensionless reference curve (length 1) of b, for the buckling NLP on a fixed mesh (the chord is
        not needed there: the NLP integrates its own flat state)."""
        b = np.asarray(b, dtype=float).copy()

        def curvature(s):
            return self.profile(b, s)[0]

        def derivative(s):
            return self.profile(b, s)[1]

        return ReferenceCurve(kind="curvature", length=1.0, chord=float("nan"), turning_angle=self.turning(b),
                              is_arc=self.size == 1, length_unit="L", where="design",
                              geodesic_curvature=curvature, geodesic_curvature_derivative=derivative)

    def expression(self, b) -> str:
        """κg(s) in the curve's length unit, as the expression a CURVE.toml ``type = "geodesic_curvature"`` accepts."""
        a = np.asarray(b, dtype=float) / self.length
        n, L = self.degree, repr(float(self.length))
        terms = []
        for k, value in enumerate(a):
            factors = [repr(float(value * math.comb(n, k)))]
            if k:
                factors.append(f"(s/{L})**{k}")
            if n - k:
                factors.append(f"(1 - s/{L})**{n - k}")
            terms.append("*".join(factors))
        return " + ".join(terms)

    def curve_toml(self, b, title: str, length_unit: str) -> str:
        """The design as a CURVE.toml (``arc`` for one coefficient, else ``curvature``), for ``symfold buckle
        --curve`` and ``symfold path --curve``."""
        a = np.asarray(b, dtype=float) / self.length
        head = (f"# written by symfold design: kappa_g(s) with {self.size} Bernstein coefficient(s) "
                f"{', '.join(f'{x:.12g}' for x in a)} per {length_unit}\n"
                f"title = {_quoted(title)}\nlength_unit = {_quoted(length_unit)}\n\n[curve]\n")
        if self.size == 1:
            return head + f'type = "arc"\ngeodesic_curvature = {float(a[0])!r}\nlength = {float(self.length)!r}\n'
        return head + (f'type = "geodesic_curvature"\ngeodesic_curvature = "{self.expression(b)}"\n'
                       f'length = {float(self.length)!r}\n')


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
