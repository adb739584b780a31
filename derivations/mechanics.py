"""Mechanics of the degenerate curved-crease origami: Sadowsky energy, Euler–Lagrange equations, buckling (Section 3, Appendix A).

Derivation chain (each step is a module-level function, checked in tests/test_mechanics_derivation.py):

1. ``flank_fields``: the generator field t± = cot β± and the normal curvature κn± of each flank of the
   degenerate origami (reference strips: two mirror-image arcs, κg_L = κg, κg_R = −κg), taken from the
   geometry derivation (eq:beta, eq:normal); ``mode_branches`` identifies the overlaid mode (both flanks
   on one surface: equal generators, opposite normals) and the symmetric mode (mirror-image flanks) among
   the admissible branches (eq:sign).
2. ``sadowsky_density``: ε = Σ± ½ D ω (1 + t±²)² κn±² in the crease's κ, κ', τ for each mode.
3. ``regular_form``: with the signed normal curvature κn (κ² = κg² + κn²) the generator field of the
   left flank is t = (κg κn'/κ² − τ)/κn; taking t as an unknown and τ = κg κn'/κ² − t κn makes the
   energy density the polynomial D ω (1 + t²)² κn², regular at the flat state κn = 0.
4. ``fg``: f = ∂κ ε − (∂κ′ ε)′, g = ∂τ ε (eq:eFG).
5. ``variation``: the first variation of E = ∫ ε(κ, κ', τ) ds over inextensible variations
   δr = a t + (a'/κ) n + c b, reduced by the Euler operator to the Euler–Lagrange expressions (eq:eEL)
   and a boundary form whose vanishing at pinned ends gives the natural boundary conditions (eq:eBC).
6. ``small_deformation``: leading orders in the buckling amplitude (eq:efg_simple, eq:efg_simple2,
   eq:EL_simple), the reduced symmetric-mode equation (eq:em2_simple) and the circular crease (eq:eP2).
"""
from __future__ import annotations

import functools

import sympy as sp

from . import geometry
from ._base import SymbolicFunction

# ---------------------------------------------------------------- named symbols
arclength = sp.Symbol("arclength", real=True)
geodesic_curvature = sp.Symbol("geodesic_curvature", positive=True)  # κg of the left reference arc
curvature = sp.Symbol("curvature", positive=True)
curvature_derivative = sp.Symbol("curvature_derivative", real=True)
curvature_second_derivative = sp.Symbol("curvature_second_derivative", real=True)
torsion = sp.Symbol("torsion", real=True)
torsion_derivative = sp.Symbol("torsion_derivative", real=True)
normal_curvature = sp.Symbol("normal_curvature", real=True)  # signed κn of the left flank
normal_curvature_positive = sp.Symbol("normal_curvature_positive", positive=True)
normal_curvature_derivative = sp.Symbol("normal_curvature_derivative", real=True)
generator_cot_beta = sp.Symbol("generator_cot_beta", real=True)  # t = cot β
generator_cot_beta_derivative = sp.Symbol("generator_cot_beta_derivative", real=True)
bending_stiffness = sp.Symbol("bending_stiffness", positive=True)  # D
panel_width = sp.Symbol("panel_width", positive=True)  # ω
arc_angle = sp.Symbol("arc_angle", positive=True)  # θ = κg × reference arc length
load = sp.Symbol("load", real=True)  # P

MODES = ("overlaid", "symmetric")
LEFT_BRANCH = (1, -1)  # (σ_L, δ_L); the other admissible left branch is the mirror image (eq:sign)
RIGHT_BRANCHES = ((1, 1), (-1, -1))  # admissible (σ_R, δ_R) (eq:sign, right flank)


# ---------------------------------------------------------------- step 1: the two flanks
def _alpha_pair(kappa, kappa_prime, kg):
    a = geometry.alpha_of(kappa, kg)
    a_prime = geometry.alpha_prime_of(kappa, kappa_prime, kg, 0)
    return a, a_prime


