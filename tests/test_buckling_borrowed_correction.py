"""A chain's finer meshes solved at one shortening with a coarser mesh's δ², δ³ terms (issue 29): the derivation,
when a correction is borrowed, and the loads of a chain against both shortenings and a 64-interval reference."""
from types import SimpleNamespace

import pytest

from symfold.derivations import buckling_extrapolation
from symfold.generated import buckling_extrapolation as generated
from symfold.mechanics import borrowed_correction as borrowing
from symfold.mechanics import buckling
from symfold.mechanics.reference_curve import parse_curve
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.sweep.targets import half_ellipse


def test_the_single_shortening_load_is_exact_for_cubics_sharing_their_quadratic_and_cubic_terms():
    assert buckling_extrapolation.correction_is_the_coarse_meshs_defect()
    beta, gamma, h = 2.1, 0.7, 0.01

    def cubic(P, alpha):
        return (lambda d: P + alpha * d + beta * d**2 + gamma * d**3,
                lambda d: alpha + 2 * beta * d + 3 * gamma * d**2)

    coarse, coarse_slope = cubic(0.81, -1.3)
    fine, fine_slope = cubic(0.8, -1.1)  # another P and α: another mesh of the same point
    correction = float(generated.shortening_correction()(h, coarse(h), coarse_slope(h), coarse(h / 2),
                                                         coarse_slope(h / 2)))
    assert correction == pytest.approx(beta * h**2 + 2 * gamma * h**3, abs=1e-15)
    load = float(generated.single_shortening_load()(h, fine(h), fine_slope(h), correction))
    assert abs(load - 0.8) < 1e-14


def _mesh(intervals, correction, h=1e-3, bias=1e-12):
    return SimpleNamespace(intervals=intervals, correction=correction, shortening_bias=bias,
                           first=SimpleNamespace(shortening=h))


def test_a_correction_is_borrowed_only_when_its_changes_halve_and_its_part_is_small():
    meshes = [_mesh(4, 1.0e-6), _mesh(8, 1.1e-6), _mesh(16, 1.101e-6)]
    borrowed = borrowing.borrowed_correction(meshes, scale=1.0, allowed=1e-6)
    assert borrowed.correction == 1.101e-6 and borrowed.change == pytest.approx(1e-9)
    # later single-shortening meshes (no correction of their own) borrow the same
    assert borrowing.borrowed_correction(meshes + [_mesh(32, None)], 1.0, 1e-6) == borrowed
    assert borrowing.borrowed_correction(meshes[:2], 1.0, 1e-6) is None  # two meshes: no change to compare
    growing = [_mesh(4, 1.0e-6), _mesh(8, 1.001e-6), _mesh(16, 1.1e-6)]
    assert borrowing.borrowed_correction(growing, 1.0, 1e-6) is None
    assert borrowing.borrowed_correction(meshes, 1.0, 1e-8) is None  # 2.25 x 1e-9 above a tenth of 1e-8
    moved = meshes[:2] + [_mesh(16, 1.101e-6, h=0.93e-3)]  # a retried solve at another shortening
    assert borrowing.borrowed_correction(moved, 1.0, 1e-6) is None
    coefficient, bias = borrowed.load(1e-3, 0.8, -1.1, scale=0.5)
    assert coefficient == pytest.approx(0.5 * (0.8 + 1.1e-3 + 1.101e-6))
    assert bias == pytest.approx(1e-12 + 2.25 * 0.5e-9)
    with pytest.raises(ValueError, match="shortening"):
        borrowed.load(2e-3, 0.8, -1.1, scale=0.5)


def _chain(mode, aspects):
    start = buckling.ChainStart()
    return [buckling.critical_load(mode, curve=parse_curve(half_ellipse(a)), solver=SolverOptions(tol=1e-6),
                                   chain_start=start) for a in aspects]


@pytest.mark.parametrize("mode, aspects", [("overlaid", (1.49, 1.5)), ("symmetric", (0.54, 0.55))])
def test_a_chain_borrows_and_its_bars_bound_the_error(mode, aspects, monkeypatch):
    # overlaid 1.5: the correction's change 1.1e-8 (4 to 8 intervals); symmetric 0.55: 3.6e-8 (8 to 16), the
    # largest measured on the half ellipses
    borrowed = _chain(mode, aspects)[-1]
    assert borrowed.tolerance_met and borrowed.error_budget["single_shortening_meshes"]
    monkeypatch.setattr(borrowing, "BORROW_SHARE", 0.0)  # every mesh at both shortenings
    both = _chain(mode, aspects)[-1]
    assert not both.error_budget["single_shortening_meshes"]
    assert abs(borrowed.load_coefficient - both.load_coefficient) <= borrowed.load_coefficient_error \
        + both.load_coefficient_error
    reference = buckling.critical_load(mode, curve=parse_curve(half_ellipse(aspects[-1])),
                                       collocation=Collocation(intervals=64), solver=SolverOptions(tol=1e-8))
    assert abs(borrowed.load_coefficient - reference.load_coefficient) <= borrowed.load_coefficient_error \
        + reference.load_coefficient_error
