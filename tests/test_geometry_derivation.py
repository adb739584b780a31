"""The derivation of derivations/geometry.py against itself, against independent numerics, and
against every printed equation of the paper's Section 2 (eq:developability … eq:threshold, eq:sign,
Section 2.4 and the captions of Fig. 1 and Fig. 3). Disagreements are recorded in
derivations/ERRATA.md (## Geometry); the tests assert the derived form and show the printed one
failing at the recorded counterexample."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from symfold.derivations import geometry as geo
from symfold.geometry.frenet import integrate_frenet

SEED = 20261213
LEFT, RIGHT = 1, -1  # the flank orientation ω: N_L = D_s × D_u, N_R = D_u × D_s
ADMISSIBLE = {LEFT: ((1, -1), (-1, 1)), RIGHT: ((1, 1), (-1, -1))}
ALL_SIGNS = ((1, -1), (-1, 1), (1, 1), (-1, -1))


# ------------------------------------------------------------------ the paper's printed forms
def printed_root(k, t, a, ap, sigma):
    return sp.sqrt((t - sigma * ap) ** 2 + k**2 * sp.sin(a) ** 2)


def printed_l(k, t, a, ap, sigma, delta):
    """eq:l1l2l3 as printed."""
    w = printed_root(k, t, a, ap, sigma)
    return (delta * (t - sigma * ap) / w, delta * (-sigma * k * sp.sin(a) * sp.cos(a)) / w,
            delta * k * sp.sin(a) ** 2 / w)


def printed_n0(l1, l2, l3):
    """eq:n0 as printed: (l2 b − l3 n)/sqrt(l2² + l3²), frame coefficients on (t, n, b)."""
    rho = sp.sqrt(l2**2 + l3**2)
    return sp.Matrix([0, -l3 / rho, l2 / rho])


def printed_beta(k, t, a, ap, sigma, delta):
    """eq:beta as printed."""
    return sp.acos(delta * (t - sigma * ap) / printed_root(k, t, a, ap, sigma))


def printed_threshold(kg, b, bp, side):
    """eq:threshold (left) and its right-side form (Section 2.3, step 4), before the +∞ cases."""
    return sp.sin(b) / (kg + bp) if side == LEFT else sp.sin(b) / (-kg + bp)


# ------------------------------------------------------------------ helpers
def random_stations(count, rng):
    """Seeded random per-station data with κ > |κg|."""
    k = rng.uniform(1.0, 3.0, count)
    kg = rng.uniform(-0.9, 0.9, count) * k
    return {
        geo.curvature: k, geo.geodesic_curvature: kg,
        geo.curvature_derivative: rng.uniform(-1, 1, count),
        geo.curvature_second_derivative: rng.uniform(-1, 1, count),
        geo.torsion: rng.uniform(-1.5, 1.5, count), geo.torsion_derivative: rng.uniform(-1, 1, count),
        geo.geodesic_curvature_derivative: rng.uniform(-1, 1, count),
        geo.geodesic_curvature_second_derivative: rng.uniform(-1, 1, count),
        geo.alpha: np.arccos(kg / k), geo.alpha_prime: rng.uniform(-1, 1, count),
        geo.beta: rng.uniform(0.1, 3.0, count), geo.beta_prime: rng.uniform(-1, 1, count),
    }


def evaluate(expr, data, extra=None):
    """Evaluate a SymPy expression numerically at the seeded stations (lambdify, tests only)."""
    symbols = sorted(sp.sympify(expr).free_symbols, key=str)
    values = dict(data)
    values.update(extra or {})
    fn = sp.lambdify(symbols, expr, "numpy")
    return np.broadcast_to(np.asarray(fn(*[values[s] for s in symbols]), dtype=float), next(iter(data.values())).shape)


def derived_l(omega, sig):
    """The derived generator for flank orientation ω and branch σ (W substituted)."""
    ls = geo.derived_generator()["l"]
    return tuple(geo._with_root(e).xreplace({geo.orientation: omega, geo.sigma: sig}) for e in ls)


# ------------------------------------------------------------------ eq:developability
def test_developability_condition_in_the_frenet_frame_matches_printed():
    condition, (s, kappa, tau, (l1, l2, l3)) = geo.developability_condition()
    printed = l2 * l3.diff(s) - l3 * l2.diff(s) - kappa * l3 * l1 + tau * (l2**2 + l3**2)
    assert sp.simplify(condition - printed) == 0


def test_developability_condition_numerically_on_an_integrated_crease():
    """(t × g)·g' from a numerically integrated frame and finite differences equals eq:developability."""
    rng = np.random.default_rng(SEED)
    c = rng.uniform(-0.5, 0.5, 6)
    kappa = lambda s: 2.0 + c[0] * np.sin(s)  # noqa: E731
    tau = lambda s: c[1] + c[2] * s  # noqa: E731
    coeffs = [lambda s, i=i: np.cos(c[3 + i] * s + i) for i in range(3)]
    s_grid = np.linspace(0.0, 2.0, 4001)
    curve = integrate_frenet(s_grid, kappa, tau)
    h = s_grid[1] - s_grid[0]
    frame = np.stack([curve.tangent, curve.normal, curve.binormal], axis=1)  # (n, 3 vectors, 3)
    ls = np.stack([f(s_grid) for f in coeffs], axis=1)
    g = np.einsum("ni,nij->nj", ls, frame)
    g_prime = np.gradient(g, h, axis=0, edge_order=2)
    lhs = np.einsum("nj,nj->n", np.cross(curve.tangent, g), g_prime)
    dls = np.gradient(ls, h, axis=0, edge_order=2)
    k, t = kappa(s_grid), tau(s_grid)
    rhs = ls[:, 1] * dls[:, 2] - ls[:, 2] * dls[:, 1] - k * ls[:, 2] * ls[:, 0] + t * (ls[:, 1] ** 2 + ls[:, 2] ** 2)
    inner = slice(5, -5)
    assert np.max(np.abs(lhs[inner] - rhs[inner])) < 1e-5


