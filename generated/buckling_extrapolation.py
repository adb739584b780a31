"""The critical load from the shortening multiplier and its slope at two shortenings (Section 3.2, eq:eP1).

Generated from derivations/buckling_extrapolation.py by `symfold regenerate` — do not edit.
Derivation sha256: 4f49cc0982c1dfc493729208c65b09777726f24088a0f470512c26e23b20db69 (over derivations/_base.py, derivations/buckling_extrapolation.py, symfold/codegen.py)
"""
# fmt: off
import functools

import casadi as ca


#: Every function's inputs and outputs, in order, as (name, number of entries).
SIGNATURES = {
    'hermite_load': {
        'inputs': (('shortening', 1), ('multiplier', 1), ('multiplier_slope', 1), ('half_multiplier', 1), ('half_multiplier_slope', 1)),
        'outputs': (('load', 1), ('removed', 1), ('weights', 2)),
    },
    'shortening_correction': {
        'inputs': (('shortening', 1), ('multiplier', 1), ('multiplier_slope', 1), ('half_multiplier', 1), ('half_multiplier_slope', 1)),
        'outputs': (('correction', 1),),
    },
    'single_shortening_load': {
        'inputs': (('shortening', 1), ('multiplier', 1), ('multiplier_slope', 1), ('correction', 1)),
        'outputs': (('load', 1),),
    },
}

#: The names of the entries of each vector input and output, in order (index vectors by these).
ELEMENTS = {
    'weights': ('multiplier', 'half_multiplier'),
}


# 23 CasADi SX operations
@functools.lru_cache(maxsize=None)
def hermite_load() -> ca.Function:
    """The load P from λ and dλ/dδ at δ = h and h/2 (the cubic through them, eq:eP1), the cubic term's part and ∂P/∂λ(h), ∂P/∂λ(h/2)."""
    shortening = ca.SX.sym("shortening")
    multiplier = ca.SX.sym("multiplier")
    multiplier_slope = ca.SX.sym("multiplier_slope")
    half_multiplier = ca.SX.sym("half_multiplier")
    half_multiplier_slope = ca.SX.sym("half_multiplier_slope")
    w0 = half_multiplier_slope*shortening
    w1 = 4*half_multiplier + multiplier_slope*shortening
    load = ca.SX(5*multiplier - 2*w0 - w1)
    removed = ca.SX(4*multiplier - w0 - w1)
    weights = ca.reshape(ca.vertcat(
        5,
        -4), 2, 1)
    return ca.Function(
        "hermite_load",
        [shortening, multiplier, multiplier_slope, half_multiplier, half_multiplier_slope],
        [load, removed, weights],
        ["shortening", "multiplier", "multiplier_slope", "half_multiplier",
         "half_multiplier_slope"],
        ["load", "removed", "weights"],
    )


# 13 CasADi SX operations
@functools.lru_cache(maxsize=None)
def shortening_correction() -> ca.Function:
    """βh² + 2γh³ of the cubic through λ and dλ/dδ at δ = h and h/2 (eq:eP1): what P adds to λ(h) − hλ'(h)."""
    shortening = ca.SX.sym("shortening")
    multiplier = ca.SX.sym("multiplier")
    multiplier_slope = ca.SX.sym("multiplier_slope")
    half_multiplier = ca.SX.sym("half_multiplier")
    half_multiplier_slope = ca.SX.sym("half_multiplier_slope")
    correction = ca.SX(-4*half_multiplier - 2*half_multiplier_slope*shortening + 4*multiplier)
    return ca.Function(
        "shortening_correction",
        [shortening, multiplier, multiplier_slope, half_multiplier, half_multiplier_slope],
        [correction],
        ["shortening", "multiplier", "multiplier_slope", "half_multiplier",
         "half_multiplier_slope"],
        ["correction"],
    )


# 8 CasADi SX operations
@functools.lru_cache(maxsize=None)
def single_shortening_load() -> ca.Function:
    """The load P from λ and dλ/dδ at δ = h alone and a coarser mesh's correction βh² + 2γh³ (eq:eP1)."""
    shortening = ca.SX.sym("shortening")
    multiplier = ca.SX.sym("multiplier")
    multiplier_slope = ca.SX.sym("multiplier_slope")
    correction = ca.SX.sym("correction")
    load = ca.SX(correction + multiplier - multiplier_slope*shortening)
    return ca.Function(
        "single_shortening_load",
        [shortening, multiplier, multiplier_slope, correction],
        [load],
        ["shortening", "multiplier", "multiplier_slope", "correction"],
        ["load"],
    )
