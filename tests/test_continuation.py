"""The continuation machinery on problems with known answers.

* the planar Euler elastica (pinned–pinned, inextensible, energy ½∫θ'² ds, end shortening δ
  prescribed), whose load–shortening path is known in closed form through complete elliptic
  integrals: with modulus m, δ/L = 2 − 2E(m)/K(m) and P/P_E = 4K(m)²/π², P_E = π² EI/L²;
* a two-variable problem with a cubic equilibrium curve p = b³ − b, which folds twice under
  parameter control (limit points at p = ±2/(3√3), the middle branch unstable);
* a pitchfork: E = ½(1 − a) b² + b⁴/4 with a = p, whose trivial branch b = 0 loses stability at p = 1.
"""
import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from symfold.errors import SpecError
from symfold.numerics import stability
from symfold.numerics.collocation import Mesh
from symfold.numerics.continuation import Continuation, ParametricNLP, detect_special_points


def elastica_problem(intervals, degree=3, scheme="legendre"):
    """Collocation NLP of the pinned–pinned elastica of unit length and stiffness; w = (x, y, θ | curvature)."""
    mesh = Mesh(intervals, degree, scheme, length=1.0)
    n, d = intervals, degree
    nodes = ca.SX.sym("nodes", 3, n + 1)
    colloc = ca.SX.sym("colloc", 3, n * d)
    curvature = ca.SX.sym("curvature", 1, n * d)
    shortening = ca.SX.sym("shortening")
    rhs = ca.vertcat(ca.cos(colloc[2, :]), ca.sin(colloc[2, :]), curvature)
    g = ca.vertcat(mesh.defects(nodes, colloc, rhs), nodes[0, 0], nodes[1, 0], nodes[1, n],
                   nodes[0, n] - (1 - shortening))
    w = ca.vertcat(ca.vec(nodes), ca.vec(colloc), ca.vec(curvature))
    problem = ParametricNLP(w=w, parameter=shortening, energy=mesh.integral(0.5 * curvature**2), g=g,
                            lbg=np.zeros(g.shape[0]), ubg=np.zeros(g.shape[0]))

    def guess(amplitude):
        def states(s):
            angle = amplitude * np.cos(np.pi * s)
            x = s - amplitude**2 / 4 * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
            return np.vstack([x, amplitude / np.pi * np.sin(np.pi * s), angle])
        sc = mesh.collocation_stations.ravel()
        return np.concatenate([states(mesh.nodes).ravel(order="F"), states(sc).ravel(order="F"),
                               -amplitude * np.pi * np.sin(np.pi * sc)])

    return problem, guess


def elastica_load(shortening):
    """P/P_E of the first elastica mode at end shortening δ/L (closed form)."""
    m = brentq(lambda m: 2 - 2 * ellipe(m) / ellipk(m) - shortening, 1e-15, 1 - 1e-12)
    return 4 * ellipk(m) ** 2 / np.pi**2


@pytest.fixture(scope="module")
def elastica():
    problem, guess = elastica_problem(16)
    return Continuation(problem), guess


@pytest.fixture(scope="module")
def elastica_path(elastica):
    continuation, guess = elastica
    start = continuation.start(0.005, guess(0.15))
    # up to δ = 0.9 L: at δ = L the ends meet and a rigid rotation about them becomes a zero mode
    return continuation.trace(start, steps=60, parameter_step=0.02, parameter_stop=(0.0, 0.9))


def test_closed_form_small_shortening_limit():
    # independent check of the reference itself: P/P_E = 1 + δ/(2L) + O(δ²)
    assert elastica_load(1e-4) == pytest.approx(1 + 0.5e-4, abs=1e-8)


def test_elastica_path_matches_closed_form(elastica_path):
    path = elastica_path
    assert path.stop_reason == "parameter_bound"
    assert path.parameter[-1] == pytest.approx(0.9, abs=1e-12)
    reference = np.array([elastica_load(d) for d in path.parameter])
    # 16 intervals of degree 3: the mesh study below gives an error of about 1e-8 at δ = 0.5
    assert np.max(np.abs(path.load / np.pi**2 - reference)) < 1e-6
    assert np.all(path.stable)
    assert not path.special_points
    # warm-started IPOPT did the stable steps in a few iterations each
    steps = [p for p in path.points[1:] if p.corrector == "ipopt"]
    assert len(steps) >= 0.9 * (len(path.points) - 1)
    assert np.mean([p.iterations for p in steps]) <= 4


