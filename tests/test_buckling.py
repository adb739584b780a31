"""The buckling solver: honest error bounds across the documented options, closed forms, reduced BVP, bad input."""
import json
import math

import casadi as ca
import numpy as np
import pytest

from symfold.cli import main
from symfold.errors import SolverError, SpecError
from symfold.generated import small_deformation as generated_small_deformation
from symfold.mechanics import buckling, crease_nlp
from symfold.mechanics.buckling_reference import solve_reduced_symmetric
from symfold.mechanics.reference_curve import arc_curve
from symfold.numerics.strategy import Collocation, SolverOptions


def closed_form_circular(theta_deg):
    """The derived closed form (generated from derivations/mechanics.py), any arc angle."""
    return float(generated_small_deformation.circular_load_coefficient()(math.radians(theta_deg)))


@pytest.fixture(scope="module")
def references():
    """Converged references for the sweep, computed here: degree 5, tol 1e-10, with their own bounds."""
    cache = {}

    def get(mode, angle):
        if mode == "circular":
            return closed_form_circular(angle), 0.0
        if (mode, angle) not in cache:
            r = buckling.critical_load(mode, angle, collocation=Collocation(degree=5), solver=SolverOptions(tol=1e-10))
            cache[mode, angle] = (r.load_coefficient, r.load_coefficient_error)
        return cache[mode, angle]

    return get


def _check_run(capsys, references, mode, nodes, degree, angle):
    argv = ["buckle", "--mode", mode, "--arc-angle", str(angle), "--degree", str(degree), "--json"]
    if nodes is not None:
        argv += ["--nodes", str(nodes)]
    assert main(argv) == 0, capsys.readouterr()
    data = json.loads(capsys.readouterr().out)
    reference, reference_bound = references(mode, angle)
    error = abs(data["load_coefficient"] - reference)
    assert error <= data["load_coefficient_error"] + reference_bound, (mode, nodes, degree, angle, error, data)
    return data


# mode × mesh × degree × arc angle: exit 0 and |c − c_ref| ≤ the reported bound (the measured failures:
# degree 7-9, the 128/150-interval meshes, 3° and 5° arcs)
FAST_SWEEP = [("overlaid", None, 3, 180.0), ("overlaid", 4, 3, 180.0), ("overlaid", 4, 2, 180.0),
              ("overlaid", 4, 7, 180.0), ("symmetric", None, 8, 180.0), ("overlaid", None, 3, 3.0),
              ("overlaid", None, 3, 5.0), ("symmetric", 4, 3, 3.0), ("circular", None, 3, 3.0),
              ("circular", 8, 1, 180.0), ("symmetric", None, 3, 358.0)]


@pytest.mark.parametrize("mode, nodes, degree, angle", FAST_SWEEP)
def test_reported_bound_holds(capsys, references, mode, nodes, degree, angle):
    _check_run(capsys, references, mode, nodes, degree, angle)


SLOW_SWEEP = [("overlaid", 4, 9, 180.0), ("symmetric", 4, 8, 180.0), ("overlaid", 8, 7, 358.0),
              ("overlaid", 13, 5, 90.0), ("symmetric", 13, 5, 3.0), ("overlaid", 16, 2, 270.0),
              ("symmetric", 4, 1, 60.0), ("circular", 32, 5, 300.0), ("overlaid", 128, 3, 180.0)]


@pytest.mark.slow
@pytest.mark.parametrize("mode, nodes, degree, angle", SLOW_SWEEP)
def test_reported_bound_holds_sweep(capsys, references, mode, nodes, degree, angle):
    _check_run(capsys, references, mode, nodes, degree, angle)


def test_tight_tolerance_circular():
    r = buckling.critical_load("circular", 180.0, solver=SolverOptions(tol=1e-9))
    assert r.tolerance_met and r.load_coefficient_error <= 1e-9
    assert abs(r.load_coefficient - 1.0) <= r.load_coefficient_error
    # and the default tolerance picks a small mesh (c to 1e-6 needs 8 intervals of degree 3)
    default = buckling.critical_load("circular", 180.0)
    assert default.solver.extra["mesh_intervals"] <= 8 and default.load_coefficient_error <= 1e-6
    assert abs(default.load_coefficient - 1.0) <= default.load_coefficient_error


