"""Geometry of a two-strip curved-crease origami in the Frenet frame of its crease (Section 2).

Derivation chain (every step is computed here, nothing is transcribed from the paper):

1. Frenet–Serret formulas (eq:frenet) on coefficient triples in the frame (t, n, b), t × n = b (eq:basis).
2. Developability (t × g)·g' = 0 of the ruled surface r + u g, g = l1 t + l2 n + l3 b, written in the
   frame (eq:developability).
3. The flank's unit normal at the crease, N = ω (t × g)/|t × g| with the orientation ω = +1 for the left
   flank (N_L = D_s × D_u) and ω = −1 for the right flank (N_R = D_u × D_s) (eq:n0), must equal the
   intrinsic-crease normal cos α b + σ sin α n with α = arccos(κg/κ) ∈ [0, π] (eq:alpha, eq:normal).
4. Solving 2–3 with l1² + l2² + l3² = 1 gives the generator coefficients (eq:l1l2l3); comparing with the
   printed family δ·(…) fixes δ = −ωσ: σδ < 0 on the left, σδ > 0 on the right (eq:sign).
5. β = arccos(g·t) (eq:beta), cot β = l1/sqrt(l2² + l3²), and the normal curvature κn = κ N·n.
6. In the reference plane the generator leaves R(s) along Rot(ωβ) T(s) (eq:udomain and its right
   counterpart); the envelope of neighbouring generators gives the crossing threshold
   ũ = sin β/(ωκg + β') (eq:intersection, eq:threshold), infinite when ωκg + β' ≤ 0.
"""
from __future__ import annotations

import functools

import sympy as sp

from ._base import Domain, SymbolicFunction

# ---------------------------------------------------------------- named per-station symbols
arclength = sp.Symbol("arclength", real=True)
curvature = sp.Symbol("curvature", positive=True)
curvature_derivative = sp.Symbol("curvature_derivative", real=True)
curvature_second_derivative = sp.Symbol("curvature_second_derivative", real=True)
torsion = sp.Symbol("torsion", real=True)
torsion_derivative = sp.Symbol("torsion_derivative", real=True)
geodesic_curvature = sp.Symbol("geodesic_curvature", real=True)
geodesic_curvature_derivative = sp.Symbol("geodesic_curvature_derivative", real=True)
geodesic_curvature_second_derivative = sp.Symbol("geodesic_curvature_second_derivative", real=True)
sigma = sp.Symbol("sigma", real=True)  # branch of the intrinsic-crease normal (eq:normal), ±1
delta = sp.Symbol("delta", real=True)  # branch sign of the generator (eq:l1l2l3), ±1
orientation = sp.Symbol("orientation", real=True)  # ω: +1 left flank (D_s × D_u), −1 right flank (D_u × D_s)
alpha = sp.Symbol("alpha", real=True)
alpha_prime = sp.Symbol("alpha_prime", real=True)
beta = sp.Symbol("beta", real=True)
beta_prime = sp.Symbol("beta_prime", real=True)
generator_length = sp.Symbol("generator_length", nonnegative=True)

SIGN_SYMBOLS = (sigma, delta, orientation)


def reduce_signs(expr, signs=SIGN_SYMBOLS):
    """Use ε² = 1 for the branch signs ε ∈ {±1}: ε**k → ε**(k mod 2)."""
    signs = set(signs)

    def is_sign_power(e):
        return e.is_Pow and e.base in signs and e.exp.is_Integer and not (0 <= int(e.exp) <= 1)

    return sp.sympify(expr).replace(is_sign_power, lambda e: e.base ** (int(e.exp) % 2))


# ---------------------------------------------------------------- step 1: the Frenet frame
def frenet_matrix(kappa, tau):
    """Rows are the frame coefficients of t', n', b' (eq:frenet)."""
    return sp.Matrix([[0, kappa, 0], [-kappa, 0, tau], [0, -tau, 0]])


