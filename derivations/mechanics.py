"""Mechanics of the degenerate curved-crease origami: Sadowsky energy, Euler–Lagrange equations, buckling (Section 3).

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
from ._base import Domain, SymbolicFunction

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
LEFT_BRANCH = (1, -1)  # (σ_L, δ_L) of the energy below; the other admissible left branch is its mirror image
LEFT_BRANCHES = ((1, -1), (-1, 1))  # admissible (σ_L, δ_L) (eq:sign, left flank)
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


@functools.cache
def degenerate_mode_table():
    """{mode: every branch (σL, δL, σR, δR) of that mode}: overlaid ⇔ g_R = g_L (one surface, N_R = −N_L);
    symmetric ⇔ g_R is the mirror image of g_L in the osculating plane (τ = 0) (Section 2.4)."""
    mirror = sp.diag(1, 1, -1)
    table = {mode: [] for mode in MODES}
    for left_branch in LEFT_BRANCHES:
        left = flank_fields(left_branch, "left")
        for branch in RIGHT_BRANCHES:
            right = flank_fields(branch, "right")
            # the right flank's normal is N_R = D_u × D_s = −(t × g)/|t × g| (eq:n0 with the right orientation)
            if all(_is_zero(x) for x in (right["generator"] - left["generator"])):
                table["overlaid"].append((*left_branch, *branch))
            if all(_is_zero(x.subs(torsion, 0)) for x in (right["generator"] - mirror * left["generator"])):
                table["symmetric"].append((*left_branch, *branch))
    assert all(len(branches) == 2 for branches in table.values()), table
    return {mode: tuple(branches) for mode, branches in table.items()}


def mode_branches():
    """{mode: (left branch, right branch)} with the left branch (σL, δL) = LEFT_BRANCH (Section 2.4)."""
    out = {}
    for mode, branches in degenerate_mode_table().items():
        (branch,) = [b for b in branches if b[:2] == LEFT_BRANCH]
        out[mode] = (branch[:2], branch[2:])
    return out


# ---------------------------------------------------------------- step 2: Sadowsky energy
@functools.cache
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


@functools.cache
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


# ---------------------------------------------------------------- step 4: f and g (eq:eFG)
def _curve_functions():
    s = arclength
    kappa = sp.Function("kappa", positive=True)(s)
    tau = sp.Function("tau", real=True)(s)
    return s, kappa, tau


def _to_station(expr, s, kappa, tau):
    pairs = [(sp.Derivative(kappa, (s, 3)), sp.Symbol("curvature_third_derivative", real=True)),
             (sp.Derivative(kappa, (s, 2)), curvature_second_derivative),
             (sp.Derivative(kappa, s), curvature_derivative), (sp.Derivative(tau, s), torsion_derivative),
             (kappa, curvature), (tau, torsion)]
    for old, new in pairs:
        expr = expr.subs(old, new)
    return expr


@functools.cache
def fg(mode):
    """f = ∂κ ε − (∂κ′ ε)′ and g = ∂τ ε (eq:eFG) in station symbols, for the mode's ε."""
    eps = sadowsky_density(mode)
    s, kappa, tau = _curve_functions()
    d_kappa = sp.diff(eps, curvature)
    d_kappa_prime = sp.diff(eps, curvature_derivative)
    along = {curvature: kappa, curvature_derivative: sp.Derivative(kappa, s), torsion: tau}
    f = d_kappa - sp.diff(d_kappa_prime.subs(along), s)
    f = _to_station(f, s, kappa, tau)
    g = sp.diff(eps, torsion)
    return {"f": f, "g": g, "d_kappa_prime": d_kappa_prime}