def test_error_budget_and_mesh_study_are_reported():
    r = buckling.critical_load("overlaid", 180.0)
    budget = r.error_budget
    assert r.load_coefficient_error == pytest.approx(budget["discretisation"] + budget["shortening"]
                                                     + budget["solver"], rel=1e-12)
    assert r.tolerance == buckling.DEFAULT_TOLERANCE and r.tolerance_met
    meshes = [m["intervals"] for m in r.mesh_study]
    assert meshes == sorted(meshes) and meshes[-1] == r.solver.extra["mesh_intervals"] <= 8
    assert budget["discretisation_estimate"]["observed_order"] > 5.0  # three meshes confirm order ~6
    data = json.loads(r.to_json())
    assert data["load_coefficient_error"] == r.load_coefficient_error


def test_flat_arcs_tend_to_euler_columns():
    # Θ → 0: the overlaid crease is a pinned strut of bending stiffness 2 D ω (P L²/(D ω) → 2π²), the
    # symmetric one tends to the circular crease (24, the limit of the closed form)
    overlaid = buckling.critical_load("overlaid", 0.5)
    symmetric = buckling.critical_load("symmetric", 0.5)
    assert overlaid.normalised_load == pytest.approx(2 * math.pi**2, rel=1e-4)
    assert symmetric.normalised_load == pytest.approx(24.0, rel=1e-4)
    assert closed_form_circular(0.5) * math.pi * math.radians(0.5) ** 2 == pytest.approx(24.0, rel=1e-4)


@pytest.mark.parametrize("angle", [120.0, 180.0])
def test_symmetric_mode_matches_reduced_bvp(angle):
    r = buckling.critical_load("symmetric", angle, solver=SolverOptions(tol=1e-8))
    ref = solve_reduced_symmetric(angle, tol=1e-9)
    assert abs(r.load_coefficient - ref.load_coefficient) <= r.load_coefficient_error + 1e-8
    assert ref.energy_ratio_coefficient == pytest.approx(ref.load_coefficient, abs=1e-6)
    assert np.all(r.torsion == 0)


def test_multiplier_equals_energy_derivative():
    nlp = crease_nlp.build_problem("overlaid", arc_curve(180.0), 12)
    d = 3e-4
    a, b, c = (crease_nlp.solve_shortening(nlp, d * f) for f in (1.0, 1.01, 0.99))
    slope = (b.energy - c.energy) / (0.02 * d)  # dẼ/dδ̃ by central difference
    assert a.multiplier == pytest.approx(slope, rel=1e-6)
    assert abs(a.multiplier - a.energy / d) < 1e-3 * a.multiplier  # E/δ and λ differ by O(δ)
    assert a.multiplier_error < 1e-12 * a.multiplier  # one KKT Newton step hardly moves the load


def test_modes_order_and_shapes_at_semicircle():
    res = {m: buckling.critical_load(m, 180.0, collocation=Collocation(intervals=16)) for m in buckling.MODES}
    assert res["overlaid"].load_coefficient < res["symmetric"].load_coefficient < res["circular"].load_coefficient
    ov = res["overlaid"]
    assert np.abs(ov.torsion).max() > 0.5 * np.abs(ov.normal_curvature).max()  # a twisted crease
    # symmetric under s -> L - s: κn even, τ odd
    assert np.allclose(ov.normal_curvature, ov.normal_curvature[::-1], atol=1e-6 * np.abs(ov.normal_curvature).max())
    assert np.allclose(ov.torsion, -ov.torsion[::-1], atol=1e-6 * np.abs(ov.torsion).max())
    assert ov.s.size == 16 * 3


def test_interface_for_continuation():
    nlp = buckling.build_crease_nlp("overlaid", 180.0, collocation=Collocation(intervals=8))
    assert isinstance(nlp.w, ca.SX) and isinstance(nlp.shortening, ca.SX)
    assert nlp.g.shape[0] == nlp.lbg.size == nlp.ubg.size
    assert nlp.w.shape[0] == nlp.lbw.size == nlp.ubw.size
    w0 = nlp.initial_guess(3e-4)
    decoded = nlp.decode(w0)
    for key in ("s", "normal_curvature", "torsion", "generator_cot_beta", "curvature", "crease_xyz"):
        assert key in decoded
    g = np.asarray(ca.Function("g", [nlp.w, nlp.shortening], [nlp.g])(w0, 3e-4)).ravel()
    assert abs(g[nlp.shortening_constraint_index]) < 3e-6  # the guess nearly meets the shortening
    assert np.max(np.abs(g[:nlp.shortening_constraint_index])) < 1e-12  # and the collocation equations exactly


def test_json_result():
    r = buckling.critical_load("symmetric", 150.0, collocation=Collocation(intervals=8))
    data = json.loads(r.to_json())
    for key in ("mode", "arc_angle_deg", "load_coefficient", "load_coefficient_error", "load", "error_budget",
                "mesh_study", "curve", "s", "normal_curvature", "torsion", "generator_cot_beta", "solver"):
        assert key in data
    for key in ("status", "iterations", "wall_time_s", "nodes", "discretisation_error_estimate"):
        assert key in data["solver"]


