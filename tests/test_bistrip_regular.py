"""The regular bistrip formulation (fold angle, global moment) against the Appendix-B form where α ∈ (0, π).

Both are SymPy derivations (derivations/bistrip_regular.py, derivations/bistrip.py); they are compared
at seeded random rational points in 50-digit arithmetic: mirror and non-mirror pairs, unequal
stiffnesses, rest curvatures, a crease spring, varying geodesic curvatures. The generated code is
checked to stay finite and continuous through the flat crossing θ = −π of the mirror pair, where the
Appendix-B form divides by sin α = 0.
"""
from __future__ import annotations

import random
from functools import cache

import mpmath
import numpy as np
import pytest
import sympy as sp

from symfold.derivations import bistrip as b
from symfold.derivations import bistrip_regular as r
from symfold.generated import bistrip_regular as generated
from symfold.numerics.strategy import Collocation, SolverOptions

DIGITS = 50
AGREEMENT = mpmath.mpf(10) ** -35


def _lambdify(symbols, expr):
    return sp.lambdify(symbols, expr, modules="mpmath", cse=True)


@cache
def _appendix_functions():
    """The Appendix-B right-hand side and moments in α symbols, and α_i', α_i'' from the constraint."""
    symbols = [b.curvature, b.curvature_prime, b.torsion, b.m12, b.m22, b.N1, b.N2, b.N3, *b.PARAMETERS,
               *b.GEODESIC, b.alpha1, b.alpha2, b.alpha1p, b.alpha2p]
    derivatives = b.constraint_derivatives()
    kpp = b.curvature_pp
    moment = b.global_moment_components()
    # dM/ds along the Appendix-B flow: chain rule through kappa, alpha_i, m_i2
    chain = {b.curvature: b.curvature_prime, b.alpha1: b.alpha1p, b.alpha2: b.alpha2p,
             b.m12: b.m12_p, b.m22: b.m22_p}
    moment_rate = [sum(sp.diff(moment[j], q) * v for q, v in chain.items()) for j in (0, 1)]
    rates = [b.m12_p, b.m22_p]
    return {"symbols": symbols,
            "rhs": _lambdify(symbols, b.right_hand_side_in_alpha()),
            "moment": _lambdify(symbols, moment),
            "alpha_p": _lambdify([b.curvature, b.curvature_prime, *b.GEODESIC, b.alpha1, b.alpha2],
                                 [derivatives[b.alpha1p], derivatives[b.alpha2p]]),
            "alpha_pp": _lambdify(symbols + [kpp], [derivatives[b.alpha1pp], derivatives[b.alpha2pp]]),
            "moment_rate": _lambdify(symbols + rates, moment_rate)}


@cache
def _regular_functions():
    symbols = [*r.STATE, *r.PARAMETERS, *r.GEODESIC]
    k = r.kinematics()
    return {"rhs": _lambdify(symbols, r.right_hand_side()),
            "kinematics": _lambdify(symbols, [k["curvature"], k["curvature_derivative"], *k["alpha"],
                                              *k["alpha_derivative"], k["tangential_moment"]]),
            "multipliers": _lambdify(symbols, list(r.multipliers_of_state()))}


def _rational(rng, low, high):
    return mpmath.mpf(sp.Rational(rng.randint(0, 10 ** 6), 10 ** 6) * (high - low) + low)


def _point(rng, mirror):
    """A seeded rational point of the Appendix-B domain (κ > |κgi|), unequal stiffnesses, rest curvatures."""
    q = lambda low, high: _rational(rng, low, high)  # noqa: E731
    g1 = q(0.2, 0.9)
    g = [g1, -g1 if mirror else q(-0.9, -0.2)]
    gp = [q(-0.2, 0.2)] * 2 if mirror else [q(-0.2, 0.2), q(-0.2, 0.2)]
    gpp = [q(-0.1, 0.1)] * 2 if mirror else [q(-0.1, 0.1), q(-0.1, 0.1)]
    if mirror:
        gp[1], gpp[1] = -gp[0], -gpp[0]
    kappa = max(abs(g[0]), abs(g[1])) + q(0.05, 1.0)
    state = [kappa, q(-0.5, 0.5), q(-0.5, 0.5), q(-1, 1), q(-1, 1), q(-0.3, 0.3), q(-0.3, 0.3), q(-0.3, 0.3)]
    parameters = [q(0.5, 2.0), q(0.5, 2.0), q(0.5, 2.0), q(0.5, 2.0), q(0.0, 1.0), q(-1.0, 1.0),
                  q(-0.3, 0.3), q(-0.3, 0.3)]
    geodesic = [g[0], g[1], gp[0], gp[1], gpp[0], gpp[1]]
    return state, parameters, geodesic


