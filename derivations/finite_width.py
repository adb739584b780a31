"""Bending energy of flanks of finite width attached to the crease, integrated exactly across the flank (Sec. 2–3).

The Sadowsky density of derivations/mechanics.py is the narrow-strip limit. Here each flank is the developable
surface r(s, v) = γ(s) + v g(s), v ∈ [0, v_max(s)] the distance along the ruling g (eq:l1l2l3, eq:beta), cut
from the flat strip between the crease and its parallel curve at the distance W on the flank's side (the
strip width of the shell model, measured perpendicular to the crease in the flat sheet). Assumptions:
the flank is inextensible (isometric to the flat strip), its rulings are the generator field of the crease
(cot β = t, the same t as the narrow model), the far edge is the offset circle of the crease's osculating
circle (exact for arcs), and the strip's end lines are the rulings through the ends. Derivation chain
(checked in tests/test_finite_width_derivation.py):

1. ``development``: in the flat sheet the ruling through R(s) leaves along Rot(ωβ) T (eq:udomain). The
   area element is J(s, v) = det[P_s, P_v] = sin β − v (ω κg + β') (its zero is the crossing threshold ũ
   of eq:threshold, recomputed and compared with derivations/geometry.py), and the normal component
   m·P_s of P_s, m = Rot(π/2) g, equals −ω J: N is constant along a ruling, N' ⊥ N and N'·g = −N·g' = 0
   (developability), so N' ∥ m and the second fundamental form L = −N'·r_s is proportional to J. With
   L(s, 0) = κn and EG − F² = J², the one principal curvature is κ1 = κn/(sin β (sin β − v (ω κg + β'))):
   κn (1 + t²) at the crease, growing as 1/(1 − v/ũ) across the flank.
2. ``far_edge``: the ruling meets the offset circle of radius 1/κg − W about the centre of curvature at
   v_max = (sin β − sqrt(sin²β − w (2 − w)))/κg, w = W κg; sin β v_max = W (2 − w)/(1 + sqrt(Q)),
   Q = 1 − w (2 − w)(1 + t²) ≥ 0 (the ruling reaches the far edge).
3. ``flank_density``: ∫_0^v_max ½ D κ1² J dv = ½ D κn² (1 + t²) (−log(1 − a))/(ω κg + β') with
   a = v_max (ω κg + β')/sin β < 1 (the rulings do not meet inside the flank): the Wunderlich logarithm.
4. ``flank_sides``: for the four admissible branches (σ, δ) (eq:sign) ω κg of the flank is +κg: every
   flank's rulings converge towards the centre of curvature, i.e. the flank lies on the concave side, as
   the shell model's strips do; in both modes the right flank has the left flank's t (the overlaid mode's
   right branch for any τ, the symmetric mode's at τ = 0), so the two flanks carry the same energy: ε = 2 ε_flank.
5. ``narrow_limit``: ε/W → D (1 + t²)² κn² (the Sadowsky density of mechanics.regular_form at ω = W) and
   ε = ε_Sadowsky (1 + ½ W (κg (1 + 2t²) − t') + O(W²)).
"""
from __future__ import annotations

import functools
import random

import sympy as sp

from . import geometry, mechanics
from ._base import Domain, SymbolicFunction

