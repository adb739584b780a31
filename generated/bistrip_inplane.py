"""Bistrip with a finite in-plane stiffness: each strip's geodesic curvature is a field, not a constraint.

Generated from derivations/bistrip_inplane.py by `symfold regenerate` — do not edit.
Derivation sha256: 4acf0e6d89445c5eb3c17ef7d1643eb906e12742670ef865ab82f4ed981a5f1f (over derivations/_base.py, derivations/bistrip.py, derivations/bistrip_inplane.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'bistrip_inplane_rhs': {
        'inputs': (('state', 8), ('parameters', 8), ('in_plane', 4)),
        'outputs': (('state_derivative', 8),),
    },
    'bistrip_inplane_moments': {
        'inputs': (('state', 8), ('parameters', 8), ('in_plane', 4)),
        'outputs': (('global_moment', 3), ('kinematics', 2), ('in_plane_moments', 2), ('geodesic_curvatures', 2)),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('curvature', 'alpha_1', 'alpha_2', 'twist_1', 'twist_2', 'N1', 'N2', 'N3'),
    'parameters': ('bending_stiffness_1', 'bending_stiffness_2', 'torsional_stiffness_1', 'torsional_stiffness_2', 'crease_stiffness', 'crease_rest_angle', 'rest_curvature_1', 'rest_curvature_2'),
    'in_plane': ('in_plane_stiffness_1', 'in_plane_stiffness_2', 'rest_geodesic_curvature_1', 'rest_geodesic_curvature_2'),
    'state_derivative': ('curvature', 'alpha_1', 'alpha_2', 'twist_1', 'twist_2', 'N1', 'N2', 'N3'),
    'global_moment': ('M1', 'M2', 'M3'),
    'kinematics': ('curvature_derivative', 'torsion'),
    'in_plane_moments': ('m12', 'm22'),
    'geodesic_curvatures': ('geodesic_curvature_1', 'geodesic_curvature_2'),
}


# 721 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_inplane_rhs() -> ca.Function:
    """Bistrip with finite in-plane stiffness: x' = f(x), x = (kappa, alpha1, alpha2, omega13, omega23, N1, N2, N3)."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    in_plane = ca.SX.sym("in_plane", 4)
    w0 = parameters[0]*in_plane[0]
    w1 = ca.sin(state[1])
    w2 = state[0]*w1**4
    w3 = w0*w2
    w4 = ca.cos(state[1])
    w5 = state[0]*w4**4
    w6 = w0*w5
    w7 = parameters[1]*in_plane[1]
    w8 = ca.sin(state[2])
    w9 = state[0]*w8**4
    w10 = w7*w9
    w11 = ca.cos(state[2])
    w12 = state[0]*w11**4
    w13 = w12*w7
    w14 = w11**2
    w15 = parameters[1]*w14
    w16 = w1**2
    w17 = parameters[0]*w16
    w18 = state[0]*w17
    w19 = w15*w18
    w20 = w8**2
    w21 = parameters[1]*w20
    w22 = w4**2
    w23 = parameters[0]*w22
    w24 = state[0]*w23
    w25 = w21*w24
    w26 = in_plane[1]*w20
    w27 = w18*w26
    w28 = in_plane[1]*w14
    w29 = w24*w28
    w30 = in_plane[0]*w16
    w31 = state[0]*w30
    w32 = w21*w31
    w33 = in_plane[0]*w22
    w34 = state[0]*w33
    w35 = w15*w34
    w36 = w28*w31
    w37 = w26*w34
    w38 = 2*w18*w33
    w39 = 2*state[0]
    w40 = w21*w28*w39
    w41 = w11*w8
    w42 = parameters[1]*w41
    w43 = w1*w4
    w44 = parameters[0]*w43
    w45 = w39*w44
    w46 = w42*w45
    w47 = in_plane[1]*w41
    w48 = w45*w47
    w49 = in_plane[0]*w43
    w50 = w39*w49
    w51 = w42*w50
    w52 = w47*w50
    w53 = 1/(w10 + w13 + w19 + w25 + w27 + w29 + w3 + w32 + w35 + w36 + w37 + w38 + w40 - w46 + w48 + w51 - w52 + w6)
    w54 = state[5]*state[0]
    w55 = state[6]*state[0]
    w56 = w1**3
    w57 = in_plane[0]**2
    w58 = state[3]*w57
    w59 = state[0]*in_plane[2]
    w60 = w8**3
    w61 = in_plane[1]**2
    w62 = state[4]*w61
    w63 = state[0]*in_plane[3]
    w64 = state[0]**2
    w65 = parameters[2]*state[3]
    w66 = w64*w65
    w67 = parameters[3]*state[4]
    w68 = w64*w67
    w69 = parameters[0]**2
    w70 = w4**3
    w71 = parameters[1]**2
    w72 = w11**3
    w73 = in_plane[1]*w8
    w74 = in_plane[3]*state[4]*w73
    w75 = in_plane[0]*w1
    w76 = w59*w75
    w77 = state[3]*w15
    w78 = state[3]*w26
    w79 = state[3]*w47
    w80 = parameters[0]*parameters[6]
    w81 = w1*w80
    w82 = parameters[1]*parameters[7]
    w83 = w8*w82
    w84 = state[4]*w49
    w85 = w1*w22
    w86 = w14*w8
    w87 = state[3]*w69
    w88 = state[4]*w71
    w89 = state[3]*w64
    w90 = w42*w89
    w91 = state[4]*w64
    w92 = w44*w91
    w93 = w47*w89
    w94 = w49*w91
    w95 = 2*w44*w64
    w96 = 2*w42*w91
    w97 = state[5]*w43
    w98 = state[5]*w41
    w99 = state[0]*w65
    w100 = state[0]*w67
    w101 = parameters[6]*w87
    w102 = parameters[7]*w88
    w103 = state[3]*w21
    w104 = state[4]*w17
    w105 = in_plane[3]*w11
    w106 = in_plane[1]*w105
    w107 = state[3]*w28
    w108 = in_plane[2]*w4
    w109 = in_plane[0]*w108
    w110 = state[4]*w33
    w111 = w4*w80
    w112 = state[3]*w42
    w113 = state[4]*w11*w82
    w114 = in_plane[2]*w75
    w115 = w16*w58
    w116 = w20*w62
    w117 = state[4]*w18
    w118 = state[4]*w34
    w119 = state[0]*w22
    w120 = state[0]*w14
    w121 = w53*(-parameters[0]*w97 - parameters[1]*w98 + in_plane[0]*w97 + in_plane[1]*w98 - state[6]*w17 - state[6]*w21 - state[6]*w28 - state[6]*w33 + in_plane[2]*w58*w70 + in_plane[3]*w62*w72 + state[3]*w25 + state[3]*w29 + state[3]*w3 + state[3]*w32 + state[3]*w36 + state[3]*w38 + state[3]*w6 + state[4]*w10 + state[4]*w13 + state[4]*w19 + state[4]*w27 + state[4]*w35 + state[4]*w37 + state[4]*w40 - state[4]*w46 + state[4]*w48 + state[4]*w51 - state[4]*w52 + w100*w21 + w100*w28 + w101*w56 + w101*w85 + w102*w60 + w102*w86 + w103*w109 - w103*w18 - w103*w34 + w103*w81 + w104*w106 + w104*w83 + w105*w116 + w106*w110 + w107*w109 - w107*w18 - w107*w34 + w107*w81 + w108*w115 + w110*w83 + w111*w112 - w111*w79 - w112*w114 - w112*w45 + w112*w50 + w113*w44 - w113*w49 + w114*w79 - w115*w119 - w116*w120 - w117*w21 - w117*w28 - w118*w21 - w118*w28 - w119*w16*w87 - w12*w62 - w120*w20*w88 + w18*w65 + w18*w67 - w2*w87 + w21*w99 + w28*w99 + w34*w65 + w34*w67 - w44*w74 + w45*w79 + w49*w74 - w5*w58 - w50*w79 - w88*w9)
    w122 = -w121
    w123 = 2*parameters[4]
    w124 = parameters[3]*w123
    w125 = 2*parameters[3]
    w126 = w125*w64
    w127 = (0.5)/(parameters[2]*parameters[3])
    w128 = parameters[2]*w123
    w129 = 2*parameters[2]
    state_derivative = ca.reshape(ca.vertcat(
        w53*(parameters[0]*parameters[1]*state[0]*parameters[6]*state[3]*w1*w11*w8 + parameters[0]*parameters[1]*state[0]*parameters[6]*state[3]*w14*w4 + parameters[0]*parameters[1]*state[0]*parameters[7]*state[4]*w1*w4*w8 + parameters[0]*parameters[1]*state[0]*parameters[7]*state[4]*w11*w22 + parameters[0]*parameters[1]*state[3]*w11*w22*w64*w8 + parameters[0]*parameters[1]*state[4]*w1*w14*w4*w64 + parameters[0]*in_plane[1]*state[0]*in_plane[3]*state[4]*w1*w11*w4 + parameters[0]*in_plane[1]*state[0]*parameters[6]*state[3]*w20*w4 + parameters[0]*in_plane[1]*state[3]*w11*w16*w64*w8 + parameters[0]*in_plane[1]*state[4]*w1*w20*w4*w64 + 2*parameters[0]*in_plane[1]*state[4]*w11*w22*w64*w8 + parameters[0]*parameters[2]*state[3]*w1*w4*w64 + parameters[0]*parameters[3]*state[4]*w1*w4*w64 + parameters[1]*in_plane[0]*state[0]*in_plane[2]*state[3]*w11*w4*w8 + parameters[1]*in_plane[0]*state[0]*parameters[7]*state[4]*w11*w16 + 2*parameters[1]*in_plane[0]*state[3]*w1*w14*w4*w64 + parameters[1]*in_plane[0]*state[3]*w11*w16*w64*w8 + parameters[1]*in_plane[0]*state[4]*w1*w20*w4*w64 + parameters[1]*parameters[2]*state[3]*w11*w64*w8 + parameters[1]*parameters[3]*state[4]*w11*w64*w8 - parameters[1]*w41*w55 + 2*in_plane[0]*in_plane[1]*state[3]*w1*w20*w4*w64 + in_plane[0]*in_plane[1]*state[3]*w11*w22*w64*w8 + in_plane[0]*in_plane[1]*state[4]*w1*w14*w4*w64 + 2*in_plane[0]*in_plane[1]*state[4]*w11*w16*w64*w8 + in_plane[0]*state[6]*state[0]*w1*w4 - in_plane[0]*w4*w59*w79 + in_plane[1]*state[6]*state[0]*w11*w8 - in_plane[1]*w11*w63*w84 + state[0]*parameters[6]*state[3]*w16*w4*w69 + state[0]*parameters[6]*state[3]*w69*w70 + state[0]*parameters[7]*state[4]*w11*w20*w71 + state[0]*parameters[7]*state[4]*w71*w72 - state[0]*w79*w81 - state[0]*w83*w84 + state[3]*w1*w57*w64*w70 + state[3]*w4*w56*w57*w64 + state[4]*w11*w60*w61*w64 + state[4]*w61*w64*w72*w8 - w1*w64*w70*w87 - w11*w60*w64*w88 - w15*w54 - w15*w94 - w17*w90 - w21*w92 - w23*w54 - w23*w93 - w23*w96 - w24*w74 - w26*w54 - w26*w94 - w28*w92 - w30*w54 - w30*w93 - w30*w96 - w31*w74 - w33*w90 - w4*w56*w64*w87 - w44*w55 - w47*w66 - w47*w68 - w49*w66 - w49*w68 - w56*w58*w59 - w58*w59*w85 - w60*w62*w63 - w62*w63*w86 - w64*w72*w8*w88 - w76*w77 - w76*w78 - w77*w95 - w78*w95),
        state[3] + w122,
        state[4] + w122,
        -w127*(parameters[3]*w111*w39 - state[1]*w124 + state[2]*w124 + parameters[5]*w124 - w125*w76 - w126*w44 + w126*w49),
        -w127*(2*parameters[1]*parameters[2]*state[0]*parameters[7]*w11 + 2*in_plane[1]*parameters[2]*w11*w64*w8 + 2*parameters[2]*parameters[4]*state[1] - state[2]*w128 - parameters[5]*w128 - w129*w42*w64 - w129*w63*w73),
        state[6]*w121 - state[7]*state[0],
        -state[5]*w121,
        w54), 8, 1)
    return ca.Function(
        "bistrip_inplane_rhs",
        [state, parameters, in_plane],
        [state_derivative],
        ["state", "parameters", "in_plane"],
        ["state_derivative"],
    )


