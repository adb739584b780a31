"""Bistrip model in regular coordinates: the signed fold angle and the global moment as unknowns (Appendix B).

Appendix B writes the strips' frames with alpha_i = arccos(kappa_gi/kappa), which needs
alpha_i in (0, pi), i.e. a positive normal curvature kappa_ni = kappa sin(alpha_i) of both strips, and
its first-order system divides by sin(alpha_i). That restriction belongs to the coordinates, not to
the mechanics: a strip whose normal curvature passes through zero simply bends the other way. Here
the state is

    y = (theta, theta', tau, M1, M2, N1, N2, N3),

the signed fold angle theta = alpha1 - alpha2, its derivative, the torsion, the global moment's
components along the normal and binormal, and the force (all in the crease's Frenet frame).

Derivation steps (each a module-level function, checked in tests/test_bistrip_regular.py against the
Appendix-B form of derivations/bistrip.py):

1. ``normal_curvatures``: kappa cos(alpha_i) = kappa_gi, kappa sin(alpha_i) = kappa_ni and
   alpha1 - alpha2 = theta are one complex relation kappa_g1 + i kappa_n1 = e^(i theta)(kappa_g2 + i kappa_n2);
   its real and imaginary parts are linear in (kappa_n1, kappa_n2). The solution is rewritten in
   half angles, kappa_n1 = (kappa_g1 + kappa_g2)/sin(theta) - kappa_g1 cot(theta/2) (and alike), which is
   finite at theta = -pi for the mirror pair kappa_g2 = -kappa_g1 (the flat crossing); kappa follows as
   |kappa_g1 + i kappa_n1|, never from an arccos.
2. ``frame_angle_derivatives``: alpha_i = atan2(kappa_ni, kappa_gi) differentiated along s (rational in
   theta', theta'', kappa_gi', kappa_gi''); alpha_i'' is linear in theta''.
3. ``multipliers``: the global moment's components M1, M2 (eq:globalmoment) are linear in (m12, m22)
   with determinant -sin(theta); solving gives the multipliers, unbounded at sin(theta) = 0 unless the
   right-hand side vanishes there.
4. ``torsion_equations``: the tangential moment balance M3' = kappa M1 (eq:N&Mcomponent, with
   M3 = sum GJ_i (tau + alpha_i')) and the crease projection (eq:creasemomentprojection with the
   multipliers of step 3) are linear in (theta'', tau'); their determinant is 2 GJ1 GJ2.
5. ``right_hand_side``: (theta'', tau') from step 4, M1', M2' from the normal and binormal moment
   balances, N' from the force balance.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import bistrip as appendix
from ._base import Domain, SymbolicFunction

s = appendix.s

# --- state (plain symbols used in the emitted functions) ------------------------------------
fold_angle, fold_angle_prime = sp.symbols("theta theta_p", real=True)
fold_angle_pp = sp.Symbol("theta_pp", real=True)
torsion, torsion_p = appendix.torsion, appendix.torsion_p
M1, M2 = sp.symbols("M1 M2", real=True)
N1, N2, N3 = appendix.N1, appendix.N2, appendix.N3
STATE = sp.Matrix([fold_angle, fold_angle_prime, torsion, M1, M2, N1, N2, N3])
STATE_NAMES = ("fold_angle", "fold_angle_derivative", "torsion", "M1", "M2", "N1", "N2", "N3")

PARAMETERS, PARAMETER_NAMES = appendix.PARAMETERS, appendix.PARAMETER_NAMES
GEODESIC, GEODESIC_NAMES = appendix.GEODESIC, appendix.GEODESIC_NAMES
EI1, EI2, GJ1, GJ2 = appendix.EI1, appendix.EI2, appendix.GJ1, appendix.GJ2
K, theta0 = appendix.K, appendix.theta0
kg1, kg2, kg1p, kg2p, kg1pp, kg2pp = list(GEODESIC)
alpha1, alpha2 = appendix.alpha1, appendix.alpha2
alpha1p, alpha2p, alpha1pp, alpha2pp = appendix.alpha1p, appendix.alpha2p, appendix.alpha1pp, appendix.alpha2pp
curvature, m12, m22 = appendix.curvature, appendix.m12, appendix.m22
kn1, kn2 = sp.symbols("kappa_n1 kappa_n2", real=True)

# s-dependent functions used while differentiating
_theta = sp.Function("theta")(s)
_kg1, _kg2 = sp.Function("kappa_g1")(s), sp.Function("kappa_g2")(s)


def _to_symbols(expr):
    table = [(_theta.diff(s, 2), fold_angle_pp), (_theta.diff(s), fold_angle_prime), (_theta, fold_angle),
             (_kg1.diff(s, 2), kg1pp), (_kg2.diff(s, 2), kg2pp), (_kg1.diff(s), kg1p), (_kg2.diff(s), kg2p),
             (_kg1, kg1), (_kg2, kg2)]
    out = sp.sympify(expr)
    for old, new in table:
        out = out.subs(old, new)
    return out


# --- 1. normal curvatures and kappa from theta -------------------------------------------------
@cache
def normal_curvatures_solved():
    """(kappa_n1, kappa_n2) solving kappa_g1 + i kappa_n1 = e^(i theta)(kappa_g2 + i kappa_n2)."""
    relation = sp.expand((sp.cos(fold_angle) + sp.I * sp.sin(fold_angle)) * (kg2 + sp.I * kn2) - (kg1 + sp.I * kn1))
    equations = [sp.re(relation), sp.im(relation)]
    solved = sp.solve(equations, [kn1, kn2], dict=True)
    assert len(solved) == 1
    return solved[0][kn1], solved[0][kn2]


def _half_angle_form(th, g1, g2):
    """kappa_n1, kappa_n2 in half angles: finite at theta = -pi when g1 + g2 = 0."""
    cot_half = sp.cos(th / 2) / sp.sin(th / 2)
    total = (g1 + g2) / sp.sin(th)
    return total - g1 * cot_half, g2 * cot_half - total


@cache
def normal_curvatures():
    """kappa_ni(theta, kappa_g1, kappa_g2) in the half-angle form, checked against the solved one."""
    regular = _half_angle_form(fold_angle, kg1, kg2)
    for a, b in zip(regular, normal_curvatures_solved()):
        assert vanishes_identically(a - b)
    return regular


_S, _C = sp.symbols("S C", real=True)


def vanishes_identically(expr) -> bool:
    """True when expr (rational in theta/2, theta and the other symbols) is zero for every theta.

    sin(theta/2) = S, cos(theta/2) = C, sin(theta) = 2 S C, cos(theta) = C^2 - S^2; the numerator is
    then a polynomial whose remainder modulo S^2 + C^2 - 1 (in S) must vanish.
    """
    table = {sp.sin(fold_angle / 2): _S, sp.cos(fold_angle / 2): _C, sp.sin(fold_angle): 2 * _S * _C,
             sp.cos(fold_angle): _C ** 2 - _S ** 2}
    rewritten = sp.expand_trig(sp.sympify(expr)).subs(table)
    rewritten = rewritten.subs({sp.sin(fold_angle / 2): _S, sp.cos(fold_angle / 2): _C})
    assert not rewritten.has(fold_angle), rewritten
    numerator, _ = sp.fraction(sp.together(rewritten))
    return sp.expand(sp.rem(sp.expand(numerator), _S ** 2 + _C ** 2 - 1, _S)) == 0


def curvature_of(normal_curvature_1):
    """kappa = |kappa_g1 + i kappa_n1| (the Frenet curvature, positive)."""
    return sp.sqrt(kg1 ** 2 + normal_curvature_1 ** 2)


# --- 2. frame angles and their derivatives along s ----------------------------------------------
@cache
def frame_angle_derivatives():
    """{alpha_i', alpha_i''} in theta, theta', theta'' and the geodesic curvatures.

    alpha_i = atan2(kappa_ni, kappa_gi), whose derivatives are rational: no arccos, no division by sin(alpha_i).
    """
    n1, n2 = _half_angle_form(_theta, _kg1, _kg2)
    out = {}
    for n, g, first, second in ((n1, _kg1, alpha1p, alpha1pp), (n2, _kg2, alpha2p, alpha2pp)):
        angle = sp.atan2(n, g)
        out[first] = _to_symbols(angle.diff(s))
        out[second] = _to_symbols(angle.diff(s, 2))
    return out


# --- 3. the multipliers from the global moment --------------------------------------------------
@cache
def multipliers():
    """(m12, m22) from M1, M2 = the crease-frame components of m1 + m2 (eq:globalmoment), and the determinant."""
    moment = appendix.global_moment_components()
    equations = [moment[0] - M1, moment[1] - M2]
    A, b = sp.linear_eq_to_matrix(equations, [m12, m22])
    determinant = sp.simplify(A.det())
    assert sp.simplify(determinant + sp.sin(alpha1 - alpha2)) == 0
    solution = A.LUsolve(b)
    return solution[0], solution[1], determinant


def tangential_moment():
    """M3 = sum GJ_i (tau + alpha_i') (eq:globalmoment), in alpha symbols."""
    return appendix.global_moment_components()[2]


# --- 4. the two equations linear in (theta'', tau') ----------------------------------------------
_CHAIN = {torsion: torsion_p, alpha1p: alpha1pp, alpha2p: alpha2pp}


def _total_derivative(expr, table):
    assert expr.free_symbols <= set(table) | set(PARAMETERS)
    return sum(sp.diff(expr, symbol) * derivative for symbol, derivative in table.items())


@cache
def torsion_equations():
    """[M3' - kappa M1, crease projection] in alpha symbols, linear in (alpha1'', alpha2'', tau')."""
    _, moment, Ms, Mps = appendix.component_balances()
    # the tangential balance solved for M3', with M1 the state
    M3_prime = sp.solve(moment[2], Mps[2])[0].subs(Ms[0], M1)
    tangential = _total_derivative(tangential_moment(), _CHAIN) - M3_prime
    m12_value, m22_value, _ = multipliers()
    crease = appendix.crease_moment_projection().subs({m12: m12_value, m22: m22_value}, simultaneous=True)
    return [sp.expand(tangential), sp.expand(crease)]


_S1, _C1, _S2, _C2 = sp.symbols("S1 C1 S2 C2", real=True)  # sin, cos of alpha_i while alpha_i is eliminated


def _eliminate_angles(expr, extra=None):
    """alpha_i, alpha_i', alpha_i'' and kappa in terms of the regular state.

    The trigonometric functions of alpha_i and the crease spring's alpha1 - alpha2 = theta are replaced
    while the expression is small; the (large) rational forms of alpha_i', alpha_i'' and of
    ``extra`` (more symbols to replace) go in last, without expanding.
    """
    expr = sp.sympify(expr).subs({sp.sin(alpha1 - alpha2): sp.sin(fold_angle),
                                  sp.cos(alpha1 - alpha2): sp.cos(fold_angle)})
    expr = expr.subs({sp.sin(alpha1): _S1, sp.cos(alpha1): _C1, sp.sin(alpha2): _S2, sp.cos(alpha2): _C2})
    expr = sp.expand(expr.subs(alpha1, alpha2 + fold_angle))  # the crease spring's alpha1 - alpha2
    assert not expr.has(alpha1, alpha2), expr.free_symbols
    n1, n2 = normal_curvatures()
    d = frame_angle_derivatives()
    table = {alpha1pp: d[alpha1pp], alpha2pp: d[alpha2pp], alpha1p: d[alpha1p], alpha2p: d[alpha2p],
             _S1: n1 / curvature, _C1: kg1 / curvature, _S2: n2 / curvature, _C2: kg2 / curvature, **(extra or {})}
    return expr.subs(table, simultaneous=True).subs(curvature, curvature_of(n1))


slope1, slope2, rest1, rest2 = sp.symbols("a1 a2 b1 b2", real=True)


@cache
def angle_slopes():
    """alpha_i'' = a_i theta'' + b_i: the slopes a_i = d alpha_i / d theta and the remainders b_i."""
    d = frame_angle_derivatives()
    out = {}
    for second, a, b in ((alpha1pp, slope1, rest1), (alpha2pp, slope2, rest2)):
        out[a] = sp.diff(d[second], fold_angle_pp)
        assert not out[a].has(fold_angle_pp)  # linear in theta''
        out[b] = d[second].subs(fold_angle_pp, 0)
    return out


@cache
def highest_derivatives():
    """(theta'', tau') solving the two torsion equations (Cramer's rule), and their determinant.

    The equations are solved with alpha_i'' = a_i theta'' + b_i, a_i and b_i kept as symbols; the
    determinant in the unknowns (tau', theta'') is 2 GJ1 GJ2 (a1 - a2), and a1 - a2 = d(alpha1 - alpha2)/d theta
    = 1 (checked): never singular.
    """
    slopes = angle_slopes()
    assert vanishes_identically(slopes[slope1] - slopes[slope2] - 1)
    equations = [e.subs({alpha1pp: slope1 * fold_angle_pp + rest1, alpha2pp: slope2 * fold_angle_pp + rest2})
                 for e in torsion_equations()]
    A, b = sp.linear_eq_to_matrix([sp.expand(e) for e in equations], [fold_angle_pp, torsion_p])
    determinant = sp.expand(sp.factor(A.det()).subs(slope1, slope2 + 1))
    assert determinant == -2 * GJ1 * GJ2  # in the order (theta'', tau'); 2 GJ1 GJ2 in (tau', theta'')
    solution = []
    for k in range(2):
        replaced = A.copy()
        replaced[:, k] = b
        value = replaced.det() / determinant
        solution.append(_eliminate_angles(value, extra=slopes))
    return solution[0], solution[1], determinant


# --- 5. the first-order system ----------------------------------------------------------------------
@cache
def right_hand_side():
    """y' for y = (theta, theta', tau, M1, M2, N1, N2, N3)."""
    theta_pp, tau_p, _ = highest_derivatives()
    _, moment, Ms, Mps = appendix.component_balances()
    M3 = _eliminate_angles(tangential_moment())
    kappa = curvature_of(normal_curvatures()[0])
    table = {Ms[0]: M1, Ms[1]: M2, Ms[2]: M3, curvature: kappa}
    M1_p = sp.solve(moment[0], Mps[0])[0].subs(table, simultaneous=True)
    M2_p = sp.solve(moment[1], Mps[1])[0].subs(table, simultaneous=True)
    force = [f.subs(curvature, kappa) for f in appendix.force_derivatives()]
    return sp.Matrix([fold_angle_prime, theta_pp, tau_p, M1_p, M2_p, *force])


@cache
def kinematics():
    """kappa, kappa', (kappa_n1, kappa_n2), (alpha1, alpha2), (alpha1', alpha2'), M3 from the regular state."""
    n1, n2 = normal_curvatures()
    kappa = curvature_of(n1)
    n1_s = _half_angle_form(_theta, _kg1, _kg2)[0]
    kappa_prime = _to_symbols(sp.sqrt(_kg1 ** 2 + n1_s ** 2).diff(s))
    d = frame_angle_derivatives()
    return {"curvature": kappa, "curvature_derivative": kappa_prime, "normal_curvature": (n1, n2),
            "alpha": (sp.atan2(n1, kg1), sp.atan2(n2, kg2)), "alpha_derivative": (d[alpha1p], d[alpha2p]),
            "tangential_moment": _eliminate_angles(tangential_moment())}


@cache
def multipliers_of_state():
    """(m12, m22) as functions of the regular state (unbounded where sin(theta) = 0)."""
    m12_value, m22_value, _ = multipliers()
    return _eliminate_angles(m12_value), _eliminate_angles(m22_value)


#: Where the regular functions are sampled for the contract test: theta in (-pi, 0) with kappa_n of either sign.
DOMAIN = Domain(ranges={fold_angle: (-2.8, -0.4), kg1: (0.2, 0.9), kg2: (-0.9, -0.2), kg1p: (-0.1, 0.1),
                        kg2p: (-0.1, 0.1), kg1pp: (-0.1, 0.1), kg2pp: (-0.1, 0.1), N1: (-0.2, 0.2),
                        N2: (-0.2, 0.2), N3: (-0.2, 0.2), EI1: (0.5, 2.0), EI2: (0.5, 2.0), GJ1: (0.5, 2.0),
                        GJ2: (0.5, 2.0), K: (0.0, 1.0)})
ELEMENTS = {"state": STATE_NAMES, "parameters": PARAMETER_NAMES, "geodesic": GEODESIC_NAMES,
            "state_derivative": STATE_NAMES,
            "curvatures": ("curvature", "curvature_derivative", "normal_curvature_1", "normal_curvature_2"),
            "alpha": ("alpha_1", "alpha_2"), "alpha_derivative": ("alpha_derivative_1", "alpha_derivative_2"),
            "global_moment": ("M1", "M2", "M3"), "multipliers": ("m12", "m22")}


def _elements(*labels):
    return {label: ELEMENTS[label] for label in labels}


def functions():
    """The regular bistrip functions emitted into generated/bistrip_regular.py."""
    inputs = (("state", STATE), ("parameters", PARAMETERS), ("geodesic", GEODESIC))
    k = kinematics()
    m = multipliers_of_state()
    curvatures = sp.Matrix([k["curvature"], k["curvature_derivative"], *k["normal_curvature"]])
    return [
        SymbolicFunction(
            name="bistrip_regular_rhs", inputs=inputs, outputs=(("state_derivative", right_hand_side()),),
            doc="Regular first-order bistrip system y' = f(y), y = (theta, theta', tau, M1, M2, N1, N2, N3) "
                "(eq:N&Mcomponent, eq:globalmoment, eq:creasemomentprojection in fold-angle coordinates).",
            elements=_elements("state", "parameters", "geodesic", "state_derivative"), domain=DOMAIN),
        SymbolicFunction(
            name="bistrip_regular_kinematics", inputs=inputs,
            outputs=(("curvatures", curvatures), ("alpha", sp.Matrix(k["alpha"])),
                     ("alpha_derivative", sp.Matrix(k["alpha_derivative"])),
                     ("global_moment", sp.Matrix([M1, M2, k["tangential_moment"]])),
                     ("multipliers", sp.Matrix(m))),
            doc="Crease curvature, normal curvatures, frame angles atan2(kappa_ni, kappa_gi), the global moment "
                "and the multipliers m12, m22 (eq:framerela, eq:globalmoment) from the regular state.",
            elements=_elements("state", "parameters", "geodesic", "curvatures", "alpha", "alpha_derivative",
                               "global_moment", "multipliers"), domain=DOMAIN),
    ]
