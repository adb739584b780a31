"""Kinematics of the degenerate origami on any reference curve: varying geodesic curvature κg(s) (Sec. 2.4, 3.1).

Generated from derivations/degenerate_crease.py by `symfold regenerate` — do not edit.
Derivation sha256: 2b079dd49f2fd2af381c7e4f82f4ece79fdbde7508c71d1af29cbe2569926612 (over derivations/_base.py, derivations/degenerate_crease.py, derivations/geometry.py, derivations/mechanics.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'crease_curvature_torsion': {
        'inputs': (('geodesic_curvature', 1), ('geodesic_curvature_derivative', 1), ('normal_curvature', 1), ('normal_curvature_derivative', 1), ('generator_cot_beta', 1)),
        'outputs': (('curvature', 1), ('curvature_derivative', 1), ('torsion', 1)),
    },
    'generator_field_residual': {
        'inputs': (('geodesic_curvature', 1), ('geodesic_curvature_derivative', 1), ('normal_curvature', 1), ('normal_curvature_derivative', 1), ('torsion', 1), ('generator_cot_beta', 1)),
        'outputs': (('residual', 1),),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {

}


# 22 CasADi SX operations
@functools.lru_cache(maxsize=None)
def crease_curvature_torsion() -> ca.Function:
    """κ = sqrt(κg² + κn²), κ' and the torsion τ = (κg κn' − κn κg')/κ² − t κn tied to the generator field of the left flank, κg varying (eq:alpha, eq:beta)."""
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    geodesic_curvature_derivative = ca.SX.sym("geodesic_curvature_derivative")
    normal_curvature = ca.SX.sym("normal_curvature")
    normal_curvature_derivative = ca.SX.sym("normal_curvature_derivative")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    w0 = geodesic_curvature**2 + normal_curvature**2
    w1 = ca.sqrt(w0)
    curvature = ca.SX(w1)
    curvature_derivative = ca.SX((geodesic_curvature*geodesic_curvature_derivative + normal_curvature*normal_curvature_derivative)/w1)
    torsion = ca.SX(-generator_cot_beta*normal_curvature + (geodesic_curvature*normal_curvature_derivative - geodesic_curvature_derivative*normal_curvature)/w0)
    return ca.Function(
        "crease_curvature_torsion",
        [geodesic_curvature, geodesic_curvature_derivative, normal_curvature,
         normal_curvature_derivative, generator_cot_beta],
        [curvature, curvature_derivative, torsion],
        ["geodesic_curvature", "geodesic_curvature_derivative", "normal_curvature",
         "normal_curvature_derivative", "generator_cot_beta"],
        ["curvature", "curvature_derivative", "torsion"],
    )


# 17 CasADi SX operations
@functools.lru_cache(maxsize=None)
def generator_field_residual() -> ca.Function:
    """t κn − ((κg κn' − κn κg')/κ² − τ): zero on the left flank's generator field; at τ = 0 the symmetric mode's planarity condition (eq:beta, κg varying)."""
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    geodesic_curvature_derivative = ca.SX.sym("geodesic_curvature_derivative")
    normal_curvature = ca.SX.sym("normal_curvature")
    normal_curvature_derivative = ca.SX.sym("normal_curvature_derivative")
    torsion = ca.SX.sym("torsion")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    residual = ca.SX(generator_cot_beta*normal_curvature + torsion - (geodesic_curvature*normal_curvature_derivative - geodesic_curvature_derivative*normal_curvature)/(geodesic_curvature**2 + normal_curvature**2))
    return ca.Function(
        "generator_field_residual",
        [geodesic_curvature, geodesic_curvature_derivative, normal_curvature,
         normal_curvature_derivative, torsion, generator_cot_beta],
        [residual],
        ["geodesic_curvature", "geodesic_curvature_derivative", "normal_curvature",
         "normal_curvature_derivative", "torsion", "generator_cot_beta"],
        ["residual"],
    )
