"""Mechanics of the degenerate curved-crease origami: Sadowsky energy, Euler–Lagrange equations, buckling (Section 3).

Generated from derivations/mechanics.py by `symfold regenerate` — do not edit.
Derivation sha256: 2e1f48669b5867868f1c7ef71ddcc374cef81d0da56b586b1da4c001f4afa5d7 (over derivations/_base.py, derivations/geometry.py, derivations/mechanics.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'circular_load_coefficient': {
        'inputs': (('arc_angle', 1),),
        'outputs': (('load_coefficient', 1),),
    },
    'symmetric_reduced_rhs': {
        'inputs': (('arclength', 1), ('generator_cot_beta', 1), ('load_coefficient', 1), ('arc_angle', 1)),
        'outputs': (('generator_cot_beta_derivative', 1),),
    },
    'second_order_shortening_density': {
        'inputs': (('arclength', 1), ('arc_angle', 1), ('shape', 1), ('zeta', 1), ('zeta_prime', 1)),
        'outputs': (('density', 1),),
    },
    'chord_lever_arm': {
        'inputs': (('arclength', 1), ('arc_angle', 1)),
        'outputs': (('lever_arm', 1),),
    },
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


# 14 CasADi SX operations
@functools.lru_cache(maxsize=None)
def circular_load_coefficient() -> ca.Function:
    """c = P/(π D ω κg²) of the circular crease (κn constant) for arc angle θ (eq:eP2 remark)."""
    arc_angle = ca.SX.sym("arc_angle")
    w0 = (0.5)*arc_angle
    load_coefficient = ca.SX(-2*arc_angle/(ca.pi*(arc_angle*ca.cos(w0) - 2*ca.sin(w0))))
    return ca.Function(
        "circular_load_coefficient",
        [arc_angle],
        [load_coefficient],
        ["arc_angle"],
        ["load_coefficient"],
    )


# 34 CasADi SX operations
@functools.lru_cache(maxsize=None)
def symmetric_reduced_rhs() -> ca.Function:
    """t' of the reduced symmetric-mode equation (eq:em2_simple as derived), D ω = κg = 1, P = c π."""
    arclength = ca.SX.sym("arclength")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    load_coefficient = ca.SX.sym("load_coefficient")
    arc_angle = ca.SX.sym("arc_angle")
    w0 = generator_cot_beta**2
    w1 = (0.5)*arc_angle
    generator_cot_beta_derivative = ca.SX((0.25)*(-6*generator_cot_beta**4 + ca.pi*load_coefficient*ca.cos(w1) - ca.pi*load_coefficient*ca.cos(arclength - w1) - 4*w0 + 2)/(3*w0 + 1))
    return ca.Function(
        "symmetric_reduced_rhs",
        [arclength, generator_cot_beta, load_coefficient, arc_angle],
        [generator_cot_beta_derivative],
        ["arclength", "generator_cot_beta", "load_coefficient", "arc_angle"],
        ["generator_cot_beta_derivative"],
    )


# 34 CasADi SX operations
@functools.lru_cache(maxsize=None)
def second_order_shortening_density() -> ca.Function:
    """Integrand of δy/A² for κn = A k, τ = A w, ζ'' + ζ = w (κg = 1), without the −Z²/(2c0) term."""
    arclength = ca.SX.sym("arclength")
    arc_angle = ca.SX.sym("arc_angle")
    shape = ca.SX.sym("shape")
    zeta = ca.SX.sym("zeta")
    zeta_prime = ca.SX.sym("zeta_prime")
    w0 = zeta**2
    w1 = ca.sin(arclength)
    w2 = (0.5)*arc_angle
    w3 = ca.sin(w2)
    w4 = ca.cos(arclength)
    w5 = ca.cos(w2)
    density = ca.SX((0.5)*w0*(w1*w3 + w4*w5) + (0.5)*(shape**2 + w0 - zeta_prime**2)*(w1*w3 - w3*ca.sin(arc_angle) + w4*w5 - w5*ca.cos(arc_angle)))
    return ca.Function(
        "second_order_shortening_density",
        [arclength, arc_angle, shape, zeta, zeta_prime],
        [density],
        ["arclength", "arc_angle", "shape", "zeta", "zeta_prime"],
        ["density"],
    )


# 9 CasADi SX operations
@functools.lru_cache(maxsize=None)
def chord_lever_arm() -> ca.Function:
    """Distance of the reference arc from its chord, κg = 1: the moment arm of the end load."""
    arclength = ca.SX.sym("arclength")
    arc_angle = ca.SX.sym("arc_angle")
    w0 = (0.5)*arc_angle
    lever_arm = ca.SX(-ca.cos(w0) + ca.cos(arclength - w0))
    return ca.Function(
        "chord_lever_arm",
        [arclength, arc_angle],
        [lever_arm],
        ["arclength", "arc_angle"],
        ["lever_arm"],
    )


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
