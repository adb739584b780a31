"""The shell model without CalculiX: meshes, the deck and its round trip, readers, classifier, inputs, ccx failures."""
import json
import math
import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from symfold.errors import SolverError, SpecError
from symfold.fem import buckling, curve, results, run
from symfold.fem.classify import MIRROR, classify
from symfold.fem.deck import number, parse_deck, write_deck
from symfold.fem.mesh import annular_strip, edge_load_weights, origami_mesh, rectangle_mesh
from symfold.fem.model import buckling_deck, path_deck

ROOT = Path(__file__).resolve().parents[1]


def _normals(xyz, elements):
    p = xyz[np.asarray(elements)[:, :4] - 1]
    return np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])


@pytest.mark.parametrize("element_type", ["S4", "S8R"])
def test_origami_mesh_geometry(element_type):
    mesh = origami_mesh(2.0, 120.0, 0.4, 3, 10, element_type)
    n = mesh.strip_nodes
    assert np.array_equal(mesh.xyz[:n], mesh.xyz[n:]), "strip B must coincide with strip A"
    r = np.hypot(mesh.xyz[:, 0], mesh.xyz[:, 1])
    assert r.min() == pytest.approx(1.6) and r.max() == pytest.approx(2.0)
    assert np.allclose(r[mesh.crease_a - 1], 2.0) and np.allclose(r[mesh.crease_b - 1], 2.0)
    half = math.radians(60.0)
    assert mesh.xyz[mesh.fixed_end - 1] == pytest.approx([-2 * math.sin(half), 2 * math.cos(half), 0.0])
    assert mesh.xyz[mesh.sliding_end - 1] == pytest.approx([2 * math.sin(half), 2 * math.cos(half), 0.0])
    assert mesh.xyz[mesh.apex - 1] == pytest.approx([0.0, 2.0, 0.0], abs=1e-12)
    for elements in (mesh.elements_a, mesh.elements_b):
        assert np.all(_normals(mesh.xyz, elements)[:, 2] > 0), "every element must have its normal along +z"
    assert mesh.elements_a.shape == (30, 4 if element_type == "S4" else 8)
    assert np.array_equal(mesh.elements_b, mesh.elements_a + n)


def test_quadratic_mid_side_nodes_sit_between_corners():
    grid = annular_strip(1.0, 90.0, 0.2, 2, 4, "S8R")
    polar = np.column_stack([np.hypot(grid.xyz[:, 0], grid.xyz[:, 1]), np.arctan2(grid.xyz[:, 1], grid.xyz[:, 0])])
    for element in grid.elements:
        corners, mids = polar[element[:4]], polar[element[4:]]
        assert np.allclose(mids, 0.5 * (corners + np.roll(corners, -1, axis=0)), atol=1e-12)


def test_numbers_fit_calculix_fields():
    for value in (math.cos(math.pi / 2), -1.0 / 3.0, 6.02214076e23, -math.pi * 1e-17, 1.0, 0.0):
        text = number(value)
        assert len(text) <= 20 and float(text) == pytest.approx(value, rel=1e-12)
    deck = buckling_deck(origami_mesh(1.0, 180.0, 1 / 3, 2, 8, "S4"), 0.01, 1.0, 0.0, 1.0, 2)
    for line in write_deck(deck).splitlines()[2:]:  # after the heading
        assert len(line) <= 132
        assert all(len(f.strip()) <= 20 for f in line.split(","))
    assert "6.123" not in write_deck(deck), "cos(pi/2) must be written as an exact zero"


