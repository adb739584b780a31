"""Exported files parse back and describe the same isometric mesh: OBJ, FOLD, SVG and PNG figures."""
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from symfold.geometry import export
from symfold.geometry.pipeline import fold_spec
from symfold.geometry.spec import parse_spec
from symfold.reproduce.geometry import degenerate_case_spec, general_case_spec, isometry_study

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

# a non-trivial case: non-constant κ, τ and geodesic curvature on both sides
GENERAL = {
    "crease": {"type": "curvature_torsion", "length": 6.0, "curvature": "1 + 0.2*sin(s)",
               "torsion": "0.3 + 0.1*cos(s/2)"},
    "left": {"interface": {"type": "sampled",
                           "points": None},  # filled below: a curve with κg = 0.4 + s/60
             "outer": {"type": "offset", "distance": 0.4}},
    "right": {"interface": {"type": "arc", "curvature": -0.3}, "outer": {"type": "offset", "distance": 0.5}},
    "mesh": {"stations": 60, "points_per_generator": 8},
}


def _left_points():
    """41 samples of the planar curve with κg(s) = 0.4 + s/60, length 6 (Simpson-integrated heading)."""
    from scipy.integrate import cumulative_simpson

    s = np.linspace(0, 6.0, 2001)
    heading = 0.4 * s + s ** 2 / 120
    x = cumulative_simpson(np.cos(heading), x=s, initial=0.0)
    y = cumulative_simpson(np.sin(heading), x=s, initial=0.0)
    return np.c_[x, y][::50]


@pytest.fixture(scope="module")
def general():
    data = json.loads(json.dumps(GENERAL))
    data["left"]["interface"]["points"] = _left_points().tolist()
    return fold_spec(parse_spec(data))


def _read_obj(path):
    vertices, faces = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("v "):
            vertices.append([float(v) for v in line.split()[1:]])
        elif line.startswith("f "):
            faces.append([int(v) - 1 for v in line.split()[1:]])
    return np.array(vertices), np.array(faces)


def _edge_lengths(vertices, faces):
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return np.linalg.norm(vertices[edges[:, 0]] - vertices[edges[:, 1]], axis=1)


def test_obj_files_parse_back_with_the_same_faces_and_isometric_edges(general, tmp_path):
    origami = general.branches[0].origami
    export.write_folded_obj(origami, tmp_path / "folded.obj")
    export.write_flat_obj(origami, tmp_path / "flat.obj")
    folded, folded_faces = _read_obj(tmp_path / "folded.obj")
    flat, flat_faces = _read_obj(tmp_path / "flat.obj")
    n, m = origami.left.vertices.shape[:2]
    assert folded.shape == flat.shape == (2 * n * m, 3)
    assert np.array_equal(folded_faces, flat_faces)
    assert np.all(flat[:, 2] == 0.0)
    # vertex order: left flank then right flank, crease point first on each generator
    assert np.allclose(folded[: n * m].reshape(n, m, 3), origami.left.vertices, atol=1e-10)
    assert np.allclose(folded[0:n * m:m], origami.crease.position, atol=1e-10)
    assert np.allclose(folded[n * m::m], origami.crease.position, atol=1e-10)
    # every face is counter-clockwise in the reference plane
    a, b, c = (flat[flat_faces[:, k], :2] for k in range(3))
    assert np.all((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) > 0)
    # isometry: edge lengths agree to the chord error of the mesh (O(h³), see the convergence test)
    difference = np.abs(_edge_lengths(folded, folded_faces) - _edge_lengths(flat, flat_faces))
    assert difference.max() < 5e-4 and difference.max() == pytest.approx(
        general.branches[0].report["isometry"]["max_edge_length_error"], rel=1e-6)


def test_isometry_error_converges_at_third_order():
    """Chords of the developable flank vs their flat lengths: O(h³) as stations and generator points double."""
    spec = general_case_spec()
    rows = isometry_study(spec, spec.branches[1], levels=(25, 50, 100, 200))
    orders = [row["observed_order"] for row in rows[1:]]
    assert orders[-1] == pytest.approx(3.0, abs=0.2), rows
    assert all(abs(order - 3.0) < 0.3 for order in orders), rows


