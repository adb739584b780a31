"""Planar curves (arcs, offsets, sampled splines) and crease construction against closed forms."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from symfold.errors import GeometryError
from symfold.geometry.crease import crease_from_curvature_torsion, crease_from_points
from symfold.geometry.curves import Arc, Offset, PlanarCurve, Sampled, Segment

RNG = np.random.default_rng(20261213)


# ------------------------------------------------------------------------------- arcs and segments
def test_arc_is_a_circle_with_unit_tangent_and_signed_curvature():
    for kappa in (0.7, -1.3):
        arc = Arc(kappa, 4.0, start=(1.0, -2.0), heading=0.4)
        s = np.linspace(0, 4, 41)
        centre = arc.start + np.array([-math.sin(0.4), math.cos(0.4)]) / kappa
        assert np.allclose(np.linalg.norm(arc.point(s) - centre, axis=1), 1 / abs(kappa), atol=1e-13)
        # R' = T by central differences, T' = κg N (signed)
        h = 1e-5
        dR = (arc.point(s + h) - arc.point(s - h)) / (2 * h)
        assert np.allclose(dR, arc.tangent(s), atol=1e-9)
        dT = (arc.tangent(s + h) - arc.tangent(s - h)) / (2 * h)
        assert np.allclose(dT, kappa * arc.normal(s), atol=1e-8)
        assert np.allclose(arc.curvature(s), kappa) and np.allclose(arc.curvature_derivative(s), 0)


def test_straight_arc_and_nearly_straight_arc_match_segment():
    seg = Segment(3.0, start=(0.5, 0.5), heading=1.0)
    s = np.linspace(0, 3, 7)
    expected = np.array([0.5, 0.5]) + s[:, None] * np.array([math.cos(1.0), math.sin(1.0)])
    assert np.allclose(seg.point(s), expected, atol=1e-15)
    nearly = Arc(1e-12, 3.0, start=(0.5, 0.5), heading=1.0)  # no cancellation in the sinc form
    assert np.allclose(nearly.point(s), expected, atol=1e-12)


# ------------------------------------------------------------------------------------- offsets
def test_offset_of_arc_is_concentric_arc():
    arc = Arc(0.5, 3.0)
    for d in (0.4, -0.7):
        off = Offset(arc, d)
        assert off.length == pytest.approx(3.0 * (1 - 0.5 * d), rel=1e-14)
        s = np.linspace(0, off.length, 9)
        centre = np.array([0.0, 2.0])
        assert np.allclose(np.linalg.norm(off.point(s) - centre, axis=1), 2.0 - d, atol=1e-13)
        assert np.allclose(off.curvature(s), 0.5 / (1 - 0.5 * d))
        # arclength parameterisation: |dP/ds| = 1
        h = 1e-6
        speed = np.linalg.norm(off.point(s[1:-1] + h) - off.point(s[1:-1] - h), axis=1) / (2 * h)
        assert np.allclose(speed, 1.0, atol=1e-8)


def test_offset_beyond_radius_of_curvature_is_an_error_naming_the_station():
    with pytest.raises(GeometryError, match=r"distance at s = 0: offset distance 2.5 reaches the centre"):
        Offset(Arc(0.5, 3.0), 2.5)
    # a sampled base whose curvature peaks at x = 0 of the parabola y = x²/2 (κ = 1 there)
    x = np.linspace(-1.5, 1.5, 61)
    base = Sampled(np.c_[x, x ** 2 / 2])
    with pytest.raises(GeometryError) as info:
        Offset(base, 1.2)
    assert info.value.station == pytest.approx(base.length / 2, rel=1e-3)
    Offset(base, 0.8)  # inside the radius of curvature everywhere: fine


def test_offset_of_general_curve_matches_closed_form():
    """Offset of the parabola y = x²/2 by d: points P + d N, curvature κ/(1 − dκ), own arclength."""
    x = np.linspace(-1.0, 1.0, 81)
    base = Sampled(np.c_[x, x ** 2 / 2])
    off = Offset(base, 0.3)
    sb = np.linspace(0, base.length, 13)
    s_own = off._own_arclength(sb)
    # closed form on the parabola: N = (−x, 1)/√(1+x²), κ = (1+x²)^(−3/2)
    p = base.point(sb)
    xs = p[:, 0]
    expected = p + 0.3 * np.c_[-xs, np.ones_like(xs)] / np.sqrt(1 + xs ** 2)[:, None]
    assert np.allclose(off.point(s_own), expected, atol=1e-9)
    k = (1 + xs ** 2) ** -1.5
    assert np.allclose(off.curvature(s_own), k / (1 - 0.3 * k), atol=1e-6)
    # derivatives along the offset's own arclength agree with differences of its curvature
    h = 1e-4
    inner = s_own[1:-1]
    assert np.allclose(off.curvature_derivative(inner),
                       (off.curvature(inner + h) - off.curvature(inner - h)) / (2 * h), atol=1e-5)
    assert np.allclose(off.curvature_second_derivative(inner),
                       (off.curvature_derivative(inner + h) - off.curvature_derivative(inner - h)) / (2 * h), atol=1e-3)
    # the offset's length is ∫(1 − dκ)ds = L − d·(total turning) = L − 0.3·2·atan(1)
    # (to the spline's tangent accuracy ~1e-8; exactly with the spline's own end tangents)
    assert off.length == pytest.approx(base.length - 0.3 * 2 * math.atan(1.0), rel=1e-7)
    t0, t1 = base.tangent([0.0, base.length])
    turning = math.atan2(t0[0] * t1[1] - t0[1] * t1[0], t0 @ t1)
    assert off.length == pytest.approx(base.length - 0.3 * turning, rel=1e-12)


# ------------------------------------------------------------------------------ sampled curves
def _parabola_arclength(x):
    return 0.5 * (x * math.sqrt(1 + x * x) + math.asinh(x))


def _parabola_closed_form(s_values, x0=-1.0):
    """Point, curvature and dκ/ds of y = x²/2 at arclength s from x0."""
    arclength = _parabola_arclength
    xs = np.array([brentq(lambda x, s=s: arclength(x) - arclength(x0) - s, x0 - 1, 10, xtol=1e-15)
                   for s in s_values])
    return np.c_[xs, xs ** 2 / 2], (1 + xs ** 2) ** -1.5, -3 * xs / (1 + xs ** 2) ** 3


def test_sampled_circle_and_parabola_against_closed_forms():
    theta = np.linspace(0.0, 2.5, 40)
    circle = Sampled(np.c_[2 * np.cos(theta), 2 * np.sin(theta)])
    assert circle.length == pytest.approx(5.0, rel=1e-9)
    s = np.linspace(0, circle.length, 23)
    assert np.allclose(circle.point(s), np.c_[2 * np.cos(s / 2), 2 * np.sin(s / 2)], atol=1e-8)
    assert np.allclose(circle.curvature(s), 0.5, atol=1e-4)
    assert np.allclose(circle.curvature_derivative(s), 0.0, atol=1e-3)
    x = np.linspace(-1.0, 1.5, 100)
    parabola = Sampled(np.c_[x, x ** 2 / 2])
    s = np.linspace(0, parabola.length, 17)
    p, k, dk = _parabola_closed_form(s)
    assert np.allclose(parabola.point(s), p, atol=1e-8)
    assert np.allclose(parabola.curvature(s), k, atol=1e-5)
    assert np.allclose(parabola.curvature_derivative(s), dk, atol=1e-3)
    # κg'' against differences of the closed-form κg' (interior stations)
    h = 1e-4
    _, _, dk_plus = _parabola_closed_form(s[2:-2] + h)
    _, _, dk_minus = _parabola_closed_form(s[2:-2] - h)
    assert np.allclose(parabola.curvature_second_derivative(s[2:-2]), (dk_plus - dk_minus) / (2 * h), atol=5e-3)
    # clockwise traversal gives negative geodesic curvature
    reverse = Sampled(np.c_[x, x ** 2 / 2][::-1])
    assert np.allclose(reverse.curvature(reverse.length - s), -k, atol=1e-5)


def test_sampled_spline_length_converges_beyond_the_curvature():
    """The length of the quintic spline (quadrature + O(h⁶)) falls faster than h⁴ as the samples double; the
    curvature's O(h⁴) is in tests/test_convergence_orders.py."""
    length = _parabola_arclength(1.5) - _parabola_arclength(-1.0)
    length_errors = []
    for count in (24, 48, 96, 192):
        x = np.linspace(-1.0, 1.5, count)
        length_errors.append(abs(Sampled(np.c_[x, x ** 2 / 2]).length - length))
    assert length_errors[-1] < 1e-13 and np.all(np.diff(np.log(length_errors)) < -4)


