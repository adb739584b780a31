"""Observed orders of convergence: one parametrised test per solver family.

Each case refines a mesh (N = N0·2^k unless it says otherwise), measures errors against a closed form, the
finest mesh, or as successive differences, and asserts the observed order within 0.1 of the theory over the
range that is asymptotic. Where no range is (a round-off floor, boundary layers, a non-smooth active set,
superconvergence), the case's ``note`` gives the measured orders and why, and the case asserts what is honest:
a lower bound, or the order over the part of the range that is asymptotic. Slow cases are marked slow.

Checked where they live: the collocation layer itself (the oscillator, tests/test_collocation.py) and the
arclength continuation (the elastica, tests/test_continuation.py), on which these models are built; the shape
design's forward model (RK4), whose result reports its own order (tests/test_design_shape.py, 4.00). The load
design and fem's reduced models solve the buckling and crease-path problems below.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from test_fold_surfaces import COVERING, build_strips, crease_at, flank_errors  # the flanks' error measures

from symfold import bistrip
from symfold.geometry import fold
from symfold.geometry.crease import crease_from_points
from symfold.geometry.curves import Sampled
from symfold.mechanics import buckling
from symfold.mechanics.intrinsic_curve import EllipseArc
from symfold.mechanics.path import build_continuation
from symfold.mechanics.reference_curve import from_planar
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.reproduce.geometry import general_case_spec, isometry_study


@dataclasses.dataclass(frozen=True)
class Case:
    """A refinement study: ``run()`` -> (mesh sizes, errors); the orders asserted against ``theory``.

    ``asymptotic`` is the first of the orders that must be within ``within`` of the theory (all by default);
    ``low``/``high`` bound every observed order where the theory is not reached (say why in ``note``)."""

    run: object
    theory: float
    note: str
    asymptotic: int = 0  # the orders from this index on (-1: the last) are the asymptotic range
    within: float = 0.1
    low: float | None = None
    high: float | None = None
    largest_error: float | None = None  # the last error is below this (the study reaches a useful accuracy)
    slow: bool = False  # marked slow (the suite runs it too; each slow case well under 30 s on one core)


def observed_orders(sizes, errors) -> np.ndarray:
    """log(e_k / e_k+1) / log(N_k+1 / N_k) of successive errors."""
    sizes, errors = np.asarray(sizes, float), np.asarray(errors, float)
    return np.log(errors[:-1] / errors[1:]) / np.log(sizes[1:] / sizes[:-1])


def successive_differences(sizes, values):
    """The sizes and |v_k+1 − v_k| of a study without a reference (each difference is the coarser mesh's error to
    leading order when the order is above 1)."""
    return sizes[:-1], np.max(np.abs(np.diff(np.asarray(values, float), axis=0)).reshape(len(sizes) - 1, -1), axis=1)


def against_finest(sizes, values):
    """The sizes but the last and max |v_k − v_finest| (the finest mesh taken as the reference)."""
    values = np.asarray(values, float).reshape(len(sizes), -1)
    return sizes[:-1], np.max(np.abs(values[:-1] - values[-1]), axis=1)


def cases(family: dict) -> list:
    """The family's case names as pytest parameters, the slow ones marked."""
    return [pytest.param(name, marks=[pytest.mark.slow] if case.slow else []) for name, case in family.items()]


def check(case: Case):
    sizes, errors = case.run()
    orders = observed_orders(sizes, errors)
    message = f"errors {np.array2string(np.asarray(errors), precision=3)}, orders {np.round(orders, 3)}: {case.note}"
    if case.low is None and case.high is None:
        assert np.all(np.abs(orders[case.asymptotic:] - case.theory) < case.within), message
    else:
        assert np.all(orders[case.asymptotic:] > (case.theory - case.within if case.low is None else case.low)), message
        assert case.high is None or np.all(orders[case.asymptotic:] < case.high), message
    if case.largest_error is not None:
        assert errors[-1] < case.largest_error, message
    return orders


# ---------------------------------------------------------------------------------------------------- geometry
def _triangulation_isometry():
    spec = general_case_spec()
    rows = isometry_study(spec, spec.branches[1], levels=(25, 50, 100, 200))
    return [row["stations"] for row in rows], [row["max_edge_length_error"] for row in rows]


def _parabola_arclength(x):
    return 0.5 * (x * math.sqrt(1 + x * x) + math.asinh(x))


