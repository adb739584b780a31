"""Geometry of a two-strip curved-crease origami in the Frenet frame of its crease (Section 2).

Generated from derivations/geometry.py by `symfold regenerate` — do not edit.
Derivation sha256: dcfb1b5303dc09580b0fd55fea24fed61a3d35606a1ef8d2f05b8b814999cfb0 (over derivations/_base.py, derivations/geometry.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'flank_generator': {
        'inputs': (('curvature', 1), ('curvature_derivative', 1), ('torsion', 1), ('geodesic_curvature', 1), ('geodesic_curvature_derivative', 1), ('sigma', 1), ('delta', 1)),
        'outputs': (('alpha', 1), ('alpha_prime', 1), ('l1', 1), ('l2', 1), ('l3', 1), ('beta', 1), ('cot_beta', 1), ('normal_curvature', 1)),
    },
    'flank_station_geometry': {
        'inputs': (('curvature', 1), ('curvature_derivative', 1), ('curvature_second_derivative', 1), ('torsion', 1), ('torsion_derivative', 1), ('geodesic_curvature', 1), ('geodesic_curvature_derivative', 1), ('geodesic_curvature_second_derivative', 1), ('sigma', 1), ('delta', 1)),
        'outputs': (('alpha', 1), ('alpha_prime', 1), ('l1', 1), ('l2', 1), ('l3', 1), ('beta', 1), ('cot_beta', 1), ('normal_curvature', 1), ('beta_prime', 1), ('threshold_denominator', 1), ('crossing_threshold', 1)),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {

}


# 60 CasADi SX operations
@functools.lru_cache(maxsize=None)
def flank_generator() -> ca.Function:
    """α, α', generator coefficients l1 l2 l3, β, cot β, κn of a flank at one station (eq:alpha, eq:l1l2l3, eq:beta)."""
    curvature = ca.SX.sym("curvature")
    curvature_derivative = ca.SX.sym("curvature_derivative")
    torsion = ca.SX.sym("torsion")
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    geodesic_curvature_derivative = ca.SX.sym("geodesic_curvature_derivative")
    sigma = ca.SX.sym("sigma")
    delta = ca.SX.sym("delta")
    w0 = 1/curvature
    w1 = curvature**2
    w2 = geodesic_curvature**2
    w3 = (-curvature*geodesic_curvature_derivative + curvature_derivative*geodesic_curvature)/ca.sqrt(w1 - w2)
    w4 = w0*w3
    w5 = 1/w1
    w6 = -w2*w5 + 1
    w7 = sigma*w4
    w8 = 1/ca.sqrt(w1*w6 + (torsion - w7)**2)
    w9 = delta*torsion
    w10 = delta*w8
    w11 = ca.sqrt(w6)
    w12 = curvature*w11
    w13 = 1/w11
    alpha = ca.SX(ca.acos(geodesic_curvature*w0))
    alpha_prime = ca.SX(w4)
    l1 = ca.SX(-w10*w7 + w8*w9)
    l2 = ca.SX(-geodesic_curvature*sigma*w10*w11)
    l3 = ca.SX(curvature*w10*w6)
    beta = ca.SX(ca.atan2(w12, -delta*w7 + w9))
    cot_beta = ca.SX(-delta*sigma*w13*w3*w5 + w0*w13*w9)
    normal_curvature = ca.SX(sigma*w12)
    return ca.Function(
        "flank_generator",
        [curvature, curvature_derivative, torsion, geodesic_curvature,
         geodesic_curvature_derivative, sigma, delta],
        [alpha, alpha_prime, l1, l2, l3, beta, cot_beta, normal_curvature],
        ["curvature", "curvature_derivative", "torsion", "geodesic_curvature",
         "geodesic_curvature_derivative", "sigma", "delta"],
        ["alpha", "alpha_prime", "l1", "l2", "l3", "beta", "cot_beta", "normal_curvature"],
    )


