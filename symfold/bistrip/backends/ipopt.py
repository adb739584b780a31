"""IPOPT on the bistrip collocation equations: a constrained NLP with a zero objective (the default back end)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold.bistrip.ends import PAPER, EndConditions
from symfold.bistrip.equations import collocation_equations, residual_and_blocks
from symfold.bistrip.model import CURVATURE_DERIVATIVE
from symfold.numerics.collocation import Mesh

HESSIANS = ("zero", "exact")


#: IPOPT settings for the square collocation system (measured in docs/bistrip.md, "Why these settings"):
#: * ``max_soc = 0``: second-order corrections, computed where the Jacobian is nearly singular (far
#:   guesses), were cut by the fraction-to-boundary rule to steps of ~1e-7 and sent IPOPT into
#:   restoration (mode 4 failed from its preset guess; converges in 10 iterations without them);
#: * ``theta_max_fact = 1``: with a zero objective the filter accepts a step that raises the constraint
#:   violation whenever the barrier term decreases; capping the violation at max(1, θ0) stops the
#:   drift (modes 3 and 6 failed without it);
#: * ``mumps_scaling = 0``: MUMPS's default scaling degraded the factorisation (as for buckling.py).
IPOPT_OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-10,
                 "ipopt.acceptable_tol": 1e-7, "ipopt.mu_strategy": "monotone", "ipopt.mu_init": 0.1,
                 "ipopt.max_soc": 0, "ipopt.theta_max_fact": 1.0, "ipopt.mumps_scaling": 0}


@dataclass(frozen=True)
class IpoptTranscription:
    """An IPOPT ``nlpsol`` on the collocation NLP of one mesh (loads and lengths are its parameters)."""

    mesh: Mesh
    solver: object
    nx: int
    n_nodes: int
    n_colloc: int
    n_constraints: int


def zero_hessian(unknowns: int, parameters: int, equations: int) -> ca.Function:
    """A structurally empty Lagrangian Hessian for the zero-objective collocation NLP.

    The NLP is square (as many equations as unknowns) with a zero objective, so IPOPT's primal step
    solves J dw = −g whatever the Hessian block of its KKT matrix; at a solution with inactive bounds
    the multipliers of J^T λ = z vanish, so the exact Hessian Σ λi ∇²gi is zero there as well. Leaving
    it out halves the cost of an iteration (docs/bistrip.md) and changes no iterate's primal part.
    """
    w, p = ca.SX.sym("w", unknowns), ca.SX.sym("p", parameters)
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", equations)
    return ca.Function("nlp_hess_l", [w, p, lam_f, lam_g], [ca.SX(unknowns, unknowns)],
                       ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])


@lru_cache(maxsize=16)
def ipopt_transcription(intervals: int, degree: int, scheme: str, objective_weight: float,
                        max_iterations: int = 300, hessian: str = "zero", tol: float = 1e-10,
                        grading: float = 0.0, ends: EndConditions = PAPER) -> IpoptTranscription:
    """IPOPT on the collocation NLP (built once per mesh and options; loads and lengths are parameters)."""
    options = dict(IPOPT_OPTIONS, **{"ipopt.max_iter": int(max_iterations), "ipopt.tol": float(tol),
                                     "ipopt.acceptable_tol": max(float(tol), 1e-7)})
    if hessian == "zero" and not objective_weight:
        # the feasibility NLP over a call of the residual function (per-interval Functions mapped over the
        # mesh), with the constraint Jacobian from per-point blocks (symfold.bistrip.jacobian): the symbolic
        # Jacobian of the whole mesh that nlpsol forms for an SX problem took most of the set-up (0.97 s at 40
        # intervals); IPOPT gets the exact Jacobian and its sparsity from the blocks
        residual, jacobian = residual_and_blocks(intervals, degree, scheme, grading, ends)
        unknowns, parameters = residual.size1_in(0), residual.size1_in(1)
        w, p = ca.MX.sym("x", unknowns), ca.MX.sym("p", parameters)
        nlp = {"x": w, "p": p, "f": ca.MX(0), "g": residual(w, p)}
        options["jac_g"] = jacobian.function(residual)
        options["hess_lag"] = zero_hessian(unknowns, parameters, residual.size1_out(0))
        layout = (jacobian.nx, jacobian.n_nodes, jacobian.n_colloc, residual.size1_out(0))
        mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    else:  # an objective or the exact Hessian: the symbolic equations of the whole mesh
        eq = collocation_equations(intervals, degree, scheme, grading, ends)
        # a small regularisation selects the smoothest of nearby solutions (zero weight: pure feasibility)
        curvature_slope = eq.F[CURVATURE_DERIVATIVE, :] / eq.length  # κ″ at the collocation points
        objective = (objective_weight * eq.mesh.integral(curvature_slope ** 2) if objective_weight
                     else ca.SX(0))
        nlp = {"x": eq.w, "p": eq.p, "f": objective, "g": eq.g}
        layout, mesh = (eq.nx, eq.n_nodes, eq.n_colloc, int(eq.g.shape[0])), eq.mesh
    # the multipliers of the parameters are never read: without them nlpsol need not build the Lagrangian's
    # gradient (reverse differentiation through the whole residual, 0.24 s of set-up at 40 intervals)
    options.update({"calc_lam_p": False, "no_nlp_grad": True})
    solver = ca.nlpsol("bistrip", "ipopt", nlp, options)
    return IpoptTranscription(mesh, solver, *layout)


def solve_ipopt(transcription: IpoptTranscription, w0, p, lower):
    """IPOPT from w0 with w ≥ lower and g = 0; returns (w, iterations, IPOPT's return status)."""
    solution = transcription.solver(x0=w0, p=p, lbx=lower, ubx=np.inf, lbg=0.0, ubg=0.0)
    stats = transcription.solver.stats()
    return (np.array(solution["x"]).ravel(), int(stats.get("iter_count", -1)),
            stats.get("return_status", "unknown"))
