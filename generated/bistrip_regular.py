"""Bistrip model in regular coordinates: the signed fold angle and the global moment as unknowns (Appendix B).

Generated from derivations/bistrip_regular.py by `symfold regenerate` — do not edit.
Derivation sha256: b2fb00c793641783f89884c6a89d8360d8a5a62473e04d4e0b4bd8c2a4b6ac2d (over derivations/_base.py, derivations/bistrip.py, derivations/bistrip_regular.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'bistrip_regular_rhs': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('state_derivative', 8),),
    },
    'bistrip_regular_kinematics': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('curvatures', 4), ('alpha', 2), ('alpha_derivative', 2), ('global_moment', 3), ('multipliers', 2)),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('fold_angle', 'fold_angle_derivative', 'torsion', 'M1', 'M2', 'N1', 'N2', 'N3'),
    'parameters': ('bending_stiffness_1', 'bending_stiffness_2', 'torsional_stiffness_1', 'torsional_stiffness_2', 'crease_stiffness', 'crease_rest_angle', 'rest_curvature_1', 'rest_curvature_2'),
    'geodesic': ('geodesic_curvature_1', 'geodesic_curvature_2', 'geodesic_curvature_derivative_1', 'geodesic_curvature_derivative_2', 'geodesic_curvature_second_derivative_1', 'geodesic_curvature_second_derivative_2'),
    'state_derivative': ('fold_angle', 'fold_angle_derivative', 'torsion', 'M1', 'M2', 'N1', 'N2', 'N3'),
    'curvatures': ('curvature', 'curvature_derivative', 'normal_curvature_1', 'normal_curvature_2'),
    'alpha': ('alpha_1', 'alpha_2'),
    'alpha_derivative': ('alpha_derivative_1', 'alpha_derivative_2'),
    'global_moment': ('M1', 'M2', 'M3'),
    'multipliers': ('m12', 'm22'),
}


# 548 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_regular_rhs() -> ca.Function:
    """Regular first-order bistrip system y' = f(y), y = (theta, theta', tau, M1, M2, N1, N2, N3) (eq:N&Mcomponent, eq:globalmoment, eq:creasemomentprojection in fold-angle coordinates)."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = geodesic[0]**2
    w1 = geodesic[0] + geodesic[1]
    w2 = ca.sin(state[0])
    w3 = 1/w2
    w4 = w1*w3
    w5 = -w4
    w6 = (0.5)*state[0]
    w7 = ca.sin(w6)
    w8 = 1/w7
    w9 = ca.cos(w6)
    w10 = w8*w9
    w11 = geodesic[0]*w10
    w12 = w11 + w5
    w13 = -w12
    w14 = w13**2
    w15 = w0 + w14
    w16 = ca.sqrt(w15)
    w17 = 1/w16
    w18 = state[3]*w17
    w19 = geodesic[1]*w10
    w20 = w19 + w5
    w21 = 2*parameters[2]
    w22 = 1/w15
    w23 = geodesic[0]*w22
    w24 = parameters[3]*w20
    w25 = w23*w24
    w26 = w21*w25
    w27 = 1/(2*parameters[2]*parameters[3]*geodesic[1]*w13*w22 - w26)
    w28 = w21*w27
    w29 = w20*w28
    w30 = parameters[3]*w13
    w31 = geodesic[1]*w30
    w32 = 2*w27
    w33 = parameters[4]*state[0]
    w34 = w23*w29
    w35 = parameters[4]*parameters[5]
    w36 = w21*w22
    w37 = w27*w36
    w38 = w13*w37
    w39 = geodesic[1]*w38
    w40 = w25*w32
    w41 = w22*w32
    w42 = w31*w41
    w43 = parameters[0]*w0
    w44 = w20*w37
    w45 = parameters[6]*w44
    w46 = w24*w41
    w47 = parameters[6]*w46
    w48 = geodesic[1]**2
    w49 = parameters[1]*w48
    w50 = parameters[7]*w38
    w51 = w30*w41
    w52 = parameters[7]*w51
    w53 = state[4]*w13
    w54 = w17*w53
    w55 = w13**3
    w56 = parameters[0]*w55
    w57 = w20**3
    w58 = parameters[1]*w57
    w59 = w13*w44
    w60 = parameters[0]*w14
    w61 = w13*w46
    w62 = w20**2
    w63 = parameters[1]*w62
    w64 = w15**(-2)
    w65 = 2*geodesic[2]
    w66 = state[1]*w65
    w67 = 2*w10
    w68 = state[1]**2
    w69 = w68*w9**3/w7**3
    w70 = w9**2/w7**2
    w71 = geodesic[2] + geodesic[3]
    w72 = ca.cos(state[0])
    w73 = w72/w2**2
    w74 = -4*state[1]*w71*w73 + 4*w1*w68*w72**2/w2**3 + 2*w3*(geodesic[4] + geodesic[5]) + 2*w4*w68
    w75 = (0.5)*geodesic[0]
    w76 = geodesic[0]*state[1]
    w77 = w3*w71
    w78 = w1*w73
    w79 = 2*w78
    w80 = -state[1]*w79 + 2*w77
    w81 = -w10*w65 + w70*w76 + w76 + w80
    w82 = geodesic[0]*w65 + w13*w81
    w83 = geodesic[2]*w22
    w84 = -geodesic[4]*w13 + w13*w82*w83 - w22*w75*w81*w82 + w75*(-geodesic[0]*w69 - geodesic[4]*w67 - w11*w68 + w66*w70 + w66 + w74)
    w85 = w64*w84
    w86 = w28*w85
    w87 = -w20
    w88 = 2*geodesic[3]
    w89 = state[1]*w88
    w90 = geodesic[3]*w87
    w91 = 1/(w48 + w87**2)
    w92 = geodesic[1]*state[1]
    w93 = -w10*w88 + w70*w92 + w80 + w92
    w94 = geodesic[1]*w88 + w87*w93
    w95 = (0.5)*geodesic[1]*w91*w93*w94 - 0.5*geodesic[1]*(-geodesic[1]*w69 - geodesic[5]*w67 - w19*w68 + w70*w89 + w74 + w89) + geodesic[5]*w87 - w90*w91*w94
    w96 = w27*w91
    w97 = w95*w96
    w98 = w15**(-1.5)
    w99 = -w79
    w100 = geodesic[0]*w70 + geodesic[0] + w99
    w101 = parameters[2]*w27
    w102 = w100*w101
    w103 = w102*w20
    w104 = w0*w103
    w105 = geodesic[0]*w64
    w106 = w102*w105
    w107 = w106*w13
    w108 = geodesic[0]**3
    w109 = parameters[7]*w107
    w110 = geodesic[1]*w70 + geodesic[1] + w99
    w111 = w110*w96
    w112 = geodesic[1]*w111
    w113 = geodesic[1]**3
    w114 = w22*w24
    w115 = w112*w114
    w116 = 1/(w48 + w62)
    w117 = (0.5)*w92
    w118 = -state[1]*w78 + w77
    w119 = (0.5)*w76
    state_derivative = ca.reshape(ca.vertcat(
        state[1],
        geodesic[0]*w18*w29 + geodesic[0]*w24*w86 + w18*w31*w32 + w24*w32*w54 - w26*w97 + w29*w54 + w31*w36*w97 - w31*w86 - w33*w34 + w33*w39 - w33*w40 + w33*w42 + w34*w35 - w35*w39 + w35*w40 - w35*w42 - w38*w58 + w43*w45 + w43*w47 - w43*w59 - w43*w61 - w44*w56 + w45*w60 - w46*w56 + w47*w60 + w49*w50 + w49*w52 - w49*w59 - w49*w61 + w50*w63 - w51*w58 + w52*w63,
        parameters[0]*parameters[2]*geodesic[0]*w100*w20*w27*w55*w64 + parameters[0]*parameters[2]*w100*w108*w13*w20*w27*w64 + parameters[0]*parameters[3]*geodesic[1]*parameters[6]*w0*w110*w20*w22*w27*w91 + parameters[0]*parameters[3]*geodesic[1]*parameters[6]*w110*w14*w20*w22*w27*w91 - parameters[0]*parameters[6]*w103*w108*w64 + parameters[1]*parameters[2]*geodesic[0]*w100*w13*w20*w27*w48*w64 + parameters[1]*parameters[2]*geodesic[0]*w100*w13*w27*w57*w64 + parameters[1]*parameters[3]*geodesic[1]*parameters[7]*w110*w13*w22*w27*w62*w91 + parameters[1]*parameters[3]*parameters[7]*w110*w113*w13*w22*w27*w91 - parameters[1]*w111*w113*w114*w13 + parameters[2]*parameters[3]*geodesic[0]*geodesic[1]*w110*w20*w27*w64*w84*w91 + parameters[2]*parameters[3]*w0*w100*w20*w27*w64*w91*w95 + parameters[2]*parameters[4]*geodesic[0]*geodesic[1]*parameters[5]*w100*w13*w27*w64 + parameters[2]*parameters[4]*state[0]*w0*w100*w20*w27*w64 + parameters[3]*parameters[4]*geodesic[0]*geodesic[1]*parameters[5]*w110*w20*w22*w27*w91 + parameters[3]*parameters[4]*state[0]*w110*w13*w22*w27*w48*w91 + parameters[3]*state[3]*w110*w13*w17*w27*w48*w91 + parameters[3]*state[4]*geodesic[1]*w110*w13*w17*w20*w27*w91 - state[3]*w104*w98 - geodesic[0]*w103*w53*w98 - geodesic[1]*w107*w33 - parameters[6]*w103*w105*w60 - w101*w110*w30*w48*w85*w91 - w104*w35*w64 - w106*w31*w91*w95 - w109*w49 - w109*w63 - w111*w22*w30*w35*w48 - w111*w22*w31*w58 - w112*w25*w33 - w115*w13*w43 - w115*w56,
        state[4]*state[2] + state[6] - w16*(parameters[2]*state[2] + parameters[2]*(w12*w83 + w23*(-geodesic[2]*w10 + w118 + w119*w70 + w119)) + parameters[3]*state[2] + parameters[3]*(geodesic[1]*w116*(geodesic[3]*w8*w9 - w117*w70 - w117 - w118) + w116*w90)),
        -state[3]*state[2] - state[5],
        state[6]*state[2] - state[7]*w16,
        -state[5]*state[2],
        state[5]*w16), 8, 1)
    return ca.Function(
        "bistrip_regular_rhs",
        [state, parameters, geodesic],
        [state_derivative],
        ["state", "parameters", "geodesic"],
        ["state_derivative"],
    )


