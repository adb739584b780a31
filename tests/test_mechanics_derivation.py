"""Checks of derivations/mechanics.py against the paper's printed forms (Section 3, Appendix A)."""
import math
import random

import pytest
import sympy as sp

from symfold.derivations import mechanics as M
from symfold.derivations import small_deformation as S

kg, k, kp, tau = M.geodesic_curvature, M.curvature, M.curvature_derivative, M.torsion
Dw = M.bending_stiffness * M.panel_width


def _points(n=5, seed=3):
    rng = random.Random(seed)
    for _ in range(n):
        g = rng.uniform(0.5, 2.0)
        yield {kg: g, k: g + rng.uniform(0.05, 1.5), kp: rng.uniform(-1, 1), tau: rng.uniform(-1, 1),
               M.bending_stiffness: rng.uniform(0.5, 2), M.panel_width: rng.uniform(0.2, 1)}


def _numeric_zero(expr, points):
    for values in points:
        assert abs(complex(sp.N(expr.subs(values), 20))) < 1e-10, values


def test_mode_branches_from_the_geometry():
    branches = M.mode_branches()
    # overlaid: one surface (g_R = g_L, N_R = -N_L), symmetric: mirror images
    assert branches["overlaid"] == ((1, -1), (-1, -1))
    assert branches["symmetric"] == ((1, -1), (1, 1))
    # the caption of Fig. 4 assigns (+1,-1,+1,+1) to the overlaid mode; its generators differ
    left = M.flank_fields((1, -1), "left")["generator"]
    right = M.flank_fields((1, 1), "right")["generator"]
    values = {kg: 1.0, k: 1.3, kp: 0.4, tau: 0.2}
    assert float(sp.N((right - left).norm().subs(values))) > 0.1


def test_generator_field_is_the_printed_t():
    t_left = M.flank_fields(M.LEFT_BRANCH, "left")["t"]
    printed = M.printed_generator_field()
    assert sp.simplify(t_left - printed) == 0
    _numeric_zero(t_left - printed, _points())


def test_sadowsky_density_of_both_modes():
    t = M.printed_generator_field()
    kn2 = k**2 - kg**2
    single = Dw * (1 + t**2) ** 2 * kn2
    _numeric_zero(M.sadowsky_density("overlaid") - single, _points())
    sym = M.sadowsky_density("symmetric")
    _numeric_zero((sym - single).subs(tau, 0), _points())
    # with torsion the symmetric branch is not the overlaid energy: the two flanks differ
    values = next(_points())
    assert abs(float(sp.N((sym - single).subs(values)))) > 1e-6


def test_g_is_exact_and_vanishes_for_the_symmetric_mode():
    t = M.printed_generator_field()
    kn = sp.sqrt(k**2 - kg**2)
    g_ov = M.fg("overlaid")["g"]
    _numeric_zero(g_ov - (-4 * Dw * t * (1 + t**2) * kn), _points())
    _numeric_zero(M.fg("symmetric")["g"].subs(tau, 0), _points())


def test_regular_form_torsion_and_signed_continuation():
    r = M.regular_form()
    kn, q, t = M.normal_curvature, M.normal_curvature_derivative, M.generator_cot_beta
    expected = kg * q / (kg**2 + kn**2) - t * kn
    assert sp.simplify(r["torsion"] - expected) == 0
    # residual t κn − (κg κn'/κ² − τ)
    assert sp.simplify(r["constraint"] - (t * kn - (kg * q / (kg**2 + kn**2) - tau))) == 0
    # κn < 0 is the other left branch (σ, δ) = (−1, +1) with |κn|: same t
    mirror = M.flank_fields((-1, 1), "left")["t"]
    values = {kg: 1.2, M.normal_curvature: -0.3, q: 0.7, tau: 0.25}
    kappa = math.sqrt(1.2**2 + 0.09)
    kappa_prime = (-0.3) * 0.7 / kappa
    lhs = float(r["t"].subs(values))
    rhs = float(mirror.subs({kg: 1.2, k: kappa, kp: kappa_prime, tau: 0.25}))
    assert lhs == pytest.approx(rhs, rel=1e-12)


def test_variation_gives_the_printed_euler_lagrange_equations():
    v = M.variation()
    f_gc, g_gc = M.printed_euler_lagrange()
    # the coefficient of δr·t is −f_gc (eq:app2 prints +f_gc t; equal as an equation), of δr·b is g_gc
    assert sp.simplify(v["euler_a"] + f_gc) == 0
    assert sp.simplify(v["euler_c"] - g_gc) == 0


def test_boundary_form_completes_the_integration_by_parts():
    v = M.variation()
    s, a, c = v["s"], v["a"], v["c"]
    identity = v["integrand"] - v["euler_a_raw"] * a - v["euler_c_raw"] * c - sp.diff(v["boundary_raw"], s)
    assert sp.expand(identity) == 0


