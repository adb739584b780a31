"""The critical load from the shortening multiplier and its slope at two shortenings (Section 3.2, eq:eP1).

The multiplier of the shortening constraint is λ(δ) = dE/dδ = P + α δ + β δ² + γ δ³ + O(δ⁴) (see
symfold.mechanics.buckling). Given λ and its slope λ' = dλ/dδ (the parametric sensitivity of the discrete
problem) at δ = h and δ = h/2, ``hermite_load`` is the P of the cubic through these four values (its error
O(h⁴)), and ``removed`` what the cubic term adds to the quadratic through λ(h), λ(h/2) and λ'(h/2) alone
(the estimate of the extrapolation's error; the remaining one is O(h⁴)). ``weights`` are ∂P/∂λ(h) and
∂P/∂λ(h/2), through which the multipliers' stopping errors reach P.
"""
from __future__ import annotations

import sympy as sp

from ._base import Domain, SymbolicFunction

shortening = sp.Symbol("shortening", positive=True)  # h
multiplier = sp.Symbol("multiplier", real=True)  # λ(h)
multiplier_slope = sp.Symbol("multiplier_slope", real=True)  # λ'(h)
half_multiplier = sp.Symbol("half_multiplier", real=True)  # λ(h/2)
half_multiplier_slope = sp.Symbol("half_multiplier_slope", real=True)  # λ'(h/2)
_P, _a, _b, _c = sp.symbols("P a b c")


def _polynomial(delta, degree):
    return sum(coefficient * delta**k for k, coefficient in enumerate((_P, _a, _b, _c)[:degree + 1]))


def _fit(degree, data):
    """P of the polynomial of ``degree`` through ``data``: ((δ, value, 0 for λ or 1 for λ'), ...)."""
    delta = sp.Symbol("delta")
    unknowns = (_P, _a, _b, _c)[:degree + 1]
    equations = [sp.diff(_polynomial(delta, degree), delta, order).subs(delta, at) - value
                 for at, value, order in data]
    return sp.simplify(sp.solve(equations, unknowns, dict=True)[0][_P])


def hermite_load():
    """{load, removed, weights}: P of the cubic through λ, λ' at h and h/2; the cubic term's part; ∂P/∂λ."""
    h = shortening
    both = ((h, multiplier, 0), (h, multiplier_slope, 1), (h / 2, half_multiplier, 0),
            (h / 2, half_multiplier_slope, 1))
    cubic = _fit(3, both)
    quadratic = _fit(2, (both[0], both[2], both[3]))
    return {"load": cubic, "removed": sp.simplify(cubic - quadratic),
            "weights": sp.Matrix([sp.diff(cubic, multiplier), sp.diff(cubic, half_multiplier)])}


def exact_for_cubics() -> bool:
    """The load is P for every cubic λ(δ) (checked symbolically)."""
    delta = sp.Symbol("delta")
    cubic = _polynomial(delta, 3)
    slope = sp.diff(cubic, delta)
    values = {multiplier: cubic.subs(delta, shortening), multiplier_slope: slope.subs(delta, shortening),
              half_multiplier: cubic.subs(delta, shortening / 2),
              half_multiplier_slope: slope.subs(delta, shortening / 2)}
    return sp.simplify(hermite_load()["load"].subs(values) - _P) == 0


def functions() -> list[SymbolicFunction]:
    derived = hermite_load()
    return [
        SymbolicFunction(
            name="hermite_load",
            inputs=(("shortening", shortening), ("multiplier", multiplier), ("multiplier_slope", multiplier_slope),
                    ("half_multiplier", half_multiplier), ("half_multiplier_slope", half_multiplier_slope)),
            outputs=(("load", derived["load"]), ("removed", derived["removed"]), ("weights", derived["weights"])),
            doc="The load P from λ and dλ/dδ at δ = h and h/2 (the cubic through them, eq:eP1), the cubic term's "
                "part and ∂P/∂λ(h), ∂P/∂λ(h/2).",
            elements={"weights": ("multiplier", "half_multiplier")},
            domain=Domain(),
        ),
    ]