def frame_derivative(coefficients: sp.Matrix, s, kappa, tau) -> sp.Matrix:
    """Frame coefficients of (Σ c_i e_i)' = Σ c_i' e_i + Σ c_i e_i' (eq:frenet)."""
    return coefficients.diff(s) + frenet_matrix(kappa, tau).T * coefficients


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """Cross product of frame coefficients; the frame is right-handed, b = t × n (eq:basis)."""
    return a.cross(b)


TANGENT = sp.Matrix([1, 0, 0])
NORMAL = sp.Matrix([0, 1, 0])
BINORMAL = sp.Matrix([0, 0, 1])


def _functions_of_arclength():
    s = arclength
    kappa = sp.Function("kappa", positive=True)(s)
    tau = sp.Function("tau", real=True)(s)
    l1, l2, l3 = (sp.Function(f"l{i}", real=True)(s) for i in (1, 2, 3))
    return s, kappa, tau, (l1, l2, l3)


# ---------------------------------------------------------------- step 2: developability
@functools.cache
def developability_condition():
    """(t × g)·g' in the Frenet frame, with l_i, κ, τ functions of arclength (eq:developability)."""
    s, kappa, tau, ls = _functions_of_arclength()
    g = sp.Matrix(ls)
    value = cross(TANGENT, g).dot(frame_derivative(g, s, kappa, tau))
    return sp.expand(value), (s, kappa, tau, ls)


def frenet_to_symbols(expr, s, kappa, tau, extra=()):
    """Replace κ(s), τ(s) (and given (function, symbol) pairs) by the named station symbols."""
    pairs = list(extra) + [(kappa, curvature), (tau, torsion)]
    return expr.subs(pairs)


# ---------------------------------------------------------------- steps 3–4: generator coefficients
@functools.cache
def derived_generator():
    """Solve developability + intrinsic-crease normal + unit norm for (l1, l2, l3) (eq:l1l2l3).

    Returns a dict with ``l`` (3-tuple in curvature, torsion, alpha, alpha_prime, sigma, orientation),
    ``rho`` = sqrt(l2² + l3²) = sin β and ``normal`` (frame coefficients of the flank normal).
    """
    s, kappa, tau, (l1, l2, l3) = _functions_of_arclength()
    a = sp.Function("alpha", real=True)(s)
    rho = sp.Function("rho", positive=True)(s)  # |t × g| = sqrt(l2² + l3²) > 0
    g = sp.Matrix([l1, l2, l3])
    t_cross_g = cross(TANGENT, g)
    # eq:n0 with the flank's orientation, equal to eq:normal:
    flank_normal = orientation * t_cross_g / rho
    intrinsic_normal = sp.cos(a) * BINORMAL + sigma * sp.sin(a) * NORMAL
    l2_sym, l3_sym = sp.symbols("l2_value l3_value", real=True)
    equations = (flank_normal - intrinsic_normal).subs({l2: l2_sym, l3: l3_sym})
    solution = sp.solve([equations[1], equations[2]], [l2_sym, l3_sym], dict=True)[0]
    l2_of = reduce_signs(sp.expand(solution[l2_sym]))
    l3_of = reduce_signs(sp.expand(solution[l3_sym]))
    # developability with l2, l3 expressed through ρ(s), α(s):
    condition, (s_, kappa_, tau_, (L1, L2, L3)) = developability_condition()
    condition = reduce_signs(sp.expand(condition.subs({L2: l2_of, L3: l3_of}).doit()))
    condition = sp.expand(condition.subs(sp.cos(a) ** 2, 1 - sp.sin(a) ** 2))
    l1_sym = sp.Symbol("l1_value", real=True)
    l1_solutions = sp.solve(condition.subs(L1, l1_sym), l1_sym)
    assert len(l1_solutions) == 1, l1_solutions  # developability is linear in l1
    l1_of = reduce_signs(sp.expand(l1_solutions[0]))
    # to station symbols (ρ' cancels: check it), then the unit norm fixes ρ > 0
    replacements = [(sp.Derivative(a, s), alpha_prime), (a, alpha), (kappa, curvature), (tau, torsion)]
    rho_sym = sp.Symbol("rho_value", positive=True)
    l1_of, l2_of, l3_of = (e.subs(replacements).subs(rho, rho_sym) for e in (l1_of, l2_of, l3_of))
    assert not any(expr.has(sp.Derivative) for expr in (l1_of, l2_of, l3_of))
    norm = reduce_signs(sp.expand(l1_of**2 + l2_of**2 + l3_of**2 - 1))
    norm = sp.expand(norm.subs(sp.cos(alpha) ** 2, 1 - sp.sin(alpha) ** 2))
    rho_squared = sp.Symbol("rho_squared", positive=True)
    rho_squared_value = sp.solve(norm.subs(rho_sym**2, rho_squared), rho_squared)[0]
    # ρ² = κ² sin²α / W² with W = generator_root > 0, and ρ > 0, sin α > 0 (α ∈ (0, π)): ρ = κ sin α / W
    root = sp.Symbol("generator_root_value", positive=True)
    root_value = generator_root(curvature, torsion, alpha, alpha_prime, sigma)
    candidate = curvature * sp.sin(alpha) / root
    product = reduce_signs(sp.expand(rho_squared_value * root_value**2))
    assert sp.simplify(product - (curvature * sp.sin(alpha)) ** 2) == 0
    ls = tuple(reduce_signs(sp.expand(expr.subs(rho_sym, candidate))) for expr in (l1_of, l2_of, l3_of))
    normal = intrinsic_normal.subs(replacements)
    return {"l": ls, "rho": candidate, "normal": normal, "root": root, "root_value": root_value}