def test_natural_boundary_conditions_are_eBC():
    nb = M.natural_boundary_conditions()
    v = M.variation()
    assert nb["remainder"] == 0
    e_kp, f, g = v["epsilon_kappa_prime"], v["f"], v["g"]
    gp = sp.diff(g, v["s"])
    unknowns = sp.symbols("u_ekp u_f u_g u_gp")
    coeffs = []
    for cf in nb["coefficients"]:
        cf = cf.subs(gp, unknowns[3]).subs({e_kp: unknowns[0], f: unknowns[1], g: unknowns[2]})
        coeffs.append(cf)
    solution = sp.solve(coeffs, unknowns, dict=True)
    assert solution == [{u: 0 for u in unknowns}]  # ∂κ'ε = f = g = g' = 0 (eq:eBC)


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_small_deformation_f_g(mode):
    derived = S.small_deformation_fg(mode)
    printed_f, printed_g = S.printed_small_fg(mode)
    assert sp.simplify(derived["g"] - printed_g) == 0
    difference = sp.simplify(derived["f"] - printed_f)
    # the printed form is the derived one in units κg = 1 ...
    assert sp.simplify(difference.subs(kg, 1)) == 0
    # ... and differs otherwise (the κg factor is misplaced): numeric counterexample at κg = 2
    s, kk, t = S._small_fields()
    sample = difference.subs(kg, 2).subs(sp.Derivative(t, s), sp.Rational(1, 3)).subs(
        sp.Derivative(kk, s), sp.Rational(1, 2)).subs({t: sp.Rational(1, 4), kk: 1, M.bending_stiffness: 1,
                                                      M.panel_width: 1})
    assert abs(float(sample)) > 0.1


def test_small_deformation_euler_lagrange_is_eq_EL_simple():
    d = S.small_deformation_euler_lagrange()
    assert sp.simplify(d["f_gc"] - d["printed_f_gc"]) == 0
    assert sp.simplify(d["g_gc"] - d["printed_g_gc"]) == 0


def test_reduced_symmetric_equation_and_the_load():
    e = S.symmetric_reduced_equation()
    assert sp.simplify(e["force_magnitude_squared"] - M.load**2) == 0  # f = P × lever arm: |F| = P
    s, t = M.arclength, e["t"]
    # the derived form for the semicircle: right-hand side (P/(2 D ω κg²)) sin(κg s)
    eq = e["equation"].subs(M.arc_angle, sp.pi)
    expected = (1 - 2 * t**2 - 3 * t**4 - 2 / kg * (1 + 3 * t**2) * sp.diff(t, s)
                - M.load / (2 * Dw * kg**2) * sp.sin(kg * s))
    assert sp.simplify(eq - expected) == 0
    # the printed right-hand side α cos(sκg) with t(0) = 0 makes f(0) = 2 D ω κg α: it violates f = 0 (eq:eBC)
    printed_at_start = e["printed"].subs(sp.Derivative(t, s), sp.Symbol("tp")).subs(t, 0).subs(s, 0)
    f_start = 2 * Dw * kg * (printed_at_start + sp.Symbol("alpha_printed"))  # f/(2Dωκg) = LHS
    assert sp.simplify(f_start.subs(sp.Symbol("tp"), 0) - 2 * Dw * kg) == 0  # nonzero moment at a pinned end
    # the derived moment vanishes at both ends
    assert sp.simplify(e["lever"].subs(s, 0)) == 0
    assert sp.simplify(e["lever"].subs(s, M.arc_angle / kg)) == 0


def test_circular_crease_closed_form():
    c = S.circular_crease()["load_coefficient"]
    theta = M.arc_angle
    hint = 2 * theta / (sp.pi * (2 * sp.sin(theta / 2) - theta * sp.cos(theta / 2)))
    assert sp.simplify(c - hint) == 0
    for value in (0.3, 1.0, math.pi, 4.0, 6.0):
        assert float(c.subs(theta, value)) == pytest.approx(float(hint.subs(theta, value)), rel=1e-12)
    assert sp.simplify(c.subs(theta, sp.pi)) == 1  # P2 = π D ω κg² for the semicircle (eq:eP2 remark)


def test_second_order_shortening_kinematics():
    d = S.second_order_shortening()
    assert all(sp.simplify(r) == 0 for r in d["frenet_residuals"])
    assert all(sp.simplify(r) == 0 for r in d["orthonormality_residuals"])
    assert d["chord_residual"] == sp.zeros(3, 1)
    assert d["by_parts_residual"] == 0 and d["lever_residual"] == 0
    # the density is a diagonal quadratic form in (k, ζ, ζ') (the eigenproblem assembles it that way)
    density = S._shortening_density_symbols()
    k, z, zp = sp.symbols("shape zeta zeta_prime", real=True)
    poly = sp.Poly(sp.expand(density), k, z, zp)
    assert all(sum(m) == 2 and max(m) == 2 for m in poly.monoms())
    # circular crease: ζ = 0, constant k: δy/A² = ∫ lever k²/2 and E/δy gives the closed form
    theta = sp.Symbol("th", positive=True)
    integral = sp.integrate(density.subs({z: 0, zp: 0, k: 1}).subs(M.arc_angle, theta), (M.arclength, 0, theta))
    c = theta / integral / sp.pi  # E = θ k²
    closed = S.circular_crease()["load_coefficient"].subs({M.arc_angle: theta, M.geodesic_curvature: 1})
    assert sp.simplify(c - closed) == 0