def _compare(point):
    """(regular, Appendix-B) pairs of every quantity both forms define at one point."""
    A, R = _appendix_functions(), _regular_functions()
    state, parameters, geodesic = point
    kappa, kappa_p = state[0], state[1]
    alpha = [mpmath.acos(geodesic[i] / kappa) for i in (0, 1)]
    alpha_p = A["alpha_p"](kappa, kappa_p, *geodesic, *alpha)
    args = [*state, *parameters, *geodesic, *alpha, *alpha_p]
    old = [mpmath.mpf(v) for v in A["rhs"](*args)]
    M = A["moment"](*args)
    regular_state = [alpha[0] - alpha[1], alpha_p[0] - alpha_p[1], state[2], M[0], M[1], *state[5:]]
    new = [mpmath.mpf(v) for v in R["rhs"](*regular_state, *parameters, *geodesic)]
    alpha_pp = A["alpha_pp"](*args, old[1])
    moment_rate = A["moment_rate"](*args, old[3], old[4])
    kin = R["kinematics"](*regular_state, *parameters, *geodesic)
    mult = R["multipliers"](*regular_state, *parameters, *geodesic)
    return [(new[0], regular_state[1]), (new[1], alpha_pp[0] - alpha_pp[1]), (new[2], old[2]),
            (new[3], moment_rate[0]), (new[4], moment_rate[1]), *zip(new[5:], old[5:]),
            (kin[0], kappa), (kin[1], kappa_p), (kin[2], alpha[0]), (kin[3], alpha[1]),
            (kin[4], alpha_p[0]), (kin[5], alpha_p[1]), (kin[6], M[2]), (mult[0], state[3]), (mult[1], state[4])]


@pytest.mark.parametrize("mirror", [False, True], ids=["non-mirror", "mirror"])
def test_regular_form_equals_appendix_b_where_alpha_in_zero_pi(mirror):
    rng = random.Random(3501 + mirror)
    with mpmath.workdps(DIGITS):
        for _ in range(4):
            for new, old in _compare(_point(rng, mirror)):
                assert abs(new - old) <= AGREEMENT * (1 + abs(old)), (new, old)


def test_torsion_equations_have_determinant_two_gj1_gj2():
    _, _, determinant = r.highest_derivatives()
    assert sp.expand(determinant + 2 * r.GJ1 * r.GJ2) == 0  # order (θ'', τ'); +2 GJ1 GJ2 in (τ', θ'')
    assert r.multipliers()[2].equals(-sp.sin(r.alpha1 - r.alpha2))


def test_normal_curvatures_are_the_constraint_solution():
    """κ cos αi = κgi, κ sin αi = κni, α1 − α2 = θ at seeded points, both normal curvature signs."""
    n1, n2 = r.normal_curvatures()
    f = sp.lambdify([r.fold_angle, r.kg1, r.kg2], [n1, n2])
    rng = np.random.default_rng(35)
    signs = set()
    for _ in range(50):
        theta, g1, g2 = rng.uniform(-3.1, -0.05), rng.uniform(0.1, 1), rng.uniform(-1, -0.1)
        k1, k2 = f(theta, g1, g2)
        assert np.hypot(g1, k1) == pytest.approx(np.hypot(g2, k2), rel=1e-12)
        difference = np.angle(complex(g1, k1)) - np.angle(complex(g2, k2))
        assert np.angle(np.exp(1j * (difference - theta))) == pytest.approx(0, abs=1e-12)
        signs.add((np.sign(k1), np.sign(k2)))
    assert len(signs) >= 2  # the strips bend either way: normal curvature of both signs