# ------------------------------------------------------------------ the derived generator
@pytest.mark.parametrize("omega", [LEFT, RIGHT])
def test_derived_generator_is_developable_and_unit_symbolically(omega):
    s = geo.arclength
    k = sp.Function("kappa", positive=True)(s)
    t = sp.Function("tau", real=True)(s)
    a = sp.Function("alpha", real=True)(s)
    for sig, dl in ADMISSIBLE[omega]:
        l1, l2, l3 = geo.generator_coefficients(k, t, a, a.diff(s), sig, dl)
        condition = l2 * l3.diff(s) - l3 * l2.diff(s) - k * l3 * l1 + t * (l2**2 + l3**2)
        assert sp.simplify(condition) == 0
        assert sp.simplify(l1**2 + l2**2 + l3**2 - 1) == 0


@pytest.mark.parametrize("sig,dl", ALL_SIGNS)
def test_derived_generator_is_developable_and_unit_numerically(sig, dl):
    rng = np.random.default_rng(SEED + 1)
    s = geo.arclength
    c = rng.uniform(-0.5, 0.5, 5)
    k = 2 + c[0] * sp.sin(s) + c[1] * s**2
    kg = (0.6 + c[2] * sp.cos(s)) * k * 0.8
    t = c[3] + c[4] * s**3
    a = geo.alpha_of(k, kg)
    ap = geo.alpha_prime_of(k, sp.diff(k, s), kg, sp.diff(kg, s))
    l1, l2, l3 = geo.generator_coefficients(k, t, a, ap, sig, dl)
    condition = l2 * sp.diff(l3, s) - l3 * sp.diff(l2, s) - k * l3 * l1 + t * (l2**2 + l3**2)
    points = rng.uniform(0.0, 1.5, 50)
    assert np.max(np.abs(sp.lambdify(s, condition)(points))) < 1e-12
    assert np.max(np.abs(sp.lambdify(s, l1**2 + l2**2 + l3**2 - 1)(points))) < 1e-14
    assert np.allclose(sp.lambdify(s, ap)(points), sp.lambdify(s, sp.diff(a, s))(points), atol=1e-13)


# ------------------------------------------------------------------ eq:n0 and eq:normal
def test_printed_n0_is_t_cross_g_over_its_norm():
    l1, l2, l3 = sp.symbols("l1 l2 l3", real=True)
    g = sp.Matrix([l1, l2, l3])
    t_cross_g = geo.cross(geo.TANGENT, g)
    derived = t_cross_g / sp.sqrt(t_cross_g.dot(t_cross_g))
    assert sp.simplify(derived - printed_n0(l1, l2, l3)) == sp.zeros(3, 1)
    rng = np.random.default_rng(SEED + 2)
    for values in rng.normal(size=(20, 3)):
        sub = dict(zip((l1, l2, l3), values))
        assert np.allclose(np.array(derived.subs(sub), dtype=float), np.array(printed_n0(l1, l2, l3).subs(sub),
                                                                              dtype=float))