def test_sampled_smoothing_recovers_noisy_circle():
    theta = np.linspace(0.0, 3.0, 200)
    noisy = np.c_[np.cos(theta), np.sin(theta)] + 1e-4 * RNG.standard_normal((200, 2))
    curve = Sampled(noisy, smoothing=200 * 2 * 1e-8, degree=5)
    s = np.linspace(0.2, curve.length - 0.2, 30)
    assert np.allclose(curve.curvature(s), 1.0, atol=0.05)
    assert curve.length == pytest.approx(3.0, rel=1e-3)


def test_sampled_bad_points():
    with pytest.raises(GeometryError, match="points 2 and 3 coincide"):
        Sampled([[0, 0], [1, 0], [2, 1], [2, 1], [3, 3], [4, 4]])
    with pytest.raises(GeometryError, match="sampled point 1 is not finite"):
        Sampled([[0, 0], [1, np.nan], [2, 1], [3, 3]])
    with pytest.raises(GeometryError, match="at least 4"):
        Sampled([[0, 0], [1, 1]])


# ---------------------------------------------------------------------------- ray intersections
def _circle_line(origins, directions, centre, radius):
    """Smallest positive root of |o + u d − c| = ρ (closed form, loop for clarity)."""
    out = []
    for o, d in zip(origins, directions):
        rel = o - centre
        a, b, c = d @ d, d @ rel, rel @ rel - radius ** 2
        disc = b * b - a * c
        roots = sorted(r for r in ((-b - math.sqrt(disc)) / a,
                                   (-b + math.sqrt(disc)) / a) if r > 0) if disc >= 0 else []
        out.append(roots[0] if roots else np.nan)
    return np.array(out)