# ---------------------------------------------------------------- named symbols
geodesic_curvature = sp.Symbol("geodesic_curvature", positive=True)  # κg > 0 of the left reference curve
normal_curvature = mechanics.normal_curvature  # signed κn of the left flank at the crease
generator_cot_beta = mechanics.generator_cot_beta  # t = cot β
generator_cot_beta_derivative = mechanics.generator_cot_beta_derivative  # t'
bending_stiffness = mechanics.bending_stiffness
strip_width = sp.Symbol("strip_width", positive=True)  # W, perpendicular to the crease in the flat sheet
ruling_distance = sp.Symbol("ruling_distance", nonnegative=True)  # v along the ruling
beta = sp.Symbol("beta", positive=True)  # β ∈ (0, π), sin β > 0
beta_prime = geometry.beta_prime
crossing_ratio = sp.Symbol("crossing_ratio", real=True)  # a = v_max/ũ
#: |a| below which −log(1 − a)/a is evaluated by its Taylor series (error a⁴/5 < 1e-16)
SERIES_BELOW = sp.Rational(1, 10000)
#: The NLP's continuation outside the admissible domain (its iterates may step there; solutions are refused there):
#: beyond a = CROSSING_GUARD, −log(1 − a) continues linearly, below Q = DISCRIMINANT_GUARD, Q continues as
#: Q0 exp((Q − Q0)/Q0); both C¹ and finite everywhere, exact inside.
CROSSING_GUARD = sp.Rational(99, 100)
DISCRIMINANT_GUARD = sp.Rational(1, 100)


def _in_cot(expr):
    """sin β, cos β, β' in t = cot β, t' (β ∈ (0, π): sin β = 1/sqrt(1 + t²), β' = −t'/(1 + t²))."""
    t, tp = generator_cot_beta, generator_cot_beta_derivative
    return sp.sympify(expr).subs({beta_prime: -tp / (1 + t**2)}).subs(
        {sp.sin(beta): 1 / sp.sqrt(1 + t**2), sp.cos(beta): t / sp.sqrt(1 + t**2)})


# ---------------------------------------------------------------- step 1: the developed flank
@functools.cache
def development(orientation=1):
    """J = det[P_s, P_v] and m·P_s of the developed ruling P = R + v Rot(ωβ) T, in (κg, β, β', v)."""
    s, v = geometry.arclength, ruling_distance
    heading = sp.Function("theta", real=True)(s)  # T = (cos θ, sin θ), θ' = κg
    b = sp.Function("beta", real=True)(s)
    x, y = sp.Function("X", real=True)(s), sp.Function("Y", real=True)(s)
    tangent = sp.Matrix([sp.cos(heading), sp.sin(heading)])
    ruling = geometry.rotation(sp.cos(b), orientation * sp.sin(b)) * tangent
    point = sp.Matrix([x, y]) + v * ruling
    along = point.diff(s).subs({sp.Derivative(x, s): sp.cos(heading), sp.Derivative(y, s): sp.sin(heading)})
    jacobian = sp.Matrix.hstack(along, ruling).det()
    across = (geometry.QUARTER_TURN * ruling).dot(along)  # m·P_s, m = Rot(π/2) g
    stations = {sp.Derivative(heading, s): geodesic_curvature, sp.Derivative(b, s): beta_prime}
    out = []
    for expr in (jacobian, across):
        expr = sp.trigsimp(sp.expand(expr.subs(stations).subs(b, beta)))
        out.append(sp.simplify(expr))
    return {"jacobian": out[0], "across": out[1]}


@functools.cache
def principal_curvature():
    """κ1(s, v) = L/(EG − F²) with L ∝ m·P_s, L(s, 0) = κn, EG − F² = J² (left flank, ω = +1)."""
    dev = development(1)
    jacobian, across = dev["jacobian"], dev["across"]
    ratio = sp.simplify(across / jacobian)
    assert ratio.free_symbols == set() or not ratio.has(ruling_distance), ratio  # L ∝ J along the ruling
    second_form = normal_curvature * across / across.subs(ruling_distance, 0)
    return sp.simplify(second_form / jacobian**2)