def test_load_is_the_energy_slope(elastica_path):
    # the multiplier load equals the derivative of the energy along the path: the energy gained
    # over each step equals the integral of the load (Simpson on the cubic spline through the loads)
    from scipy.interpolate import CubicSpline

    d, energy, load = elastica_path.parameter, elastica_path.energy, elastica_path.load
    spline = CubicSpline(d, load).antiderivative()
    work = spline(d[1:]) - spline(d[:-1])
    gained = np.diff(energy)
    assert np.max(np.abs(work - gained) / np.diff(d)) / np.pi**2 < 1e-5
    # and the plain finite difference agrees to its own O(Δδ²) truncation error
    slope = gained / np.diff(d)
    assert np.max(np.abs(slope - 0.5 * (load[1:] + load[:-1]))) / np.pi**2 < 1e-3


def test_slope_at_zero_shortening_is_the_euler_load(elastica):
    continuation, guess = elastica
    start = continuation.start(1e-4, guess(0.02))
    path = continuation.trace(start, steps=10, parameter_step=1e-3)
    d, energy = path.parameter, path.energy
    constant, linear, quadratic, _ = np.polyfit(d, energy, 3)[::-1]
    assert abs(constant) < 1e-9  # the straight state has no energy
    assert linear == pytest.approx(np.pi**2, rel=2e-6)
    assert quadratic == pytest.approx(np.pi**2 / 4, rel=2e-3)  # E = π²(δ + δ²/4 + ...)
    extrapolated = np.polyval(np.polyfit(d, path.load, 3), 0.0)
    assert extrapolated == pytest.approx(np.pi**2, rel=2e-6)


def test_mesh_convergence_of_the_load():
    errors = []
    for intervals in (4, 8, 16):
        problem, guess = elastica_problem(intervals, degree=2)
        point = Continuation(problem).start(0.5, guess(1.4))
        errors.append(point.load / np.pi**2 - elastica_load(0.5))
    orders = np.log2(np.abs(np.array(errors[:-1]) / np.array(errors[1:])))
    # Gauss–Legendre of degree 2 is of order 4: measured 4.00, 3.97
    assert np.all(np.abs(orders - 4.0) < 0.1), (errors, orders)


def test_unbuckled_state_is_unstable_above_the_euler_load(elastica):
    continuation, guess = elastica
    straight = guess(0.0)
    indices = []
    for ratio in (0.5, 1.5, 4.5, 9.5):
        multipliers = stability.trivial_branch_multipliers(continuation, straight, 0.0, ratio * np.pi**2)
        z = continuation.pack(straight, multipliers, 0.0)
        index = continuation.morse_index(z)
        dense = int(np.sum(np.linalg.eigvalsh(continuation.reduced_hessian(z)) < 0))
        assert index == dense
        indices.append(index)
    # the n-th Euler load is n² P_E: 0, 1, 2, 3 unstable modes
    assert indices == [0, 1, 2, 3]
    critical = stability.trivial_branch_bifurcation(continuation, straight, 0.0, 0.5 * np.pi**2, 2 * np.pi**2)
    assert critical / np.pi**2 == pytest.approx(1.0, abs=1e-4)


def test_buckled_branch_stability_agrees_with_dense_reduced_hessian(elastica_path):
    problem, _ = elastica_problem(6)
    continuation = Continuation(problem)
    _, guess = elastica_problem(6)
    point = continuation.start(0.3, guess(1.0))
    z = continuation.pack(point.w, point.multipliers, point.parameter)
    eigenvalues = np.linalg.eigvalsh(continuation.reduced_hessian(z))
    assert eigenvalues[0] > 0 and point.stable and point.morse_index == 0


def cubic_problem():
    w = ca.SX.sym("w", 2)
    p = ca.SX.sym("p")
    energy = w[1] ** 4 / 4 - w[1] ** 2 / 2 - w[0] * w[1] + w[0] ** 2 / 2
    return ParametricNLP(w=w, parameter=p, energy=energy, g=w[0] - p, lbg=np.zeros(1), ubg=np.zeros(1))


