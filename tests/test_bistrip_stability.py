"""Stability of pinned and clamped bistrip equilibria in the regular state (symfold.bistrip.stability)."""
import pytest

from symfold import bistrip
from symfold.bistrip.stability import stability
from symfold.numerics.strategy import Collocation, SolverOptions

MESH = {"nodes": 12, "grading": 0.5}  # stability()'s mesh keywords
COLLOCATION = Collocation(intervals=12, grading=0.5)  # the same mesh for solve_bistrip


@pytest.mark.parametrize("ends, load, index", [("pinned", 0.3, 0), ("pinned", -1.0, 1), ("pinned", -4.0, 2),
                                               ("clamped", 0.3, 0), ("clamped", -1.0, 0)])
def test_the_regular_verdict_is_the_appendix_verdict_where_both_normal_curvatures_are_positive(ends, load, index):
    """Where both κni > 0 the energy NLP in (θ, θ′, τ) and Appendix B's in (κ, κ′, τ) are the same potential in
    two coordinates: the same Morse index (measured: 0 for compression, 1 and 2 for the pinned pair in tension),
    both polishing the rod-BVP solution to a stationary point."""
    result = bistrip.solve_bistrip(None, ends=ends, load=load, build_strips=False, collocation=COLLOCATION)
    assert result.report["normal_curvature_changes_sign"] == [False, False]
    regular, appendix = stability(result, **MESH), stability(result, **MESH, state="appendix")
    assert regular["state"] == "regular" and appendix["state"] == "appendix"
    assert regular["morse_index"] == appendix["morse_index"] == index
    assert regular["stable"] is (index == 0)
    for verdict in (regular, appendix):
        assert verdict["stationarity_residual"] < 1e-10 and verdict["polish_step"] < 1e-6


def test_an_unknown_state_is_refused():
    from symfold.errors import SpecError

    result = bistrip.solve_bistrip(None, ends="pinned", load=0.3, build_strips=False, collocation=COLLOCATION)
    with pytest.raises(SpecError, match="state"):
        stability(result, **MESH, state="kappa")


def test_pinned_and_clamped_ends_approach_the_flat_state_without_crossing_it():
    """The mirror pair with a nearly flat rest state (K = 0.03, L = π/κg, unloaded θ = −2.556): a pinned
    tension P = −5 brings θ to within 0.04 of −π everywhere, clamped −5 and +5 within 0.13 and 0.23, and none
    crosses it (the flat state is the straightest crease the rigid strips allow; docs/bistrip.md, "Paths")."""
    import numpy as np

    from symfold.bistrip.model import BistripParameters
    from symfold.bistrip.regular import regular_states_at

    parameters = BistripParameters(length=10.47, crease_stiffness=0.03)
    stations = np.linspace(0.0, parameters.length, 801)
    for ends, load, closest in (("pinned", -5.0, 0.04), ("clamped", -5.0, 0.13), ("clamped", 5.0, 0.23)):
        result = bistrip.solve_bistrip(None, ends=ends, load=load, parameters=parameters,
                                       collocation=Collocation(intervals=24, grading=0.5),
                                       solver=SolverOptions(estimate_error=False), build_strips=False)
        fold = regular_states_at(result, stations)[0]
        assert not result.report.get("flat_crossings"), (ends, load)
        assert np.all(fold > -np.pi) and np.all(fold < -2.1), (ends, load, fold.min(), fold.max())
        assert fold.min() < -np.pi + closest, (ends, load, fold.min())
        assert stability(result, nodes=24, grading=0.5)["morse_index"] is not None