@pytest.mark.parametrize("kind", ["arc", "arc-generic", "sampled", "offset-of-sampled"])
def test_intersect_rays_against_circle_line_intersections(kind):
    radius = 2.0
    arc = Arc(1 / radius, radius * 1.5 * math.pi, start=(radius, 0.0), heading=math.pi / 2)  # 270° arc about 0
    if kind == "arc":
        curve, call = arc, arc.intersect_rays
    elif kind == "arc-generic":
        curve, call = arc, lambda o, d: PlanarCurve.intersect_rays(arc, o, d)
    elif kind == "sampled":
        theta = np.linspace(0, 1.5 * math.pi, 80)
        curve = Sampled(np.c_[radius * np.cos(theta), radius * np.sin(theta)])
        call = curve.intersect_rays
    else:
        theta = np.linspace(0, 1.5 * math.pi, 80)
        curve = Offset(Sampled(np.c_[2.5 * np.cos(theta), 2.5 * np.sin(theta)]), 0.5)  # circle of radius 2
        call = curve.intersect_rays
    origins = RNG.uniform(-1.2, 1.2, (300, 2))
    angles = RNG.uniform(0, 2 * math.pi, 300)
    directions = np.c_[np.cos(angles), np.sin(angles)] * RNG.uniform(0.5, 2.0, (300, 1))
    u, s = call(origins, directions)
    expected = _circle_line(origins, directions, np.zeros(2), radius)
    hit = origins + expected[:, None] * directions
    phi = np.mod(np.arctan2(hit[:, 1], hit[:, 0]), 2 * math.pi)
    on_arc = phi <= 1.5 * math.pi
    margin = np.minimum(phi, 1.5 * math.pi - phi) > 1e-6  # skip rays through the arc's ends
    tol = 1e-10 if kind.startswith("arc") else 1e-6
    assert np.allclose(u[on_arc & margin], expected[on_arc & margin], atol=tol)
    assert np.allclose(s[on_arc & margin], radius * phi[on_arc & margin], atol=tol * 10)
    assert np.all(np.isnan(u[~on_arc & margin])) and np.all(np.isnan(s[~on_arc & margin]))
    # the intersection point is on the curve
    good = on_arc & margin
    assert np.allclose(origins[good] + u[good, None] * directions[good], curve.point(s[good]), atol=tol * 10)


