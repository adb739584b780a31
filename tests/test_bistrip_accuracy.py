"""Honest accuracy of bistrip results (issue 13): field_error bounds that hold, meshes chosen for --tol, options.

``field_error`` (every result) bounds max|Δκ|, |Δτ| over the crease, dense output included; here it is
checked against a much finer reference (the same problem refined to 4 times the intervals by Newton from the
solution). ``tol`` doubles the mesh from a coarse start until the bound is below it; below the round-off
floor of the system it says so. Every documented degree and mesh size solves or is refused with a reason.
"""
import numpy as np
import pytest

from symfold import bistrip
from symfold.bistrip.accuracy import mesh_sequence_verdict, sample_stations
from symfold.cli import main
from symfold.errors import SpecError
from symfold.numerics.strategy import Collocation, SolverOptions


def _reference(result, factor=4):
    """The same problem on ``factor`` times the intervals, by Newton refinements from the result."""
    current = result
    nodes = result.solver.nodes
    while current.solver.nodes < factor * nodes:
        current = bistrip.solve_bistrip(
            None if result.ends != "paper" else result.applied_force, result.torsion_ends, result.parameters,
            collocation=Collocation(intervals=2 * current.solver.nodes, grading=result.solver.extra["grading"],
                                    degree=result.solver.extra["degree"]),
            solver=SolverOptions(method="newton", estimate_error=False), initial_guess=current, build_strips=False,
            continuation="never", ends=result.ends, **_load(result))
    return current


def _load(result):
    if result.ends == "paper":
        return {}
    return {result.control: result.load if result.control == "load" else result.shortening}


def _true_error(result, reference):
    stations = sample_stations(result)
    a, b = result.states_at(stations), reference.states_at(stations)
    return float(max(np.max(np.abs(a[0] - b[0])), np.max(np.abs(a[2] - b[2]))))


def test_field_error_bounds_the_true_error_mode_2():
    result = bistrip.presets.solve_mode(2, build_strips=False)
    assert result.field_error is not None
    truth = _true_error(result, _reference(result))
    assert truth <= result.field_error <= 100 * max(truth, 1e-12), (truth, result.field_error)


@pytest.mark.slow
@pytest.mark.parametrize("number", [1, 3, 4, 5, 6])
def test_field_error_bounds_the_true_error_presets(number):
    result = bistrip.presets.solve_mode(number, build_strips=False)
    truth = _true_error(result, _reference(result))
    assert truth <= result.field_error, (number, truth, result.field_error)


def test_field_error_of_pinned_ends_holds():
    result = bistrip.solve_bistrip(None, ends="pinned", load=0.4, collocation=Collocation(intervals=8, grading=0.5),
                                   build_strips=False)
    truth = _true_error(result, _reference(result))
    assert truth <= result.field_error, (truth, result.field_error)


def test_tolerance_chooses_the_mesh_and_is_met():
    """tol = 1e-7 on mode 2: doubling from 8 intervals stops as soon as the bound 2|u_N − u_2N| meets it, and the
    true error (against 4 times the chosen mesh) is below the tolerance too."""
    preset = bistrip.MODES[2]
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   collocation=Collocation(grading=preset.grading), solver=SolverOptions(tol=1e-7),
                                   build_strips=False)
    accuracy = result.report["accuracy"]
    assert accuracy["met"] and result.field_error <= 1e-7
    assert result.solver.nodes == result.field_error_detail["history"][-1]["intervals"]
    assert _true_error(result, _reference(result)) <= 1e-7


@pytest.mark.parametrize("ends", ["paper", "pinned"])
def test_a_light_refinement_bounds_the_same_quantities_and_the_result_is_rebuilt_whole(ends):
    """The doubling's solutions are light (no crease rebuild, no strips: ``refine(light=True)``): their fields and
    every bounded quantity (end-to-end vector, end displacement, energy, force, end moments, implied couples) equal
    those of the whole refinement to the last digit, so the bounds are unchanged; the result returned with strips
    is rebuilt whole (its crease, projected inflections and strips)."""
    from symfold.bistrip import accuracy
    from symfold.bistrip.transcription import solve_options
    from symfold.numerics.strategy import Collocation, SolverOptions

    preset = bistrip.MODES[2]
    force, load = (preset.applied_force, None) if ends == "paper" else (None, 0.4)
    coarse = bistrip.solve_bistrip(force, preset.torsion_ends, preset.parameters, ends=ends, load=load,
                                   collocation=Collocation(intervals=8, grading=0.5),
                                   solver=SolverOptions(estimate_error=False), build_strips=False)
    options = solve_options(nodes=8, method="newton", grading=0.5, solver_tol=1e-10)
    whole, light = accuracy.refine(coarse, options), accuracy.refine(coarse, options, light=True)
    assert light.report["projected_inflections"] is None and whole.report["projected_inflections"] is not None
    for name in ("curvature", "torsion", "m12", "m22", "internal_force", "global_moment", "alpha", "energy",
                 *accuracy.BOUNDED_QUANTITIES):
        assert np.array_equal(getattr(light, name), getattr(whole, name), equal_nan=True), name
    if ends == "paper":
        assert light.report["implied_end_couples"] == whole.report["implied_end_couples"]
    stations = sample_stations(coarse)
    assert np.array_equal(light.states_at(stations), whole.states_at(stations), equal_nan=True)
    result = bistrip.solve_bistrip(force, preset.torsion_ends, preset.parameters, ends=ends, load=load)
    assert result.strips and result.report["projected_inflections"] is not None
    assert not np.allclose(result.crease_xyz, 0.0)