def flank_fields(branch, side, kappa=curvature, kappa_prime=curvature_derivative, tau=torsion,
                 kg=geodesic_curvature):
    """(t, κn, generator coefficients) of one flank, κg_L = κg, κg_R = −κg (eq:beta, eq:normal, eq:l1l2l3)."""
    sigma_, delta_ = branch
    kg_side = kg if side == "left" else -kg
    a, a_prime = _alpha_pair(kappa, kappa_prime, kg_side)
    t = geometry.generator_cot_beta(kappa, tau, a, a_prime, sigma_, delta_)
    kn = geometry.normal_curvature(kappa, a, sigma_)
    ls = geometry.generator_coefficients(kappa, tau, a, a_prime, sigma_, delta_)
    normal = geometry.surface_normal_coefficients(a, sigma_)
    return {"t": sp.simplify(t), "normal_curvature": sp.simplify(kn), "generator": sp.Matrix(ls),
            "normal": sp.Matrix(normal)}


def _is_zero(expr, samples=4):
    """Exact zero test backed by seeded rational samples on κ > κg > 0."""
    expr = sp.sympify(expr)
    if sp.simplify(expr) == 0:
        return True
    import random

    rng = random.Random(11)
    for _ in range(samples):
        kg = sp.Rational(rng.randint(2, 9), 7)
        values = {geodesic_curvature: kg, curvature: kg + sp.Rational(rng.randint(1, 9), 5),
                  curvature_derivative: sp.Rational(rng.randint(-9, 9), 4),
                  torsion: sp.Rational(rng.randint(-9, 9), 6)}
        if abs(sp.N(expr.subs(values), 30)) > 1e-20:
            return False
    return True


@functools.lru_cache(maxsize=None)
def mode_branches():
    """{mode: (left branch, right branch)}: overlaid ⇔ g_R = g_L and N_R = −N_L; symmetric ⇔ g_R is the
    mirror image of g_L in the osculating plane (τ = 0) (Section 2.4)."""
    left = flank_fields(LEFT_BRANCH, "left")
    mirror = sp.diag(1, 1, -1)
    out = {}
    for branch in RIGHT_BRANCHES:
        right = flank_fields(branch, "right")
        # the right flank's normal is N_R = D_u × D_s = −(t × g)/|t × g| (eq:n0 with the right orientation)
        same_surface = all(_is_zero(x) for x in (right["generator"] - left["generator"]))
        mirrored = all(_is_zero(x.subs(torsion, 0))
                       for x in (right["generator"] - mirror * left["generator"]))
        if same_surface:
            out["overlaid"] = (LEFT_BRANCH, branch)
        if mirrored:
            out["symmetric"] = (LEFT_BRANCH, branch)
    assert set(out) == set(MODES), out
    return out


# ---------------------------------------------------------------- step 2: Sadowsky energy
@functools.lru_cache(maxsize=None)
def sadowsky_density(mode):
    """ε = Σ± ½ D ω (1 + t±²)² κn±² in (κ, κ', τ, κg) for the given mode (Section 3.1)."""
    left_branch, right_branch = mode_branches()[mode]
    total = 0
    for branch, side in ((left_branch, "left"), (right_branch, "right")):
        fields = flank_fields(branch, side)
        total += sp.Rational(1, 2) * bending_stiffness * panel_width * (1 + fields["t"] ** 2) ** 2 \
            * fields["normal_curvature"] ** 2
    return total


def printed_generator_field():
    """The paper's t = κn' κg/(κ² κn) − τ/κn with κn = sqrt(κ² − κg²), κn' = κκ'/κn (Section 3.1)."""
    kn = sp.sqrt(curvature**2 - geodesic_curvature**2)
    kn_prime = curvature * curvature_derivative / kn
    return kn_prime * geodesic_curvature / (curvature**2 * kn) - torsion / kn


# ---------------------------------------------------------------- step 3: regular unknowns
def curvature_of_normal_curvature(kn=normal_curvature, kg=geodesic_curvature):
    """κ = sqrt(κg² + κn²) from κ n·n = κn and κ n·(N×t) = κg (eq:alpha)."""
    return sp.sqrt(kg**2 + kn**2)


