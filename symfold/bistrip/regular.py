"""The bistrip in regular coordinates y = (θ, θ′, τ, M1, M2, N1, N2, N3) (derivations/bistrip_regular.py).

θ = α1 − α2 is the signed fold angle and (M1, M2) the global moment's normal and binormal components.
Unlike the Appendix-B state x = (κ, κ′, τ, m12, m22, N), whose equations divide by sin αi and so need
κ > |κgi|, this system is finite wherever sin θ ≠ 0, including where a strip's normal curvature
κni = κ sin αi changes sign and, for the mirror pair κg2 = −κg1, at the flat crossing θ = −π. The
multipliers m12, m22 are recovered from M1, M2 through a 2 × 2 system of determinant −sin θ, so they are
unbounded where sin θ → 0 unless the moment vanishes there; ``appendix_state`` flags those stations.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import casadi as ca
import numpy as np

from symfold.bistrip.model import (
    CURVATURE,
    CURVATURE_DERIVATIVE,
    FORCE,
    MULTIPLIERS,
    TORSION,
    BistripParameters,
    frame_angles,
    global_moment,
)
from symfold.errors import GeometryError
from symfold.generated import bistrip as generated_bistrip
from symfold.generated import bistrip_regular as generated_regular
from symfold.results import Result

#: The regular state, entry by entry as generated/bistrip_regular.py names it.
REGULAR_STATE_NAMES = generated_regular.ELEMENTS["state"]
_INDEX = {name: k for k, name in enumerate(REGULAR_STATE_NAMES)}
FOLD_ANGLE = _INDEX["fold_angle"]
FOLD_ANGLE_DERIVATIVE = _INDEX["fold_angle_derivative"]
REGULAR_TORSION = _INDEX["torsion"]
MOMENT = [_INDEX["M1"], _INDEX["M2"]]
REGULAR_FORCE = [_INDEX["N1"], _INDEX["N2"], _INDEX["N3"]]
STATE_SIZE = len(REGULAR_STATE_NAMES)

#: |m12|, |m22| above this many times the moment scale max(|M|, EI max|κg|) count as blown up
MULTIPLIER_BLOWUP = 1e6


@cache
def _mapped(module, name: str, count: int):
    return getattr(module, name)().map(count)


def _inputs(states, parameters: BistripParameters):
    states = np.atleast_2d(np.asarray(states, dtype=float))
    m = states.shape[1]
    return m, (states, np.tile(parameters.vector[:, None], m), np.tile(parameters.geodesic[:, None], m))


def regular_rhs(states, parameters: BistripParameters) -> np.ndarray:
    """y′ at each column of the regular ``states`` (8, m)."""
    m, args = _inputs(states, parameters)
    return np.array(_mapped(generated_regular, "bistrip_regular_rhs", m)(*args))


def regular_state(states, parameters: BistripParameters) -> np.ndarray:
    """The regular state y (8, m) of Appendix-B states x (8, m) (where α ∈ (0, π), i.e. κ > |κgi|)."""
    m, args = _inputs(states, parameters)
    _, alpha_derivative = _mapped(generated_bistrip, "bistrip_alpha", m)(args[0], args[2])
    alpha, alpha_derivative = frame_angles(args[0], parameters), np.array(alpha_derivative)
    M = global_moment(args[0], parameters)
    y = np.empty_like(args[0])
    y[FOLD_ANGLE] = alpha[0] - alpha[1]
    y[FOLD_ANGLE_DERIVATIVE] = alpha_derivative[0] - alpha_derivative[1]
    y[REGULAR_TORSION] = args[0][TORSION]
    y[MOMENT] = M[:2]
    y[REGULAR_FORCE] = args[0][FORCE]
    return y


@dataclass(frozen=True)
class RegularKinematics(Result):
    """What the regular state implies at each station (rows of the arrays are stations)."""

    curvature: np.ndarray
    curvature_derivative: np.ndarray
    normal_curvature: np.ndarray  # (m, 2) κni = κ sin αi
    alpha: np.ndarray  # (m, 2) atan2(κni, κgi) in (−π, π]
    alpha_derivative: np.ndarray  # (m, 2) αi′
    global_moment: np.ndarray  # (m, 3)
    multipliers: np.ndarray  # (m, 2) m12, m22; NaN where they blow up
    multipliers_blow_up: bool
    blow_up_stations: tuple  # indices of the stations where |m| exceeds MULTIPLIER_BLOWUP x the moment scale


def kinematics(states, parameters: BistripParameters) -> RegularKinematics:
    """κ, κ′, κni, αi, M and the multipliers m12, m22 of regular ``states`` (8, m); blown-up multipliers flagged."""
    m, args = _inputs(states, parameters)
    curvatures, alpha, alpha_derivative, moment, multipliers = (np.array(v) for v in
                                                 _mapped(generated_regular, "bistrip_regular_kinematics", m)(*args))
    bending = max(parameters.bending_stiffness) * max(map(abs, parameters.geodesic_curvatures))
    scale = max(np.max(np.abs(moment)), bending)
    bad = ~np.all(np.isfinite(multipliers), axis=0) | (np.max(np.abs(multipliers), axis=0) > MULTIPLIER_BLOWUP * scale)
    multipliers = np.where(bad[None, :], np.nan, multipliers)
    return RegularKinematics(curvature=curvatures[0], curvature_derivative=curvatures[1],
                             normal_curvature=curvatures[2:].T, alpha=alpha.T,
                             alpha_derivative=alpha_derivative.T, global_moment=moment.T,
                             multipliers=multipliers.T, multipliers_blow_up=bool(bad.any()),
                             blow_up_stations=tuple(int(i) for i in np.flatnonzero(bad)))


@cache
def _curvature_function():
    """κ(θ; κg) alone: the first output of the generated kinematics with the others pruned. κ depends on θ and the
    geodesic curvatures only (eq:framerela), and the pruned function performs the same operations on them, so its
    values are the kinematics' to the last digit, at a sixth of the operations."""
    fold_angle, geodesic = ca.SX.sym("fold_angle"), ca.SX.sym("geodesic", 6)
    curvatures = generated_regular.bistrip_regular_kinematics()(ca.vertcat(fold_angle, ca.SX(STATE_SIZE - 1, 1)),
                                                                ca.SX(8, 1), geodesic)[0]
    return ca.Function("bistrip_regular_curvature", [fold_angle, geodesic], [curvatures[0]])


