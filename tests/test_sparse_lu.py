"""BandedLU: the reordered factorisation solves the original system and keeps the determinant's sign;
the order is remembered by pattern; factorise gives the same solution in either order."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sparse

from symfold.mechanics.crease_nlp import factorise
from symfold.numerics.arclength import determinant_sign
from symfold.numerics.sparse_lu import BandedLU, banded_order


def _scrambled_band(n, seed):
    rng = np.random.default_rng(seed)
    band = sparse.diags([rng.standard_normal(n - abs(k)) for k in range(-3, 4)], list(range(-3, 4)), format="csc")
    band = band + sparse.diags(np.full(n, 4.0))
    perm = rng.permutation(n)
    return band[perm][:, rng.permutation(n)].tocsc()  # a band hidden by row and column permutations


def test_solves_the_original_system_both_ways():
    matrix = _scrambled_band(300, 0)
    rhs = np.random.default_rng(1).standard_normal(300)
    factor = BandedLU(matrix)
    assert np.max(np.abs(matrix @ factor.solve(rhs) - rhs)) < 1e-10
    assert np.max(np.abs(matrix.T @ factor.solve(rhs, trans="T") - rhs)) < 1e-10


def test_determinant_sign_is_kept():
    for seed in range(6):
        matrix = _scrambled_band(40, seed)
        assert determinant_sign(BandedLU(matrix)) == int(np.sign(np.linalg.det(matrix.toarray())))


def test_a_singular_matrix_raises():
    matrix = sparse.csc_matrix(np.array([[1.0, 2.0], [2.0, 4.0]]))
    try:
        BandedLU(matrix)
    except RuntimeError:
        return
    raise AssertionError("a singular matrix was factorised")


def test_order_is_remembered_by_pattern_only():
    matrix = _scrambled_band(200, 3)
    first = banded_order(matrix)
    rescaled = matrix.copy()
    rescaled.data = rescaled.data * 7.0 + 1.0  # same pattern, other values
    assert banded_order(rescaled) is first
    rng = np.random.default_rng(4)  # another pattern: a band of half-width 3 renumbered symmetrically
    perm = rng.permutation(200)
    other = sparse.diags([np.ones(200 - abs(k)) for k in range(-3, 4)], list(range(-3, 4)), format="csc")
    other = other[perm][:, perm].tocsc()
    order = banded_order(other)
    assert order is not first
    assert sorted(order.tolist()) == list(range(200))
    band = other[order][:, order].tocoo()
    assert np.max(np.abs(band.row - band.col)) <= 6  # the band recovered (RCM: within twice its half-width)


def test_factorise_agrees_in_both_orders():
    matrix = _scrambled_band(250, 5)
    rhs = np.random.default_rng(6).standard_normal(250)
    banded, colamd = factorise(matrix, "overlaid").solve(rhs), factorise(matrix, "symmetric").solve(rhs)
    assert np.max(np.abs(matrix @ banded - rhs)) < 1e-10
    assert np.max(np.abs(banded - colamd)) < 1e-10 * max(1.0, float(np.max(np.abs(banded))))
