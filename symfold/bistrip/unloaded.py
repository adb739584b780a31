"""Leaving the unloaded state: the singular start of the paper's end conditions (Lyapunov–Schmidt on the family).

With the paper's end conditions the unloaded uniform state is a singular point of the collocation
system: at N = 0 every crease whose κ is symmetric about the midpoint with M ≡ 0 satisfies κa = κb,
κ′a = −κ′b, so the unloaded equilibria form a one-parameter family F0 through the uniform state (exactly
for symmetric strips with τa = τb and for τa = −τb; nearly, for the presets' half-turn lengths,
otherwise). The curve of solutions of G(w, λ N0) = 0 through the uniform state is then the family
itself (λ ≡ 0), and a loaded branch leaves it only where the bifurcation equation holds: with ψ(a) the
left null vector of G_w at the family member a, Φ1(a) = ψ(a)ᵀ G_λ = s(a) · N0 = 0, s the force
sensitivity (Lyapunov–Schmidt at first order). :func:`branch_on_family` traces F0 in both directions,
finds the zero of Φ1 nearest to the uniform state, and enters the crossing branch there along its
direction (v, 1), G_w v = −G_λ (the right null direction of the extended system).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse

from symfold.bistrip.continuation import FAMILY_SLOPE, LoadCurve, unloaded_point
from symfold.errors import SolverError
from symfold.numerics.arclength import CurvePoint


@dataclass
class Start:
    """How the curve left the unloaded state: the first loaded point and what was found there."""

    point: CurvePoint  # a point with λ moving off zero, oriented towards the target's sign
    unloaded: CurvePoint
    kind: str  # "regular" | "branch_point"
    detail: dict = field(default_factory=dict)
    branch_point: CurvePoint | None = None  # the family member where the loaded branch crosses (λ = 0)


def left_null_vector(curve: LoadCurve, w, factor: float, right: np.ndarray) -> np.ndarray:
    """ψ with ψᵀ G_w = 0 at a point where G_w has the one-dimensional null space spanned by ``right`` (φ):
    the transposed bordered system [G_w b; φᵀ 0]ᵀ (ψ, μ) = (0, 1), regular for b outside the range of G_w
    (a fixed pseudo-random b)."""
    import scipy.sparse.linalg as sparse_linalg

    _, jacobian, _ = curve.evaluate(w, factor)
    right = right / np.linalg.norm(right)
    border = np.random.default_rng(7).standard_normal(curve.n)
    bordered = sparse.vstack([sparse.hstack([jacobian, sparse.csc_matrix(border[:, None])]),
                              sparse.csr_matrix(np.append(right, 0.0)[None, :])], format="csc")
    rhs = np.zeros(curve.n + 1)
    rhs[-1] = 1.0
    # SuperLU's default COLAMD order: in natural order these nearly singular factorisations were not accurate
    # enough to leave the family (branches turned back at load fractions ~1e-8 on most of the random loads).
    # The matrix itself is factorised and solved transposed: COLAMD puts its dense column b last, where the
    # transposed matrix's dense row filled the factors (40 intervals: 60k against 397k entries, 4 against 55 ms)
    psi = sparse_linalg.splu(bordered).solve(rhs, trans="T")[:-1]
    return psi / np.linalg.norm(psi)


def near_null_space(curve: LoadCurve, point: CurvePoint, relative: float = 1e-6, count: int = 2):
    """The (near-)null space of G_w at a singular unloaded state: the family's tangent φ1 (exact) and further
    directions with singular values below ``relative`` × max|G_w| (e.g. the twist mode of a crease that is
    almost exactly a half-turn, where τa = −τb lets a constant end couple along t(0) nearly through), by
    inverse iteration on G_w bordered by the directions already found. Returns [(φ, ψ, σ)]."""
    import scipy.sparse.linalg as sparse_linalg

    _, jacobian, _ = curve.evaluate(point.w, point.parameter)
    scale = float(abs(jacobian).max())
    phi = point.tangent[:-1] / np.linalg.norm(point.tangent[:-1])
    found = [(phi, left_null_vector(curve, point.w, point.parameter, phi), 0.0)]
    rng = np.random.default_rng(3)
    while len(found) < count:
        k = len(found)
        rights = np.column_stack([f[0] for f in found])
        lefts = np.column_stack([f[1] for f in found])
        bordered = sparse.vstack([sparse.hstack([jacobian, sparse.csc_matrix(lefts)]),
                                  sparse.hstack([sparse.csr_matrix(rights.T), sparse.csr_matrix((k, k))])],
                                 format="csc")
        try:
            lu = sparse_linalg.splu(bordered)
        except RuntimeError:
            break
        x, y = rng.standard_normal(curve.n + k), rng.standard_normal(curve.n + k)
        growth = 0.0
        for _ in range(6):
            x = lu.solve(x)
            growth = float(np.linalg.norm(x))
            x = x / growth
            y = lu.solve(y, trans="T")
            y = y / np.linalg.norm(y)
        sigma = 1.0 / growth
        if sigma > relative * scale:
            break
        right, left = x[:curve.n], y[:curve.n]
        found.append((right / np.linalg.norm(right), left / np.linalg.norm(left), sigma))
    return found


def force_sensitivity(curve: LoadCurve, w, psi) -> np.ndarray:
    """ψᵀ ∂G/∂N0_k for the three components of the paper's applied force: the bifurcation equation's
    coefficients, ψᵀ G_λ = force_sensitivity · N0 (Lyapunov–Schmidt at first order)."""
    out = np.zeros(3)
    base = curve.start.parameter_vector()
    for k in range(3):
        unit = np.zeros(3)
        unit[k] = 1.0
        direction = dataclasses.replace(curve.start, applied_force=tuple(unit)).parameter_vector() - base
        along = np.array(curve.system.parameter_derivative(w, base, direction)).ravel()
        out[k] = float(psi @ along)
    return out


def family_branch_direction(curve: LoadCurve, point: CurvePoint, null=None):
    """At a branch point on a family of unloaded equilibria (null vectors φ_k of G_w, ψ_kᵀ G_λ = 0): the
    crossing branch's direction (v, 1) with G_w v = −G_λ, from [G_w Ψ; Φᵀ 0] (v, μ) = (−G_λ, 0) (regular:
    Ψ spans the complement of the range, Φ that of the null space)."""
    import scipy.sparse.linalg as sparse_linalg

    null = null or near_null_space(curve, point, count=1)
    rights = np.column_stack([f[0] for f in null])
    lefts = np.column_stack([f[1] for f in null])
    k = rights.shape[1]
    _, jacobian, along = curve.evaluate(point.w, point.parameter)
    bordered = sparse.vstack([sparse.hstack([jacobian, sparse.csc_matrix(lefts)]),
                              sparse.hstack([sparse.csr_matrix(rights.T), sparse.csr_matrix((k, k))])], format="csc")
    solution = sparse_linalg.splu(bordered).solve(np.append(-along, np.zeros(k)))
    return np.append(solution[:-k], 1.0)


def unloaded_state(curve: LoadCurve) -> CurvePoint:
    """The unloaded uniform state on the curve, with its tangent and branch test.

    Where G_w is singular there (smallest singular value below ``FAMILY_SINGULAR`` of max|G_w|: the paper's ends
    at zero load, a family of unloaded equilibria) and the load is orthogonal to the family's sensitivity, the
    bordered system's tangent is an arbitrary mix of the family's direction and a crossing branch (which one
    depended on the unknowns' scaling: mode 1's walk reached the load in Appendix B's state and turned back in
    the regular one); the tangent is then the family's own, φ (right null vector, dλ = 0), so the start is
    treated as singular and the crossing branch chosen by the bifurcation equation (``leave_unloaded_state``).
    """
    w, iterations = unloaded_point(curve)
    tangent, test = curve.arclength.tangent(w, 0.0)
    phi = _family_direction(curve, w)
    if phi is not None:
        tangent = np.append(phi / np.sqrt(curve.arclength.weights[0]), 0.0)
    return CurvePoint(w, 0.0, tangent, 0.0, iterations, test)


#: σ_min(G_w) / max|G_w| below which the unloaded state is taken to lie on a family of unloaded equilibria
FAMILY_SINGULAR = 1e-6


def _family_direction(curve: LoadCurve, w):
    """The right null vector φ of G_w at the unloaded state when G_w is singular there, else None (inverse
    iteration on the sparse LU factors)."""
    import scipy.sparse.linalg as sparse_linalg

    _, jacobian, _ = curve.evaluate(w, 0.0)
    try:
        lu = sparse_linalg.splu(jacobian.tocsc())
    except RuntimeError:
        return None
    x = np.random.default_rng(5).standard_normal(curve.n)
    growth = 0.0
    for _ in range(4):
        x = lu.solve(x)
        growth = float(np.linalg.norm(x))
        x = x / growth
    if not np.isfinite(growth) or 1.0 / growth > FAMILY_SINGULAR * float(abs(jacobian).max()):
        return None
    return x


def is_singular_start(curve: LoadCurve, point: CurvePoint) -> bool:
    """Whether the curve through the unloaded state runs along λ = 0 (a family of unloaded equilibria)."""
    return abs(point.tangent[-1]) * np.sqrt(curve.arclength.weights[1]) <= FAMILY_SLOPE


@dataclass
class FamilyPoint:
    """A member of the unloaded family: the state, the family's tangent, ψ and the bifurcation function."""

    point: CurvePoint
    psi: np.ndarray
    sensitivity: np.ndarray  # s(a): ψ(a)ᵀ ∂G/∂N0_k
    value: float  # Φ1(a) = s(a) · N0
    offset: float  # signed arclength along the family from the uniform state