def curvature(fold_angle, parameters: BistripParameters) -> np.ndarray:
    """The crease curvature κ (m,) at fold angles θ (m,): the ``curvature`` of :func:`kinematics`, computed alone."""
    fold_angle = np.atleast_1d(np.asarray(fold_angle, dtype=float))
    mapped = _mapped_curvature(fold_angle.size)
    return np.asarray(mapped(fold_angle[None, :], parameters.geodesic[:, None])).reshape(-1)


@cache
def _mapped_curvature(count: int):
    return _curvature_function().map(count)


def appendix_state(states, parameters: BistripParameters) -> tuple[np.ndarray, RegularKinematics]:
    """The Appendix-B state x (8, m) of regular ``states``, and the kinematics (multipliers NaN where they blow up)."""
    k = kinematics(states, parameters)
    y = np.atleast_2d(np.asarray(states, dtype=float))
    x = np.empty_like(y)
    x[CURVATURE] = k.curvature
    x[CURVATURE_DERIVATIVE] = k.curvature_derivative
    x[TORSION] = y[REGULAR_TORSION]
    x[MULTIPLIERS] = k.multipliers.T
    x[FORCE] = y[REGULAR_FORCE]
    return x, k


class AppendixInterpolant:
    """Stations -> Appendix-B states x (8, m) of a regular dense output (multipliers NaN where they blow up);
    ``derivative`` is x′ = (∂x/∂y) y′ by the chain rule through ``bistrip_regular_kinematics``."""

    def __init__(self, regular, parameters: BistripParameters):
        self.regular, self.parameters = regular, parameters
        self.mesh = getattr(regular, "mesh", None)

    def __call__(self, stations):
        return appendix_state(self.regular(stations)[:STATE_SIZE], self.parameters)[0]

    def curvature_and_torsion(self, stations) -> np.ndarray:
        """κ, τ (2, m) at ``stations``, the same values as rows CURVATURE, TORSION of a call: θ and τ of the
        regular state alone, and κ from θ by the kinematics' own operations (``curvature``)."""
        y = self.regular.entries(stations, [FOLD_ANGLE, REGULAR_TORSION])
        return np.vstack([curvature(y[0], self.parameters), y[1]])

    def derivative(self, stations):
        stations = np.asarray(stations, dtype=float)
        y, slope = self.regular(stations)[:STATE_SIZE], self.regular.derivative(stations)[:STATE_SIZE]
        m, args = _inputs(y, self.parameters)
        blocks = np.array(_appendix_jacobian().map(m)(*args)).reshape(STATE_SIZE, m, STATE_SIZE)
        out = np.einsum("imj,jm->im", blocks, slope)
        x = self(stations)
        return np.where(np.isfinite(x), out, np.nan)


