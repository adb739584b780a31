"""Bistrip energy: the two rods' bending and twisting plus the crease spring, as a curve functional (Appendix B).

Generated from derivations/bistrip_energy.py by `symfold regenerate` — do not edit.
Derivation sha256: fc2f79e6afdf709abfe833a145f1e895b3dc02869e73ce47fbeb4f69c2d8da62 (over derivations/_base.py, derivations/bistrip.py, derivations/bistrip_energy.py, derivations/bistrip_regular.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'bistrip_energy_density': {
        'inputs': (('state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('energy_density', 1), ('hypermoment', 1)),
    },
    'bistrip_regular_energy_density': {
        'inputs': (('regular_state', 8), ('parameters', 8), ('geodesic', 6)),
        'outputs': (('energy_density', 1),),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('curvature', 'curvature_derivative', 'torsion', 'm12', 'm22', 'N1', 'N2', 'N3'),
    'parameters': ('bending_stiffness_1', 'bending_stiffness_2', 'torsional_stiffness_1', 'torsional_stiffness_2', 'crease_stiffness', 'crease_rest_angle', 'rest_curvature_1', 'rest_curvature_2'),
    'geodesic': ('geodesic_curvature_1', 'geodesic_curvature_2', 'geodesic_curvature_derivative_1', 'geodesic_curvature_derivative_2', 'geodesic_curvature_second_derivative_1', 'geodesic_curvature_second_derivative_2'),
    'regular_state': ('fold_angle', 'fold_angle_derivative', 'torsion', 'M1', 'M2', 'N1', 'N2', 'N3'),
    'energy_density': ('energy_density',),
}


# 79 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_energy_density() -> ca.Function:
    """Stored energy per length W(kappa, kappa', tau) of the two rods and the crease spring (eq:strainrela, eq:localmoment) and H = dW/dkappa'."""
    state = ca.SX.sym("state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = state[0]**(-2)
    w1 = ca.sqrt(-geodesic[0]**2*w0 + 1)
    w2 = ca.sqrt(-geodesic[1]**2*w0 + 1)
    w3 = 1/state[0]
    w4 = 1/w1
    w5 = state[2] + w3*w4*(state[1]*geodesic[0]*w3 - geodesic[2])
    w6 = 1/w2
    w7 = state[2] + w3*w6*(state[1]*geodesic[1]*w3 - geodesic[3])
    energy_density = ca.SX((0.5)*parameters[0]*(state[0]*w1 - parameters[6])**2 + (0.5)*parameters[1]*(state[0]*w2 - parameters[7])**2 + (0.5)*parameters[2]*w5**2 + (0.5)*parameters[3]*w7**2 + (0.5)*parameters[4]*(-parameters[5] + ca.acos(geodesic[0]*w3) - ca.acos(geodesic[1]*w3))**2)
    hypermoment = ca.SX(parameters[2]*geodesic[0]*w0*w4*w5 + parameters[3]*geodesic[1]*w0*w6*w7)
    return ca.Function(
        "bistrip_energy_density",
        [state, parameters, geodesic],
        [energy_density, hypermoment],
        ["state", "parameters", "geodesic"],
        ["energy_density", "hypermoment"],
    )


# 94 CasADi SX operations
@functools.lru_cache(maxsize=None)
def bistrip_regular_energy_density() -> ca.Function:
    """Stored energy per length W(theta, theta', tau) in the regular state (eq:strainrela, eq:localmoment, the crease spring): either sign of the normal curvatures."""
    regular_state = ca.SX.sym("regular_state", 8)
    parameters = ca.SX.sym("parameters", 8)
    geodesic = ca.SX.sym("geodesic", 6)
    w0 = geodesic[0] + geodesic[1]
    w1 = ca.sin(regular_state[0])
    w2 = 1/w1
    w3 = w0*w2
    w4 = -w3
    w5 = (0.5)*regular_state[0]
    w6 = ca.sin(w5)
    w7 = 1/w6
    w8 = ca.cos(w5)
    w9 = w7*w8
    w10 = geodesic[0]*w9 + w4
    w11 = geodesic[1]*w9
    w12 = w11 + w4
    w13 = 1/(geodesic[1]**2 + w12**2)
    w14 = (0.5)*regular_state[1]
    w15 = geodesic[1]*w14
    w16 = w8**2/w6**2
    w17 = -regular_state[1]*w0*ca.cos(regular_state[0])/w1**2 + w2*(geodesic[2] + geodesic[3])
    w18 = 1/(geodesic[0]**2 + w10**2)
    w19 = geodesic[0]*w14
    energy_density = ca.SX((0.5)*parameters[0]*(-parameters[6] - w10)**2 + (0.5)*parameters[1]*(-parameters[7] + w11 - w3)**2 + (0.5)*parameters[2]*(geodesic[0]*w18*(-geodesic[2]*w9 + w16*w19 + w17 + w19) + geodesic[2]*w10*w18 + regular_state[2])**2 + (0.5)*parameters[3]*(geodesic[1]*w13*(geodesic[3]*w7*w8 - w15*w16 - w15 - w17) - geodesic[3]*w12*w13 + regular_state[2])**2 + (0.5)*parameters[4]*(regular_state[0] - parameters[5])**2)
    return ca.Function(
        "bistrip_regular_energy_density",
        [regular_state, parameters, geodesic],
        [energy_density],
        ["regular_state", "parameters", "geodesic"],
        ["energy_density"],
    )