def _family_member(curve, point, previous_psi, force, offset):
    phi = point.tangent[:-1]
    psi = left_null_vector(curve, point.w, point.parameter, phi)
    if previous_psi is not None and psi @ previous_psi < 0:
        psi = -psi
    sensitivity = force_sensitivity(curve, point.w, psi)
    return FamilyPoint(point, psi, sensitivity, float(sensitivity @ force), offset)


def branch_on_family(curve: LoadCurve, unloaded: CurvePoint, *, steps: int = 30, ds: float = 0.02):
    """The zeros of the bifurcation function Φ1(a) = s(a) · N0 on the unloaded family, nearest first.

    The family is traced by the load curve whose load is the uniform state's sensitivity s(0) (for that load
    Φ1 ≠ 0 near the uniform state, so the solution curve through it is the family itself, λ ≡ 0), in both
    directions until κ reaches its bound or ``steps`` steps; ψ is kept continuous along it. Each sign change
    of Φ1 is located by the secant rule on the arclength. Returns the located members (FamilyPoint list).
    """
    force = np.asarray(curve.problem.applied_force, dtype=float) - np.asarray(curve.start.applied_force, dtype=float)
    first = _family_member(curve, unloaded, None, force, 0.0)
    scale = float(np.linalg.norm(first.sensitivity) * np.linalg.norm(force))
    if abs(first.value) <= 1e-12 * scale:
        return [first]
    tracer_load = first.sensitivity / np.linalg.norm(first.sensitivity) * np.linalg.norm(force)
    tracer = LoadCurve(dataclasses.replace(curve.problem, applied_force=tuple(float(v) for v in tracer_load)),
                       start=curve.start, ends=curve.ends, **curve.options)
    found = []
    for direction in (+1.0, -1.0):
        previous = dataclasses.replace(first, point=CurvePoint(unloaded.w, 0.0, direction * unloaded.tangent, 0.0),
                                       offset=0.0)
        step = ds
        for _ in range(steps):
            new = tracer.arclength.step(previous.point, step)
            if new is None:
                step *= 0.5
                if step < 1e-5:
                    break
                continue
            member = _family_member(curve, new, previous.psi, force, direction * new.arclength)
            if np.sign(member.value) != np.sign(previous.value):
                found.append(_locate(curve, tracer, previous, member, force, scale, direction))
                break
            previous, step = member, min(2 * step, 4 * ds)
    return sorted(found, key=lambda member: abs(member.offset))