# ---------------------------------------------------------------- step 5: the first variation (Appendix A)
def _euler_operator(integrand, u, s, order):
    """Σ_k (−d/ds)^k ∂I/∂u^(k): the variational derivative of ∫ I ds with respect to u(s)."""
    symbols = [sp.Symbol(f"_u{k}") for k in range(order + 1)]
    replaced = integrand
    for k in range(order, -1, -1):
        replaced = replaced.subs(sp.diff(u, s, k) if k else u, symbols[k])
    partials = [sp.diff(replaced, symbols[k]) for k in range(order + 1)]
    back = {symbols[k]: (sp.diff(u, s, k) if k else u) for k in range(order + 1)}
    partials = [p.subs(back) for p in partials]
    euler = sum((-1) ** k * sp.diff(partials[k], s, k) for k in range(order + 1))
    boundary = 0
    for k in range(1, order + 1):
        for j in range(k):
            boundary += (-1) ** j * sp.diff(partials[k], s, j) * sp.diff(u, s, k - 1 - j)
    return sp.expand(euler), sp.expand(boundary)


@functools.cache
def variation():
    """First variation of E = ∫ ε(κ, κ', τ) ds over inextensible δr = a t + (a'/κ) n + c b (Appendix A).

    Returns the Euler–Lagrange expressions (coefficients of a and c), the boundary form, and the
    variations δκ, δτ, all in generic functions κ, τ, ε_κ, ε_κ', ε_τ, f, g of arclength.
    """
    s, kappa, tau = _curve_functions()
    a = sp.Function("a", real=True)(s)
    c = sp.Function("c", real=True)(s)
    b = sp.diff(a, s) / kappa  # inextensibility t·δr' = a' − κ b = 0
    D = lambda vec: geometry.frame_derivative(vec, s, kappa, tau)  # noqa: E731
    v = sp.Matrix([a, b, c])
    v1 = D(v)  # δr' = δt
    assert sp.simplify(v1[0]) == 0
    v2 = D(v1)  # δr''
    normal = geometry.NORMAL
    binormal = geometry.BINORMAL
    d_kappa = sp.expand(v2.dot(normal))  # κ² = r''·r'' ⇒ δκ = n·δr''
    d_normal = (v2 - d_kappa * normal) / kappa  # δr'' = δκ n + κ δn
    d_binormal = geometry.cross(v1, normal) + geometry.cross(geometry.TANGENT, d_normal)
    normal_prime = geometry.frenet_matrix(kappa, tau).T * normal  # n' = −κ t + τ b
    d_tau = sp.expand(D(d_normal).dot(binormal) + normal_prime.dot(d_binormal))  # τ = n'·b
    e_k = sp.Function("epsilon_kappa", real=True)(s)
    e_kp = sp.Function("epsilon_kappa_prime", real=True)(s)
    e_t = sp.Function("epsilon_tau", real=True)(s)
    integrand = e_k * d_kappa + e_kp * sp.diff(d_kappa, s) + e_t * d_tau
    euler_a, boundary_a = _euler_operator(integrand, a, s, 4)
    euler_c, boundary_c = _euler_operator(integrand, c, s, 4)
    f = sp.Function("f", real=True)(s)
    g = sp.Function("g", real=True)(s)
    in_fg = {e_k: f + sp.diff(e_kp, s), e_t: g}
    return {
        "s": s, "kappa": kappa, "tau": tau, "a": a, "c": c, "f": f, "g": g,
        "epsilon_kappa": e_k, "epsilon_kappa_prime": e_kp, "epsilon_tau": e_t,
        "delta_kappa": d_kappa, "delta_tau": d_tau, "integrand": sp.expand(integrand),
        "euler_a": sp.expand(euler_a.subs(in_fg).doit()), "euler_c": sp.expand(euler_c.subs(in_fg).doit()),
        "boundary": sp.expand((boundary_a + boundary_c).subs(in_fg).doit()),
        "boundary_raw": boundary_a + boundary_c, "euler_a_raw": euler_a, "euler_c_raw": euler_c,
    }


def printed_euler_lagrange():
    """The printed f_gc, g_gc (eq:eEL) in the generic functions of :func:`variation`."""
    v = variation()
    s, k, t, f, g = v["s"], v["kappa"], v["tau"], v["f"], v["g"]
    d = lambda e, n=1: sp.diff(e, s, n)  # noqa: E731
    f_gc = (f * d(k) + 2 * k * d(f) + d((-f * t**2 - f * k**2 + d(f, 2)) / k) + g * d(t) + 2 * t * d(g)
            + d((2 * t * d(d(g) / k) + d(g) / k * d(t)) / k))
    g_gc = d(g) / k * t**2 - d(g * k) - d(d(g) / k, 2) + f * d(t) + 2 * t * d(f)
    return sp.expand(f_gc), sp.expand(g_gc)


