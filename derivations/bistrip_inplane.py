"""Bistrip with a finite in-plane stiffness: each strip's geodesic curvature is a field, not a constraint.

The rigid model (``derivations.bistrip``, Appendix B) imposes kappa cos(alpha_i) = kappa_gi with a
multiplier m_i2. Here the strips keep the premises of Appendix B (the material frames d_i of eq:framerela,
their strains omega_i of eq:strainrela, the balances eq:N&Mcomponent and eq:creasemomentprojection, the
crease spring) and the constraint is replaced by an elastic energy 1/2 EIg_i (omega_i2 - kbar_gi)^2
per strip, omega_i2 = kappa cos(alpha_i) being the strip's in-plane (geodesic) curvature and kbar_gi its
rest value (the rigid model's kappa_gi). The local moment (eq:localmoment) then has the constitutive
component m_i2 = EIg_i (omega_i2 - kbar_gi) instead of a multiplier, and alpha_1, alpha_2 are fields
of their own. As EIg_i -> infinity, m_i2 stays finite only if omega_i2 -> kbar_gi: the rigid model.

The state is x = (kappa, alpha1, alpha2, omega13, omega23, N1, N2, N3) with omega_i3 = tau + alpha_i'
the strips' twist (the third strain): the resultant moment M = m1 + m2 is then a function of the state
alone. Derivation steps (module-level functions, checked in tests/test_bistrip_inplane_derivation.py):

1. ``local_moments``: m_i in crease-frame components from the derived strains, with m_i2 constitutive.
2. ``balance_equations``: the three moment balances M' + D3 x N = 0 and the crease projection
   (m1 - m2)' . D3 + 2 q3 = 0, with alpha_i' = omega_i3 - tau and alpha_i'' = omega_i3' - tau'.
3. ``solved_derivatives``: the D1 and D2 balances are linear in (kappa', tau) (tau enters through
   alpha_i' = omega_i3 - tau and Omega x M); the D3 balance and the crease projection are linear in
   (omega13', omega23') (tau' cancels). Each 2x2 block is solved by Cramer's rule; the structure is
   checked, not assumed. No division by sin(alpha_i) and no bound kappa >= |kappa_g|: the system is
   singular only where a 2x2 determinant vanishes (``determinants``).
4. ``right_hand_side``: x' = (kappa', omega13 - tau, omega23 - tau, omega13', omega23', N').
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import bistrip as b
from ._base import Domain, SymbolicFunction

# --- state and parameters ---------------------------------------------------------------------
curvature, alpha1, alpha2 = sp.symbols("kappa alpha1 alpha2", real=True)
twist1, twist2 = sp.symbols("omega13 omega23", real=True)
STATE = sp.Matrix([curvature, alpha1, alpha2, twist1, twist2, b.N1, b.N2, b.N3])
STATE_NAMES = ("curvature", "alpha_1", "alpha_2", "twist_1", "twist_2", "N1", "N2", "N3")

EIg1, EIg2 = sp.symbols("EIg1 EIg2", positive=True)
rest_kg1, rest_kg2 = sp.symbols("kbar_g1 kbar_g2", real=True)
INPLANE = sp.Matrix([EIg1, EIg2, rest_kg1, rest_kg2])
INPLANE_NAMES = ("in_plane_stiffness_1", "in_plane_stiffness_2", "rest_geodesic_curvature_1",
                 "rest_geodesic_curvature_2")

# derivative symbols eliminated by the solve
curvature_p, torsion, torsion_p = sp.symbols("kappa_p tau tau_p", real=True)
twist1_p, twist2_p = sp.symbols("omega13_p omega23_p", real=True)

_k, _t = sp.Function("kappa")(b.s), sp.Function("tau")(b.s)
_a1, _a2 = sp.Function("alpha1")(b.s), sp.Function("alpha2")(b.s)
_w1, _w2 = sp.Function("omega13")(b.s), sp.Function("omega23")(b.s)


def _to_symbols(expr):
    """s-dependent functions to symbols, with alpha_i' = omega_i3 - tau and alpha_i'' = omega_i3' - tau'."""
    table = [(_a1.diff(b.s, 2), _w1.diff(b.s) - _t.diff(b.s)), (_a2.diff(b.s, 2), _w2.diff(b.s) - _t.diff(b.s)),
             (_a1.diff(b.s), _w1 - _t), (_a2.diff(b.s), _w2 - _t)]
    out = sp.sympify(expr)
    for old, new in table:
        out = out.subs(old, new)
    table = [(_k.diff(b.s), curvature_p), (_k, curvature), (_t.diff(b.s), torsion_p), (_t, torsion),
             (_w1.diff(b.s), twist1_p), (_w2.diff(b.s), twist2_p), (_w1, twist1), (_w2, twist2),
             (_a1, alpha1), (_a2, alpha2)]
    for old, new in table:
        out = out.subs(old, new)
    out = b._to_symbols(out)  # N and its derivatives
    return out


