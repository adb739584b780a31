"""Small deformations of the degenerate origami: leading orders in the buckling amplitude (Section 3.2).

Built on ``derivations/mechanics.py`` (its f, g, first variation and regular form):

1. ``small_deformation_fg``: the leading orders of f and g for κn = A k(s), A → 0 (eq:efg_simple,
   eq:efg_simple2), beside the printed forms (``printed_small_fg``).
2. ``small_deformation_euler_lagrange``: the leading orders of the Euler–Lagrange equations (eq:EL_simple).
3. ``symmetric_reduced_equation``: the reduced symmetric-mode equation (eq:em2_simple, derived) with the
   moment arm of the end load (``chord_lever_arm``) and its right-hand side for a BVP solver.
4. ``second_order_shortening``: the small-amplitude kinematics of the crease and its end shortening to O(A²),
   for the second-variation eigenproblem of the overlaid mode.
5. ``circular_crease``: κn constant; P = lim δE/δy in closed form (eq:eP2 remark).
"""
from __future__ import annotations

import functools

import sympy as sp

from ._base import Domain, SymbolicFunction
from .mechanics import (
    arc_angle,
    arclength,
    bending_stiffness,
    curvature,
    curvature_derivative,
    curvature_of_normal_curvature,
    curvature_second_derivative,
    end_force,
    fg,
    generator_cot_beta,
    geodesic_curvature,
    load,
    normal_curvature,
    normal_curvature_positive,
    panel_width,
    regular_form,
    torsion,
    torsion_derivative,
    variation,
)

amplitude = sp.Symbol("amplitude", positive=True)


def _small_fields():
    s = arclength
    k = sp.Function("k", positive=True)(s)  # κn = A k(s)
    t = sp.Function("t", real=True)(s)  # generator field, O(1)
    return s, k, t


@functools.cache
def small_deformation_fg(mode):
    """Leading orders of f (A⁰) and g (A¹) for κn = A k(s), t = O(1), A → 0 (eq:efg_simple, eq:efg_simple2)."""
    s, k, t = _small_fields()
    kg = geodesic_curvature
    kn = amplitude * k
    kappa = sp.sqrt(kg**2 + kn**2)
    if mode == "overlaid":
        tau = kg * sp.diff(kn, s) / kappa**2 - t * kn  # regular form: t is an independent field
    else:  # symmetric: planar crease; t = κg κn'/(κ² κn) is implied by κn
        tau = sp.Integer(0)
    values = fg(mode)
    along = {sp.Symbol("curvature_third_derivative", real=True): sp.diff(kappa, s, 3),
             curvature_second_derivative: sp.diff(kappa, s, 2), curvature_derivative: sp.diff(kappa, s),
             torsion_derivative: sp.diff(tau, s), curvature: kappa, torsion: tau}
    f = values["f"].xreplace(along)
    g = values["g"].xreplace(along)
    f_lead = sp.limit(sp.simplify(f), amplitude, 0)
    g_lead = sp.limit(sp.simplify(g / amplitude), amplitude, 0)
    if mode == "symmetric":
        # write the leading order through t = k'/(κg k) (eq:beta at τ = 0, κ = κg)
        f_lead = f_lead.subs(sp.diff(k, s, 2), sp.diff(kg * t * k, s)).subs(sp.diff(k, s), kg * t * k)
    return {"f": sp.expand(sp.simplify(f_lead)), "g": sp.expand(sp.simplify(g_lead))}


def printed_small_fg(mode):
    """The printed f, g/A (eq:efg_simple overlaid, eq:efg_simple2 symmetric) in k, t, with κ = κg at A⁰."""
    s, k, t = _small_fields()
    kg, kappa, Dw = geodesic_curvature, geodesic_curvature, bending_stiffness * panel_width
    tp = sp.diff(t, s)
    if mode == "overlaid":
        f = Dw * (-4 * kg * t * (t + sp.diff(k, s) / k) * (1 + t**2) + 2 * kappa * (1 + t**2) ** 2
                  - 4 * (1 + 3 * t**2) * tp)
        g = -4 * Dw * t * (1 + t**2) * k
    else:
        f = Dw * (-8 * kg * t**2 * (1 + t**2) + 2 * kappa * (1 + t**2) ** 2 - 4 * kg * (1 + 3 * t**2) * tp)
        g = sp.Integer(0)
    return sp.expand(f), sp.expand(g)