@pytest.mark.parametrize("kind", ["arc", "sampled"])
def test_intersect_rays_from_outside_take_the_nearer_crossing(kind):
    """Rays from outside a circle cross it twice (or miss it): the smaller positive u is returned."""
    radius = 2.0
    if kind == "arc":
        curve = Arc(1 / radius, radius * 1.5 * math.pi, start=(radius, 0.0), heading=math.pi / 2)
    else:
        theta = np.linspace(0, 1.5 * math.pi, 80)
        curve = Sampled(np.c_[radius * np.cos(theta), radius * np.sin(theta)])
    phi = RNG.uniform(0, 2 * math.pi, 400)
    origins = 3.5 * np.c_[np.cos(phi), np.sin(phi)]
    aim = RNG.uniform(-1.0, 1.0, (400, 2))  # towards points near the centre, some missing the circle
    directions = aim - origins
    u, s = curve.intersect_rays(origins, directions)
    expected = _circle_line(origins, directions, np.zeros(2), radius)
    # distance of each ray's line from the centre: skip near-grazing rays (|distance − radius| < 1e-3)
    distance = np.abs(_cross_z(directions, -origins)) / np.linalg.norm(directions, axis=1)
    hit = origins + np.nan_to_num(expected)[:, None] * directions
    angle = np.mod(np.arctan2(hit[:, 1], hit[:, 0]), 2 * math.pi)
    clear = (np.abs(distance - radius) > 1e-3) & ((angle < 1.5 * math.pi - 1e-6) & (angle > 1e-6) | np.isnan(expected))
    first_on_arc = np.isfinite(expected) & (angle <= 1.5 * math.pi)
    assert np.count_nonzero(clear & first_on_arc) > 100
    assert np.allclose(u[clear & first_on_arc], expected[clear & first_on_arc], atol=1e-8)
    assert np.all(np.isnan(u[clear & np.isnan(expected)]))


def _cross_z(a, b):
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def test_intersect_rays_misses_parallel_and_backward_rays():
    seg = Segment(2.0, start=(0.0, 1.0))
    u, s = seg.intersect_rays([[0.5, 0.0], [0.5, 0.0], [0.5, 0.0], [3.0, 0.0], [0.5, 2.0]],
                              [[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0], [0.0, 1.0]])
    assert u[0] == pytest.approx(1.0) and s[0] == pytest.approx(0.5)
    assert np.all(np.isnan(u[1:])) and np.all(np.isnan(s[1:]))
    # the generic search agrees
    u2, s2 = PlanarCurve.intersect_rays(seg, [[0.5, 0.0], [0.5, 0.0]], [[0.3, 1.0], [1.0, 0.0]])
    assert u2[0] == pytest.approx(1.0, abs=1e-12) and s2[0] == pytest.approx(0.8, abs=1e-12) and np.isnan(u2[1])


# ------------------------------------------------------------------------------------- creases
def _helix(a, c, count, turns=1.5):
    t = np.linspace(0, 2 * math.pi * turns, count)
    return np.c_[a * np.cos(t), a * np.sin(t), c * t]


def test_crease_from_points_helix_closed_form():
    a, c = 2.0, 0.5
    crease = crease_from_points(_helix(a, c, 80), stations=101)
    kappa, tau = a / (a * a + c * c), c / (a * a + c * c)
    assert crease.s[-1] == pytest.approx(2 * math.pi * 1.5 * math.hypot(a, c), rel=1e-8)
    # tolerances ~3× the measured maxima (4.5e-5, 6.2e-5, 4.8e-4: the spline's end stations)
    assert np.allclose(crease.curvature, kappa, atol=1.5e-4)
    assert np.allclose(crease.torsion, tau, atol=2e-4)
    assert np.allclose(crease.curvature_derivative, 0, atol=1.5e-3)
    frame = np.stack([crease.tangent, crease.normal, crease.binormal], axis=1)
    assert np.allclose(np.einsum("nij,nkj->nik", frame, frame), np.eye(3), atol=1e-12)
    # the principal normal of a helix points at its axis
    radial = -crease.position[:, :2] / np.linalg.norm(crease.position[:, :2], axis=1)[:, None]
    assert np.allclose(crease.normal[:, :2], radial, atol=1e-5) and np.allclose(crease.normal[:, 2], 0, atol=1e-5)