def _with_root(expr):
    """Replace the positive placeholder W by sqrt((τ − σα')² + κ² sin² α)."""
    data = derived_generator()
    return expr.xreplace({data["root"]: data["root_value"]})


def generator_root(curvature_, torsion_, alpha_, alpha_prime_, sigma_):
    """W = sqrt((τ − σα')² + κ² sin² α), the common denominator of eq:l1l2l3."""
    return sp.sqrt((torsion_ - sigma_ * alpha_prime_) ** 2 + curvature_**2 * sp.sin(alpha_) ** 2)


@functools.cache
def sign_rule():
    """δ as a function of (σ, ω) from matching the derived generator to the printed family (eq:sign)."""
    data = derived_generator()
    printed_l3 = delta * curvature * sp.sin(alpha) ** 2 / data["root"]
    solutions = sp.solve(data["l"][2] - printed_l3, delta)
    assert len(solutions) == 1, solutions
    return reduce_signs(sp.expand(solutions[0]))  # −σω


@functools.cache
def _generator_in_sigma_delta():
    """Derived (l1, l2, l3) with the orientation written through the branch: ω = −σδ (W kept as a symbol)."""
    omega_of_branch = reduce_signs(sp.solve(sp.Eq(delta, sign_rule()), orientation)[0])
    ls = derived_generator()["l"]
    return tuple(reduce_signs(sp.expand(expr.subs(orientation, omega_of_branch))) for expr in ls), omega_of_branch


def orientation_of_branch(sigma_, delta_):
    """ω = −σδ: +1 for an admissible left branch, −1 for a right one (eq:sign)."""
    omega = _generator_in_sigma_delta()[1]
    return omega.xreplace({sigma: sigma_, delta: delta_})


def _substitute(expr, mapping):
    return expr.xreplace({k: sp.sympify(v) for k, v in mapping.items()})


# ---------------------------------------------------------------- public helpers (INTERFACES.md)
def generator_coefficients(curvature_, torsion_, alpha_, alpha_prime_, sigma_, delta_):
    """(l1, l2, l3) of g = l1 t + l2 n + l3 b for an admissible branch (σ, δ) (eq:l1l2l3, derived)."""
    ls, _ = _generator_in_sigma_delta()
    mapping = {curvature: curvature_, torsion: torsion_, alpha: alpha_, alpha_prime: alpha_prime_,
               sigma: sigma_, delta: delta_}
    return tuple(_substitute(_with_root(expr), mapping) for expr in ls)


@functools.cache
def _cot_beta():
    ls, omega = _generator_in_sigma_delta()
    rho = derived_generator()["rho"].xreplace({orientation: omega})
    return reduce_signs(sp.expand(sp.cancel(ls[0] / rho)))


