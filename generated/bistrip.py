"""Bistrip model: two anisotropic Kirchhoff rods sharing the crease (Appendix B, eq:n&mbalance to eq:momentequilibrium).

Generated from derivations/bistrip.py by `symfold regenerate` — do not edit.
Derivation sha256: 3aa599e68be031ed730d89c350c80ee9bb5e4d5cd8275eb875e451382082c111 (over derivations/_base.py, derivations/bistrip.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'bistrip_rhs': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('state_derivative', 8),),
    },
    'bistrip_global_moment': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('global_moment', 3),),
    },
    'bistrip_alpha': {
        'inputs': (('state', 8), ('geodesic', 6)),
        'outputs': (('alpha', 2), ('alpha_derivative', 2)),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('curvature', 'curvature_derivative', 'torsion', 'm12', 'm22', 'N1', 'N2', 'N3'),
    'parameters': ('bending_stiffness_1', 'bending_stiffness_2', 'torsional_stiffness_1', 'torsional_stiffness_2', 'crease_stiffness', 'crease_rest_angle', 'rest_curvature_1', 'rest_curvature_2'),
    'geodesic': ('geodesic_curvature_1', 'geodesic_curvature_2', 'geodesic_curvature_derivative_1', 'geodesic_curvature_derivative_2', 'geodesic_curvature_second_derivative_1', 'geodesic_curvature_second_derivative_2'),
    'state_derivative': ('curvature', 'curvature_derivative', 'torsion', 'm12', 'm22', 'N1', 'N2', 'N3'),
    'global_moment': ('M1', 'M2', 'M3'),
    'alpha': ('alpha_1', 'alpha_2'),
    'alpha_derivative': ('alpha_derivative_1', 'alpha_derivative_2'),
}


# 460 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_rhs() -> ca.Function:
    """Derived first-order bistrip system x' = f(x) (eq:bvp, eq:momentequilibrium); x = (kappa, kappa', tau, m12, m22, N1, N2, N3)."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = state[0]**3
    w1 = state[0]**2
    w2 = 1/w1
    w3 = geodesic[1]**2
    w4 = w2*w3
    w5 = 1 - w4
    w6 = 1/geodesic[1]
    w7 = w5*w6
    w8 = 2*parameters[3]*w7
    w9 = geodesic[0]**2
    w10 = w2*w9
    w11 = 1 - w10
    w12 = parameters[0]*parameters[6]*w11
    w13 = parameters[1]*w5
    w14 = 2*parameters[2]
    w15 = 1/geodesic[0]
    w16 = w11*w15
    w17 = w14*w16
    w18 = state[0]**4
    w19 = w11**(1.5)
    w20 = w5**(1.5)
    w21 = parameters[1]*w20
    w22 = parameters[4]*parameters[5]
    w23 = w14*w6
    w24 = w0*w16*w23*w5
    w25 = parameters[3]*w15
    w26 = 2*w25
    w27 = w26*w7
    w28 = w0*w11*w27
    w29 = state[3]*w19
    w30 = ca.sqrt(w11)
    w31 = w30*w5
    w32 = w1*w23*w31
    w33 = ca.sqrt(w5)
    w34 = w11*w33
    w35 = w1*w34
    w36 = 1/state[0]
    w37 = geodesic[0]*w36
    w38 = ca.acos(w37)
    w39 = parameters[4]*w38
    w40 = geodesic[1]*w36
    w41 = parameters[4]*ca.acos(w40)
    w42 = state[1]*geodesic[1]*w36 - geodesic[3]
    w43 = 1/w33
    w44 = parameters[3]*w43
    w45 = w42**2*w44
    w46 = state[1]*geodesic[0]*w36 - geodesic[2]
    w47 = w46**2
    w48 = 1/w30
    w49 = parameters[2]*w48
    w50 = state[0]*w25
    w51 = 4*parameters[2]*state[1]*w6
    w52 = w42*w51
    w53 = parameters[3]*w33
    w54 = state[0]*w23
    w55 = w43*w48/(2*parameters[2]*parameters[3]*state[0]*w15*w30 - w53*w54)
    w56 = 2*w53
    w57 = w30*w33
    w58 = parameters[3]*w57
    w59 = w26*w35
    w60 = w30*w36
    w61 = w33*w37
    w62 = w30*w40
    w63 = 1/(w61 - w62)
    w64 = geodesic[1]*state[2]
    w65 = parameters[1]*state[1]
    w66 = parameters[0]*w46
    w67 = geodesic[1]*w66
    w68 = parameters[0]*state[1]
    w69 = w30*w68
    w70 = geodesic[0]*w2
    w71 = geodesic[1]*w70
    w72 = state[2]*w62
    w73 = w33*w65
    w74 = geodesic[0]*state[2]
    w75 = w40*w42
    w76 = w46*w49
    w77 = 1/w0
    w78 = w43*w77
    w79 = parameters[1]*w42
    w80 = w48*w77
    w81 = state[4]*state[2]
    w82 = state[3]*state[2]
    w83 = parameters[7]*w79
    w84 = parameters[1]*parameters[7]
    w85 = state[3]*w46
    w86 = state[4]*w42
    state_derivative = ca.reshape(ca.vertcat(
        state[1],
        w55*(-parameters[0]*w18*w19*w8 - geodesic[4]*w25*w32 + geodesic[5]*w23*w25*w35 - state[4]*w16*w18*w20*w23 - parameters[7]*w0*w13*w17 + w0*w12*w8 + w17*w18*w21 + w17*w45 + w18*w27*w29 + w22*w24 + w22*w28 - w24*w39 + w24*w41 - w28*w39 + w28*w41 - w31*w46*w50*w51 + w34*w50*w52 - w47*w49*w8),
        w36*w55*(2*parameters[0]*parameters[3]*w0*w19*w33 + 2*parameters[1]*parameters[2]*parameters[7]*w1*w30*w5 + 2*parameters[2]*parameters[3]*state[0]*geodesic[4]*w15*w30*w33 + 4*parameters[2]*parameters[3]*state[1]*w15*w30*w33*w46 + 2*parameters[2]*parameters[3]*w33*w36*w47*w48 + 2*parameters[2]*parameters[4]*w1*w30*w38*w5*w6 + 2*parameters[2]*state[4]*w0*w20*w30*w6 + 2*parameters[3]*parameters[4]*w1*w11*w15*w33*w38 - geodesic[5]*w54*w58 - w0*w14*w21*w30 - w0*w15*w29*w56 - w1*w12*w56 - w14*w45*w60 - w22*w32 - w22*w59 - w32*w41 - w41*w59 - w52*w58),
        w63*(parameters[0]*geodesic[0]*parameters[6]*state[2]*w33*w36 + parameters[0]*geodesic[0]*parameters[6]*w2*w33*w46*w48 + parameters[0]*geodesic[1]*state[2]*w11 + parameters[0]*geodesic[1]*w30*w36*w46 - parameters[0]*parameters[6]*w72 - parameters[0]*w57*w74 - parameters[1]*w33*w75 - parameters[2]*w64 - parameters[3]*w64 - state[5]*w33 + state[6]*geodesic[1]*w36 + geodesic[0]*geodesic[1]*state[3]*state[2]*w2 + geodesic[0]*geodesic[1]*state[3]*w46*w48*w77 - geodesic[1]**3*w78*w79 + state[3]*state[2]*w30*w33 + state[3]*w33*w36*w46 + state[4]*state[2]*w2*w3 + state[4]*state[2]*w5 + state[4]*w3*w42*w43*w77 + state[4]*w33*w36*w42 - parameters[6]*w2*w67 - w20*w65 - w34*w68 - w4*w73 - w40*w76 - w44*w75 - 2*w61*w66 - w67*w80*w9 - w69*w71),
        w63*(parameters[1]*w57*w64 + parameters[2]*w74 + parameters[3]*w74 + state[5]*w30 - state[6]*w37 + geodesic[0]**3*w66*w80 - geodesic[0]*geodesic[1]*w78*w86 + geodesic[0]*w3*w78*w79 - geodesic[1]*w2*w30*w43*w83 + state[2]*w61*w84 + w10*w69 - w10*w82 - w11*w82 - w13*w74 + w19*w68 + w30*w37*w66 + w31*w65 + w37*w42*w44 + w37*w76 - w57*w81 - w60*w85 - w60*w86 - w61*w79 + 2*w62*w79 + w70*w83 + w71*w73 - w71*w81 - w72*w84 - w80*w85*w9),
        state[6]*state[2] - state[7]*state[0],
        -state[5]*state[2],
        state[5]*state[0]), 8, 1)
    return ca.Function(
        "bistrip_rhs",
        [state, parameters, geodesic],
        [state_derivative],
        ["state", "parameters", "geodesic"],
        ["state_derivative"],
    )


