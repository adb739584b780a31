"""Stability of bistrip equilibria: the second variation of the energy on the constraint tangent space.

The bistrip is a curve with the stored energy ∫ W ds (``derivations/bistrip_energy.py``). For pinned and
clamped ends the loads are dead loads along the chord or the loading axis, so the equilibria are the
stationary points of a potential, transcribed here on the rod BVP's own mesh in the regular state
(default; ``derivations/bistrip_energy.regular_energy_density``: W(θ, θ′, τ), either sign of the normal
curvatures, so the verdict holds through a flat crossing):

    min  ∫ W ds  (+ P |r(L)| pinned, + P e·r(L) clamped, under load control)
    s.t. θ′ = u, D_j′ = Ω × D_j, r′ = D3 (collocation; states θ, frame, position; controls u = θ′ and τ;
         Ω from the crease curvature κ(θ, κgi) of the regular kinematics), the frame and position at s = 0
         (the fixed axes), and for clamped ends θ(0) = θ(L) = θu (the unloaded fold angle), the frame and the
         position across the axis at s = L; under displacement control |r(L)| = ℓ0 − d (pinned) or
         e·r(L) = ℓ0 − d (clamped).

``state="appendix"`` writes the same NLP in Appendix B's (κ, κ′, τ) with W(κ, κ′, τ) and κ = κu at clamped
ends: valid only where both normal curvatures stay positive (a cross-check of the regular verdict there).
A solution of the rod BVP on the same mesh satisfies these constraints exactly (the same collocation
equations for the fold variable and the frame). The fold variable's derivative is a control, not a state:
as a state its mesh-point values would carry a mode that neither the energy (sampled at the collocation
points) nor the dynamics see (alternating mesh-point values, zero at the collocation points: a zero
eigenvalue of the reduced Hessian). The multipliers follow from ∇E + Jᵀμ = 0 by least squares, a few
Newton steps on the KKT system polish the point, and ``symfold.numerics.kkt.KKTSystem.morse_index``
counts the negative eigenvalues of the reduced Hessian: zero is stable. The paper's end conditions are not
of this form (the applied force is fixed in the crease frame at s = 0 and κa = κb, κ′a = −κ′b are no
natural or essential conditions of a potential), so for them stability is not defined and is reported as
None.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np
import scipy.sparse as sparse

from symfold.bistrip import formulation
from symfold.bistrip.ends import FRAME_AT_START, FRAME_SIZE, POSITION, STATE_SIZE, reference
from symfold.bistrip.model import CURVATURE, CURVATURE_DERIVATIVE, TORSION, BistripResult
from symfold.bistrip.regular import FOLD_ANGLE, FOLD_ANGLE_DERIVATIVE, REGULAR_TORSION, regular_states_at
from symfold.generated import bistrip as generated_bistrip
from symfold.generated import bistrip_ends as generated_ends
from symfold.generated import bistrip_energy as generated_energy
from symfold.numerics.collocation import Mesh
from symfold.numerics.kkt import KKTSystem, ParametricNLP
from symfold.numerics.sparse_lu import BandedLU

NY = 1 + FRAME_SIZE  # θ (κ for Appendix B) and the frame with the position
NU = 2  # θ′ (κ′) and τ (controls: a state θ′ would add a zero-energy mode of the mesh-point values, see below)


@dataclass(frozen=True)
class _EnergyNLP:
    mesh: Mesh
    system: KKTSystem
    n_nodes: int
    n_colloc: int
    state: str


@lru_cache(maxsize=2)
def _point_functions(state: str) -> ca.Function:
    """(x, frame, parameters, geodesic) -> (the frame's rate, W) at a point; x = (fold variable, its rate, τ, 0...)."""
    x, frame = ca.SX.sym("x", STATE_SIZE), ca.SX.sym("frame", FRAME_SIZE)
    params, geodesic = ca.SX.sym("parameters", 8), ca.SX.sym("geodesic", 6)
    rate = generated_ends.bistrip_frame_rhs()(formulation.intrinsic(state, x, params, geodesic), frame)
    if state == formulation.REGULAR:
        density = generated_energy.bistrip_regular_energy_density()(x, params, geodesic)
    else:
        density = generated_energy.bistrip_energy_density()(x, params, geodesic)[0]
    return ca.Function(f"bistrip_{state}_energy_point", [x, frame, params, geodesic], [rate, density])


def unloaded_fold_angle(parameters) -> float:
    """θu = α1 − α2 of the unloaded uniform state κu (eq:framerela), the clamped ends' fold angle."""
    unloaded = np.zeros(STATE_SIZE)
    unloaded[0] = reference(parameters).curvature
    alpha = np.asarray(generated_bistrip.bistrip_alpha()(unloaded, parameters.geodesic)[0]).ravel()
    return float(alpha[0] - alpha[1])


@lru_cache(maxsize=8)
def energy_nlp(intervals: int, degree: int, scheme: str, grading: float, ends: str, control: str,
               parameters, state: str = formulation.REGULAR) -> _EnergyNLP:
    """The potential-energy NLP of pinned or clamped ends on a collocation mesh (the load is its parameter)."""
    formulation.check_state(state)
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    Yn = ca.SX.sym("Yn", NY, n_nodes)
    Yc = ca.SX.sym("Yc", NY, n_colloc)
    Uc = ca.SX.sym("Uc", NU, n_colloc)
    # under load control the load enters the potential through a variable y fixed to it by a constraint
    # (y = P): KKTSystem's energy is a function of w alone, and δy = 0 on the tangent space
    dead = ca.SX.sym("dead_load")
    w = ca.vertcat(ca.vec(Yn), ca.vec(Yc), ca.vec(Uc), dead)
    load = ca.SX.sym("load")
    L = parameters.length
    pv, gv = ca.DM(parameters.vector), ca.DM(parameters.geodesic)
    x_colloc = ca.vertcat(Yc[0, :], Uc[0, :], Uc[1, :], ca.SX.zeros(5, n_colloc))
    frame_rate, density = _point_functions(state).map(n_colloc)(
        x_colloc, Yc[1:, :], ca.repmat(pv, 1, n_colloc), ca.repmat(gv, 1, n_colloc))
    F = L * ca.vertcat(Uc[0, :], frame_rate)
    energy = L * mesh.integral(density)
    constraints = [mesh.defects(Yn, Yc, F), Yn[1:, 0] - ca.DM(FRAME_AT_START)]
    ref = reference(parameters)
    end_frame, position = Yn[1:, -1], Yn[1 + POSITION[0]: 1 + POSITION[-1] + 1, -1]
    if ends == "pinned":
        chord = ca.sqrt(ca.dot(position, position))
        if control == "load":
            energy = energy + dead * chord
        else:
            constraints.append(chord - (ref.chord_length - load))
    else:
        prescribed = ca.DM(ref.frame_at_end[:9])
        fold_end = unloaded_fold_angle(parameters) if state == formulation.REGULAR else ref.curvature
        constraints += [Yn[0, 0] - fold_end, Yn[0, -1] - fold_end,
                        generated_ends.bistrip_clamp_residual()(end_frame, prescribed),
                        ca.dot(position, ca.DM(ref.lateral[0])), ca.dot(position, ca.DM(ref.lateral[1]))]
        axial = ca.dot(position, ca.DM(ref.axis))
        if control == "load":
            energy = energy + dead * axial
        else:
            constraints.append(axial - (ref.chord_length - load))
    constraints.append(dead - load if control == "load" else dead)
    g = ca.vertcat(*constraints)
    m = int(g.shape[0])
    problem = ParametricNLP(w=w, parameter=load, energy=energy, g=g, lbg=np.zeros(m), ubg=np.zeros(m))
    return _EnergyNLP(mesh, KKTSystem(problem), n_nodes, n_colloc, state)


def energy_point(result: BistripResult, nlp: _EnergyNLP) -> np.ndarray:
    """The energy NLP's primal point for a rod-BVP solution on the same mesh (exactly feasible)."""
    length = result.parameters.length
    mesh = nlp.mesh
    s_nodes = mesh.nodes * length
    s_colloc = mesh.collocation_stations.ravel() * length
    if nlp.state == formulation.REGULAR:
        X_nodes, X_colloc = regular_states_at(result, s_nodes), regular_states_at(result, s_colloc)
        fold, rate, torsion = FOLD_ANGLE, FOLD_ANGLE_DERIVATIVE, REGULAR_TORSION
    else:
        X_nodes, X_colloc = result.states_at(s_nodes), result.states_at(s_colloc)
        fold, rate, torsion = CURVATURE, CURVATURE_DERIVATIVE, TORSION
    F_nodes, F_colloc = result.frames_at(s_nodes), result.frames_at(s_colloc)
    Yn = np.vstack([X_nodes[[fold]], F_nodes])
    Yc = np.vstack([X_colloc[[fold]], F_colloc])
    Uc = np.vstack([X_colloc[rate], X_colloc[torsion]])
    dead = result.problem.value if result.problem.control == "load" else 0.0
    return np.concatenate([Yn.ravel(order="F"), Yc.ravel(order="F"), Uc.ravel(order="F"), [dead]])


def stability(result: BistripResult, *, nodes: int, degree: int = 5, scheme: str = "legendre",
              grading: float = 0.0, polish: int = 1, state: str = formulation.REGULAR) -> dict:
    """Morse index and stability of a pinned or clamped solution (None for the paper's ends).

    ``state``: the energy NLP's unknowns, the regular (θ, θ′, τ) (default, valid through a flat crossing) or
    Appendix B's (κ, κ′, τ) (valid where both normal curvatures are positive; a cross-check).
    Returns {"stable", "morse_index", "stationarity_residual" (after polishing), "polish_step"}.
    """
    problem = result.problem
    if problem is None or problem.ends == "paper":
        return {"stable": None, "morse_index": None,
                "reason": "the paper's end conditions derive from no potential (force fixed in the crease frame, "
                          "symmetric end conditions): stability is undefined"}
    nlp = energy_nlp(nodes, degree, scheme, float(grading), problem.ends, problem.control, problem.parameters,
                     formulation.check_state(state))
    system = nlp.system
    load = problem.value
    w = energy_point(result, nlp)
    # the KKT residual is affine in the multipliers: Newton from μ = 0 finds them in its first step and
    # polishes w (the energy discretisation's own stationary point, within the discretisation error)
    z = system.pack(w, np.zeros(system.m), load)
    size = system.n + system.m
    initial, order = None, None
    for _ in range(polish + 1):
        residual = system.residual(z)
        norm = float(np.max(np.abs(residual)))
        if initial is None and _ == 1:
            initial = norm  # after the multipliers are found: how stationary the mapped point is
        if norm < 1e-11 and _ > 0:
            break
        jac = sparse.csc_matrix(system.jacobian(z)[:size, :size])
        try:  # banded order: 3.5x faster than COLAMD here (4,012 rows at 24 intervals: 15 ms against 52 ms)
            factor = BandedLU(jac, order)
        except RuntimeError:
            break
        order = factor.order
        step = factor.solve(-residual)
        z[:size] += step
    final = float(np.max(np.abs(system.residual(z))))
    index = system.morse_index(z)
    moved = float(np.max(np.abs(z[:system.n] - w)))
    return {"stable": bool(index == 0), "morse_index": int(index), "stationarity_residual_mapped": initial,
            "stationarity_residual": final, "polish_step": moved, "state": state}


__all__ = ["STATE_SIZE", "energy_nlp", "energy_point", "stability", "unloaded_fold_angle"]
