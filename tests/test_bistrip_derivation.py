"""The bistrip derivation (Appendix B) against the printed equations, and the generated code against SymPy.

Printed forms are transcribed here (tests only) from eq:N&Mcomponent, eq:strainrela,
eq:globalmoment, eq:creasemomentprojection and eq:momentequilibrium. Where they disagree with the
derivation, the test shows the numeric counterexample recorded in derivations/ERRATA.md (## Bistrip).
"""
import math

import numpy as np
import pytest
import sympy as sp

from symfold.derivations import bistrip as b
from symfold.generated import bistrip as generated

k, kp, t, m1, m2 = b.curvature, b.curvature_prime, b.torsion, b.m12, b.m22
A1, A2, A1p, A2p = b.alpha1, b.alpha2, b.alpha1p, b.alpha2p
s1, s2, c1, c2 = sp.sin(A1), sp.sin(A2), sp.cos(A1), sp.cos(A2)
K, th, w1, w2 = b.K, b.theta0, b.omega10, b.omega20
a = sp.Symbol("a")  # the printed ratio
M1s, M2s, M3s = sp.symbols("M1 M2 M3")
kpp_s = sp.Symbol("kpp")

# ---- printed forms (eq:creasemomentprojection, eq:momentequilibrium), GJ-scaled ---------------
PRINTED_CREASE = (b.alpha1pp - b.alpha2pp) - (a * (k * s1 - w1) * c1 - m1 * s1 - a * (k * s2 - w2) * c2
                                              + m2 * s2) * k + 2 * K * (A1 - A2 - th)
PRINTED_F1 = (((a * (k * s1 - w1) * c1 - m1 * s1 - a * (k * s2 - w2) * c2 + m2 * s2) * k - 2 * K * (A1 - A2 - th))
              * k * s1 * s2 + 2 * kp * s1 * s2 * (A1p - A2p) + k * c1 * s2 * A1p ** 2 - k * c2 * s1 * A2p ** 2
              + b.kg1pp * s2 - b.kg2pp * s1) / sp.sin(A2 - A1)
PRINTED_F2 = (M1s * k ** 2 * s1 * s2 - kpp_s * sp.sin(A2 + A1) + 2 * kp * s1 * s2 * (A1p + A2p)
              + k * c1 * s2 * A1p ** 2 + k * c2 * s1 * A2p ** 2 + b.kg1pp * s2 + b.kg2pp * s1) / (2 * k * s1 * s2)
PRINTED_F3 = (m1 * A1p * sp.cot(A2 - A1) + m2 * A2p / sp.sin(A2 - A1) - a * (kp * s1 + k * A1p * c1) * sp.cot(A2 - A1)
              - a * (k * s1 - w1) * A1p
              - (a * (kp * s2 + k * A2p * c2) + (M3s * k - M2s * t - b.N2) * c2 + (M1s * t + b.N1) * s2)
              / sp.sin(A2 - A1))
PRINTED_F4 = (m1 * A1p / sp.sin(A1 - A2) + m2 * A2p * sp.cot(A1 - A2) - a * (kp * s1 + k * A1p * c1) / sp.sin(A1 - A2)
              - a * (k * s2 - w2) * A2p - a * (kp * s2 + k * A2p * c2) * sp.cot(A1 - A2)
              - ((M3s * k - M2s * t - b.N2) * c1 + (M1s * t + b.N1) * s1) / sp.sin(A1 - A2))


def random_point(rng, equal=True):
    """A seeded admissible point: κ > |κgi|, α from the constraint, α′ from its derivative."""
    point = {k: rng.uniform(1.2, 2.0), kp: rng.uniform(-0.5, 0.5), t: rng.uniform(-0.5, 0.5),
             m1: rng.uniform(-1, 1), m2: rng.uniform(-1, 1), b.N1: rng.uniform(-0.3, 0.3),
             b.N2: rng.uniform(-0.3, 0.3), b.N3: rng.uniform(-0.3, 0.3),
             b.kg1: rng.uniform(0.2, 0.9), b.kg2: rng.uniform(-0.9, -0.2), b.kg1p: rng.uniform(-0.2, 0.2),
             b.kg2p: rng.uniform(-0.2, 0.2), b.kg1pp: rng.uniform(-0.1, 0.1), b.kg2pp: rng.uniform(-0.1, 0.1),
             K: rng.uniform(0.2, 1.0), th: rng.uniform(-1.0, 1.0), w1: rng.uniform(-0.3, 0.3),
             w2: rng.uniform(-0.3, 0.3)}
    EI, GJ = rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0)
    if equal:
        point.update({b.EI1: EI, b.EI2: EI, b.GJ1: GJ, b.GJ2: GJ})
    else:
        point.update({b.EI1: EI, b.EI2: 1.7 * EI, b.GJ1: GJ, b.GJ2: 0.6 * GJ})
    point[A1] = math.acos(point[b.kg1] / point[k])
    point[A2] = math.acos(point[b.kg2] / point[k])
    derivatives = b.constraint_derivatives()
    point[A1p] = float(derivatives[A1p].subs(point))
    point[A2p] = float(derivatives[A2p].subs(point))
    return point


