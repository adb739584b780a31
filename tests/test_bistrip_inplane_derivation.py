"""The finite in-plane stiffness bistrip (derivations/bistrip_inplane.py): its energy, balances and regularity."""
import random

import casadi as ca
import numpy as np
import sympy as sp

from symfold.derivations import bistrip as b
from symfold.derivations import bistrip_inplane as d
from symfold.generated import bistrip_inplane as generated


def _points(count, seed=3):
    rng = random.Random(seed)
    symbols = list(d.STATE) + list(d.PARAMETERS) + list(d.INPLANE)
    out = []
    for _ in range(count):
        point = {x: sp.Rational(rng.randint(-900, 900), 1000) for x in symbols}
        for x in (b.EI1, b.EI2, b.GJ1, b.GJ2, d.EIg1, d.EIg2):
            point[x] = sp.Rational(rng.randint(200, 3000), 1000)
        point[d.curvature] = sp.Rational(rng.randint(100, 2000), 1000)
        out.append(point)
    return out


def test_the_first_block_is_singular_only_at_zero_curvature():
    """det = κ (EI1 EI2 sin²θ + EI1 EIg1 + EI2 EIg2 + (EI1 EIg2 + EI2 EIg1) cos²θ + EIg1 EIg2 sin²θ), θ = α1 − α2:
    positive for κ > 0, at every fold angle (the flat state included); the second block's is −2 GJ1 GJ2."""
    first, second = d.determinants()
    theta = d.alpha1 - d.alpha2
    expected = d.curvature * (b.EI1 * b.EI2 * sp.sin(theta) ** 2 + b.EI1 * d.EIg1 + b.EI2 * d.EIg2
                              + (b.EI1 * d.EIg2 + b.EI2 * d.EIg1) * sp.cos(theta) ** 2
                              + d.EIg1 * d.EIg2 * sp.sin(theta) ** 2)
    for point in _points(5):
        assert abs(sp.N((first - expected).subs(point), 40)) < 1e-35
    assert sp.simplify(second + 2 * b.GJ1 * b.GJ2) == 0


def test_the_twists_obey_the_energy_euler_lagrange_equations():
    """(GJ_i ω_i3)′ = ∂W/∂α_i for W = Σ ½EI_i(κ sin α_i − ω_i0)² + ½EIg_i(κ cos α_i − κ̄_gi)² + ½GJ_i ω_i3²
    + ½K(α1 − α2 − θ0)²: the balances and the energy agree (to 40 digits at random rational points);
    the same check with the crease spring's sign reversed fails."""
    a1, a2 = d.alpha1, d.alpha2
    W = (b.EI1 * (d.curvature * sp.sin(a1) - b.omega10) ** 2 + b.EI2 * (d.curvature * sp.sin(a2) - b.omega20) ** 2
         + d.EIg1 * (d.curvature * sp.cos(a1) - d.rest_kg1) ** 2 + d.EIg2 * (d.curvature * sp.cos(a2) - d.rest_kg2) ** 2
         ) / 2 + b.K / 2 * (a1 - a2 - b.theta0) ** 2
    wrong = W - b.K * (a1 - a2 - b.theta0) ** 2
    rhs = d.right_hand_side()
    for point in _points(4):
        for k, (alpha, stiffness) in enumerate(((a1, b.GJ1), (a2, b.GJ2))):
            lhs = (stiffness * rhs[3 + k]).subs(point)
            assert abs(sp.N(lhs - sp.diff(W, alpha).subs(point), 40)) < 1e-30
            assert abs(sp.N(lhs - sp.diff(wrong, alpha).subs(point), 40)) > 1e-6


def test_the_generated_system_balances_force_and_moment_from_the_state_alone():
    """N′ + Ω × N = 0 and M′ + Ω × M + D3 × N = 0 with M′ = (∂M/∂x) x′ (CasADi chain rule on the emitted
    functions), Ω = (0, κ, τ) and τ from the emitted kinematics, at random states."""
    x, p, q = ca.SX.sym("x", 8), ca.SX.sym("p", 8), ca.SX.sym("q", 4)
    moment, kinematics, _, _ = generated.bistrip_inplane_moments()(x, p, q)
    rate = generated.bistrip_inplane_rhs()(x, p, q)
    omega = ca.vertcat(0, x[0], kinematics[1])
    N = x[5:8]
    residual = ca.vertcat(rate[5:8] + ca.cross(omega, N),
                          ca.jtimes(moment, x, rate) + ca.cross(omega, moment) + ca.cross(ca.DM([0, 0, 1]), N))
    check = ca.Function("check", [x, p, q], [residual])
    rng = np.random.default_rng(5)
    for _ in range(20):
        state = np.concatenate([[rng.uniform(0.2, 1.5)], rng.uniform(-3, 3, 2), rng.uniform(-0.5, 0.5, 5)])
        parameters = np.concatenate([rng.uniform(0.5, 2, 4), [rng.uniform(0, 1), rng.uniform(-2, 2)],
                                     rng.uniform(-0.2, 0.2, 2)])
        in_plane = np.concatenate([rng.uniform(1, 1e3, 2), rng.uniform(-0.4, 0.4, 2)])
        value = np.array(check(state, parameters, in_plane)).ravel()
        assert np.max(np.abs(value)) < 1e-9 * max(1.0, in_plane.max())