# 217 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_regular_kinematics() -> ca.Function:
    """Crease curvature, normal curvatures, frame angles atan2(kappa_ni, kappa_gi), the global moment and the multipliers m12, m22 (eq:framerela, eq:globalmoment) from the regular state."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = geodesic[0]**2
    w1 = geodesic[0] + geodesic[1]
    w2 = ca.sin(state[0])
    w3 = 1/w2
    w4 = -w1*w3
    w5 = (0.5)*state[0]
    w6 = ca.sin(w5)
    w7 = 1/w6
    w8 = ca.cos(w5)
    w9 = w7*w8
    w10 = geodesic[0]*w9 + w4
    w11 = -w10
    w12 = w11**2
    w13 = w0 + w12
    w14 = ca.sqrt(w13)
    w15 = 1/w14
    w16 = geodesic[0]*state[1]
    w17 = w3*(geodesic[2] + geodesic[3])
    w18 = state[1]*w1*ca.cos(state[0])/w2**2
    w19 = geodesic[2]*w9
    w20 = w8**2/w6**2
    w21 = geodesic[1]*w9 + w4
    w22 = 1/w13
    w23 = (0.5)*w16
    w24 = w17 - w18
    w25 = geodesic[0]*w22
    w26 = geodesic[2]*w10*w22 + w25*(-w19 + w20*w23 + w23 + w24)
    w27 = w21**2
    w28 = 1/(geodesic[1]**2 + w27)
    w29 = (0.5)*geodesic[1]*state[1]
    w30 = geodesic[1]*w28*(geodesic[3]*w7*w8 - w20*w29 - w24 - w29) - geodesic[3]*w21*w28
    w31 = 1/w11
    w32 = parameters[1]*geodesic[1]
    w33 = parameters[7]*w32
    w34 = w21*w25
    w35 = 1/(geodesic[1]*w11*w22 - w34)
    w36 = w15*w35
    w37 = 1/(-geodesic[0]*w15*w21*w31 + geodesic[1]*w15)
    w38 = w15*w37
    w39 = parameters[0]*w38
    w40 = parameters[6]*w39
    w41 = w22*w35
    w42 = w13**(-1.5)
    w43 = 1/(-geodesic[0]*w11*w21*w42 + geodesic[1]*w12*w42)
    w44 = parameters[7]*w21
    w45 = parameters[0]*w0
    w46 = parameters[1]*w38
    curvatures = ca.reshape(ca.vertcat(
        w14,
        w15*(geodesic[0]*geodesic[2] + (0.5)*w11*(w16*w20 + w16 + 2*w17 - 2*w18 - 2*w19)),
        w11,
        w21), 4, 1)
    alpha = ca.reshape(ca.vertcat(
        ca.atan2(w11, geodesic[0]),
        ca.atan2(w21, geodesic[1])), 2, 1)
    alpha_derivative = ca.reshape(ca.vertcat(
        w26,
        w30), 2, 1)
    global_moment = ca.reshape(ca.vertcat(
        state[3],
        state[4],
        parameters[2]*state[2] + parameters[2]*w26 + parameters[3]*state[2] + parameters[3]*w30), 3, 1)
    multipliers = ca.reshape(ca.vertcat(
        -parameters[0]*geodesic[0]*parameters[6]*w31 + parameters[0]*geodesic[0] + parameters[0]*w0*w21*w22*w35 + parameters[0]*w11*w15*w21*w37 + parameters[1]*geodesic[0]*geodesic[1]*w27*w42*w43 - parameters[1]*geodesic[0]*geodesic[1]*w42*w43*w44 + parameters[1]*geodesic[1]*w21*w31 - parameters[1]*parameters[7]*w27*w41 + parameters[1]*w21**3*w22*w35 - state[3]*w14*w31 - state[3]*w34*w43 - state[4]*w21*w36 - parameters[6]*w21*w42*w43*w45 - w21*w40 - w31*w33,
        state[3]*geodesic[0]*w36 + state[4]*w37 + parameters[6]*w41*w45 + w11*w40 - w12*w39 + w25*w33*w35 - w27*w46 - w32*w34*w35 - w38*w45 + w44*w46), 2, 1)
    return ca.Function(
        "bistrip_regular_kinematics",
        [state, parameters, geodesic],
        [curvatures, alpha, alpha_derivative, global_moment, multipliers],
        ["state", "parameters", "geodesic"],
        ["curvatures", "alpha", "alpha_derivative", "global_moment", "multipliers"],
    )
