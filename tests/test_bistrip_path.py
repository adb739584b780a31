"""Bistrip at any load (issue 11): continuation from zero load, force-displacement paths, stability.

Paths are traced on the same collocation equations as the direct solve (pseudo-arclength in the load
factor); stability is the Morse index of the second variation of the potential on the constraint
tangent space for pinned and clamped ends. Evidence: the path's end equals the direct solve; loading and
unloading agree; the rod BVP's solutions are stationary points of the energy NLP; the presets of Fig. 6
reached from zero load (or the documented branch instead); seeded random loads solved or diagnosed.
"""
import dataclasses
import json

import numpy as np
import pytest

from symfold import bistrip
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.reach import Unreachable, reach
from symfold.bistrip.stability import stability
from symfold.cli import main
from symfold.errors import SolverError, SpecError
from symfold.numerics.strategy import Collocation, SolverOptions

MESH = {"nodes": 12, "grading": 0.5}
COLLOCATION = Collocation(intervals=MESH["nodes"], grading=MESH["grading"])
#: the reasons a load that cannot be reached is refused with (symfold.bistrip.reach)
REASONS = ("curvature reaches", "limit point", "no zero", "corrector failed", "no arrival", "could not step",
           "admits no part", "the fold closes", "flat crossing")


@pytest.fixture(scope="module")
def pinned_path():
    problem = BistripProblem.build(None, ends="pinned", shortening=2.0)
    return trace_bistrip_path(problem, steps=20, unload=True, collocation=COLLOCATION)


def test_pinned_path_fields_end_and_unloading(pinned_path):
    path = pinned_path
    assert path.stop_reason == "reached" and path.start["kind"] == "regular"
    points = path.points
    assert points[0].load_factor == 0 and points[-1].load_factor == pytest.approx(1.0, abs=1e-12)
    assert points[-1].end_displacement == pytest.approx(2.0, abs=1e-9)  # displacement control: d itself
    # the path's end is the direct solve of the same load (same collocation equations)
    assert path.direct_comparison["max_curvature_difference"] < 1e-9
    # loading and unloading land on the same states at the loading path's load factors
    assert path.loading_unloading_difference is not None and path.loading_unloading_difference < 1e-8
    assert len(path.unloading) > 3 and path.unloading[-1].load_factor == pytest.approx(0.0, abs=1e-12)
    # the load rises with the shortening and every state is stable (the planar arch of the degenerate pair)
    loads = path.load
    assert np.all(np.diff(loads) > 0) and all(p.stable for p in points)
    payload = json.loads(path.to_json())
    for key in ("load_factor", "applied_force", "load", "end_displacement", "end_to_end", "energy", "stable",
                "morse_index", "curvature", "torsion"):
        assert key in payload["points"][0]
    assert "force" not in payload["points"][0]  # one name per quantity: the applied force is applied_force


def test_stability_of_the_unloaded_state_and_its_consistency_with_the_rod_bvp():
    """The uniform state minimises ∫W ds (stable); a rod-BVP solution is a stationary point of the energy NLP on
    the same mesh (a second discretisation: polishing moves it by the discretisation error only)."""
    for ends in ("pinned", "clamped"):
        unloaded = bistrip.solve_bistrip(None, ends=ends, load=0.0, build_strips=False, collocation=COLLOCATION)
        verdict = stability(unloaded, **MESH)
        assert verdict["stable"] and verdict["morse_index"] == 0
        loaded = bistrip.solve_bistrip(None, ends=ends, load=0.3, build_strips=False, collocation=COLLOCATION)
        verdict = stability(loaded, **MESH)
        assert verdict["stationarity_residual"] < 1e-10
        assert verdict["polish_step"] < 1e-6
    paper = bistrip.presets.solve_mode(2, build_strips=False)
    assert stability(paper, nodes=12, grading=0.5)["stable"] is None


