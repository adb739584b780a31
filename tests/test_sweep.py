"""symfold sweep: the table, failing points as rows, the store (resume after a kill), serial == Dask."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import symfold
from symfold.bistrip.accuracy import DEFAULT_TOL
from symfold.errors import SpecError
from symfold.sweep import parse_sweep, run_sweep
from symfold.sweep.engine import round_up

#: cheap points: the circular mode (its generic guess is its exact shape) to 1e-3 (meshes of 2 and 4 intervals)
CHEAP = {"target": "buckle", "chain": 2, "options": {"mode": "circular", "tol": 1e-3},
         "grid": {"arc_angle": [60.0, 90.0, 120.0, 150.0]}}


def _table(result):
    return [(r["index"], r["inputs"], r["outputs"], r["errors"], r["status"], r["error"]) for r in result.rows]


def test_spec_errors_name_the_field():
    for data, field in [({"grid": {"mode": ["x"]}}, "target"), ({"target": "knit", "grid": {}}, "target"),
                        ({"target": "buckle", "grid": {"width": [1.0]}}, "grid.width"),
                        ({"target": "buckle", "options": {"tol": 1e-6}}, "grid"),
                        ({"target": "buckle", "grid": {"mode": []}}, "grid.mode"),
                        ({"target": "buckle", "grid": {"mode": ["overlaid"]}, "chain": 0}, "chain"),
                        ({"target": "buckle", "points": [{"arc_angle": [[1]]}]}, "points[0].arc_angle")]:
        with pytest.raises(SpecError) as raised:
            parse_sweep(data)
        assert raised.value.field == field, (data, raised.value)


def test_grid_order_keys_and_duplicates():
    spec = parse_sweep({"target": "bistrip", "options": {"ends": "pinned"},
                        "grid": {"crease-stiffness": [0.5, 1.0], "load": [0.1, 0.2, 0.3]},
                        "points": [{"crease_stiffness": 0.5, "load": 0.1}]})
    assert len(spec.points) == 6  # the explicit point repeats the grid's first: listed once
    assert [p.options["load"] for p in spec.points[:3]] == [0.1, 0.2, 0.3]  # the first option varies slowest
    assert spec.swept == ("crease_stiffness", "load")
    assert len({p.key for p in spec.points}) == 6


def test_error_bars_rounded_up_to_four_digits():
    assert round_up(9.931593812082025e-08) == round_up(9.931593812082026e-08) == 9.932e-08
    assert round_up(1e-6) == 1e-6 and round_up(None) is None and round_up(2.00001e-3) == 2.001e-3


def test_serial_sweep_table_failing_point_and_complete_rerun(tmp_path):
    data = dict(CHEAP, grid={"arc_angle": [90.0, 0.0, 120.0]})
    result = symfold.sweep(data, out=tmp_path, workers=0)
    assert (result.points, result.computed, result.failed) == (3, 3, 1)
    good, bad = result.rows[0], result.rows[1]
    assert bad["status"] == "input_error" and "arc_angle" in bad["error"] and bad["outputs"]["load_coefficient"] is None
    # the circular mode's closed form 2θ/(π(2 sin(θ/2) − θ cos(θ/2))) (docs/buckling.md), within the bound
    import math

    theta = math.pi / 2
    exact = 2 * theta / (math.pi * (2 * math.sin(theta / 2) - theta * math.cos(theta / 2)))
    assert abs(good["outputs"]["load_coefficient"] - exact) <= good["errors"]["load_coefficient_error"]
    lines = (tmp_path / "results.csv").read_text().splitlines()
    assert len(lines) == 4 and lines[0].startswith("index,key,arc_angle")
    assert len((tmp_path / "results.jsonl").read_text().splitlines()) == 3
    assert (tmp_path / "load_coefficient_vs_arc_angle.png").stat().st_size > 1000
    again = run_sweep(data, tmp_path, workers=0)
    assert again.computed == 0 and _table(again) == _table(result)


@pytest.mark.xdist_group("dask")
def test_two_dask_workers_give_the_serial_table(tmp_path):
    pytest.importorskip("distributed")
    serial = run_sweep(CHEAP, tmp_path / "serial", workers=0, figures=False)
    parallel = run_sweep(CHEAP, tmp_path / "dask", workers=2, figures=False)
    assert parallel.workers == 2 and parallel.computed == 4
    assert _table(parallel) == _table(serial)
    pids = {json.loads(line)["key"]: None for line in (tmp_path / "dask" / "results.jsonl").read_text().splitlines()}
    records = [json.loads((tmp_path / "dask" / "points" / f"{k}.json").read_text()) for k in pids]
    assert len({r["computed_by"] for r in records}) == 2  # two chains of two, one per worker
    assert os.getpid() not in {r["computed_by"] for r in records}


def test_killed_sweep_resumes_without_recomputing(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('target = "buckle"\nchain = 1\n[options]\nmode = "circular"\nnodes = 8\n'
                     "[grid]\narc_angle = [60.0, 75.0, 90.0, 105.0, 120.0, 135.0]\n")
    out = tmp_path / "out"
    command = [sys.executable, "-m", "symfold.cli", "sweep", str(sweep), "--out", str(out), "--serial", "--quiet"]
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and child.poll() is None:
        if len(list((out / "points").glob("[!.]*.json"))) >= 2:
            break
        time.sleep(0.05)
    child.send_signal(signal.SIGKILL)
    child.wait()
    before = {p.name: p.read_text() for p in (out / "points").glob("[!.]*.json")}
    assert 2 <= len(before) < 6, "the sweep was not killed mid-run"
    rerun = subprocess.run(command[:-1] + ["--json"], capture_output=True, text=True, check=True)
    summary = json.loads(rerun.stdout)
    assert summary["computed"] == 6 - len(before)  # no point computed twice
    assert sorted(r["index"] for r in summary["rows"]) == list(range(6))  # no row lost or duplicated
    assert all(r["error"] is None for r in summary["rows"])
    assert all((out / "points" / name).read_text() == text for name, text in before.items())


def test_cli_json_help_and_bad_field(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('target = "buckle"\n[grid]\nwidth = [1.0]\n')
    command = [sys.executable, "-m", "symfold.cli", "sweep", str(bad), "--out", str(tmp_path / "o"), "--json"]
    run = subprocess.run(command, capture_output=True, text=True)
    assert run.returncode == 2 and json.loads(run.stdout)["field"] == "grid.width"
    assert not (tmp_path / "o").exists()
    helped = subprocess.run([sys.executable, "-m", "symfold.cli", "sweep", "--help"], capture_output=True, text=True)
    assert helped.returncode == 0 and "--scheduler" in helped.stdout and "Resumable" in helped.stdout


def test_bistrip_loads_share_one_chain_and_process(tmp_path):
    data = {"target": "bistrip", "options": {"ends": "pinned"}, "grid": {"load": [0.2, 0.4]}}
    result = run_sweep(data, tmp_path, workers=0, figures=False)
    first, second = result.rows
    assert first["error"] is None and second["error"] is None
    assert second["outputs"]["end_displacement"] > first["outputs"]["end_displacement"] > 0
    assert 0 < first["errors"]["field_error"] <= DEFAULT_TOL  # the bistrip's default accuracy
    records = [json.loads((tmp_path / "points" / f"{r['key']}.json").read_text()) for r in result.rows]
    assert records[0]["computed_by"] == records[1]["computed_by"] == os.getpid()


def test_a_curve_file_content_is_part_of_the_key(tmp_path):
    curve = tmp_path / "c.toml"
    curve.write_text('[curve]\ntype = "curvature"\ncurvature = 0.02\nlength = 100.0\n')
    sweep = tmp_path / "s.toml"
    sweep.write_text('target = "buckle"\n[grid]\ncurve = ["c.toml"]\nmode = ["overlaid", "symmetric"]\n')
    before = [p.key for p in symfold.sweep.load_sweep(sweep).points]
    curve.write_text('[curve]\ntype = "curvature"\ncurvature = 0.02\nlength = 120.0\n')
    after = [p.key for p in symfold.sweep.load_sweep(sweep).points]
    assert len(set(before) | set(after)) == 4


def test_path_target_agrees_with_critical_load(tmp_path):
    data = {"target": "path", "options": {"mode": "symmetric", "steps": 4, "intervals": 20}, "points": [{}]}
    row = run_sweep(data, tmp_path, workers=0, figures=False).rows[0]
    assert row["error"] is None and row["outputs"]["bifurcations"] == 1
    reference = symfold.critical_load("symmetric", solver=symfold.SolverOptions(tol=1e-8))
    bar = row["errors"]["critical_load_coefficient_error"] + reference.load_coefficient_error
    assert abs(row["outputs"]["critical_load_coefficient"] - reference.load_coefficient) <= bar


@pytest.mark.xdist_group("dask")
def test_a_chain_whose_worker_fails_gives_error_rows_and_is_retried(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    from symfold.sweep import engine

    def dies(*args, **kwargs):
        raise RuntimeError("the worker process died")

    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster:
        monkeypatch.setattr(engine, "run_chain", dies)  # threads in this process: the patch reaches the worker
        result = run_sweep(CHEAP, tmp_path, scheduler=cluster.scheduler_address, figures=False)
    assert result.computed == 0 and result.failed == 4
    assert {r["status"] for r in result.rows} == {"worker_lost"} and "died" in result.rows[0]["error"]
    monkeypatch.undo()
    again = run_sweep(CHEAP, tmp_path, workers=0, figures=False)
    assert again.computed == 4 and again.failed == 0


def test_chains_are_dealt_to_workers_in_equal_shares_one_mesh_on_few_workers():
    from symfold.sweep import engine

    assert engine._worker_slots(["overlaid"] * 2, 2) == [0, 1]  # one mesh: still both workers
    slots = engine._worker_slots(["overlaid", "symmetric"] * 13, 2)  # two meshes, interleaved: one worker each
    assert {slots[k] for k in range(0, 26, 2)} == {0} and {slots[k] for k in range(1, 26, 2)} == {1}
    slots = engine._worker_slots(list("abacbcab"), 3)
    assert sorted(slots.count(w) for w in range(3)) == [2, 3, 3]
    assert engine._worker_slots(None, 2) is None and engine._worker_slots(["a"], 0) is None


def test_a_worker_whose_share_is_done_takes_the_last_chain_of_the_longest_share():
    from symfold.sweep import engine

    queues = [[0, 1], [2, 3, 4, 5]]
    assert engine._next_task(queues, 0) == 0  # its own share first, in order
    assert engine._next_task(queues, 0) == 1
    assert engine._next_task(queues, 0) == 5  # then the end of the longest share; its owner keeps the head
    assert engine._next_task(queues, 1) == 2
    assert queues == [[], [3, 4]]
    assert [engine._next_task(queues, 0), engine._next_task(queues, 0), engine._next_task(queues, 1)] == [4, 3, None]