@pytest.mark.parametrize("element_type", ["S4", "S8R"])
def test_buckling_deck_round_trip(element_type):
    mesh = origami_mesh(1.0, 150.0, 0.25, 2, 12, element_type)
    deck = buckling_deck(mesh, 0.005, 210.0, 0.3, 0.125, 5, accuracy=1e-7)
    back = parse_deck(write_deck(deck))
    assert np.array_equal(back.node_ids, deck.node_ids)
    assert np.allclose(back.xyz, deck.xyz, rtol=1e-12, atol=1e-13)
    for block, original in zip(back.blocks, deck.blocks):
        assert (block.type, block.elset, block.ids) == (original.type, original.elset, original.ids)
        assert block.connectivity == original.connectivity
    # the hinge: three equations per crease pair, strip B's translation dependent on strip A's
    hinge = {(eq[0][0], eq[0][1]): eq for eq in back.equations}
    assert len(back.equations) == 3 * len(mesh.crease_a)
    for a, b in zip(mesh.crease_a, mesh.crease_b):
        for dof in (1, 2, 3):
            assert hinge[(int(b), dof)] == ((int(b), dof, 1.0), (int(a), dof, -1.0))
    assert not any(dof > 3 for eq in back.equations for _, dof, _ in eq), "rotations must stay free"
    supports = {(int(b.target), dof) for b in back.boundaries for dof in range(b.first, b.last + 1)}
    assert supports == {(mesh.fixed_end, 1), (mesh.fixed_end, 2), (mesh.fixed_end, 3), (mesh.sliding_end, 2),
                        (mesh.sliding_end, 3), (mesh.apex, 3)}
    assert back.material == ("SHEET", 210.0, 0.3)
    assert back.sections == (("STRIPA", "SHEET", 0.005), ("STRIPB", "SHEET", 0.005))
    (step,) = back.steps
    assert step.procedure == "BUCKLE" and step.data == (5, 1e-7)
    assert step.cloads == ((mesh.sliding_end, 1, -0.125),)
    assert back.node_sets["LOADEND"].tolist() == [mesh.sliding_end, int(mesh.crease_b[-1])]


@pytest.mark.parametrize("constraint", ["overlaid", "symmetric"])
def test_path_deck_constrains_the_mode(constraint):
    mesh = origami_mesh(1.0, 180.0, 1 / 3, 2, 8, "S8R")
    deck = parse_deck(write_deck(path_deck(mesh, mesh.xyz, 0.01, 1.0, 0.0, 0.3, 0.01, 0.02, constraint=constraint)))
    n, crease = mesh.strip_nodes, set(mesh.crease_a.tolist())
    dependent = {(eq[0][0], eq[0][1]): eq for eq in deck.equations}
    assert len(dependent) == len(deck.equations) == 3 * n, "every node of strip B is tied once"
    for a in range(1, n + 1):
        if a not in crease:
            sign = 1.0 if constraint == "overlaid" else -1.0
            assert dependent[(a + n, 3)] == ((a + n, 3, 1.0), (a, 3, -sign))
    supports = {(int(b.target), dof) for b in deck.boundaries for dof in range(b.first, b.last + 1)}
    if constraint == "symmetric":
        assert {(int(a), 3) for a in mesh.crease_a} <= supports, "the crease stays in the mirror plane"
    (step,) = deck.steps
    assert step.nlgeom and step.procedure == "STATIC" and step.data == (0.01, 1.0, 1e-6, 0.02)
    assert step.boundaries[0].target == str(mesh.sliding_end) and step.boundaries[0].value == -0.3


def test_rectangle_edges_and_load_weights():
    for element_type, count in (("S4", 5), ("S8R", 9)):
        mesh = rectangle_mesh(2.0, 1.0, 4, 4, element_type)
        assert len(mesh.edges["x1"]) == count
        assert np.allclose(mesh.xyz[mesh.edges["x1"] - 1, 0], 2.0)
        assert np.all(_normals(mesh.xyz, mesh.elements)[:, 2] > 0)
        weights = edge_load_weights(count, element_type)
        assert weights.sum() == pytest.approx(1.0)
        assert weights[0] == pytest.approx(weights[-1])