@pytest.mark.parametrize("kwargs,field", [
    ({"arc_angle_deg": 0.0}, "arc_angle"), ({"arc_angle_deg": 360.0}, "arc_angle"),
    ({"arc_angle_deg": -10.0}, "arc_angle"), ({"arc_angle_deg": "wide"}, "arc_angle"),
    ({"arc_angle_deg": float("nan")}, "arc_angle"),
    ({"intervals": 1}, "intervals"), ({"intervals": 2.5}, "intervals"), ({"intervals": True}, "intervals"),
    ({"intervals": -4}, "intervals"), ({"intervals": 2001}, "intervals"), ({"degree": 0}, "degree"),
    ({"degree": 10}, "degree"),
    ({"scheme": "euler"}, "scheme"), ({"scheme": "radau"}, "scheme"), ({"shortening": -1e-3}, "shortening"),
    ({"tol": 0.0}, "tol"), ({"tol": 1e-14}, "tol"), ({"tol": "tight"}, "tol"),
])
def test_bad_input_names_the_field(kwargs, field):
    kwargs = dict(kwargs)
    mesh = {name: kwargs.pop(name) for name in list(kwargs) if name in ("intervals", "degree", "scheme")}
    solver = {name: kwargs.pop(name) for name in list(kwargs) if name == "tol"}
    with pytest.raises(SpecError) as info:  # a bad mesh or tolerance is refused by its object or by the solver
        buckling.critical_load("overlaid", collocation=Collocation(**mesh), solver=SolverOptions(**solver), **kwargs)
    assert info.value.field == field


def test_bad_mode():
    with pytest.raises(SpecError) as info:
        buckling.critical_load("twisted")
    assert info.value.field == "mode"


def test_ipopt_failure_raises_solver_error():
    nlp = buckling.build_crease_nlp("overlaid", 180.0, collocation=Collocation(intervals=8))
    solver = ca.nlpsol("s", "ipopt", {"x": nlp.w, "p": nlp.shortening, "f": nlp.energy, "g": nlp.g},
                       {"expand": True, **crease_nlp.IPOPT_OPTIONS, "ipopt.max_iter": 1})

    class OneParameter:  # the substituted NLP has the shortening as its only parameter
        def __call__(self, **kwargs):
            kwargs["p"] = kwargs["p"][:1]
            return solver(**kwargs)

        def stats(self):
            return solver.stats()

        def name(self):
            return "one_iteration"

        def get_function(self, name):
            return solver.get_function(name)

    with pytest.raises(SolverError) as info:
        crease_nlp.solve_shortening(nlp, 3e-4, solver=OneParameter(), retry=False)
    assert info.value.status == "Maximum_Iterations_Exceeded"
    assert info.value.hint


def test_spurious_radau_mode_is_detected():
    # the overlaid mode on Radau points finds a zero-energy state: the mode-shape check refuses it
    # (critical_load refuses the combination up front, test_bad_input_names_the_field)
    with pytest.raises(SolverError) as info:
        buckling._load_at_shortenings("overlaid", arc_curve(180.0), 8, 3, "radau", 6e-4, 0.03, 1e-6)
    assert info.value.status == "invalid_mode_shape"


