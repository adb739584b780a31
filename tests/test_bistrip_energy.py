"""The bistrip energy (derivations/bistrip_energy.py): its Euler–Lagrange equations are the first-order system.

The energy is a curve functional int W(kappa, kappa', tau) ds. Its first variation over space curves
(with the arclength kept by a tension multiplier T) gives three equations E_u, E_v, E_w; the claim
tested here is that every solution of the derived first-order system x' = f(x) of
``derivations/bistrip.py`` satisfies them: T defined by E_v = 0 is constant along the flow (E_u = −T'
once W is evaluated along the curve) and E_w = 0. Both hold pointwise for the flow through any state,
so they are checked at seeded random states with the derivatives along the flow (Lie derivatives of the
generated right-hand side, by CasADi), and they fail for an energy that does not match the system.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from symfold.derivations import bistrip as b
from symfold.derivations import bistrip_energy as e
from symfold.generated import bistrip as generated
from symfold.generated import bistrip_energy as generated_energy

SEED = 20260211


def test_twisting_moment_is_the_energy_derivative_in_torsion():
    """M3 of eq:globalmoment is dW/dtau: the constitutive law and the energy agree (symbolically)."""
    assert sp.simplify(sp.diff(e.energy_density(), b.torsion) - b.global_moment()[2]) == 0


def test_hypermoment_is_the_twisting_moments_weighted_by_the_frame_rates():
    assert sp.simplify(e.hypermoment() - e.hypermoment_from_twisting_moments()) == 0


def test_uniform_unloaded_state_minimises_the_energy_density():
    """At N = 0 the uniform state (kappa'' = 0 with M1 = M2 = 0) is where dW/dkappa = 0 (tau = kappa' = 0)."""
    from symfold.bistrip import BistripParameters, uniform_state_curvature

    parameters = BistripParameters()
    kappa = uniform_state_curvature(parameters)
    dW = sp.diff(e.energy_density(), b.curvature)
    values = dict(zip(b.PARAMETERS, parameters.vector)) | dict(zip(b.GEODESIC, parameters.geodesic))
    values |= {b.curvature_prime: 0, b.torsion: 0}
    slope = float(dW.subs(values).subs(b.curvature, kappa))
    assert abs(slope) < 1e-9
    # and it is a minimum of W among uniform states
    second = float(sp.diff(dW, b.curvature).subs(values).subs(b.curvature, kappa))
    assert second > 0


def test_tangential_equation_is_the_conservation_of_the_tension():
    """E_u = W_k k' + W_kp k'' + W_t t' - W' - T', which is -T' once W is evaluated along the curve (checked
    with an explicit density that mixes all three arguments, and with the bistrip's own)."""
    E_u, _, _ = e.euler_lagrange()
    k, t = e.kappa_f, e.tau_f
    x, y, z = sp.symbols("x y z")
    bistrip_density = e.energy_density().subs({b.curvature: x, b.curvature_prime: y, b.torsion: z})
    for density in (x ** 3 * y + sp.exp(z) * y ** 2 + sp.sin(x * z), bistrip_density):
        along = {x: k, y: k.diff(e.s), z: t}
        partial = {e.W_f: density.subs(along), e.Wk_f: sp.diff(density, x).subs(along),
                   e.Wkp_f: sp.diff(density, y).subs(along), e.Wt_f: sp.diff(density, z).subs(along)}
        assert sp.simplify(E_u.subs(partial).doit() + e.tension_f.diff(e.s)) == 0


# ---- the Euler-Lagrange equations along the first-order system ----------------------------------
def _jets(order: int, energy_parameters=None):
    """A CasADi function of (x, p, g) returning the Lie derivatives along x' = f(x) of kappa, tau, W and its
    partial derivatives, up to ``order`` (the energy may use other parameters than the flow)."""
    x, p, g = ca.SX.sym("x", 8), ca.SX.sym("p", 8), ca.SX.sym("g", 6)
    flow = generated.bistrip_rhs()(x, p, g)
    pe = p if energy_parameters is None else energy_parameters(p)
    W, _ = generated_energy.bistrip_energy_density()(x, pe, g)
    gradient = ca.gradient(W, x)
    bases = {"kappa": x[0], "tau": x[2], "W": W, "W_kappa": gradient[0], "W_kappa_p": gradient[1],
             "W_tau": gradient[2]}
    out, names = [], []
    for name, value in bases.items():
        current = value
        for k in range(order + 1):
            out.append(current)
            names.append((name, k))
            if k < order:
                current = ca.jtimes(current, x, flow)
    return ca.Function("jets", [x, p, g], [ca.vertcat(*out)]), names


def _generic_residuals():
    """E_w and T (from E_v = 0) as functions of the jets, from the generic derivation."""
    _, E_v, E_w = e.euler_lagrange()
    functions = {"kappa": e.kappa_f, "tau": e.tau_f, "W": e.W_f, "W_kappa": e.Wk_f, "W_kappa_p": e.Wkp_f,
                 "W_tau": e.Wt_f}
    symbols, table = {}, []
    for name, function in functions.items():
        for k in reversed(range(6)):
            symbol = sp.Symbol(f"{name}_{k}")
            symbols[(name, k)] = symbol
            table.append((function.diff(e.s, k) if k else function, symbol))
    T = sp.solve(E_v, e.tension_f)[0]

    def replaced(expr):
        for old, new in table:
            expr = expr.subs(old, new)
        return expr

    T_jets = replaced(T)
    # T' along the curve: shift every jet by one order
    T_prime = sum(sp.diff(T_jets, symbol) * symbols[(name, k + 1)] for (name, k), symbol in symbols.items()
                  if k < 5 and T_jets.has(symbol))
    return replaced(E_w), T_jets, T_prime, symbols


def _residuals_at_random_states(energy_parameters=None, points: int = 8):
    E_w, T, T_prime, symbols = _generic_residuals()
    order = max(k for (_, k), symbol in symbols.items() if E_w.has(symbol) or T_prime.has(symbol))
    jets, names = _jets(order, energy_parameters)
    used = [symbols[name] for name in names]
    evaluate = sp.lambdify(used, [E_w, T, T_prime], "math")
    rng = np.random.default_rng(SEED)
    out = []
    for _ in range(points):
        x = np.array([rng.uniform(1.2, 2.0), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5), rng.uniform(-1, 1),
                      rng.uniform(-1, 1), *rng.uniform(-0.2, 0.2, 3)])
        p = np.array([*rng.uniform(0.5, 2.0, 4), rng.uniform(0.1, 1.0), rng.uniform(-2, 2), *rng.uniform(-0.2, 0.2, 2)])
        g = np.array([rng.uniform(0.2, 0.9), rng.uniform(-0.9, -0.2), 0, 0, 0, 0])
        values = np.array(jets(x, p, g)).ravel()
        ew, tension, tension_rate = evaluate(*values)
        scale = max(1.0, abs(tension))
        out.append((abs(ew) / scale, abs(tension_rate) / scale))
    return np.array(out)


def test_euler_lagrange_equations_hold_along_the_first_order_system():
    """E_w = 0 and T' = 0 along the derived flow through seeded random states (unequal stiffnesses, rest
    curvatures, any crease spring): the first-order system is the Euler-Lagrange system of the energy."""
    residuals = _residuals_at_random_states()
    assert np.all(residuals < 1e-9), residuals


def test_euler_lagrange_check_fails_for_an_energy_that_does_not_match():
    """The same check with the crease spring's energy doubled (K -> 2K in W only) fails by orders of magnitude."""
    def doubled_spring(p):
        return ca.vertcat(p[:4], 2 * p[4], p[5:])

    residuals = _residuals_at_random_states(doubled_spring, points=4)
    assert np.all(residuals.max(axis=1) > 1e-4), residuals


@pytest.mark.parametrize("name", ["bistrip_energy_density"])
def test_generated_energy_is_exported(name):
    assert name in generated_energy.SIGNATURES