@functools.cache
def natural_boundary_conditions():
    """Coefficients of the free end data (δr'' and δr' components) in the boundary form at pinned
    ends δr = 0 (a = a' = c = 0), and the conditions they impose (eq:eBC)."""
    v = variation()
    s, a, c = v["s"], v["a"], v["c"]
    boundary = v["boundary"]
    pinned = {sp.diff(a, s): 0, a: 0, c: 0}
    data = [sp.diff(a, s, 3), sp.diff(a, s, 2), sp.diff(c, s, 2), sp.diff(c, s)]
    names = [sp.Symbol(f"_d{i}") for i in range(len(data))]
    expr = boundary
    for old, new in zip(data, names):
        expr = expr.subs(old, new)
    expr = expr.subs(pinned)
    coefficients = [sp.expand(sp.diff(expr, n)) for n in names]
    remainder = sp.expand(expr - sum(cf * n for cf, n in zip(coefficients, names)))
    return {"data": data, "coefficients": coefficients, "remainder": remainder}


@functools.cache
def end_force():
    """Internal force (t, n, b components): the boundary form evaluated on a rigid translation δr = e,
    e' = 0 (Noether), i.e. a = e·t, c = e·b with every derivative reduced by the Frenet formulas."""
    v = variation()
    s, a, c, kappa, tau = v["s"], v["a"], v["c"], v["kappa"], v["tau"]
    frenet_t = geometry.frenet_matrix(kappa, tau).T
    components = sp.symbols("_e_t _e_n _e_b")

    def derivatives(row, order):
        rows = [sp.Matrix([row])]
        for _ in range(order):
            last = rows[-1]
            rows.append(last.diff(s) - last * frenet_t)  # (r·E)' = r'·E + r·E', E' = −Fᵀ E for e' = 0
        return [(r * sp.Matrix(components))[0] for r in rows]

    a_values = derivatives([1, 0, 0], 4)
    c_values = derivatives([0, 0, 1], 4)
    expr = v["boundary"]
    for k in range(4, -1, -1):
        expr = expr.subs(sp.diff(a, s, k) if k else a, a_values[k])
        expr = expr.subs(sp.diff(c, s, k) if k else c, c_values[k])
    expr = sp.expand(expr)
    return tuple(sp.expand(sp.diff(expr, e)) for e in components)


# ---------------------------------------------------------------- step 6: small deformation
amplitude = sp.Symbol("amplitude", positive=True)


def _small_fields():
    s = arclength
    k = sp.Function("k", positive=True)(s)  # κn = A k(s)
    t = sp.Function("t", real=True)(s)  # generator field, O(1)
    return s, k, t


@functools.cache
def small_deformation_fg(mode):
    """Leading orders of f (A⁰) and g (A¹) for κn = A k(s), t = O(1), A → 0 (eq:efg_simple, eq:efg_simple2)."""
    s, k, t = _small_fields()
    kg = geodesic_curvature
    kn = amplitude * k
    kappa = sp.sqrt(kg**2 + kn**2)
    if mode == "overlaid":
        tau = kg * sp.diff(kn, s) / kappa**2 - t * kn  # regular form: t is an independent field
    else:  # symmetric: planar crease; t = κg κn'/(κ² κn) is implied by κn
        tau = sp.Integer(0)
    values = fg(mode)
    along = {sp.Symbol("curvature_third_derivative", real=True): sp.diff(kappa, s, 3),
             curvature_second_derivative: sp.diff(kappa, s, 2), curvature_derivative: sp.diff(kappa, s),
             torsion_derivative: sp.diff(tau, s), curvature: kappa, torsion: tau}
    f = values["f"].xreplace(along)
    g = values["g"].xreplace(along)
    f_lead = sp.limit(sp.simplify(f), amplitude, 0)
    g_lead = sp.limit(sp.simplify(g / amplitude), amplitude, 0)
    if mode == "symmetric":
        # write the leading order through t = k'/(κg k) (eq:beta at τ = 0, κ = κg)
        f_lead = f_lead.subs(sp.diff(k, s, 2), sp.diff(kg * t * k, s)).subs(sp.diff(k, s), kg * t * k)
    return {"f": sp.expand(sp.simplify(f_lead)), "g": sp.expand(sp.simplify(g_lead))}