def _generated(y, parameters, geodesic):
    rhs = np.array(generated.bistrip_regular_rhs()(y, parameters, geodesic)).ravel()
    out = generated.bistrip_regular_kinematics()(y, parameters, geodesic)
    return rhs, [np.array(o).ravel() for o in out]


def test_right_hand_side_is_finite_through_the_flat_crossing():
    """Mirror pair: θ = −π is the flat state (κn = 0, κ = κg); the right-hand side is smooth there."""
    parameters = np.array([1.3, 0.8, 1.1, 0.7, 0.6, -1.2, 0.05, -0.02])
    geodesic = np.array([0.3, -0.3, 0.0, 0.0, 0.0, 0.0])
    values = []
    steps = [-1e-3, -1e-6, 0.0, 1e-6, 1e-3]
    for h in steps:
        y = np.array([-np.pi + h, 0.07, 0.02, 0.04, -0.03, -0.05, 0.01, 0.02])
        rhs, (curvatures, alpha, _, _, multipliers) = _generated(y, parameters, geodesic)
        assert np.all(np.isfinite(rhs)), h
        values.append(rhs)
        if h == 0.0:
            assert curvatures[0] == pytest.approx(0.3, abs=1e-14)  # κ = κg
            assert curvatures[2:] == pytest.approx([0, 0], abs=1e-14)  # both strips flat
            # M1 ≠ 0 at the flat crossing: the multipliers m12 + m22 = −M1 / sin α1 are unbounded there
            assert not np.all(np.isfinite(multipliers)) or np.max(np.abs(multipliers)) > 1e10
        else:
            assert np.all(np.isfinite(multipliers))
    values = np.array(values)
    # Lipschitz through the crossing: the change over 1e-6 is 1e-3 times the change over 1e-3 (to a slack of 10)
    assert np.max(np.abs(values[3] - values[1])) <= 10 * 1e-3 * np.max(np.abs(values[4] - values[0])) + 1e-9
    # and the normal curvatures change sign across it
    below = _generated(np.array([-np.pi - 1e-3, 0.07, 0.02, 0.04, -0.03, -0.05, 0.01, 0.02]), parameters,
                       geodesic)[1][0][2:]
    above = _generated(np.array([-np.pi + 1e-3, 0.07, 0.02, 0.04, -0.03, -0.05, 0.01, 0.02]), parameters,
                       geodesic)[1][0][2:]
    assert np.all(np.sign(below) == -np.sign(above))


def test_right_hand_side_is_finite_where_one_strip_is_flat():
    """Non-mirror pair: κn1 = 0 at cos θ = κg2/κg1 (|κg2| < |κg1|), where α1 = 0 and Appendix B divides by zero."""
    parameters = np.array([1.0, 1.0, 1.0, 1.0, 1.0, -np.pi / 2, 0.0, 0.0])
    geodesic = np.array([0.3, -0.27, 0.0, 0.0, 0.0, 0.0])
    theta = -np.arccos(-0.27 / 0.3)
    for h in (-1e-4, 0.0, 1e-4):
        y = np.array([theta + h, 0.1, -0.05, 0.02, 0.01, -0.1, 0.0, 0.01])
        rhs, (curvatures, *_rest) = _generated(y, parameters, geodesic)
        assert np.all(np.isfinite(rhs))
        if h == 0.0:
            assert curvatures[2] == pytest.approx(0, abs=1e-14) and curvatures[0] == pytest.approx(0.3)


# ---- the solver's Fig. 6 solutions in regular coordinates ------------------------------------
@pytest.fixture(scope="module")
def fig6_solutions():
    from symfold import bistrip

    out = {}
    for number in (1, 2, 6):
        preset = bistrip.MODES[number]
        out[number] = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                            initial_guess=preset.guess,
                                            collocation=Collocation(intervals=preset.nodes, degree=preset.degree,
                                                                    grading=preset.grading))
    return out