@functools.cache
def small_deformation_euler_lagrange():
    """Leading orders of f_gc (A⁰) and g_gc (A¹) with f = F = O(1), g = A G, τ = A w, κ² = κg² + A²k² (eq:EL_simple)."""
    v = variation()
    s, kappa, tau, f, g = v["s"], v["kappa"], v["tau"], v["f"], v["g"]
    k = sp.Function("k", positive=True)(s)
    w = sp.Function("w", real=True)(s)
    G = sp.Function("G", real=True)(s)
    F = sp.Function("F", real=True)(s)
    kg = geodesic_curvature
    sub = {kappa: sp.sqrt(kg**2 + amplitude**2 * k**2), tau: amplitude * w, g: amplitude * G, f: F}
    f_gc = (-v["euler_a"]).subs(sub).doit()
    g_gc = v["euler_c"].subs(sub).doit()
    f_lead = sp.expand(sp.simplify(sp.limit(f_gc, amplitude, 0)))
    g_lead = sp.expand(sp.simplify(sp.limit(g_gc / amplitude, amplitude, 0)))
    printed_f = kg * sp.diff(F, s) + sp.diff(F, s, 3) / kg
    printed_g = -kg * sp.diff(G, s) - sp.diff(G, s, 3) / kg + F * sp.diff(w, s) + 2 * w * sp.diff(F, s)
    return {"f_gc": f_lead, "g_gc": g_lead, "printed_f_gc": sp.expand(printed_f),
            "printed_g_gc": sp.expand(printed_g), "F": F, "G": G, "w": w, "k": k}


def chord_lever_arm(s=arclength, theta=arc_angle, kg=geodesic_curvature):
    """Distance of the reference arc point r0(s) from its chord, (cos(κg s − θ/2) − cos(θ/2))/κg."""
    r0 = sp.Matrix([sp.sin(kg * s), 1 - sp.cos(kg * s)]) / kg  # r0(0) = 0, r0' = (cos κg s, sin κg s)
    end = r0.subs(s, theta / kg)
    chord = 2 * sp.sin(theta / 2) / kg
    assert sp.simplify(end.dot(end) - chord**2) == 0
    direction = end / chord
    distance = r0[0] * direction[1] - r0[1] * direction[0]  # the arc lies on the side away from its centre
    expected = (sp.cos(kg * s - theta / 2) - sp.cos(theta / 2)) / kg
    assert sp.simplify(sp.expand_trig(distance - expected)) == 0
    return expected


@functools.cache
def symmetric_reduced_equation():
    """Reduced symmetric-mode equation (eq:em2_simple, derived): κg f' + f‴/κg = 0 (eq:EL_simple, τ = g = 0)
    with f = 0 at both pinned ends (eq:eBC) gives f = P × lever arm; f is the leading order of eq:efg_simple2."""
    s = arclength
    kg, theta = geodesic_curvature, arc_angle
    F = sp.Function("F")
    solution = sp.dsolve(kg * F(s).diff(s) + F(s).diff(s, 3) / kg, F(s)).rhs
    constants = sorted(solution.free_symbols - {s, kg}, key=str)
    solved = sp.solve([solution.subs(s, 0), solution.subs(s, theta / kg)], constants[:2], dict=True)[0]
    moment = sp.simplify(solution.subs(solved))
    lever = chord_lever_arm()
    ratio = moment / lever
    scale = sp.simplify(ratio.subs(s, theta / (2 * kg)))  # value at the midpoint ...
    for point in ((sp.Rational(3, 10), sp.Rational(17, 10), sp.Rational(5, 4)), (sp.Rational(9, 10), 3, sp.Rational(2,
                                                                                                                    3))):
        values = {s: point[0], theta: point[1], kg: point[2]}
        assert abs(sp.N((ratio - scale).subs(values).subs({c: 1 for c in constants}), 30)) < 1e-25  # ... everywhere
    # the end force of a planar crease (τ = g = 0, ∂κ'ε = 0 at the end, κ = κg) carrying the moment P × lever
    v = variation()
    force = []
    for component in end_force():
        x = component.subs({v["g"]: 0, v["tau"]: 0, v["epsilon_kappa_prime"]: 0}).doit()
        x = x.subs(v["f"], load * lever.subs(arclength, v["s"])).doit().subs(v["kappa"], kg).doit()
        force.append(sp.simplify(x))
    magnitude_squared = sp.simplify(sp.trigsimp(sum(x**2 for x in force)))
    s_, k, t = _small_fields()
    Dw = bending_stiffness * panel_width
    f_lead = small_deformation_fg("symmetric")["f"]
    residual = sp.expand(f_lead / (2 * Dw * kg) - load * lever / (2 * Dw * kg))
    printed = (1 - 2 * t**2 - 3 * t**4 - 2 / kg * (1 + 3 * t**2) * sp.diff(t, s)
               - sp.Symbol("alpha_printed") * sp.cos(s * kg))
    return {"moment": moment, "lever": lever, "force": force, "force_magnitude_squared": magnitude_squared,
            "equation": residual, "printed": printed, "t": t}


