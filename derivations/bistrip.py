"""Bistrip model: two anisotropic Kirchhoff rods sharing the crease (Appendix B, eq:n&mbalance to eq:momentequilibrium).

Everything is resolved in the Frenet frame of the crease (D1, D2, D3) = (n, b, t), whose Darboux
vector is Omega = kappa D2 + tau D3 (so a vector v = v_j D_j has v' = (v_j)' D_j + Omega x v).

Derivation steps (each a module-level function, checked in tests/test_bistrip_derivation.py):

1. ``component_balances``: N' = 0 and M' + D3 x N = 0 (eq:N&Mvector) in components (eq:N&Mcomponent).
2. ``material_frame`` / ``strains``: d_i = rotation of D by alpha_i about D3 (eq:framerela), Darboux
   vector of the material frame omega_i = 1/2 sum_j d_ij x d_ij' in its own components (eq:strainrela).
3. ``local_moments`` / ``global_moment``: linear constitutive law (eq:localmoment) and its sum
   projected on the crease frame (eq:globalmoment); unequal stiffnesses E_i I_i1, G_i J_i allowed.
4. ``crease_moment_projection``: (m1 - m2)' . D3 + 2 q3 = 0 (eq:creasemomentprojection) with the
   crease as a linear rotational spring of energy W = K/2 (alpha1 - alpha2 - theta0)^2 per length;
   the couple on strip 1 is q3 = -dW/dalpha1 (and -q3 = -dW/dalpha2 on strip 2, as eq:n&mbalance needs).
5. ``constraint_derivatives``: kappa cos(alpha_i) = kappa_gi differentiated twice gives alpha_i',
   alpha_i'' (alpha_i'' is linear in kappa'').
6. ``first_order_system``: the three moment balances and the crease projection are linear in
   (kappa'', tau', m12', m22'); solving them gives the right-hand side of eq:bvp. Together with
   the force balance this is an 8-state first-order system for
   x = (kappa, kappa', tau, m12, m22, N1, N2, N3).
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from ._base import Domain, SymbolicFunction

s = sp.Symbol("s", real=True)

# --- state and parameters (plain symbols used in the emitted functions) ----------------------
curvature, curvature_prime, torsion = sp.symbols("kappa kappa_p tau", real=True)
m12, m22 = sp.symbols("m12 m22", real=True)
N1, N2, N3 = sp.symbols("N1 N2 N3", real=True)
STATE = sp.Matrix([curvature, curvature_prime, torsion, m12, m22, N1, N2, N3])
STATE_NAMES = ("curvature", "curvature_derivative", "torsion", "m12", "m22", "N1", "N2", "N3")

EI1, EI2, GJ1, GJ2 = sp.symbols("EI1 EI2 GJ1 GJ2", positive=True)
K, theta0, omega10, omega20 = sp.symbols("K theta0 omega10 omega20", real=True)
PARAMETERS = sp.Matrix([EI1, EI2, GJ1, GJ2, K, theta0, omega10, omega20])
PARAMETER_NAMES = ("bending_stiffness_1", "bending_stiffness_2", "torsional_stiffness_1",
                   "torsional_stiffness_2", "crease_stiffness", "crease_rest_angle",
                   "rest_curvature_1", "rest_curvature_2")
GEODESIC_NAMES = ("geodesic_curvature_1", "geodesic_curvature_2", "geodesic_curvature_derivative_1",
                  "geodesic_curvature_derivative_2", "geodesic_curvature_second_derivative_1",
                  "geodesic_curvature_second_derivative_2")

kg1, kg2, kg1p, kg2p, kg1pp, kg2pp = sp.symbols("kg1 kg2 kg1_p kg2_p kg1_pp kg2_pp", real=True)
GEODESIC = sp.Matrix([kg1, kg2, kg1p, kg2p, kg1pp, kg2pp])

# symbols for the frame angles and their derivatives (eliminated at the end)
alpha1, alpha2, alpha1p, alpha2p, alpha1pp, alpha2pp = sp.symbols(
    "alpha1 alpha2 alpha1_p alpha2_p alpha1_pp alpha2_pp", real=True)
curvature_pp, torsion_p, m12_p, m22_p = sp.symbols("kappa_pp tau_p m12_p m22_p", real=True)
N1p, N2p, N3p = sp.symbols("N1_p N2_p N3_p", real=True)

# --- s-dependent functions used while differentiating -------------------------------------
_k, _t = sp.Function("kappa")(s), sp.Function("tau")(s)
_m12, _m22 = sp.Function("m12")(s), sp.Function("m22")(s)
_N = sp.Matrix([sp.Function(f"N{j}")(s) for j in (1, 2, 3)])
_a1, _a2 = sp.Function("alpha1")(s), sp.Function("alpha2")(s)
_kg1, _kg2 = sp.Function("kappa_g1")(s), sp.Function("kappa_g2")(s)


def _to_symbols(expr):
    """Replace s-dependent functions and their derivatives by the plain symbols above."""
    table = [
        (_k.diff(s, 2), curvature_pp), (_k.diff(s), curvature_prime), (_k, curvature),
        (_t.diff(s), torsion_p), (_t, torsion),
        (_m12.diff(s), m12_p), (_m12, m12), (_m22.diff(s), m22_p), (_m22, m22),
        (_N[0].diff(s), N1p), (_N[1].diff(s), N2p), (_N[2].diff(s), N3p),
        (_N[0], N1), (_N[1], N2), (_N[2], N3),
        (_a1.diff(s, 2), alpha1pp), (_a2.diff(s, 2), alpha2pp),
        (_a1.diff(s), alpha1p), (_a2.diff(s), alpha2p), (_a1, alpha1), (_a2, alpha2),
        (_kg1.diff(s, 2), kg1pp), (_kg2.diff(s, 2), kg2pp), (_kg1.diff(s), kg1p), (_kg2.diff(s), kg2p),
        (_kg1, kg1), (_kg2, kg2),
    ]
    out = sp.sympify(expr)
    for old, new in table:
        out = out.subs(old, new)
    return out


DARBOUX = sp.Matrix([0, _k, _t])  # Omega = kappa D2 + tau D3 in (D1, D2, D3) components
D3 = sp.Matrix([0, 0, 1])


def frame_derivative(components):
    """Derivative of v = v_j D_j in crease-frame components: (v_j)' + Omega x v."""
    return components.diff(s) + DARBOUX.cross(components)


