"""Bistrip energy: the two rods' bending and twisting plus the crease spring, as a curve functional (Appendix B).

The bistrip's configuration is its crease r(s): the strips' material frames follow from the Frenet
frame by the rotations alpha_i = arccos(kappa_gi/kappa) (eq:framerela), so the stored energy per
unit length is a function of the crease's curvature, its derivative and its torsion alone,

    W(kappa, kappa', tau) = sum_i [ 1/2 E_i I_i1 (omega_i1 - omega_i0)^2 + 1/2 G_i J_i omega_i3^2 ]
                            + 1/2 K (alpha_1 - alpha_2 - theta_0)^2

with the strains of eq:strainrela (omega_i1 = kappa sin alpha_i, omega_i3 = tau + alpha_i') and the
linear constitutive law eq:localmoment (omega_i2 = kappa_gi is a constraint, so m_i2 stores no
energy); the crease term is the rotational spring whose couple ``derivations.bistrip.crease_couple``
uses. Derivation steps (checked in tests/test_bistrip_energy.py):

1. ``energy_density``: W in the bistrip state's symbols.
2. ``hypermoment``: H = dW/dkappa', the conjugate of kappa at an end; a free fold angle at a pinned
   end makes it vanish (the strips' twisting moments vanish separately, not only their sum M3).
2b. ``regular_energy_density``: the same W in the regular state y = (theta, theta', tau, ...) of
   ``derivations.bistrip_regular`` (kappa sin(alpha_i) = kappa_ni, alpha_i' and alpha1 - alpha2 = theta from its
   kinematics): finite and smooth through a flat crossing, either sign of kappa_ni; equal to step 1 wherever
   alpha_i in (0, pi) (tests/test_bistrip_energy.py). The stability check's energy (symfold.bistrip.stability).
3. ``curve_first_variation`` / ``euler_lagrange``: the first variation of int W ds over space
   curves r + eps V, V = u t + v n + w b, with the arclength kept by a multiplier field T (the
   tension), and its Euler-Lagrange equations E_u = E_v = E_w = 0 for a generic density
   W(kappa, kappa', tau) -- the variational statement that the first-order system of
   ``derivations.bistrip`` must satisfy (tests evaluate them along its solutions).
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import bistrip as b
from . import bistrip_regular as r
from ._base import SymbolicFunction


# --- 1. the energy density -------------------------------------------------------------------
@cache
def energy_density_in_alpha():
    """W in the frame-angle symbols alpha_i, alpha_i' (eq:strainrela, eq:localmoment, the crease spring)."""
    total = sp.Integer(0)
    for angle, alpha, bending, twisting, rest in ((b._a1, b.alpha1, b.EI1, b.GJ1, b.omega10),
                                                   (b._a2, b.alpha2, b.EI2, b.GJ2, b.omega20)):
        omega1, omega2, omega3 = (b._to_symbols(w) for w in b.strain_components(angle))
        assert sp.simplify(omega2 - b.curvature * sp.cos(alpha)) == 0  # the constrained strain: no energy
        total += bending * (omega1 - rest) ** 2 / 2 + twisting * omega3 ** 2 / 2
    spring = sp.Symbol("phi")
    crease = b.K / 2 * (spring - b.theta0) ** 2
    # the spring's couple on strip 1 is the one the balance laws use (derivations.bistrip.crease_couple)
    assert sp.simplify(-sp.diff(crease, spring).subs(spring, b.alpha1 - b.alpha2) - b.crease_couple()) == 0
    return total + crease.subs(spring, b.alpha1 - b.alpha2)


@cache
def energy_density():
    """W(kappa, kappa', tau) as a function of the bistrip state (alpha_i eliminated by eq:framerela)."""
    return b._eliminate_alpha(energy_density_in_alpha())


# --- 2. the conjugate of kappa at an end -----------------------------------------------------
@cache
def hypermoment():
    """H = dW/dkappa' (the twisting moments m_i3 = G_i J_i omega_i3 weighted by d alpha_i/d kappa)."""
    return sp.diff(energy_density(), b.curvature_prime)


def hypermoment_from_twisting_moments():
    """The same H from the rods' twisting moments: sum_i m_i3 d(alpha_i')/d kappa' (a check of step 2)."""
    sub = b.alpha_substitution()
    total = sp.Integer(0)
    for alpha_p, twisting in ((b.alpha1p, b.GJ1), (b.alpha2p, b.GJ2)):
        rate = sub[alpha_p]
        total += twisting * (b.torsion + rate) * sp.diff(rate, b.curvature_prime)
    return total


# --- 2b. the energy density in the regular state ---------------------------------------------
@cache
def regular_energy_density():
    """W(theta, theta', tau): step 1's W_alpha with the strains of the regular kinematics substituted.

    kappa sin(alpha_i) -> kappa_ni (signed, from the fold angle and kappa_gi), alpha_i' -> its regular form
    (rational in theta, theta', kappa_gi, kappa_gi'), alpha1 -> theta + alpha2 (the crease term); no arccos.
    """
    k = r.kinematics()
    (n1, n2), (rate1, rate2) = k["normal_curvature"], k["alpha_derivative"]
    density = energy_density_in_alpha()
    density = density.subs({b.curvature * sp.sin(b.alpha1): n1, b.curvature * sp.sin(b.alpha2): n2})
    density = density.subs({b.alpha1p: rate1, b.alpha2p: rate2}, simultaneous=True)
    density = density.subs(b.alpha1, r.fold_angle + b.alpha2)
    assert not density.has(b.alpha1, b.alpha2, b.curvature)  # only the regular state's symbols remain
    return density


