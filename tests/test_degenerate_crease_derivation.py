"""derivations/degenerate_crease.py: the degenerate origami's kinematics when the geodesic curvature varies."""
import math

import pytest
import sympy as sp

from symfold.derivations import degenerate_crease as D
from symfold.derivations import geometry as G
from symfold.derivations import mechanics as M

kg, kgp = D.geodesic_curvature, D.geodesic_curvature_derivative
kn, knp, t, tau = D.normal_curvature, D.normal_curvature_derivative, D.generator_cot_beta, D.torsion


def test_modes_keep_their_branches_when_kg_varies():
    # overlaid: g_R = g_L for any torsion; symmetric: mirror images at τ = 0 — with κg' ≠ 0 as with κg constant
    assert D.mode_table() == M.degenerate_mode_table()
    # and the generators really depend on κg': the constant-κg flank differs at κg' ≠ 0
    varying = D.flank_fields(M.LEFT_BRANCH, "left")["generator"]
    constant = M.flank_fields(M.LEFT_BRANCH, "left", kg=kg)["generator"]
    values = {kg: 1, D.curvature: sp.Rational(3, 2), D.curvature_derivative: sp.Rational(1, 3), tau: sp.Rational(1, 5),
              kgp: sp.Rational(1, 2)}
    assert float(sp.N((varying - constant).norm().subs(values))) > 0.05


def test_torsion_and_planarity_gain_kg_prime_terms():
    r = D.regular_form()
    kappa2 = kg**2 + kn**2
    assert sp.simplify(r["torsion"] - ((kg * knp - kn * kgp) / kappa2 - t * kn)) == 0
    assert sp.simplify(r["planarity_residual"] - (t * kn - (kg * knp - kn * kgp) / kappa2)) == 0
    assert sp.simplify(r["curvature_derivative"] - (kg * kgp + kn * knp) / sp.sqrt(kappa2)) == 0
    # at κg' = 0 they are the constant-κg forms of derivations/mechanics.py
    constant = M.regular_form()
    assert sp.simplify(r["torsion"].subs(kgp, 0) - constant["torsion"].subs(M.geodesic_curvature, kg)) == 0


def test_energy_of_both_modes_is_the_regular_density():
    for mode, difference in D.sadowsky_density_check().items():
        assert sp.simplify(difference) == 0, mode


def test_torsion_satisfies_the_general_developability_condition():
    # eq:developability of derivations/geometry.py, for the generator with cot β = t in the flank's tangent plane
    assert D.developability_check() == 0
    # the check is not vacuous: the constant-κg torsion violates it when κg varies
    condition, (s, kappa, torsion, ls) = G.developability_condition()
    kg_s, kn_s, t_s = (sp.Function(name, real=True)(s) for name in ("kappa_g", "kappa_n", "t"))
    kappa_value = sp.sqrt(kg_s**2 + kn_s**2)
    wrong = kg_s * sp.diff(kn_s, s) / kappa_value**2 - t_s * kn_s  # κg' term dropped
    value = condition.subs({ls[0]: t_s, ls[1]: kg_s / kappa_value, ls[2]: -kn_s / kappa_value})
    value = value.subs({kappa: kappa_value, torsion: wrong}).doit()
    point = {sp.Derivative(kg_s, s): 0.5, sp.Derivative(kn_s, s): 0.2, kg_s: 1.0, kn_s: 0.3, t_s: 0.1}
    assert abs(float(value.subs(point))) > 1e-3


def test_printed_generator_field_misses_the_kg_prime_term():
    # ERRATA Mechanics 6: printed t = κn' κg/(κ² κn) − τ/κn; derived t has −κg'/κ² in addition
    difference = D.printed_generator_field_difference()
    assert sp.simplify(difference + kgp / (kg**2 + kn**2)) == 0
    values = {kg: 1, kgp: sp.Rational(1, 2), kn: sp.Rational(3, 10), knp: sp.Rational(1, 5), tau: sp.Rational(1, 10)}
    derived = float(D.regular_form()["t"].subs(values))
    printed = float((knp * kg / ((kg**2 + kn**2) * kn) - tau / kn).subs(values))
    assert derived == pytest.approx(-0.180428, abs=1e-6)
    assert printed == pytest.approx(0.278287, abs=1e-6)
    assert derived - printed == pytest.approx(-0.5 / 1.09, rel=1e-12)


def test_generated_kinematics_match_the_derivation():
    from symfold.generated import degenerate_crease as generated

    kappa, kappa_prime, torsion = generated.crease_curvature_torsion()(1.3, -0.4, 0.25, 0.7, -0.2)
    k = math.hypot(1.3, 0.25)
    assert float(kappa) == pytest.approx(k, rel=1e-14)
    assert float(kappa_prime) == pytest.approx((1.3 * -0.4 + 0.25 * 0.7) / k, rel=1e-14)
    assert float(torsion) == pytest.approx((1.3 * 0.7 - 0.25 * -0.4) / k**2 + 0.2 * 0.25, rel=1e-14)
    residual = generated.generator_field_residual()(1.3, -0.4, 0.25, 0.7, float(torsion), -0.2)
    assert abs(float(residual)) < 1e-15
