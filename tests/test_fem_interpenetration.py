"""The shell strips' crossings along a path (symfold.fem.interpenetration): synthetic shapes (no ccx), and one
coarse shell path (slow, skipped without ccx)."""
import json
import shutil

import numpy as np
import pytest

from symfold.fem.interpenetration import crossings, first_interpenetration, grid_positions, strip_grids
from symfold.fem.mesh import origami_mesh


@pytest.mark.parametrize("elements", ["S4", "S8R"])
def test_the_grids_are_the_strips_in_order_and_the_flat_origami_does_not_cross(elements):
    """Each node's grid position from its polar coordinates: the crease row first (r = R), the fixed end (x < 0)
    first, the annulus's radii and angles in order; S8R's missing centres from the serendipity interpolant lie
    on the flat annulus between their neighbours. The flat-folded origami does not cross itself, and its two
    coincident strips are not tested against each other (separation 0)."""
    mesh = origami_mesh(1.0, 180.0, 0.3, 2, 8, elements)
    i, j, ni, nj = grid_positions(mesh)
    assert len(set(zip(i.tolist(), j.tolist()))) == mesh.strip_nodes and i.max() == ni - 1 and j.max() == nj - 1
    a, b = strip_grids(mesh, mesh.xyz)
    assert a.shape == (nj, ni, 3) and np.array_equal(a, b) and not np.isnan(a).any()
    radius = np.hypot(a[..., 0], a[..., 1])
    assert np.allclose(radius[:, 0], 1.0) and np.allclose(radius[:, -1], 0.7)
    assert np.all(np.diff(radius, axis=1) < 0) and a[0, 0, 0] < 0 < a[-1, 0, 0]
    assert np.all(np.diff(np.arctan2(a[..., 1], a[..., 0]), axis=0) < 0)
    tests = crossings(mesh, mesh.xyz)
    assert tests == {"strip_a_crosses_itself": False, "strip_b_crosses_itself": False,
                     "strips_cross_each_other": None, "separation": 0.0}


def test_a_strip_folded_through_itself_and_a_strip_through_the_other_are_found_first_at_their_increment():
    """Strip A's half x > 0 mirrored onto its half x < 0 and tilted through it crosses itself; strip B lifted on
    one side of the middle and lowered on the other passes through the flat strip A. Along a sequence of
    increments the first crossing is bracketed by the increment before it."""
    mesh = origami_mesh(1.0, 180.0, 0.3, 2, 16, "S4")
    xyz, n = mesh.xyz, mesh.strip_nodes
    folded = xyz.copy()
    right = np.flatnonzero(xyz[:n, 0] > 1e-12)
    folded[right, 0] = -xyz[right, 0]
    folded[right, 2] = 0.5 * (xyz[right, 1] - 0.6)  # tilted about y = 0.6, through the flat half
    tests = crossings(mesh, folded)
    assert tests["strip_a_crosses_itself"] and not tests["strip_b_crosses_itself"]
    through = xyz.copy()
    through[n:, 2] = np.where(xyz[n:, 0] < 0, 0.05, -0.05) * np.abs(xyz[n:, 0]) / np.abs(xyz[n:, 0]).max()
    tests = crossings(mesh, through)
    assert tests["strips_cross_each_other"] and tests["separation"] == pytest.approx(0.05, rel=1e-12)
    sequence = [np.zeros_like(xyz), 0.5 * (through - xyz), through - xyz, folded - xyz]
    found = first_interpenetration(mesh, xyz, sequence, [0.0, 0.1, 0.2, 0.3])
    # half the lift already crosses (any nonzero lift does): the first crossing is at the second increment
    assert found["found"] and found["increment"] == 1 and found["shortening_bracket"] == [0.0, 0.1]
    assert found["crossed"] == ["strips_cross_each_other"] and len(found["increments"]) == 4
    assert found["increments"][0]["crossed"] == []


@pytest.mark.slow
@pytest.mark.xdist_group("ccx")
@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) is not on PATH: apt-get install calculix-ccx")
def test_the_shell_path_reports_its_strips_crossings_at_every_increment(capsys):
    """symfold fem path --check-contact on a coarse mesh (2 x 16 S8R, the paper's width, to δy κg = 0.2): one row
    per converged increment at the path's shortenings, no strip crossing itself, the overlaid strips on each
    other (separation at the .frd file's five digits, not tested against each other); the text says so."""
    from symfold.cli import main

    assert main(["fem", "path", "--mesh", "2,16", "--max-shortening", "0.2", "--increments", "10", "--no-compare",
                 "--quiet", "--check-contact", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    contact = result["contact"]
    rows = contact["increments"]
    assert not contact["found"] and len(rows) == result["solver"]["iterations"] == len(result["shortening"]) - 1
    assert np.allclose([row["shortening"] for row in rows], result["shortening"][1:], rtol=1e-4, atol=1e-6)
    assert all(row["crossed"] == [] and row["strips_cross_each_other"] is None for row in rows)
    assert max(row["separation"] for row in rows) < 1e-4 * result["width"]