def test_fold_document_is_one_connected_sheet_with_assigned_crease(general, tmp_path):
    for result in general.branches:
        origami = result.origami
        path = tmp_path / f"{result.name}.fold"
        export.write_fold(origami, path)
        document = json.loads(path.read_text())
        for key in ("file_spec", "file_creator", "file_classes", "frame_classes", "frame_attributes", "frame_unit",
                    "vertices_coords", "faces_vertices", "edges_vertices", "edges_assignment", "edges_foldAngle"):
            assert key in document, key
        assert document["file_spec"] == 1.1 and document["frame_classes"] == ["foldedForm"]
        vertices = np.array(document["vertices_coords"])
        faces = np.array(document["faces_vertices"])
        edges = np.array(document["edges_vertices"])
        assignment = np.array(document["edges_assignment"])
        angle = np.array(document["edges_foldAngle"])
        n, m = origami.left.vertices.shape[:2]
        # the right crease points are the left ones; zero-length generators (cut at a strip's end) collapse
        collapsed = [int(np.count_nonzero(f.length_used == 0)) for f in (origami.left, origami.right)]
        assert vertices.shape == (n * m + n * (m - 1) - (m - 1) * sum(collapsed), 3)
        assert len(edges) == len(assignment) == len(angle)
        # one connected sheet: every vertex reachable from vertex 0 along edges
        reach = {0}
        adjacency = {}
        for a, b in edges:
            adjacency.setdefault(a, []).append(b)
            adjacency.setdefault(b, []).append(a)
        stack = [0]
        while stack:
            for w in adjacency[stack.pop()]:
                if w not in reach:
                    reach.add(w)
                    stack.append(w)
        assert len(reach) == len(vertices)
        # consistently oriented: each interior edge is traversed once in each direction
        directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
        assert len({tuple(e) for e in directed}) == len(directed)
        # crease edges: n − 1 of them, all M or V, the sign of the fold angle
        crease = set(document["symfold:crease_vertices"])
        is_crease = np.array([a in crease and b in crease for a, b in edges])
        assert is_crease.sum() == n - 1
        assert set(assignment[is_crease]) <= {"M", "V"}
        assert np.all((angle[is_crease] > 0) == (assignment[is_crease] == "V"))
        assert set(assignment[~is_crease]) <= {"B", "F"}
        assert np.all(angle[~is_crease] == 0)
        # boundary edges are those on one face only
        counts = {}
        for e in directed:
            key = tuple(sorted(e))
            counts[key] = counts.get(key, 0) + 1
        assert all((counts[tuple(sorted(e))] == 1) == (k == "B") for e, k in zip(edges, assignment))
        # |fold angle| is the angle between the flanks' normals at the crease (eq:normal), up to O(h²)
        # (measured: 0.083°, 0.020°, 0.0050° at 60, 120, 240 stations)
        nl, nr = origami.left.surface_normal, origami.right.surface_normal
        dihedral = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", nl, nr), -1, 1)))
        station_of = {v: i for i, v in enumerate(document["symfold:crease_vertices"])}
        station = np.array([min(station_of[a], station_of[b]) for a, b in edges[is_crease]])
        expected = 0.5 * (dihedral[station + 1] + dihedral[station])
        assert np.allclose(np.abs(angle[is_crease]), expected, atol=0.25)


