"""Mechanics of the degenerate curved-crease origami: Sadowsky energy, Euler–Lagrange equations, buckling (Section 3).

Generated from derivations/mechanics.py by `symfold regenerate` — do not edit.
Derivation sha256: 42a049aac82451f45f5d972869775fbc81cc46d68c474bf812e4545098681f91 (over derivations/_base.py, derivations/geometry.py, derivations/mechanics.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'crease_energy_density': {
        'inputs': (('normal_curvature', 1), ('generator_cot_beta', 1), ('bending_stiffness', 1), ('panel_width', 1)),
        'outputs': (('energy_density', 1),),
    },
    'crease_frenet_rhs': {
        'inputs': (('state', 12), ('curvature', 1), ('torsion', 1)),
        'outputs': (('derivative', 12),),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'state': ('position_x', 'position_y', 'position_z', 'tangent_x', 'tangent_y', 'tangent_z', 'normal_x', 'normal_y', 'normal_z', 'binormal_x', 'binormal_y', 'binormal_z'),
    'derivative': ('position_x', 'position_y', 'position_z', 'tangent_x', 'tangent_y', 'tangent_z', 'normal_x', 'normal_y', 'normal_z', 'binormal_x', 'binormal_y', 'binormal_z'),
}

#: Branches (σL, δL, σR, δR) of the degenerate case's two modes, derived (Section 2.4; ERRATA Geometry 1).
DEGENERATE_MODE_BRANCHES = {
    'overlaid': ((1, -1, -1, -1), (-1, 1, 1, 1)),
    'symmetric': ((1, -1, 1, 1), (-1, 1, -1, -1)),
}


# 13 CasADi SX operations
@functools.lru_cache(maxsize=None)
def crease_energy_density() -> ca.Function:
    """Sadowsky line energy of both flanks, D ω (1 + t²)² κn², in the regular unknowns κn, t (Section 3.1)."""
    normal_curvature = ca.SX.sym("normal_curvature")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    bending_stiffness = ca.SX.sym("bending_stiffness")
    panel_width = ca.SX.sym("panel_width")
    energy_density = ca.SX(bending_stiffness*normal_curvature**2*panel_width*(generator_cot_beta**2 + 1)**2)
    return ca.Function(
        "crease_energy_density",
        [normal_curvature, generator_cot_beta, bending_stiffness, panel_width],
        [energy_density],
        ["normal_curvature", "generator_cot_beta", "bending_stiffness", "panel_width"],
        ["energy_density"],
    )


# 41 CasADi SX operations
@functools.lru_cache(maxsize=None)
def crease_frenet_rhs() -> ca.Function:
    """Arclength derivative of position and Frenet frame (r, t, n, b) (eq:frenet)."""
    state = ca.SX.sym("state", 12)
    curvature = ca.SX.sym("curvature")
    torsion = ca.SX.sym("torsion")
    derivative = ca.reshape(ca.vertcat(
        state[3],
        state[4],
        state[5],
        curvature*state[6],
        curvature*state[7],
        curvature*state[8],
        state[9]*torsion - curvature*state[3],
        state[10]*torsion - curvature*state[4],
        state[11]*torsion - curvature*state[5],
        -state[6]*torsion,
        -state[7]*torsion,
        -state[8]*torsion), 12, 1)
    return ca.Function(
        "crease_frenet_rhs",
        [state, curvature, torsion],
        [derivative],
        ["state", "curvature", "torsion"],
        ["derivative"],
    )