def derived_values(point):
    rhs = b.right_hand_side_in_alpha()
    return [float(rhs[i].subs(point)) for i in range(8)]


def printed_values(point, crease_stiffness_sign=+1):
    """Printed f1..f4 at the GJ-scaled point: a = EI/GJ, m, N, M, K in units of GJ."""
    GJ = point[b.GJ1]
    M = [float(x.subs(point)) for x in b.global_moment_components()]
    q = dict(point)
    q.update({a: point[b.EI1] / GJ, m1: point[m1] / GJ, m2: point[m2] / GJ, K: crease_stiffness_sign * point[K] / GJ,
              b.N1: point[b.N1] / GJ, b.N2: point[b.N2] / GJ, M1s: M[0] / GJ, M2s: M[1] / GJ, M3s: M[2] / GJ})
    f1 = float(PRINTED_F1.subs(q))
    q[kpp_s] = f1
    return [f1, float(PRINTED_F2.subs(q)), GJ * float(PRINTED_F3.subs(q)), GJ * float(PRINTED_F4.subs(q))]


# ---- eq:N&Mcomponent, eq:strainrela, eq:globalmoment --------------------------------------
def test_component_balances_match_print():
    force, moment, (M1, M2, M3), (M1p, M2p, M3p) = b.component_balances()
    N1, N2, N3 = b.N1, b.N2, b.N3
    printed_force = [b.N1p - N2 * t + N3 * k, b.N2p + N1 * t, b.N3p - N1 * k]
    printed_moment = [M1p - M2 * t - N2 + M3 * k, M2p + M1 * t + N1, M3p - M1 * k]
    for derived, printed in zip(list(force) + list(moment), printed_force + printed_moment):
        assert sp.simplify(derived - printed) == 0
    rng = np.random.default_rng(0)
    symbols = sorted((force.free_symbols | moment.free_symbols), key=str)
    for _ in range(5):
        values = {x: rng.normal() for x in symbols}
        for derived, printed in zip(list(force) + list(moment), printed_force + printed_moment):
            assert abs(float((derived - printed).subs(values))) < 1e-12


def test_strains_match_print():
    omega = b.strains(b._a1)
    printed = [k * sp.sin(A1), k * sp.cos(A1), t + A1p]
    for derived, want in zip(omega, printed):
        assert sp.simplify(derived - want) == 0
    rng = np.random.default_rng(1)
    for _ in range(5):
        values = {k: rng.uniform(0.5, 2), t: rng.normal(), A1: rng.uniform(0, 3), A1p: rng.normal()}
        for derived, want in zip(omega, printed):
            assert abs(float((derived - want).subs(values))) < 1e-12


def test_global_moment_matches_print():
    M = b.global_moment_components()
    printed = [
        b.EI1 * (k * s1 - w1) * c1 - m1 * s1 + b.EI2 * (k * s2 - w2) * c2 - m2 * s2,
        b.EI1 * (k * s1 - w1) * s1 + m1 * c1 + b.EI2 * (k * s2 - w2) * s2 + m2 * c2,
        b.GJ1 * (t + A1p) + b.GJ2 * (t + A2p),
    ]
    for derived, want in zip(M, printed):
        assert sp.simplify(derived - want) == 0


# ---- eq:creasemomentprojection -------------------------------------------------------------
def crease_residuals(point, printed_sign):
    derived = b.crease_moment_projection()
    GJ = point[b.GJ1]
    q = dict(point)
    q.update({a: point[b.EI1] / GJ, m1: point[m1] / GJ, m2: point[m2] / GJ, K: printed_sign * point[K] / GJ})
    q[b.alpha1pp], q[b.alpha2pp] = 0.3, -0.7
    point = dict(point)
    point[b.alpha1pp], point[b.alpha2pp] = 0.3, -0.7
    point[b.torsion_p] = 0.4
    return float(derived.subs(point)) / GJ, float(PRINTED_CREASE.subs(q))


def test_crease_projection_equals_print_with_restoring_spring_sign_flipped():
    rng = np.random.default_rng(2)
    for _ in range(3):
        point = random_point(rng)
        derived, printed = crease_residuals(point, printed_sign=-1)
        assert derived == pytest.approx(printed, abs=1e-12)


def test_crease_projection_spring_sign_counterexample():
    """Printed +2K(α1 − α2 − θ0) is a negative (destabilising) spring for W = K/2 (α1 − α2 − θ0)²."""
    point = random_point(np.random.default_rng(3))
    derived, printed = crease_residuals(point, printed_sign=+1)
    difference = 4 * point[K] / point[b.GJ1] * (point[A1] - point[A2] - point[th])
    assert printed - derived == pytest.approx(difference, rel=1e-10)
    assert abs(difference) > 1e-2