@pytest.mark.parametrize("omega", [LEFT, RIGHT])
def test_flank_normal_is_the_intrinsic_crease_normal(omega):
    """ω(t × g)/|t × g| = cos α b + σ sin α n (eq:normal) for the derived generator; the printed eq:n0
    is the left normal, the right flank's normal is its negative (N_R = D_u × D_s)."""
    data = random_stations(40, np.random.default_rng(SEED + 3))
    for sig in (1, -1):
        ls = sp.Matrix(derived_l(omega, sig))
        flank_normal = omega * printed_n0(*ls)
        target = sp.Matrix(geo.surface_normal_coefficients(geo.alpha, sig))
        for i in range(3):
            assert np.allclose(evaluate(flank_normal[i] - target[i], data), 0.0, atol=1e-13)
        # κg = κ N·b on the flank (eq:alpha)
        kg = geo.geodesic_curvature_on_flank(geo.curvature, geo.alpha, sig)
        assert np.allclose(evaluate(kg, data), data[geo.curvature] * np.cos(data[geo.alpha]), atol=1e-13)


# ------------------------------------------------------------------ eq:l1l2l3 and eq:sign
def test_sign_rule_is_derived_from_the_flank_orientation():
    rule = geo.sign_rule()
    assert sp.simplify(rule - (-geo.sigma * geo.orientation)) == 0
    for sig in (1, -1):
        assert sig * rule.subs({geo.sigma: sig, geo.orientation: LEFT}) == -1  # σδ < 0 on the left
        assert sig * rule.subs({geo.sigma: sig, geo.orientation: RIGHT}) == 1  # σδ > 0 on the right


@pytest.mark.parametrize("omega", [LEFT, RIGHT])
def test_printed_l1l2l3_with_the_side_sign_rule_equals_derivation(omega):
    data = random_stations(60, np.random.default_rng(SEED + 4))
    args = (geo.curvature, geo.torsion, geo.alpha, geo.alpha_prime)
    for sig, dl in ADMISSIBLE[omega]:
        for d, p in zip(derived_l(omega, sig), printed_l(*args, sig, dl)):
            assert sp.simplify(d - p) == 0
            assert np.allclose(evaluate(d - p, data), 0.0, atol=1e-14)
    # the other sign of δ is the opposite generator, whose normal has the wrong n-component
    sig = 1
    wrong = sp.Matrix(printed_l(*args, sig, sig * omega))  # σδ of the other side
    normal_n = evaluate(omega * printed_n0(*wrong)[1], data)
    assert np.all(normal_n < 0) and np.allclose(normal_n, -np.sin(data[geo.alpha]))


def test_printed_sin_alpha_sentence():
    """'sin α … is −σ l3/sqrt(l2² + l3²) by computing n0·n': true for the left flank (printed n0);
    for the right flank (N_R = −n0 of eq:n0) it is +σ l3/sqrt(l2² + l3²)."""
    data = random_stations(40, np.random.default_rng(SEED + 5))
    for omega in (LEFT, RIGHT):
        for sig, _ in ADMISSIBLE[omega]:
            l1, l2, l3 = derived_l(omega, sig)
            rho = sp.sqrt(l2**2 + l3**2)
            value = evaluate(-omega * sig * l3 / rho, data)
            assert np.allclose(value, np.sin(data[geo.alpha]), atol=1e-14)
    l1, l2, l3 = derived_l(RIGHT, 1)
    printed = evaluate(-1 * l3 / sp.sqrt(l2**2 + l3**2), data)
    assert np.allclose(printed, -np.sin(data[geo.alpha]))  # the left-flank sentence fails on the right


# ------------------------------------------------------------------ eq:beta, cot β, κn
def test_beta_and_cot_beta():
    data = random_stations(60, np.random.default_rng(SEED + 6))
    args = (geo.curvature, geo.torsion, geo.alpha, geo.alpha_prime)
    for omega in (LEFT, RIGHT):
        for sig, dl in ADMISSIBLE[omega]:
            b = geo.generator_angle(*args, sig, dl)
            l1, l2, l3 = geo.generator_coefficients(*args, sig, dl)
            assert np.allclose(evaluate(b, data), evaluate(sp.acos(l1), data), atol=1e-12)
            assert np.allclose(evaluate(b, data), evaluate(printed_beta(*args, sig, dl), data), atol=1e-12)
            cot = geo.generator_cot_beta(*args, sig, dl)
            assert np.allclose(evaluate(cot, data), evaluate(l1 / sp.sqrt(l2**2 + l3**2), data), atol=1e-12)
            printed = dl * (geo.torsion - sig * geo.alpha_prime) / (geo.curvature * sp.sin(geo.alpha))
            assert sp.simplify(cot - printed) == 0


