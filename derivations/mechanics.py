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

The leading orders in the buckling amplitude (eq:efg_simple, eq:efg_simple2, eq:EL_simple, eq:em2_simple,
the circular crease of eq:eP2) follow in ``derivations/small_deformation.py``.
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
    return [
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