# 679 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_inplane_moments() -> ca.Function:
    """Resultant moment (M1, M2, M3) in the crease frame, (kappa', tau), the strips' in-plane moments m_i2 = EIg_i (kappa cos alpha_i - kbar_gi) and geodesic curvatures kappa cos alpha_i."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    in_plane = ca.SX.sym("in_plane", 4)
    w0 = ca.sin(state[1])
    w1 = in_plane[0]*in_plane[2]
    w2 = w0*w1
    w3 = ca.sin(state[2])
    w4 = in_plane[1]*in_plane[3]
    w5 = w3*w4
    w6 = ca.cos(state[1])
    w7 = parameters[0]*parameters[6]
    w8 = w6*w7
    w9 = ca.cos(state[2])
    w10 = parameters[1]*parameters[7]
    w11 = w10*w9
    w12 = state[0]*w6
    w13 = w0*w12
    w14 = parameters[0]*w13
    w15 = state[0]*w9
    w16 = w15*w3
    w17 = parameters[1]*w16
    w18 = in_plane[0]*w13
    w19 = in_plane[1]*w16
    w20 = w0*w7
    w21 = w10*w3
    w22 = w1*w6
    w23 = w4*w9
    w24 = w0**2
    w25 = parameters[0]*w24
    w26 = state[0]*w25
    w27 = w3**2
    w28 = parameters[1]*w27
    w29 = state[0]*w28
    w30 = w6**2
    w31 = in_plane[0]*w30
    w32 = state[0]*w31
    w33 = w9**2
    w34 = in_plane[1]*w33
    w35 = state[0]*w34
    w36 = parameters[2]*state[3]
    w37 = parameters[3]*state[4]
    w38 = w0**4
    w39 = parameters[0]*state[0]
    w40 = in_plane[0]*w39
    w41 = w38*w40
    w42 = w6**4
    w43 = w40*w42
    w44 = w3**4
    w45 = parameters[1]*state[0]
    w46 = in_plane[1]*w45
    w47 = w44*w46
    w48 = w9**4
    w49 = w46*w48
    w50 = parameters[1]*w33
    w51 = w26*w50
    w52 = parameters[0]*w30
    w53 = w29*w52
    w54 = in_plane[1]*w27
    w55 = w26*w54
    w56 = w35*w52
    w57 = in_plane[0]*w24
    w58 = w29*w57
    w59 = w32*w50
    w60 = w35*w57
    w61 = w32*w54
    w62 = 2*w26*w31
    w63 = 2*w29*w34
    w64 = w3*w9
    w65 = parameters[1]*w64
    w66 = 2*w14
    w67 = w65*w66
    w68 = in_plane[1]*w64
    w69 = w66*w68
    w70 = 2*w18
    w71 = w65*w70
    w72 = w68*w70
    w73 = 1/(w41 + w43 + w47 + w49 + w51 + w53 + w55 + w56 + w58 + w59 + w60 + w61 + w62 + w63 - w67 + w69 + w71 - w72)
    w74 = w30*w39
    w75 = w33*w45
    w76 = state[5]*state[0]
    w77 = w0**3
    w78 = in_plane[0]**2
    w79 = state[3]*w78
    w80 = state[0]*w79
    w81 = in_plane[2]*w80
    w82 = w3**3
    w83 = in_plane[1]**2
    w84 = state[4]*w83
    w85 = state[0]*w84
    w86 = in_plane[3]*w85
    w87 = state[0]**2
    w88 = w36*w87
    w89 = w0*w6
    w90 = in_plane[0]*w89
    w91 = w37*w87
    w92 = parameters[0]**2
    w93 = w6**3
    w94 = parameters[1]**2
    w95 = w9**3
    w96 = state[4]*w5
    w97 = state[3]*w2
    w98 = state[3]*w54
    w99 = state[4]*w57
    w100 = state[3]*w20
    w101 = state[4]*w21
    w102 = state[4]*w23
    w103 = w0*w30
    w104 = w3*w33
    w105 = state[3]*w92
    w106 = state[4]*w94
    w107 = state[3]*w87
    w108 = w107*w65
    w109 = parameters[0]*w89
    w110 = state[4]*w87
    w111 = w109*w110
    w112 = w107*w68
    w113 = w110*w90
    w114 = 2*w87
    w115 = w109*w114
    w116 = w114*w65
    w117 = state[5]*w89
    w118 = state[5]*w64
    w119 = parameters[6]*w105
    w120 = parameters[7]*w106
    w121 = state[0]*w105
    w122 = state[0]*w106
    w123 = state[3]*w22
    w124 = state[3]*w8
    w125 = state[4]*w11
    w126 = state[3]*w26
    w127 = state[4]*w26
    w128 = w29*w31
    w129 = w32*w34
    w130 = w24*w30
    w131 = w27*w33
    global_moment = ca.reshape(ca.vertcat(
        -w11 + w14 + w17 - w18 - w19 + w2 + w5 - w8,
        -w20 - w21 - w22 - w23 + w26 + w29 + w32 + w35,
        w36 + w37), 3, 1)
    kinematics = ca.reshape(ca.vertcat(
        w73*(parameters[0]*parameters[1]*state[0]*parameters[6]*state[3]*w0*w3*w9 + parameters[0]*parameters[1]*state[0]*parameters[6]*state[3]*w33*w6 + parameters[0]*parameters[1]*state[0]*parameters[7]*state[4]*w0*w3*w6 + parameters[0]*parameters[1]*state[0]*parameters[7]*state[4]*w30*w9 + parameters[0]*parameters[1]*state[3]*w3*w30*w87*w9 + parameters[0]*parameters[1]*state[4]*w0*w33*w6*w87 + parameters[0]*in_plane[1]*state[0]*in_plane[3]*state[4]*w0*w6*w9 + parameters[0]*in_plane[1]*state[0]*parameters[6]*state[3]*w27*w6 + parameters[0]*in_plane[1]*state[3]*w24*w3*w87*w9 + parameters[0]*in_plane[1]*state[4]*w0*w27*w6*w87 + 2*parameters[0]*in_plane[1]*state[4]*w3*w30*w87*w9 + parameters[0]*parameters[2]*state[3]*w0*w6*w87 + parameters[0]*parameters[3]*state[4]*w0*w6*w87 + parameters[1]*in_plane[0]*state[0]*in_plane[2]*state[3]*w3*w6*w9 + parameters[1]*in_plane[0]*state[0]*parameters[7]*state[4]*w24*w9 + 2*parameters[1]*in_plane[0]*state[3]*w0*w33*w6*w87 + parameters[1]*in_plane[0]*state[3]*w24*w3*w87*w9 + parameters[1]*in_plane[0]*state[4]*w0*w27*w6*w87 + parameters[1]*parameters[2]*state[3]*w3*w87*w9 + parameters[1]*parameters[3]*state[4]*w3*w87*w9 + 2*in_plane[0]*in_plane[1]*state[3]*w0*w27*w6*w87 + in_plane[0]*in_plane[1]*state[3]*w3*w30*w87*w9 + in_plane[0]*in_plane[1]*state[4]*w0*w33*w6*w87 + 2*in_plane[0]*in_plane[1]*state[4]*w24*w3*w87*w9 + in_plane[0]*state[6]*state[0]*w0*w6 + in_plane[1]*state[6]*state[0]*w3*w9 - state[5]*w74 - state[5]*w75 - state[6]*w14 - state[6]*w17 + state[0]*parameters[6]*state[3]*w24*w6*w92 + state[0]*parameters[6]*state[3]*w92*w93 + state[0]*parameters[7]*state[4]*w27*w9*w94 + state[0]*parameters[7]*state[4]*w94*w95 - state[0]*w2*w98 - state[0]*w5*w99 + state[3]*w0*w78*w87*w93 - state[3]*w1*w12*w68 - state[3]*w115*w50 + state[3]*w6*w77*w78*w87 - state[4]*w116*w52 + state[4]*w3*w83*w87*w95 + state[4]*w82*w83*w87*w9 - w0*w105*w87*w93 - w100*w19 - w101*w18 - w102*w18 - w103*w81 - w104*w86 - w105*w6*w77*w87 - w106*w3*w87*w95 - w106*w82*w87*w9 - w108*w25 - w108*w31 - w111*w28 - w111*w34 - w112*w52 - w112*w57 - w113*w50 - w113*w54 - w115*w98 - w116*w99 - w54*w76 - w57*w76 - w68*w88 - w68*w91 - w74*w96 - w75*w97 - w77*w81 - w82*w86 - w88*w90 - w90*w91),
        w73*(-parameters[0]*w117 - parameters[1]*w118 + in_plane[0]*w117 + in_plane[1]*w118 - state[6]*w25 - state[6]*w28 - state[6]*w31 - state[6]*w34 + in_plane[2]*w24*w6*w79 + in_plane[2]*w79*w93 + in_plane[3]*w27*w84*w9 + in_plane[3]*w84*w95 - state[3]*w128 - state[3]*w129 + state[3]*w41 + state[3]*w43 + state[3]*w53 + state[3]*w56 + state[3]*w58 + state[3]*w60 + state[3]*w62 - state[3]*w67 + state[3]*w69 + state[3]*w71 - state[3]*w72 - state[4]*w128 - state[4]*w129 + state[4]*w47 + state[4]*w49 + state[4]*w51 + state[4]*w55 + state[4]*w59 + state[4]*w61 + state[4]*w63 - state[4]*w67 + state[4]*w69 + state[4]*w71 - state[4]*w72 + w100*w28 + w100*w34 + w101*w25 + w101*w31 + w102*w25 + w102*w31 + w103*w119 + w104*w120 + w109*w125 - w109*w96 + w119*w77 + w120*w82 - w121*w130 - w121*w38 - w122*w131 - w122*w44 + w123*w28 + w123*w34 + w124*w65 - w124*w68 - w125*w90 - w126*w28 - w126*w34 - w127*w28 - w127*w34 - w130*w80 - w131*w85 + w26*w36 + w26*w37 + w29*w36 + w29*w37 + w32*w36 + w32*w37 + w35*w36 + w35*w37 - w42*w80 - w48*w85 - w65*w97 + w68*w97 + w90*w96)), 2, 1)
    in_plane_moments = ca.reshape(ca.vertcat(
        in_plane[0]*(-in_plane[2] + w12),
        in_plane[1]*(-in_plane[3] + w15)), 2, 1)
    geodesic_curvatures = ca.reshape(ca.vertcat(
        w12,
        w15), 2, 1)
    return ca.Function(
        "bistrip_inplane_moments",
        [state, parameters, in_plane],
        [global_moment, kinematics, in_plane_moments, geodesic_curvatures],
        ["state", "parameters", "in_plane"],
        ["global_moment", "kinematics", "in_plane_moments", "geodesic_curvatures"],
    )
