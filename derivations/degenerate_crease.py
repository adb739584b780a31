"""Kinematics of the degenerate origami on any reference curve: varying geodesic curvature κg(s) (Sec. 2.4, 3.1).

The two reference strips of the degenerate origami are a planar curve of geodesic curvature κg(s) > 0
(the left strip's interface) and its mirror image (κg_R = −κg, κg_R' = −κg'). The paper treats two
circular arcs (κg constant); here κg varies. Derivation chain (checked in
tests/test_degenerate_crease_derivation.py):

1. ``flank_fields``: t± = cot β± and κn± of each flank from the geometry derivation (eq:beta, eq:normal)
   with α = arccos(κg/κ) differentiated along the crease with κg' ≠ 0 (``geometry.alpha_prime_of``);
   ``mode_table`` re-identifies the overlaid and the symmetric mode with κg' ≠ 0: the branches are the
   ones of constant κg (``mechanics.degenerate_mode_table``).
2. ``regular_form``: with κ² = κg² + κn², α = atan2(κn, κg) and α' = (κg κn' − κn κg')/κ²; the left
   flank's t = (α' − τ)/κn gives the torsion τ = (κg κn' − κn κg')/κ² − t κn (overlaid mode) and, at
   τ = 0, the planarity condition t κn = (κg κn' − κn κg')/κ² (symmetric mode). The κg' terms are new.
3. ``sadowsky_density_check``: both modes' Sadowsky energy Σ± ½ D ω (1 + t±²)² κn±² is D ω (1 + t²)² κn²
   in these unknowns, also with κg' ≠ 0.
4. ``developability_check``: the generator with cot β = t in the flank's tangent plane (normal
   cos α b + σ sin α n) satisfies the general developability condition (eq:developability) with this
   torsion, identically in s — an independent check of step 2.
5. ``printed_generator_field_difference``: the printed t (Section 3.1) lacks −κg'/κ² (ERRATA Mechanics 6).
"""
from __future__ import annotations

import functools
import random

import sympy as sp

from . import geometry, mechanics
from ._base import Domain, SymbolicFunction

# ---------------------------------------------------------------- named symbols
geodesic_curvature = sp.Symbol("geodesic_curvature", positive=True)  # κg(s) > 0 of the left reference curve
geodesic_curvature_derivative = sp.Symbol("geodesic_curvature_derivative", real=True)  # κg'(s)
curvature = mechanics.curvature
curvature_derivative = mechanics.curvature_derivative
torsion = mechanics.torsion
normal_curvature = mechanics.normal_curvature  # signed κn of the left flank
normal_curvature_positive = mechanics.normal_curvature_positive
normal_curvature_derivative = mechanics.normal_curvature_derivative
generator_cot_beta = mechanics.generator_cot_beta
bending_stiffness = mechanics.bending_stiffness
panel_width = mechanics.panel_width
arclength = mechanics.arclength

MODES = mechanics.MODES
LEFT_BRANCH = mechanics.LEFT_BRANCH


# ---------------------------------------------------------------- step 1: the two flanks, κg varying
def flank_fields(branch, side, kappa=curvature, kappa_prime=curvature_derivative, tau=torsion,
                 kg=geodesic_curvature, kg_prime=geodesic_curvature_derivative):
    """(t, κn, generator) of one flank, κg_L = κg(s), κg_R = −κg(s) (eq:alpha, eq:beta, eq:normal, eq:l1l2l3)."""
    sigma, delta = branch
    sign = 1 if side == "left" else -1
    a = geometry.alpha_of(kappa, sign * kg)
    a_prime = geometry.alpha_prime_of(kappa, kappa_prime, sign * kg, sign * kg_prime)
    return {"t": geometry.generator_cot_beta(kappa, tau, a, a_prime, sigma, delta),
            "normal_curvature": geometry.normal_curvature(kappa, a, sigma),
            "generator": sp.Matrix(geometry.generator_coefficients(kappa, tau, a, a_prime, sigma, delta))}


def _seeded_points(count=4, seed=17):
    """Rational points with κ > κg > 0 and κg' ≠ 0 (exact zero tests by 30-digit evaluation)."""
    rng = random.Random(seed)
    points = []
    for _ in range(count):
        kg = sp.Rational(rng.randint(2, 9), 7)
        points.append({geodesic_curvature: kg, curvature: kg + sp.Rational(rng.randint(1, 9), 5),
                       curvature_derivative: sp.Rational(rng.randint(-9, 9), 4),
                       geodesic_curvature_derivative: sp.Rational(rng.choice([-7, -3, 2, 5, 8]), 6),
                       torsion: sp.Rational(rng.randint(-9, 9), 6)})
    return points


def _vanishes(expr, extra=None):
    for point in _seeded_points():
        values = {**point, **(extra or {})}
        if abs(sp.N(sp.sympify(expr).subs(values), 30)) > 1e-20:
            return False
    return True


