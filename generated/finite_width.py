"""Bending energy of flanks of finite width attached to the crease, integrated exactly across the flank (Sec. 2–3).

Generated from derivations/finite_width.py by `symfold regenerate` — do not edit.
Derivation sha256: 45bd2516bc1f4f9daa8be3064b031f40c0b0c3714f583437c9b0a7f272ca6b19 (over derivations/_base.py, derivations/finite_width.py, derivations/geometry.py, derivations/mechanics.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'finite_width_energy_density': {
        'inputs': (('normal_curvature', 1), ('generator_cot_beta', 1), ('generator_cot_beta_derivative', 1), ('geodesic_curvature', 1), ('strip_width', 1), ('bending_stiffness', 1)),
        'outputs': (('energy_density', 1),),
    },
    'finite_width_admissibility': {
        'inputs': (('generator_cot_beta', 1), ('generator_cot_beta_derivative', 1), ('geodesic_curvature', 1), ('strip_width', 1)),
        'outputs': (('far_edge_discriminant', 1), ('crossing_ratio', 1)),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {

}

#: Crossing ratio a beyond which the NLP's density continues −log(1 − a) linearly (solutions beyond it are refused).
CROSSING_GUARD = 0.99

#: Far-edge discriminant Q below which the NLP's density continues Q exponentially (solutions below it are refused).
DISCRIMINANT_GUARD = 0.01


# 116 CasADi SX operations
@functools.lru_cache(maxsize=None)
def finite_width_energy_density() -> ca.Function:
    """Bending energy per crease length of both developable flanks of width W, integrated exactly across the flank: D κn² (1 + t²)² W (2 − w)/(1 + sqrt(Q)) (−log(1 − a)/a), w = W κg (Sections 2–3)."""
    normal_curvature = ca.SX.sym("normal_curvature")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    generator_cot_beta_derivative = ca.SX.sym("generator_cot_beta_derivative")
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    strip_width = ca.SX.sym("strip_width")
    bending_stiffness = ca.SX.sym("bending_stiffness")
    w0 = geodesic_curvature*strip_width
    w1 = w0 - 2
    w2 = -w1
    w3 = generator_cot_beta**2 + 1
    w4 = w0*w2*w3
    w5 = ca.sqrt(1 - w4)
    w6 = (w4 <= 0.99)
    w7 = (0.1)*ca.exp(49.5 - 50*w4)
    w8 = ca.if_else(w6, w5, w7) + 1
    w9 = 1/w8
    w10 = generator_cot_beta_derivative - geodesic_curvature*w3
    w11 = -w10
    w12 = strip_width*w11*w2
    w13 = w12*w9
    w14 = 1/(w5 + 1)
    w15 = strip_width*ca.fabs(w1*w10)
    w16 = 1/(w7 + 1)
    energy_density = ca.SX(bending_stiffness*normal_curvature**2*strip_width*w2*w3**2*w9*ca.if_else(ca.if_else(w6, (w14*w15 < 0.0001), (w15*w16 < 0.0001)), (0.25)*strip_width**3*w11**3*w2**3/w8**3 + (0.3333333333333333)*strip_width**2*w11**2*w2**2/w8**2 + (0.5)*w13 + 1, w8*ca.if_else(ca.if_else(w6, (w12*w14 <= 0.99), (w12*w16 <= 0.99)), -ca.log(1 - w13), 100*w13 - 99 + ca.log(100))/(strip_width*w11*w2)))
    return ca.Function(
        "finite_width_energy_density",
        [normal_curvature, generator_cot_beta, generator_cot_beta_derivative, geodesic_curvature,
         strip_width, bending_stiffness],
        [energy_density],
        ["normal_curvature", "generator_cot_beta", "generator_cot_beta_derivative",
         "geodesic_curvature", "strip_width", "bending_stiffness"],
        ["energy_density"],
    )


# 22 CasADi SX operations
@functools.lru_cache(maxsize=None)
def finite_width_admissibility() -> ca.Function:
    """Q = 1 − w (2 − w)(1 + t²) (≥ 0: the ruling reaches the far edge) and a = v_max/ũ (< 1: the rulings do not meet inside the flank) of a flank of width W (eq:threshold)."""
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    generator_cot_beta_derivative = ca.SX.sym("generator_cot_beta_derivative")
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    strip_width = ca.SX.sym("strip_width")
    w0 = generator_cot_beta**2 + 1
    w1 = geodesic_curvature*strip_width
    w2 = 2 - w1
    w3 = -w0*w1*w2 + 1
    far_edge_discriminant = ca.SX(w3)
    crossing_ratio = ca.SX(strip_width*w2*(-generator_cot_beta_derivative + geodesic_curvature*w0)/(ca.sqrt(w3) + 1))
    return ca.Function(
        "finite_width_admissibility",
        [generator_cot_beta, generator_cot_beta_derivative, geodesic_curvature, strip_width],
        [far_edge_discriminant, crossing_ratio],
        ["generator_cot_beta", "generator_cot_beta_derivative", "geodesic_curvature",
         "strip_width"],
        ["far_edge_discriminant", "crossing_ratio"],
    )
