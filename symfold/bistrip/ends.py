"""End conditions of the bistrip BVP: the paper's (eq:bvp), pinned ends and clamped ends of a compression test.

Conditions against unknowns (docs/bistrip.md, "End conditions"), written below for Appendix B's state x; in
the regular state y = (θ, θ′, τ, M1, M2, N) (the solver's, ``symfold.bistrip.formulation``) κ, κ′ and M come
from the derived kinematics of y, the paper's κa = κb, κ′a = −κ′b are θa = θb, θ′a = −θ′b, natural ends are
θ′ = 0 and the clamped κ = κu is θ = θu (the unloaded fold angle):

* ``paper`` (eq:bvp): the intrinsic state x (8 unknowns per point) with κa = κb, κ′a = −κ′b, τa = ±τb,
  M1 = M2 = 0 at s = 0 and N(0) = N0 in the crease frame: 8 conditions.
  Natural ends (``fold_ends="natural"``) replace κa = κb, κ′a = −κ′b by θ′(0) = θ′(L) = 0 for the fold
  angle θ = α1 − α2: with αi = arccos(κgi/κ), θ′ = κ′ (κg1/sin α1 − κg2/sin α2)/κ², and the bracket
  vanishes only for κg1 = κg2, so θ′ = 0 is κ′ = 0 (tests/test_bistrip_path.py checks this in SymPy).
  They are not H = ∂W/∂κ′ = 0 (the pinned ends' condition, which involves τ). They remove the family of
  unloaded equilibria (docs/bistrip.md, "The unloaded family and natural ends").
* ``pinned`` (ball joints, force along the chord): x and the fixed-frame kinematics (frame D1, D2, D3
  and position r: 12 more states, ``derivations/bistrip_ends.py``), 20 unknowns per point. Conditions:
  the frame and position at s = 0 (12: the fixed axes are the crease frame there), M(0) = 0 (3),
  H(0) = H(L) = 0 (2: the fold angle is free at a ball joint, H = ∂W/∂κ′), two components of M(L) (2:
  the third follows from N·M, which is constant along the crease, ``moment_axes``) and the load
  N·c = −P |c| or the shortening |c| = ℓ0 − d (1): 20. M(0) = M(L) = 0 makes the force parallel to
  the chord c = r(L) − r(0).
* ``clamped`` (both end frames held): the same 20 unknowns; the frame and position at s = 0 (12), κ(0)
  and κ(L) at the unloaded value (2: the strips' end frames fix the fold angle, α_i = arccos(κgi/κ)),
  the frame at s = L (3, ``bistrip_clamp_residual``), the end's position across the loading axis (2)
  and the load N·e = −P or the shortening e·c = ℓ0 − d along the axis e (1): 20.

The loading axis, the clamped end frame and ℓ0 are those of the unloaded uniform state (a circular
arc of curvature κu), computed exactly (the exponential Frenet integrator is exact for constant κ, τ).
P > 0 compresses.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold.bistrip import formulation
from symfold.bistrip.frames import BINORMAL, FRAME_SIZE, NORMAL, POSITION, TANGENT
from symfold.bistrip.guess import uniform_state_curvature
from symfold.bistrip.model import CURVATURE, CURVATURE_DERIVATIVE, FORCE, TORSION, BistripParameters
from symfold.errors import SpecError
from symfold.generated import bistrip as generated_bistrip
from symfold.generated import bistrip_ends as generated_ends
from symfold.generated import bistrip_energy as generated_energy
from symfold.geometry.frenet import integrate_frenet

ENDS = ("paper", "pinned", "clamped")
#: the fold-angle conditions of the paper's ends: eq:bvp's κa = κb, κ′a = −κ′b, or natural ends θ′(0) = θ′(L) = 0
FOLD_ENDS = ("paper", "natural")
CONTROLS = ("load", "shortening")
STATE_SIZE = 8
#: The fixed frame is the crease frame at s = 0: x = t(0), y = n(0), z = b(0) (as the crease rebuild).
FRAME_AT_START = np.zeros(FRAME_SIZE)
FRAME_AT_START[NORMAL] = (0.0, 1.0, 0.0)
FRAME_AT_START[BINORMAL] = (0.0, 0.0, 1.0)
FRAME_AT_START[TANGENT] = (1.0, 0.0, 0.0)

#: Entries of the end-data block of the NLP parameter vector (unused entries are zero).
END_DATA_NAMES = (generated_ends.ELEMENTS["prescribed_frame"]
                  + tuple(f"axis_{a}" for a in "xyz") + tuple(f"lateral_1_{a}" for a in "xyz")
                  + tuple(f"lateral_2_{a}" for a in "xyz") + ("end_curvature", "target"))
END_DATA_SIZE = len(END_DATA_NAMES)
_END = {name: k for k, name in enumerate(END_DATA_NAMES)}


@dataclass(frozen=True)
class EndConditions:
    """Which end conditions the collocation equations impose (hashable: equations are cached on it)."""

    kind: str = "paper"
    control: str = "load"  # pinned/clamped: "load" (axial force P) or "shortening" (end shortening d)
    moment_axes: tuple = (1, 2)  # pinned: the Frenet components of M(L) imposed (0, 1, 2 = D1, D2, D3)
    fold_ends: str = "paper"  # paper ends: "paper" (κa = κb, κ′a = −κ′b) or "natural" (θ′ = 0: κ′a = κ′b = 0)
    state: str = formulation.REGULAR  # the collocation's unknowns: the regular y, or Appendix B's x (a cross-check)

    @property
    def state_size(self) -> int:
        return STATE_SIZE if self.kind == "paper" else STATE_SIZE + FRAME_SIZE


PAPER = EndConditions()


def check_ends(ends: str, control: str = "load") -> None:
    if ends not in ENDS:
        raise SpecError("ends", f"must be one of {', '.join(ENDS)}, got {ends!r}")
    if control not in CONTROLS:
        raise SpecError("control", f"must be one of {', '.join(CONTROLS)}, got {control!r}")


# --------------------------------------------------------------------------------------------
# the unloaded reference: a circular arc of the uniform state's curvature
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Reference:
    """The unloaded uniform state's geometry: loading axis, chord length and the frame at s = L."""

    curvature: float
    frame_at_end: np.ndarray  # (12,) frame and position at s = L, fixed components
    chord_length: float  # ℓ0 = |r(L) − r(0)|
    axis: np.ndarray  # e = chord / ℓ0
    lateral: tuple  # two unit vectors across e

    def end_data(self, control: str, value: float, kind: str) -> np.ndarray:
        """The end-data block of the NLP parameters for a load P or a shortening d."""
        data = np.zeros(END_DATA_SIZE)
        data[[_END[n] for n in generated_ends.ELEMENTS["prescribed_frame"]]] = self.frame_at_end[:9]
        data[[_END[f"axis_{a}"] for a in "xyz"]] = self.axis
        data[[_END[f"lateral_1_{a}"] for a in "xyz"]] = self.lateral[0]
        data[[_END[f"lateral_2_{a}"] for a in "xyz"]] = self.lateral[1]
        data[_END["end_curvature"]] = self.curvature
        data[_END["target"]] = value if control == "load" else self.chord_length - value
        return data