def generator_cot_beta(curvature_, torsion_, alpha_, alpha_prime_, sigma_, delta_):
    """cot β = l1/sqrt(l2² + l3²) (eq:beta), derived: δ(τ − σα')/(κ sin α)."""
    mapping = {curvature: curvature_, torsion: torsion_, alpha: alpha_, alpha_prime: alpha_prime_,
               sigma: sigma_, delta: delta_}
    return _substitute(_cot_beta(), mapping)


@functools.cache
def _beta_expression():
    """β = arccos(l1) written as atan2(sin β, cos β) with sin β = sqrt(l2² + l3²) ≥ 0 (eq:beta)."""
    ls, omega = _generator_in_sigma_delta()
    data = derived_generator()
    rho = data["rho"].xreplace({orientation: omega})
    # scale both arguments by W > 0 (atan2 is invariant): well conditioned near β = 0, π
    return sp.atan2(sp.expand(rho * data["root"]), reduce_signs(sp.expand(ls[0] * data["root"])))


def generator_angle(curvature_, torsion_, alpha_, alpha_prime_, sigma_, delta_):
    """β = arccos(g·t) ∈ [0, π] (eq:beta)."""
    mapping = {curvature: curvature_, torsion: torsion_, alpha: alpha_, alpha_prime: alpha_prime_,
               sigma: sigma_, delta: delta_}
    return _substitute(_beta_expression(), mapping)


@functools.cache
def _normal_curvature():
    normal = derived_generator()["normal"]
    return sp.simplify(curvature * normal.dot(NORMAL))


def normal_curvature(curvature_, alpha_, sigma_):
    """κn = κ N·n = σ κ sin α, the signed normal curvature of the crease on the flank (eq:normal)."""
    return _substitute(_normal_curvature(), {curvature: curvature_, alpha: alpha_, sigma: sigma_})


def surface_normal_coefficients(alpha_, sigma_):
    """Frame coefficients (on t, n, b) of the flank normal at the crease, cos α b + σ sin α n (eq:normal)."""
    normal = derived_generator()["normal"]
    return tuple(_substitute(c, {alpha: alpha_, sigma: sigma_}) for c in normal)


def geodesic_curvature_on_flank(curvature_, alpha_, sigma_):
    """κg = N·(t × r'') = κ N·b of the crease on the flank (eq:alpha), from the derived normal."""
    normal = sp.Matrix(surface_normal_coefficients(alpha_, sigma_))
    return sp.simplify(normal.dot(cross(TANGENT, curvature_ * NORMAL)))


def alpha_of(curvature_, geodesic_curvature_):
    """α = arccos(κg/κ) ∈ [0, π], the angle between the flank normal and b (eq:alpha)."""
    return sp.acos(geodesic_curvature_ / curvature_)


def alpha_prime_of(curvature_, curvature_prime_, geodesic_curvature_, geodesic_curvature_prime_):
    """α' = d/ds arccos(κg/κ) (eq:alpha), differentiated symbolically."""
    expr = _alpha_derivatives()[0]
    mapping = {curvature: curvature_, curvature_derivative: curvature_prime_,
               geodesic_curvature: geodesic_curvature_, geodesic_curvature_derivative: geodesic_curvature_prime_}
    return _substitute(expr, mapping)


def _station_functions():
    s = arclength
    kappa = sp.Function("kappa", positive=True)(s)
    tau = sp.Function("tau", real=True)(s)
    kappa_g = sp.Function("kappa_g", real=True)(s)
    replacements = [
        (sp.Derivative(kappa, (s, 2)), curvature_second_derivative),
        (sp.Derivative(kappa_g, (s, 2)), geodesic_curvature_second_derivative),
        (sp.Derivative(kappa, s), curvature_derivative),
        (sp.Derivative(kappa_g, s), geodesic_curvature_derivative),
        (sp.Derivative(tau, s), torsion_derivative),
        (kappa, curvature), (kappa_g, geodesic_curvature), (tau, torsion),
    ]
    return s, kappa, tau, kappa_g, replacements