@pytest.mark.parametrize("number", [1, 2, 6])
def test_fig6_solutions_solve_the_regular_system(fig6_solutions, number):
    """Mapped to y = (θ, θ′, τ, M1, M2, N), each preset's solution satisfies y′ = f(y) of the regular form
    (pointwise: the map's derivative along the Appendix-B flow; and the dense output's derivative, to the
    mesh's accuracy), maps back to itself, and has M1(0) = M2(0) = 0 as plain state entries."""
    from symfold.bistrip import model, regular

    result = fig6_solutions[number]
    parameters = result.parameters
    L = result.s[-1]
    stations = np.linspace(0.05 * L, 0.95 * L, 37)
    X = result.states_at(stations)
    y = regular.regular_state(X, parameters)
    rhs = regular.regular_rhs(y, parameters)
    scale = np.max(np.abs(rhs), axis=1, keepdims=True) + 1e-3
    flow, eps = model.rhs(X, parameters), 1e-5
    forward, backward = (regular.regular_state(X + sign * eps * flow, parameters) for sign in (1, -1))
    chain = (forward - backward) / (2 * eps)
    assert np.max(np.abs(chain - rhs) / scale) < 1e-8  # central differences: eps² ~ 1e-10
    h = 3e-4 * L
    central = (regular.regular_state(result.states_at(stations + h), parameters)
               - regular.regular_state(result.states_at(stations - h), parameters)) / (2 * h)
    assert np.max(np.abs(central - rhs) / scale) < 1e-4  # the collocation polynomial's derivative error
    x, kinematics = regular.appendix_state(y, parameters)
    assert not kinematics.multipliers_blow_up
    assert np.max(np.abs(x - result.states_at(stations))) < 1e-9
    start = regular.regular_state(result.states()[:, :1], parameters)
    assert np.max(np.abs(start[regular.MOMENT])) < 1e-9
    assert np.all(kinematics.normal_curvature > 0)  # Appendix B's α ∈ (0, π): κn > 0 on both strips


def test_multipliers_are_flagged_at_the_flat_crossing():
    """Mirror pair at θ = −π with M1 ≠ 0: the multipliers blow up and are reported as such, not as numbers."""
    from symfold.bistrip import regular
    from symfold.bistrip.model import BistripParameters

    parameters = BistripParameters()
    y = np.array([[-np.pi + 0.3, -np.pi, -np.pi - 0.3], [0.05] * 3, [0.01] * 3, [0.04] * 3, [-0.02] * 3,
                  [-0.05] * 3, [0.0] * 3, [0.01] * 3])
    kinematics = regular.kinematics(y, parameters)
    assert kinematics.multipliers_blow_up and kinematics.blow_up_stations == (1,)
    assert np.all(np.isnan(kinematics.multipliers[1])) and np.all(np.isfinite(kinematics.multipliers[[0, 2]]))
    assert np.all(np.isfinite(regular.regular_rhs(y, parameters)))


@pytest.mark.parametrize("number", [1, 2, 6])
def test_regular_collocation_reproduces_fig6(fig6_solutions, number):
    """Newton on the regular collocation system (paper's ends), from the preset's solution perturbed by 1e-4,
    converges to a solution within the two discretisations' error bars of the Appendix-B one (κ, τ at the
    mesh points, against 2 field_error + 1e-9)."""
    from symfold import bistrip
    from symfold.bistrip import regular, regular_collocation
    from symfold.bistrip.problem import BistripProblem

    preset, result = bistrip.MODES[number], fig6_solutions[number]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    w = regular_collocation.vector_from_solution(result, preset.nodes, preset.degree, grading=preset.grading)
    start = w + 1e-4 * np.random.default_rng(number).normal(size=w.size)
    w_new, norm, iterations, converged = regular_collocation.newton(start, problem.parameter_vector(), preset.nodes,
                                                                    preset.degree, grading=preset.grading)
    assert converged and norm <= 1e-10 and iterations <= 6
    solution = regular_collocation.solution(w_new, problem.parameter_vector(), problem, preset.nodes, preset.degree,
                                            "legendre", preset.grading, converged, norm, iterations, 1.0)
    x, kinematics = regular.appendix_state(solution.states, problem.parameters)
    bound = 2 * result.field_error + 1e-9
    assert np.max(np.abs(x[0] - result.curvature)) < bound
    assert np.max(np.abs(x[2] - result.torsion)) < bound
    assert np.max(np.abs(solution.states[regular.MOMENT, 0])) < 1e-10  # M1(0) = M2(0) = 0
    assert not kinematics.multipliers_blow_up


