"""A solved bistrip state packaged as a result: dense output, crease rebuild, fixed-frame end quantities, strips.

Whatever solved the BVP (collocation by IPOPT or Newton, scipy's solve_bvp, a continuation step),
:func:`assemble_result` turns its state into a :class:`~symfold.bistrip.model.BistripResult`: the
crease rebuilt by Frenet–Serret integration of the dense output, the resultant force and moments in
the fixed frame (the crease frame at s = 0: x = t(0), y = n(0), z = b(0)), the stored energy, the
strips and their intersection test.
"""
from __future__ import annotations

import dataclasses
from functools import lru_cache

import numpy as np

from symfold.bistrip.ends import BINORMAL as BINORMAL_ROWS
from symfold.bistrip.ends import (
    FRAME_AT_START,
    FRAME_SIZE,
    NORMAL,
    POSITION,
    STATE_SIZE,
    TANGENT,
    end_quantities,
    energy_density,
)
from symfold.bistrip.ends import reference as unloaded_reference
from symfold.bistrip.model import (
    CURVATURE,
    CURVATURE_DERIVATIVE,
    FORCE,
    MULTIPLIERS,
    TORSION,
    BistripParameters,
    BistripResult,
    frame_angles,
    global_moment,
)
from symfold.bistrip.regular import check_fold_open, flat_crossings
from symfold.bistrip.regular import kinematics as regular_kinematics
from symfold.bistrip.strips import build_and_test_strips, projected_inflections
from symfold.errors import GeometryError
from symfold.geometry.frenet import FrenetCurve, integrate_frenet


class CollocationPolynomial:
    """The collocation solution between the mesh points: the piecewise polynomial through the mesh and
    collocation values (``Mesh.interpolate``), on arclength s ∈ [0, L]; ``rows`` selects state entries."""

    def __init__(self, mesh, Xn, Xc, length: float, rows=slice(0, STATE_SIZE)):
        self.mesh, self.Xn, self.Xc, self.length, self.rows = mesh, Xn[rows], Xc[rows], float(length), rows

    def __call__(self, stations):
        return self.mesh.interpolate(self.Xn, self.Xc, np.asarray(stations, dtype=float) / self.length)

    def entries(self, stations, rows) -> np.ndarray:
        """The state entries ``rows`` alone at ``stations`` (the same values as those rows of a call: the
        interpolation is entry by entry)."""
        return self.mesh.interpolate(self.Xn[rows], self.Xc[rows], np.asarray(stations, dtype=float) / self.length)

    def curvature_and_torsion(self, stations) -> np.ndarray:
        """κ, τ (2, m) at ``stations`` of an Appendix-B state's polynomial (what the crease rebuild integrates)."""
        return self.entries(stations, [CURVATURE, TORSION])

    def derivative(self, stations):
        """d/ds of the collocation polynomial at ``stations`` (the Lagrange basis differentiated exactly)."""
        mesh, stations = self.mesh, np.asarray(stations, dtype=float) / self.length
        tau, d = mesh.tau, mesh.degree
        k = np.clip(np.searchsorted(mesh.nodes, stations, side="right") - 1, 0, mesh.intervals - 1)
        local = (stations - mesh.nodes[k]) / mesh.widths[k]
        out = np.zeros((self.Xn.shape[0], stations.size))
        for j in range(d + 1):
            basis = np.poly1d([1.0])
            for r in range(d + 1):
                if r != j:
                    basis *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
            slope = np.polyder(basis)(local) / (mesh.widths[k] * self.length)
            column = self.Xn[:, k] if j == 0 else self.Xc[:, k * d + j - 1]
            out += column * slope
        return out