@functools.cache
def mode_table():
    """{mode: branches (σL, δL, σR, δR)} with κg' ≠ 0: overlaid ⇔ g_R = g_L for any τ; symmetric ⇔ g_R is the
    mirror image of g_L at τ = 0. Equal to the constant-κg table (asserted)."""
    mirror = sp.diag(1, 1, -1)
    table = {mode: [] for mode in MODES}
    for left_branch in mechanics.LEFT_BRANCHES:
        left = flank_fields(left_branch, "left")["generator"]
        for right_branch in mechanics.RIGHT_BRANCHES:
            right = flank_fields(right_branch, "right")["generator"]
            if all(_vanishes(x) for x in right - left):
                table["overlaid"].append((*left_branch, *right_branch))
            if all(_vanishes(x, {torsion: 0}) for x in right - mirror * left):
                table["symmetric"].append((*left_branch, *right_branch))
    table = {mode: tuple(branches) for mode, branches in table.items()}
    assert table == mechanics.degenerate_mode_table(), table
    return table


# ---------------------------------------------------------------- step 2: regular unknowns
@functools.cache
def regular_form():
    """The left flank's t in (κg, κg', κn, κn', τ), the torsion it implies, the planarity residual, κ and κ'."""
    kn = normal_curvature_positive
    kg, kgp, knp = geodesic_curvature, geodesic_curvature_derivative, normal_curvature_derivative
    kappa = mechanics.curvature_of_normal_curvature(kn, kg)
    kappa_prime = (kg * kgp + kn * knp) / kappa  # (κ²)' = (κg²)' + (κn²)'
    t_left = flank_fields(LEFT_BRANCH, "left")["t"].subs(curvature_derivative, kappa_prime).subs(curvature, kappa)
    t_left = sp.simplify(t_left)
    # α = atan2(κn, κg) (κ cos α = κg, κ sin α = κn on the branch σ = +1): α' by the chain rule
    s = arclength
    kn_of_s, kg_of_s = sp.Function("kn", positive=True)(s), sp.Function("kg", positive=True)(s)
    alpha_prime = sp.diff(sp.atan2(kn_of_s, kg_of_s), s).subs(
        {sp.Derivative(kn_of_s, s): knp, sp.Derivative(kg_of_s, s): kgp}).subs({kn_of_s: kn, kg_of_s: kg})
    assert sp.simplify(alpha_prime - (kg * knp - kn * kgp) / (kg**2 + kn**2)) == 0
    assert sp.simplify(t_left - (alpha_prime - torsion) / kn) == 0  # t = (α' − τ)/κn
    # continue analytically to signed κn (κn < 0: the mirror branch σ → −σ of the left flank)
    t_signed = t_left.subs(kn, normal_curvature)
    solved = sp.solve(sp.Eq(generator_cot_beta, t_signed), torsion)
    assert len(solved) == 1, solved
    torsion_value = sp.simplify(solved[0])
    residual = sp.collect(sp.expand(sp.cancel(generator_cot_beta * normal_curvature
                                              - sp.cancel(sp.expand(normal_curvature * t_signed)))), torsion)
    kappa_signed = mechanics.curvature_of_normal_curvature(normal_curvature, kg)
    # the readable forms emitted: τ = (κg κn' − κn κg')/κ² − t κn, residual t κn − ((κg κn' − κn κg')/κ² − τ)
    rate = (kg * knp - normal_curvature * kgp) / kappa_signed**2
    readable_torsion = rate - generator_cot_beta * normal_curvature
    readable_residual = generator_cot_beta * normal_curvature - (rate - torsion)
    assert sp.simplify(torsion_value - readable_torsion) == 0 and sp.simplify(residual - readable_residual) == 0
    return {"t": t_signed, "torsion": readable_torsion, "planarity_residual": readable_residual.subs(torsion, 0),
            "residual": readable_residual, "curvature": kappa_signed,
            "curvature_derivative": sp.simplify(kappa_prime.subs(kn, normal_curvature))}