def test_a_load_beyond_the_flattening_bound_is_reached_through_the_flat_crossing():
    """Load 3 of the random set (tests/test_bistrip_path.py's seed 11, τa = −τb): the Appendix-B continuation
    from mode 2 stops at the bound κ = |κg| + margin at load fraction 0.49. In regular coordinates the same
    straight load line from mode 2 reaches it: θ passes −π (the flat crossing of the mirror pair), both
    strips' κn change sign, and the solution persists on twice the intervals (κ, τ at the common mesh points)."""
    from symfold import bistrip
    from symfold.bistrip import regular, regular_collocation
    from symfold.bistrip.problem import BistripProblem

    preset = bistrip.MODES[2]
    start = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                  initial_guess=preset.guess,
                                  collocation=Collocation(intervals=preset.nodes, degree=preset.degree,
                                                          grading=preset.grading))
    rng = np.random.default_rng(11)
    loads = np.column_stack([rng.uniform(-0.25, 0.25, 40), rng.uniform(-0.075, 0.075, 40),
                             rng.uniform(-0.075, 0.075, 40)])
    problem = BistripProblem.build(tuple(loads[3]), "opposite", preset.parameters)
    fields = {}
    for nodes in (24, 48):
        w0 = regular_collocation.vector_from_solution(start, nodes, 5, grading=0.5)
        solution, _ = regular_collocation.continue_load(problem, w0, preset.applied_force, nodes, 5, grading=0.5,
                                                        min_step=2e-3)
        assert solution.converged and solution.residual < 1e-10
        x, kinematics = regular.appendix_state(solution.states, problem.parameters)
        theta = solution.states[regular.FOLD_ANGLE]
        assert theta.min() < -np.pi < theta.max()
        assert np.all(kinematics.normal_curvature.min(axis=0) < -0.1)
        assert np.all(kinematics.normal_curvature.max(axis=0) > 0.1)
        fields[nodes] = x
    assert np.max(np.abs(fields[24][[0, 2]] - fields[48][[0, 2], ::2])) < 1e-9


# ---- the solver in the regular state ------------------------------------------------------------------
@pytest.mark.parametrize("number", [1, 2, 3, 4, 5, 6])
def test_the_regular_solver_reproduces_fig6_against_appendix_b(number):
    """Each preset solved in the regular state (the solver's default) and, as the cross-check, in Appendix B's
    state on the same mesh from the same guess: the same solution, κ, τ and m12, m22 at the mesh points within
    the two discretisations' error bars (2 field_error + 1e-9; measured differences 1e-14 to 1.1e-8)."""
    from symfold import bistrip
    from symfold.bistrip.problem import BistripProblem
    from symfold.bistrip.transcription import solve_options, solve_problem

    preset = bistrip.MODES[number]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    options = solve_options(preset.nodes, preset.degree, grading=preset.grading)
    regular = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                    initial_guess=preset.guess,
                                    collocation=Collocation(intervals=preset.nodes, degree=preset.degree,
                                                            grading=preset.grading),
                                    build_strips=False)
    appendix = solve_problem(problem, initial_guess=preset.guess, build_strips=False, state="appendix", **options)
    assert regular.solver.extra["state"] == "regular" and appendix.solver.extra["state"] == "appendix"
    assert regular.report["accuracy"]["met"]
    bound = 2 * regular.field_error + 1e-9
    for name in ("curvature", "torsion", "m12", "m22"):
        assert np.max(np.abs(getattr(regular, name) - getattr(appendix, name))) < 10 * bound, name
    assert np.max(np.abs(regular.curvature - appendix.curvature)) < bound
    assert np.all(np.sin(regular.alpha) > 0) and not regular.report["multipliers_blow_up"]
    assert regular.report["flat_crossings"] == []


