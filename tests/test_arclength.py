"""Pseudo-arclength continuation of square systems (symfold.numerics.arclength) on problems with known curves."""
import numpy as np
import pytest
import scipy.sparse as sparse

from symfold.numerics.arclength import CurvePoint, PseudoArclength, determinant_sign


def _system(residual, jacobian, parameter_derivative):
    def evaluate(w, parameter):
        return (np.atleast_1d(residual(w, parameter)), sparse.csc_matrix(np.atleast_2d(jacobian(w, parameter))),
                np.atleast_1d(parameter_derivative(w, parameter)))
    return evaluate


def _walk(continuation, start, steps, ds, target=None):
    points = [start]
    for _ in range(steps):
        new = continuation.step(points[-1], ds)
        assert new is not None
        points.append(new)
        if target is not None and new.parameter >= target:
            break
    return points


def test_passes_both_folds_of_an_s_curve():
    """G(w, λ) = w³ − w − λ: the solution curve λ = w³ − w has limit points at λ = ±2/(3√3)."""
    evaluate = _system(lambda w, p: w ** 3 - w - p, lambda w, p: [[3 * w[0] ** 2 - 1]], lambda w, p: [-1.0])
    continuation = PseudoArclength(evaluate, 1, tol=1e-12)
    w0 = np.array([-1.5])
    t, sign = continuation.tangent(w0, float(w0[0] ** 3 - w0[0]))
    points = _walk(continuation, CurvePoint(w0, float(w0[0] ** 3 - w0[0]), t, 0.0, 0, sign), 400, 0.05, target=1.0)
    assert points[-1].parameter >= 1.0
    for p in points:
        assert abs(p.w[0] ** 3 - p.w[0] - p.parameter) < 1e-10
    slopes = np.array([p.tangent[-1] for p in points])
    folds = [0.5 * (points[k].parameter + points[k + 1].parameter) for k in range(len(points) - 1)
             if np.sign(slopes[k]) != np.sign(slopes[k + 1])]
    assert folds == pytest.approx([2 / (3 * np.sqrt(3)), -2 / (3 * np.sqrt(3))], abs=2e-3)
    # the bordered matrix stays regular at folds: the branch test does not change sign there
    assert len({p.branch_test for p in points}) == 1


def test_detects_and_switches_at_a_branch_point():
    """G(w, λ) = w (λ − w²): the trivial branch w = 0 crosses the parabola λ = w² at (0, 0)."""
    evaluate = _system(lambda w, p: w * (p - w ** 2), lambda w, p: [[p - 3 * w[0] ** 2]], lambda w, p: w)
    continuation = PseudoArclength(evaluate, 1, tol=1e-12)
    start_w = np.array([0.0])
    t, sign = continuation.tangent(start_w, -1.0)
    points = _walk(continuation, CurvePoint(start_w, -1.0, t, 0.0, 0, sign), 60, 0.1, target=0.5)
    change = next(k for k in range(len(points) - 1) if points[k].branch_test != points[k + 1].branch_test)
    low, high = continuation.locate_branch_point(points[change], points[change + 1])
    assert abs(0.5 * (low.parameter + high.parameter)) < 1e-6
    other = continuation.switch_branch(low, high, 0.2, prefer_parameter_sign=1.0)
    assert abs(other.w[0]) > 0.05 and abs(other.parameter - other.w[0] ** 2) < 1e-10
    assert other.tangent[-1] * np.sign(other.parameter) >= 0


def test_determinant_sign_matches_dense_determinants():
    from scipy.sparse.linalg import splu

    rng = np.random.default_rng(3)
    for _ in range(20):
        matrix = rng.standard_normal((7, 7))
        assert determinant_sign(splu(sparse.csc_matrix(matrix))) == np.sign(np.linalg.det(matrix))


def test_permutation_parity_is_the_sign_of_the_permutation_matrix():
    import itertools

    from symfold.numerics.arclength import _permutation_parity

    for perm in itertools.permutations(range(5)):
        assert _permutation_parity(perm) == round(np.linalg.det(np.eye(5)[list(perm)]))
    assert _permutation_parity([]) == 1