@functools.cache
def _alpha_derivatives():
    """(α', α'') in station symbols, by differentiating α(s) = arccos(κg(s)/κ(s))."""
    s, kappa, tau, kappa_g, replacements = _station_functions()
    a = sp.acos(kappa_g / kappa)
    first = sp.diff(a, s)
    second = sp.diff(first, s)
    return sp.simplify(first.subs(replacements)), second.subs(replacements)


@functools.cache
def _beta_prime():
    """β' = d/ds β(s) with β from eq:beta along the crease, in station symbols."""
    s, kappa, tau, kappa_g, replacements = _station_functions()
    a = sp.acos(kappa_g / kappa)
    beta_of_s = _beta_expression().xreplace({alpha: a, alpha_prime: sp.Symbol("_alpha_prime_placeholder")})
    beta_of_s = beta_of_s.xreplace({sp.Symbol("_alpha_prime_placeholder"): sp.diff(a, s),
                                    curvature: kappa, torsion: tau})
    derivative = sp.diff(beta_of_s, s)
    return derivative.subs(replacements)


# ---------------------------------------------------------------- step 6: the admissible domain
def rotation(angle_cos, angle_sin):
    """The 2D rotation R(·) = cos(·)(e1⊗e1 + e2⊗e2) + sin(·)(−e1⊗e2 + e2⊗e1) (eq:udomain)."""
    return sp.Matrix([[angle_cos, -angle_sin], [angle_sin, angle_cos]])


QUARTER_TURN = sp.Matrix([[0, -1], [1, 0]])  # Q = −e1⊗e2 + e2⊗e1, R' = Q R


@functools.cache
def derived_threshold():
    """Envelope of the flat generators R(s) + u Rot(ωβ(s)) T(s): u = ũ (eq:intersection, eq:threshold).

    Returns ũ in (geodesic_curvature, beta, beta_prime, orientation).
    """
    s = arclength
    heading = sp.Function("theta", real=True)(s)  # T = (cos θ, sin θ); κg = N̂·(R'×R'') = θ'
    b = sp.Function("beta", real=True)(s)
    x, y = sp.Function("X", real=True)(s), sp.Function("Y", real=True)(s)
    u = sp.Symbol("u", real=True)
    tangent = sp.Matrix([sp.cos(heading), sp.sin(heading)])
    reference = sp.Matrix([x, y])
    # rotation by ωβ for ω = ±1: cos(ωβ) = cos β, sin(ωβ) = ω sin β
    direction = rotation(sp.cos(b), orientation * sp.sin(b)) * tangent
    point = reference + u * direction
    derivative_s = point.diff(s).subs({sp.Derivative(x, s): sp.cos(heading), sp.Derivative(y, s): sp.sin(heading)})
    # neighbouring generators meet where P_s ∥ P_u (the inner product with Rot(ωβ)T^⊥ vanishes)
    envelope = sp.Matrix.hstack(derivative_s, direction).det()
    root = sp.solve(envelope, u)
    assert len(root) == 1, root
    value = root[0].subs({sp.Derivative(heading, s): geodesic_curvature, sp.Derivative(b, s): beta_prime})
    value = value.subs(b, beta)
    value = reduce_signs(sp.simplify(reduce_signs(sp.expand(sp.trigsimp(value)))))
    # ω(κg + ωβ')⁻¹ = (ωκg + β')⁻¹ for ω = ±1
    candidate = sp.sin(beta) / (orientation * geodesic_curvature + beta_prime)
    for omega in (1, -1):
        assert sp.simplify((value - candidate).subs(orientation, omega)) == 0
    return candidate


def threshold_denominator(geodesic_curvature_, beta_prime_, orientation_):
    """ωκg + β': generators cross inside the strip only where it is positive (eq:threshold)."""
    return orientation_ * geodesic_curvature_ + beta_prime_