def printed_small_fg(mode):
    """The printed f, g/A (eq:efg_simple overlaid, eq:efg_simple2 symmetric) in k, t, with κ = κg at A⁰."""
    s, k, t = _small_fields()
    kg, kappa, Dw = geodesic_curvature, geodesic_curvature, bending_stiffness * panel_width
    tp = sp.diff(t, s)
    if mode == "overlaid":
        f = Dw * (-4 * kg * t * (t + sp.diff(k, s) / k) * (1 + t**2) + 2 * kappa * (1 + t**2) ** 2
                  - 4 * (1 + 3 * t**2) * tp)
        g = -4 * Dw * t * (1 + t**2) * k
    else:
        f = Dw * (-8 * kg * t**2 * (1 + t**2) + 2 * kappa * (1 + t**2) ** 2 - 4 * kg * (1 + 3 * t**2) * tp)
        g = sp.Integer(0)
    return sp.expand(f), sp.expand(g)


@functools.cache
def small_deformation_euler_lagrange():
    """Leading orders of f_gc (A⁰) and g_gc (A¹) with f = F = O(1), g = A G, τ = A w, κ² = κg² + A²k² (eq:EL_simple)."""
    v = variation()
    s, kappa, tau, f, g = v["s"], v["kappa"], v["tau"], v["f"], v["g"]
    k = sp.Function("k", positive=True)(s)
    w = sp.Function("w", real=True)(s)
    G = sp.Function("G", real=True)(s)
    F = sp.Function("F", real=True)(s)
    kg = geodesic_curvature
    sub = {kappa: sp.sqrt(kg**2 + amplitude**2 * k**2), tau: amplitude * w, g: amplitude * G, f: F}
    f_gc = (-v["euler_a"]).subs(sub).doit()
    g_gc = v["euler_c"].subs(sub).doit()
    f_lead = sp.expand(sp.simplify(sp.limit(f_gc, amplitude, 0)))
    g_lead = sp.expand(sp.simplify(sp.limit(g_gc / amplitude, amplitude, 0)))
    printed_f = kg * sp.diff(F, s) + sp.diff(F, s, 3) / kg
    printed_g = -kg * sp.diff(G, s) - sp.diff(G, s, 3) / kg + F * sp.diff(w, s) + 2 * w * sp.diff(F, s)
    return {"f_gc": f_lead, "g_gc": g_lead, "printed_f_gc": sp.expand(printed_f),
            "printed_g_gc": sp.expand(printed_g), "F": F, "G": G, "w": w, "k": k}


def chord_lever_arm(s=arclength, theta=arc_angle, kg=geodesic_curvature):
    """Distance of the reference arc point r0(s) from its chord, (cos(κg s − θ/2) − cos(θ/2))/κg."""
    r0 = sp.Matrix([sp.sin(kg * s), 1 - sp.cos(kg * s)]) / kg  # r0(0) = 0, r0' = (cos κg s, sin κg s)
    end = r0.subs(s, theta / kg)
    chord = 2 * sp.sin(theta / 2) / kg
    assert sp.simplify(end.dot(end) - chord**2) == 0
    direction = end / chord
    distance = r0[0] * direction[1] - r0[1] * direction[0]  # the arc lies on the side away from its centre
    expected = (sp.cos(kg * s - theta / 2) - sp.cos(theta / 2)) / kg
    assert sp.simplify(sp.expand_trig(distance - expected)) == 0
    return expected