@functools.cache
def second_order_shortening():
    """Small-amplitude kinematics of the crease (κg = 1): κn = A k, τ = A w, κ = sqrt(1 + A²k²).

    The frame expansion t = t0 + A ζ e3 + A² t2, n = n0 + A ζ' e3 + A² n2 (in-plane second order
    t2 = −(ζ²/2) t0 + φ2 n0, n2 = −(φ2 + ζζ') t0 − (ζ'²/2) n0) satisfies the Frenet–Serret equations and
    orthonormality to O(A²) exactly when ζ'' + ζ = w and φ2' = k²/2 + (ζ² − ζ'²)/2 (zero initial data:
    the frame at s = 0 is the reference one). The end-to-end distance then shortens by
    δy = A² [∫ ((ζ²/2) u·t0 + lever (k² + ζ² − ζ'²)/2) ds − Z²/(2 c0)], Z = ∫ ζ ds,
    u the chord direction, lever = u·t0(s) − u·t0(L) (= :func:`chord_lever_arm`), c0 = 2 sin(θ/2).
    Returns the residuals of every step (all must vanish) and the shortening density.
    """
    s, theta, A = arclength, arc_angle, amplitude
    k = sp.Function("k", real=True)(s)
    w = sp.Function("w", real=True)(s)
    zeta = sp.Function("zeta", real=True)(s)
    phi = sp.Function("phi2", real=True)(s)
    t0 = sp.Matrix([sp.cos(s), sp.sin(s), 0])
    n0 = sp.Matrix([-sp.sin(s), sp.cos(s), 0])
    e3 = sp.Matrix([0, 0, 1])
    zp = sp.diff(zeta, s)
    t = t0 + A * zeta * e3 + A**2 * (-(zeta**2) / 2 * t0 + phi * n0)
    n = n0 + A * zp * e3 + A**2 * (-(phi + zeta * zp) * t0 - zp**2 / 2 * n0)
    b = t.cross(n)
    kappa = 1 + A**2 * k**2 / 2  # sqrt(1 + A²k²) to O(A²)
    tau = A * w
    rules = {sp.diff(zeta, s, 2): w - zeta, sp.diff(phi, s): k**2 / 2 + (zeta**2 - zp**2) / 2}

    def order2(expr):
        expr = sp.expand(expr.subs(rules).doit().subs(rules))
        return sp.trigsimp(sp.expand(sp.series(expr, A, 0, 3).removeO()))

    frenet = [order2(x) for x in (sp.diff(t, s) - kappa * n)] + \
             [order2(x) for x in (sp.diff(n, s) + kappa * t - tau * b)]
    orthonormal = [order2(t.dot(t) - 1), order2(n.dot(n) - 1), order2(t.dot(n))]
    # chord: u·∫t2 by parts, ∫ φ2 u·n0 = −∫ φ2' lever (φ2(0) = 0, (u·t0)' = u·n0)
    u = sp.Matrix([sp.cos(theta / 2), sp.sin(theta / 2), 0])
    c0 = 2 * sp.sin(theta / 2)
    chord_end = sp.Matrix([sp.sin(theta), 1 - sp.cos(theta), 0])  # ∫0^θ t0 ds
    lever = sp.expand_trig(u.dot(t0) - u.dot(t0).subs(s, theta))
    by_parts = sp.simplify(sp.diff(phi * (u.dot(t0) - u.dot(t0).subs(s, theta)), s)
                           - (sp.diff(phi, s) * lever + phi * u.dot(n0)))
    density = (zeta**2 / 2) * u.dot(t0) + lever * (k**2 + zeta**2 - zp**2) / 2
    return {"frenet_residuals": frenet, "orthonormality_residuals": orthonormal,
            "chord_residual": sp.simplify(chord_end - c0 * u), "by_parts_residual": by_parts,
            "lever_residual": sp.simplify(sp.expand_trig(lever - chord_lever_arm().subs(geodesic_curvature, 1))),
            "density": density, "chord": c0, "k": k, "w": w, "zeta": zeta}