# ------------------------------------------------------------------------------------------ classifier
def test_classifier_on_synthetic_fields():
    rng = np.random.default_rng(7)
    u = rng.normal(size=(50, 3))
    assert classify(u, u).kind == "overlaid"
    assert classify(u, u @ MIRROR).kind == "symmetric"
    noise = 1e-4 * rng.normal(size=u.shape)
    assert classify(u, u + noise).kind == "overlaid"
    assert classify(u, u @ MIRROR + noise).kind == "symmetric"
    assert classify(u, rng.normal(size=u.shape)).kind == "other"
    assert classify(u, u + 0.3 * rng.normal(size=u.shape)).kind == "other"
    in_plane = u * [1.0, 1.0, 0.0]
    assert classify(in_plane, in_plane).kind == "other", "no out-of-plane motion: neither of the paper's modes"
    assert classify(np.zeros((4, 3)), np.zeros((4, 3))).kind == "other"
    mixed = classify(u, 0.5 * (u + u @ MIRROR))
    assert mixed.kind == "other" and mixed.overlaid_residual > 0.1 and mixed.symmetric_residual > 0.1


# ------------------------------------------------------------------------------------------ readers
DAT = """
     B U C K L I N G   F A C T O R   O U T P U T

 MODE NO       BUCKLING
                FACTOR

      1   0.1739342E+01
      2   0.1963695E+01

 total force (fx,fy,fz) for set LOADEND and time  0.5000000E+00

       -8.480410E-04 -2.260395E-08  2.682678E-09

 displacements (vx,vy,vz) for set LOADEND and time  0.5000000E+00

       841 -5.000000E-02  0.000000E+00  0.000000E+00
      1688 -4.999000E-02  1.000000E-09  0.000000E+00
"""

FRD = """    1C
    2C                             2                                     1
 -1         1 0.00000E+00 0.00000E+00 0.00000E+00
 -1         2 1.00000E+00 0.00000E+00 0.00000E+00
 -3
    1PSTEP                         2           1           1
  100CL  102 1.739342415           2                     4    2           1
 -4  DISP        4    1
 -5  D1          1    2    1    0
 -1         1 1.00000E+00-2.50000E-01 3.00000E-03
 -1         2-1.00000E+00 5.00000E-01-1.23450E+02
 -3
"""


def test_result_readers():
    assert results.buckling_factors(DAT).tolist() == [1.739342, 1.963695]
    (block,) = results.frd_blocks(FRD, "DISP")
    assert block.value == 1.739342415
    assert block.by_node([2, 1]).tolist() == [[-1.0, 0.5, -123.45], [1.0, -0.25, 0.003]]
    tables = results.node_print_tables(DAT)
    times, force = results.history(tables, "force", "LOADEND", total=True)
    assert times.tolist() == [0.5] and force[0, 0] == -8.480410e-04
    _, u = results.history(tables, "displacements", "loadend", total=False)
    assert u.shape == (1, 2, 3) and u[0, 1, 0] == -4.999e-02
    with pytest.raises(SolverError):
        results.buckling_factors("no buckling here")


# ------------------------------------------------------------------------------------------ inputs
@pytest.mark.parametrize("kwargs, field", [
    ({"thickness": -1.0}, "thickness"), ({"thickness": 0.2}, "thickness"), ({"width": 1.5}, "width"),
    ({"poisson": 0.5}, "poisson"), ({"elements": "S3"}, "elements"), ({"mesh": (4, 63)}, "mesh"),
    ({"mesh": (1, 16)}, "mesh"), ({"modes": 0}, "modes"), ({"arc_angle_deg": 400.0}, "arc_angle"),
    ({"youngs": 0.0}, "youngs"),
])
def test_bad_input_names_the_parameter(kwargs, field):
    with pytest.raises(SpecError) as error:
        buckling.buckle(**kwargs)
    assert error.value.field == field