def _spline_curvature():
    """y = x²/2 sampled at 24 ... 192 points, κ(s) = (1 + x²)^-3/2 checked on the middle 80% of the length."""
    length = _parabola_arclength(1.5) - _parabola_arclength(-1.0)
    s_check = np.linspace(0.1 * length, 0.9 * length, 161)
    x = np.array([brentq(lambda x, s=s: _parabola_arclength(x) - _parabola_arclength(-1.0) - s, -2.0, 10.0,
                         xtol=1e-15) for s in s_check])
    exact = (1 + x**2) ** -1.5
    counts = (24, 48, 96, 192)
    errors = []
    for count in counts:
        samples = np.linspace(-1.0, 1.5, count)
        errors.append(np.max(np.abs(Sampled(np.c_[samples, samples**2 / 2]).curvature(s_check) - exact)))
    return counts, errors


def _helix_torsion():
    a, c = 2.0, 0.5
    counts = (20, 40, 80)
    t = [np.linspace(0, 3 * math.pi, n) for n in counts]
    errors = [np.max(np.abs(crease_from_points(np.c_[a * np.cos(u), a * np.sin(u), c * u], stations=60).torsion
                            - c / (a * a + c * c))) for u in t]
    return counts, errors


@functools.lru_cache(maxsize=1)
def _flank_study():
    """Max over the four flanks of (isometry, normal variation along generators, κg error) as the crease's
    stations double (40 ... 320 intervals; 12 points a generator): tests/test_fold_surfaces.py's measures."""
    left, left_outer, right, right_outer = build_strips()
    intervals, rows = (40, 80, 160, 320), []
    for n in intervals:
        crease = crease_at(n + 1, left.length)
        flanks = [f for c in fold.fold_all(crease, left, left_outer, right, right_outer, COVERING,
                                           points_per_generator=12) for f in (c.left, c.right)]
        assert len({(f.side, f.sigma) for f in flanks}) == 4
        rows.append(np.max([flank_errors(f, crease.s) for f in flanks], axis=0))
    return intervals, np.array(rows)


def _flank(column):
    return lambda: (_flank_study()[0], _flank_study()[1][:, column])


GEOMETRY = {
    "flank_isometry": Case(
        _flank(0), 3.0,
        "edge lengths of the built flanks, folded vs flat: O(h³) (the first fundamental forms and their first "
        "derivatives agree; the second enters |ΔD|² at O(h⁴) on edges of length O(h)); measured 3.00, 3.00, 3.00",
        largest_error=1e-7),
    "flank_normal_along_generators": Case(
        _flank(1), 2.0, "the normal's variation along each generator (developability): O(h²); measured 1.80, 1.90, "
        "1.95, approaching 2 from below (the last order is asserted)", asymptotic=-1, largest_error=2e-5),
    "flank_crease_geodesic_curvature": Case(
        _flank(2), 2.0, "the crease's κg on the built surface by central differences: O(h²); measured 2.00, 2.00, 2.00",
        largest_error=1e-4),
    "triangulation_isometry": Case(
        _triangulation_isometry, 3.0,
        "edge lengths folded vs flat as stations (25 ... 200) and generator points double: O(h³) (the second "
        "fundamental form enters |ΔD|² at O(h⁴) on edges of length O(h)); measured 3.09, 3.04, 3.02"),
    "sampled_spline_curvature": Case(
        _spline_curvature, 4.0,
        "quintic interpolating spline on 24 ... 192 samples, κ a second derivative: O(h⁴) away from the not-a-knot "
        "ends; measured 5.84, 4.16, 3.97 (the coarse samples not yet asymptotic: the last order is)", asymptotic=-1),
    "sampled_helix_torsion": Case(
        _helix_torsion, 3.0,
        "torsion, a third derivative of the quintic spline on 20, 40, 80 samples of a helix: O(h³) is the bound; "
        "measured 4.03, 4.04 (superconvergent, τ constant along the helix), so ≥ 3 − 0.1 is asserted", low=2.9),
}


@pytest.mark.parametrize("name", cases(GEOMETRY))
def test_geometry_orders(name):
    check(GEOMETRY[name])


# ---------------------------------------------------------------------------------------------------- buckling
def _buckling(mode, degree, sizes, curve=None, width=0.0, scheme="legendre"):
    """Successive differences of c on fixed meshes at one shortening (3e-4): the discretisation error alone."""
    def run():
        return successive_differences(sizes, [
            buckling.critical_load(mode, curve=curve() if curve else None, shortening=3e-4, width=width,
                                   collocation=Collocation(intervals=n, degree=degree, scheme=scheme),
                                   solver=SolverOptions(tol=1e-9, estimate_error=False)).load_coefficient
            for n in sizes])
    return run


def _ellipse():
    return from_planar(EllipseArc(1.5, 1.0), kind="ellipse")