def _locate(curve, tracer, low: FamilyPoint, high: FamilyPoint, force, scale, direction, iterations: int = 12):
    """Secant (Illinois) on the arclength between two family members with opposite Φ1."""
    a, b = low, high
    fa, fb = a.value, b.value
    for _ in range(iterations):
        gap = abs(b.offset - a.offset)
        fraction = fa / (fa - fb)
        middle_point = tracer.arclength.step(a.point, fraction * gap)
        if middle_point is None:
            break
        middle = _family_member(curve, middle_point, a.psi, force, a.offset + direction * fraction * gap)
        if abs(middle.value) <= 1e-10 * scale:
            return middle
        if np.sign(middle.value) == np.sign(fa):
            a, fa = middle, middle.value
            fb *= 0.5
        else:
            b, fb = middle, middle.value
            fa *= 0.5
    return a if abs(a.value) < abs(b.value) else b


def leave_unloaded_state(curve: LoadCurve, sign: float = 1.0, ds: float = 0.02, null=None) -> Start:
    """Leave the unloaded uniform state along the branch this curve's load selects (λ growing with ``sign``).

    Regular start (dλ/dσ ≠ 0 at the unloaded state): the curve itself. Singular start (the unloaded
    state on a family of unloaded equilibria): the branch crossing the family where the bifurcation
    equation s(a) · N0 = 0 holds nearest to the uniform state (``branch_on_family``), entered by
    switching branches there. Raises SolverError when the equation has no zero on the traced family.
    """
    unloaded = unloaded_state(curve)
    if not is_singular_start(curve, unloaded):
        point = unloaded
        if np.sign(unloaded.tangent[-1]) != np.sign(sign):
            point = CurvePoint(unloaded.w, 0.0, -unloaded.tangent, 0.0, unloaded.iterations, -unloaded.branch_test)
        return Start(point, unloaded, "regular")
    members = branch_on_family(curve, unloaded, ds=ds)
    if not members:
        raise SolverError("the unloaded state lies on a family of unloaded equilibria (the paper's end "
                          "conditions at zero load, or a nearly singular twist mode) and the bifurcation equation "
                          "has no zero on it for this load direction: no branch leaves the family along it",
                          status="no_branch_from_zero_load")
    member = members[0]
    at = CurvePoint(member.point.w, 0.0, np.append(member.point.tangent[:-1], 0.0), 0.0)
    direction = family_branch_direction(curve, at, null if member.offset == 0.0 else None)
    switched = curve.arclength.switch_branch(at, at, ds, prefer_parameter_sign=sign, direction=direction)
    if np.sign(switched.tangent[-1]) != np.sign(sign):
        switched = CurvePoint(switched.w, switched.parameter, -switched.tangent, switched.arclength,
                              switched.iterations, -switched.branch_test, switched.info)
    # the first unknown at s = 0: θ(0) in the regular state (κ(0) in Appendix B's)
    detail = {"family_offset": member.offset, "first_state_at_start": float(member.point.w[0]),
              "other_branch_points": [{"family_offset": m.offset, "first_state_at_start": float(m.point.w[0])}
                                      for m in members[1:]]}
    return Start(switched, unloaded, "branch_point", detail, at)
