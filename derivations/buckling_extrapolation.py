"""The critical load from the shortening multiplier and its slope at two shortenings (Section 3.2, eq:eP1).

The multiplier of the shortening constraint is λ(δ) = dE/dδ = P + α δ + β δ² + γ δ³ + O(δ⁴) (see
symfold.mechanics.buckling). Given λ and its slope λ' = dλ/dδ (the parametric sensitivity of the discrete
problem) at δ = h and δ = h/2, ``hermite_load`` is the P of the cubic through these four values (its error
O(h⁴)), and ``removed`` what the cubic term adds to the quadratic through λ(h), λ(h/2) and λ'(h/2) alone
(the estimate of the extrapolation's error; the remaining one is O(h⁴)). ``weights`` are ∂P/∂λ(h) and
∂P/∂λ(h/2), through which the multipliers' stopping errors reach P.

``single_shortening_load`` is the load of a finer mesh solved at δ = h alone: the cubic through λ(h) and λ'(h)
whose δ² and δ³ coefficients are a coarser mesh's (the fit of its four values), P = λ(h) − hλ'(h) + βh² + 2γh³;
``correction`` = βh² + 2γh³ from those four values (on that mesh, its Hermite load minus λ(h) − hλ'(h)).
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


def _cubic_coefficients(data):
    """(β, γ) of the cubic through ``data`` ((δ, value, 0 for λ or 1 for λ'), four of them)."""
    delta = sp.Symbol("delta")
    equations = [sp.diff(_polynomial(delta, 3), delta, order).subs(delta, at) - value for at, value, order in data]
    solution = sp.solve(equations, (_P, _a, _b, _c), dict=True)[0]
    return solution[_b], solution[_c]


def single_shortening_load():
    """{load, correction}: P from λ, λ' at h alone with the δ², δ³ coefficients β, γ of a coarser mesh (the
    cubic through λ(h) = P + αh + βh² + γh³ and λ'(h)), and that mesh's βh² + 2γh³ from its four values."""
    h = shortening
    beta, gamma = _cubic_coefficients(((h, multiplier, 0), (h, multiplier_slope, 1), (h / 2, half_multiplier, 0),
                                       (h / 2, half_multiplier_slope, 1)))
    correction = sp.simplify(beta * h**2 + 2 * gamma * h**3)
    delta = sp.Symbol("delta")
    b, c = sp.symbols("beta gamma")
    line = _P + _a * delta + b * delta**2 + c * delta**3
    fine = multiplier, multiplier_slope  # the finer mesh's λ(h), λ'(h) (the inputs of its own function)
    solved = sp.solve([line.subs(delta, h) - fine[0], sp.diff(line, delta).subs(delta, h) - fine[1]], (_P, _a),
                      dict=True)[0][_P]
    shift = sp.Symbol("correction", real=True)
    # P = λ(h) − hλ'(h) + (βh² + 2γh³): the part in β, γ is the correction
    load = sp.expand(solved.subs({b: 0, c: 0})) + shift
    assert sp.simplify(solved - load.subs(shift, b * h**2 + 2 * c * h**3)) == 0
    return {"load": load, "correction": correction, "fine": fine, "shift": shift}


def correction_is_the_coarse_meshs_defect() -> bool:
    """On one mesh, its Hermite load is λ(h) − hλ'(h) + correction (checked symbolically)."""
    derived = single_shortening_load()
    return sp.simplify(hermite_load()["load"] - (multiplier - shortening * multiplier_slope
                                                 + derived["correction"])) == 0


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
    single = single_shortening_load()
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
        SymbolicFunction(
            name="shortening_correction",
            inputs=(("shortening", shortening), ("multiplier", multiplier), ("multiplier_slope", multiplier_slope),
                    ("half_multiplier", half_multiplier), ("half_multiplier_slope", half_multiplier_slope)),
            outputs=(("correction", single["correction"]),),
            doc="βh² + 2γh³ of the cubic through λ and dλ/dδ at δ = h and h/2 (eq:eP1): what P adds to "
                "λ(h) − hλ'(h).",
            domain=Domain(),
        ),
        SymbolicFunction(
            name="single_shortening_load",
            inputs=(("shortening", shortening), ("multiplier", single["fine"][0]),
                    ("multiplier_slope", single["fine"][1]), ("correction", single["shift"])),
            outputs=(("load", single["load"]),),
            doc="The load P from λ and dλ/dδ at δ = h alone and a coarser mesh's correction βh² + 2γh³ (eq:eP1).",
            domain=Domain(),
        ),
    ]