@lru_cache(maxsize=1)
def _frame_matrix():
    """A(state) with D_j′ = Ω × D_j, r′ = D3 written frame′ = A frame (the generated kinematics are linear in
    the frame, so A is their Jacobian; it depends on κ and τ only)."""
    import casadi as ca

    from symfold.generated import bistrip_ends as generated_ends

    state, frame = ca.SX.sym("state", STATE_SIZE), ca.SX.sym("frame", FRAME_SIZE)
    matrix = ca.jacobian(generated_ends.bistrip_frame_rhs()(state, frame), frame)
    assert not ca.depends_on(matrix, frame)
    return ca.Function("bistrip_frame_matrix", [state], [matrix])


def collocation_frames(mesh, Xc, length: float) -> np.ndarray:
    """Frames and positions (12, nodes) from κ, τ at the collocation points by the same Gauss collocation
    as the pinned and clamped transcriptions (superconvergent at the mesh points), the fixed frame at s = 0.

    The frame kinematics are linear, so each interval's collocation equations are solved at once and the
    interval maps chained (``Mesh.solve_linear``); on a mesh of unit length the right-hand side is L·A."""
    Xc = np.asarray(Xc, dtype=float)
    states = np.zeros((STATE_SIZE, Xc.shape[1]))
    states[[CURVATURE, TORSION]] = Xc[[CURVATURE, TORSION]]
    blocks = np.asarray(_frame_matrix().map(Xc.shape[1])(states))  # (12, 12·points), one block per point
    matrices = float(length) * blocks.reshape(FRAME_SIZE, Xc.shape[1], FRAME_SIZE).transpose(1, 0, 2)
    nodes, _ = mesh.solve_linear(matrices, FRAME_AT_START)
    return nodes


#: the last stations a dense output was evaluated at, and its κ, τ there: integrate_frenet asks for κ and then
#: τ at the same stations, and one evaluation gives both
_LAST_SAMPLES: list = [None, None, None]


def _curvature_and_torsion(dense, stations) -> np.ndarray:
    """κ, τ (2, m) of a dense output at ``stations``: the interpolant's own ``curvature_and_torsion`` (which
    evaluates only what they need: for the regular state θ and τ, 2 of its 8 entries, and κ alone of the
    kinematics) or those rows of the whole state (a callable such as solve_bvp's)."""
    own = getattr(dense, "curvature_and_torsion", None)
    return own(stations) if own is not None else np.asarray(dense(stations), dtype=float)[[CURVATURE, TORSION]]


def _sampled(dense, stations) -> np.ndarray:
    key = (stations.shape, stations.tobytes())
    if _LAST_SAMPLES[0] is not dense or _LAST_SAMPLES[1] != key:
        _LAST_SAMPLES[:] = [dense, key, _curvature_and_torsion(dense, stations)]
    return _LAST_SAMPLES[2]


def _field(dense, row: int):
    """κ (``row`` CURVATURE) or τ (TORSION) of the collocation polynomial as a function of s (scalars or arrays),
    for integrate_frenet: the crease is rebuilt from the solution's own interpolant (no spline of its samples)."""
    pick = {CURVATURE: 0, TORSION: 1}[row]

    def value(stations):
        out = _sampled(dense, np.atleast_1d(np.asarray(stations, dtype=float)))[pick].copy()
        return out if np.ndim(stations) else float(out[0])
    return value


def check_admissible(s, X, parameters: BistripParameters):
    """Raise GeometryError at the first station with κ ≤ |κgi| or α1 ≈ α2 (singular system)."""
    kappa = X[CURVATURE]
    for i, g in enumerate(parameters.geodesic_curvatures):
        bad = np.flatnonzero(kappa <= abs(g))
        if bad.size:
            raise GeometryError(f"geodesic curvature |kappa_g{i + 1}| = {abs(g):.6g} is above the crease "
                                f"curvature {kappa[bad[0]]:.6g}", station=float(s[bad[0]]), field="curvature")
    alpha = frame_angles(X, parameters)
    gap = np.abs(np.sin(alpha[1] - alpha[0]))
    bad = np.flatnonzero(gap < 1e-8)
    if bad.size:
        raise GeometryError("alpha1 = alpha2: the bistrip system is singular (it divides by sin(alpha2 - alpha1))",
                            station=float(s[bad[0]]), field="geodesic_curvatures")
    return alpha


