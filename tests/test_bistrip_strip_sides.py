"""The bistrip's strips against the geometry module's four configurations (symfold.bistrip.strips)."""
import numpy as np
import pytest

from symfold.bistrip.model import CURVATURE, TORSION
from symfold.bistrip.presets import solve_mode
from symfold.bistrip.regular import kinematics, regular_states_at
from symfold.bistrip.strips import build_and_test_strips
from symfold.geometry.fold import ALL_BRANCHES
from symfold.geometry.frenet import integrate_frenet


def _strips(result, flip=False):
    s = np.linspace(0.0, result.parameters.length, 81)
    X = result.states_at(s)
    alpha = kinematics(regular_states_at(result, s), result.parameters).alpha.T
    curve = integrate_frenet(s, lambda t: result.states_at(t)[CURVATURE], lambda t: result.states_at(t)[TORSION])
    # flip: the same crease with each strip's normal curvature of the other sign (αi -> -αi)
    _, _, report = build_and_test_strips(curve, X, -alpha if flip else alpha, result.parameters)
    return report["strips"]


@pytest.mark.parametrize("mode", [1, 2])
def test_the_strips_are_one_of_the_four_configurations_and_their_side_follows_the_normal_curvature(mode):
    """Modes 1 and 2 (both κni > 0 everywhere, so both the bistrip's strips and the geometry module's flanks
    exist): the flanks chosen from the strips' tangent planes (normal −sin αi D1 + cos αi D2, αi with the sign
    of κni) are the geometry module's flanks of one of its four configurations (Fig. 1b), each lying in that
    plane to round-off; with the normal curvatures' signs reversed the other σ of each side is chosen."""
    result = solve_mode(mode, build_strips=False)
    assert result.report["normal_curvature_changes_sign"] == [False, False]
    strips = _strips(result)
    configuration = tuple(v for entry in strips for v in (entry["sigma"], entry["delta"]))
    branches = [(b.sigma_left, b.delta_left, b.sigma_right, b.delta_right) for b in ALL_BRANCHES]
    assert configuration in branches
    assert all(entry["generator_off_tangent_plane"] < 1e-10 for entry in strips)
    flipped = _strips(result, flip=True)
    assert [entry["sigma"] for entry in flipped] == [-entry["sigma"] for entry in strips]
    assert tuple(v for entry in flipped for v in (entry["sigma"], entry["delta"])) in branches
    assert all(entry["generator_off_tangent_plane"] < 1e-10 for entry in flipped)
