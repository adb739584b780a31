"""The bistrip collocation Jacobian assembled from per-point blocks equals CasADi's symbolic Jacobian."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sparse

from symfold.bistrip import equations
from symfold.bistrip.ends import END_DATA_NAMES, EndConditions
from symfold.bistrip.jacobian import P_SIZES, CollocationJacobian

ENDS = [EndConditions(state=state, **kind) for state in ("regular", "appendix")
        for kind in ({}, {"kind": "pinned", "control": "load"}, {"kind": "pinned", "control": "shortening"},
                     {"kind": "clamped", "control": "load"}, {"kind": "clamped", "control": "shortening"})]


def _random_point(eq, rng, state="regular"):
    """A state with κ well above |κg| (Appendix B) or a fold angle θ in (−2, −1) (regular), and parameters of
    the right signs (so every entry is finite)."""
    w = rng.standard_normal(eq.w.shape[0])
    w[0::eq.nx] = (1.0 + 0.1 * rng.random(w[0::eq.nx].size) if state == "appendix"
                   else -1.0 - rng.random(w[0::eq.nx].size))
    p = rng.standard_normal(eq.p.shape[0])
    p[0] = 7.9  # length
    p[1:9] = 0.5 + rng.random(8)  # stiffnesses, crease spring, rest values
    p[9:15] = 0.2 * rng.standard_normal(6)  # geodesic data
    p[P_START + END_DATA_NAMES.index("end_curvature")] = 1.0 + rng.random()  # the clamped ends' κu > |κg|
    return w, p


P_START = sum(P_SIZES.values()) - P_SIZES["end_data"]


@pytest.mark.parametrize("ends", ENDS, ids=lambda e: f"{e.state}-{e.kind}-{e.control}")
@pytest.mark.parametrize("mesh", [(6, 5, 0.5), (5, 3, 0.0)], ids=["6x5-graded", "5x3"])
def test_block_jacobian_equals_the_symbolic_one(ends, mesh):
    intervals, degree, grading = mesh
    eq = equations.collocation_equations(intervals, degree, "legendre", grading, ends)
    symbolic = ca.Function("jacobian", [eq.w, eq.p], [ca.jacobian(eq.g, eq.w)])
    w, p = _random_point(eq, np.random.default_rng(intervals * 10 + degree), ends.state)
    reference = np.array(ca.densify(symbolic(w, p)))
    blocks = CollocationJacobian(eq.mesh, eq.nx, ends)
    assembled = sparse.csc_matrix((blocks(w, p), blocks.indices, blocks.pointers), shape=reference.shape).toarray()
    scale = np.max(np.abs(reference))
    assert np.max(np.abs(assembled - reference)) <= 1e-14 * scale
    # the same structural pattern (so IPOPT's KKT matrix, and MUMPS's pivoting, are those of the SX problem)
    assert blocks.nonzeros == symbolic.sparsity_out(0).nnz()
    # the same blocks as one CasADi Function (IPOPT's jac_g) give the same matrix and the residual
    residual = ca.Function("residual", [eq.w, eq.p], [eq.g])
    g, jacobian = blocks.function(residual)(w, p)
    assert np.max(np.abs(np.array(ca.densify(jacobian)) - reference)) <= 1e-14 * scale
    assert np.array_equal(np.array(g), np.array(residual(w, p)))


def test_a_wrong_block_is_seen():
    """The comparison can fail: dropping the end conditions' block changes the matrix."""
    eq = equations.collocation_equations(4, 3, "legendre", 0.0, EndConditions())
    w, p = _random_point(eq, np.random.default_rng(0))
    blocks = CollocationJacobian(eq.mesh, eq.nx, EndConditions())
    reference = np.array(ca.densify(ca.Function("j", [eq.w, eq.p], [ca.jacobian(eq.g, eq.w)])(w, p)))
    pattern = blocks._ends.sparsity_out(0)
    blocks._ends = lambda start, end, p: ca.DM(pattern, 0.0)  # the end conditions' block zeroed
    assembled = sparse.csc_matrix((blocks(w, p), blocks.indices, blocks.pointers), shape=reference.shape).toarray()
    assert np.max(np.abs(assembled - reference)) > 1e-3


@pytest.mark.parametrize("ends", ENDS, ids=lambda e: f"{e.state}-{e.kind}-{e.control}")
@pytest.mark.parametrize("mesh", [(6, 5, 0.5), (5, 3, 0.0)], ids=["6x5-graded", "5x3"])
def test_the_mapped_residual_equals_the_symbolic_equations_to_the_last_bit(ends, mesh):
    """``collocation_residual`` (one interval's Function mapped over the mesh, MX) gives the values of the
    whole-mesh SX expression of ``collocation_equations`` bit for bit, in the same order."""
    intervals, degree, grading = mesh
    eq = equations.collocation_equations(intervals, degree, "legendre", grading, ends)
    symbolic = ca.Function("residual", [eq.w, eq.p], [eq.g])
    mapped = equations.collocation_residual(intervals, degree, "legendre", grading, ends)
    assert mapped.is_a("MXFunction") and mapped.size1_out(0) == eq.g.shape[0] == eq.w.shape[0]
    rng = np.random.default_rng(intervals * 10 + degree + 1)
    for _ in range(3):
        w, p = _random_point(eq, rng, ends.state)
        assert np.array_equal(np.array(mapped(w, p)), np.array(symbolic(w, p)))
    changed = w.copy()
    changed[-1] += 1e-9  # the last collocation state moved: the comparison can fail
    assert not np.array_equal(np.array(mapped(changed, p)), np.array(symbolic(w, p)))