# --- 1. component balances (eq:N&Mcomponent) -----------------------------------------------
def component_balances():
    """(N', M' + D3 x N) in crease-frame components, as symbols (eq:N&Mvector -> eq:N&Mcomponent)."""
    M = sp.Matrix([sp.Function(f"M{j}")(s) for j in (1, 2, 3)])
    force = frame_derivative(_N)
    moment = frame_derivative(M) + D3.cross(_N)
    Ms = sp.symbols("M1 M2 M3", real=True)
    Mps = sp.symbols("M1_p M2_p M3_p", real=True)
    table = [(M[j].diff(s), Mps[j]) for j in range(3)] + [(M[j], Ms[j]) for j in range(3)]
    return _to_symbols(force), _to_symbols(moment).subs(table), Ms, Mps


# --- 2. material frames and strains (eq:framerela, eq:strainrela) --------------------------
def material_frame(alpha):
    """Rows d_i1, d_i2, d_i3 in crease-frame components: rotation by alpha about D3 (eq:framerela)."""
    return (sp.Matrix([sp.cos(alpha), sp.sin(alpha), 0]),
            sp.Matrix([-sp.sin(alpha), sp.cos(alpha), 0]),
            sp.Matrix([0, 0, 1]))


def strain_components(alpha):
    """omega_i = 1/2 sum_j d_ij x d_ij' resolved on (d_i1, d_i2, d_i3), s-dependent (eq:strainrela)."""
    frame = material_frame(alpha)
    omega = sp.zeros(3, 1)
    for d in frame:
        omega += d.cross(frame_derivative(d)) / 2
    return [sp.simplify(omega.dot(d)) for d in frame]


def strains(alpha):
    """The strains of eq:strainrela in plain symbols."""
    return [_to_symbols(w) for w in strain_components(alpha)]


# --- 3. local and global moments (eq:localmoment, eq:globalmoment) -------------------------
def local_moment(alpha, bending, twisting, rest_curvature, multiplier):
    """m_i in crease-frame components (eq:localmoment)."""
    d1, d2, d3 = material_frame(alpha)
    omega1, _, omega3 = strain_components(alpha)
    return bending * (omega1 - rest_curvature) * d1 + multiplier * d2 + twisting * omega3 * d3


def local_moments():
    """(m_1, m_2) as s-dependent crease-frame components, from the derived strains."""
    m1 = local_moment(_a1, EI1, GJ1, omega10, _m12)
    m2 = local_moment(_a2, EI2, GJ2, omega20, _m22)
    return m1, m2


def global_moment_components():
    """M = m1 + m2 in crease-frame components, in the symbols (eq:globalmoment)."""
    m1, m2 = local_moments()
    return _to_symbols(m1 + m2)


