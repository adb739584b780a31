"""origami_simulator.fold (``symfold fold --fold-flavor origami-simulator``): the folded.fold sheet with the
assignments Origami Simulator knows (U, V, M, B, F, C), the same vertices, faces and fold angles, read alike by
the npm ``fold`` library where node has it."""
import argparse
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from symfold.cli import main
from symfold.cli.commands import fold as fold_command
from symfold.geometry import export
from symfold.geometry.pipeline import FILES, fold_spec
from symfold.geometry.spec import load_spec

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SUMMARY_SCRIPT = Path(__file__).resolve().parent / "fold_js_summary.js"
KNOWN = {"U", "V", "M", "B", "F", "C"}  # the keys of the line table in Origami Simulator's js/model.js
FLAVOR = "origami-simulator"


@pytest.fixture(scope="module")
def helical():
    """The helical example on a small mesh: four configurations, one of each crease sign."""
    return fold_spec(load_spec(EXAMPLES / "helical_crease.toml").with_mesh(40, 6))


@pytest.fixture(scope="module")
def degenerate():
    """The degenerate arcs: two overlaid configurations (coincident flanks, faceOrders) and two symmetric."""
    return fold_spec(load_spec(EXAMPLES / "degenerate_arcs.toml").with_mesh(30, 5))


def _faces_of_edges(document):
    faces = {}
    for f, face in enumerate(document["faces_vertices"]):
        for k in range(3):
            faces.setdefault(tuple(sorted((face[k], face[(k + 1) % 3]))), []).append(f)
    return [faces[tuple(sorted(edge))] for edge in document["edges_vertices"]]


def _check_against_standard(origami, tmp_path):
    standard = json.loads(json.dumps(export.write_fold(origami, tmp_path / "folded.fold")))
    export.write_flavored_fold(origami, tmp_path / "origami_simulator.fold", FLAVOR)
    simulator = json.loads((tmp_path / "origami_simulator.fold").read_text())
    assert json.loads((tmp_path / "folded.fold").read_text()) == standard
    assert set(simulator["edges_assignment"]) <= KNOWN
    for key in ("vertices_coords", "faces_vertices", "edges_vertices", "edges_foldAngle", "faceOrders"):
        assert simulator.get(key) == standard.get(key), key
    joins = np.array(standard["edges_assignment"]) == "J"
    assert joins.sum() > 0
    assignment = np.array(simulator["edges_assignment"])
    assert np.all(assignment[joins] == "F")
    assert np.array_equal(assignment[~joins], np.array(standard["edges_assignment"])[~joins])
    assert "joins" not in simulator["frame_attributes"] and "joins" in standard["frame_attributes"]
    # the app builds a fold constraint for an M, V or F edge from the two faces on it; B edges have one
    for kind, faces in zip(simulator["edges_assignment"], _faces_of_edges(simulator)):
        assert len(faces) == (1 if kind == "B" else 2), kind
    # the triangulation edges keep the flanks' true dihedrals (the app folds them towards percent × angle)
    angles = np.array(simulator["edges_foldAngle"])
    assert np.abs(angles[joins]).max() > 1e-3
    return standard, simulator


def test_origami_simulator_file_keeps_the_standard_sheet(helical, tmp_path):
    for result in helical.branches:
        folder = tmp_path / result.name
        folder.mkdir()
        standard, simulator = _check_against_standard(result.origami, folder)
        assert len(simulator["vertices_coords"]) == result.report["mesh"]["fold_vertices"]
        crease = np.isin(simulator["edges_assignment"], ["M", "V"])
        assert crease.sum() == 39  # one crease edge per station interval


def test_overlaid_configurations_keep_their_face_orders(degenerate, tmp_path):
    overlaid = [r for r in degenerate.branches if r.report["mesh"]["coincident_flanks"]]
    assert len(overlaid) == 2
    for result in degenerate.branches:
        folder = tmp_path / result.name
        folder.mkdir()
        standard, simulator = _check_against_standard(result.origami, folder)
        assert ("faceOrders" in simulator) == result.report["mesh"]["coincident_flanks"]


