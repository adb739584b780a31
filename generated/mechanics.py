"""Mechanics of the degenerate curved-crease origami: Sadowsky energy, Euler–Lagrange equations, buckling (Section 3, Appendix A).

Generated from derivations/mechanics.py by `symfold regenerate` — do not edit.
Derivation sha256: 260e8ebe01c2528bbb651effa4583b4aeb0758161727587f662de3305751ba64
"""
# fmt: off
import functools

import casadi as ca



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


@functools.lru_cache(maxsize=None)
def crease_curvature_torsion() -> ca.Function:
    """κ = sqrt(κg² + κn²) and the torsion τ = κg κn'/κ² − t κn tied to the generator field (eq:alpha, eq:beta)."""
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    normal_curvature = ca.SX.sym("normal_curvature")
    normal_curvature_derivative = ca.SX.sym("normal_curvature_derivative")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    w0 = geodesic_curvature**2
    w1 = normal_curvature**2 + w0
    curvature = ca.SX(ca.sqrt(w1))
    torsion = ca.SX((-generator_cot_beta*normal_curvature**3 - generator_cot_beta*normal_curvature*w0 + geodesic_curvature*normal_curvature_derivative)/w1)
    return ca.Function(
        "crease_curvature_torsion",
        [geodesic_curvature, normal_curvature, normal_curvature_derivative, generator_cot_beta],
        [curvature, torsion],
        ["geodesic_curvature", "normal_curvature", "normal_curvature_derivative",
         "generator_cot_beta"],
        ["curvature", "torsion"],
    )


@functools.lru_cache(maxsize=None)
def generator_field_residual() -> ca.Function:
    """t κn − (κg κn'/κ² − τ), zero on the left flank's generator field (eq:beta, regular form)."""
    geodesic_curvature = ca.SX.sym("geodesic_curvature")
    normal_curvature = ca.SX.sym("normal_curvature")
    normal_curvature_derivative = ca.SX.sym("normal_curvature_derivative")
    torsion = ca.SX.sym("torsion")
    generator_cot_beta = ca.SX.sym("generator_cot_beta")
    w0 = geodesic_curvature**2
    w1 = normal_curvature**2
    w2 = 1/(w0 + w1)
    w3 = w0*w2
    residual = ca.SX(generator_cot_beta*normal_curvature**3*w2 + generator_cot_beta*normal_curvature*w3 - geodesic_curvature*normal_curvature_derivative*w2 + torsion*(w1*w2 + w3))
    return ca.Function(
        "generator_field_residual",
        [geodesic_curvature, normal_curvature, normal_curvature_derivative, torsion,
         generator_cot_beta],
        [residual],
        ["geodesic_curvature", "normal_curvature", "normal_curvature_derivative", "torsion",
         "generator_cot_beta"],
        ["residual"],
    )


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