def test_load_control_of_a_tension_path_and_the_plot(tmp_path):
    problem = BistripProblem.build(None, ends="clamped", load=-0.5)
    path = trace_bistrip_path(problem, steps=8, collocation=COLLOCATION)
    assert path.stop_reason == "reached"
    assert path.points[-1].load == pytest.approx(-0.5, abs=1e-9)
    assert path.points[-1].end_displacement < 0  # tension lengthens the chord
    from symfold.bistrip.path_plots import plot_path

    target = tmp_path / "path.png"
    plot_path(path, target)
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_load_beyond_reach_is_diagnosed(capsys):
    """A load that neither the direct solve nor the continuation from zero reaches (N0 = (0, 0.4, 0), 12 graded
    intervals; the random set's load 0, refused here before the regular state, is now solved): the error names
    the leg and why (here: no step onto the branch crossing the unloaded family), and the command line exits 2
    with it."""
    with pytest.raises(Unreachable) as info:
        bistrip.solve_bistrip((0.0, 0.4, 0.0), "same", collocation=Collocation(intervals=12, grading=0.5),
                              build_strips=False)
    message = str(info.value)
    assert "the direct solve failed" in message and ("load fraction" in message or "on the leg" in message)
    assert any(reason in message for reason in REASONS)
    assert main(["bistrip", "--force", "0,0.4,0", "--nodes", "12", "--grading", "0.5", "--json"]) == 2
    assert "on the leg" in json.loads(capsys.readouterr().out)["message"]


# ---- Fig. 6 from zero load ---------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("number", [1, 2, 5])
def test_fig6_presets_reached_from_zero(number):
    """Modes 1, 2 and 5 (branch points on the family of unloaded equilibria; mode 1's at the uniform state) are
    reached by continuation from zero load with the paper's N0: the path's end is the preset's solution."""
    preset = bistrip.MODES[number]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    path = trace_bistrip_path(problem, steps=20,
                              collocation=Collocation(intervals=preset.nodes, grading=preset.grading),
                              compare_direct=False)
    assert path.stop_reason == "reached", path.start
    direct = bistrip.presets.solve_mode(number, build_strips=False)
    # the same collocation equations solved twice, each to a residual of 1e-10: 1.3e-11 apart for mode 1, 1.2e-8
    # for mode 5 (its long crease's system is the worst conditioned; its field_error is of the same size)
    assert np.max(np.abs(path.points[-1].curvature - direct.curvature)) < (3e-8 if number == 5 else 1e-9)
    assert path.points[-1].stable is None  # the paper's ends: no potential


@pytest.mark.slow
@pytest.mark.parametrize("number", [3, 4])
def test_fig6_s_shapes_lie_off_the_branch_from_zero(number):
    """Modes 3 and 4: the branch through the unloaded state turns back at a limit point at about 1.3 % of the
    paper's N0 (docs/bistrip.md); the S-shaped presets lie on other branches."""
    preset = bistrip.MODES[number]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    path = trace_bistrip_path(problem, steps=20,
                              collocation=Collocation(intervals=preset.nodes, grading=preset.grading),
                              compare_direct=False)
    assert path.stop_reason == "turned_back"
    limits = [s["load_factor"] for s in path.special_points if s["kind"] == "limit_point"]
    assert limits and 0.005 < limits[0] < 0.03


# ---- any load: seeded random loads ---------------------------------------------------------------------