def _flat_crossing_solution(nodes):
    """Load 2 of the seeded random set (N0 = (0.0507, -0.0231, 0.0662), τa = τb), which Appendix B's state does not
    reach (its walk stops at κ = |κg| + margin): solved directly in the regular state."""
    import sys
    from pathlib import Path

    from symfold import bistrip

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    from bench_bistrip_path import random_loads

    force, ends = random_loads(40)[2]
    return bistrip.solve_bistrip(force, ends, collocation=Collocation(intervals=nodes, grading=0.5),
                                 solver=SolverOptions(estimate_error=False), build_strips=False,
                                 continuation="never")


def test_a_solution_through_the_flat_crossing_satisfies_the_balance_laws():
    """Load 2 of the random set: θ passes −π twice (both strips' κn change sign), the solution persists on twice
    the intervals (κ, τ at the common mesh points within 1e-8), the multipliers are flagged as blowing up at the
    two crossings (M1 ≠ 0 there), and the rods' balance laws hold from the state alone (written in numpy, the
    derivatives of the dense output by finite differences): N′ + Ω×N = 0, M′ + Ω×M + D3×N = 0 with
    M = (M1, M2, Σ GJi (τ + αi′)), κ, κni and αi′ from the derived kinematics of y, αi = atan2(κni, κgi),
    and the crease projection with its spring away from the crossings (where the multipliers are finite)."""
    from symfold.bistrip import regular

    result, finer = _flat_crossing_solution(24), _flat_crossing_solution(48)
    assert np.max(np.abs(result.curvature - finer.curvature[::2])) < 1e-8
    assert np.max(np.abs(result.torsion - finer.torsion[::2])) < 1e-8
    crossings = result.report["flat_crossings"]
    assert len(crossings) == 2 and all(c["multipliers_blow_up"] and abs(c["M1"]) > 1e-4 for c in crossings)
    assert result.report["multipliers_blow_up"] and result.report["normal_curvature_changes_sign"] == [True, True]
    from symfold.bistrip.summary import regular_lines

    text = regular_lines(result.report)
    assert sum("blow up" in line for line in text) == 2 and "strips 1 and 2" in text[0]
    P, dense = result.parameters, result.regular_interpolant
    h = 1e-5 * P.length

    def fields(stations):
        """y, κ, αi = atan2(κni, κgi) and αi′ (the derived kinematics of y) at ``stations``."""
        y = dense(stations)
        m = y.shape[1]
        curvatures, _, alpha_p, _, _ = (np.array(v) for v in generated.bistrip_regular_kinematics().map(m)(
            y, np.tile(P.vector[:, None], m), np.tile(P.geodesic[:, None], m)))
        alpha = np.arctan2(curvatures[2:], np.array(P.geodesic_curvatures)[:, None])
        return y, curvatures[0], alpha, alpha_p

    def derivative(f, stations):
        return (-f(stations + 2 * h) + 8 * f(stations + h) - 8 * f(stations - h) + f(stations - 2 * h)) / (12 * h)

    def moment(stations):  # M = (M1, M2, M3), M3 = Σ GJi (τ + αi′) (eq:globalmoment)
        y, _, _, alpha_p = fields(stations)
        return np.vstack([y[3], y[4], sum(GJ * (y[2] + alpha_p[i]) for i, GJ in enumerate(P.torsional_stiffness))])

    def twist_difference(stations):  # GJ1 (τ + α1′) − GJ2 (τ + α2′)
        y, _, _, alpha_p = fields(stations)
        return P.torsional_stiffness[0] * (y[2] + alpha_p[0]) - P.torsional_stiffness[1] * (y[2] + alpha_p[1])

    s = dense.mesh.collocation_stations.ravel() * P.length
    s = s[(s > 3 * h) & (s < P.length - 3 * h)]
    y, kappa, alpha, _ = fields(s)
    tau, N, M = y[2], y[5:8], moment(s)
    omega = np.vstack([np.zeros_like(kappa), kappa, tau])
    force_balance = derivative(lambda v: dense(v)[5:8], s) + np.cross(omega.T, N.T).T
    moment_balance = derivative(moment, s) + np.cross(omega.T, M.T).T + np.vstack([-N[1], N[0], 0 * N[0]])
    assert np.max(np.abs(force_balance)) < 1e-9
    assert np.max(np.abs(moment_balance)) < 1e-6
    # the crease projection (eq:creasemomentprojection) where the multipliers are finite (|sin θ| > 0.2); the
    # spring acts on the continuous fold angle θ = α1 − α2 (the state), not on atan2's angles mod 2π
    x, _ = regular.appendix_state(y, P)
    away = np.abs(np.sin(y[0])) > 0.2
    differences = [EI * (kappa * np.sin(a) - rest) * np.cos(a) - m2 * np.sin(a) for EI, rest, m2, a in
                   zip(P.bending_stiffness, P.rest_curvatures, (x[3], x[4]), alpha)]
    crease = (derivative(twist_difference, s) - kappa * (differences[0] - differences[1])
              - 2 * P.crease_stiffness * (y[0] - P.crease_rest_angle))
    assert away.sum() > s.size // 2 and np.max(np.abs(crease[away])) < 1e-6
    # the check can fail: the crease spring with the paper's printed sign (+2K) leaves a residual of order K
    wrong = crease + 4 * P.crease_stiffness * (y[0] - P.crease_rest_angle)
    assert np.max(np.abs(wrong[away])) > 1e-2


