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


def test_the_mesh_doubling_gives_up_when_the_observed_order_cannot_reach_the_tolerance():
    """Load 9's second route: the differences between doubled meshes fall at order 2.2-3.3 (0.25, 0.053,
    0.0067, 6.7e-4 on 24 ... 192 intervals), so 1e-6 would need about 2300 intervals: the doubling stops
    after 96 instead of solving 384. A history falling at order 8 is not given up, nor one of two doublings."""
    from symfold.bistrip.accuracy import MAX_INTERVALS, beyond_the_mesh_limit

    load_9 = [{"intervals": n, "difference": d} for n, d in ((24, 0.2472), (48, 0.05278), (96, 0.006666))]
    reason = beyond_the_mesh_limit(load_9, 1e-6)
    assert reason is not None and f"beyond the mesh limit of {MAX_INTERVALS}" in reason and "order 3" in reason
    assert beyond_the_mesh_limit(load_9[:2], 1e-6) is None
    fast = [{"intervals": n, "difference": d} for n, d in ((8, 1e-2), (16, 4e-5), (32, 1.6e-7))]
    assert beyond_the_mesh_limit(fast, 1e-9) is None
    assert beyond_the_mesh_limit(fast, 1e-15) is not None  # below what order 8 reaches by the mesh limit


def test_a_physical_reason_of_the_second_route_replaces_a_numerical_one_of_the_first():
    """The load's reason is the first route's when physical (a limit point), else the second route's."""
    from symfold.bistrip.solve import _with_second_route

    numerical = SolverError("could not step onto the branch", status="branch_switch_failed")
    limit = SolverError("turns back", status="turned_back")
    mesh = SolverError("not mesh-converged", status="not_mesh_converged")
    assert _with_second_route(numerical, mesh).status == "not_mesh_converged"
    assert _with_second_route(limit, mesh).status == "turned_back"
    assert _with_second_route(numerical, SolverError("x", status="corrector_failed")).status == "branch_switch_failed"