@pytest.mark.slow
def test_random_loads_are_solved_or_diagnosed():
    """The first 16 of the 40 seeded loads in |N1| <= 0.25, |N2|, |N3| <= 0.075 (default parameters, both torsion
    conditions, 12 graded intervals), by the direct solve in the regular state (the continuation's refusals are
    tested above and in benchmarks/bistrip_random_diagnosis.py, docs/bistrip.md "Any load"; a refusal there
    costs minutes): each load is solved (its field-error bound within the tolerance: it persists on 24
    intervals, where the balance law M(L) - M(0) = -c x N holds, and a flat crossing with M1 != 0 is flagged
    as the multipliers blowing up), or returned with the tolerance not met and the reason, or refused with the
    solver's status. Measured: 8 solved (7 through a flat crossing), 4 not mesh-converged, 4 refused."""
    from symfold.errors import SolverError

    rng = np.random.default_rng(11)
    loads = np.column_stack([rng.uniform(-0.25, 0.25, 40), rng.uniform(-0.075, 0.075, 40),
                             rng.uniform(-0.075, 0.075, 40)])
    solved, unresolved, refused = 0, 0, 0
    for k, force in enumerate(loads[:16]):
        ends = "same" if k % 2 == 0 else "opposite"
        try:
            result = bistrip.solve_bistrip(force, ends, collocation=Collocation(intervals=12, grading=0.5),
                                           build_strips=False,
                                           continuation="never")
        except SolverError as failure:
            assert failure.status and "did not converge" in failure.message, str(failure)
            refused += 1
            continue
        accuracy = result.report["accuracy"]
        if not accuracy["met"]:
            assert result.field_error > accuracy["tol"] and "exceeds the tolerance" in accuracy["reason"]
            unresolved += 1
            continue
        finer = bistrip.solve_bistrip(force, ends, collocation=Collocation(intervals=24, grading=0.5),
                                      solver=SolverOptions(method="newton", estimate_error=False), build_strips=False,
                                      initial_guess=result, continuation="never")
        assert np.max(np.abs(finer.curvature[::2] - result.curvature)) <= result.field_error
        gap = finer.end_moments[1] - finer.end_moments[0] + np.cross(finer.end_to_end, finer.force_fixed)
        assert np.max(np.abs(gap)) < 1e-7
        crossings = result.report["flat_crossings"]
        assert result.report["multipliers_blow_up"] == any(c["multipliers_blow_up"] for c in crossings)
        solved += 1
    assert solved + unresolved + refused == 16
    assert solved >= 8, (solved, unresolved, refused)


# ---- input and the command line --------------------------------------------------------------------
def test_path_options_are_checked():
    problem = BistripProblem.build(None, ends="pinned", load=0.1)
    with pytest.raises(SpecError, match="steps"):
        trace_bistrip_path(problem, steps=0, collocation=COLLOCATION)
    with pytest.raises(SpecError, match="max_load_factor"):
        trace_bistrip_path(problem, steps=4, max_load_factor=-1.0, collocation=COLLOCATION)
    with pytest.raises(SpecError, match="method"):
        bistrip.solve_bistrip(None, ends="pinned", load=0.1, solver=SolverOptions(method="simplex"))
    with pytest.raises(SpecError, match="continuation"):
        bistrip.solve_bistrip(None, ends="pinned", load=0.1, continuation="sometimes")


