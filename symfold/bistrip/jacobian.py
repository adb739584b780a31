"""The bistrip collocation Jacobian assembled from its blocks, without a symbolic Jacobian of the whole mesh.

The collocation equations of ``symfold.numerics.collocation.Mesh.defects`` are linear in the states
except through the right-hand side at each collocation point, and the end conditions touch only the
states at s = 0 and s = L. So dg/dw is a constant pattern (the collocation coefficients C, D and the
continuity identities), one nx × nx block −h ∂F/∂x per collocation point, and one block of the end
conditions. The two small Jacobians are SX functions of one point (built in milliseconds whatever the
mesh), mapped over the points; the blocks are scattered into a fixed compressed-column pattern. For 80
intervals of degree 5 this replaces a 1.1 s symbolic Jacobian of the 3,848 equations (tests compare
the two to round-off).
"""
from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from symfold.bistrip import formulation
from symfold.bistrip.ends import END_DATA_SIZE, STATE_SIZE, EndConditions
from symfold.bistrip.ends import conditions as end_conditions

#: the layout of the collocation NLP's parameter vector p (``symfold.bistrip.equations.collocation_equations``)
P_SIZES = {"length": 1, "parameters": 8, "geodesic": 6, "applied_force": 3, "torsion_sign": 1,
           "end_data": END_DATA_SIZE}


def parameter_symbols():
    """p = (L, stiffnesses and crease data, geodesic data, N0, torsion sign, end data) and its named parts."""
    parts = {name: ca.SX.sym(name, size) for name, size in P_SIZES.items()}
    return ca.vertcat(*parts.values()), parts