@pytest.mark.parametrize("mirror", [False, True], ids=["non-mirror", "mirror"])
def test_regular_energy_density_equals_appendix_b_where_alpha_in_zero_pi(mirror):
    """W(θ, θ′, τ) (derivations/bistrip_energy.regular_energy_density, the stability check's energy) against
    W(κ, κ′, τ) at the same seeded rational points, θ = α1 − α2, θ′ = α1′ − α2′ from Appendix B's constraint."""
    from symfold.derivations import bistrip_energy as e

    A = _appendix_functions()
    old_energy = _lambdify([*b.STATE, *b.PARAMETERS, *b.GEODESIC], e.energy_density())
    new_energy = _lambdify([*r.STATE, *r.PARAMETERS, *r.GEODESIC], e.regular_energy_density())
    rng = random.Random(3511 + mirror)
    with mpmath.workdps(DIGITS):
        for _ in range(4):
            state, parameters, geodesic = _point(rng, mirror)
            alpha = [mpmath.acos(geodesic[i] / state[0]) for i in (0, 1)]
            alpha_p = A["alpha_p"](state[0], state[1], *geodesic, *alpha)
            regular_state = [alpha[0] - alpha[1], alpha_p[0] - alpha_p[1], state[2], 0, 0, *state[5:]]
            old = old_energy(*state, *parameters, *geodesic)
            new = new_energy(*regular_state, *parameters, *geodesic)
            assert abs(new - old) <= AGREEMENT * (1 + abs(old)), (new, old)


def test_regular_energy_density_is_smooth_through_the_flat_crossing():
    """The generated W(θ, θ′, τ) of the mirror pair is finite at θ = −π and its second difference there is
    O(h²)-small (no kink); κn1 changes sign across it, so the bending term is EI (κn1 − ω10)²/2 with its sign."""
    from symfold.generated import bistrip_energy as generated_energy

    density = generated_energy.bistrip_regular_energy_density()
    params = np.array([1.3, 0.8, 1.1, 0.9, 0.4, -1.2, 0.15, -0.05])
    geodesic = np.array([0.3, -0.3, 0.02, -0.02, 0.0, 0.0])
    values = []
    for h in (-1e-3, 0.0, 1e-3):
        y = np.array([-np.pi + h, 0.07, 0.11, 0, 0, 0, 0, 0])
        values.append(float(density(y, params, geodesic)))
    assert np.all(np.isfinite(values))
    assert abs(values[0] - 2 * values[1] + values[2]) < 1e-5 * (1 + abs(values[1]))
    # the rest curvatures of opposite sign make the energy distinguish κn1 > 0 from κn1 < 0
    assert values[0] != pytest.approx(values[2], rel=1e-6)


