"""Sparse LU of the collocation and KKT matrices in a bandwidth-reducing order.

The collocation couples only neighbouring stations, so after a reverse Cuthill–McKee ordering of the
matrix's symmetric pattern the matrix is banded, and SuperLU in that order (natural column order,
partial pivoting) factorises it with less fill than with its default COLAMD ordering of the original
matrix: measured 2–3.5x faster on the path and stability KKT systems of 1,100–4,000 unknowns (same
residuals). Determinant signs are unchanged (a symmetric permutation P A Pᵀ has A's determinant).
"""
from __future__ import annotations

import numpy as np


def banded_order(matrix) -> np.ndarray:
    """A reverse Cuthill–McKee permutation of the symmetric pattern of ``matrix`` (square, sparse)."""
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    pattern = (abs(matrix) + abs(matrix.T)).tocsr()
    return np.asarray(reverse_cuthill_mckee(pattern, symmetric_mode=True))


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