def test_normal_curvature_is_signed():
    """κn = κ n0·n = σ κ sin α (Section 3's definition); Section 2 calls κ sin α the normal curvature,
    which is |κn| (ERRATA: Geometry, normal curvature)."""
    data = random_stations(20, np.random.default_rng(SEED + 7))
    for sig in (1, -1):
        kn = evaluate(geo.normal_curvature(geo.curvature, geo.alpha, sig), data)
        normal = geo.surface_normal_coefficients(geo.alpha, sig)
        assert np.allclose(kn, data[geo.curvature] * evaluate(normal[1], data))
    kn = evaluate(geo.normal_curvature(geo.curvature, geo.alpha, -1), data)
    printed = data[geo.curvature] * np.sin(data[geo.alpha])
    assert np.allclose(kn, -printed) and np.all(printed > 0)


# ------------------------------------------------------------------ β' (needs κ'', κg'', τ')
def test_beta_prime_equals_finite_difference_of_beta():
    rng = np.random.default_rng(SEED + 8)
    s = geo.arclength
    c = rng.uniform(-0.5, 0.5, 6)
    k = 2 + c[0] * sp.sin(s) + c[1] * s**2
    kg = (0.5 + c[2] * sp.cos(2 * s)) * 1.6
    t = c[3] + c[4] * s + c[5] * s**2
    station = {geo.curvature: k, geo.curvature_derivative: sp.diff(k, s),
               geo.curvature_second_derivative: sp.diff(k, s, 2), geo.torsion: t,
               geo.torsion_derivative: sp.diff(t, s), geo.geodesic_curvature: kg,
               geo.geodesic_curvature_derivative: sp.diff(kg, s),
               geo.geodesic_curvature_second_derivative: sp.diff(kg, s, 2)}
    values = geo.station_expressions()
    points = rng.uniform(0.1, 1.0, 12)
    h = 1e-5
    for sig, dl in ALL_SIGNS:
        b = sp.lambdify(s, geo._substitute(values["beta"], {**station, geo.sigma: sig, geo.delta: dl}))
        bp = sp.lambdify(s, geo._substitute(values["beta_prime"], {**station, geo.sigma: sig, geo.delta: dl}))
        finite = (b(points + h) - b(points - h)) / (2 * h)
        assert np.allclose(bp(points), finite, atol=1e-7)


# ------------------------------------------------------------------ eq:intersection, eq:threshold
def test_intersection_equation_is_the_first_order_expansion():
    """eq:intersection, line 2 = d/ds of line 1 (line 1 prints R1(s)(s+ds) for R1(s+ds))."""
    rng = np.random.default_rng(SEED + 9)
    theta0, kg, kgp, b0, bp, u, up = rng.uniform(-1, 1, 7)
    b0 = 1.0 + 0.5 * b0
    heading = lambda s: theta0 + kg * s + 0.5 * kgp * s**2  # noqa: E731
    tangent = lambda s: np.array([np.cos(heading(s)), np.sin(heading(s))])  # noqa: E731
    rot = lambda a: np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])  # noqa: E731
    q = np.array([[0.0, -1.0], [1.0, 0.0]])

    def line1(ds):
        # R1(s+ds) − R1(s) = ∫ T ds (quadrature of the tangent)
        grid = np.linspace(0.0, ds, 201)
        chord = np.trapezoid(np.stack([tangent(x) for x in grid], axis=1), grid, axis=1)
        return chord + (u + up * ds) * rot(b0 + bp * ds) @ tangent(ds) - u * rot(b0) @ tangent(0.0)

    ds = 1e-6
    finite = line1(ds) / ds
    t0 = tangent(0.0)
    t0_prime = kg * q @ t0
    printed = up * rot(b0) @ t0 + u * rot(b0) @ t0_prime + u * bp * q @ rot(b0) @ t0 + t0
    assert np.allclose(finite, printed, atol=1e-5)