@cache
def _appendix_jacobian():
    """∂x/∂y of the map from the regular state to Appendix B's (κ, κ′ and the multipliers from the kinematics)."""
    y, params, geodesic = ca.SX.sym("y", STATE_SIZE), ca.SX.sym("parameters", 8), ca.SX.sym("geodesic", 6)
    curvatures, _, _, _, multipliers = generated_regular.bistrip_regular_kinematics()(y, params, geodesic)
    x = ca.vertcat(curvatures[0], curvatures[1], y[REGULAR_TORSION], multipliers, y[REGULAR_FORCE[0]:])
    return ca.Function("bistrip_appendix_jacobian", [y, params, geodesic], [ca.jacobian(x, y)])


def regular_states_at(result, stations) -> np.ndarray:
    """The regular state y (8, m) of a BistripResult at ``stations``: its own regular dense output when it was
    solved in the regular state, else mapped from its Appendix-B states (where α ∈ (0, π))."""
    if getattr(result, "regular_interpolant", None) is not None:
        return np.asarray(result.regular_interpolant(np.asarray(stations, dtype=float)), dtype=float)[:STATE_SIZE]
    return regular_state(result.states_at(stations), result.parameters)


def check_fold_open(s, k: RegularKinematics) -> None:
    """GeometryError at the first station where the regular state has no finite crease curvature (the fold
    closed: sin θ = 0 away from the mirror pair's flat crossing, κ → ∞)."""
    bad = np.flatnonzero(~np.isfinite(k.curvature))
    if bad.size:
        raise GeometryError("the fold closes (sin(theta) = 0 with kappa unbounded): no crease curvature there",
                            station=float(np.asarray(s)[bad[0]]), field="fold_angle")


def flat_crossings(regular, s, parameters: BistripParameters, per_interval: int = 8) -> list[dict]:
    """Where sin θ = 0 along a regular dense output (the mirror pair's flat crossing θ = −π), located by
    bisection between ``per_interval`` samples of each mesh interval of ``s``, with M1 there and whether the
    multipliers m12, m22 (determinant −sin θ) blow up: |M1| above 1e-9 of the moment scale EI max|κgi|.

    The brackets are bisected together, one evaluation of θ at all their midpoints a step (the dense output is
    evaluated station by station, so each bracket's midpoints are those of its own bisection)."""
    s = np.asarray(s, dtype=float)
    fine = np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(per_interval)[None, :] / per_interval).ravel(),
                     s[-1])
    sine = np.sin(_fold_angle(regular, fine))
    scale = max(parameters.bending_stiffness) * max(map(abs, parameters.geodesic_curvatures))
    brackets = np.flatnonzero(np.sign(sine[:-1]) * np.sign(sine[1:]) < 0)
    if not brackets.size:
        return []
    low, high, at_low = fine[brackets], fine[brackets + 1], sine[brackets]
    width = 1e-13 * max(1.0, s[-1])
    active = high - low > width  # bisection on the sign of sin θ (a bracket at most 1/8 interval)
    while active.any():
        middle = 0.5 * (low[active] + high[active])
        value = np.sin(_fold_angle(regular, middle))
        same = np.sign(value) == np.sign(at_low[active])
        index = np.flatnonzero(active)
        low[index[same]], at_low[index[same]] = middle[same], value[same]
        high[index[~same]] = middle[~same]
        active = high - low > width
    stations = 0.5 * (low + high)
    y = regular(stations)
    return [{"station": float(station), "fold_angle": float(y[FOLD_ANGLE, i]), "M1": float(y[MOMENT[0], i]),
             "multipliers_blow_up": bool(abs(y[MOMENT[0], i]) > 1e-9 * scale)} for i, station in enumerate(stations)]


def _fold_angle(regular, stations) -> np.ndarray:
    """θ of a regular dense output at ``stations``: its entry alone where the output offers ``entries``."""
    entries = getattr(regular, "entries", None)
    return entries(stations, [FOLD_ANGLE])[0] if entries is not None else regular(stations)[FOLD_ANGLE]