def test_crease_from_points_twisted_cubic_curvature_torsion_and_derivative():
    """r = (t, t², t³): κ = |r'×r''|/|r'|³, τ = 3/(9t⁴ + 9t² + 1), κ' from the closed form."""
    t = np.linspace(-1.0, 1.0, 120)
    crease = crease_from_points(np.c_[t, t ** 2, t ** 3], stations=41)
    # recover t at each station from x = t
    tt = crease.position[:, 0]
    speed = np.sqrt(1 + 4 * tt ** 2 + 9 * tt ** 4)
    cross = np.sqrt(36 * tt ** 4 + 36 * tt ** 2 + 4)
    kappa = cross / speed ** 3
    # tolerances ~3× the measured maxima (6.7e-6, 1.4e-3, 2.9e-4, at the end stations)
    assert np.allclose(crease.curvature, kappa, atol=2e-5)
    assert np.allclose(crease.curvature[1:-1], kappa[1:-1], atol=1e-6)
    assert np.allclose(crease.torsion, 3 / (9 * tt ** 4 + 9 * tt ** 2 + 1), atol=4e-3)
    h = 1e-6

    def kappa_of(x):
        return np.sqrt(36 * x ** 4 + 36 * x ** 2 + 4) / np.sqrt(1 + 4 * x ** 2 + 9 * x ** 4) ** 3

    dkappa_ds = (kappa_of(tt + h) - kappa_of(tt - h)) / (2 * h) / speed
    assert np.allclose(crease.curvature_derivative, dkappa_ds, atol=1e-3)


def test_crease_from_points_inflection_names_the_station():
    x = np.linspace(0.5, 2 * math.pi - 0.5, 60)
    points = np.c_[x, np.sin(x), np.zeros_like(x)]  # planar S-curve: κ = 0 at x = π
    with pytest.raises(GeometryError, match=r"crease.points at s = .*inflection") as info:
        crease_from_points(points, stations=50)
    from scipy.integrate import quad

    arclength_to_pi = quad(lambda v: math.sqrt(1 + math.cos(v) ** 2), 0.5, math.pi)[0]
    assert info.value.station == pytest.approx(arclength_to_pi, abs=0.02)


def test_crease_from_curvature_torsion_functions_and_samples():
    length = 5.0
    crease = crease_from_curvature_torsion(lambda s: 1.0 + 0.3 * np.sin(s), lambda s: 0.2 * np.cos(s), length, 51)
    assert np.allclose(crease.curvature, 1.0 + 0.3 * np.sin(crease.s), atol=1e-14)
    assert np.allclose(crease.torsion, 0.2 * np.cos(crease.s), atol=1e-14)
    assert np.allclose(crease.curvature_derivative, 0.3 * np.cos(crease.s), atol=1e-12)  # complex step
    # the curve's own curvature (second differences of the positions) matches κ
    from_points = crease_from_points(crease.position, stations=51)
    assert np.allclose(from_points.curvature[5:-5], crease.curvature[5:-5], atol=1e-4)
    assert np.allclose(from_points.torsion[5:-5], crease.torsion[5:-5], atol=1e-3)
    grid = np.linspace(0, length, 200)
    sampled = crease_from_curvature_torsion(1.0 + 0.3 * np.sin(grid), 0.2 * np.cos(grid), length, 51)
    assert np.allclose(sampled.position, crease.position, atol=1e-6)
    assert np.allclose(sampled.curvature_derivative, 0.3 * np.cos(crease.s), atol=1e-5)


def test_crease_from_curvature_torsion_inflection_and_bad_values():
    with pytest.raises(GeometryError, match=r"crease.curvature at s = 1.57.*inflection"):
        crease_from_curvature_torsion(lambda s: np.cos(s), lambda s: 0 * s, 3.0, 31)
    with pytest.raises(GeometryError, match="torsion is not finite"), np.errstate(divide="ignore"):
        crease_from_curvature_torsion(lambda s: 1 + 0 * s, lambda s: 1 / (s - 1.5), 3.0, 31)
