"""``symfold fold`` in-process: the examples fold; bad input exits non-zero, names the field, writes nothing."""
import json
from pathlib import Path

import numpy as np
import pytest

from symfold.cli import main
from symfold.geometry import export, pattern

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
FILES = ("folded.obj", "flat.obj", "flat.svg", "folded.fold", "report.json")

GOOD = """\
title = "cli test"
[crease]
type = "curvature_torsion"
length = 10.0
curvature = {curvature}
torsion = 0.1
[left.interface]
type = "arc"
curvature = 0.2
{left_interface_extra}
[left.outer]
{left_outer}
[right.interface]
type = "arc"
curvature = -0.1
[right.outer]
type = "offset"
distance = 1.0
[mesh]
stations = 30
points_per_generator = 4
"""


def write_spec(folder, curvature="0.5", left_interface_extra="", left_outer='type = "offset"\ndistance = 1.0'):
    path = folder / "spec.toml"
    path.write_text(GOOD.format(curvature=curvature, left_interface_extra=left_interface_extra, left_outer=left_outer))
    return path


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".symfold-"))


@pytest.mark.parametrize("example, branches", [
    ("helical_crease", 4), ("degenerate_arcs", 4), ("sampled_crease", 2)])
def test_examples_fold(example, branches, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["fold", str(EXAMPLES / f"{example}.toml"), "--out", str(out), "--stations", "40",
                 "--points-per-generator", "6", "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    folders = sorted(p for p in out.iterdir() if p.is_dir())
    assert len(folders) == branches == len(report["branches"])
    assert (out / "configurations.png").stat().st_size > 10_000
    for folder in folders:
        for name in FILES:
            assert (folder / name).stat().st_size > 0, (folder, name)
        branch = json.loads((folder / "report.json").read_text())
        obj_vertices = sum(line.startswith("v ") for line in (folder / "folded.obj").read_text().splitlines())
        assert branch["branch"] == folder.name and branch["mesh"]["vertices"] == obj_vertices <= 2 * 40 * 6
        assert branch["fold"]["min_curvature_margin"] > 0
        fold = json.loads((folder / "folded.fold").read_text())
        assert fold["edges_assignment"].count("M") + fold["edges_assignment"].count("V") == 39
        assert fold["file_spec"] == 1.2 and "F" not in fold["edges_assignment"]
        # the SVG states the report's fold angle
        svg = (folder / "flat.svg").read_text()
        low, high = branch["mesh"]["crease_fold_angle_deg"]["min"], branch["mesh"]["crease_fold_angle_deg"]["max"]
        assert pattern.fold_angle_text(low, high) in svg
    assert report["crease"]["stations"] == 40
    assert leftovers(tmp_path) == []


def test_branch_option_and_existing_folder(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    spec = write_spec(tmp_path)
    assert main(["fold", str(spec), "--out", str(out), "--branch", "sL-1_dL+1_sR+1_dR+1", "--no-figure"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "sL-1_dL+1_sR+1_dR+1"]
    assert "isometry error" in capsys.readouterr().out
    code = main(["fold", str(spec), "--out", str(out), "--branch", "sL+1_dL+1_sR+1_dR+1"])
    assert code == 2
    assert "--branch: unknown branch 'sL+1_dL+1_sR+1_dR+1'" in capsys.readouterr().err


def test_pdf_glue_tabs_and_tick_spacing(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["fold", str(EXAMPLES / "degenerate_arcs.toml"), "--out", str(out), "--stations", "40",
                 "--points-per-generator", "6", "--no-figure", "--pdf", "--glue-tabs", "--tick-spacing", "20",
                 "--branch", "sL+1_dL-1_sR-1_dR-1", "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    folder = out / "sL+1_dL-1_sR-1_dR-1"
    assert (folder / "flat.pdf").read_bytes().startswith(b"%PDF") and str(folder / "flat.pdf") in report["files"]
    svg = (folder / "flat.svg").read_text()
    assert svg.count('class="tab"') >= 5 and "every 20 mm of crease arclength, numbered 0–6" in svg
    branch = report["branches"]["sL+1_dL-1_sR-1_dR-1"]["mesh"]
    assert branch["coincident_flanks"] and branch["face_orders"] > 0
    assert main(["fold", str(EXAMPLES / "degenerate_arcs.toml"), "--out", str(tmp_path / "one"), "--stations", "20",
                 "--no-figure", "--pdf", "--paper", "none"]) == 0


@pytest.mark.parametrize("option, value, message", [
    ("--paper", "B5", "--paper: must be one of A4, A3, letter, got 'B5'"),
    ("--tick-spacing", "-3", "--tick-spacing: must be positive"),
    ("--tick-spacing", "nan", "--tick-spacing: must be a finite number")])
def test_bad_pattern_options_are_named(option, value, message, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["fold", str(write_spec(tmp_path)), "--out", str(out), "--no-figure", "--pdf", option, value])
    assert code == 2 and message in capsys.readouterr().err
    assert not out.exists() and leftovers(tmp_path) == []


BAD = {
    "curvature below geodesic curvature": (dict(curvature="0.15"), "left.interface at s = 0: the crease curvature"),
    "inflection": (dict(curvature='"cos(s/2)"'), "crease.curvature at s = 3.14159: the crease has an inflection"),
    "length mismatch": (dict(left_interface_extra="length = 8.0"), "left.interface.length: interface length 8"),
    "non-finite number": (dict(curvature="nan"), "crease.curvature: must be a finite number"),
    "non-finite expression": (dict(curvature='"0.5 + 1/(s - 4)"'), "crease.curvature: '0.5 + 1/(s - 4)' is not finite"),
    "unreachable outer boundary": (
        dict(left_outer='type = "segment"\nlength = 10.0\nstart = [0.0, -3.0]'),
        "left.outer: no generator of the left flank reaches the outer boundary"),
    "offset beyond radius of curvature": (dict(left_outer='type = "offset"\ndistance = 5.0'),
                                          "left.outer.distance at s = 0: offset distance 5 reaches the centre"),
    "missing field": (dict(left_outer='distance = 1.0'), "left.outer.type: missing required field"),
    "unknown key": (dict(left_interface_extra="radius = 3.0"), "left.interface.radius: unknown key"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_fails_cleanly(case, tmp_path, capsys):
    changes, message = BAD[case]
    spec = write_spec(tmp_path, **changes)
    out = tmp_path / "out"
    code = main(["fold", str(spec), "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2
    assert message in captured.err, captured.err
    assert not out.exists() and leftovers(tmp_path) == []
    # --json gives the same error as an object
    code = main(["fold", str(spec), "--out", str(out), "--json"])
    payload = json.loads(capsys.readouterr().out)
    assert code == 2 and message.split(": ")[-1][:20] in payload["message"] and "field" in payload
    assert not out.exists()


def test_malformed_toml_and_missing_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[crease\nlength = 3\n")
    assert main(["fold", str(bad), "--out", str(tmp_path / "out")]) == 2
    assert "spec: bad.toml is not valid TOML" in capsys.readouterr().err
    assert main(["fold", str(tmp_path / "none.toml"), "--out", str(tmp_path / "out")]) == 2
    assert "spec: file not found" in capsys.readouterr().err
    assert main(["fold", str(write_spec(tmp_path)), "--out", str(tmp_path / "out"), "--stations", "2"]) == 2
    assert "--stations: must be an integer from 3 to" in capsys.readouterr().err
    assert not (tmp_path / "out").exists() and leftovers(tmp_path) == []


def test_failure_while_writing_leaves_nothing(tmp_path, monkeypatch, capsys):
    calls = []
    original = export.write_fold

    def failing(origami, path, unit="mm"):
        calls.append(path)
        if len(calls) == 2:
            raise OSError("disk full")
        return original(origami, path, unit)

    monkeypatch.setattr(export, "write_fold", failing)
    out = tmp_path / "out"
    assert main(["fold", str(write_spec(tmp_path)), "--out", str(out), "--no-figure"]) == 2
    assert "--out: cannot write" in capsys.readouterr().err  # an error naming the option, not a traceback
    assert len(calls) == 2 and not out.exists() and leftovers(tmp_path) == []
    out.mkdir()
    (out / "old.txt").write_text("old")
    calls.clear()
    assert main(["fold", str(write_spec(tmp_path)), "--out", str(out), "--no-figure"]) == 2
    assert sorted(p.name for p in out.iterdir()) == ["old.txt"] and leftovers(tmp_path) == []


def test_python_api_matches_the_files(tmp_path):
    import symfold

    results = symfold.fold_spec(str(write_spec(tmp_path)))
    assert [r.name for r in results.branches] == [
        "sL+1_dL-1_sR+1_dR+1", "sL+1_dL-1_sR-1_dR-1", "sL-1_dL+1_sR+1_dR+1", "sL-1_dL+1_sR-1_dR-1"]
    written = symfold.write_results(results, tmp_path / "api", figure=False)
    assert len(written) == 4 * len(FILES)
    first = results.branches[0]
    vertices = np.array([[float(v) for v in line.split()[1:]]
                         for line in (tmp_path / "api" / first.name / "folded.obj").read_text().splitlines()
                         if line.startswith("v ")])
    left = first.origami.left
    kept = np.ones(left.vertices.shape[:2], dtype=bool)
    kept[left.length_used == 0, 1:] = False  # a zero-length generator keeps its crease point only
    assert np.allclose(vertices[:kept.sum()], left.vertices[kept], atol=1e-9)
    assert json.loads(results.to_json())["branches"][first.name]["branch"] == first.name


@pytest.mark.slow
def test_reproduce_section(tmp_path):
    from symfold.reproduce.geometry import reproduce_section

    section = reproduce_section(tmp_path, show_progress=False)
    for name in section["files"]:
        assert (tmp_path / name).stat().st_size > 10_000
    assert set(section["files"]) == {"geometry/four_configurations.png", "geometry/degenerate_case.png"}
    assert "| branch (σL, δL, σR, δR) |" in section["markdown"]
    modes = [m["mode"] for m in section["degenerate_modes"].values()]
    assert sorted(modes) == ["overlaid", "overlaid", "symmetric", "symmetric"]
    orders = [row["observed_order"] for row in section["isometry_convergence"][1:]]
    assert abs(orders[-1] - 3.0) < 0.2


def test_reproduce_runs_one_worker_per_usable_core(monkeypatch):
    """The cores a sweep's or reproduce's workers may use: this process's affinity, else all; at least one."""
    import os

    from symfold.reproduce import usable_cores

    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 3, 5}, raising=False)
    assert usable_cores() == 3

    def unknown(pid):
        raise OSError("no affinity here")

    monkeypatch.setattr(os, "sched_getaffinity", unknown, raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 4)
    assert usable_cores() == 4
    monkeypatch.setattr(os, "cpu_count", lambda: None)
    assert usable_cores() == 1