BUCKLING = {
    "symmetric_legendre3": Case(
        _buckling("symmetric", 3, (4, 8, 16, 32)), 6.0,
        "semicircle, Gauss-Legendre degree 3 (2d = 6) on 4 ... 32 intervals: measured 6.18, 6.00", asymptotic=-1,
        slow=True),
    "circular_legendre3": Case(_buckling("circular", 3, (4, 8, 16, 32)), 6.0,
                               "semicircle, degree 3 on 4 ... 32 intervals: measured 5.97, 5.99", slow=True),
    "overlaid_legendre3": Case(
        _buckling("overlaid", 3, (8, 16, 32, 64)), 6.0,
        "semicircle, degree 3 on 8 ... 64 intervals: measured 6.55, 5.91 (7.02 from 4 to 8: κn → 0 at the pinned "
        "ends and t is weakly determined there, so the coarse meshes are not asymptotic)", asymptotic=-1, slow=True),
    "symmetric_legendre2": Case(_buckling("symmetric", 2, (8, 16, 32, 64)), 4.0,
                                "semicircle, degree 2 (2d = 4) on 8 ... 64 intervals: measured 3.99, 4.00", slow=True),
    **{f"{mode}_radau3": Case(_buckling(mode, 3, (4, 8, 16, 32, 64), scheme="radau"), 5.0,
                              f"semicircle, Gauss-Radau degree 3 (2d − 1 = 5) on 4 ... 64 intervals: measured "
                              f"{measured}", slow=True)
       for mode, measured in (("symmetric", "4.91, 4.97, 4.99"), ("circular", "4.91, 4.97, 4.99"))},
    "symmetric_ellipse_legendre3": Case(
        _buckling("symmetric", 3, (8, 16, 32, 64), curve=_ellipse), 6.0,
        "half ellipse b/a = 2/3 (exact κg(s)), degree 3 on 8 ... 64 intervals: measured 7.10, 6.11, and 6.11 again "
        "from 64 to 128: 0.1 faster than 2d over the whole measurable range (differences down to 2e-10), so "
        "5.9 < p < 6.3 is asserted on the last", asymptotic=-1, low=5.9, high=6.3, slow=True),
    "symmetric_width_legendre3": Case(
        _buckling("symmetric", 3, (4, 8, 16, 32), width=1 / 3), 6.0,
        "the finite-width energy at the paper's ω κg = 1/3, degree 3 on 4 ... 32 intervals: measured 5.76, 5.94",
        asymptotic=-1, largest_error=1e-8, slow=True),
    "overlaid_width_legendre3": Case(
        _buckling("overlaid", 3, (4, 8, 16, 32), width=1 / 3), 6.0,
        "the finite-width overlaid mode at ω κg = 1/3: measured 6.22, then 3.50 where the active crossing rows at "
        "the ends (inequalities, not smooth) take over; the scheme's 6 is not reached, p > 3 is asserted",
        asymptotic=-1, low=3.0, largest_error=5e-6, slow=True),
}


@pytest.mark.parametrize("name", cases(BUCKLING))
def test_buckling_orders(name):
    check(BUCKLING[name])


# ---------------------------------------------------------------------------------------------- the crease path
def _path_load(mode, degree, sizes, shortening):
    def run():
        loads = []
        for n in sizes:
            nlp, continuation = build_continuation(mode, collocation=Collocation(intervals=n, degree=degree))
            relative = shortening / nlp.length  # the NLP's shortening is in units of the crease length
            loads.append(continuation.start(relative, nlp.initial_guess(relative)).load)
        return successive_differences(sizes, loads)
    return run


PATH = {
    "symmetric_legendre2_small": Case(_path_load("symmetric", 2, (4, 8, 16, 32), 0.2), 4.0,
                                      "degree 2 (order 4) at δy = 0.2 on 4 ... 32 intervals: measured 3.94, 3.99",
                                      slow=True),
    "symmetric_legendre2_large": Case(_path_load("symmetric", 2, (4, 8, 16), 0.6), 4.0,
                                      "degree 2 (order 4) at δy = 0.6 on 4, 8, 16 intervals: measured 3.93"),
    "overlaid_legendre3": Case(
        _path_load("overlaid", 3, (6, 12, 24, 48), 0.6), 6.0,
        "degree 3 (order 6) at δy = 0.6 on 6 ... 48 intervals: measured 7.39, 6.82, falling towards 6 from above "
        "(pre-asymptotic down to load differences of 1e-9); 6 − 0.1 < p < 7.5 is asserted", low=5.9, high=7.5,
        largest_error=1e-8, slow=True),
}