@pytest.mark.parametrize("side", [LEFT, RIGHT])
def test_threshold_derived_equals_printed(side):
    derived = geo.derived_threshold().xreplace({geo.orientation: side})
    printed = printed_threshold(geo.geodesic_curvature, geo.beta, geo.beta_prime, side)
    assert sp.simplify(derived - printed) == 0
    data = random_stations(60, np.random.default_rng(SEED + 10))
    assert np.allclose(evaluate(derived, data), evaluate(printed, data), rtol=1e-12)
    # middle form of eq:threshold, −T·R(±β)T⊥/(T'·T⊥ ± β' QT·T⊥) with T⊥ = QT, T' = κg QT
    theta = np.random.default_rng(SEED).uniform(-3, 3, 60)
    kg, b, bp = data[geo.geodesic_curvature], data[geo.beta], data[geo.beta_prime]
    t = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    tperp = np.stack([-t[:, 1], t[:, 0]], axis=1)
    a = side * b
    rotated_tperp = np.stack([np.cos(a) * tperp[:, 0] - np.sin(a) * tperp[:, 1],
                              np.sin(a) * tperp[:, 0] + np.cos(a) * tperp[:, 1]], axis=1)
    middle = -np.sum(t * rotated_tperp, axis=1) / (kg + side * bp)
    assert np.allclose(middle, evaluate(derived, data), rtol=1e-12)


@pytest.mark.parametrize("omega", [LEFT, RIGHT])
def test_threshold_is_the_edge_of_regression_of_the_folded_flank(omega):
    """Independent route in 3D: t + u g' ∥ g on the surface r + u g gives the same ũ (isometry)."""
    rng = np.random.default_rng(SEED + 11)
    s = geo.arclength
    c = rng.uniform(-0.5, 0.5, 6)
    k = 2 + c[0] * sp.sin(s) + c[1] * s**2
    kg = (0.5 + c[2] * sp.cos(2 * s)) * 1.6
    t = c[3] + c[4] * s + c[5] * s**2
    a = geo.alpha_of(k, kg)
    points = rng.uniform(0.1, 1.0, 10)
    for sig, dl in ADMISSIBLE[omega]:
        ls = sp.Matrix(geo.generator_coefficients(k, t, a, sp.diff(a, s), sig, dl))
        g_prime = geo.frame_derivative(ls, s, k, t)
        normal = sp.Matrix(geo.surface_normal_coefficients(a, sig))
        across = geo.cross(normal, ls)
        edge = -geo.TANGENT.dot(across) / g_prime.dot(across)
        b = geo.generator_angle(k, t, a, sp.diff(a, s), sig, dl)
        flat = geo.derived_threshold().xreplace({geo.orientation: omega, geo.geodesic_curvature: kg,
                                                 geo.beta: b, geo.beta_prime: sp.diff(b, s)})
        assert np.allclose(sp.lambdify(s, edge)(points), sp.lambdify(s, flat)(points), rtol=1e-9)


def test_threshold_is_infinite_when_generators_cross_outside():
    value = geo.crossing_threshold(0.5, 1.0, -0.7, LEFT)  # κg + β' < 0
    assert value == sp.oo
    value = geo.crossing_threshold(0.5, 1.0, 0.7, RIGHT)  # −κg + β' > 0
    assert np.isclose(float(value), np.sin(1.0) / 0.2)
    assert geo.crossing_threshold(0.5, 1.0, 0.3, RIGHT) == sp.oo  # −κg + β' < 0


# ------------------------------------------------------------------ Section 2.4 and Fig. 3
def degenerate_generators(sig_l, dl_l, sig_r, dl_r):
    """Planar crease (τ = 0), symmetric strips κgR = −κgL: (g_L, g_R) in the frame."""
    k, kg, kp, kgp = geo.curvature, geo.geodesic_curvature, geo.curvature_derivative, geo.geodesic_curvature_derivative
    a_l, a_r = geo.alpha_of(k, kg), geo.alpha_of(k, -kg)
    ap_l, ap_r = geo.alpha_prime_of(k, kp, kg, kgp), geo.alpha_prime_of(k, kp, -kg, -kgp)
    g_l = sp.Matrix(geo.generator_coefficients(k, 0, a_l, ap_l, sig_l, dl_l))
    g_r = sp.Matrix(geo.generator_coefficients(k, 0, a_r, ap_r, sig_r, dl_r))
    return g_l, g_r