def test_crease_projection_needs_equal_torsional_stiffness():
    """With G1J1 ≠ G2J2 the projection keeps (G1J1 − G2J2) τ′, absent from the printed form."""
    derived = b.crease_moment_projection()
    assert sp.simplify(derived.coeff(b.torsion_p) - (b.GJ1 - b.GJ2)) == 0
    point = random_point(np.random.default_rng(4), equal=False)
    point[b.alpha1pp], point[b.alpha2pp], point[b.torsion_p] = 0.3, -0.7, 0.4
    with_tau = float(derived.subs(point))
    point[b.torsion_p] = 0.0
    assert abs(with_tau - float(derived.subs(point))) > 1e-2


# ---- eq:momentequilibrium ------------------------------------------------------------------
def test_moment_equilibrium_matches_print_with_spring_sign_flipped():
    rng = np.random.default_rng(5)
    for _ in range(3):
        point = random_point(rng)
        derived = derived_values(point)[1:5]
        printed = printed_values(point, crease_stiffness_sign=-1)
        assert derived == pytest.approx(printed, rel=1e-9, abs=1e-10)


def test_moment_equilibrium_printed_spring_sign_counterexample():
    point = random_point(np.random.default_rng(6))
    derived = derived_values(point)[1:5]
    printed = printed_values(point, crease_stiffness_sign=+1)
    assert abs(derived[0] - printed[0]) > 1e-2  # κ″ differs
    assert abs(derived[1] - printed[1]) > 1e-3  # τ′ inherits it
    assert derived[2:] == pytest.approx(printed[2:], rel=1e-9)  # m12′, m22′ do not involve K


def test_moment_equilibrium_needs_equal_stiffnesses():
    """With E1I1 ≠ E2I2 no single ratio a reproduces the derived κ″ and m′."""
    point = random_point(np.random.default_rng(7), equal=False)
    derived = derived_values(point)[1:5]
    for EI in (point[b.EI1], point[b.EI2]):
        q = dict(point)
        q[b.EI1] = EI
        q[b.GJ1] = q[b.GJ2] = point[b.GJ1]
        printed = printed_values(q, crease_stiffness_sign=-1)
        assert max(abs(x - y) for x, y in zip(derived, printed)) > 1e-3


def test_determinant_and_singularity():
    _, A, _, det = b.highest_derivatives()
    want = -2 * b.GJ1 * b.GJ2 * sp.sin(A1 - A2) ** 2 / (k * s1 * s2)
    rng = np.random.default_rng(8)
    for _ in range(5):
        values = {b.GJ1: rng.uniform(0.5, 2), b.GJ2: rng.uniform(0.5, 2), k: rng.uniform(1, 2),
                  A1: rng.uniform(0.1, 3), A2: rng.uniform(0.1, 3)}
        assert float(det.subs(values)) == pytest.approx(float(want.subs(values)), rel=1e-10)
    values[A2] = values[A1]
    assert abs(float(A.det().subs(values))) < 1e-12


def test_force_balance_rhs():
    assert b.force_derivatives() == [t * b.N2 - k * b.N3, -t * b.N1, k * b.N1]


# ---- generated code = SymPy ---------------------------------------------------------------
def _state_point(rng):
    kg = [rng.uniform(0.2, 0.9), rng.uniform(-0.9, -0.2)]
    x = np.array([rng.uniform(1.2, 2), rng.normal() * 0.3, rng.normal() * 0.3, rng.normal(), rng.normal(),
                  rng.normal() * 0.2, rng.normal() * 0.2, rng.normal() * 0.2])
    p = np.array([rng.uniform(0.5, 2), rng.uniform(0.5, 2), rng.uniform(0.5, 2), rng.uniform(0.5, 2),
                  rng.uniform(0, 1), rng.normal(), rng.normal() * 0.2, rng.normal() * 0.2])
    g = np.array([*kg, *(rng.normal(size=4) * 0.1)])
    return x, p, g


def test_generated_rhs_equals_printed_form_under_the_identified_mapping():
    """End to end: the emitted κ″ equals the printed f1 with a = EI/GJ and K → −K (constant κg)."""
    rng = np.random.default_rng(10)
    x, p, g = _state_point(rng)
    p[1], p[3] = p[0], p[2]
    g[2:] = 0.0
    out = np.array(generated.bistrip_rhs()(x, p, g)).ravel()
    point = {k: x[0], kp: x[1], t: x[2], m1: x[3], m2: x[4], b.N1: x[5], b.N2: x[6], b.N3: x[7],
             b.EI1: p[0], b.EI2: p[1], b.GJ1: p[2], b.GJ2: p[3], K: p[4], th: p[5], w1: p[6], w2: p[7],
             b.kg1: g[0], b.kg2: g[1], b.kg1p: 0.0, b.kg2p: 0.0, b.kg1pp: 0.0, b.kg2pp: 0.0}
    point[A1], point[A2] = math.acos(g[0] / x[0]), math.acos(g[1] / x[0])
    d = b.constraint_derivatives()
    point[A1p], point[A2p] = float(d[A1p].subs(point)), float(d[A2p].subs(point))
    printed = printed_values(point, crease_stiffness_sign=-1)
    assert out[1:5] == pytest.approx(printed, rel=1e-9, abs=1e-10)
    assert list(out[5:]) == pytest.approx([x[2] * x[6] - x[0] * x[7], -x[2] * x[5], x[0] * x[5]], rel=1e-12)