@functools.lru_cache(maxsize=None)
def regular_form():
    """Left-flank t in (κn, κn', τ), the torsion it implies, and ε in (κn, t) (regular unknowns)."""
    kn = normal_curvature_positive
    kappa = curvature_of_normal_curvature(kn)
    kappa_prime = kn * normal_curvature_derivative / kappa  # (κ²)' = (κn²)' at constant κg
    t_left = flank_fields(LEFT_BRANCH, "left")["t"].subs({curvature_derivative: kappa_prime}).subs(curvature, kappa)
    t_left = sp.simplify(t_left)
    # continue analytically to signed κn (κn < 0 is the mirror branch σ → −σ of the left flank)
    t_signed = t_left.subs(kn, normal_curvature)
    torsion_value = sp.solve(sp.Eq(generator_cot_beta, t_signed), torsion)
    assert len(torsion_value) == 1, torsion_value
    torsion_value = sp.simplify(torsion_value[0])
    density = bending_stiffness * panel_width * (1 + generator_cot_beta**2) ** 2 * normal_curvature**2
    residual = generator_cot_beta * normal_curvature - sp.cancel(sp.expand(normal_curvature * t_signed))
    residual = sp.collect(sp.expand(sp.cancel(residual)), torsion)  # t κn − (κg κn'/κ² − τ)
    return {"t": t_signed, "torsion": torsion_value, "density": density, "constraint": residual,
            "curvature": curvature_of_normal_curvature()}


# ---------------------------------------------------------------- kinematics for the solver
@functools.lru_cache(maxsize=None)
def frenet_kinematics():
    """(r, t, n, b)' = (t, κ n, −κ t + τ b, −τ n) for 12 Cartesian components (eq:frenet)."""
    r = sp.Matrix(sp.symbols("r0:3", real=True))
    t = sp.Matrix(sp.symbols("t0:3", real=True))
    n = sp.Matrix(sp.symbols("n0:3", real=True))
    b = sp.Matrix(sp.symbols("b0:3", real=True))
    # the frame coefficients of (t, n, b)' from the Frenet matrix, mapped to Cartesian rows
    frame = sp.Matrix.hstack(t, n, b)  # columns are the Cartesian t, n, b
    derivative = frame * geometry.frenet_matrix(curvature, torsion).T
    state = sp.Matrix.vstack(r, t, n, b)
    rhs = sp.Matrix.vstack(t, derivative[:, 0], derivative[:, 1], derivative[:, 2])
    return state, rhs


def functions() -> list[SymbolicFunction]:
    """The mechanics functions emitted into generated/mechanics.py."""
    regular = regular_form()
    state, rhs = frenet_kinematics()
    return [
        SymbolicFunction(
            name="crease_energy_density",
            inputs=(("normal_curvature", normal_curvature), ("generator_cot_beta", generator_cot_beta),
                    ("bending_stiffness", bending_stiffness), ("panel_width", panel_width)),
            outputs=(("energy_density", regular["density"]),),
            doc="Sadowsky line energy of both flanks, D ω (1 + t²)² κn², in the regular unknowns κn, t (Section 3.1).",
        ),
        SymbolicFunction(
            name="crease_curvature_torsion",
            inputs=(("geodesic_curvature", geodesic_curvature), ("normal_curvature", normal_curvature),
                    ("normal_curvature_derivative", normal_curvature_derivative),
                    ("generator_cot_beta", generator_cot_beta)),
            outputs=(("curvature", regular["curvature"]), ("torsion", regular["torsion"])),
            doc="κ = sqrt(κg² + κn²) and the torsion τ = κg κn'/κ² − t κn tied to the generator field (eq:alpha, eq:beta).",
        ),
        SymbolicFunction(
            name="generator_field_residual",
            inputs=(("geodesic_curvature", geodesic_curvature), ("normal_curvature", normal_curvature),
                    ("normal_curvature_derivative", normal_curvature_derivative),
                    ("torsion", torsion), ("generator_cot_beta", generator_cot_beta)),
            outputs=(("residual", regular["constraint"]),),
            doc="t κn − (κg κn'/κ² − τ), zero on the left flank's generator field (eq:beta, regular form).",
        ),
        SymbolicFunction(
            name="crease_frenet_rhs",
            inputs=(("state", state), ("curvature", curvature), ("torsion", torsion)),
            outputs=(("derivative", rhs),),
            doc="Arclength derivative of position and Frenet frame (r, t, n, b) (eq:frenet).",
        ),
    ]