@pytest.mark.parametrize("name", cases(PATH))
def test_crease_path_orders(name):
    check(PATH[name])


# ----------------------------------------------------------------------------------------------------- bistrip
def _bistrip_preset(degree, sizes, **options):
    """Mode 2 (the paper's ends) on fixed meshes against the finest: κ(0), κ(L/2), m12(0), m22(0)."""
    preset = bistrip.MODES[2]

    def run():
        values = []
        for n in sizes:
            r = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                      initial_guess=preset.guess, build_strips=False,
                                      collocation=Collocation(intervals=n, degree=degree),
                                      solver=SolverOptions(estimate_error=False, **options))
            station = preset.parameters.length / 2
            values.append([r.curvature[0], np.interp(station, r.s, r.curvature), r.m12[0], r.m22[0]])
        return against_finest(sizes, values)
    return run


GENERIC = dataclasses.replace(bistrip.BistripParameters(), geodesic_curvatures=(0.3, -0.27), length=8.26,
                              bending_stiffness=(1.0, 1.3), torsional_stiffness=(0.9, 1.1), rest_curvatures=(0.02, 0.0))


def _bistrip_ends(ends, sizes):
    """Pinned or clamped ends under load 0.3, degree 3, against the finest: the shortening, κ(0), |M(0)|."""
    def run():
        values = []
        for n in sizes:
            r = bistrip.solve_bistrip(None, parameters=GENERIC, ends=ends, load=0.3, build_strips=False,
                                      collocation=Collocation(intervals=n, degree=3),
                                      solver=SolverOptions(solver_tol=1e-12, estimate_error=False))
            values.append([r.shortening, r.curvature[0], np.linalg.norm(r.end_moments[0])])
        return against_finest(sizes, values)
    return run


BISTRIP = {
    "paper_ends_legendre3": Case(
        _bistrip_preset(3, (10, 20, 40, 160)), 6.0,
        "mode 2, degree 3 at the mesh points (2d = 6) on 10, 20, 40 against 160 intervals: measured 5.88, 5.99 "
        "(10.95 from 5 to 10 intervals, the free-end boundary layers not yet resolved)", asymptotic=-1,
        largest_error=1e-9, slow=True),
    "paper_ends_legendre5": Case(
        _bistrip_preset(5, (4, 6, 8, 64), solver_tol=1e-12), 10.0,
        "mode 2, degree 5 (the presets' scheme, 2d = 10) on 4, 6, 8 against 64 intervals: measured 9.51, 11.18 "
        "(errors 2.0e-8, 4.3e-10, 1.7e-11); from 12 intervals on the error stays at 3e-13, the round-off floor "
        "(residual 1e-13), so no finer range is asymptotic and 9 < p < 12.5 is asserted", low=9.0, high=12.5,
        largest_error=1e-10),
    **{f"{ends}_ends_legendre3": Case(
        _bistrip_ends(ends, (16, 32, 64, 128)), 6.0,
        f"{ends} ends under load 0.3, degree 3 on 16, 32, 64 against 128 intervals: measured {measured}, "
        "approaching 2d = 6 from below (5.0-6.1 on 4 ... 32 against 64)", asymptotic=-1, largest_error=1e-10,
        slow=True) for ends, measured in (("pinned", "5.88, 5.99"), ("clamped", "5.79, 5.97"))},
}


@pytest.mark.parametrize("name", cases(BISTRIP))
def test_bistrip_orders(name):
    check(BISTRIP[name])


def test_the_check_fails_on_a_wrong_order():
    """The harness itself: errors of h² pass as order 2 and fail as 3; bounds, the asymptotic range and the
    largest error are applied."""
    sizes = (4, 8, 16, 32)
    quadratic = lambda: (sizes, [1.0 / n**2 for n in sizes])  # noqa: E731
    assert np.allclose(check(Case(quadratic, 2.0, "exact h²")), 2.0)
    pre_asymptotic = lambda: (sizes, [1.0 / 4**3, 1.0 / 8**3, 1.0 / 8**3 / 4, 1.0 / 8**3 / 16])  # noqa: E731
    check(Case(pre_asymptotic, 2.0, "3 then 2", asymptotic=1))
    for wrong in (Case(quadratic, 3.0, "not h³"), Case(quadratic, 2.0, "above", low=2.5),
                  Case(quadratic, 2.0, "below", low=1.0, high=1.5), Case(pre_asymptotic, 2.0, "3 first"),
                  Case(quadratic, 2.0, "too large", largest_error=1e-4)):
        with pytest.raises(AssertionError):
            check(wrong)