@functools.cache
def symmetric_reduced_equation():
    """Reduced symmetric-mode equation (eq:em2_simple, derived): κg f' + f‴/κg = 0 (eq:EL_simple, τ = g = 0)
    with f = 0 at both pinned ends (eq:eBC) gives f = P × lever arm; f is the leading order of eq:efg_simple2."""
    s = arclength
    kg, theta = geodesic_curvature, arc_angle
    F = sp.Function("F")
    solution = sp.dsolve(kg * F(s).diff(s) + F(s).diff(s, 3) / kg, F(s)).rhs
    constants = sorted(solution.free_symbols - {s, kg}, key=str)
    solved = sp.solve([solution.subs(s, 0), solution.subs(s, theta / kg)], constants[:2], dict=True)[0]
    moment = sp.simplify(solution.subs(solved))
    lever = chord_lever_arm()
    ratio = moment / lever
    scale = sp.simplify(ratio.subs(s, theta / (2 * kg)))  # value at the midpoint ...
    for point in ((sp.Rational(3, 10), sp.Rational(17, 10), sp.Rational(5, 4)), (sp.Rational(9, 10), 3, sp.Rational(2,
                                                                                                                    3))):
        values = {s: point[0], theta: point[1], kg: point[2]}
        assert abs(sp.N((ratio - scale).subs(values).subs({c: 1 for c in constants}), 30)) < 1e-25  # ... everywhere
    # the end force of a planar crease (τ = g = 0, ∂κ'ε = 0 at the end, κ = κg) carrying the moment P × lever
    v = variation()
    force = []
    for component in end_force():
        x = component.subs({v["g"]: 0, v["tau"]: 0, v["epsilon_kappa_prime"]: 0}).doit()
        x = x.subs(v["f"], load * lever.subs(arclength, v["s"])).doit().subs(v["kappa"], kg).doit()
        force.append(sp.simplify(x))
    magnitude_squared = sp.simplify(sp.trigsimp(sum(x**2 for x in force)))
    s_, k, t = _small_fields()
    Dw = bending_stiffness * panel_width
    f_lead = small_deformation_fg("symmetric")["f"]
    residual = sp.expand(f_lead / (2 * Dw * kg) - load * lever / (2 * Dw * kg))
    printed = (1 - 2 * t**2 - 3 * t**4 - 2 / kg * (1 + 3 * t**2) * sp.diff(t, s)
               - sp.Symbol("alpha_printed") * sp.cos(s * kg))
    return {"moment": moment, "lever": lever, "force": force, "force_magnitude_squared": magnitude_squared,
            "equation": residual, "printed": printed, "t": t}


