"""The second route of solve_bistrip: the straight load line from the paper's mode 2 (symfold.bistrip.reach)."""
import numpy as np
import pytest

from symfold.bistrip.problem import BistripProblem
from symfold.bistrip.reach import ANCHOR_MESH, reach_from_anchor
from symfold.bistrip.transcription import solve_options
from symfold.errors import SolverError


def _options():
    return solve_options(ANCHOR_MESH["nodes"], 5, "legendre", "ipopt", "zero", 1e-10, 300, 0.0, ANCHOR_MESH["grading"])


@pytest.mark.slow
def test_the_second_route_reaches_load_9_of_the_random_set():
    """Load 9 (N0 = (0.061, 0.074, -0.014), opposite torsion ends): the continuation from zero cannot step onto
    the crossing branch there; from mode 2 the load line arrives, at the load, with the balance law
    M(L) - M(0) = -c x N from the state alone."""
    force = (0.061, 0.074, -0.014)
    result = reach_from_anchor(BistripProblem.build(force, "opposite"), solver_options=_options())
    assert result.solver.extra["route"] == "from_mode_2"
    assert np.allclose(result.problem.applied_force, force)
    assert np.allclose(result.states()[5:8, 0], force, atol=1e-9)  # N(0) = N0 in the crease frame
    gap = result.end_moments[1] - result.end_moments[0] + np.cross(result.end_to_end, result.force_fixed)
    assert np.max(np.abs(gap)) < 1e-6


def test_the_second_route_is_for_the_papers_ends_only():
    with pytest.raises(SolverError) as failure:
        reach_from_anchor(BistripProblem.build(ends="pinned", load=0.1), solver_options=_options())
    assert failure.value.status == "not_applicable"