@lru_cache(maxsize=64)
def reference(parameters: BistripParameters) -> Reference:
    kappa = uniform_state_curvature(parameters)
    s = np.linspace(0.0, parameters.length, 3)
    def uniform(value):  # κ, τ constant: exact on one substep per interval (helix), no spline of samples
        return lambda stations: np.full(np.shape(stations), value) if np.ndim(stations) else value

    curve = integrate_frenet(s, uniform(kappa), uniform(0.0), method="exponential", substeps=1)
    frame = np.zeros(FRAME_SIZE)
    frame[NORMAL], frame[BINORMAL] = curve.normal[-1], curve.binormal[-1]
    frame[TANGENT], frame[POSITION] = curve.tangent[-1], curve.position[-1]
    chord = curve.position[-1] - curve.position[0]
    length = float(np.linalg.norm(chord))
    if length < 1e-9 * parameters.length:
        raise SpecError("length", "the unloaded crease closes on itself (zero chord): no loading axis for "
                                  "pinned or clamped ends")
    axis = chord / length
    across = np.cross(axis, curve.binormal[0])
    if np.linalg.norm(across) < 1e-9:
        across = np.cross(axis, curve.normal[0])
    first = across / np.linalg.norm(across)
    second = np.cross(axis, first)
    for array in (frame, axis, first, second):  # shared by every caller (lru_cache): read-only
        array.setflags(write=False)
    return Reference(float(kappa), frame, length, axis, (first, second))