@functools.cache
def second_order_shortening():
    """Small-amplitude kinematics of the crease (κg = 1): κn = A k, τ = A w, κ = sqrt(1 + A²k²).

    The frame expansion t = t0 + A ζ e3 + A² t2, n = n0 + A ζ' e3 + A² n2 (in-plane second order
    t2 = −(ζ²/2) t0 + φ2 n0, n2 = −(φ2 + ζζ') t0 − (ζ'²/2) n0) satisfies the Frenet–Serret equations and
    orthonormality to O(A²) exactly when ζ'' + ζ = w and φ2' = k²/2 + (ζ² − ζ'²)/2 (zero initial data:
    the frame at s = 0 is the reference one). The end-to-end distance then shortens by
    δy = A² [∫ ((ζ²/2) u·t0 + lever (k² + ζ² − ζ'²)/2) ds − Z²/(2 c0)], Z = ∫ ζ ds,
    u the chord direction, lever = u·t0(s) − u·t0(L) (= :func:`chord_lever_arm`), c0 = 2 sin(θ/2).
    Returns the residuals of every step (all must vanish) and the shortening density.
    """
    s, theta, A = arclength, arc_angle, amplitude
    k = sp.Function("k", real=True)(s)
    w = sp.Function("w", real=True)(s)
    zeta = sp.Function("zeta", real=True)(s)
    phi = sp.Function("phi2", real=True)(s)
    t0 = sp.Matrix([sp.cos(s), sp.sin(s), 0])
    n0 = sp.Matrix([-sp.sin(s), sp.cos(s), 0])
    e3 = sp.Matrix([0, 0, 1])
    zp = sp.diff(zeta, s)
    t = t0 + A * zeta * e3 + A**2 * (-(zeta**2) / 2 * t0 + phi * n0)
    n = n0 + A * zp * e3 + A**2 * (-(phi + zeta * zp) * t0 - zp**2 / 2 * n0)
    b = t.cross(n)
    kappa = 1 + A**2 * k**2 / 2  # sqrt(1 + A²k²) to O(A²)
    tau = A * w
    rules = {sp.diff(zeta, s, 2): w - zeta, sp.diff(phi, s): k**2 / 2 + (zeta**2 - zp**2) / 2}

    def order2(expr):
        expr = sp.expand(expr.subs(rules).doit().subs(rules))
        return sp.trigsimp(sp.expand(sp.series(expr, A, 0, 3).removeO()))

    frenet = [order2(x) for x in (sp.diff(t, s) - kappa * n)] + \
             [order2(x) for x in (sp.diff(n, s) + kappa * t - tau * b)]
    orthonormal = [order2(t.dot(t) - 1), order2(n.dot(n) - 1), order2(t.dot(n))]
    # chord: u·∫t2 by parts, ∫ φ2 u·n0 = −∫ φ2' lever (φ2(0) = 0, (u·t0)' = u·n0)
    u = sp.Matrix([sp.cos(theta / 2), sp.sin(theta / 2), 0])
    c0 = 2 * sp.sin(theta / 2)
    chord_end = sp.Matrix([sp.sin(theta), 1 - sp.cos(theta), 0])  # ∫0^θ t0 ds
    lever = sp.expand_trig(u.dot(t0) - u.dot(t0).subs(s, theta))
    by_parts = sp.simplify(sp.diff(phi * (u.dot(t0) - u.dot(t0).subs(s, theta)), s)
                           - (sp.diff(phi, s) * lever + phi * u.dot(n0)))
    density = (zeta**2 / 2) * u.dot(t0) + lever * (k**2 + zeta**2 - zp**2) / 2
    return {"frenet_residuals": frenet, "orthonormality_residuals": orthonormal,
            "chord_residual": sp.simplify(chord_end - c0 * u), "by_parts_residual": by_parts,
            "lever_residual": sp.simplify(sp.expand_trig(lever - chord_lever_arm().subs(geodesic_curvature, 1))),
            "density": density, "chord": c0, "k": k, "w": w, "zeta": zeta}


def _shortening_density_symbols():
    d = second_order_shortening()
    s = arclength
    zeta_prime = sp.Symbol("zeta_prime", real=True)
    expr = d["density"].subs(sp.diff(d["zeta"], s), zeta_prime)
    return expr.subs({d["zeta"]: sp.Symbol("zeta", real=True), d["k"]: sp.Symbol("shape", real=True)})


@functools.cache
def circular_crease():
    """κn constant, τ = t = 0: the crease stays a circle of curvature κ; P = lim δE/δy (eq:eP2 remark)."""
    kg, theta, kn = geodesic_curvature, arc_angle, normal_curvature_positive
    length = theta / kg
    kappa = curvature_of_normal_curvature(kn)

    def chord(c):
        return 2 * sp.sin(c * length / 2) / c

    energy = regular_form()["density"].subs({generator_cot_beta: 0, normal_curvature: kn}) * length
    shortening = chord(kg) - chord(kappa)
    x = sp.Symbol("x", positive=True)  # x = κn²
    ratio = (energy / shortening).subs(kn, sp.sqrt(x))
    P = sp.limit(ratio, x, 0)
    coefficient = sp.simplify(P / (sp.pi * bending_stiffness * panel_width * kg**2))
    return {"load": sp.simplify(P), "load_coefficient": coefficient}


# ---------------------------------------------------------------- kinematics for the solver
@functools.cache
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


