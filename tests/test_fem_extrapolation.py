"""The width sweep's ω → 0 extrapolation and its error bar (the spread of several estimates), without CalculiX."""
import numpy as np
import pytest

from symfold.fem.report import agreement
from symfold.fem.study import SWEEP_WIDTHS, extrapolate_to_zero_width

# the shell loads of docs/fem.md's width study (S8R 4 x 64, h/ω = 1/30, ν = 0) and `symfold buckle`'s c
OVERLAID = (0.973205, 0.884372, 0.843780, 0.824502, 0.815111), 0.805959
SYMMETRIC = (1.094689, 1.030810, 1.001279, 0.987322, 0.980332), 0.974002


def test_an_exact_quadratic_is_found_and_the_bar_is_the_estimates_spread():
    widths = np.array(SWEEP_WIDTHS)
    result = extrapolate_to_zero_width(widths, 0.8 + 0.44 * widths + 0.3 * widths**2)
    assert result["value"] == pytest.approx(0.8, abs=1e-12)
    estimates = result["estimates"]
    # the degree-1 fit through the narrowest two misses by c2 ω1 ω2 = 0.3/(24·48), the quadratic ones not at all
    assert estimates["degree 1, narrowest 2"] == pytest.approx(0.8 - 0.3 / (24 * 48), abs=1e-12)
    assert estimates["degree 2, narrowest 3"] == pytest.approx(0.8, abs=1e-12)
    assert result["error_estimate"] == pytest.approx(max(abs(v - 0.8) for v in estimates.values()), abs=1e-12)
    assert result["error_estimate"] < 1e-3


def test_the_bar_covers_a_non_polynomial_limit():
    widths = np.array(SWEEP_WIDTHS)
    result = extrapolate_to_zero_width(widths, 0.8 + 0.44 * widths + 0.5 * widths**1.5)
    assert abs(result["value"] - 0.8) <= result["error_estimate"]
    assert 0.9 < result["observed_order"] < 1.2


def test_the_shell_sweep_against_the_reduced_model():
    """Overlaid: the reduced c inside the bar. Symmetric: every estimate (0.97325-0.97362) lies below
    `symfold buckle`'s 0.974002, so the difference (−4.3e-4) stays outside the honest bar and is said so."""
    overlaid = extrapolate_to_zero_width(SWEEP_WIDTHS, OVERLAID[0])
    assert abs(overlaid["value"] - OVERLAID[1]) <= overlaid["error_estimate"] < 5e-4
    symmetric = extrapolate_to_zero_width(SWEEP_WIDTHS, SYMMETRIC[0])
    assert max(symmetric["estimates"].values()) < SYMMETRIC[1]
    assert agreement(symmetric["value"] - SYMMETRIC[1], symmetric["error_estimate"]).startswith("outside the bar")
    assert agreement(overlaid["value"] - OVERLAID[1], overlaid["error_estimate"]) == "within the bar"
    assert len(symmetric["estimates"]) == 7


def test_too_few_widths_give_no_value():
    assert extrapolate_to_zero_width([0.1, 0.05], [1.0, 0.9])["value"] is None