# 65 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_global_moment() -> ca.Function:
    """Global moment (M1, M2, M3) in the crease frame (eq:globalmoment)."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = state[0]**(-2)
    w1 = ca.sqrt(-geodesic[0]**2*w0 + 1)
    w2 = ca.sqrt(-geodesic[1]**2*w0 + 1)
    w3 = 1/state[0]
    w4 = geodesic[0]*w3
    w5 = parameters[0]*(state[0]*w1 - parameters[6])
    w6 = geodesic[1]*w3
    w7 = parameters[1]*(state[0]*w2 - parameters[7])
    global_moment = ca.reshape(ca.vertcat(
        -state[3]*w1 - state[4]*w2 + w4*w5 + w6*w7,
        state[3]*w4 + state[4]*w6 + w1*w5 + w2*w7,
        parameters[2]*(state[2] + w3*(state[1]*geodesic[0]*w3 - geodesic[2])/w1) + parameters[3]*(state[2] + w3*(state[1]*geodesic[1]*w3 - geodesic[3])/w2)), 3, 1)
    return ca.Function(
        "bistrip_global_moment",
        [state, parameters, geodesic],
        [global_moment],
        ["state", "parameters", "geodesic"],
        ["global_moment"],
    )


# 34 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_alpha() -> ca.Function:
    """Frame angles alpha_i = arccos(kappa_gi/kappa) and their derivatives (eq:framerela)."""
    state = ca.SX.sym("state", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = 1/state[0]
    w1 = state[0]**(-2)
    alpha = ca.reshape(ca.vertcat(
        ca.acos(geodesic[0]*w0),
        ca.acos(geodesic[1]*w0)), 2, 1)
    alpha_derivative = ca.reshape(ca.vertcat(
        w0*(state[1]*geodesic[0]*w0 - geodesic[2])/ca.sqrt(-geodesic[0]**2*w1 + 1),
        w0*(state[1]*geodesic[1]*w0 - geodesic[3])/ca.sqrt(-geodesic[1]**2*w1 + 1)), 2, 1)
    return ca.Function(
        "bistrip_alpha",
        [state, geodesic],
        [alpha, alpha_derivative],
        ["state", "geodesic"],
        ["alpha", "alpha_derivative"],
    )
