"""Bistrip results accurate by default (issue 34): the default tolerance, its reporting, the error-bar formatting
and paths whose every point meets the tolerance.

Arbitrary loads solved as a user calls ``solve_bistrip`` (no ``nodes``, no ``tol``) meet
``accuracy.DEFAULT_TOL``, checked against the same solution on four times the chosen intervals; a fixed mesh
that misses it, or the mesh limit, is reported with ``accuracy.met`` False and the reason.
"""
import json

import numpy as np
import pytest

from symfold import bistrip
from symfold.bistrip import accuracy
from symfold.bistrip.accuracy import DEFAULT_TOL, START_INTERVALS, format_with_error, sample_stations
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.problem import BistripProblem
from symfold.cli import main
from symfold.numerics.strategy import Collocation, SolverOptions

#: loads a user might try (pinned, clamped and the paper's ends; forces and shortenings off the presets)
ARBITRARY = ({"ends": "pinned", "load": 0.73}, {"ends": "clamped", "load": -0.35},
             {"ends": "pinned", "shortening": 1.7}, {"applied_force": (0.06, -0.015, 0.0), "torsion_ends": "same"},
             pytest.param({"applied_force": (-0.05, 0.02, 0.01), "torsion_ends": "opposite"}, marks=pytest.mark.slow,
                          id="paper-end-layers"))


def _fourfold(result):
    """The same problem on 4 times the intervals, by two Newton refinements from the result."""
    current = result
    load = {} if result.ends == "paper" else {
        result.control: result.load if result.control == "load" else result.shortening}
    while current.solver.nodes < 4 * result.solver.nodes:
        current = bistrip.solve_bistrip(
            result.applied_force if result.ends == "paper" else None, result.torsion_ends, result.parameters,
            collocation=Collocation(intervals=2 * current.solver.nodes, grading=result.solver.extra["grading"]),
            solver=SolverOptions(method="newton", estimate_error=False), initial_guess=current, build_strips=False,
            continuation="never", ends=result.ends, **load)
    return current


def _true_error(result, reference):
    stations = sample_stations(result)
    a, b = result.states_at(stations), reference.states_at(stations)
    return float(max(np.max(np.abs(a[0] - b[0])), np.max(np.abs(a[2] - b[2]))))


def test_format_with_error_prints_the_digits_the_bound_supports():
    assert format_with_error(0.39812345678, 2.6e-7) == "0.3981235"
    assert format_with_error(0.39812345678, 0.014) == "0.40"
    assert format_with_error(-1.5, 0.3, sign=True) == "-1.5"
    assert format_with_error(123.4, 5.0) == "123"
    assert format_with_error(1234.0, 20.0) == "1230"
    assert format_with_error(2.0 / 3.0, None) == "0.666667"  # no bar: 6 significant digits
    assert format_with_error(2.0 / 3.0, 0.0) == "0.666667"
    assert format_with_error(2.0 / 3.0, 1e-30) == "0.666666666667"  # never more than 12 significant digits
    assert format_with_error(0.0, 1e-10, sign=True) == "+0.0000000000"
    assert format_with_error(float("nan"), 1e-3) == "nan"


@pytest.mark.parametrize("case", ARBITRARY, ids=lambda c: "-".join(str(v) for v in c.values()) if isinstance(c, dict)
                         else None)
def test_default_result_of_an_arbitrary_load_meets_the_default_tolerance(case):
    result = bistrip.solve_bistrip(build_strips=False, **case)
    report = result.report["accuracy"]
    assert report["met"] and report["tol"] == DEFAULT_TOL and report["reason"] == ""
    assert result.field_error <= DEFAULT_TOL and report["intervals"] == result.solver.nodes
    detail = result.field_error_detail  # the doubling starts at 8, or at 32 when 8 does not solve or persist
    first = detail["history"][0]["intervals"]
    assert first == START_INTERVALS or (detail["start_retry"]["intervals"] == START_INTERVALS
                                        and first == accuracy.START_RETRY * START_INTERVALS)
    reference = _fourfold(result)
    truth = _true_error(result, reference)
    assert truth <= result.field_error, (truth, result.field_error)
    # the printed end quantities' bounds hold too (against the same reference; 1e-10: the solver tolerance)
    for name, bound in result.field_error_detail["quantity_errors"].items():
        if name in accuracy.BOUNDED_QUANTITIES:
            difference = np.max(np.abs(np.asarray(getattr(result, name)) - np.asarray(getattr(reference, name))))
            assert difference <= bound + 1e-10, (name, difference, bound)