def test_cli(tmp_path, capsys):
    png = tmp_path / "shapes.png"
    assert main(["buckle", "--mode", "symmetric", "--nodes", "8", "--plot", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mode"] == "symmetric" and png.stat().st_size > 1000
    assert main(["buckle", "--arc-angle", "400"]) == 2
    capsys.readouterr()
    assert main(["buckle", "--nodes", "0", "--json"]) == 2
    err = json.loads(capsys.readouterr().out)
    assert err["field"] == "--intervals"
    assert main(["buckle", "--tol", "-1", "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["field"] == "--tol"
    assert main(["buckle", "--mode", "circular"]) == 0
    text = capsys.readouterr().out
    assert "c = 1" in text and "±" in text and "bound = discretisation" in text


@pytest.mark.slow
def test_overlaid_differs_from_the_paper():
    r = buckling.critical_load("overlaid", 180.0, solver=SolverOptions(tol=1e-9))
    assert r.tolerance_met
    assert abs(r.load_coefficient - 0.809) > 1e5 * r.load_coefficient_error  # 0.8059592, not 0.809 (ERRATA.md)


@pytest.mark.slow
def test_trial_shape_upper_bound():
    """The collocation optimum re-integrated independently (adaptive RK, Simpson) is a trial crease whose
    E/δy bounds the load from above; it must agree with the collocation load."""
    import warnings

    from scipy.interpolate import CubicSpline

    from symfold.mechanics.buckling_reference import trial_shape_load

    for mode, generator in (("overlaid", True), ("symmetric", False)):
        r = buckling.critical_load(mode, 180.0, collocation=Collocation(intervals=32),
                                   solver=SolverOptions(estimate_error=False))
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
    nlp = buckling.critical_load("overlaid", 180.0, solver=SolverOptions(tol=1e-8))
    assert lin.load_coefficient == pytest.approx(nlp.load_coefficient, abs=2e-6)
    assert lin.load_coefficient < 0.809 - 2e-3


@pytest.mark.slow
def test_round_off_floor_is_reported(references):
    # 1e-12 on the overlaid semicircle is below what round-off allows: refinement stops, says so, and the
    # bound (the floor included) still covers the error
    r = buckling.critical_load("overlaid", 180.0, solver=SolverOptions(tol=1e-12))
    assert r.tolerance_met is False and r.error_budget["round_off_floor"] is not None
    assert r.load_coefficient_error >= r.error_budget["round_off_floor"] > 1e-12
    reference, reference_bound = references("overlaid", 180.0)
    assert abs(r.load_coefficient - reference) <= r.load_coefficient_error + reference_bound


@pytest.mark.parametrize("mode", buckling.MODES)
def test_a_crease_transferred_to_a_finer_mesh_is_on_its_collocation_equations(mode):
    curve = arc_curve(150.0)
    coarse, fine = (crease_nlp.build_problem(mode, curve, n) for n in (16, 32))
    solved = {n: crease_nlp.solve_shortening(nlp, 1e-3) for n, nlp in ((16, coarse), (32, fine))}
    guess = fine.transferred(coarse, solved[16].w)
    g = np.asarray(ca.Function("g", [fine.w, fine.shortening], [fine.g])(guess, 1e-3)).ravel()
    assert np.max(np.abs(g[:fine.shortening_constraint_index])) < 1e-12  # exactly on the fine mesh's equations
    # far nearer the fine solution than the generic guess (measured: 0.13x overlaid, 5e-5x symmetric,
    # 3e-7x circular), and IPOPT needs no more iterations from it where the mesh sequence uses it (not for
    # the circular mode: started that close to its solution, IPOPT took 8 iterations and a retry once)
    generic = fine.initial_guess(1e-3)
    assert np.max(np.abs(guess - solved[32].w)) < 0.2 * np.max(np.abs(generic - solved[32].w))
    if mode != "circular":
        warm = crease_nlp.solve_shortening(fine, 1e-3, w0=guess)
        assert warm.iterations <= solved[32].iterations
        assert abs(warm.multiplier - solved[32].multiplier) < 1e-9 * abs(solved[32].multiplier)


@pytest.mark.parametrize("mode", buckling.MODES)
def test_tolerance_1e_10_is_met_on_the_semicircle(mode):
    # the mesh sequence's warm starts must not push a load onto its round-off floor: at 1e-10 each mode's
    # bound is met on 32 intervals (benchmarks/bench_buckling.py); the circular mode's exact c is 1
    result = buckling.critical_load(mode, 180.0, solver=SolverOptions(tol=1e-10))
    assert result.tolerance_met
    assert result.load_coefficient_error <= 1e-10
    assert result.error_budget["discretisation_estimate"]["mesh"] <= 32
    if mode == "circular":
        assert abs(result.load_coefficient - 1.0) <= result.load_coefficient_error


def test_a_solve_on_radau_points_leaves_the_legendre_load_unchanged():
    # what is cached by a solver's name (its KKT assembly, its compiled library) must not mix schemes: a Radau
    # assembly reused for the Legendre solver of the same mesh moved the load by 0.2 % and its bar from 2e-4 to 16
    settings = {"collocation": Collocation(degree=3), "solver": SolverOptions(tol=1e-3)}
    crease_nlp._KKT_ASSEMBLY.clear()
    before = buckling.critical_load("circular", 60.0, **settings)
    crease_nlp._KKT_ASSEMBLY.clear()
    buckling.critical_load("circular", 60.0, collocation=Collocation(degree=3, scheme="radau"),
                           solver=settings["solver"])
    after = buckling.critical_load("circular", 60.0, **settings)
    assert (after.load, after.load_error, after.solver.iterations) == \
        (before.load, before.load_error, before.solver.iterations)
