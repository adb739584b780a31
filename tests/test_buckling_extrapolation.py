"""The chain's load from λ and dλ/dδ at two shortenings (derivations/buckling_extrapolation.py): exact for cubics,
the slope the KKT factorisation gives equal to a difference quotient, the load the three-shortening one's."""
import math

import numpy as np

from symfold.derivations import buckling_extrapolation
from symfold.generated import buckling_extrapolation as generated
from symfold.mechanics import crease_nlp
from symfold.mechanics.reference_curve import arc_curve


def test_the_derivation_is_exact_for_cubics_and_the_generated_function_agrees():
    assert buckling_extrapolation.exact_for_cubics()
    P, a, b, c, h = 0.8, -1.3, 2.1, 0.7, 0.01

    def lam(d):
        return P + a * d + b * d**2 + c * d**3

    def slope(d):
        return a + 2 * b * d + 3 * c * d**2

    load, removed, weights = generated.hermite_load()(h, lam(h), slope(h), lam(h / 2), slope(h / 2))
    assert abs(float(load) - P) < 1e-14
    assert abs(float(removed) + c * h**3 / 4) < 1e-14  # the cubic's share against the quadratic fit: -γ h³/4
    assert np.allclose(np.asarray(weights).ravel(), [5.0, -4.0])


def test_the_kkt_slope_and_the_load_on_a_mesh():
    nlp = crease_nlp.build_problem("overlaid", arc_curve(180.0), 16)
    h = 6e-4
    solves = [crease_nlp.solve_shortening(nlp, d, derivative=True) for d in (h, h * (1 + 1e-4), h * (1 - 1e-4), h / 2)]
    difference = (solves[1].multiplier - solves[2].multiplier) / (2e-4 * h)
    assert abs(solves[0].multiplier_derivative - difference) <= 1e-6 * abs(difference)
    quarter = crease_nlp.solve_shortening(nlp, h / 4).multiplier
    lam = [solves[0].multiplier, solves[3].multiplier, quarter]
    first, second = 2 * lam[1] - lam[0], 2 * lam[2] - lam[1]
    richardson, bias = (4 * second - first) / 3, abs(second - first) / 3
    load, removed, _ = generated.hermite_load()(h, solves[0].multiplier, solves[0].multiplier_derivative,
                                                solves[3].multiplier, solves[3].multiplier_derivative)
    assert abs(float(load) - richardson) <= bias  # within the three-shortening estimate's own bar
    assert abs(float(removed)) < bias  # and its estimated error smaller
    assert math.isfinite(float(load))
