"""Sparse LU of a collocation KKT matrix in a bandwidth-reducing order.

Where the collocation couples only neighbouring stations (the bistrip's energy NLP for stability), the
matrix is banded after a reverse Cuthill–McKee ordering of its symmetric pattern, and SuperLU in that
order (natural column order, partial pivoting) factorises it with less fill than with its default
COLAMD ordering: the 4,012-row stability KKT matrix of 24 intervals in 15 ms against 52 ms. Matrices
with rows that couple everything (the buckling path's bordered KKT systems: the continuation's dense
arclength row and the NLP's global variables) keep COLAMD, which fills them three times less (132k
against 397k factor entries, measured). Determinant signs are unchanged: P A Pᵀ has A's determinant.
"""
from __future__ import annotations

from hashlib import blake2b

import numpy as np

#: Orders already computed, by sparsity pattern (a solver factorises matrices of one pattern many times).
_ORDERS: dict = {}
_MAX_ORDERS = 64


def banded_order(matrix) -> np.ndarray:
    """A reverse Cuthill–McKee permutation of the symmetric pattern of ``matrix`` (square, sparse CSC),
    remembered by pattern."""
    import scipy.sparse as sparse
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    matrix = sparse.csc_matrix(matrix, copy=True)
    matrix.has_sorted_indices = False  # (the flag of a sliced matrix can be stale): sort for the key
    matrix.sort_indices()
    stored = matrix.indices[: matrix.indptr[-1]]  # (an array may hold room beyond its last column)
    key = (matrix.shape, blake2b(np.asarray(matrix.indptr, np.int64).tobytes()
                                 + np.asarray(stored, np.int64).tobytes(), digest_size=16).digest())
    order = _ORDERS.get(key)
    if order is None:
        pattern = (abs(matrix) + abs(matrix.T)).tocsr()
        order = np.asarray(reverse_cuthill_mckee(pattern, symmetric_mode=True))
        if len(_ORDERS) >= _MAX_ORDERS:
            _ORDERS.clear()
        _ORDERS[key] = order
    return order


class BandedLU:
    """``splu`` of ``matrix`` in ``order`` (default: ``banded_order``); ``solve`` takes and returns vectors
    in the original numbering. RuntimeError if the matrix is singular, as ``splu``."""

    def __init__(self, matrix, order=None):
        import scipy.sparse as sparse
        import scipy.sparse.linalg as sparse_linalg

        matrix = sparse.csc_matrix(matrix)
        self.order = banded_order(matrix) if order is None else np.asarray(order)
        self.factor = sparse_linalg.splu(matrix[self.order][:, self.order].tocsc(), permc_spec="NATURAL")

    def solve(self, rhs, trans: str = "N") -> np.ndarray:
        rhs = np.asarray(rhs, dtype=float)
        out = np.empty_like(rhs)
        out[self.order] = self.factor.solve(np.ascontiguousarray(rhs[self.order]), trans=trans)
        return out

    # SuperLU's factors of the reordered matrix (its determinant is the original one's)
    @property
    def U(self):
        return self.factor.U

    @property
    def perm_r(self):
        return self.factor.perm_r

    @property
    def perm_c(self):
        return self.factor.perm_c

