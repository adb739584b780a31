"""The buckling solver: closed form, reduced BVP, multiplier vs energy, convergence, bad input."""
import json
import math

import casadi as ca
import numpy as np
import pytest

from symfold.errors import SolverError, SpecError
from symfold.mechanics import buckling
from symfold.mechanics.buckling_reference import solve_reduced_symmetric


def closed_form_circular(theta_deg):
    th = math.radians(theta_deg)
    return 2 * th / (math.pi * (2 * math.sin(th / 2) - th * math.cos(th / 2)))


@pytest.mark.parametrize("angle", [60.0, 180.0, 300.0])
def test_circular_mode_matches_closed_form(angle):
    r = buckling.critical_load("circular", angle, nodes=16)
    err = max(r.solver.extra["discretisation_error_estimate"], r.solver.extra["shortening_bias_estimate"])
    assert abs(r.load_coefficient - closed_form_circular(angle)) < 10 * err + 1e-8
    assert np.ptp(r.normal_curvature) < 1e-8 * np.abs(r.normal_curvature).max()


@pytest.mark.parametrize("angle", [120.0, 180.0])
def test_symmetric_mode_matches_reduced_bvp(angle):
    r = buckling.critical_load("symmetric", angle, nodes=16)
    ref = solve_reduced_symmetric(angle, tol=1e-9)
    # the collocation error estimate at 16 intervals is ~1e-8; solve_bvp tolerance 1e-9
    assert r.load_coefficient == pytest.approx(ref.load_coefficient, abs=1e-6)
    assert ref.energy_ratio_coefficient == pytest.approx(ref.load_coefficient, abs=1e-6)
    assert np.all(r.torsion == 0)


def test_multiplier_equals_energy_derivative():
    nlp, solver = buckling._cached_problem("overlaid", 180.0, 12, 3, "legendre")
    d = 1e-3
    a = buckling.solve_shortening(nlp, solver, d)
    b = buckling.solve_shortening(nlp, solver, d * 1.01)
    c = buckling.solve_shortening(nlp, solver, d * 0.99)
    slope = (b.energy - c.energy) / (0.02 * d)  # dE/dδy by central difference
    assert a.multiplier == pytest.approx(slope, rel=1e-6)
    # and E/δy, λ differ by O(δy) while 2E/δy − λ removes it
    assert abs(a.multiplier - a.energy / d) < 1e-3 * a.multiplier
    assert abs(buckling.load_estimate(a) - buckling.load_estimate(c)) < 1e-7


def test_modes_order_and_shapes_at_semicircle():
    res = {m: buckling.critical_load(m, 180.0, nodes=16) for m in buckling.MODES}
    assert res["overlaid"].load_coefficient < res["symmetric"].load_coefficient < res["circular"].load_coefficient
    ov = res["overlaid"]
    assert np.abs(ov.torsion).max() > 0.5 * np.abs(ov.normal_curvature).max()  # a twisted crease
    # symmetric under s -> L - s: κn even, τ odd
    n = ov.s.size
    assert np.allclose(ov.normal_curvature, ov.normal_curvature[::-1], atol=1e-6 * np.abs(ov.normal_curvature).max())
    assert np.allclose(ov.torsion, -ov.torsion[::-1], atol=1e-6 * np.abs(ov.torsion).max())
    assert n == 16 * 3


def test_interface_for_continuation():
    nlp = buckling.build_crease_nlp("overlaid", 180.0, nodes=8)
    assert isinstance(nlp.w, ca.SX) and isinstance(nlp.shortening, ca.SX)
    assert nlp.g.shape[0] == nlp.lbg.size == nlp.ubg.size
    assert nlp.w.shape[0] == nlp.lbw.size == nlp.ubw.size
    w0 = nlp.initial_guess(1e-3)
    decoded = nlp.decode(w0)
    for key in ("s", "normal_curvature", "torsion", "generator_cot_beta", "curvature", "crease_xyz"):
        assert key in decoded
    g = ca.Function("g", [nlp.w, nlp.shortening], [nlp.g])(w0, 1e-3)
    assert abs(float(g[nlp.shortening_constraint_index])) < 2e-5  # the guess nearly meets the shortening


def test_json_result():
    r = buckling.critical_load("symmetric", 150.0, nodes=8)
    data = json.loads(r.to_json())
    for key in ("mode", "arc_angle_deg", "load_coefficient", "s", "normal_curvature", "torsion",
                "generator_cot_beta", "solver"):
        assert key in data
    for key in ("status", "iterations", "wall_time_s", "nodes", "discretisation_error_estimate"):
        assert key in data["solver"]


@pytest.mark.parametrize("kwargs,field", [
    ({"arc_angle_deg": 0.0}, "arc_angle"), ({"arc_angle_deg": 360.0}, "arc_angle"),
    ({"arc_angle_deg": -10.0}, "arc_angle"), ({"arc_angle_deg": "wide"}, "arc_angle"),
    ({"arc_angle_deg": float("nan")}, "arc_angle"),
    ({"nodes": 1}, "nodes"), ({"nodes": 2.5}, "nodes"), ({"nodes": True}, "nodes"), ({"nodes": -4}, "nodes"),
    ({"degree": 0}, "degree"), ({"scheme": "euler"}, "scheme"), ({"shortening": -1e-3}, "shortening"),
])
def test_bad_input_names_the_field(kwargs, field):
    with pytest.raises(SpecError) as info:
        buckling.critical_load("overlaid", **kwargs)
    assert info.value.field == field


def test_bad_mode():
    with pytest.raises(SpecError) as info:
        buckling.critical_load("twisted")
    assert info.value.field == "mode"