MIRROR = sp.diag(1, 1, -1)  # I − 2 b⊗b in the frame
FIG1_BRANCHES = ((1, -1, 1, 1), (1, -1, -1, -1), (-1, 1, 1, 1), (-1, 1, -1, -1))
FIG3_PRINTED_SYMMETRIC = ((1, -1, -1, -1), (-1, 1, 1, 1))
FIG3_PRINTED_OVERLAID = ((1, -1, 1, 1), (-1, 1, -1, -1))


def classify(branch, data):
    g_l, g_r = degenerate_generators(*branch)
    symmetric = max(np.max(np.abs(evaluate(e, data))) for e in (g_r - MIRROR * g_l))
    overlaid = max(np.max(np.abs(evaluate(e, data))) for e in (g_r - g_l))
    return symmetric < 1e-12, overlaid < 1e-12


def test_fig1_branches_are_the_four_admissible_ones():
    for sig_l, dl_l, sig_r, dl_r in FIG1_BRANCHES:
        assert (sig_l, dl_l) in ADMISSIBLE[LEFT] and (sig_r, dl_r) in ADMISSIBLE[RIGHT]
    assert len(set(FIG1_BRANCHES)) == 4


def test_degenerate_case_alpha_right_is_pi_minus_alpha_left():
    """Section 2.4 prints 'αL = αR by κgL = −κgR'; with α = arccos(κg/κ) it is αR = π − αL."""
    data = random_stations(30, np.random.default_rng(SEED + 12))
    a_l = evaluate(geo.alpha_of(geo.curvature, geo.geodesic_curvature), data)
    a_r = evaluate(geo.alpha_of(geo.curvature, -geo.geodesic_curvature), data)
    assert np.allclose(a_r, np.pi - a_l)
    # counterexample of the printed statement: κ = 2, κgL = 1
    assert np.isclose(float(geo.alpha_of(2, 1)), np.pi / 3) and np.isclose(float(geo.alpha_of(2, -1)), 2 * np.pi / 3)


def test_degenerate_case_modes_by_branch():
    """Symmetric mode D_R − r = (I − 2b⊗b)(D_L − r) ⇔ σR = σL; overlaid D_R = D_L ⇔ σR = −σL.
    Fig. 3's caption prints the two lists swapped (ERRATA: Geometry, Fig. 3 caption)."""
    data = random_stations(30, np.random.default_rng(SEED + 13))
    modes = {branch: classify(branch, data) for branch in FIG1_BRANCHES}
    symmetric = tuple(b for b, (sym, _) in modes.items() if sym)
    overlaid = tuple(b for b, (_, over) in modes.items() if over)
    assert set(symmetric) == {(1, -1, 1, 1), (-1, 1, -1, -1)}
    assert set(overlaid) == {(1, -1, -1, -1), (-1, 1, 1, 1)}
    assert all(sym != over for sym, over in modes.values())  # each branch is exactly one mode
    # the printed caption fails at the counterexample κ = 2, κgL = 1, κ' = 0.3, κg' = 0.2
    point = {geo.curvature: np.array([2.0]), geo.geodesic_curvature: np.array([1.0]),
             geo.curvature_derivative: np.array([0.3]), geo.geodesic_curvature_derivative: np.array([0.2])}
    for branch in FIG3_PRINTED_SYMMETRIC:
        assert classify(branch, point) == (False, True)
    for branch in FIG3_PRINTED_OVERLAID:
        assert classify(branch, point) == (True, False)


def test_degenerate_case_modes_symbolically():
    for branch in FIG1_BRANCHES:
        g_l, g_r = degenerate_generators(*branch)
        relation = MIRROR * g_l if branch[2] == branch[0] else g_l
        assert sp.simplify(g_r - relation) == sp.zeros(3, 1)


def test_degenerate_case_normals_follow_section3():
    """Section 3: overlaid n0+ = −n0−, symmetric n0+·n = n0−·n (consistent with σR = ∓σL above)."""
    data = random_stations(10, np.random.default_rng(SEED + 14))
    a_l = geo.alpha_of(geo.curvature, geo.geodesic_curvature)
    a_r = geo.alpha_of(geo.curvature, -geo.geodesic_curvature)
    for sig_l, _, sig_r, _ in FIG1_BRANCHES:
        n_l = sp.Matrix(geo.surface_normal_coefficients(a_l, sig_l))
        n_r = sp.Matrix(geo.surface_normal_coefficients(a_r, sig_r))
        if sig_r == -sig_l:
            assert all(np.allclose(evaluate(e, data), 0) for e in (n_l + n_r))
        else:
            assert np.allclose(evaluate(n_l[1] - n_r[1], data), 0)
