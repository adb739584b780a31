"""Small deformations of the degenerate origami: leading orders in the buckling amplitude (Section 3.2).

Generated from derivations/small_deformation.py by `symfold regenerate` — do not edit.
Derivation sha256: e6871b13f9a1a896fe6fa79bb1d967084dbab188dd61a35fbcc4f908c31a35f0 (over derivations/_base.py, derivations/geometry.py, derivations/mechanics.py, derivations/small_deformation.py, symfold/codegen.py)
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
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {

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