def test_ipopt_failure_raises_solver_error():
    nlp = buckling.build_crease_nlp("overlaid", 180.0, nodes=8)
    solver = ca.nlpsol("s", "ipopt", {"x": nlp.w, "p": nlp.shortening, "f": nlp.energy, "g": nlp.g},
                       {"expand": True, **buckling.IPOPT_OPTIONS, "ipopt.max_iter": 1})
    with pytest.raises(SolverError) as info:
        buckling.solve_shortening(nlp, solver, 1e-3)
    assert info.value.status == "Maximum_Iterations_Exceeded"
    assert info.value.hint


def test_spurious_radau_mode_is_rejected():
    with pytest.raises(SolverError) as info:
        buckling.critical_load("overlaid", 180.0, nodes=8, scheme="radau", estimate_error=False)
    assert info.value.status == "invalid_mode_shape"


def test_cli(tmp_path, capsys):
    from symfold.cli import main

    png = tmp_path / "shapes.png"
    assert main(["buckle", "--mode", "symmetric", "--nodes", "8", "--plot", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mode"] == "symmetric" and png.stat().st_size > 1000
    assert main(["buckle", "--arc-angle", "400"]) == 2
    capsys.readouterr()
    assert main(["buckle", "--nodes", "0", "--json"]) == 2
    err = json.loads(capsys.readouterr().out)
    assert err["field"] == "--nodes"


def _study(mode, degree, scheme, meshes, shortening=1e-3):
    values = []
    for n in meshes:
        nlp, solver = buckling._cached_problem(mode, 180.0, n, degree, scheme)
        values.append(buckling.load_estimate(buckling.solve_shortening(nlp, solver, shortening)) / math.pi)
    diffs = np.abs(np.diff(values))
    return np.array(values), np.log2(diffs[:-1] / diffs[1:])


@pytest.mark.slow
@pytest.mark.parametrize("mode", buckling.MODES)
def test_mesh_convergence_order_legendre3(mode):
    # Gauss–Legendre of degree 3 has order 2d = 6; the same shortening on every mesh, so the O(δy²)
    # bias cancels in the differences
    values, orders = _study(mode, 3, "legendre", [4, 8, 16, 32])
    if mode == "overlaid":
        # observed 7.0 then 6.6 (6.8, 6.6 from 5 intervals): not yet cleanly asymptotic where κn → 0 at
        # the pinned ends and t is weakly determined; asserted within [5.5, 7.5]
        assert np.all((orders > 5.5) & (orders < 7.5)), orders
    else:
        assert np.all(np.abs(orders - 6.0) < 0.3), orders
    paper = {"overlaid": 0.809, "symmetric": 0.974, "circular": 1.0}[mode]
    error_bar = abs(values[-1] - values[-2])
    print(mode, values[-1], error_bar, paper)


@pytest.mark.slow
def test_mesh_convergence_order_legendre2_symmetric():
    values, orders = _study("symmetric", 2, "legendre", [8, 16, 32, 64])
    assert np.all(np.abs(orders - 4.0) < 0.3), orders


@pytest.mark.slow
def test_overlaid_differs_from_the_paper():
    values, _ = _study("overlaid", 3, "legendre", [16, 32])
    error_bar = abs(values[1] - values[0]) + 1e-7  # + shortening bias bound
    assert abs(values[1] - 0.809) > 100 * error_bar  # 0.80596, not 0.809 (ERRATA.md)


@pytest.mark.slow
def test_trial_shape_upper_bound():
    """The collocation optimum re-integrated independently (adaptive RK, Simpson) is a trial crease whose
    E/δy bounds the load from above; it must agree with the collocation load."""
    import warnings

    from scipy.interpolate import CubicSpline

    from symfold.mechanics.buckling_reference import trial_shape_load

    for mode, generator in (("overlaid", True), ("symmetric", False)):
        r = buckling.critical_load(mode, 180.0, nodes=32, estimate_error=False)
        amp = np.abs(r.normal_curvature).max()
        shape = CubicSpline(r.s, r.normal_curvature / amp)
        gen = CubicSpline(r.s, r.generator_cot_beta) if generator else None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            bound = trial_shape_load(shape, gen, 180.0).load_coefficient_upper_bound
        assert bound >= r.load_coefficient - 1e-8
        assert bound - r.load_coefficient < 1e-6
        if mode == "overlaid":
            assert bound < 0.809 - 1e-3  # the paper's eq:eP1 value is not the minimum


@pytest.mark.slow
def test_linearised_second_variation_overlaid():
    """Independent minimiser of the overlaid mode: second-variation eigenproblem on a uniform grid
    (integral operators, O(h²), Richardson) with the generator field optimised by BFGS."""
    from symfold.mechanics.buckling_reference import linearised_overlaid

    lin = linearised_overlaid(180.0, grids=(101, 201), generator_terms=2)
    nlp = buckling.critical_load("overlaid", 180.0, nodes=32)
    assert lin.load_coefficient == pytest.approx(nlp.load_coefficient, abs=2e-6)
    assert lin.load_coefficient < 0.809 - 2e-3


@pytest.mark.slow
@pytest.mark.parametrize("mode, angle, fine", [("symmetric", 120.0, 160), ("overlaid", 180.0, 200)])
def test_fine_meshes_converge_to_the_coarse_value(mode, angle, fine):
    """Fine meshes once failed in the KKT factorisation (or stopped at a wrong point); they must agree
    with the 40-interval value to well within its discretisation error (order 6: < 1e-8 at 40)."""
    coarse = buckling.critical_load(mode, angle, nodes=40, estimate_error=False).load_coefficient
    refined = buckling.critical_load(mode, angle, nodes=fine, estimate_error=False).load_coefficient
    assert refined == pytest.approx(coarse, abs=1e-6)