# --- 3. the first variation of a curve functional ---------------------------------------------
s = b.s
kappa_f, tau_f = sp.Function("kappa", positive=True)(s), sp.Function("tau", real=True)(s)
u_f, v_f, w_f = (sp.Function(name, real=True)(s) for name in ("u", "v", "w"))
#: the density and its partial derivatives evaluated along the curve (generic, as functions of s)
W_f, Wk_f, Wkp_f, Wt_f = (sp.Function(name)(s) for name in ("W", "W_kappa", "W_kappa_p", "W_tau"))
tension_f = sp.Function("T")(s)
eps = sp.Symbol("epsilon")


def frenet_derivative(components):
    """d/ds of X = X_t t + X_n n + X_b b in Frenet components (t' = kappa n, n' = -kappa t + tau b, b' = -tau n)."""
    Xt, Xn, Xb = components
    return sp.Matrix([Xt.diff(s) - kappa_f * Xn, Xn.diff(s) + kappa_f * Xt - tau_f * Xb, Xb.diff(s) + tau_f * Xn])


@cache
def curve_variations():
    """First variations of the speed, curvature and torsion of r + eps V (V = u t + v n + w b), in Frenet components.

    For r_eps: speed sigma = |r'|, kappa = |r' x r''| / sigma^3, tau = (r' x r'') . r''' / |r' x r''|^2.
    """
    V = sp.Matrix([u_f, v_f, w_f])
    V1 = frenet_derivative(V)
    V2 = frenet_derivative(V1)
    V3 = frenet_derivative(V2)
    r1 = sp.Matrix([1, 0, 0]) + eps * V1
    r2 = frenet_derivative(sp.Matrix([1, 0, 0])) + eps * V2
    r3 = frenet_derivative(frenet_derivative(sp.Matrix([1, 0, 0]))) + eps * V3
    cross = r1.cross(r2)
    speed = sp.sqrt(r1.dot(r1))
    curvature = sp.sqrt(cross.dot(cross)) / speed ** 3
    torsion = cross.dot(r3) / cross.dot(cross)

    def first(expr):
        return sp.simplify(sp.diff(expr, eps).subs(eps, 0))

    variations = {"speed": first(speed), "curvature": first(curvature), "torsion": first(torsion)}
    # at eps = 0 the formulas return the curve's own kappa and tau (kappa > 0)
    assert sp.simplify(curvature.subs(eps, 0) - kappa_f) == 0
    assert sp.simplify(torsion.subs(eps, 0) - tau_f) == 0
    return variations


def _euler_operator(expr, field):
    """sum_k (-d/ds)^k d expr / d field^(k): the Euler-Lagrange coefficient of a density linear in a field."""
    expr = sp.expand(expr)
    order = 0
    while expr.has(field.diff(s, order + 1)):
        order += 1
    out = sp.Integer(0)
    derivatives = [field.diff(s, k) for k in range(order + 1)]
    symbols = sp.symbols(f"d0:{order + 1}")
    replaced = expr.subs({derivatives[k]: symbols[k] for k in reversed(range(order + 1))})
    for k in range(order + 1):
        coefficient = sp.diff(replaced, symbols[k]).subs({symbols[j]: derivatives[j] for j in range(order + 1)})
        out += (-1) ** k * coefficient.diff(s, k)
    return sp.expand(out)


@cache
def curve_first_variation():
    """The integrand of delta int [W + T (sigma - 1)] ds, linear in u, v, w (generic W, inextensibility by T).

    delta(kappa') = (delta kappa)' - kappa' delta sigma (the derivative is taken along the varied curve's
    own arclength, d/ds_eps = sigma^-1 d/ds).
    """
    var = curve_variations()
    delta_kappa_prime = var["curvature"].diff(s) - kappa_f.diff(s) * var["speed"]
    return (Wk_f * var["curvature"] + Wkp_f * delta_kappa_prime + Wt_f * var["torsion"]
            + (W_f + tension_f) * var["speed"])


@cache
def euler_lagrange():
    """(E_u, E_v, E_w): the Euler-Lagrange equations of int W(kappa, kappa', tau) ds over inextensible curves.

    Generic in the density: W, W_kappa, W_kappa', W_tau and the tension T appear as functions of s.
    """
    integrand = curve_first_variation()
    return tuple(_euler_operator(integrand, field) for field in (u_f, v_f, w_f))


# --- emitted functions -----------------------------------------------------------------------
ELEMENTS = {"state": b.STATE_NAMES, "parameters": b.PARAMETER_NAMES, "geodesic": b.GEODESIC_NAMES}


def functions():
    """The energy density and the end hyper-moment, emitted into generated/bistrip_energy.py."""
    return [
        SymbolicFunction(
            name="bistrip_energy_density",
            inputs=(("state", b.STATE), ("parameters", b.PARAMETERS), ("geodesic", b.GEODESIC)),
            outputs=(("energy_density", energy_density()), ("hypermoment", hypermoment())),
            doc="Stored energy per length W(kappa, kappa', tau) of the two rods and the crease spring "
                "(eq:strainrela, eq:localmoment) and H = dW/dkappa'.",
            elements=dict(ELEMENTS), domain=b.DOMAIN,
        ),
        SymbolicFunction(
            name="bistrip_regular_energy_density",
            inputs=(("regular_state", r.STATE), ("parameters", b.PARAMETERS), ("geodesic", b.GEODESIC)),
            outputs=(("energy_density", sp.Matrix([regular_energy_density()])),),
            doc="Stored energy per length W(theta, theta', tau) in the regular state (eq:strainrela, "
                "eq:localmoment, the crease spring): either sign of the normal curvatures.",
            elements={"regular_state": r.STATE_NAMES, "parameters": b.PARAMETER_NAMES,
                      "geodesic": b.GEODESIC_NAMES, "energy_density": ("energy_density",)},
            domain=r.DOMAIN,
        ),
    ]
