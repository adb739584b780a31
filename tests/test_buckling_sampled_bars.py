"""The error bar of ``critical_load`` on sampled curves bounds the error against a fine mesh (issue 29)."""
import pytest

from symfold.mechanics import buckling
from symfold.mechanics.reference_curve import parse_curve
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.sweep.targets import half_ellipse


@pytest.mark.parametrize("mode, aspect", [("symmetric", 1.25), ("overlaid", 1.625)])
def test_the_bar_bounds_the_error_against_64_intervals(mode, aspect):
    # symmetric 1.25: the meshes 2, 4, 8 change direction (c_4 - c_2 < 0 < c_8 - c_4) and once gave an order 6.6,
    # a bar 5.0e-7 under the error 3.35e-6; overlaid 1.625: the order 7.5 of 4, 8, 16 fell to 3.9 on 8, 16, 32
    curve = parse_curve(half_ellipse(aspect))
    result = buckling.critical_load(mode, curve=curve, solver=SolverOptions(tol=1e-6))
    reference = buckling.critical_load(mode, curve=curve, collocation=Collocation(intervals=64),
                                       solver=SolverOptions(tol=1e-8))
    assert result.tolerance_met
    error = abs(result.load_coefficient - reference.load_coefficient)
    assert error <= result.load_coefficient_error + reference.load_coefficient_error
    assert reference.load_coefficient_error < 0.1 * result.load_coefficient_error  # the reference is the finer one


def test_a_change_of_direction_confirms_no_order():
    # differences of alternating sign are not the asymptotic range: the bar is the last difference itself
    curve = parse_curve(half_ellipse(1.25))
    result = buckling.critical_load("symmetric", curve=curve, solver=SolverOptions(tol=1e-6))
    info = result.error_budget["discretisation_estimate"]
    assert not info["order_verified"] and info["order_used"] == 1.0
    assert result.error_budget["discretisation"] == pytest.approx(info["difference"])