def test_fold_angle_sign_convention_on_two_triangles():
    """A valley fold (the +z sides of two faces turn towards each other) has a positive FOLD angle."""
    phi = math.radians(40)
    vertices = np.array([[0, 0, 0], [0, 1, 0], [-1, 0, 0], [math.cos(phi), 0, math.sin(phi)]], dtype=float)
    faces = np.array([[0, 1, 2], [1, 0, 3]])  # both counter-clockwise seen from +z before folding
    angle = export.crease_fold_angles(vertices, faces, np.array([0]), np.array([1]), np.array([0]), np.array([1]))
    assert angle[0] == pytest.approx(40.0)
    vertices[3, 2] *= -1  # the right face turned down: a mountain fold
    angle = export.crease_fold_angles(vertices, faces, np.array([0]), np.array([1]), np.array([0]), np.array([1]))
    assert angle[0] == pytest.approx(-40.0)


def test_flat_svg_is_true_scale_and_well_formed(general, tmp_path):
    origami = general.branches[0].origami
    for unit, factor in (("mm", 1.0), ("cm", 10.0)):
        path = tmp_path / f"flat_{unit}.svg"
        export.write_flat_svg(origami, path, unit)
        root = ET.parse(path).getroot()
        ns = {"svg": "http://www.w3.org/2000/svg"}
        width = float(root.get("width").removesuffix("mm"))
        height = float(root.get("height").removesuffix("mm"))
        view = [float(v) for v in root.get("viewBox").split()]
        assert view[2:] == pytest.approx([width, height])
        flat = np.concatenate([origami.left.flat_vertices.reshape(-1, 2), origami.right.flat_vertices.reshape(-1, 2)])
        assert width == pytest.approx(np.ptp(flat[:, 0]) * factor + 20.0, abs=1e-3)  # 10 mm margins
        assert height == pytest.approx(np.ptp(flat[:, 1]) * factor + 20.0, abs=1e-3)
        outlines = root.findall(".//svg:polygon", ns)
        assert {p.get("id") for p in outlines} == {"left-outline", "right-outline"}
        creases = root.findall(".//svg:polyline", ns)
        assert creases and all("crease" in p.get("class") for p in creases)
        # the crease drawn on the left piece has the interface's length, at true scale
        left = [p for p in creases if p in root.find(".//svg:g[@id='left-strip']", ns)]
        points = np.concatenate([np.array([[float(v) for v in q.split(",")] for q in p.get("points").split()])
                                 for p in left])
        drawn = np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1))
        assert drawn == pytest.approx(origami.crease.length * factor, rel=1e-3)
        assert root.findall(".//svg:g[@id='left-generators']/svg:line", ns)
        assert "1 user unit = 1 mm" in root.find("svg:desc", ns).text


def test_degenerate_case_modes_and_figures(tmp_path):
    """Symmetric arcs on a planar crease: two branches mirror, two overlay (computed, Section 2.4)."""
    from symfold.geometry.pipeline import degenerate_mode

    results = fold_spec(degenerate_case_spec())
    modes = {r.origami.branch.signs: degenerate_mode(r.origami) for r in results.branches}
    assert sorted(m["mode"] for m in modes.values()) == ["overlaid", "overlaid", "symmetric", "symmetric"]
    for m in modes.values():
        assert min(m["symmetric_residual"], m["overlaid_residual"]) < 1e-12
        assert max(m["symmetric_residual"], m["overlaid_residual"]) > 0.1
    # σ and δ flip together between the two branches of a mode (the pairs of Fig. 3's caption)
    for signs, m in modes.items():
        assert modes[tuple(-x for x in signs)]["mode"] == m["mode"]
    export.plot_configurations([r.origami for r in results.branches], tmp_path / "four.png")
    symmetric = next(r.origami for r in results.branches if modes[r.origami.branch.signs]["mode"] == "symmetric")
    overlaid = next(r.origami for r in results.branches if modes[r.origami.branch.signs]["mode"] == "overlaid")
    spec = results.spec
    export.plot_degenerate(((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer)),
                           symmetric, overlaid, tmp_path / "degenerate.png")
    import matplotlib.image

    for name in ("four.png", "degenerate.png"):
        image = matplotlib.image.imread(tmp_path / name)
        assert image.ndim == 3 and image.shape[0] > 300 and image.shape[1] > 600
        assert image[..., :3].std() > 0.05  # not blank