def test_fold_writes_and_lists_the_file_beside_folded_fold(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["fold", str(EXAMPLES / "helical_crease.toml"), "--out", str(out), "--stations", "30",
                 "--points-per-generator", "5", "--no-figure", "--json", "--fold-flavor", FLAVOR])
    assert code == 0
    files = json.loads(capsys.readouterr().out)["files"]
    folders = sorted(p for p in out.iterdir() if p.is_dir())
    assert len(folders) == 4
    for folder in folders:
        assert str(folder / "origami_simulator.fold") in files and str(folder / "folded.fold") in files
        assert sorted(p.name for p in folder.iterdir()) == sorted(FILES + ("origami_simulator.fold",))
    assert len(files) == 4 * (len(FILES) + 1)
    assert export.FOLD_FLAVORS == {FLAVOR: "origami_simulator.fold"}


def test_fold_flavor_help_and_bad_names(tmp_path, capsys):
    parser = argparse.ArgumentParser()
    fold_command.add_arguments(parser)
    for flavor in export.FOLD_FLAVORS:  # the CLI offers every flavour the library writes
        assert parser.parse_args(["spec.toml", "--out", "out", "--fold-flavor", flavor]).fold_flavor == [flavor]
    assert "--fold-flavor" in parser.format_help() and "origami_simulator.fold" in fold_command.DESCRIPTION
    code = main(["fold", str(EXAMPLES / "helical_crease.toml"), "--out", str(tmp_path / "out"),
                 "--fold-flavor", "freecad"])
    assert code == 2 and "--fold-flavor" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_too_many_vertices_for_the_app_refused_before_writing(tmp_path, capsys, monkeypatch):
    """The app indexes vertices with 16 bits; a larger sheet would be drawn with wrapped indices."""
    monkeypatch.setattr(export, "ORIGAMI_SIMULATOR_MAX_VERTICES", 100)
    out = tmp_path / "out"
    code = main(["fold", str(EXAMPLES / "helical_crease.toml"), "--out", str(out), "--stations", "30",
                 "--points-per-generator", "5", "--no-figure", "--fold-flavor", FLAVOR])
    error = capsys.readouterr().err
    assert code == 2 and "--fold-flavor: origami-simulator: branch" in error and "at most 100" in error, error
    assert not out.exists() and not any(tmp_path.iterdir())


def _node_with_fold():
    """The node executable if it can require the npm ``fold`` package (NODE_PATH), else the reason to skip."""
    node = shutil.which("node")
    if node is None:
        return None, "node is not installed"
    probe = subprocess.run([node, "-e", "require.resolve('fold')"], capture_output=True, text=True,
                           env=os.environ.copy(), timeout=60)
    if probe.returncode != 0:
        return None, ("the npm package 'fold' is not on NODE_PATH (npm install --prefix DIR fold; "
                      "NODE_PATH=DIR/node_modules)")
    return node, ""


def test_npm_fold_library_reads_both_files_alike(helical, tmp_path):
    node, reason = _node_with_fold()
    if node is None:
        pytest.skip(f"npm fold check skipped: {reason}")
    paths = []
    for result in helical.branches:
        folder = tmp_path / result.name
        folder.mkdir()
        export.write_fold(result.origami, folder / "folded.fold")
        export.write_flavored_fold(result.origami, folder / "origami_simulator.fold", FLAVOR)
        paths += [folder / "folded.fold", folder / "origami_simulator.fold"]
    run = subprocess.run([node, str(SUMMARY_SCRIPT), *map(str, paths)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    summaries = json.loads(run.stdout)
    for standard, simulator in zip(summaries[::2], summaries[1::2]):
        for key in ("vertices", "edges", "faces", "fold_angles", "derived_edges", "derived_boundary_edges",
                    "vertices_with_neighbours"):
            assert standard[key] == simulator[key], key
        assert standard["round_trip"] and simulator["round_trip"]
        assert standard["derived_edges"] == standard["edges"]
        assert standard["vertices_with_neighbours"] == standard["vertices"]
        a, b = standard["assignments"], simulator["assignments"]
        assert b["J"] == 0 and b["F"] == a["J"] > 0 and a["F"] == 0
        assert all(a[k] == b[k] for k in ("M", "V", "B", "U", "C")) and a["M"] + a["V"] == 39
        assert a["B"] == standard["derived_boundary_edges"]