# ---------------------------------------------------------------- step 2: the far edge
@functools.cache
def far_edge():
    """v_max: the ruling from the crease (local frame: R = 0, T = e1, centre (0, 1/κg)) meets the circle of
    radius 1/κg − W. Returns v_max in (κg, β, W) and sin β v_max in (t, W κg)."""
    v, W, kg = ruling_distance, strip_width, geodesic_curvature
    radius = 1 / kg
    point = v * sp.Matrix([sp.cos(beta), sp.sin(beta)])
    roots = sp.solve(sp.Eq((point - sp.Matrix([0, radius])).dot(point - sp.Matrix([0, radius])), (radius - W) ** 2),
                     v)
    assert len(roots) == 2, roots
    # the nearer intersection: the one equal to W for rulings perpendicular to the crease
    probe = {beta: sp.pi / 2, W: sp.Rational(1, 5), kg: 1}
    (nearer,) = [r for r in roots if r.subs(probe) == probe[W]]
    w = W * kg
    # sin β v_max = (s² − s sqrt(s² − w(2 − w)))/κg = s w (2 − w)/(κg (s + sqrt(…))), s = sin β = 1/sqrt(1 + t²)
    discriminant = 1 - w * (2 - w) * (1 + generator_cot_beta**2)
    projected = W * (2 - w) / (1 + sp.sqrt(discriminant))  # sin β v_max, the rationalised form
    assert _agrees(_in_cot(sp.sin(beta) * nearer), projected)
    return {"v_max": sp.simplify(nearer), "projected": projected, "discriminant": discriminant}


# ---------------------------------------------------------------- step 3: the energy of one flank
@functools.cache
def flank_density():
    """∫_0^v_max ½ D κ1² J dv of the left flank, its crossing ratio a = v_max/ũ, in (κn, t, t', κg, W)."""
    v = ruling_distance
    kappa1 = principal_curvature()
    jacobian = development(1)["jacobian"]
    upper = sp.Symbol("upper", positive=True)
    integrand = sp.simplify(sp.Rational(1, 2) * bending_stiffness * kappa1**2 * jacobian)
    exact = sp.integrate(integrand, (v, 0, upper), conds="none")
    rate = geodesic_curvature + beta_prime  # ω κg + β' of the left flank
    a = upper * rate / sp.sin(beta)
    target = sp.Rational(1, 2) * bending_stiffness * normal_curvature**2 / sp.sin(beta) ** 2 \
        * (-sp.log(1 - a)) / rate
    check = {geodesic_curvature: sp.Rational(3, 4), beta_prime: sp.Rational(1, 5), beta: sp.Rational(6, 5),
             upper: sp.Rational(1, 3), normal_curvature: sp.Rational(2, 7), bending_stiffness: 1}
    assert abs(sp.N((exact - target).subs(check), 40)) < 1e-30, (exact, target)
    edge = far_edge()
    # a = sin β v_max (ωκg + β')/sin² β, written in t, t' (sin² β = 1/(1 + t²), β' (1 + t²) = −t')
    t, tp = generator_cot_beta, generator_cot_beta_derivative
    ratio = edge["projected"] * (geodesic_curvature * (1 + t**2) - tp)
    assert _agrees(_in_cot(a.subs(upper, edge["v_max"])), ratio)
    series = sum(crossing_ratio**k / (k + 1) for k in range(4))  # −log(1 − a)/a = Σ a^k/(k + 1)
    logarithm = sp.Piecewise((series, sp.Abs(crossing_ratio) < SERIES_BELOW),
                             (-sp.log(1 - crossing_ratio) / crossing_ratio, True))
    # ε_flank = ½ D κn² (1 + t²)² (sin β v_max) (−log(1 − a)/a)
    density = sp.Rational(1, 2) * bending_stiffness * normal_curvature**2 * (1 + t**2) ** 2 * edge["projected"]
    assert _agrees(_in_cot(target.subs(upper, edge["v_max"])),
                   density * (-sp.log(1 - ratio) / ratio))
    return {"density_over_logarithm": density, "logarithm": logarithm, "crossing_ratio": ratio,
            "discriminant": edge["discriminant"]}