def _shortening_density_symbols():
    d = second_order_shortening()
    s = arclength
    zeta_prime = sp.Symbol("zeta_prime", real=True)
    expr = d["density"].subs(sp.diff(d["zeta"], s), zeta_prime)
    return expr.subs({d["zeta"]: sp.Symbol("zeta", real=True), d["k"]: sp.Symbol("shape", real=True)})


@functools.cache
def circular_crease():
    """κn constant, τ = t = 0: the crease stays a circle of curvature κ; P = lim δE/δy (eq:eP2 remark)."""
    kg, theta, kn = geodesic_curvature, arc_angle, normal_curvature_positive
    length = theta / kg
    kappa = curvature_of_normal_curvature(kn)

    def chord(c):
        return 2 * sp.sin(c * length / 2) / c

    energy = regular_form()["density"].subs({generator_cot_beta: 0, normal_curvature: kn}) * length
    shortening = chord(kg) - chord(kappa)
    x = sp.Symbol("x", positive=True)  # x = κn²
    ratio = (energy / shortening).subs(kn, sp.sqrt(x))
    P = sp.limit(ratio, x, 0)
    coefficient = sp.simplify(P / (sp.pi * bending_stiffness * panel_width * kg**2))
    return {"load": sp.simplify(P), "load_coefficient": coefficient}


@functools.cache
def symmetric_reduced_rhs():
    """t' of the derived reduced symmetric-mode equation with D ω = κg = 1 and P = c π (eq:em2_simple)."""
    s_, k, t = _small_fields()
    f_lead = small_deformation_fg("symmetric")["f"]
    equation = f_lead - load * chord_lever_arm()  # f = P × lever arm, f = 0 at the pinned ends
    tp = sp.Symbol("generator_cot_beta_derivative", real=True)
    equation = equation.subs(sp.diff(t, s_), tp).subs(t, generator_cot_beta)
    solved = sp.solve(equation, tp)
    assert len(solved) == 1, solved
    c = sp.Symbol("load_coefficient", real=True)
    units = {bending_stiffness: 1, panel_width: 1, geodesic_curvature: 1, load: c * sp.pi}
    return sp.simplify(solved[0].subs(units))


def functions() -> list[SymbolicFunction]:
    """The small-deformation functions emitted into generated/small_deformation.py."""
    c = sp.Symbol("load_coefficient", real=True)
    unit = {geodesic_curvature: 1}
    return [
        SymbolicFunction(
            name="circular_load_coefficient",
            inputs=(("arc_angle", arc_angle),),
            outputs=(("load_coefficient", circular_crease()["load_coefficient"]),),
            doc="c = P/(π D ω κg²) of the circular crease (κn constant) for arc angle θ (eq:eP2 remark).",
            domain=Domain(ranges={arc_angle: (0.05, 6.2)}),
        ),
        SymbolicFunction(
            name="symmetric_reduced_rhs",
            inputs=(("arclength", arclength), ("generator_cot_beta", generator_cot_beta),
                    ("load_coefficient", c), ("arc_angle", arc_angle)),
            outputs=(("generator_cot_beta_derivative", symmetric_reduced_rhs()),),
            doc="t' of the reduced symmetric-mode equation (eq:em2_simple as derived), D ω = κg = 1, P = c π.",
        ),
        SymbolicFunction(
            name="second_order_shortening_density",
            inputs=(("arclength", arclength), ("arc_angle", arc_angle), ("shape", sp.Symbol("shape", real=True)),
                    ("zeta", sp.Symbol("zeta", real=True)), ("zeta_prime", sp.Symbol("zeta_prime", real=True))),
            outputs=(("density", _shortening_density_symbols()),),
            doc="Integrand of δy/A² for κn = A k, τ = A w, ζ'' + ζ = w (κg = 1), without the −Z²/(2c0) term.",
        ),
        SymbolicFunction(
            name="chord_lever_arm",
            inputs=(("arclength", arclength), ("arc_angle", arc_angle)),
            outputs=(("lever_arm", chord_lever_arm().subs(unit)),),
            doc="Distance of the reference arc from its chord, κg = 1: the moment arm of the end load.",
        ),
    ]