def test_cli_path_json_and_plot(capsys, tmp_path):
    png = tmp_path / "p.png"
    assert main(["bistrip", "--ends", "pinned", "--shortening", "0.5", "--path", "--steps", "5", "--nodes", "8",
                 "--grading", "0.5", "--plot", str(png), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["stop_reason"] == "reached" and len(payload["points"]) >= 6
    assert png.exists()
    assert main(["bistrip", "--ends", "pinned", "--load", "0.2", "--path", "--steps", "4", "--nodes", "8"]) == 0
    assert "bistrip path" in capsys.readouterr().out


def test_fatrop_solves_a_preset_and_is_named():
    result = bistrip.presets.solve_mode(2, solver=SolverOptions(method="fatrop"), build_strips=False,
                                        continuation="never")
    assert "fatrop" in result.solver.extra["method"]
    direct = bistrip.presets.solve_mode(2, build_strips=False)
    assert np.max(np.abs(result.curvature - direct.curvature)) < 1e-9


def test_equal_stiffness_parameters_are_not_changed_by_paths():
    """A path does not mutate the problem it was given (frozen dataclasses end to end)."""
    problem = BistripProblem.build(None, ends="pinned", load=0.1)
    before = dataclasses.asdict(problem)
    trace_bistrip_path(problem, steps=2, collocation=COLLOCATION)
    assert dataclasses.asdict(problem) == before


def test_mode6_path_that_stays_unloaded_is_refused():
    """Mode 6 from zero load: the branch entered on the family of unloaded equilibria is a second family
    (docs/bistrip.md, "Fig. 6 from zero load"), so the walk stays at load factor ~1e-14; the path is refused
    with a SolverError naming that, not returned as a flat line."""
    preset = bistrip.MODES[6]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    with pytest.raises(SolverError) as raised:
        trace_bistrip_path(problem, steps=1, collocation=Collocation(intervals=12, grading=preset.grading),
                           with_stability=False,
                           compare_direct=False)
    assert raised.value.status == "stayed_on_unloaded_family"
    assert "did not leave zero load" in raised.value.message and "family of unloaded equilibria" in raised.value.message


def test_the_flattening_bound_is_reported_as_the_coordinates_bound():
    """Load 4 of the seeded random set, solved in Appendix B's state (the cross-check), stops where κ reaches
    |κg| + margin (12 graded intervals): the refusal
    names it the bound of Appendix B's coordinates (cause coordinate_bound), the regular formulation as the
    route that continues, and --in-plane-stiffness for the rigid model's multipliers; the status is kept."""
    rng = np.random.default_rng(11)
    loads = np.column_stack([rng.uniform(-0.25, 0.25, 40), rng.uniform(-0.075, 0.075, 40),
                             rng.uniform(-0.075, 0.075, 40)])
    with pytest.raises(Unreachable) as stopped:
        reach(BistripProblem.build(tuple(loads[4]), "same"), nodes=12, grading=0.5, state="appendix")
    assert stopped.value.status == "curvature_bound"
    assert stopped.value.legs[0].summary()["cause"] == "coordinate_bound"
    message = stopped.value.reason
    assert "regular state" in message and "--in-plane-stiffness" in message and "flatten" not in message


def test_natural_fold_ends_are_kappa_prime_zero():
    """θ = α1 − α2 with αi = arccos(κgi/κ): θ′ = κ′ (κg1/sin α1 − κg2/sin α2)/κ², and the bracket is zero only
    for κg1 = κg2 (which the parameters refuse), so the natural ends θ′(0) = θ′(L) = 0 are κ′ = 0 there
    (symfold.bistrip.ends)."""
    import sympy as sp

    s = sp.symbols("s")
    g1, g2 = sp.symbols("g1 g2", real=True)
    kappa = sp.Function("kappa", positive=True)(s)
    theta = sp.acos(g1 / kappa) - sp.acos(g2 / kappa)
    bracket = sp.simplify(sp.diff(theta, s) / sp.diff(kappa, s))
    alpha = [sp.acos(g / kappa) for g in (g1, g2)]
    expected = (g1 / sp.sin(alpha[0]) - g2 / sp.sin(alpha[1])) / kappa ** 2
    assert sp.simplify(bracket - expected) == 0
    point = {kappa: sp.Rational(7, 10), g1: sp.Rational(3, 10), g2: sp.Rational(-27, 100)}
    assert abs(float(bracket.subs(point))) > 0.1 and sp.simplify(bracket.subs(g2, g1)) == 0


def test_natural_ends_leave_zero_load_regularly():
    """With the paper's κa = κb, κ′a = −κ′b the unloaded state lies on a family (the curve through it runs
    along λ = 0: |dλ/dσ| ~ 1e-12); with natural ends (κ′ = 0 at both ends) it is isolated (|dλ/dσ| ~ 1), and the
    path from zero reaches the load with κ′ = 0 at both ends."""
    from symfold.bistrip.continuation import LoadCurve
    from symfold.bistrip.unloaded import is_singular_start, unloaded_state

    slopes = {}
    for fold in ("paper", "natural"):
        curve = LoadCurve(BistripProblem.build((0.0, 0.0, 0.05), fold_ends=fold), degree=5, **MESH)
        start = unloaded_state(curve)
        slopes[fold] = (is_singular_start(curve, start), abs(start.tangent[-1]))
    assert slopes["paper"][0] and slopes["paper"][1] < 1e-8
    assert not slopes["natural"][0] and slopes["natural"][1] > 0.5
    path = trace_bistrip_path(BistripProblem.build((-0.08, 0.0, 0.0), fold_ends="natural"), steps=5,
                              with_stability=False, compare_direct=False, collocation=COLLOCATION)
    assert path.stop_reason == "reached" and path.start["kind"] == "regular" and path.fold_ends == "natural"
    assert np.max(np.abs(path.points[-1].curvature_derivative[[0, -1]])) < 1e-10
    assert path.points[-1].load_factor == pytest.approx(1.0)


def test_natural_ends_are_refused_where_they_do_not_apply(capsys):
    with pytest.raises(SpecError, match="fold_ends"):
        BistripProblem.build(None, ends="pinned", load=0.1, fold_ends="natural")
    assert main(["bistrip", "--force", "0,0,0.05", "--ends", "natural", "--json"]) == 2
    assert "--path only" in json.loads(capsys.readouterr().out)["message"]