def _agrees(left, right, points=3):
    """Equal at seeded rational points of the admissible domain (40 digits)."""
    rng = random.Random(5)
    for _ in range(points):
        values = {generator_cot_beta: sp.Rational(rng.randint(-5, 5), 11),
                  generator_cot_beta_derivative: sp.Rational(rng.randint(-5, 5), 13),
                  geodesic_curvature: sp.Rational(rng.randint(5, 15), 10),
                  strip_width: sp.Rational(rng.randint(1, 6), 20),
                  normal_curvature: sp.Rational(rng.randint(1, 9), 7), bending_stiffness: 1}
        values[beta] = sp.acot(values[generator_cot_beta])
        if abs(sp.N((left - right).subs(values), 40)) > 1e-30:
            return False
    return True


def guarded_extensions():
    """(−log(1 − a) continued beyond CROSSING_GUARD, Q continued below DISCRIMINANT_GUARD): C¹ and finite, exact
    inside; the first-order Taylor continuation of −log(1 − a) and the exponential one of Q."""
    a, q = crossing_ratio, sp.Symbol("discriminant", real=True)
    guard_a, guard_q = CROSSING_GUARD, DISCRIMINANT_GUARD
    log_term = -sp.log(1 - a)
    linear = log_term.subs(a, guard_a) + sp.diff(log_term, a).subs(a, guard_a) * (a - guard_a)
    positive = guard_q * sp.exp((q - guard_q) / guard_q)
    for inner, outer, x, at in ((log_term, linear, a, guard_a), (q, positive, q, guard_q)):
        for order in (0, 1):
            assert sp.simplify((sp.diff(inner, x, order) - sp.diff(outer, x, order)).subs(x, at)) == 0
    return (sp.Piecewise((log_term, a <= guard_a), (linear, True)), sp.Piecewise((q, q >= guard_q), (positive, True)),
            q)


@functools.cache
def energy_density():
    """ε of both flanks (D per unit length): 2 ε_flank with the crossing ratio substituted; with the NLP's
    continuation (``guarded_extensions``) outside the admissible domain."""
    flank = flank_density()
    log_guarded, q_guarded, q = guarded_extensions()
    inside = flank["logarithm"]
    logarithm = sp.Piecewise((inside.args[0][0], inside.args[0][1]), (log_guarded / crossing_ratio, True))
    t_symbol = sp.Symbol("_guarded_discriminant", positive=True)
    w = strip_width * geodesic_curvature
    projected = strip_width * (2 - w) / (1 + sp.sqrt(t_symbol))
    ratio = projected * (geodesic_curvature * (1 + generator_cot_beta**2) - generator_cot_beta_derivative)
    assert sp.simplify(ratio.subs(t_symbol, flank["discriminant"]) - flank["crossing_ratio"]) == 0
    density = 2 * sp.Rational(1, 2) * bending_stiffness * normal_curvature**2 * (1 + generator_cot_beta**2) ** 2 \
        * projected * logarithm.subs(crossing_ratio, ratio)
    return density.subs(t_symbol, q_guarded.subs(q, flank["discriminant"]))


# ---------------------------------------------------------------- step 4: which side each flank lies on
@functools.cache
def flank_sides():
    """{(side, σ, δ): ω κg_side} for the four admissible branches (eq:sign), κg_L = κg, κg_R = −κg; and
    {(σR, δR): (t_R − t_L, the same at τ = 0)} for the left branch LEFT_BRANCH (the overlaid mode's right branch
    makes the first zero, the symmetric mode's the second: derivations/mechanics.py's mode table)."""
    sides = {}
    for side, branches, kg_side in (("left", mechanics.LEFT_BRANCHES, geodesic_curvature),
                                    ("right", mechanics.RIGHT_BRANCHES, -geodesic_curvature)):
        for sigma_, delta_ in branches:
            omega = geometry.orientation_of_branch(sigma_, delta_)
            sides[(side, sigma_, delta_)] = sp.simplify(geometry.threshold_denominator(kg_side, 0, omega))
    left = mechanics.flank_fields(mechanics.LEFT_BRANCH, "left", kg=geodesic_curvature)["t"]
    differences = {}
    for branch in mechanics.RIGHT_BRANCHES:
        difference = mechanics.flank_fields(branch, "right", kg=geodesic_curvature)["t"] - left
        differences[branch] = (sp.simplify(difference), sp.simplify(difference.subs(mechanics.torsion, 0)))
    return {"sides": sides, "right_minus_left_t": differences}