class CollocationJacobian:
    """(w, p) -> the nonzeros of dg/dw in the compressed-column pattern (``indices``, ``pointers``)."""

    def __init__(self, mesh, nx: int, ends: EndConditions):
        N, d = mesh.intervals, mesh.degree
        self.nx, self.n_nodes, self.n_colloc = nx, N + 1, N * d
        self.size = nx * (self.n_nodes + self.n_colloc)
        point = self._point_jacobian(nx, ends.state)
        self._point = point.map(self.n_colloc)
        self._ends, n_bc = self._end_jacobian(nx, ends)
        # the blocks' structural nonzeros (as CasADi's Jacobian of the whole mesh has them), column-major
        point_rows, point_cols = point.sparsity_out(0).get_triplet()
        end_rows, end_cols = self._ends.sparsity_out(0).get_triplet()
        self._block = (np.asarray(point_rows), np.asarray(point_cols))
        self._end_block = (np.asarray(end_rows), np.asarray(end_cols))
        if self.size != nx * N * (d + 1) + n_bc:  # pragma: no cover - the transcription is square
            raise ValueError("the collocation system is not square")
        self._scale = -np.repeat(mesh.widths, d)  # −h_k for every collocation point
        rows, cols, self._constant = self._pattern(mesh, nx, n_bc)
        keys = cols * self.size + rows  # compressed-column order: by column, then row
        unique = np.unique(keys)
        self._position = np.searchsorted(unique, keys)
        self.indices = (unique % self.size).astype(np.int64)
        self.pointers = np.searchsorted(unique // self.size, np.arange(self.size + 1)).astype(np.int64)
        self.nonzeros = unique.size

    @staticmethod
    @cache
    def _point_jacobian(nx: int, state: str) -> ca.Function:
        """∂F/∂x at one collocation point, F = L·(right-hand side of the state ``state``[, frame kinematics]);
        the same for every mesh, so built once."""
        x = ca.SX.sym("x", nx)
        p, part = parameter_symbols()
        F = part["length"] * formulation.rhs(state, x, part["parameters"], part["geodesic"], nx - STATE_SIZE)
        return ca.Function("bistrip_point_jacobian", [x, p], [ca.jacobian(F, x)])

    @staticmethod
    @cache
    def _end_jacobian(nx: int, ends: EndConditions):
        """∂(end conditions)/∂(x(0), x(L)) as one dense block (the same for every mesh, so built once)."""
        start, end = ca.SX.sym("start", nx), ca.SX.sym("end", nx)
        p, part = parameter_symbols()
        bc = end_conditions(ends, start, end, part["parameters"], part["geodesic"], part["applied_force"],
                            part["torsion_sign"], part["end_data"])
        jacobian = ca.jacobian(bc, ca.vertcat(start, end))
        return ca.Function("bistrip_end_jacobian", [start, end, p], [jacobian]), int(bc.shape[0])

    def _pattern(self, mesh, nx: int, n_bc: int):
        """COO rows and columns of every entry (constant part, point blocks, end block) and the constants."""
        N, d, C, D = mesh.intervals, mesh.degree, mesh.C, mesh.D
        eye = np.arange(nx)
        k = np.arange(N)

        def node(index):  # columns of the states at mesh points ``index``, shape (len, nx)
            return index[:, None] * nx + eye

        def colloc(index, j):  # columns of the states at collocation point j of intervals ``index``
            return nx * self.n_nodes + (index[:, None] * d + j) * nx + eye

        def row(index, j):  # rows of equation j (0..d-1 collocation, d continuity) of intervals ``index``
            return (index[:, None] * (d + 1) + j) * nx + eye

        rows, cols, values = [], [], []

        def add(r, c, value):
            rows.append(r.ravel())
            cols.append(c.ravel())
            values.append(np.full(r.size, float(value)))

        for j in range(1, d + 1):  # slope of the collocation polynomial at point j
            add(row(k, j - 1), node(k), C[0, j])
            for r in range(1, d + 1):
                add(row(k, j - 1), colloc(k, r - 1), C[r, j])
        add(row(k, d), node(k), D[0])  # continuity: the polynomial's end value equals the next node
        for r in range(1, d + 1):
            add(row(k, d), colloc(k, r - 1), D[r])
        add(row(k, d), node(k + 1), -1.0)
        constant = np.concatenate(values)
        # one block per collocation point q = k·d + j: its structural nonzeros (a, b), in the order of the
        # mapped function's output (nx, nx·points), i.e. point by point, each in column-major order
        q_rows = np.concatenate([row(k, j) for j in range(d)], axis=1).reshape(N * d, nx)
        q_cols = np.concatenate([colloc(k, j) for j in range(d)], axis=1).reshape(N * d, nx)
        a, b = self._block
        rows.append(q_rows[:, a].ravel())
        cols.append(q_cols[:, b].ravel())
        # the end conditions' block (n_bc, 2 nx): structural nonzeros, column-major
        bc_rows = nx * N * (d + 1) + np.arange(n_bc)
        bc_cols = np.concatenate([node(np.array([0])).ravel(), node(np.array([N])).ravel()])
        a, b = self._end_block
        rows.append(bc_rows[a])
        cols.append(bc_cols[b])
        return np.concatenate(rows), np.concatenate(cols), constant

    def __call__(self, w, p) -> np.ndarray:
        w, p = np.asarray(w, dtype=float).ravel(), np.asarray(p, dtype=float).ravel()
        nx, n_nodes = self.nx, self.n_nodes
        colloc = w[nx * n_nodes:].reshape(self.n_colloc, nx).T
        blocks = self._point(colloc, p).nonzeros()  # point by point, each block's nonzeros column-major
        scale = np.repeat(self._scale, self._block[0].size)
        end = self._ends(w[:nx], w[nx * (n_nodes - 1): nx * n_nodes], p).nonzeros()
        data = np.concatenate([self._constant, scale * np.asarray(blocks), np.asarray(end)])
        return np.bincount(self._position, weights=data, minlength=self.nonzeros)

    def function(self, residual: ca.Function) -> ca.Function:
        """(w, p) -> (g, dg/dw) as one CasADi Function (IPOPT's ``jac_g``): the same blocks, scattered by a
        constant sparse matrix, so no symbolic Jacobian of the whole mesh is formed."""
        nx, n_nodes = self.nx, self.n_nodes
        w, p = ca.MX.sym("x", self.size), ca.MX.sym("p", residual.size1_in(1))
        colloc = ca.reshape(w[nx * n_nodes:], nx, self.n_colloc)
        scale = ca.DM(np.repeat(self._scale, self._block[0].size))
        blocks = self._point(colloc, p).nz[:] * scale
        end = self._ends(w[:nx], w[nx * (n_nodes - 1): nx * n_nodes], p).nz[:]
        data = ca.vertcat(ca.DM(self._constant), blocks, end)
        count = self._position.size
        scatter = ca.DM(ca.Sparsity.triplet(self.nonzeros, count, self._position.tolist(), list(range(count))),
                        1.0)
        pattern = ca.Sparsity(self.size, self.size, self.pointers.tolist(), self.indices.tolist())
        jacobian = ca.MX(pattern, ca.mtimes(scatter, data))
        return ca.Function("bistrip_collocation_jac_g", [w, p], [residual(w, p), jacobian], ["x", "p"],
                           ["g", "jac_g_x"])
