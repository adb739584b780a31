"""The bistrip collocation NLP in optimal-control (stage) form for CasADi's ``fatrop`` solver.

fatrop exploits the stage structure of an optimal-control problem with a Riccati-based linear solver;
CasADi detects the structure (``structure_detection="auto"``) when the variables are ordered stage by
stage, [x0, u0, x1, u1, …, xN] (here u_k are the collocation-point values of interval k), and the
constraints of stage k are the gap-closing equations x_{k+1} = D·(x_k, u_k) first, then the stage's
collocation equations and its end conditions. Conditions that couple the two ends (the paper's κa = κb,
κ′a = −κ′b, τa = ±τb) are not of this form; they become end conditions on three more states c = (κ(0),
κ′(0), τ(0)), or (θ(0), θ′(0), τ(0)) in the regular state, carried unchanged along the crease (c′ = 0).
The equations are those of ``symfold.bistrip.equations`` (same generated right-hand side, same end
conditions, same mesh), so a fatrop solution maps onto the collocation vector of the other back ends.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold import forked
from symfold.bistrip import formulation
from symfold.bistrip.ends import (
    END_DATA_SIZE,
    FRAME_SIZE,
    STATE_SIZE,
    EndConditions,
    paper_fold_conditions,
    paper_start_conditions,
)
from symfold.bistrip.ends import conditions as end_conditions
from symfold.bistrip.model import CURVATURE, CURVATURE_DERIVATIVE, TORSION
from symfold.numerics.collocation import Mesh

#: the start values the paper's far-end conditions need: (κ, κ′, τ) of x or (θ, θ′, τ) of the regular y
COPIED = (CURVATURE, CURVATURE_DERIVATIVE, TORSION)
assert COPIED == (formulation.FOLD_ANGLE, formulation.FOLD_ANGLE_DERIVATIVE, formulation.TORSION_ENTRY)

#: fatrop's own options for the square feasibility problem (measured: docs/bistrip.md, "Solvers")
FATROP_OPTIONS = {"tol": 1e-10, "max_iter": 300, "print_level": 0}


@dataclass(frozen=True)
class _StageNLP:
    solver: object
    to_collocation: np.ndarray  # v[to_collocation[i]] is entry i of the transcription's w
    nv: int
    ng: int
    nx: int  # states per stage (8 or 20, plus 3 copies for the paper's ends)


@lru_cache(maxsize=8)
def stage_nlp(intervals: int, degree: int, scheme: str, grading: float, ends: EndConditions,
              max_iterations: int = 300, tol: float = 1e-10) -> _StageNLP:
    """The collocation equations in stage order and a fatrop ``nlpsol`` on them (built once per mesh)."""
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    base = ends.state_size
    extra = len(COPIED) if ends.kind == "paper" else 0
    nx, d = base + extra, degree
    length = ca.SX.sym("length")
    params, geodesic = ca.SX.sym("parameters", 8), ca.SX.sym("geodesic", 6)
    applied_force, sign = ca.SX.sym("applied_force", 3), ca.SX.sym("torsion_sign")
    data = ca.SX.sym("end_data", END_DATA_SIZE)
    p = ca.vertcat(length, params, geodesic, applied_force, sign, data)
    states = [ca.SX.sym(f"x{k}", nx) for k in range(intervals + 1)]
    colloc = [ca.SX.sym(f"u{k}", nx, d) for k in range(intervals)]
    variables, constraints = [], []
    for k in range(intervals):
        variables += [states[k], ca.vec(colloc[k])]
        h = float(mesh.widths[k])
        points = [states[k]] + [colloc[k][:, j] for j in range(d)]
        end = mesh.D[0] * points[0]
        equations = []
        for j in range(1, d + 1):
            x = points[j]
            f = length * formulation.rhs(ends.state, x[:base], params, geodesic, base - STATE_SIZE)
            if extra:
                f = ca.vertcat(f, ca.SX.zeros(extra))
            slope = sum((mesh.C[r, j] * points[r] for r in range(d + 1)), ca.SX.zeros(nx))
            equations.append(slope - h * f)
            end = end + mesh.D[j] * points[j]
        constraints.append(states[k + 1] - end)  # gap-closing, as fatrop wants it: x_{k+1} - F(x_k, u_k)
        constraints += equations
        if k == 0:
            constraints += _start_conditions(ends, states[0], params, geodesic, applied_force, sign, data, extra)
    variables.append(states[-1])
    constraints += _end_conditions(ends, states[0], states[-1], params, geodesic, applied_force, sign, data, extra)
    v, g = ca.vertcat(*variables), ca.vertcat(*constraints)
    ng = int(g.shape[0])
    options = {"structure_detection": "auto", "equality": [True] * ng, "print_time": False,
               "fatrop": dict(FATROP_OPTIONS, max_iter=int(max_iterations), tol=float(tol))}
    # a square feasibility problem: zero objective, the Hessian of the Lagrangian is not needed near a solution
    solver = ca.nlpsol("bistrip_fatrop", "fatrop", {"x": v, "p": p, "f": ca.SX(0), "g": g}, options)
    return _StageNLP(solver, _permutation(intervals, d, base, extra), int(v.shape[0]), ng, nx)


def _split(ends, xa, xb, params, geodesic, applied_force, sign, data, extra):
    full = end_conditions(ends, xa[: ends.state_size], xb[: ends.state_size], params, geodesic, applied_force, sign,
                          data)
    if ends.kind != "paper":
        n_start = FRAME_SIZE + 3 + 1  # gauge (12), M(0) (3), H(0)
        return list(ca.vertsplit(full))[:n_start], list(ca.vertsplit(full))[n_start:]
    return None, None


def _start_conditions(ends, xa, params, geodesic, applied_force, sign, data, extra):
    if ends.kind == "paper":
        copies = [xa[STATE_SIZE + i] - xa[index] for i, index in enumerate(COPIED)]
        return copies + paper_start_conditions(ends, xa[:STATE_SIZE], params, geodesic, applied_force)
    start, _ = _split(ends, xa, xa, params, geodesic, applied_force, sign, data, extra)
    return start


def _end_conditions(ends, xa, xb, params, geodesic, applied_force, sign, data, extra):
    if ends.kind == "paper":
        # the start's entries COPIED carried to s = L: the conditions linking the ends, at the last stage alone
        start = ca.vertcat(*[xb[STATE_SIZE + i] for i in range(extra)], xb[len(COPIED):STATE_SIZE])
        return paper_fold_conditions(ends, start, xb[:STATE_SIZE], params, geodesic, sign)
    # the start block of ``conditions`` depends on xa only; evaluate the far-end block with xb (xa unused there)
    _, final = _split(ends, xb, xb, params, geodesic, applied_force, sign, data, extra)
    return final


def _permutation(intervals, d, base, extra):
    """Index map: transcription w (nodes then collocation points, ``base`` states each) -> stage vector v."""
    nx = base + extra
    n_nodes = intervals + 1
    out = np.zeros(base * (n_nodes + intervals * d), dtype=int)
    stage = nx * (1 + d)
    for k in range(n_nodes):
        for i in range(base):
            out[k * base + i] = k * stage + i
    for k in range(intervals):
        for j in range(d):
            for i in range(base):
                out[base * n_nodes + (k * d + j) * base + i] = k * stage + nx + j * nx + i
    return out


def to_stage_vector(nlp: _StageNLP, w, intervals, degree, extra_values_from=None) -> np.ndarray:
    """A transcription vector w as fatrop's stage vector (the copies c set to the start values)."""
    v = np.zeros(nlp.nv)
    v[nlp.to_collocation] = w
    extra = nlp.nx - (w.size // ((intervals + 1) + intervals * degree))
    if extra:
        start = w[: nlp.nx - extra]
        stage = nlp.nx * (1 + degree)
        for k in range(intervals + 1):
            for j in range(1 + (degree if k < intervals else 0)):
                offset = k * stage + j * nlp.nx
                v[offset + nlp.nx - extra: offset + nlp.nx] = start[list(COPIED)]
    return v


#: wall-time limit of one fatrop solve (s). fatrop has no time limit of its own, and on some far loads its
#: line search loops without end after NaN trial points (measured: a load of the random set ran > 30 min)
DEADLINE = 60.0


def solve_stage(nlp: _StageNLP, w0, p, lower, intervals, degree, deadline: float | None = None):
    """fatrop from the transcription's initial point; returns (w, iterations, status), status
    "Solve_Succeeded" or "fatrop_<fatrop's status>".

    Where symfold.forked can fork (Linux), the solve runs in a child process killed after ``deadline``
    seconds (default ``DEADLINE``), which then returns status "fatrop_Wall_Time_Exceeded" with the initial
    point.
    """
    v0 = to_stage_vector(nlp, w0, intervals, degree)
    lbv = np.full(nlp.nv, -np.inf)
    lbv[nlp.to_collocation] = lower

    def solve():
        solution = nlp.solver(x0=v0, p=p, lbx=lbv, ubx=np.inf, lbg=0.0, ubg=0.0)
        stats = nlp.solver.stats()
        status = "Solve_Succeeded" if stats.get("success") else f"fatrop_{stats.get('return_status', 'unknown')}"
        return np.array(solution["x"]).ravel(), int(stats.get("iter_count", -1)), status

    outcome = _with_deadline(solve, DEADLINE if deadline is None else float(deadline))
    if outcome is None:
        return w0, -1, "fatrop_Wall_Time_Exceeded"
    v, iterations, status = outcome
    return v[nlp.to_collocation], iterations, status


def _with_deadline(function, seconds: float):
    """``function()`` in a forked child (symfold.forked), None if it outlives ``seconds``.

    Where symfold.forked does not fork (not Linux, other threads running) it runs here, unguarded."""
    job = forked.start(function, fork=forked.can_fork(parallel=False))
    try:
        return job.result(timeout=seconds)
    except TimeoutError:
        return None
    except Exception as error:
        if not job.forked:
            raise
        raise RuntimeError(f"fatrop failed: {error!r}") from None
