"""Every branch at a load (symfold.bistrip.branches): deflated Newton on the bistrip collocation system."""
import json

import numpy as np
import pytest

from symfold.bistrip.branches import bistrip_branches
from symfold.bistrip.guess import InitialGuess
from symfold.bistrip.model import CURVATURE, TORSION
from symfold.bistrip.presets import MODES, solve_mode
from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.summary import branches_lines
from symfold.bistrip.transcription import solve_options
from symfold.cli import main
from symfold.numerics.strategy import SolverOptions


def _branches(number, **options):
    """The branches at mode ``number``'s load, searched from the default (uniform) guess, not the preset's."""
    preset = MODES[number]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    checked = solve_options(preset.nodes, preset.degree, grading=preset.grading)
    return bistrip_branches(problem, checked, InitialGuess(), **options)


def _distance_to_preset(branch, preset_result):
    X = branch.result.states_at(preset_result.s)
    return float(max(np.max(np.abs(X[CURVATURE] - preset_result.curvature)),
                     np.max(np.abs(X[TORSION] - preset_result.torsion))))


@pytest.mark.parametrize("number, shapes", [
    (3, ()),  # the direct solve from the uniform guess is mode 3 itself
    (4, (("torsion -0.2", {"torsion": -0.2}),)),  # the direct solve lands elsewhere; deflation finds mode 4
    pytest.param(6, (), marks=pytest.mark.slow),
])
def test_fig6_modes_are_among_the_branches_at_their_loads(number, shapes):
    found = _branches(number, continuation_starts=False, shapes=shapes)
    preset = solve_mode(number, solver=SolverOptions(estimate_error=False))
    distances = [_distance_to_preset(branch, preset) for branch in found.branches]
    assert min(distances) < 1e-6, distances
    # every listed branch solves the collocation equations, and the listed ones are distinct
    for branch in found.branches:
        assert branch.result.solver.success and branch.field_error < 1e-2
    assert found.default_index == 0 and found.branches[0].default and found.default_route == "direct solve"
    for i, a in enumerate(found.branches):
        for b in found.branches[i + 1:]:
            assert _distance_to_preset(a, b.result) > 1e-4
    text = "\n".join(branches_lines(found))
    assert f"{len(found.branches)} distinct equilibria" in text and "returns): branch 0, reached by the direct" in text
    if number == 4:  # the default (direct solve) is another equilibrium than mode 4, found by deflation (in the
        # regular state the deflated solve from the initial guess itself reaches it, before the torsion shape)
        assert len(found.branches) >= 2 and distances[0] > 0.1 and found.branches[np.argmin(distances)].origin \
            in ("initial guess", "torsion -0.2")


def test_cli_lists_the_branches_with_stability_for_pinned_ends(capsys):
    assert main(["bistrip", "--ends", "pinned", "--load", "0.3", "--nodes", "8", "--all-branches", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["branches"] and payload["default_index"] == 0
    first = payload["branches"][0]
    assert first["default"] and first["stable"] is True and first["morse_index"] == 0
    assert len(first["end_moments"]) == 2 and np.isfinite(first["energy"])
    assert all(branch["stable"] in (True, False) for branch in payload["branches"])
    # the torsional shapes deflation converges to on 8 intervals do not persist on 16: counted, not listed
    assert all(entry["reason"] for entry in payload["rejected"])
    for branch in payload["branches"]:
        assert branch["field_error"] <= 1e-2 * (max(map(abs, branch["curvature_range"]))
                                                + max(map(abs, branch["torsion_range"])))