def test_a_fixed_mesh_that_misses_the_tolerance_says_so(capsys):
    """6 fixed intervals for N0 = (0.1, 0.01, 0): bound 1.9e-6 > 1e-6 (8 intervals meet it in the regular state,
    4.9e-7; Appendix B's state gave 2.2e-6 there), reported (Python, JSON, text), not hidden;
    the same load without --nodes (graded, chosen for the tolerance) meets it, from the CLI as from Python."""
    force = (0.1, 0.01, 0.0)
    fixed = bistrip.solve_bistrip(force, collocation=Collocation(intervals=6), build_strips=False)
    report = fixed.report["accuracy"]
    assert not report["met"] and fixed.field_error > DEFAULT_TOL and "fixed mesh of 6 intervals" in report["reason"]
    assert main(["bistrip", "--force", "0.1,0.01,0", "--nodes", "6", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["report"]["accuracy"]["met"] is False and payload["report"]["accuracy"]["reason"]
    assert main(["bistrip", "--force", "0.1,0.01,0", "--nodes", "6"]) == 0
    assert "NOT met" in capsys.readouterr().out
    assert main(["bistrip", "--force", "0.1,0.01,0", "--json"]) == 0  # the CLI's default is the library's
    payload = json.loads(capsys.readouterr().out)
    default = bistrip.solve_bistrip(force, build_strips=False)
    assert payload["report"]["accuracy"]["met"] and payload["report"]["accuracy"]["tol"] == DEFAULT_TOL
    assert payload["solver"]["nodes"] == default.solver.nodes and payload["field_error"] == default.field_error


def test_the_mesh_limit_is_reported(monkeypatch):
    monkeypatch.setattr(accuracy, "MAX_INTERVALS", 64)
    result = bistrip.solve_bistrip(None, ends="pinned", load=0.4, solver=SolverOptions(tol=1e-13), build_strips=False)
    report = result.report["accuracy"]
    assert not report["met"] and "mesh limit of 64" in report["reason"]
    assert result.field_error == report["field_error"] > 1e-13


def test_presets_keep_their_meshes_and_meet_the_default_tolerance():
    for number in (1, 2):
        preset = bistrip.MODES[number]
        result = bistrip.presets.solve_mode(number, build_strips=False)
        assert result.solver.nodes == preset.nodes
        assert result.report["accuracy"]["met"] and result.field_error <= DEFAULT_TOL


def test_summary_prints_field_error_beside_the_tolerance_and_bounded_digits():
    from symfold.bistrip.summary import result_lines

    result = bistrip.solve_bistrip(None, ends="pinned", load=0.73, build_strips=False)
    lines = result_lines(result)
    line = next(text for text in lines if text.startswith("  field_error"))
    assert f"{result.field_error:.2g}" in line and f"tol {DEFAULT_TOL:g} met" in line
    energy_error = result.field_error_detail["quantity_errors"]["energy"]
    assert f"stored energy {format_with_error(result.energy, energy_error)}" in "\n".join(lines)
    assert energy_error > 0


def test_help_states_the_library_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["bistrip", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"default {DEFAULT_TOL:g}" in text and f"doubled from {START_INTERVALS}" in text


def test_path_points_each_meet_the_tolerance_after_refinement():
    """A pinned shortening path on 8 intervals misses 1e-6 towards its end; those points are refined where they
    fail (re-solved on 16 or more intervals at their load) and every point then meets it; the path says the
    tolerance and its worst bound. With the mesh fixed (nodes alone) the same path reports the miss."""
    problem = BistripProblem.build(None, "same", None, "pinned", None, 2.0)
    path = trace_bistrip_path(problem, steps=4, collocation=Collocation(intervals=8),
                              solver=SolverOptions(tol=DEFAULT_TOL), compare_direct=False,
                              with_stability=False, unload=True)
    report = path.accuracy
    assert path.unloading and all(p.field_error is not None and p.field_error <= DEFAULT_TOL for p in path.unloading)
    assert report["worst_field_error"] >= max(p.field_error for p in path.unloading)
    assert report["met"] and report["tol"] == DEFAULT_TOL and report["refined_points"] >= 1
    assert report["finest_intervals"] >= 16 and path.points[-1].intervals >= 16 and path.points[0].intervals == 8
    bounds = [point.field_error for point in path.points]
    assert all(b is not None and b <= DEFAULT_TOL for b in bounds)
    assert report["worst_field_error"] == max(bounds + [p.field_error for p in path.unloading])
    assert len(path.points[-1].s) == path.points[-1].intervals + 1  # the refined point's own fields
    payload = json.loads(path.to_json())
    assert payload["accuracy"]["tol"] == DEFAULT_TOL and payload["points"][-1]["field_error"] == bounds[-1]
    fixed = trace_bistrip_path(problem, steps=4, collocation=Collocation(intervals=8), compare_direct=False,
                               with_stability=False)
    assert not fixed.accuracy["met"] and "fixed mesh of 8 intervals" in fixed.accuracy["reason"]
    assert fixed.accuracy["worst_field_error"] > DEFAULT_TOL