# --------------------------------------------------------------------------------------------
# the conditions (CasADi)
# --------------------------------------------------------------------------------------------
def paper_start_conditions(ends: EndConditions, xa, params, geodesic, applied_force):
    """The paper's conditions at s = 0 alone: M1 = M2 = 0 and N(0) = N0 (5)."""
    Ma = formulation.global_moment(ends.state, xa, params, geodesic)
    return [Ma[0], Ma[1], xa[FORCE] - applied_force]


def paper_fold_conditions(ends: EndConditions, xa, xb, params, geodesic, sign):
    """The paper's conditions linking the ends: κa = κb, κ′a = −κ′b (or natural θ′a = θ′b = 0), τa = ±τb (3)."""
    if ends.fold_ends == "natural":
        fold = [formulation.fold_derivative(ends.state, xa), formulation.fold_derivative(ends.state, xb)]
    elif ends.state == formulation.REGULAR:
        # θa = θb, θ′a = −θ′b: κ = κ(θ) with κgi constant, and αi = arccos(κgi/κ) is one-to-one in (0, π), so
        # wherever Appendix B's coordinates hold these are κa = κb, κ′a = −κ′b; at the mirror pair's flat
        # crossing κ(θ) = κ(−2π − θ) and κa = κb would admit a second, unrelated root (tests/test_bistrip_regular.py)
        fold = [xa[formulation.FOLD_ANGLE] - xb[formulation.FOLD_ANGLE],
                xa[formulation.FOLD_ANGLE_DERIVATIVE] + xb[formulation.FOLD_ANGLE_DERIVATIVE]]
    else:
        a = formulation.intrinsic(ends.state, xa, params, geodesic)
        b = formulation.intrinsic(ends.state, xb, params, geodesic)
        fold = [a[CURVATURE] - b[CURVATURE], a[CURVATURE_DERIVATIVE] + b[CURVATURE_DERIVATIVE]]
    return fold + [xa[TORSION] - sign * xb[TORSION]]


