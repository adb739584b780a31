"""Bistrip ends in the fixed frame: frame and position kinematics, resultant force and moment, clamp conditions.

The intrinsic state of ``derivations.bistrip`` resolves N and M in the crease's Frenet frame
(D1, D2, D3) = (n, b, t). End conditions of a test rig live in the fixed (laboratory) frame, so the
frame vectors and the position are carried along the crease as well (Appendix B: D_i' = Omega x D_i,
Omega = kappa D2 + tau D3; and r' = D3):

1. ``frame_kinematics``: D_j' = sum_k c_jk D_k with c_jk = (Omega x e_j) . e_k from the Darboux vector's
   components in the crease frame; linear in the frame, so Gauss collocation keeps D orthonormal.
2. ``fixed_frame_force_and_moment``: N = N_j D_j and M = M_j D_j (eq:globalmoment) in the fixed frame;
   N is constant along the crease and M' = -D3 x N (eq:N&Mvector).
3. ``chord_in_crease_frame``: the end-to-end vector r resolved on (D1, D2, D3).
4. ``clamp_residual``: the vector part of the rotation R^T D between a prescribed frame R and the
   frame D (zero iff D = R for rotations closer than a half turn).

The conventions of the crease rebuild are kept: at s = 0 the fixed axes (x, y, z) are (t, n, b).
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import bistrip as b
from ._base import Domain, SymbolicFunction

AXES = ("x", "y", "z")
VECTORS = (("normal", 0), ("binormal", 1), ("tangent", 2))  # (D1, D2, D3) = (n, b, t)
FRAME_NAMES = tuple(f"{name}_{axis}" for name, _ in VECTORS for axis in AXES) + tuple(f"position_{a}" for a in AXES)
FRAME = sp.Matrix(sp.symbols(" ".join(FRAME_NAMES), real=True))
ROTATION_NAMES = tuple(f"prescribed_{name}_{axis}" for name, _ in VECTORS for axis in AXES)
ROTATION = sp.Matrix(sp.symbols(" ".join(ROTATION_NAMES), real=True))


def frame_vectors(frame=FRAME):
    """(D1, D2, D3, r) as 3-vectors in fixed components."""
    return [sp.Matrix(frame[3 * k: 3 * k + 3]) for k in range(4)]


# --- 1. kinematics ----------------------------------------------------------------------------
@cache
def frame_coefficients():
    """c_jk with D_j' = sum_k c_jk D_k, from D_j' = Omega x D_j and Omega = kappa D2 + tau D3 (body components)."""
    darboux = sp.Matrix([0, b.curvature, b.torsion])
    basis = [sp.Matrix([1 if i == j else 0 for i in range(3)]) for j in range(3)]
    return sp.Matrix(3, 3, lambda j, k: darboux.cross(basis[j]).dot(basis[k]))


@cache
def frame_kinematics():
    """(D1', D2', D3', r') in fixed components: the Frenet-Serret equations and r' = t."""
    c = frame_coefficients()
    D = frame_vectors()[:3]
    derivatives = [sum((c[j, k] * D[k] for k in range(3)), sp.zeros(3, 1)) for j in range(3)]
    return sp.Matrix.vstack(*derivatives, D[2])


# --- 2. force and moment in the fixed frame ---------------------------------------------------
@cache
def fixed_frame_force_and_moment():
    """N = N_j D_j and M = M_j D_j (M from eq:globalmoment), fixed components."""
    D = frame_vectors()[:3]
    N = [b.N1, b.N2, b.N3]
    M = list(b.global_moment())
    force = sum((N[j] * D[j] for j in range(3)), sp.zeros(3, 1))
    moment = sum((M[j] * D[j] for j in range(3)), sp.zeros(3, 1))
    return force, moment


def chord_in_crease_frame():
    """(r . D1, r . D2, r . D3): the end-to-end vector (from s = 0, where r = 0) on the crease frame."""
    D1, D2, D3, r = frame_vectors()
    return sp.Matrix([r.dot(D1), r.dot(D2), r.dot(D3)])


# --- 4. clamped frames ------------------------------------------------------------------------
def clamp_residual():
    """vee(R^T D - D^T R)/2: the rotation vector's sine part between the prescribed R and the frame D.

    Columns of D and R are (D1, D2, D3) in fixed components. For a rotation Q = R^T D by angle phi about
    the unit axis e, (Q - Q^T)/2 = sin(phi) [e]_x, so the residual is sin(phi) e.
    """
    D = sp.Matrix.hstack(*frame_vectors()[:3])
    R = sp.Matrix.hstack(*frame_vectors(list(ROTATION) + [0, 0, 0])[:3])
    Q = R.T * D
    skew = (Q - Q.T) / 2
    return sp.Matrix([skew[2, 1], skew[0, 2], skew[1, 0]])


# --- emitted functions -----------------------------------------------------------------------
#: A frame near a rotation (entries in [-1, 1]) and a bistrip state in the model's domain.
FRAME_DOMAIN = Domain(ranges={**b.DOMAIN.ranges, **{symbol: (-1.0, 1.0) for symbol in list(FRAME) + list(ROTATION)}})

ELEMENTS = {"state": b.STATE_NAMES, "parameters": b.PARAMETER_NAMES, "geodesic": b.GEODESIC_NAMES,
            "frame": FRAME_NAMES, "frame_derivative": FRAME_NAMES, "force_fixed": AXES, "moment_fixed": AXES,
            "chord_frenet": ("D1", "D2", "D3"), "prescribed_frame": ROTATION_NAMES,
            "rotation_residual": AXES}


def _elements(*labels):
    return {label: ELEMENTS[label] for label in labels}


def functions():
    """The fixed-frame kinematics and end quantities, emitted into generated/bistrip_ends.py."""
    force, moment = fixed_frame_force_and_moment()
    return [
        SymbolicFunction(
            name="bistrip_frame_rhs",
            inputs=(("state", b.STATE), ("frame", FRAME)),
            outputs=(("frame_derivative", frame_kinematics()),),
            doc="Fixed-frame kinematics D_j' = Omega x D_j, r' = D3 (Appendix B, eq:frenet) along the crease.",
            elements=_elements("state", "frame", "frame_derivative"), domain=FRAME_DOMAIN,
        ),
        SymbolicFunction(
            name="bistrip_end_quantities",
            inputs=(("state", b.STATE), ("parameters", b.PARAMETERS), ("geodesic", b.GEODESIC), ("frame", FRAME)),
            outputs=(("force_fixed", force), ("moment_fixed", moment), ("chord_frenet", chord_in_crease_frame())),
            doc="Resultant force N and moment M (eq:globalmoment) in the fixed frame, and the chord r on (D1, D2, D3).",
            elements=_elements("state", "parameters", "geodesic", "frame", "force_fixed", "moment_fixed",
                               "chord_frenet"), domain=FRAME_DOMAIN,
        ),
        SymbolicFunction(
            name="bistrip_clamp_residual",
            inputs=(("frame", FRAME), ("prescribed_frame", ROTATION)),
            outputs=(("rotation_residual", clamp_residual()),),
            doc="vee(R^T D - D^T R)/2 between a prescribed end frame R and the frame D (clamped ends).",
            elements=_elements("frame", "prescribed_frame", "rotation_residual"), domain=FRAME_DOMAIN,
        ),
    ]