def test_curve_files(tmp_path):
    arc = curve.load_curve(ROOT / "examples" / "degenerate_arcs.toml")
    assert arc.radius == pytest.approx(100.0) and arc.arc_angle_deg == pytest.approx(math.degrees(1.2))
    (tmp_path / "arc.toml").write_text('type = "arc"\ncurvature = -0.5\nlength = 3.0\n')
    arc = curve.load_curve(tmp_path / "arc.toml")
    assert arc.radius == 2.0 and arc.arc_angle_deg == pytest.approx(math.degrees(1.5))
    for text, field in (('type = "sampled"\npoints = [[0, 0], [1, 0]]\n', "curve.type"),
                        ('type = "arc"\ncurvature = 1.0\n', "curve.length"),
                        ('type = "arc"\ncurvature = 0.0\nlength = 1.0\n', "curve.curvature"),
                        ('type = "arc"\ncurvature = 1.0\nlength = 7.0\n', "curve.length"),
                        ('type = "arc"\ncurvature = 1.0\nlength = 1.0\nradius = 2\n', "curve.radius"),
                        ('[interface]\ntype = "segment"\nlength = 1.0\n', "interface.type")):
        (tmp_path / "bad.toml").write_text(text)
        with pytest.raises(SpecError) as error:
            curve.load_curve(tmp_path / "bad.toml")
        assert error.value.field == field
    spec = (ROOT / "examples" / "degenerate_arcs.toml").read_text().replace("curvature = -0.01", "curvature = -0.02")
    (tmp_path / "spec.toml").write_text(spec)
    with pytest.raises(SpecError, match="mirror"):
        curve.load_curve(tmp_path / "spec.toml")


# ------------------------------------------------------------------------------------------ ccx failures
def _fake_ccx(folder: Path, body: str) -> None:
    script = folder / "ccx"
    script.write_text("#!/bin/sh\n" + body + "\n")
    script.chmod(script.stat().st_mode | stat.S_IEXEC)


def test_missing_ccx_is_a_solver_error(monkeypatch):
    monkeypatch.setattr(run, "find_ccx", lambda: None)
    with pytest.raises(SolverError) as error:
        run.run_ccx("*HEADING\n")
    assert error.value.status == "ccx_not_found" and "calculix-ccx" in str(error.value)


def test_failing_and_hanging_ccx(tmp_path, monkeypatch):
    import tempfile

    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # the failed runs' logs are saved here
    _fake_ccx(tmp_path, 'echo "CalculiX Version 2.20"; echo " *ERROR in e_c3d: nonpositive jacobian"; exit 201')
    with pytest.raises(SolverError) as error:
        run.run_ccx("*HEADING\n")
    assert error.value.status == "ccx_bad_element" and "nonpositive jacobian" in str(error.value)
    _fake_ccx(tmp_path, "sleep 30")
    with pytest.raises(SolverError) as error:
        run.run_ccx("*HEADING\n", timeout_s=1.0)  # the shortest timeout allowed
    assert error.value.status == "timeout"


def test_cli_failure_leaves_no_files(tmp_path):
    fake = tmp_path / "bin"
    fake.mkdir()
    _fake_ccx(fake, 'echo " *ERROR reading *SHELL SECTION"; exit 201')
    out = tmp_path / "out"
    env = {**os.environ, "PATH": f"{fake}{os.pathsep}{os.environ['PATH']}", "TMPDIR": str(tmp_path)}
    proc = subprocess.run([sys.executable, "-m", "symfold.cli", "fem", "buckle", "--no-compare", "--json", "--plot",
                           str(out / "modes.png"), "--deck", str(out / "deck.inp"), "--mesh", "2,8"],
                          check=False, capture_output=True, text=True, env=env)
    assert proc.returncode == 2
    payload = json.loads(proc.stdout)
    assert payload["error"] == "SolverError" and payload["status"] == "ccx_error"
    assert not out.exists() or not any(out.iterdir())
    proc = subprocess.run([sys.executable, "-m", "symfold.cli", "fem", "buckle", "--thickness", "-1", "--json"],
                          check=False, capture_output=True, text=True, env=env)
    assert proc.returncode == 2 and json.loads(proc.stdout)["field"] == "--thickness"


def test_reproduce_section_says_when_ccx_is_missing(tmp_path, monkeypatch):
    from symfold.reproduce import fem as reproduce

    monkeypatch.setattr(reproduce, "find_ccx", lambda: None)
    section = reproduce.reproduce_section(tmp_path, show_progress=False)
    assert section["skipped"] and "not installed" in section["markdown"] and section["files"] == []
