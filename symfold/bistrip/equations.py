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
from symfold.bistrip.jacobian import P_SIZES, CollocationJacobian, parameter_symbols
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
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    return collocation_residual(intervals, degree, scheme, grading, ends), CollocationJacobian(mesh, ends.state_size,
                                                                                                ends)


@lru_cache(maxsize=16)
def collocation_residual(intervals: int, degree: int, scheme: str, grading: float = 0.0,
                         ends: EndConditions = PAPER) -> ca.Function:
    """(w, p) -> g: the collocation residual alone, as a CasADi Function (once per mesh: the residual of
    :func:`residual_and_blocks` and of every back end's check is this one).

    The equations of :func:`collocation_equations`, in the same order and by the same operations (so the
    same values to the last bit), from one interval's SX Function mapped over the intervals and one of the
    end conditions: building a mesh is a call, not one expression per interval (40 intervals 0.09 -> 0.006 s).
    """
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    nx, n_nodes = ends.state_size, intervals + 1
    w = ca.MX.sym("w", nx * (n_nodes + intervals * degree))
    p = ca.MX.sym("p", sum(P_SIZES.values()))
    Xn = ca.reshape(w[: nx * n_nodes], nx, n_nodes)
    Xc = ca.reshape(w[nx * n_nodes:], nx, intervals * degree)
    defects = _interval_defects(nx, ends.state, degree, scheme).map(intervals)(
        Xn[:, :-1], Xc, Xn[:, 1:], ca.DM(mesh.widths).T, ca.repmat(p, 1, intervals))
    bc = _end_residual(ends)(Xn[:, 0], Xn[:, -1], p)
    return ca.Function("bistrip_collocation_residual", [w, p], [ca.vertcat(ca.vec(defects), bc)])


@lru_cache(maxsize=16)
def _interval_defects(nx: int, state: str, degree: int, scheme: str) -> ca.Function:
    """(x_k, the stages (nx, d), x_k+1, h_k, p) -> one interval's collocation and continuity equations
    (``Mesh.interval_defects`` of F = L·rhs at the stages, as :func:`collocation_equations` forms them)."""
    mesh = Mesh(intervals=2, degree=degree, scheme=scheme, length=1.0)
    start, stages, following = ca.SX.sym("start", nx), ca.SX.sym("stages", nx, degree), ca.SX.sym("next", nx)
    width = ca.SX.sym("width")
    p, part = parameter_symbols()
    f = formulation.mapped_rhs(state, nx, degree)
    F = part["length"] * f(stages, ca.repmat(part["parameters"], 1, degree), ca.repmat(part["geodesic"], 1, degree))
    return ca.Function("bistrip_interval_defects", [start, stages, following, width, p],
                       [mesh.interval_defects(start, stages, following, width, F)])


@lru_cache(maxsize=16)
def _end_residual(ends: EndConditions) -> ca.Function:
    """(x(0), x(L), p) -> the end conditions (``symfold.bistrip.ends.conditions``)."""
    start, end = ca.SX.sym("start", ends.state_size), ca.SX.sym("end", ends.state_size)
    p, part = parameter_symbols()
    bc = end_conditions(ends, start, end, part["parameters"], part["geodesic"], part["applied_force"],
                        part["torsion_sign"], part["end_data"])
    return ca.Function("bistrip_end_residual", [start, end, p], [bc])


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
    residual, jacobian = residual_and_blocks(intervals, degree, scheme, float(grading), ends)
    if residual.size1_out(0) != residual.size1_in(0):  # pragma: no cover - the transcription is square
        raise SolverError("the collocation system is not square", status="not_square")
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=float(grading))
    return CollocationSystem(mesh, residual, _ResidualAndJacobian(residual, jacobian), jacobian.indices,
                             jacobian.pointers, jacobian.nx, jacobian.n_nodes, jacobian.n_colloc,
                             _LoadDerivative((intervals, degree, scheme, float(grading), ends)), jacobian)


class _LoadDerivative:
    """(w, p, dp) -> (dg/dp) dp, built on first use from the symbolic equations (only continuation needs it;
    0.16 s at 80 intervals)."""

    def __init__(self, mesh_key: tuple):
        self._mesh_key, self._function = mesh_key, None

    def __call__(self, w, p, direction):
        if self._function is None:
            eq = collocation_equations(*self._mesh_key)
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
