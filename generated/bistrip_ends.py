"""Bistrip ends in the fixed frame: frame and position kinematics, resultant force and moment, clamp conditions.

Generated from derivations/bistrip_ends.py by `symfold regenerate` — do not edit.
Derivation sha256: e0ffccaa3f67cce714a6d217b854d9d842afebd9d8e64a5c475e10ff7cff3ac1 (over derivations/_base.py, derivations/bistrip.py, derivations/bistrip_ends.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'bistrip_frame_rhs': {
        'inputs': (('state', 8), ('frame', 12)),
        'outputs': (('frame_derivative', 12),),
    },
    'bistrip_end_quantities': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6), ('frame', 12)),
        'outputs': (('force_fixed', 3), ('moment_fixed', 3), ('chord_frenet', 3)),
    },
    'bistrip_clamp_residual': {
        'inputs': (('frame', 12), ('prescribed_frame', 9)),
        'outputs': (('rotation_residual', 3),),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('curvature', 'curvature_derivative', 'torsion', 'm12', 'm22', 'N1', 'N2', 'N3'),
    'frame': ('normal_x', 'normal_y', 'normal_z', 'binormal_x', 'binormal_y', 'binormal_z', 'tangent_x', 'tangent_y', 'tangent_z', 'position_x', 'position_y', 'position_z'),
    'frame_derivative': ('normal_x', 'normal_y', 'normal_z', 'binormal_x', 'binormal_y', 'binormal_z', 'tangent_x', 'tangent_y', 'tangent_z', 'position_x', 'position_y', 'position_z'),
    'parameters': ('bending_stiffness_1', 'bending_stiffness_2', 'torsional_stiffness_1', 'torsional_stiffness_2', 'crease_stiffness', 'crease_rest_angle', 'rest_curvature_1', 'rest_curvature_2'),
    'geodesic': ('geodesic_curvature_1', 'geodesic_curvature_2', 'geodesic_curvature_derivative_1', 'geodesic_curvature_derivative_2', 'geodesic_curvature_second_derivative_1', 'geodesic_curvature_second_derivative_2'),
    'force_fixed': ('x', 'y', 'z'),
    'moment_fixed': ('x', 'y', 'z'),
    'chord_frenet': ('D1', 'D2', 'D3'),
    'prescribed_frame': ('prescribed_normal_x', 'prescribed_normal_y', 'prescribed_normal_z', 'prescribed_binormal_x', 'prescribed_binormal_y', 'prescribed_binormal_z', 'prescribed_tangent_x', 'prescribed_tangent_y', 'prescribed_tangent_z'),
    'rotation_residual': ('x', 'y', 'z'),
}


# 41 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_frame_rhs() -> ca.Function:
    """Fixed-frame kinematics D_j' = Omega x D_j, r' = D3 (Appendix B, eq:frenet) along the crease."""
    state = ca.SX.sym("state", 8)
    frame = ca.SX.sym("frame", 12)
    frame_derivative = ca.reshape(ca.vertcat(
        frame[3]*state[2] - state[0]*frame[6],
        frame[4]*state[2] - state[0]*frame[7],
        frame[5]*state[2] - state[0]*frame[8],
        -frame[0]*state[2],
        -frame[1]*state[2],
        -frame[2]*state[2],
        state[0]*frame[0],
        state[0]*frame[1],
        state[0]*frame[2],
        frame[6],
        frame[7],
        frame[8]), 12, 1)
    return ca.Function(
        "bistrip_frame_rhs",
        [state, frame],
        [frame_derivative],
        ["state", "frame"],
        ["frame_derivative"],
    )


# 131 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_end_quantities() -> ca.Function:
    """Resultant force N and moment M (eq:globalmoment) in the fixed frame, and the chord r on (D1, D2, D3)."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    frame = ca.SX.sym("frame", 12)
    w0 = 1/state[0]
    w1 = state[0]**(-2)
    w2 = ca.sqrt(-geodesic[0]**2*w1 + 1)
    w3 = ca.sqrt(-geodesic[1]**2*w1 + 1)
    w4 = parameters[2]*(state[2] + w0*(state[1]*geodesic[0]*w0 - geodesic[2])/w2) + parameters[3]*(state[2] + w0*(state[1]*geodesic[1]*w0 - geodesic[3])/w3)
    w5 = geodesic[0]*w0
    w6 = geodesic[1]*w0
    w7 = parameters[0]*(state[0]*w2 - parameters[6])
    w8 = parameters[1]*(state[0]*w3 - parameters[7])
    w9 = state[3]*w5 + state[4]*w6 + w2*w7 + w3*w8
    w10 = -state[3]*w2 - state[4]*w3 + w5*w7 + w6*w8
    force_fixed = ca.reshape(ca.vertcat(
        state[5]*frame[0] + state[6]*frame[3] + state[7]*frame[6],
        state[5]*frame[1] + state[6]*frame[4] + state[7]*frame[7],
        state[5]*frame[2] + state[6]*frame[5] + state[7]*frame[8]), 3, 1)
    moment_fixed = ca.reshape(ca.vertcat(
        frame[3]*w9 + frame[0]*w10 + frame[6]*w4,
        frame[4]*w9 + frame[1]*w10 + frame[7]*w4,
        frame[5]*w9 + frame[2]*w10 + frame[8]*w4), 3, 1)
    chord_frenet = ca.reshape(ca.vertcat(
        frame[0]*frame[9] + frame[1]*frame[10] + frame[2]*frame[11],
        frame[3]*frame[9] + frame[4]*frame[10] + frame[5]*frame[11],
        frame[9]*frame[6] + frame[10]*frame[7] + frame[11]*frame[8]), 3, 1)
    return ca.Function(
        "bistrip_end_quantities",
        [state, parameters, geodesic, frame],
        [force_fixed, moment_fixed, chord_frenet],
        ["state", "parameters", "geodesic", "frame"],
        ["force_fixed", "moment_fixed", "chord_frenet"],
    )


# 71 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_clamp_residual() -> ca.Function:
    """vee(R^T D - D^T R)/2 between a prescribed end frame R and the frame D (clamped ends)."""
    frame = ca.SX.sym("frame", 12)
    prescribed_frame = ca.SX.sym("prescribed_frame", 9)
    w0 = (0.5)*prescribed_frame[6]
    w1 = (0.5)*prescribed_frame[7]
    w2 = (0.5)*prescribed_frame[8]
    rotation_residual = ca.reshape(ca.vertcat(
        frame[3]*w0 + frame[4]*w1 + frame[5]*w2 - 0.5*prescribed_frame[3]*frame[6] - 0.5*prescribed_frame[4]*frame[7] - 0.5*prescribed_frame[5]*frame[8],
        -frame[0]*w0 - frame[1]*w1 - frame[2]*w2 + (0.5)*prescribed_frame[0]*frame[6] + (0.5)*prescribed_frame[1]*frame[7] + (0.5)*prescribed_frame[2]*frame[8],
        -0.5*frame[3]*prescribed_frame[0] - 0.5*frame[4]*prescribed_frame[1] - 0.5*frame[5]*prescribed_frame[2] + (0.5)*frame[0]*prescribed_frame[3] + (0.5)*frame[1]*prescribed_frame[4] + (0.5)*frame[2]*prescribed_frame[5]), 3, 1)
    return ca.Function(
        "bistrip_clamp_residual",
        [frame, prescribed_frame],
        [rotation_residual],
        ["frame", "prescribed_frame"],
        ["rotation_residual"],
    )
