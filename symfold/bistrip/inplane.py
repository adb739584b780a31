"""The bistrip with a finite in-plane stiffness EI_g (``derivations/bistrip_inplane.py``), by collocation.

Each strip's geodesic curvature κ cos αi is a field with energy ½ EI_g (κ cos αi − κ̄gi)², κ̄gi the rigid
model's κgi; the state is x = (κ, α1, α2, ω13, ω23, N) with ωi3 = τ + αi′. The paper's end conditions
(eq:bvp) carry over: κa = κb, κ′a = −κ′b, τa = ±τb (κ′ and τ are functions of the state), M1 = M2 = 0 at
s = 0 and N(0) = N0. The equations are collocated on the same ``Mesh`` as the rigid model and solved by
Newton's method (``symfold.numerics.deflation.deflated_newton`` with nothing deflated). The start is a
rigid solution (αi = arccos(κgi/κ), ωi3 = τ + αi′) at a large EI_g, which is then lowered to the one asked
for geometrically, each solve from the last. EI_g = ∞ is the rigid model itself.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold import validate
from symfold.bistrip.model import BistripResult
from symfold.bistrip.regular import FOLD_ANGLE, kinematics, regular_states_at
from symfold.errors import SolverError, SpecError
from symfold.generated import bistrip_inplane as generated
from symfold.numerics.arclength import CurvePoint, PseudoArclength
from symfold.numerics.collocation import Mesh
from symfold.numerics.deflation import Deflation, deflated_newton
from symfold.results import Result, SolverInfo, internal

NX = 8
#: differences below this are round-off (a torsion-free mode's τ): no rate is computed from them
RATE_FLOOR = 1e-9
#: p = (L, the rigid model's parameters (8), EI_g1, EI_g2, κ̄g1, κ̄g2, N0 (3), torsion sign)
P_SIZE = 1 + 8 + 4 + 3 + 1
#: the in-plane stiffnesses (in units of max EI) at which the rigid solution may start the sequence, tried in
#: turn: at 1e6 the first Newton solve of mode 3 stalls at a residual of 3e-6 (round-off of the EI_g terms)
START_RATIOS = (1e5, 1e4, 1e3)
#: the soft start (in units of max EI) when no START_RATIOS start converges (a rigid solution through a flat
#: crossing with M1 != 0); EI_g is raised from it, RAISE_STEPS solves per decade
LOW_START = 10.0
RAISE_STEPS = 4
#: the largest start shift |mi2 / EI_g| of a strip's geodesic curvature, in units of |κgi| (``rigid_state``)
START_SHIFT = 0.1


@dataclass(frozen=True)
class InPlaneResult(Result):
    """A solution of the finite in-plane stiffness model at the mesh points, and its distance to the rigid one."""

    s: np.ndarray
    curvature: np.ndarray
    torsion: np.ndarray
    alpha: np.ndarray  # (n, 2)
    twist: np.ndarray  # (n, 2): ωi3 = τ + αi′
    internal_force: np.ndarray  # (n, 3) the internal force resultant N(s) in the crease frame
    global_moment: np.ndarray  # (n, 3)
    in_plane_moments: np.ndarray  # (n, 2): EI_g (κ cos αi − κ̄gi), the rigid model's m12, m22
    geodesic_curvatures: np.ndarray  # (n, 2): κ cos αi
    in_plane_stiffness: float
    difference_to_rigid: dict  # max |Δκ|, |Δτ|, |Δm_i2| against the rigid solution that started it (None if none)
    solver: SolverInfo
    vector: np.ndarray = internal(default=None)  # the collocation vector w (continuation restarts from it)


@lru_cache(maxsize=8)
def _system(intervals: int, degree: int, scheme: str, grading: float):
    """(residual, residual and sparse Jacobian) of the collocated finite model (SX, once per mesh)."""
    mesh = Mesh(intervals=intervals, degree=degree, scheme=scheme, length=1.0, grading=grading)
    n_nodes, n_colloc = intervals + 1, intervals * degree
    w = ca.SX.sym("w", NX * (n_nodes + n_colloc))
    p = ca.SX.sym("p", P_SIZE)
    Xn = ca.reshape(w[: NX * n_nodes], NX, n_nodes)
    Xc = ca.reshape(w[NX * n_nodes:], NX, n_colloc)
    length, params, inplane, applied_force, sign = p[0], p[1:9], p[9:13], p[13:16], p[16]
    rhs = generated.bistrip_inplane_rhs().map(n_colloc)
    F = length * rhs(Xc, ca.repmat(params, 1, n_colloc), ca.repmat(inplane, 1, n_colloc))
    moments = generated.bistrip_inplane_moments()
    Ma, ka, _, _ = moments(Xn[:, 0], params, inplane)
    _, kb, _, _ = moments(Xn[:, -1], params, inplane)
    ends = ca.vertcat(Xn[0, 0] - Xn[0, -1], ka[0] + kb[0], ka[1] - sign * kb[1], Ma[0], Ma[1],
                      Xn[5:8, 0] - applied_force)
    g = ca.vertcat(mesh.defects(Xn, Xc, F), ends)
    jacobian = ca.jacobian(g, w)
    return mesh, ca.Function("inplane_residual", [w, p], [g]), ca.Function("inplane_jacobian", [w, p], [jacobian])


def _parameters(rigid: BistripResult, stiffness: float, force=None) -> np.ndarray:
    parameters = rigid.parameters
    sign = 1.0 if rigid.torsion_ends == "same" else -1.0
    force = rigid.applied_force if force is None else force
    return np.concatenate([[parameters.length], parameters.vector, [stiffness, stiffness],
                           parameters.geodesic_curvatures, np.asarray(force, dtype=float), [sign]])


def rigid_state(rigid: BistripResult, stations, stiffness: float = np.inf) -> np.ndarray:
    """The finite model's state (8, m) of a rigid solution: αi with the sign of κni (the regular state's
    atan2(κni, κgi), so a strip bent the other way past a flat crossing starts bent the other way), κ cos αi =
    κgi + mi2 / EI_g (so that the in-plane moments start at the rigid multipliers) with the shift mi2 / EI_g
    capped at ``START_SHIFT`` |κgi| and dropped where the multipliers blow up (the rigid model's point
    singularity at a flat crossing with M1 ≠ 0: there the start is the rigid κgi itself), ωi3 = τ + αi′."""
    y = regular_states_at(rigid, stations)
    k = kinematics(y, rigid.parameters)
    X = rigid.states_at(stations)
    kappa = k.curvature
    rigid_geodesic = np.asarray(rigid.parameters.geodesic_curvatures)[:, None]
    cap = START_SHIFT * np.abs(rigid_geodesic)
    shift = np.clip(np.nan_to_num(k.multipliers.T, nan=0.0) / stiffness, -cap, cap)
    side = np.where(k.normal_curvature.T < 0.0, -1.0, 1.0)
    alpha = side * np.arccos(np.clip((rigid_geodesic + shift) / kappa, -1.0, 1.0))
    order = np.argsort(stations)  # continuous along s: atan2 jumps by 2π where κgi < 0 and κni changes sign
    alpha[:, order] = np.unwrap(alpha[:, order], axis=1)
    # α2 on the sheet of α1 − θ (the crease spring sees α1 − α2 − θ0: the regular fold angle, not it ± 2π)
    alpha[1] += 2.0 * np.pi * np.round((alpha[0] - y[FOLD_ANGLE] - alpha[1]) / (2.0 * np.pi))
    return np.vstack([kappa, alpha, X[2] + k.alpha_derivative.T, X[5:8]])


def solve_in_plane(rigid: BistripResult, in_plane_stiffness: float, *, nodes: int | None = None, degree: int = 5,
                   scheme: str = "legendre", grading: float | None = None, tol: float = 1e-10,
                   steps_per_decade: int = 1, soft_start: bool = False) -> InPlaneResult:
    """The finite in-plane stiffness solution near the rigid solution ``rigid`` (the paper's ends).

    ``in_plane_stiffness`` EI_g (both strips): from the first of START_RATIOS × max EI that converges down
    to it, ``steps_per_decade`` Newton solves per decade, each from the last; where the rigid multipliers
    blow up, from the rigid state at EI_g itself, then the soft start. ``soft_start``: skip the rigid starts
    (the soft start at ``LOW_START`` raised to EI_g). Raises SolverError (with the Newton status and the EI_g
    reached) when a solve fails.
    """
    stiffness = validate.number(in_plane_stiffness, "in_plane_stiffness", positive=True)
    if rigid.ends != "paper":
        raise SpecError("in_plane_stiffness", "the finite in-plane stiffness model has the paper's end conditions "
                                              f"only, not {rigid.ends} ends")
    nodes = nodes or rigid.solver.nodes
    grading = rigid.solver.extra.get("grading", 0.0) if grading is None else grading
    begin = time.perf_counter()
    mesh, residual, jacobian = _system(int(nodes), int(degree), scheme, float(grading))
    scale = max(rigid.parameters.bending_stiffness + rigid.parameters.torsional_stiffness)
    failure, solved = None, False
    # where the rigid multipliers blow up (a flat crossing with M1 != 0) the finite model has a layer at the
    # crossing: Newton from the rigid state at the EI_g asked (on a mesh that resolves the layer; lowering from
    # the larger START_RATIOS never converged where this did not), and last the soft start (which follows
    # another branch, docs/bistrip.md "Finite in-plane stiffness")
    blow_up = bool((rigid.report or {}).get("multipliers_blow_up"))
    ratios = () if soft_start else (stiffness / scale,) if blow_up else START_RATIOS
    for start_ratio in ratios:  # the first solve from the rigid state can be too ill-conditioned
        start = max(start_ratio * scale, stiffness)
        try:
            w, p, iterations, count = _lower(rigid, stiffness, start, mesh, residual, jacobian, tol, steps_per_decade)
            solved = True
            break
        except SolverError as error:
            failure = failure or error
            if start == stiffness and not blow_up:
                break
    if not solved:
        # a rigid solution through a flat crossing with M1 != 0: the finite model's in-plane moments there are
        # far from the rigid multipliers (unbounded), so a large EI_g does not start it; a soft one does, and
        # EI_g is then raised to the one asked for
        start = min(LOW_START * scale, stiffness)
        try:
            w, p, iterations, count = _lower(rigid, start, start, mesh, residual, jacobian, tol, steps_per_decade)
            if stiffness > start:
                w, p, more, raised = _raise(rigid, w, start, stiffness, mesh, residual, jacobian, tol)
                iterations, count = iterations + more, count + raised
        except SolverError as error:
            first = (f"{failure.message}; " if failure is not None
                     else "the rigid multipliers blow up at a flat crossing; ")
            raise SolverError(f"{first}from EI_g = {start:.3g} upward: {error.message}",
                              status=error.status, iterations=error.iterations, hint=error.hint) from None
    info = SolverInfo(status="Solve_Succeeded", success=True, iterations=iterations,
                      wall_time_s=time.perf_counter() - begin, nodes=int(nodes),
                      extra={"method": f"collocation ({scheme}, degree {degree}) + Newton, EI_g "
                                       f"{'lowered' if start >= stiffness else 'raised'} from {start:.3g} in {count} "
                                       "solves", "grading": grading, "degree": int(degree), "scheme": scheme})
    return _result(w, mesh, rigid, stiffness, p, info)


@lru_cache(maxsize=8)
def _mapped_moments(count: int):
    return generated.bistrip_inplane_moments().map(count)


def _lower(rigid, stiffness, start, mesh, residual, jacobian, tol, steps_per_decade):
    """Newton solves from the rigid state at EI_g = ``start`` down to ``stiffness``; (w, p, iterations, solves)."""
    L = rigid.parameters.length
    s_nodes, s_colloc = mesh.nodes * L, mesh.collocation_stations.reshape(-1) * L
    at_nodes, at_colloc = rigid_state(rigid, s_nodes, start), rigid_state(rigid, s_colloc, start)
    for row in (1, 2):  # the collocation points' αi on the same sheet as the mesh points'
        near = np.interp(s_colloc, s_nodes, at_nodes[row])
        at_colloc[row] += 2.0 * np.pi * np.round((near - at_colloc[row]) / (2.0 * np.pi))
    w = np.concatenate([at_nodes.ravel(order="F"), at_colloc.ravel(order="F")])
    count = max(1, int(np.ceil(np.log10(start / stiffness) * steps_per_decade)))
    sequence = np.geomspace(start, stiffness, count + 1) if start > stiffness else np.array([stiffness])
    iterations = 0
    for value in sequence:
        p = _parameters(rigid, float(value))

        def evaluate(v, p=p):
            return np.asarray(residual(v, p)).ravel(), jacobian(v, p).tocsc()

        for damping in ("none", "merit"):  # full Newton steps, then backtracking on |F|
            solve = deflated_newton(evaluate, w, Deflation(), tol=tol, max_iterations=40, column_order="NATURAL",
                                    damping=damping)
            iterations += solve.iterations
            if solve.success:
                break
        if not solve.success:
            raise SolverError(f"the finite in-plane stiffness model did not converge at EI_g = {value:.4g} "
                              f"(on the way from {start:.3g} to {stiffness:.4g}): {solve.status}",
                              status=solve.status, iterations=solve.iterations,
                              hint="a larger --in-plane-stiffness, or more --nodes")
        w = solve.w
    return w, p, iterations, len(sequence)


def _raise(rigid, w, start, stiffness, mesh, residual, jacobian, tol):
    """Newton solves from the finite solution ``w`` at EI_g = ``start`` up to ``stiffness`` (RAISE_STEPS a decade)."""
    count = max(1, int(np.ceil(np.log10(stiffness / start) * RAISE_STEPS)))
    iterations = 0
    for value in np.geomspace(start, stiffness, count + 1)[1:]:
        p = _parameters(rigid, float(value))

        def evaluate(v, p=p):
            return np.asarray(residual(v, p)).ravel(), jacobian(v, p).tocsc()

        solve = deflated_newton(evaluate, w, Deflation(), tol=tol, max_iterations=40, column_order="NATURAL",
                                damping="merit")
        iterations += solve.iterations
        if not solve.success:
            raise SolverError(f"the finite in-plane stiffness model did not converge at EI_g = {value:.4g} (raised "
                              f"from {start:.3g} to {stiffness:.4g}): {solve.status}", status=solve.status,
                              iterations=solve.iterations, hint="a smaller --in-plane-stiffness, or more --nodes")
        w = solve.w
    return w, p, iterations, count


def _result(w, mesh, rigid, stiffness, p, info) -> InPlaneResult:
    n_nodes = mesh.intervals + 1
    X = w[: NX * n_nodes].reshape(n_nodes, NX).T
    moments = _mapped_moments(n_nodes)
    M, kinematics, m2, geodesic = (np.array(v) for v in moments(X, np.tile(p[1:9, None], n_nodes),
                                                                   np.tile(p[9:13, None], n_nodes)))
    s = mesh.nodes * rigid.parameters.length
    R = rigid.states_at(s)
    difference = {"curvature": float(np.max(np.abs(X[0] - R[0]))),
                  "torsion": float(np.max(np.abs(kinematics[1] - R[2]))),
                  "in_plane_moments": float(np.max(np.abs(m2 - R[3:5])))}
    return InPlaneResult(s=s, curvature=X[0], torsion=kinematics[1], alpha=X[1:3].T, twist=X[3:5].T,
                         internal_force=X[5:8].T, global_moment=M.T, in_plane_moments=m2.T,
                         geodesic_curvatures=geodesic.T, in_plane_stiffness=float(stiffness),
                         difference_to_rigid=difference, solver=info, vector=np.array(w))


def continue_load(start: InPlaneResult, rigid: BistripResult, force, *, parameter_step: float = 0.05,
                  max_steps: int = 400, degree: int = 5, scheme: str = "legendre", tol: float = 1e-10,
                  min_step: float = 1e-7):
    """The finite model from ``start`` (solved at ``rigid``'s force) along a straight line λ to ``force``.

    Pseudo-arclength continuation (``symfold.numerics.arclength.PseudoArclength``: tangent predictor,
    bordered Newton corrector), so limit points of λ are passed, not jumped. Returns (the solution at
    λ = 1 or None, one row {fraction, min and max κn,i over s, max |mi2|} per point, the stop reason:
    "reached", "turned_back" (λ fell below its start after a limit point), "corrector_failed" or
    "max_steps"); κn,i = κ sin αi, whose sign change is the strip passing through the flat state.
    """
    import scipy.sparse as sparse

    grading = rigid.solver.extra.get("grading", 0.0)
    mesh, residual, jacobian = _system(int(start.solver.nodes), int(degree), scheme, float(grading))
    begin, end = np.asarray(rigid.applied_force, dtype=float), np.asarray(force, dtype=float)
    n = start.vector.size
    along = np.zeros(n)
    along[-3:] = -(end - begin)  # only N(0) = N0 depends on the load: the last three equations

    def p_at(factor):
        return _parameters(rigid, start.in_plane_stiffness, begin + factor * (end - begin))

    def evaluate(w, factor):
        p = p_at(factor)
        return np.asarray(residual(w, p)).ravel(), sparse.csc_matrix(jacobian(w, p)), along

    arclength = PseudoArclength(evaluate, n, tol=tol, column_order="NATURAL",
                                residual=lambda w, factor: np.asarray(residual(w, p_at(factor))).ravel())
    tangent, test = arclength.tangent(start.vector, 0.0)
    if tangent[-1] < 0:
        tangent = -tangent
    point = CurvePoint(start.vector, 0.0, tangent, 0.0, 0, test)
    rows, reason, scale, cap = [], "max_steps", 1.0, 4.0 * parameter_step
    limit_points = 0
    for _ in range(max_steps):
        slope = abs(point.tangent[-1]) * np.sqrt(arclength.weights[1])
        ds = min(parameter_step / max(slope, 1e-12), cap) * scale
        new = arclength.step(point, ds)
        if new is None:
            scale *= 0.5
            if ds * 0.5 < min_step:
                reason = "corrector_failed"
                break
            continue
        scale = min(1.0, 2.0 * scale)
        if np.sign(new.tangent[-1]) != np.sign(point.tangent[-1]):
            limit_points += 1
        if (new.parameter - 1.0) * (point.parameter - 1.0) <= 0:
            landed = arclength.land(new, 1.0)
            if landed is not None:
                point, reason = landed, "reached"
                rows.append(_row(point, mesh, rigid, start, p_at))
                break
        point = new
        rows.append(_row(point, mesh, rigid, start, p_at))
        if point.parameter < 0.0:
            reason = "turned_back"
            break
    final = (_result(point.w, mesh, rigid, start.in_plane_stiffness, p_at(1.0), start.solver)
             if reason == "reached" else None)
    return final, rows, reason


def _row(point, mesh, rigid, start, p_at) -> dict:
    state = _result(point.w, mesh, rigid, start.in_plane_stiffness, p_at(point.parameter), start.solver)
    normal = state.curvature[:, None] * np.sin(state.alpha)
    return {"fraction": float(point.parameter), "min_normal_curvature": normal.min(axis=0).tolist(),
            "max_normal_curvature": normal.max(axis=0).tolist(),
            "max_in_plane_moment": float(np.max(np.abs(state.in_plane_moments)))}


def convergence_to_rigid(rigid: BistripResult, ratios=(1e1, 1e2, 1e3, 1e4, 1e5), **options) -> list[dict]:
    """max |Δκ|, |Δτ|, |Δm_i2| against ``rigid`` for EI_g / max EI in ``ratios``, with the observed rates
    (−d log Δ / d log EI_g between neighbours; 1 is first order in 1/EI_g)."""
    scale = max(rigid.parameters.bending_stiffness + rigid.parameters.torsional_stiffness)
    rows = []
    for ratio in sorted(ratios, reverse=True):
        try:
            result = solve_in_plane(rigid, ratio * scale, **options)
        except SolverError as failure:
            rows.append({"ratio": float(ratio), "curvature": None, "torsion": None, "in_plane_moments": None,
                         "failed": failure.status})
            continue
        rows.append({"ratio": float(ratio), **result.difference_to_rigid})
    rows.reverse()
    for before, after in zip(rows, rows[1:]):
        for key in ("curvature", "torsion", "in_plane_moments"):
            after[f"rate_{key}"] = float(-np.log(after[key] / before[key]) / np.log(after["ratio"] / before["ratio"])) \
                if (after[key] or 0) > RATE_FLOOR and (before[key] or 0) > RATE_FLOOR else None
    return rows


def finite_states_at(finite: InPlaneResult, stations) -> np.ndarray:
    """The finite model's state (8, m) at ``stations`` (arclength): its collocation polynomial."""
    extra = finite.solver.extra
    mesh, _, _ = _system(int(finite.solver.nodes), int(extra.get("degree", 5)), extra.get("scheme", "legendre"),
                         float(extra.get("grading", 0.0)))
    n_nodes = mesh.intervals + 1
    X_nodes = finite.vector[: NX * n_nodes].reshape(n_nodes, NX).T
    X_colloc = finite.vector[NX * n_nodes:].reshape(-1, NX).T
    return mesh.interpolate(X_nodes, X_colloc, np.asarray(stations, dtype=float) / finite.s[-1])


def refine_in_plane(finite: InPlaneResult, rigid: BistripResult, nodes: int, *, tol: float = 1e-10) -> InPlaneResult:
    """``finite`` solved again on ``nodes`` intervals (its degree and grading), Newton from its own collocation
    polynomial: the same branch on a finer mesh, for a mesh study. Raises SolverError with Newton's status."""
    extra = finite.solver.extra
    degree, scheme = int(extra.get("degree", 5)), extra.get("scheme", "legendre")
    grading = float(extra.get("grading", 0.0))
    begin = time.perf_counter()
    mesh, residual, jacobian = _system(int(nodes), degree, scheme, grading)
    L = finite.s[-1]
    at_nodes = finite_states_at(finite, mesh.nodes * L)
    at_colloc = finite_states_at(finite, mesh.collocation_stations.reshape(-1) * L)
    w = np.concatenate([at_nodes.ravel(order="F"), at_colloc.ravel(order="F")])
    p = _parameters(rigid, finite.in_plane_stiffness)

    def evaluate(v):
        return np.asarray(residual(v, p)).ravel(), jacobian(v, p).tocsc()

    for damping in ("none", "merit"):
        solve = deflated_newton(evaluate, w, Deflation(), tol=tol, max_iterations=40, column_order="NATURAL",
                                damping=damping)
        if solve.success:
            break
    if not solve.success:
        raise SolverError(f"the finite in-plane stiffness model did not converge on {nodes} intervals from its "
                          f"solution on {finite.solver.nodes}: {solve.status}", status=solve.status,
                          iterations=solve.iterations)
    info = SolverInfo(status="Solve_Succeeded", success=True, iterations=solve.iterations,
                      wall_time_s=time.perf_counter() - begin, nodes=int(nodes),
                      extra={**extra, "method": f"refined from {finite.solver.nodes} intervals"})
    return _result(solve.w, mesh, rigid, finite.in_plane_stiffness, p, info)


def _fields_at(finite: InPlaneResult, rigid: BistripResult, stations):
    """(κ, τ, in-plane moments (2, m)) of the finite solution at ``stations``."""
    X = finite_states_at(finite, stations)
    p = _parameters(rigid, finite.in_plane_stiffness)
    count = X.shape[1]
    _, kinematics, m2, _ = (np.array(v) for v in _mapped_moments(count)(X, np.tile(p[1:9, None], count),
                                                                        np.tile(p[9:13, None], count)))
    return X[0], kinematics[1], m2


def mesh_study(rigid: BistripResult, ratios=(1e1, 1e2, 1e3), meshes=(24, 48, 96), *, start_nodes: int | None = None,
               stations: int = 401, end_zone: float = 0.1, **options) -> list[dict]:
    """For each EI_g / max EI in ``ratios``: the finite model on each of ``meshes`` (``solve_in_plane`` on
    ``start_nodes`` intervals, default the first mesh, then solved again on each mesh from that solution: one
    branch on every mesh), its difference to ``rigid`` over ``stations``
    uniform stations (max |Δκ|, |Δτ|; also away from the ends, s/L in [end_zone, 1 − end_zone]), κ at s = 0,
    the largest in-plane moment, and the mesh's own error: the changes max |κ_n − κ_next| between successive
    meshes, with the observed order log2 of the ratio of successive changes (meshes doubling)."""
    scale = max(rigid.parameters.bending_stiffness + rigid.parameters.torsional_stiffness)
    L = rigid.parameters.length
    s = np.linspace(0.0, L, stations)
    inner = (s >= end_zone * L) & (s <= (1.0 - end_zone) * L)
    R = rigid.states_at(s)
    rows = []
    for ratio in ratios:
        solutions, failure, route = [], None, None
        try:
            start = solve_in_plane(rigid, ratio * scale, nodes=start_nodes or meshes[0], **options)
            route = start.solver.extra["method"]
            solutions = [start if nodes == start.solver.nodes else refine_in_plane(start, rigid, nodes)
                         for nodes in meshes]
        except SolverError as error:
            failure = error.status
        fields = [_fields_at(f, rigid, s) for f in solutions]
        changes = [float(np.max(np.abs(a[0] - b[0]))) for a, b in zip(fields, fields[1:])]
        orders = [float(np.log2(a / b)) if b > RATE_FLOOR and a > RATE_FLOOR else None
                  for a, b in zip(changes, changes[1:])]
        row = {"ratio": float(ratio), "meshes": [f.solver.nodes for f in solutions], "failed": failure, "route": route,
               "mesh_changes": changes, "observed_orders": orders}
        if fields:
            kappa, torsion, m2 = fields[-1]
            row.update({"curvature": float(np.max(np.abs(kappa - R[0]))),
                        "torsion": float(np.max(np.abs(torsion - R[2]))),
                        "curvature_inside": float(np.max(np.abs(kappa - R[0])[inner])),
                        "torsion_inside": float(np.max(np.abs(torsion - R[2])[inner])),
                        "in_plane_moments": float(np.max(np.abs(m2 - R[3:5]))) if np.all(np.isfinite(R[3:5]))
                        else None,
                        "max_in_plane_moment": float(np.max(np.abs(m2))), "end_curvature": float(kappa[0])})
        rows.append(row)
    for before, after in zip(rows, rows[1:]):
        for key in ("curvature", "torsion", "curvature_inside", "torsion_inside"):
            a, b = before.get(key), after.get(key)
            after[f"rate_{key}"] = (float(-np.log(b / a) / np.log(after["ratio"] / before["ratio"]))
                                    if a and b and a > RATE_FLOOR and b > RATE_FLOOR else None)
    return rows


def with_in_plane(rigid: BistripResult, in_plane_stiffness: float, **options) -> BistripResult:
    """``rigid`` with its finite in-plane counterpart under ``report["in_plane"]``."""
    finite = solve_in_plane(rigid, in_plane_stiffness, **options)
    return dataclasses.replace(rigid, report={**rigid.report, "in_plane": finite.to_dict()})


__all__ = ["InPlaneResult", "convergence_to_rigid", "finite_states_at", "mesh_study", "refine_in_plane", "rigid_state",
           "solve_in_plane", "with_in_plane"]