# ---------------------------------------------------------------- step 3: the energy of both modes
@functools.cache
def sadowsky_density_check():
    """ε − D ω (1 + t²)² κn² of each mode in the regular unknowns (zero), κg' ≠ 0 (Section 3.1)."""
    regular = regular_form()
    kn, knp, kg, kgp = normal_curvature_positive, normal_curvature_derivative, geodesic_curvature, \
        geodesic_curvature_derivative
    kappa = mechanics.curvature_of_normal_curvature(kn, kg)
    kappa_prime = (kg * kgp + kn * knp) / kappa
    target = bending_stiffness * panel_width * (1 + generator_cot_beta**2) ** 2 * kn**2
    out = {}
    for mode, branches in mode_table().items():
        (branch,) = [b for b in branches if b[:2] == LEFT_BRANCH]
        density = 0
        for side_branch, side in ((branch[:2], "left"), (branch[2:], "right")):
            fields = flank_fields(side_branch, side)
            density += sp.Rational(1, 2) * bending_stiffness * panel_width * (1 + fields["t"] ** 2) ** 2 \
                * fields["normal_curvature"] ** 2
        density = density.subs({curvature_derivative: kappa_prime}).subs(curvature, kappa)
        if mode == "overlaid":  # τ eliminated: t is the unknown
            density = density.subs(torsion, regular["torsion"].subs(normal_curvature, kn))
            out[mode] = density - target
        else:  # τ = 0: t is κn's planarity value
            planar_t = sp.solve(regular["planarity_residual"].subs(normal_curvature, kn), generator_cot_beta)[0]
            out[mode] = (density.subs(torsion, 0) - target).subs(generator_cot_beta, planar_t)
    return out


# ---------------------------------------------------------------- step 4: developability, independently
@functools.cache
def developability_check():
    """eq:developability for g = t·t + (N × t) in the flank's tangent plane, N = cos α b + σ sin α n (σ = +1),
    cos α = κg/κ, sin α = κn/κ, with the regular torsion: identically zero along the crease."""
    condition, (s, kappa_of_s, tau_of_s, ls) = geometry.developability_condition()
    kg, kn, t = (sp.Function(name, real=True)(s) for name in ("kappa_g", "kappa_n", "t"))
    kappa = sp.sqrt(kg**2 + kn**2)
    alpha = sp.Symbol("alpha_value", real=True)
    normal = sp.Matrix(geometry.surface_normal_coefficients(alpha, 1))
    in_plane = geometry.cross(normal, geometry.TANGENT)  # N × t ⊥ t, in the tangent plane
    generator = geometry.TANGENT * t + in_plane  # cot β = t (|N × t| = 1)
    generator = generator.subs({sp.cos(alpha): kg / kappa, sp.sin(alpha): kn / kappa})
    torsion_value = regular_form()["torsion"].subs(
        {normal_curvature: kn, normal_curvature_derivative: sp.diff(kn, s), geodesic_curvature: kg,
         geodesic_curvature_derivative: sp.diff(kg, s), generator_cot_beta: t})
    value = condition.subs({ls[0]: generator[0], ls[1]: generator[1], ls[2]: generator[2]})
    value = value.subs({kappa_of_s: kappa, tau_of_s: torsion_value}).doit()
    return sp.simplify(value)


# ---------------------------------------------------------------- step 5: the printed definition of t
def printed_generator_field_difference():
    """Derived t − printed t = −κg'/κ², printed t = κn' κg/(κ² κn) − τ/κn (Section 3.1), κn, κn' independent."""
    kn, knp, kg = normal_curvature, normal_curvature_derivative, geodesic_curvature
    kappa = mechanics.curvature_of_normal_curvature(kn, kg)
    printed = knp * kg / (kappa**2 * kn) - torsion / kn
    return sp.simplify(regular_form()["t"] - printed)


# ---------------------------------------------------------------- emitted functions
#: where the kinematics make sense: κg > 0 (no inflection) and any κg', κn, κn', t, τ
DOMAIN = Domain(ranges={geodesic_curvature: (0.05, 3.0)})


def functions() -> list[SymbolicFunction]:
    """The kinematics of the degenerate crease on a reference curve of varying κg, for the buckling NLP."""
    regular = regular_form()
    inputs = (("geodesic_curvature", geodesic_curvature),
              ("geodesic_curvature_derivative", geodesic_curvature_derivative),
              ("normal_curvature", normal_curvature), ("normal_curvature_derivative", normal_curvature_derivative))
    return [
        SymbolicFunction(
            name="crease_curvature_torsion",
            inputs=inputs + (("generator_cot_beta", generator_cot_beta),),
            outputs=(("curvature", regular["curvature"]), ("curvature_derivative", regular["curvature_derivative"]),
                     ("torsion", regular["torsion"])),
            doc="κ = sqrt(κg² + κn²), κ' and the torsion τ = (κg κn' − κn κg')/κ² − t κn tied to the generator field "
                "of the left flank, κg varying (eq:alpha, eq:beta).",
            domain=DOMAIN,
        ),
        SymbolicFunction(
            name="generator_field_residual",
            inputs=inputs + (("torsion", torsion), ("generator_cot_beta", generator_cot_beta)),
            outputs=(("residual", regular["residual"]),),
            doc="t κn − ((κg κn' − κn κg')/κ² − τ): zero on the left flank's generator field; at τ = 0 the "
                "symmetric mode's planarity condition (eq:beta, κg varying).",
            domain=DOMAIN,
        ),
    ]
