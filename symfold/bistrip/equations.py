"""The collocation equations of the bistrip BVP (eq:bvp) on one mesh, and the square system every back end solves.

Direct collocation (``symfold.numerics.collocation.Mesh``, arclength scaled to [0, 1] so one set of
equations serves every length) of the state's right-hand side (``symfold.bistrip.formulation``) with the end
conditions (``symfold.bistrip.ends``) gives g(w; p) = 0: as many equations as unknowns w (node values, then
collocation values), the load, length, stiffnesses and end data in the parameters p
(``symfold.bistrip.jacobian.parameter_symbols``). The back ends (``symfold.bistrip.backends``) solve it;
continuation and deflation use :func:`collocation_system` directly.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold.bistrip import formulation
from symfold.bistrip.ends import PAPER, EndConditions
from symfold.bistrip.ends import conditions as end_conditions
from symfold.bistrip.jacobian import CollocationJacobian, parameter_symbols
from symfold.errors import SolverError
from symfold.numerics.collocation import Mesh


@dataclass(frozen=True)
class CollocationEquations:
    """The collocation equations g(w; p) = 0 on s/L ∈ [0, 1] (symbolic, built once per mesh)."""

    mesh: Mesh
    w: object
    p: object
    g: object
    F: object
    length: object
    nx: int
    n_nodes: int
    n_colloc: int


@lru_cache(maxsize=32)
def collocation_equations(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                          ends: EndConditions = PAPER) -> CollocationEquations:
    """Collocation of eq:bvp with the given end conditions (``symfold.bistrip.ends``) in their state
    (``ends.state``: the regular y or Appendix B's x, ``symfold.bistrip.formulation``); p = (L, stiffnesses,
    geodesic data, N0, torsion sign, end data) are NLP parameters. Pinned and clamped ends carry the
    fixed-frame kinematics (frame and position, 12 more states) along the crease."""
    nx = ends.state_size
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    w = ca.SX.sym("w", nx * (n_nodes + n_colloc))
    Xn = ca.reshape(w[: nx * n_nodes], nx, n_nodes)
    Xc = ca.reshape(w[nx * n_nodes:], nx, n_colloc)
    p, part = parameter_symbols()
    length, params, geodesic = part["length"], part["parameters"], part["geodesic"]
    applied_force = part["applied_force"]
    sign, data = part["torsion_sign"], part["end_data"]
    f = formulation.mapped_rhs(ends.state, nx, n_colloc)
    F = length * f(Xc, ca.repmat(params, 1, n_colloc), ca.repmat(geodesic, 1, n_colloc))
    defects = mesh.defects(Xn, Xc, F)
    bc = end_conditions(ends, Xn[:, 0], Xn[:, -1], params, geodesic, applied_force, sign, data)
    g = ca.vertcat(defects, bc)
    return CollocationEquations(mesh, w, p, g, F, length, nx, n_nodes, n_colloc)


@lru_cache(maxsize=16)
def residual_and_blocks(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                        ends: EndConditions = PAPER) -> tuple:
    """The collocation residual g(w; p) as an SX Function and its block-assembled Jacobian (once per mesh)."""
    eq = collocation_equations(intervals, degree, scheme, grading, ends)
    return collocation_residual(intervals, degree, scheme, grading, ends), CollocationJacobian(eq.mesh, eq.nx, ends)


@lru_cache(maxsize=16)
def collocation_residual(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                         ends: EndConditions = PAPER) -> ca.Function:
    """(w, p) -> g: the collocation residual alone, as a CasADi Function (once per mesh: the residual of
    :func:`residual_and_blocks` and of every back end's check is this one)."""
    eq = collocation_equations(intervals, degree, scheme, grading, ends)
    return ca.Function("bistrip_collocation_residual", [eq.w, eq.p], [eq.g])


@dataclass(frozen=True)
class CollocationSystem:
    """The square system g(w; p) = 0 of one mesh with its sparse Jacobian (compressed-column layout)."""

    mesh: Mesh
    residual: object  # ca.Function (w, p) -> g
    residual_and_jacobian: object  # (w, p) -> (g, nonzeros of dg/dw), numpy
    jacobian_indices: np.ndarray  # CCS row indices of dg/dw
    jacobian_pointers: np.ndarray  # CCS column pointers
    nx: int
    n_nodes: int
    n_colloc: int
    parameter_derivative: object = None  # (w, p, dp) -> (dg/dp) dp, for continuation in the load
    jacobian: CollocationJacobian | None = None  # (w, p) -> the nonzeros of dg/dw alone


@lru_cache(maxsize=16)
def collocation_system(intervals: int, degree: int, scheme: str = "legendre", grading: float = 0.0,
                       ends: EndConditions = PAPER) -> CollocationSystem:
    """The square collocation system g(w; p) = 0 of these end conditions (and their state) with its sparse
    Jacobian assembled from per-point blocks (``symfold.bistrip.jacobian``), built once per mesh: what damped
    Newton, the load continuation and deflation solve."""
    eq = collocation_equations(intervals, degree, scheme, float(grading), ends)
    if eq.g.shape[0] != eq.w.shape[0]:  # pragma: no cover - the transcription is square by construction
        raise SolverError("the collocation system is not square", status="not_square")
    residual, jacobian = residual_and_blocks(intervals, degree, scheme, float(grading), ends)
    return CollocationSystem(eq.mesh, residual, _ResidualAndJacobian(residual, jacobian), jacobian.indices,
                             jacobian.pointers, eq.nx, eq.n_nodes, eq.n_colloc, _LoadDerivative(eq), jacobian)


class _LoadDerivative:
    """(w, p, dp) -> (dg/dp) dp, built on first use (only continuation needs it; 0.16 s at 80 intervals)."""

    def __init__(self, eq: CollocationEquations):
        self._eq, self._function = eq, None

    def __call__(self, w, p, direction):
        if self._function is None:
            eq = self._eq
            dp = ca.SX.sym("dp", eq.p.shape[0])
            self._function = ca.Function("bistrip_collocation_load_derivative", [eq.w, eq.p, dp],
                                         [ca.jtimes(eq.g, eq.p, dp)])
        return self._function(w, p, direction)


class _ResidualAndJacobian:
    """(w, p) -> (g, the nonzeros of dg/dw in compressed-column order), as numpy arrays."""

    def __init__(self, residual: ca.Function, jacobian: CollocationJacobian):
        self.residual, self.jacobian = residual, jacobian

    def __call__(self, w, p):
        return np.asarray(self.residual(w, p)).ravel(), self.jacobian(w, p)
