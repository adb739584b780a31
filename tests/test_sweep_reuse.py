"""A sweep's reuse: each point of a chain starts from the one before it (buckling's ChainStart), within the bounds
of the points solved alone, and the same table serially and on two Dask workers."""
import numpy as np
import pytest

from symfold.mechanics import buckling
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.sweep import run_sweep

#: two chains of two overlaid points (the mode whose start the chain changes), a loose tolerance to stay cheap
CHAINED = {"target": "buckle", "chain": 2, "options": {"mode": "overlaid", "tol": 1e-5},
           "grid": {"arc_angle": [90.0, 100.0, 120.0, 130.0]}}


def _table(result):
    return [(r["index"], r["inputs"], r["outputs"], r["errors"], r["status"], r["error"]) for r in result.rows]


def test_chain_start_keeps_each_load_within_the_bounds():
    start = buckling.ChainStart()
    for angle in (100.0, 110.0, 120.0):
        alone = buckling.critical_load("symmetric", angle, solver=SolverOptions(tol=1e-5))
        chained = buckling.critical_load("symmetric", angle, solver=SolverOptions(tol=1e-5), chain_start=start)
        assert chained.tolerance_met
        bar = alone.load_coefficient_error + chained.load_coefficient_error
        assert abs(chained.load_coefficient - alone.load_coefficient) <= bar, angle
    assert start.meshes and start.shortening > 0 and set(start.meshes) <= set(start.creases)
    # the chain's next point starts at the last mesh / 4 (the three meshes of its estimate), not at 2 intervals
    last = start.meshes[-1]
    following = buckling.critical_load("symmetric", 125.0, solver=SolverOptions(tol=1e-5),
                                         chain_start=start)
    assert following.mesh_study[0]["intervals"] == max(buckling.start_intervals(3), last // 4)
    # the crease of a mesh the last two points both solved is extrapolated from them, not only rescaled
    assert start.before and set(start.before) <= set(start.meshes) & set(start.creases)


def test_the_extrapolated_crease_of_two_equal_points_is_the_rescaled_one():
    nlp = buckling.build_crease_nlp("overlaid", 120.0, collocation=Collocation(intervals=8))
    w = buckling.solve_shortening(nlp, 1e-4).w
    assert np.allclose(nlp.extrapolated(w, w, 0.9, 0.9), nlp.rescaled(w, 0.9), rtol=0.0, atol=1e-12)


@pytest.mark.xdist_group("dask")
def test_chained_points_give_the_serial_table_on_two_workers(tmp_path):
    pytest.importorskip("distributed")
    tables = [run_sweep(CHAINED, tmp_path / str(n), workers=n, figures=False) for n in (0, 2)]
    assert tables[0].failed == 0 and tables[1].workers == 2
    assert _table(tables[1]) == _table(tables[0])  # bit for bit: each chain's starts are fixed by the chain alone


def test_bistrip_loads_continue_from_the_previous_load(tmp_path):
    loads = {"target": "bistrip", "options": {"ends": "pinned"}, "grid": {"load": [0.2, 0.3, 0.4]}}
    warm = run_sweep(loads, tmp_path / "warm", workers=0, figures=False)
    cold = run_sweep(dict(loads, warm_start=False), tmp_path / "cold", workers=0, figures=False)
    assert warm.failed == cold.failed == 0
    assert {r["key"] for r in warm.rows}.isdisjoint(r["key"] for r in cold.rows)  # the start is part of the key
    for w, c in zip(warm.rows, cold.rows):
        bar = w["errors"]["field_error"] + c["errors"]["field_error"]
        assert abs(w["outputs"]["curvature_max"] - c["outputs"]["curvature_max"]) <= bar


def test_a_bistrip_point_starts_from_the_previous_solution_of_its_family(monkeypatch):
    import symfold.bistrip
    from symfold.bistrip.model import BistripResult
    from symfold.sweep.targets import Bistrip

    solve, starts = symfold.bistrip.solve_bistrip, []

    def spy(*args, **kwargs):
        starts.append(type(kwargs.get("initial_guess")).__name__)
        return solve(*args, **kwargs)

    monkeypatch.setattr(symfold.bistrip, "solve_bistrip", spy)
    state = {}
    for options in ({"ends": "pinned", "load": 0.2}, {"ends": "pinned", "load": 0.3},
                    {"ends": "pinned", "load": 0.3, "guess_torsion": 0.1}):  # another guess: another family
        Bistrip.solve(options, state=state)
    assert starts == ["InitialGuess", BistripResult.__name__, "InitialGuess"]
    assert isinstance(state["bistrip"][1], BistripResult)


def test_warm_start_must_be_a_boolean():
    from symfold.errors import SpecError
    from symfold.sweep import parse_sweep

    with pytest.raises(SpecError) as raised:
        parse_sweep(dict(CHAINED, warm_start="yes"))
    assert raised.value.field == "warm_start"


def test_chains_are_cut_from_all_points_before_the_stored_ones_are_left_out():
    from symfold.sweep import engine, parse_sweep

    spec = parse_sweep(CHAINED)  # chains of two: (90, 100), (120, 130)
    stored = {spec.points[0].key, spec.points[2].key}
    missing = {p.key for p in spec.points} - stored
    chains = engine.chains(spec, spec.points, keep=missing)
    assert [[p.options["arc_angle"] for p in chain] for chain in chains] == [[100.0], [130.0]]
