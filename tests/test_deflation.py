"""Deflated Newton (symfold.numerics.deflation) on small systems whose roots are known."""
import numpy as np
import pytest
import scipy.sparse as sparse

from symfold.numerics.deflation import Deflation, deflated_newton, find_solutions

#: x² + y² = 5, x y = 2: the roots (1, 2), (2, 1), (−1, −2), (−2, −1)
ROOTS = {(1.0, 2.0), (2.0, 1.0), (-1.0, -2.0), (-2.0, -1.0)}


def circle_and_hyperbola(w):
    x, y = w
    return np.array([x * x + y * y - 5.0, x * y - 2.0]), sparse.csc_matrix([[2 * x, 2 * y], [y, x]])


def test_the_deflated_step_is_the_newton_step_of_the_deflated_system():
    """Sherman–Morrison step against the product-rule Jacobian M F_w + F ∇Mᵀ, itself against differences."""
    deflation = Deflation(weights=np.array([1.0, 3.0])).with_solution([1.0, 2.0]).with_solution([-2.0, -1.0])
    w = np.array([0.7, 0.4])
    F, J = circle_and_hyperbola(w)
    d = sparse.linalg.spsolve(J, -F)
    delta = deflation.step(w, d)
    value, _ = deflation.factors(w)
    operator = deflation.jacobian(w, F, J)
    assert np.allclose(operator @ delta, -value * F, rtol=1e-12, atol=1e-12)

    def G(v):
        return deflation.factors(v)[0] * circle_and_hyperbola(v)[0]

    h = 1e-6
    columns = [(G(w + h * e) - G(w - h * e)) / (2 * h) for e in np.eye(2)]
    assert np.allclose(np.column_stack(columns), operator @ np.eye(2), rtol=1e-7)


def test_deflation_finds_every_root_from_one_start():
    """Plain Newton from (1.3, 0.1) finds one root; deflating each one found finds all four."""
    start = np.array([1.3, 0.1])
    plain = deflated_newton(circle_and_hyperbola, start, Deflation())
    assert plain.success
    search = find_solutions(circle_and_hyperbola, [("start", start)], deflation=Deflation(power=2.0, shift=1.0))
    found = {tuple(np.round(w, 9)) for w in search.solutions}
    assert found == ROOTS
    for w in search.solutions:
        assert np.max(np.abs(circle_and_hyperbola(w)[0])) <= 1e-10
    assert search.origins == ["start"] * 4
    assert search.attempts[-1]["found"] is None  # the search ended on a failed deflated solve


def test_without_the_shift_the_iteration_runs_away_or_stalls():
    """σ = 0: G = F / Π‖w − w*‖² has a zero at infinity; the shifted operator (σ = 1) keeps the search finite.
    Both may find different numbers of roots, but never one twice and never a point that is not a root."""
    start = np.array([1.3, 0.1])
    for shift in (0.0, 1.0):
        search = find_solutions(circle_and_hyperbola, [("start", start)], deflation=Deflation(shift=shift))
        found = [tuple(np.round(w, 9)) for w in search.solutions]
        assert len(set(found)) == len(found) and set(found) <= ROOTS


def test_a_deflated_root_is_not_returned_again():
    deflation = Deflation().with_solution([1.0, 2.0])
    solve = deflated_newton(circle_and_hyperbola, np.array([1.0, 2.0]) + 1e-3, deflation)
    assert not (solve.success and np.allclose(solve.w, [1.0, 2.0], atol=1e-6))


def test_bounds_are_kept_and_bad_operators_refused():
    search = find_solutions(circle_and_hyperbola, [("start", np.array([1.3, 0.1]))], lower=np.array([0.0, 0.0]))
    assert {tuple(np.round(w, 9)) for w in search.solutions} <= {(1.0, 2.0), (2.0, 1.0)}
    assert all(np.all(w >= 0) for w in search.solutions)
    with pytest.raises(ValueError, match="power"):
        Deflation(power=0.5)
    with pytest.raises(ValueError, match="shift"):
        Deflation(shift=-1.0)


def test_a_point_next_to_a_deflated_solution_is_that_solution_without_overflow():
    # d^-p beyond the largest float: M = ∞ with a zero gradient, as at the solution itself (was ∞ with a NaN
    # gradient, and an overflow warning)
    # (a solution at the origin: next to (1, 2), 2 + 1e-200 is 2), and a point so far away that d² overflows
    deflation = Deflation(power=2.0).with_solution([0.0, 0.0])
    with np.errstate(over="raise", divide="raise", invalid="raise"):  # (underflow far away is harmless)
        value, gradient = deflation.factors(np.array([0.0, 1e-200]))
        assert value == np.inf and np.array_equal(gradient, np.zeros(2))
        value, gradient = deflation.factors(np.array([0.0, 1e-100]))  # M = 1e200 + 1: still finite
        assert value == pytest.approx(1e200) and gradient == pytest.approx([0.0, -2e100])
        value, gradient = deflation.factors(np.array([3e200, 4e200]))
        assert value == 1.0 and np.all(np.isfinite(gradient))