# --- 4. the crease as a rotational spring (eq:creasemoment, eq:creasemomentprojection) -----
def crease_couple():
    """q3 = -dW/dalpha1 with W = K/2 (alpha1 - alpha2 - theta0)^2; strip 2 receives -q3 = -dW/dalpha2."""
    a, b = sp.symbols("a b", real=True)
    W = K / 2 * (a - b - theta0) ** 2
    q3 = -sp.diff(W, a)
    assert sp.simplify(-q3 - (-sp.diff(W, b))) == 0
    return q3.subs({a: alpha1, b: alpha2})


def crease_moment_projection():
    """(m1 - m2)' . D3 + 2 q3 (eq:creasemomentprojection, before eliminating alpha'')."""
    m1, m2 = local_moments()
    n_difference = sp.Matrix([sp.Function(f"dn{j}")(s) for j in (1, 2, 3)])
    full = frame_derivative(m1 - m2) + D3.cross(n_difference)   # + 2 q  (eq:creasemoment)
    projected = full.dot(D3)
    assert not projected.has(*n_difference)  # D3 x (n1 - n2) has no D3 component
    return sp.expand(_to_symbols(projected) + 2 * crease_couple())


# --- 5. the constraint kappa cos(alpha_i) = kappa_gi ----------------------------------------
@cache
def constraint_derivatives():
    """alpha_i' and alpha_i'' from d/ds and d2/ds2 of kappa cos(alpha_i) - kappa_gi = 0."""
    out = {}
    for a, g, ap, app in ((_a1, _kg1, alpha1p, alpha1pp), (_a2, _kg2, alpha2p, alpha2pp)):
        c = _k * sp.cos(a) - g
        first = _to_symbols(c.diff(s))
        ap_value = _solve_linear(first, ap)
        second = _to_symbols(c.diff(s, 2))
        app_value = _solve_linear(second, app)
        out[ap] = ap_value
        out[app] = app_value
    # express alpha'' in terms of alpha' (already a symbol) only, as the printed forms do
    return out


def _solve_linear(expr, unknown):
    """Solve expr = 0 for an unknown it depends on linearly."""
    expr = sp.expand(expr)
    slope = expr.coeff(unknown, 1)
    rest = expr.coeff(unknown, 0)
    assert sp.expand(slope * unknown + rest - expr) == 0 and not slope.has(unknown)
    return sp.simplify(-rest / slope)


def alpha_of(kappa_value, geodesic_curvature):
    """alpha_i = arccos(kappa_gi / kappa) (eq:framerela)."""
    return sp.acos(geodesic_curvature / kappa_value)


# --- 6. the first-order system (eq:bvp, eq:momentequilibrium) -------------------------------
UNKNOWNS = (curvature_pp, torsion_p, m12_p, m22_p)


@cache
def balance_equations():
    """The four equations linear in (kappa'', tau', m12', m22'), in alpha symbols."""
    m1, m2 = local_moments()
    M = m1 + m2
    moment = _to_symbols(frame_derivative(M) + D3.cross(_N))
    crease = crease_moment_projection()
    derivatives = constraint_derivatives()
    app = {alpha1pp: derivatives[alpha1pp], alpha2pp: derivatives[alpha2pp]}
    equations = [sp.expand(e.subs(app)) for e in list(moment) + [crease]]
    return equations


@cache
def highest_derivatives():
    """Solve the linear system for (kappa'', tau', m12', m22') (eq:momentequilibrium, derived).

    The coefficient matrix is block-structured (the M1, M2 balances hold m12', m22' only; the M3
    balance and the crease projection hold kappa'', tau' only); each 2x2 block is solved by Cramer's
    rule. The structure is checked, not assumed.
    """
    equations = balance_equations()
    A, b = sp.linear_eq_to_matrix(equations, UNKNOWNS)
    solution = {}
    for rows, cols in (((0, 1), (2, 3)), ((2, 3), (0, 1))):
        others = [c for c in range(4) if c not in cols]
        if any(sp.simplify(A[r, c]) != 0 for r in rows for c in others):
            raise ValueError("unexpected coupling in the balance equations")
        block = A.extract(list(rows), list(cols))
        rhs = b.extract(list(rows), [0])
        det = block.det()
        for k, c in enumerate(cols):
            replaced = block.copy()
            replaced[:, k] = rhs
            solution[UNKNOWNS[c]] = replaced.det() / det
    determinant = sp.factor(sp.trigsimp(A.det()))
    return solution, A, b, determinant


def force_derivatives():
    """N' = 0 in components (eq:N&Mcomponent), solved for (N1', N2', N3')."""
    force, _, _, _ = component_balances()
    solved = sp.solve(list(force), [N1p, N2p, N3p], dict=True)[0]
    return [solved[N1p], solved[N2p], solved[N3p]]


