"""The state a bistrip collocation is written in: the regular state y (the solver's) or Appendix B's x (a cross-check).

One set of collocation equations (``symfold.bistrip.equations``) serves both; what differs is collected here:

* ``regular`` (default): y = (θ, θ′, τ, M1, M2, N1, N2, N3) of ``generated.bistrip_regular``, finite wherever
  the fold does not close (sin θ ≠ 0 away from the mirror pair's flat crossing θ = −π). No bound on the
  unknowns: a strip's normal curvature κni may change sign. κ, κ′ and the global moment M come from
  ``bistrip_regular_kinematics``; the multipliers m12, m22 are not unknowns.
* ``appendix``: x = (κ, κ′, τ, m12, m22, N1, N2, N3) of Appendix B (``generated.bistrip``), which divides by
  sin αi and so needs κ ≥ max|κgi| + margin (the bounds of the NLP). Kept to check the regular solver.

The end conditions (``symfold.bistrip.ends``) are written on the quantities :func:`end_values` returns, so
each is one formula from a derivation in either state; the fixed-frame kinematics and the energy density take
an Appendix-B-shaped "intrinsic" vector (κ, κ′, τ, ·, ·, N): neither depends on the multipliers.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from symfold.errors import SpecError
from symfold.generated import bistrip as generated_bistrip
from symfold.generated import bistrip_ends as generated_ends
from symfold.generated import bistrip_regular as generated_regular

REGULAR, APPENDIX = "regular", "appendix"
STATES = (REGULAR, APPENDIX)
STATE_SIZE = 8
#: the regular state's fold angle θ, its derivative and the torsion are entries 0, 1, 2 (as κ, κ′, τ of x)
FOLD_ANGLE, FOLD_ANGLE_DERIVATIVE, TORSION_ENTRY = 0, 1, 2
FORCE_ENTRIES = [5, 6, 7]
assert generated_regular.ELEMENTS["state"][:3] == ("fold_angle", "fold_angle_derivative", "torsion")
assert generated_bistrip.ELEMENTS["state"][5:] == generated_regular.ELEMENTS["state"][5:] == ("N1", "N2", "N3")


def check_state(state: str) -> str:
    if state not in STATES:
        raise SpecError("state", f"must be one of {', '.join(STATES)}, got {state!r}")
    return state


def intrinsic(state: str, x, params, geodesic):
    """(κ, κ′, τ, 0, 0, N) (regular) or x itself (Appendix B): the input of the frame kinematics and energy."""
    if state == APPENDIX:
        return x[:STATE_SIZE]
    curvatures = generated_regular.bistrip_regular_kinematics()(x[:STATE_SIZE], params, geodesic)[0]
    return ca.vertcat(curvatures[0], curvatures[1], x[TORSION_ENTRY], ca.SX.zeros(2), x[5:8])


def global_moment(state: str, x, params, geodesic):
    """M = (M1, M2, M3) in the crease frame (eq:globalmoment)."""
    if state == APPENDIX:
        return generated_bistrip.bistrip_global_moment()(x[:STATE_SIZE], params, geodesic)
    return generated_regular.bistrip_regular_kinematics()(x[:STATE_SIZE], params, geodesic)[3]


def fold_derivative(state: str, x):
    """The quantity natural ends set to zero: θ′ (regular) or κ′ (Appendix B, equivalent: ``symfold.bistrip.ends``)."""
    return x[1]


def rhs(state: str, x, params, geodesic, frame_size: int = 0):
    """x′ of the state (8) and, with ``frame_size`` 12, of the fixed-frame kinematics, on arclength s."""
    if state == APPENDIX:
        f = generated_bistrip.bistrip_rhs()(x[:STATE_SIZE], params, geodesic)
    else:
        f = generated_regular.bistrip_regular_rhs()(x[:STATE_SIZE], params, geodesic)
    if frame_size:
        f = ca.vertcat(f, generated_ends.bistrip_frame_rhs()(intrinsic(state, x, params, geodesic),
                                                              x[STATE_SIZE:STATE_SIZE + frame_size]))
    return f


def mapped_rhs(state: str, nx: int, count: int) -> ca.Function:
    """(X (nx, count), params, geodesic) -> the right-hand side at every column (one SX point function, mapped)."""
    x, params, geodesic = ca.SX.sym("x", nx), ca.SX.sym("parameters", 8), ca.SX.sym("geodesic", 6)
    point = ca.Function(f"bistrip_{state}_point_rhs", [x, params, geodesic],
                        [rhs(state, x, params, geodesic, nx - STATE_SIZE)])
    return point.map(count)


def lower_bounds(state: str, parameters, nx: int, points: int) -> np.ndarray:
    """Lower bounds of the unknowns (nx, points): κ ≥ max|κgi| + margin for Appendix B, none for the regular state."""
    lower = np.full((nx, points), -np.inf)
    if state == APPENDIX:
        lower[0] = parameters.minimum_curvature
    return lower