# 127 CasADi SX operations
@functools.lru_cache(maxsize=None)
def flank_station_geometry() -> ca.Function:
    """flank_generator plus β', ωκg + β' and the crossing threshold ũ at one station (eq:beta, eq:threshold)."""
    curvature = ca.SX.sym("curvature")
    curvature_derivative = ca.SX.sym("curvature_derivative")
    curvature_second_derivative = ca.SX.sym("curvature_second_derivative")
    torsion = ca.SX.sym("torsion")
    torsion_derivative = ca.SX.sym("torsion_derivative")
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    geodesic_curvature_derivative = ca.SX.sym("geodesic_curvature_derivative")
    geodesic_curvature_second_derivative = ca.SX.sym("geodesic_curvature_second_derivative")
    sigma = ca.SX.sym("sigma")
    delta = ca.SX.sym("delta")
    w0 = 1/curvature
    w1 = curvature**2
    w2 = geodesic_curvature**2
    w3 = (-curvature*geodesic_curvature_derivative + curvature_derivative*geodesic_curvature)/ca.sqrt(w1 - w2)
    w4 = w0*w3
    w5 = 1/w1
    w6 = -w2*w5 + 1
    w7 = w1*w6
    w8 = 1/ca.sqrt(w7 + (-sigma*w4 + torsion)**2)
    w9 = delta*torsion
    w10 = delta*sigma
    w11 = w10*w4
    w12 = ca.sqrt(w6)
    w13 = geodesic_curvature*w10
    w14 = curvature*w12
    w15 = -w11 + w9
    w16 = 1/w12
    w17 = w10*w16
    w18 = -curvature_derivative*geodesic_curvature*w5 + geodesic_curvature_derivative*w0
    w19 = w17*w18 + w9
    w20 = geodesic_curvature*w5
    w21 = curvature**(-3)
    w22 = -curvature_derivative*w2*w21 + geodesic_curvature_derivative*w20
    w23 = 1/(w19**2 + w7)
    w24 = w14*w23*(delta*torsion_derivative + w10*w18*w22/w6**(1.5) + w17*(2*curvature_derivative**2*geodesic_curvature*w21 - 2*curvature_derivative*geodesic_curvature_derivative*w5 - curvature_second_derivative*w20 + geodesic_curvature_second_derivative*w0)) - w19*w23*(-curvature*w16*w22 + curvature_derivative*w12)
    w25 = w13 + w24
    w26 = -w25
    alpha = ca.SX(ca.acos(geodesic_curvature*w0))
    alpha_prime = ca.SX(w4)
    l1 = ca.SX(-w11*w8 + w8*w9)
    l2 = ca.SX(-w12*w13*w8)
    l3 = ca.SX(curvature*delta*w6*w8)
    beta = ca.SX(ca.atan2(w14, w15))
    cot_beta = ca.SX(w0*w16*w9 - w17*w3*w5)
    normal_curvature = ca.SX(sigma*w14)
    beta_prime = ca.SX(-w24)
    threshold_denominator = ca.SX(w26)
    crossing_threshold = ca.SX(ca.if_else((w25 < 0), w14/(w26*ca.sqrt(w15**2 + w7)), ca.inf))
    return ca.Function(
        "flank_station_geometry",
        [curvature, curvature_derivative, curvature_second_derivative, torsion,
         torsion_derivative, geodesic_curvature, geodesic_curvature_derivative,
         geodesic_curvature_second_derivative, sigma, delta],
        [alpha, alpha_prime, l1, l2, l3, beta, cot_beta, normal_curvature, beta_prime,
         threshold_denominator, crossing_threshold],
        ["curvature", "curvature_derivative", "curvature_second_derivative", "torsion",
         "torsion_derivative", "geodesic_curvature", "geodesic_curvature_derivative",
         "geodesic_curvature_second_derivative", "sigma", "delta"],
        ["alpha", "alpha_prime", "l1", "l2", "l3", "beta", "cot_beta", "normal_curvature",
         "beta_prime", "threshold_denominator", "crossing_threshold"],
    )