def torsion_flags(tau, field_tolerance, curvature) -> dict:
    """Whether τ changes sign or vanishes, counting values within the field accuracy as zero (at least
    1e-12 of the curvature's scale: round-off)."""
    tau = np.asarray(tau, dtype=float)
    tolerance = max(float(field_tolerance or 0.0), 1e-12 * max(1.0, float(np.max(np.abs(curvature)))))
    return {"torsion_tolerance": tolerance,
            "torsion_changes_sign": bool(tau.min() < -tolerance and tau.max() > tolerance),
            "torsion_free": bool(np.max(np.abs(tau)) <= tolerance)}


def stored_energy(dense, s, parameters: BistripParameters, points: int = 8) -> float:
    """∫ W ds of a dense output over [s0, sN], Gauss–Legendre with ``points`` nodes per mesh interval."""
    nodes, weights = np.polynomial.legendre.leggauss(points)
    s = np.asarray(s, dtype=float)
    half = 0.5 * np.diff(s)
    stations = (0.5 * (s[:-1] + s[1:])[:, None] + half[:, None] * nodes[None, :]).ravel()
    values = energy_density(np.asarray(dense(stations), dtype=float), parameters)
    return float(np.sum(values.reshape(-1, points) * weights[None, :] * half[:, None]))


def _curve_from_frames(s, X, frames):
    return FrenetCurve(s=np.asarray(s, dtype=float), position=frames[POSITION].T.copy(),
                       tangent=frames[TANGENT].T.copy(), normal=frames[NORMAL].T.copy(),
                       binormal=frames[BINORMAL_ROWS].T.copy(),
                       curvature=X[CURVATURE].copy(), torsion=X[TORSION].copy())


def _fine_stations(s, refine=8):
    s = np.asarray(s, dtype=float)
    return np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(refine)[None, :] / refine).ravel(), s[-1])


def _fixed_frame(problem, X, frames, curve, moment_ends=None):
    """Force, moments at both ends and the chord in the fixed frame; frames (12, n) or the rebuilt curve.
    ``moment_ends``: M (2, 3) on the crease frame at both ends (the regular state's own, where the multipliers
    of X may be unbounded), resolved on the fixed frame in place of the one from X."""
    if frames is None:  # the rebuilt crease's frames: (D1, D2, D3) = (n, b, t)
        frames = np.zeros((FRAME_SIZE, X.shape[1]))
        frames[NORMAL], frames[BINORMAL_ROWS] = curve.normal.T, curve.binormal.T
        frames[TANGENT], frames[POSITION] = curve.tangent.T, (curve.position - curve.position[0]).T
    ends = X[:, [0, -1]]
    force, moment, chord = end_quantities(ends, frames[:, [0, -1]], problem.parameters)
    if moment_ends is not None:  # M = M1 D1 + M2 D2 + M3 D3 (eq:globalmoment's components on the frame)
        at_ends = frames[:, [0, -1]]
        moment = sum(at_ends[rows] * np.asarray(moment_ends).T[j] for j, rows in
                     enumerate((NORMAL, BINORMAL_ROWS, TANGENT)))
    return force[:, 0], moment.T, frames[POSITION, -1] - frames[POSITION, 0], chord[:, -1]