# --- 1. local moments with a constitutive in-plane component -----------------------------------
def in_plane_moment(alpha, stiffness, rest):
    """m_i2 = EIg_i (omega_i2 - kbar_gi), omega_i2 from the derived strains (s-dependent)."""
    _, omega2, _ = b.strain_components(alpha)
    return stiffness * (omega2 - rest)


def local_moments():
    """(m_1, m_2) in crease-frame components (eq:localmoment with m_i2 constitutive), s-dependent."""
    m1 = b.local_moment(_a1, b.EI1, b.GJ1, b.omega10, in_plane_moment(_a1, EIg1, rest_kg1))
    m2 = b.local_moment(_a2, b.EI2, b.GJ2, b.omega20, in_plane_moment(_a2, EIg2, rest_kg2))
    return m1, m2


@cache
def global_moment():
    """M = m1 + m2 in crease-frame components as a function of the state (eq:globalmoment)."""
    m1, m2 = local_moments()
    M = _to_symbols(m1 + m2).applyfunc(sp.expand)
    assert not M.has(torsion), "the resultant moment should depend on the state alone"
    return M


# --- 2. balances ---------------------------------------------------------------------------------
@cache
def balance_equations():
    """[D1, D2, D3 moment balances, crease projection] in symbols (eq:N&Mcomponent, eq:creasemomentprojection)."""
    m1, m2 = local_moments()
    _N = sp.Matrix([sp.Function(f"N{j}")(b.s) for j in (1, 2, 3)])
    moment = b.frame_derivative(m1 + m2) + b.D3.cross(_N)
    crease = b.frame_derivative(m1 - m2).dot(b.D3)
    couple = b.crease_couple().subs({b.alpha1: alpha1, b.alpha2: alpha2})
    equations = [_to_symbols(e) for e in moment] + [_to_symbols(crease) + 2 * couple]
    return [sp.expand(e) for e in equations]


# --- 3. the two linear blocks ----------------------------------------------------------------------
BLOCKS = (((0, 1), (curvature_p, torsion)), ((2, 3), (twist1_p, twist2_p)))


@cache
def solved_derivatives():
    """{kappa', tau, omega13', omega23'} from the balances (Cramer's rule on each checked 2x2 block)."""
    equations = balance_equations()
    solution = {}
    for rows, unknowns in BLOCKS:
        for r in rows:
            others = [u for _, block in BLOCKS for u in block if u not in unknowns] + [torsion_p]
            if r in (0, 1):
                others = [u for u in others if u != torsion]
            for u in others:
                if sp.simplify(sp.diff(equations[r], u)) != 0:
                    raise ValueError(f"balance {r} depends on {u}: unexpected coupling")
        A, rhs = sp.linear_eq_to_matrix([equations[r] for r in rows], list(unknowns))
        if any(entry.has(*unknowns) for entry in A):
            raise ValueError("the balances are not linear in the unknowns")
        det = A.det()
        for k, u in enumerate(unknowns):
            replaced = A.copy()
            replaced[:, k] = rhs
            solution[u] = replaced.det() / det
    return solution