@pytest.mark.parametrize("corrector", ["ipopt", "newton"])
def test_limit_points_of_a_folding_path(corrector):
    continuation = Continuation(cubic_problem())
    start = continuation.start(-1.0, np.array([-1.0, -1.3]))
    path = continuation.trace(start, steps=300, arclength_step=0.05, corrector=corrector, parameter_stop=(-1.01, 1.0))
    assert path.stop_reason == "parameter_bound"
    # equilibria b³ − b = p; the path went round both folds to the upper branch
    b = np.array([p.w[1] for p in path.points])
    assert np.max(np.abs(b**3 - b - path.parameter)) < 1e-8
    assert b[-1] == pytest.approx(1.3247179572, abs=1e-8)
    folds = [s for s in path.special_points if s.kind == "limit_point"]
    assert len(folds) == 2
    assert folds[0].parameter == pytest.approx(2 / (3 * np.sqrt(3)), abs=1e-3)
    assert folds[1].parameter == pytest.approx(-2 / (3 * np.sqrt(3)), abs=1e-3)
    assert (folds[0].morse_index_before, folds[0].morse_index_after) == (0, 1)
    # stable exactly where the reduced Hessian 3b² − 1 is positive
    assert np.all(np.array([p.stable for p in path.points]) == (3 * b**2 - 1 > 0))
    # the load P = p − b has its own limit points at b = ∓√(2/3), P = ±(2/3)√(2/3)·2 − ...
    load_limits = [s for s in path.special_points if s.kind == "load_limit_point"]
    assert sorted(round(s.load, 3) for s in load_limits) == [-1.089, 1.089]


def test_pitchfork_is_a_bifurcation_not_a_limit_point():
    w = ca.SX.sym("w", 2)
    p = ca.SX.sym("p")
    problem = ParametricNLP(w=w, parameter=p, energy=0.5 * (1 - w[0]) * w[1] ** 2 + w[1] ** 4 / 4, g=w[0] - p,
                            lbg=np.zeros(1), ubg=np.zeros(1))
    continuation = Continuation(problem)
    start = continuation.start(0.0, np.zeros(2))
    path = continuation.trace(start, steps=40, parameter_step=0.05, corrector="newton", parameter_stop=(0.0, 2.0))
    kinds = [s.kind for s in path.special_points]
    assert kinds == ["bifurcation"]
    bifurcation = path.special_points[0]
    assert abs(bifurcation.parameter - 1.0) <= 0.05
    assert (bifurcation.morse_index_before, bifurcation.morse_index_after) == (0, 1)


def test_bad_input():
    w = ca.SX.sym("w", 2)
    p = ca.SX.sym("p")
    with pytest.raises(SpecError, match="lbg"):
        ParametricNLP(w=w, parameter=p, energy=w[0] ** 2, g=w[0] - p, lbg=np.zeros(1), ubg=np.ones(1))
    with pytest.raises(SpecError, match="ubg"):
        ParametricNLP(w=w, parameter=p, energy=w[0] ** 2, g=w[0] - p, lbg=np.zeros(1), ubg=np.zeros(2))
    continuation = Continuation(cubic_problem())
    start = continuation.start(-1.0, np.array([-1.0, -1.3]))
    with pytest.raises(SpecError, match="corrector"):
        continuation.trace(start, steps=3, arclength_step=0.1, corrector="secant")
    with pytest.raises(SpecError, match="steps"):
        continuation.trace(start, steps=0, arclength_step=0.1)


def test_result_json_round_trip(elastica_path):
    import json

    data = json.loads(elastica_path.to_json())
    assert len(data["points"]) == len(elastica_path.points)
    assert {"parameter", "load", "energy", "stable", "morse_index"} <= set(data["points"][0])
    assert data["solver"]["status"] == "parameter_bound"
    assert detect_special_points(elastica_path.points) == list(elastica_path.special_points)


def test_linearised_buckling_loads_of_the_trivial_state(elastica):
    # the eigenproblem on the trivial branch gives the Euler loads n² P_E of the same discretisation
    continuation, guess = elastica
    loads, info = stability.trivial_branch_critical_loads(continuation, guess(0.0), 0.0, count=3)
    assert np.allclose(loads / np.pi**2, [1.0, 4.0, 9.0], rtol=2e-6), loads / np.pi**2
    assert info["zero_modes"] == 0