def _load_and_shortening(problem, force_fixed, end_to_end):
    """(axial load P, shortening d, work-conjugate end displacement) of a solution."""
    ref = unloaded_reference(problem.parameters)
    chord_length = float(np.linalg.norm(end_to_end))
    if problem.ends == "pinned":
        load = -float(force_fixed @ end_to_end) / chord_length
        shortening = ref.chord_length - chord_length
        return load, shortening, shortening
    if problem.ends == "clamped":
        return -float(force_fixed @ ref.axis), ref.chord_length - float(end_to_end @ ref.axis), \
            ref.chord_length - float(end_to_end @ ref.axis)
    # the paper's ends: N0 is a dead load in the fixed frame (the crease frame at s = 0); the work of the
    # end forces (−N0 at s = 0, N0 at s = L) is N0 · (c − c_u), so the conjugate displacement is along N0
    size = float(np.linalg.norm(force_fixed))
    unloaded = ref.frame_at_end[9:12]
    displacement = float(force_fixed @ (end_to_end - unloaded)) / size if size > 0 else 0.0
    return None, None, displacement


def assemble_result(s, X, problem, info, build_strips=True, dense=None, frames=None, frame_dense=None,
                    field_tolerance: float = 0.0, light: bool = False, regular=None) -> BistripResult:
    """Package a solved state X (8 or 20, n) at stations s: rebuild the crease, the end quantities and the strips.

    ``frames``: the fixed-frame kinematics (12, n) carried by pinned and clamped solutions; otherwise the
    frames of the rebuilt crease are used. ``field_tolerance``: the accuracy of κ, τ, below which the
    torsion counts as zero (for the sign flags of the report). ``regular``: the regular state's dense output
    (``symfold.bistrip.regular``) when X was mapped from it: the frame angles αi = atan2(κni, κgi) (each
    flank's side from the sign of κni, station by station) and M come from it, no κ > |κgi| is required, and
    the report flags the stations where the multipliers m12, m22 (NaN in X there) blow up.
    """
    parameters = problem.parameters
    X = np.asarray(X, dtype=float)[:STATE_SIZE]
    if regular is None:
        alpha = check_admissible(s, X, parameters)
        M = global_moment(X, parameters).T
    else:
        kin = regular_kinematics(regular(s)[:STATE_SIZE], parameters)
        check_fold_open(s, kin)
        alpha, M = kin.alpha.T, kin.global_moment
    if light and frames is not None:  # a path point: the crease from the collocation's own kinematics
        curve = _curve_from_frames(s, X, frames)
        shape_points = curve.position
    elif dense is None:
        curve = integrate_frenet(s, X[CURVATURE], X[TORSION])
        shape_points = curve.position
    else:  # integrate on a finer grid sampled from the solution's own interpolant
        refine = 8  # every interval [s_k, s_k+1] in 8 equal parts: the mesh points are every 8th point
        s = np.asarray(s, dtype=float)
        fine = _fine_stations(s, refine)
        fine_curve = integrate_frenet(fine, _field(dense, CURVATURE), _field(dense, TORSION))
        shape_points = fine_curve.position  # the shape test uses the finely sampled crease
        pick = np.arange(0, fine.size, refine)
        curve = dataclasses.replace(
            fine_curve, s=fine[pick], position=fine_curve.position[pick], tangent=fine_curve.tangent[pick],
            normal=fine_curve.normal[pick], binormal=fine_curve.binormal[pick],
            curvature=fine_curve.curvature[pick], torsion=fine_curve.torsion[pick])
        curve = dataclasses.replace(curve, s=np.asarray(s, dtype=float))
    force_fixed, end_moments, end_to_end, chord_frenet = _fixed_frame(
        problem, X, frames, curve, None if regular is None else M[[0, -1]])
    load, shortening, displacement = _load_and_shortening(problem, force_fixed, end_to_end)
    tau = X[TORSION]
    report = {
        "global_moment_start": M[0].tolist(),
        "global_moment_end": M[-1].tolist(),
        "torsion_range": [float(tau.min()), float(tau.max())],
        **torsion_flags(tau, field_tolerance, X[CURVATURE]),
        "curvature_range": [float(X[CURVATURE].min()), float(X[CURVATURE].max())],
        "min_curvature_margin": float(X[CURVATURE].min() - max(abs(g) for g in parameters.geodesic_curvatures)),
        "projected_inflections": None if light else projected_inflections(shape_points),
        "chord_frenet_end": chord_frenet.tolist(),
    }
    if regular is not None:
        report.update(_regular_report(s, kin, flat_crossings(regular, s, parameters)))
    if problem.ends == "paper":
        report["implied_end_couples"] = {
            "start_twisting_couple": float(M[0, 2]),
            "start_moment_magnitude": float(np.linalg.norm(end_moments[0])),
            "end_moment_magnitude": float(np.linalg.norm(end_moments[1])),
            "note": "M1 = M2 = 0 at s = 0 leaves a twisting couple M3 about the tangent there; the far end carries "
                    "M(L) = M(0) - (r(L) - r(0)) x N; neither is applied by a pinned rig",
        }
    surfaces_intersect, strips = False, ()
    if build_strips and not light:
        strip_curve, strip_X, strip_alpha = curve, X, alpha
        if dense is not None:
            # strips on a uniform grid 4x finer than the mesh, sampled from the solution's own
            # interpolant: the intersection test then does not depend on how the mesh is graded
            strip_s = np.linspace(float(s[0]), float(s[-1]), 4 * (len(s) - 1) + 1)
            strip_X = np.asarray(dense(strip_s), dtype=float)
            strip_alpha = (check_admissible(strip_s, strip_X, parameters) if regular is None else
                           regular_kinematics(regular(strip_s)[:STATE_SIZE], parameters).alpha.T)
            strip_curve = integrate_frenet(strip_s, _field(dense, CURVATURE), _field(dense, TORSION))
        surfaces_intersect, strips, strip_report = build_and_test_strips(strip_curve, strip_X, strip_alpha,
                                                                         parameters)
        report.update(strip_report)
    energy = stored_energy(dense, s, parameters) if dense is not None else float(
        np.trapezoid(energy_density(X, parameters), s) if hasattr(np, "trapezoid") else
        np.trapz(energy_density(X, parameters), s))
    return BistripResult(
        s=np.asarray(s), curvature=X[CURVATURE].copy(), curvature_derivative=X[CURVATURE_DERIVATIVE].copy(),
        torsion=X[TORSION].copy(), m12=X[MULTIPLIERS[0]].copy(), m22=X[MULTIPLIERS[1]].copy(),
        internal_force=X[FORCE].T.copy(), global_moment=M, alpha=alpha.T,
        crease_xyz=curve.position, surfaces_intersect=bool(surfaces_intersect),
        applied_force=tuple(float(v) for v in problem.applied_force), torsion_ends=problem.torsion_ends,
        parameters=parameters, solver=info, report=report, strips=strips, interpolant=dense,
        ends=problem.ends, control=problem.control if problem.ends != "paper" else "force",
        end_moments=end_moments, force_fixed=force_fixed, end_to_end=end_to_end, load=load, shortening=shortening,
        end_displacement=displacement, energy=energy, frame_interpolant=frame_dense, problem=problem,
        regular_interpolant=regular)


def _regular_report(s, kin, crossings) -> dict:
    """What the regular state adds to the report: normal curvatures' signs, the flat crossings (sin θ = 0) and
    where the multipliers m12, m22 blow up (a crossing with M1 ≠ 0, or a mesh point where they are NaN)."""
    normal = kin.normal_curvature
    stations = sorted({float(s[i]) for i in kin.blow_up_stations}
                      | {c["station"] for c in crossings if c["multipliers_blow_up"]})
    return {"state": "regular",
            "min_normal_curvature": [float(v) for v in normal.min(axis=0)],
            "normal_curvature_changes_sign": [bool(normal[:, i].min() < 0 < normal[:, i].max()) for i in range(2)],
            "flat_crossings": crossings,
            "multipliers_blow_up": bool(stations),
            "multiplier_blow_up_stations": stations}