@cache
def alpha_substitution():
    """alpha_i, alpha_i' as functions of the state and the geodesic curvatures."""
    d = constraint_derivatives()
    a1 = alpha_of(curvature, kg1)
    a2 = alpha_of(curvature, kg2)
    a1p = d[alpha1p].subs(alpha1, a1)
    a2p = d[alpha2p].subs(alpha2, a2)
    return {alpha1: a1, alpha2: a2, alpha1p: a1p, alpha2p: a2p}


def _eliminate_alpha(expr):
    sub = alpha_substitution()
    expr = sp.sympify(expr).subs({alpha1p: sub[alpha1p], alpha2p: sub[alpha2p]})
    return expr.subs({alpha1: sub[alpha1], alpha2: sub[alpha2]})


@cache
def right_hand_side_in_alpha():
    """x' for x = (kappa, kappa', tau, m12, m22, N1, N2, N3), still in alpha_i, alpha_i' symbols."""
    solved, _, _, _ = highest_derivatives()
    return sp.Matrix([curvature_prime, solved[curvature_pp], solved[torsion_p], solved[m12_p],
                      solved[m22_p], *force_derivatives()])


@cache
def right_hand_side():
    """x' as a function of the state, parameters and geodesic curvatures (eq:bvp)."""
    return right_hand_side_in_alpha().applyfunc(_eliminate_alpha)


@cache
def global_moment():
    """(M1, M2, M3) as functions of the state (eq:globalmoment), for the end conditions."""
    return global_moment_components().applyfunc(_eliminate_alpha)


#: Where the bistrip functions make sense: κ above both |κgi| (the frames exist), κg1 ≠ κg2.
DOMAIN = Domain(ranges={curvature: (1.2, 2.0), kg1: (0.2, 0.9), kg2: (-0.9, -0.2), kg1p: (-0.1, 0.1),
                        kg2p: (-0.1, 0.1), kg1pp: (-0.1, 0.1), kg2pp: (-0.1, 0.1), N1: (-0.2, 0.2),
                        N2: (-0.2, 0.2), N3: (-0.2, 0.2), EI1: (0.5, 2.0), EI2: (0.5, 2.0), GJ1: (0.5, 2.0),
                        GJ2: (0.5, 2.0), K: (0.0, 1.0)})
ELEMENTS = {"state": STATE_NAMES, "parameters": PARAMETER_NAMES, "geodesic": GEODESIC_NAMES,
            "state_derivative": STATE_NAMES,  # entry i is the derivative of state entry i
            "global_moment": ("M1", "M2", "M3"), "alpha": ("alpha_1", "alpha_2"),
            "alpha_derivative": ("alpha_derivative_1", "alpha_derivative_2")}


def _elements(*labels):
    return {label: ELEMENTS[label] for label in labels}


def functions():
    """The bistrip functions emitted into generated/bistrip.py."""
    rhs = right_hand_side()
    M = global_moment()
    sub = alpha_substitution()
    return [
        SymbolicFunction(
            name="bistrip_rhs",
            inputs=(("state", STATE), ("parameters", PARAMETERS), ("geodesic", GEODESIC)),
            outputs=(("state_derivative", rhs),),
            doc="Derived first-order bistrip system x' = f(x) (eq:bvp, eq:momentequilibrium); "
                "x = (kappa, kappa', tau, m12, m22, N1, N2, N3).",
            elements=_elements("state", "parameters", "geodesic", "state_derivative"), domain=DOMAIN,
        ),
        SymbolicFunction(
            name="bistrip_global_moment",
            inputs=(("state", STATE), ("parameters", PARAMETERS), ("geodesic", GEODESIC)),
            outputs=(("global_moment", M),),
            doc="Global moment (M1, M2, M3) in the crease frame (eq:globalmoment).",
            elements=_elements("state", "parameters", "geodesic", "global_moment"), domain=DOMAIN,
        ),
        SymbolicFunction(
            name="bistrip_alpha",
            inputs=(("state", STATE), ("geodesic", GEODESIC)),
            outputs=(("alpha", sp.Matrix([sub[alpha1], sub[alpha2]])),
                     ("alpha_derivative", sp.Matrix([sub[alpha1p], sub[alpha2p]]))),
            doc="Frame angles alpha_i = arccos(kappa_gi/kappa) and their derivatives (eq:framerela).",
            elements=_elements("state", "geodesic", "alpha", "alpha_derivative"), domain=DOMAIN,
        ),
    ]