@cache
def determinants():
    """The determinants of the two blocks (the system is singular where one vanishes)."""
    equations = balance_equations()
    out = []
    for rows, unknowns in BLOCKS:
        A, _ = sp.linear_eq_to_matrix([equations[r] for r in rows], list(unknowns))
        out.append(sp.factor(sp.expand(A.det())))
    return out


@cache
def right_hand_side():
    """x' for x = (kappa, alpha1, alpha2, omega13, omega23, N1, N2, N3)."""
    solved = solved_derivatives()
    tau = solved[torsion]
    return sp.Matrix([solved[curvature_p], twist1 - tau, twist2 - tau, solved[twist1_p], solved[twist2_p],
                      *b.force_derivatives()]).subs(torsion, tau)


@cache
def kinematics():
    """(kappa', tau) as functions of the state (for the end conditions and the crease rebuild)."""
    solved = solved_derivatives()
    return sp.Matrix([solved[curvature_p], solved[torsion]])


PARAMETERS = b.PARAMETERS
DOMAIN = Domain(ranges={curvature: (0.3, 1.2), alpha1: (0.3, 1.3), alpha2: (1.8, 2.8), twist1: (-0.3, 0.3),
                        twist2: (-0.3, 0.3), b.N1: (-0.2, 0.2), b.N2: (-0.2, 0.2), b.N3: (-0.2, 0.2),
                        b.EI1: (0.5, 2.0), b.EI2: (0.5, 2.0), b.GJ1: (0.5, 2.0), b.GJ2: (0.5, 2.0),
                        b.K: (0.0, 1.0), EIg1: (5.0, 50.0), EIg2: (5.0, 50.0), rest_kg1: (0.2, 0.4),
                        rest_kg2: (-0.4, -0.2)})
ELEMENTS = {"state": STATE_NAMES, "parameters": b.PARAMETER_NAMES, "in_plane": INPLANE_NAMES,
            "state_derivative": STATE_NAMES, "global_moment": ("M1", "M2", "M3"),
            "kinematics": ("curvature_derivative", "torsion"),
            "in_plane_moments": ("m12", "m22"),
            "geodesic_curvatures": ("geodesic_curvature_1", "geodesic_curvature_2")}


def _elements(*labels):
    return {label: ELEMENTS[label] for label in labels}


def functions():
    """The finite in-plane stiffness bistrip, emitted into generated/bistrip_inplane.py."""
    inputs = (("state", STATE), ("parameters", PARAMETERS), ("in_plane", INPLANE))
    moments = sp.Matrix([EIg1 * (curvature * sp.cos(alpha1) - rest_kg1),
                         EIg2 * (curvature * sp.cos(alpha2) - rest_kg2)])
    return [
        SymbolicFunction(
            name="bistrip_inplane_rhs", inputs=inputs, outputs=(("state_derivative", right_hand_side()),),
            doc="Bistrip with finite in-plane stiffness: x' = f(x), x = (kappa, alpha1, alpha2, omega13, "
                "omega23, N1, N2, N3).",
            elements=_elements("state", "parameters", "in_plane", "state_derivative"), domain=DOMAIN),
        SymbolicFunction(
            name="bistrip_inplane_moments", inputs=inputs,
            outputs=(("global_moment", global_moment()), ("kinematics", kinematics()),
                     ("in_plane_moments", moments),
                     ("geodesic_curvatures", sp.Matrix([curvature * sp.cos(alpha1), curvature * sp.cos(alpha2)]))),
            doc="Resultant moment (M1, M2, M3) in the crease frame, (kappa', tau), the strips' in-plane moments "
                "m_i2 = EIg_i (kappa cos alpha_i - kbar_gi) and geodesic curvatures kappa cos alpha_i.",
            elements=_elements("state", "parameters", "in_plane", "global_moment", "kinematics", "in_plane_moments",
                               "geodesic_curvatures"), domain=DOMAIN),
    ]