# ---------------------------------------------------------------- step 5: the narrow limit
@functools.cache
def narrow_limit():
    """lim W→0 ε/W, the Sadowsky density at ω = W, and the first-order coefficient of ε/ε_Sadowsky in W."""
    flank = flank_density()
    exact = 2 * flank["density_over_logarithm"] * (-sp.log(1 - flank["crossing_ratio"])) / flank["crossing_ratio"]
    sadowsky = mechanics.regular_form()["density"].subs(mechanics.panel_width, strip_width)
    limit = sp.simplify(sp.limit(exact / strip_width, strip_width, 0))
    first = sp.simplify(sp.series(exact / sadowsky, strip_width, 0, 2).removeO().coeff(strip_width, 1))
    return {"limit": limit, "sadowsky_over_width": sp.simplify(sadowsky / strip_width), "first_order": first}


def first_order_coefficient():
    """The closed form ½ (κg (1 + 2t²) − t') of ε = ε_Sadowsky (1 + W (…) + O(W²))."""
    t, tp = generator_cot_beta, generator_cot_beta_derivative
    return sp.Rational(1, 2) * (geodesic_curvature * (1 + 2 * t**2) - tp)


# ---------------------------------------------------------------- emitted functions
def constants() -> dict:
    """Tables emitted beside the functions of generated/finite_width.py: {NAME: (value, one-line doc)}."""
    return {
        "CROSSING_GUARD": (float(CROSSING_GUARD), "Crossing ratio a beyond which the NLP's density continues "
                                                  "−log(1 − a) linearly (solutions beyond it are refused)."),
        "DISCRIMINANT_GUARD": (float(DISCRIMINANT_GUARD), "Far-edge discriminant Q below which the NLP's "
                                                          "density continues Q exponentially (solutions below it "
                                                          "are refused)."),
    }

#: where the width model is defined: rulings reach the far edge and do not meet inside the flank
DOMAIN = Domain(ranges={geodesic_curvature: (0.5, 1.5), strip_width: (0.01, 0.4),
                        generator_cot_beta: (-0.5, 0.5), generator_cot_beta_derivative: (-0.5, 0.5)})


def functions() -> list[SymbolicFunction]:
    """The finite-width energy density of both flanks and its admissibility measures, for the buckling NLP."""
    flank = flank_density()
    inputs = (("normal_curvature", normal_curvature), ("generator_cot_beta", generator_cot_beta),
              ("generator_cot_beta_derivative", generator_cot_beta_derivative),
              ("geodesic_curvature", geodesic_curvature), ("strip_width", strip_width),
              ("bending_stiffness", bending_stiffness))
    return [
        SymbolicFunction(
            name="finite_width_energy_density",
            inputs=inputs,
            outputs=(("energy_density", energy_density()),),
            doc="Bending energy per crease length of both developable flanks of width W, integrated exactly across "
                "the flank: D κn² (1 + t²)² W (2 − w)/(1 + sqrt(Q)) (−log(1 − a)/a), w = W κg (Sections 2–3).",
            domain=DOMAIN,
        ),
        SymbolicFunction(
            name="finite_width_admissibility",
            inputs=inputs[1:5],
            outputs=(("far_edge_discriminant", flank["discriminant"]), ("crossing_ratio", flank["crossing_ratio"])),
            doc="Q = 1 − w (2 − w)(1 + t²) (≥ 0: the ruling reaches the far edge) and a = v_max/ũ (< 1: the rulings "
                "do not meet inside the flank) of a flank of width W (eq:threshold).",
            domain=DOMAIN,
        ),
    ]