def crossing_threshold(geodesic_curvature_, beta_, beta_prime_, orientation_):
    """ũ = sin β/(ωκg + β') where ωκg + β' > 0, else +∞ (eq:threshold; ω = +1 left, −1 right)."""
    raw = _substitute(derived_threshold(), {geodesic_curvature: geodesic_curvature_, beta: beta_,
                                            beta_prime: beta_prime_, orientation: orientation_})
    denominator = threshold_denominator(geodesic_curvature_, beta_prime_, orientation_)
    return sp.Piecewise((raw, denominator > 0), (sp.oo, True))


# ---------------------------------------------------------------- per-station expressions for codegen
@functools.cache
def station_expressions():
    """Everything fold.py needs at one station, in the named station symbols (eq:alpha … eq:threshold)."""
    a = alpha_of(curvature, geodesic_curvature)
    a_prime = _alpha_derivatives()[0]
    mapping = {alpha: a, alpha_prime: a_prime}
    ls = generator_coefficients(curvature, torsion, alpha, alpha_prime, sigma, delta)
    values = {
        "alpha": a,
        "alpha_prime": a_prime,
        "l1": _substitute(ls[0], mapping),
        "l2": _substitute(ls[1], mapping),
        "l3": _substitute(ls[2], mapping),
        "beta": _substitute(generator_angle(curvature, torsion, alpha, alpha_prime, sigma, delta), mapping),
        "cot_beta": _substitute(generator_cot_beta(curvature, torsion, alpha, alpha_prime, sigma, delta), mapping),
        "normal_curvature": _substitute(normal_curvature(curvature, alpha, sigma), mapping),
    }
    omega = orientation_of_branch(sigma, delta)
    b_prime = _beta_prime()
    values["beta_prime"] = b_prime
    values["threshold_denominator"] = threshold_denominator(geodesic_curvature, b_prime, omega)
    values["crossing_threshold"] = crossing_threshold(geodesic_curvature, values["beta"], b_prime, omega)
    return values


GENERATOR_INPUTS = (
    ("curvature", curvature), ("curvature_derivative", curvature_derivative), ("torsion", torsion),
    ("geodesic_curvature", geodesic_curvature), ("geodesic_curvature_derivative", geodesic_curvature_derivative),
    ("sigma", sigma), ("delta", delta),
)
STATION_INPUTS = (
    ("curvature", curvature), ("curvature_derivative", curvature_derivative),
    ("curvature_second_derivative", curvature_second_derivative),
    ("torsion", torsion), ("torsion_derivative", torsion_derivative),
    ("geodesic_curvature", geodesic_curvature), ("geodesic_curvature_derivative", geodesic_curvature_derivative),
    ("geodesic_curvature_second_derivative", geodesic_curvature_second_derivative),
    ("sigma", sigma), ("delta", delta),
)
GENERATOR_OUTPUTS = ("alpha", "alpha_prime", "l1", "l2", "l3", "beta", "cot_beta", "normal_curvature")
STATION_OUTPUTS = GENERATOR_OUTPUTS + ("beta_prime", "threshold_denominator", "crossing_threshold")


#: Where the station functions make sense: κ > |κg| (a flank exists), any branch signs ±1.
STATION_DOMAIN = Domain(ranges={curvature: (0.5, 3.0)}, choices={sigma: (1, -1), delta: (1, -1)},
                        conditions=(curvature > 1.05 * sp.Abs(geodesic_curvature),))


def functions() -> list[SymbolicFunction]:
    """The geometry functions emitted into generated/geometry.py."""
    values = station_expressions()
    return [
        SymbolicFunction(
            name="flank_generator",
            inputs=GENERATOR_INPUTS,
            outputs=tuple((name, values[name]) for name in GENERATOR_OUTPUTS),
            doc="α, α', generator coefficients l1 l2 l3, β, cot β, κn of a flank at one station "
                "(eq:alpha, eq:l1l2l3, eq:beta).",
            domain=STATION_DOMAIN,
        ),
        SymbolicFunction(
            name="flank_station_geometry",
            inputs=STATION_INPUTS,
            outputs=tuple((name, values[name]) for name in STATION_OUTPUTS),
            doc="flank_generator plus β', ωκg + β' and the crossing threshold ũ at one station "
                "(eq:beta, eq:threshold).",
            domain=STATION_DOMAIN,
        ),
    ]