def _history(differences, start=8):
    return [{"intervals": start * 2 ** k, "difference": d} for k, d in enumerate(differences)]


def test_the_mesh_sequence_verdicts_on_synthetic_differences():
    """Falling differences go on; stopping at the solver's level is the round-off floor (mode 2's measured sequence);
    growing differences far above it (random load 0's before the fold-closing check) diverge, named; a stall far
    above it is not called round-off either."""
    assert mesh_sequence_verdict(_history([1.8e-8, 3.2e-10]), 1e-12) is None
    assert mesh_sequence_verdict(_history([1.8e-8, 3.2e-10, 5.0e-12, 1.4e-13]), 1e-12) is None
    # mode 2 at tol 1e-14 (solver_tol 1e-12): they grow again, but from the solver's level
    assert mesh_sequence_verdict(_history([1.8e-8, 3.2e-10, 5.0e-12, 1.4e-13, 2.3e-13, 1.1e-12]), 1e-12) \
        == "round_off_floor"
    diverges = mesh_sequence_verdict(_history([11.0, 33.0, 1311.0]), 1e-10)
    assert diverges.startswith("the mesh sequence diverges") and "grow" in diverges
    assert "11, 33, 1.3e+03 on 8, 16, 32 intervals" in diverges
    stalls = mesh_sequence_verdict(_history([1e-3, 9e-4, 8e-4]), 1e-10)
    assert "stop falling" in stalls and "not its round-off floor" in stalls
    # the same stall at the solver's level is its floor
    assert mesh_sequence_verdict(_history([1e-3, 1e-9, 9e-10, 8e-10]), 1e-10) == "round_off_floor"


@pytest.mark.slow
def test_tolerance_below_the_round_off_floor_is_reported():
    preset = bistrip.MODES[2]
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   collocation=Collocation(grading=preset.grading), solver=SolverOptions(tol=1e-14),
                                   build_strips=False)
    accuracy = result.report["accuracy"]
    assert not accuracy["met"] and "round-off floor" in accuracy["reason"]
    # measured 2.7e-13 (differences 1.8e-8, 3.2e-10, 5.0e-12, 1.4e-13, 2.3e-13, 1.1e-12 on 8 ... 256 intervals)
    assert 1e-14 < result.field_error < 1e-10


@pytest.mark.slow
@pytest.mark.parametrize("degree", [1, 2, 3, 4, 6, 7, 8, 9])
def test_every_degree_solves_with_a_bound_that_holds(degree):
    preset = bistrip.MODES[2]
    nodes = {1: 48, 2: 24}.get(degree, 12)
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   collocation=Collocation(intervals=nodes, degree=degree, grading=preset.grading),
                                   build_strips=False, initial_guess=preset.guess)
    reference = bistrip.presets.solve_mode(2, collocation=Collocation(intervals=48),
                                           solver=SolverOptions(estimate_error=False), build_strips=False)
    truth = _true_error(result, reference)
    assert truth <= result.field_error + 1e-9, (degree, truth, result.field_error)


@pytest.mark.slow
def test_mode_6_on_a_mesh_eight_times_finer():
    """IPOPT stops at Feasible_Point_Found on 320 intervals; Newton polishes the point to the solver tolerance
    and the result is within its bound of the converged solution."""
    result = bistrip.presets.solve_mode(6, collocation=Collocation(intervals=320),
                                        solver=SolverOptions(estimate_error=False), build_strips=False)
    assert result.solver.status == "Solve_Succeeded"
    assert result.solver.extra["constraint_violation"] < 1e-10
    coarse = bistrip.presets.solve_mode(6, build_strips=False)
    assert _true_error(coarse, result) <= coarse.field_error


def test_options_outside_the_documented_range_are_refused():
    preset = bistrip.MODES[2]
    for bad in (0, 10, 2.5):
        with pytest.raises(SpecError, match="degree"):
            bistrip.solve_bistrip(preset.applied_force, collocation=Collocation(degree=bad))
    with pytest.raises(SpecError, match="intervals.*to 640"):
        bistrip.solve_bistrip(preset.applied_force, collocation=Collocation(intervals=1000))
    with pytest.raises(SpecError, match="intervals"):
        bistrip.solve_bistrip(preset.applied_force, collocation=Collocation(intervals=3))
    with pytest.raises(SpecError, match="tol"):
        bistrip.solve_bistrip(preset.applied_force, solver=SolverOptions(tol=-1.0))
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   collocation=Collocation(intervals=4, grading=0.5),
                                   build_strips=False)
    assert result.field_error is not None  # the smallest mesh solves, with an honest (large) bound


def test_torsion_flags_use_the_accuracy():
    """Modes 2 and 5 are torsion-free within their accuracy (τ ~ 1e-16 is no sign change); mode 6 changes sign."""
    for number, changes, free in ((2, False, True), (5, False, True), (6, True, False)):
        result = bistrip.presets.solve_mode(number, build_strips=False)
        assert result.report["torsion_changes_sign"] is changes, number
        assert result.report["torsion_free"] is free, number
        assert result.report["torsion_tolerance"] >= result.field_error


def test_cli_tol(capsys):
    import json

    assert main(["bistrip", "--mode", "2", "--tol", "1e-6", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["field_error"] <= 1e-6 and payload["report"]["accuracy"]["met"]