def conditions(ends: EndConditions, xa, xb, params, geodesic, applied_force, sign, data):
    """The end conditions as a column of residuals (8 for the paper's ends, 20 with the frame), in the
    state ``ends.state`` (``symfold.bistrip.formulation``)."""
    if ends.kind == "paper":
        start = paper_start_conditions(ends, xa, params, geodesic, applied_force)
        fold = paper_fold_conditions(ends, xa, xb, params, geodesic, sign)
        return ca.vertcat(*fold[:2], fold[2], start[0], start[1], start[2])
    state = ends.state
    Ma = formulation.global_moment(state, xa, params, geodesic)
    ia = formulation.intrinsic(state, xa, params, geodesic)
    ib = formulation.intrinsic(state, xb, params, geodesic)
    frame_a, frame_b = xa[STATE_SIZE:], xb[STATE_SIZE:]
    gauge = frame_a - ca.DM(FRAME_AT_START)
    force_fixed, _, _ = generated_ends.bistrip_end_quantities()(ib, params, geodesic, frame_b)
    chord = frame_b[POSITION]  # r(0) = 0
    target = data[_END["target"]]
    if ends.kind == "pinned":
        _, Ha = generated_energy.bistrip_energy_density()(ia, params, geodesic)
        _, Hb = generated_energy.bistrip_energy_density()(ib, params, geodesic)
        Mb = formulation.global_moment(state, xb, params, geodesic)
        length = ca.sqrt(ca.dot(chord, chord))
        control = (ca.dot(force_fixed, chord) + target * length if ends.control == "load" else length - target)
        return ca.vertcat(gauge, Ma, Ha, Hb, *[Mb[k] for k in ends.moment_axes], control)
    axis = data[[_END[f"axis_{a}"] for a in "xyz"]]
    lateral = [data[[_END[f"lateral_{k}_{a}"] for a in "xyz"]] for k in (1, 2)]
    prescribed = data[[_END[n] for n in generated_ends.ELEMENTS["prescribed_frame"]]]
    rotation = generated_ends.bistrip_clamp_residual()(frame_b, prescribed)
    kappa_end = data[_END["end_curvature"]]
    control = (ca.dot(force_fixed, axis) + target if ends.control == "load" else ca.dot(chord, axis) - target)
    if state == formulation.REGULAR:  # the unloaded fold angle θu = α1 − α2 at κu (eq:framerela), as above
        unloaded = ca.vertcat(kappa_end, ca.SX.zeros(STATE_SIZE - 1))
        alpha_end = generated_bistrip.bistrip_alpha()(unloaded, geodesic)[0]
        theta_end = alpha_end[0] - alpha_end[1]
        fold = (xa[formulation.FOLD_ANGLE] - theta_end, xb[formulation.FOLD_ANGLE] - theta_end)
    else:
        fold = (ia[CURVATURE] - kappa_end, ib[CURVATURE] - kappa_end)
    return ca.vertcat(gauge, *fold, rotation,
                      ca.dot(chord, lateral[0]), ca.dot(chord, lateral[1]), control)


def moment_axes_for(chord_frenet) -> tuple:
    """Pinned ends: impose the components of M(L) across the chord's largest Frenet component.

    N·M is constant along the crease (eq:N&Mvector) and vanishes at s = 0, so at s = L the component
    of M along the axis k* with the largest |N_k| follows from the other two; N is parallel to the
    chord at the solution, so k* is the chord's largest component (defined even at zero load).
    """
    largest = int(np.argmax(np.abs(np.asarray(chord_frenet, dtype=float))))
    return tuple(k for k in range(3) if k != largest)


# --------------------------------------------------------------------------------------------
# numeric helpers: fixed-frame quantities of a solution (the frame guess: ``symfold.bistrip.frames``)
# --------------------------------------------------------------------------------------------
def end_quantities(X, frames, parameters: BistripParameters):
    """Force and moment in the fixed frame and the chord on the crease frame at each column (3, m) each."""
    f = generated_ends.bistrip_end_quantities()
    m = X.shape[1]
    mapped = f.map(m)
    out = mapped(X[:STATE_SIZE], np.tile(parameters.vector[:, None], m), np.tile(parameters.geodesic[:, None], m),
                 frames)
    return tuple(np.array(v) for v in out)


def hypermoment(X, parameters: BistripParameters) -> np.ndarray:
    """H = ∂W/∂κ′ at each column of X (the conjugate of κ at an end)."""
    m = X.shape[1]
    mapped = generated_energy.bistrip_energy_density().map(m)
    _, H = mapped(X[:STATE_SIZE], np.tile(parameters.vector[:, None], m), np.tile(parameters.geodesic[:, None], m))
    return np.array(H).ravel()


def energy_density(X, parameters: BistripParameters) -> np.ndarray:
    """W(κ, κ′, τ) at each column of X."""
    m = X.shape[1]
    mapped = generated_energy.bistrip_energy_density().map(m)
    W, _ = mapped(X[:STATE_SIZE], np.tile(parameters.vector[:, None], m), np.tile(parameters.geodesic[:, None], m))
    return np.array(W).ravel()