@functools.cache
def symmetric_reduced_rhs():
    """t' of the derived reduced symmetric-mode equation with D ω = κg = 1 and P = c π (eq:em2_simple)."""
    s_, k, t = _small_fields()
    f_lead = small_deformation_fg("symmetric")["f"]
    equation = f_lead - load * chord_lever_arm()  # f = P × lever arm, f = 0 at the pinned ends
    tp = sp.Symbol("generator_cot_beta_derivative", real=True)
    equation = equation.subs(sp.diff(t, s_), tp).subs(t, generator_cot_beta)
    solved = sp.solve(equation, tp)
    assert len(solved) == 1, solved
    c = sp.Symbol("load_coefficient", real=True)
    units = {bending_stiffness: 1, panel_width: 1, geodesic_curvature: 1, load: c * sp.pi}
    return sp.simplify(solved[0].subs(units))


#: Names of the 12 entries of the Cartesian position and Frenet frame (r, t, n, b), in order.
FRENET_STATE = tuple(f"{vector}_{axis}" for vector in ("position", "tangent", "normal", "binormal")
                     for axis in ("x", "y", "z"))


def constants() -> dict:
    """Tables emitted beside the functions of generated/mechanics.py: {NAME: (value, one-line doc)}."""
    table = degenerate_mode_table()
    return {"DEGENERATE_MODE_BRANCHES": (
        {mode: table[mode] for mode in MODES},
        "Branches (σL, δL, σR, δR) of the degenerate case's two modes, derived (Section 2.4; ERRATA Geometry 1)."),
    }


def functions() -> list[SymbolicFunction]:
    """The mechanics functions emitted into generated/mechanics.py."""
    regular = regular_form()
    state, rhs = frenet_kinematics()
    c = sp.Symbol("load_coefficient", real=True)
    unit = {geodesic_curvature: 1}
    return [
        SymbolicFunction(
            name="circular_load_coefficient",
            inputs=(("arc_angle", arc_angle),),
            outputs=(("load_coefficient", circular_crease()["load_coefficient"]),),
            doc="c = P/(π D ω κg²) of the circular crease (κn constant) for arc angle θ (eq:eP2 remark).",
            domain=Domain(ranges={arc_angle: (0.05, 6.2)}),
        ),
        SymbolicFunction(
            name="symmetric_reduced_rhs",
            inputs=(("arclength", arclength), ("generator_cot_beta", generator_cot_beta),
                    ("load_coefficient", c), ("arc_angle", arc_angle)),
            outputs=(("generator_cot_beta_derivative", symmetric_reduced_rhs()),),
            doc="t' of the reduced symmetric-mode equation (eq:em2_simple as derived), D ω = κg = 1, P = c π.",
        ),
        SymbolicFunction(
            name="second_order_shortening_density",
            inputs=(("arclength", arclength), ("arc_angle", arc_angle), ("shape", sp.Symbol("shape", real=True)),
                    ("zeta", sp.Symbol("zeta", real=True)), ("zeta_prime", sp.Symbol("zeta_prime", real=True))),
            outputs=(("density", _shortening_density_symbols()),),
            doc="Integrand of δy/A² for κn = A k, τ = A w, ζ'' + ζ = w (κg = 1), without the −Z²/(2c0) term.",
        ),
        SymbolicFunction(
            name="chord_lever_arm",
            inputs=(("arclength", arclength), ("arc_angle", arc_angle)),
            outputs=(("lever_arm", chord_lever_arm().subs(unit)),),
            doc="Distance of the reference arc from its chord, κg = 1: the moment arm of the end load.",
        ),
        SymbolicFunction(
            name="crease_energy_density",
            inputs=(("normal_curvature", normal_curvature), ("generator_cot_beta", generator_cot_beta),
                    ("bending_stiffness", bending_stiffness), ("panel_width", panel_width)),
            outputs=(("energy_density", regular["density"]),),
            doc="Sadowsky line energy of both flanks, D ω (1 + t²)² κn², in the regular unknowns κn, t (Section 3.1).",
        ),
        SymbolicFunction(
            name="crease_frenet_rhs",
            inputs=(("state", state), ("curvature", curvature), ("torsion", torsion)),
            outputs=(("derivative", rhs),),
            doc="Arclength derivative of position and Frenet frame (r, t, n, b) (eq:frenet).",
            elements={"state": FRENET_STATE, "derivative": FRENET_STATE},  # entry i: d/ds of state entry i
        ),
    ]