@pytest.mark.parametrize("geodesic_curvatures", [(0.3, -0.27), (0.3, -0.3), (0.2, 0.1)])
def test_the_crease_fields_alone_equal_the_whole_kinematics_to_the_last_digit(geodesic_curvatures):
    """``regular.curvature`` (κ pruned from the generated kinematics) equals the kinematics' κ bit for bit at random
    fold angles, the flat crossing and near the fold's closing included, mirror and non-mirror pairs; and a dense
    output's ``curvature_and_torsion`` (θ and τ of the regular state alone) equals rows κ, τ of its whole state."""
    from symfold.bistrip import regular
    from symfold.bistrip.assemble import CollocationPolynomial
    from symfold.bistrip.model import CURVATURE, TORSION, BistripParameters
    from symfold.numerics.collocation import Mesh

    parameters = BistripParameters(geodesic_curvatures=geodesic_curvatures)
    rng = np.random.default_rng(7)
    y = rng.normal(size=(8, 2000))
    y[regular.FOLD_ANGLE] = rng.uniform(-2 * np.pi, 0.0, y.shape[1])
    y[regular.FOLD_ANGLE, :6] = [-np.pi, -np.pi / 2, -1e-9, -2 * np.pi + 1e-9, -np.pi + 1e-12, 0.0]
    whole = regular.kinematics(y, parameters).curvature
    assert np.array_equal(regular.curvature(y[regular.FOLD_ANGLE], parameters), whole, equal_nan=True)
    assert np.all(np.isfinite(whole[:5])) and not np.isfinite(whole[5])  # θ = 0: the fold closed, κ unbounded

    mesh = Mesh(intervals=6, degree=5, grading=0.5)
    Xn, Xc = y[:, :7].copy(), y[:, 7:37].copy()
    Xn[regular.FOLD_ANGLE], Xc[regular.FOLD_ANGLE] = np.linspace(-2.0, -4.0, 7), rng.uniform(-4.0, -2.0, 30)
    dense = regular.AppendixInterpolant(CollocationPolynomial(mesh, Xn, Xc, parameters.length), parameters)
    stations = np.sort(rng.uniform(0.0, parameters.length, 500))
    assert np.array_equal(dense.curvature_and_torsion(stations), dense(stations)[[CURVATURE, TORSION]])


def test_the_flat_crossings_bisected_together_are_those_bisected_one_by_one():
    """flat_crossings bisects every bracket at once: the stations, θ and M1 there are those of bisecting each
    bracket alone, to the last digit (load 2 of the random set: two crossings)."""
    from symfold.bistrip import regular

    result = _flat_crossing_solution(24)
    dense, s = result.regular_interpolant, result.s
    fine = np.append((s[:-1, None] + np.diff(s)[:, None] * np.arange(8)[None, :] / 8).ravel(), s[-1])
    sine = np.sin(dense(fine)[regular.FOLD_ANGLE])
    alone = []
    for i in np.flatnonzero(np.sign(sine[:-1]) * np.sign(sine[1:]) < 0):
        low, high, at_low = fine[i], fine[i + 1], sine[i]
        while high - low > 1e-13 * max(1.0, s[-1]):
            middle = 0.5 * (low + high)
            value = np.sin(dense(np.array([middle]))[regular.FOLD_ANGLE, 0])
            if np.sign(value) == np.sign(at_low):
                low, at_low = middle, value
            else:
                high = middle
        y = dense(np.array([0.5 * (low + high)]))[:, 0]
        alone.append((0.5 * (low + high), y[regular.FOLD_ANGLE], y[regular.MOMENT[0]]))
    together = regular.flat_crossings(dense, s, result.parameters)
    assert len(alone) == 2
    assert [(c["station"], c["fold_angle"], c["M1"]) for c in together] == alone
