"""Exported files parse back and describe the same isometric mesh: OBJ, FOLD 1.2 (validated against the
FOLD spec's rules), the SVG/PDF cutting pattern (legend, labels, registration ticks, true scale)."""
import copy
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from symfold.geometry import export, pattern
from symfold.geometry.pipeline import fold_spec
from symfold.geometry.spec import load_spec, parse_spec
from symfold.reproduce.geometry import DEGENERATE_CASE

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SVG = {"svg": "http://www.w3.org/2000/svg"}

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


def degenerate_spec(right_curvature=-0.5, right_width=0.6, stations=80):
    data = copy.deepcopy(DEGENERATE_CASE)
    data["right"]["interface"]["curvature"] = right_curvature
    data["right"]["outer"]["distance"] = right_width
    data["mesh"] = {"stations": stations, "points_per_generator": 10}
    return parse_spec(data)


@pytest.fixture(scope="module")
def degenerate():
    return fold_spec(degenerate_spec())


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


# --------------------------------------------------------------------------------------------------
# OBJ
# --------------------------------------------------------------------------------------------------

def test_obj_files_parse_back_with_the_same_faces_and_isometric_edges(general, tmp_path):
    origami = general.branches[0].origami
    export.write_folded_obj(origami, tmp_path / "folded.obj")
    export.write_flat_obj(origami, tmp_path / "flat.obj")
    folded, folded_faces = _read_obj(tmp_path / "folded.obj")
    flat, flat_faces = _read_obj(tmp_path / "flat.obj")
    n, m = origami.left.vertices.shape[:2]
    collapsed = [int(np.count_nonzero(f.length_used == 0)) for f in (origami.left, origami.right)]
    assert sum(collapsed) > 0  # the case has zero-length generators at the strips' ends
    # a zero-length generator keeps its crease point only: no vertex is left unused
    assert folded.shape == flat.shape == (2 * n * m - (m - 1) * sum(collapsed), 3)
    assert np.array_equal(np.unique(folded_faces), np.arange(len(folded)))
    assert np.array_equal(folded_faces, flat_faces)
    assert np.all(flat[:, 2] == 0.0)
    # vertex order: left flank then right flank, station-major, crease point first on each generator
    kept = np.ones((n, m), dtype=bool)
    kept[origami.left.length_used == 0, 1:] = False
    left_count = int(kept.sum())
    assert np.allclose(folded[:left_count], origami.left.vertices[kept], atol=1e-10)
    # every face is counter-clockwise in the reference plane
    a, b, c = (flat[flat_faces[:, k], :2] for k in range(3))
    assert np.all((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) > 0)
    # isometry: edge lengths agree to the chord error of the mesh (O(h³), see the convergence test)
    difference = np.abs(_edge_lengths(folded, folded_faces) - _edge_lengths(flat, flat_faces))
    assert difference.max() < 5e-4 and difference.max() == pytest.approx(
        general.branches[0].report["isometry"]["max_edge_length_error"], rel=1e-6)


def test_example_obj_has_no_unused_vertices(tmp_path):
    """The helical example used to carry 58 unreferenced copies of crease end points per OBJ file."""
    results = fold_spec(load_spec(EXAMPLES / "helical_crease.toml"))
    for result in results.branches:
        export.write_folded_obj(result.origami, tmp_path / "f.obj")
        vertices, faces = _read_obj(tmp_path / "f.obj")
        assert np.array_equal(np.unique(faces), np.arange(len(vertices)))
        assert result.report["mesh"]["vertices"] == len(vertices)


# --------------------------------------------------------------------------------------------------
# FOLD 1.2: a validator written from the FOLD specification (edemaine/fold, doc/spec.md, version 1.2)
# --------------------------------------------------------------------------------------------------

ASSIGNMENTS = {"B", "M", "V", "F", "U", "C", "J"}  # edges_assignment values of FOLD 1.2


def _dihedral(vertices, faces, edge, f, g):
    """The signed fold angle across ``edge`` between faces f (traversing it u→v) and g, from the coordinates alone.

    Valley (normals turning towards each other, the faces' counter-clockwise sides facing) is positive.
    """
    u, v = edge
    a, b = vertices[faces[f]], vertices[faces[g]]
    nf = np.cross(a[1] - a[0], a[2] - a[0])
    ng = np.cross(b[1] - b[0], b[2] - b[0])
    nf, ng = nf / np.linalg.norm(nf), ng / np.linalg.norm(ng)
    axis = (vertices[v] - vertices[u]) / np.linalg.norm(vertices[v] - vertices[u])
    return math.degrees(math.atan2(float(np.dot(np.cross(ng, nf), axis)), float(np.dot(nf, ng))))


def validate_fold(document):
    """Check a FOLD document against the spec's rules; returns (edge → faces, interior dihedrals)."""
    assert document["file_spec"] == 1.2
    assert isinstance(document["file_creator"], str) and document["frame_classes"] == ["foldedForm"]
    for attribute in document["frame_attributes"]:
        assert attribute in {"2D", "3D", "abstract", "manifold", "nonManifold", "orientable", "nonOrientable",
                             "selfTouching", "nonSelfTouching", "selfIntersecting", "nonSelfIntersecting", "cuts",
                             "noCuts", "joins", "noJoins", "convexFaces", "nonConvexFaces"} or ":" in attribute
    assert document["frame_unit"] in {"unit", "in", "pt", "m", "cm", "mm", "um", "nm"}
    for key in document:  # custom properties carry a namespace with a colon
        assert key.split("_")[0] in {"file", "frame", "vertices", "edges", "faces", "faceOrders"} or ":" in key, key
    vertices = np.array(document["vertices_coords"], dtype=float)
    faces = np.array(document["faces_vertices"])
    edges = np.array(document["edges_vertices"])
    assignment = document["edges_assignment"]
    angle = np.array(document["edges_foldAngle"], dtype=float)
    assert vertices.ndim == 2 and vertices.shape[1] == 3 and np.all(np.isfinite(vertices))
    assert faces.min() >= 0 and faces.max() < len(vertices)
    assert np.array_equal(np.unique(faces), np.arange(len(vertices)))  # every vertex on a face
    assert np.all((faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2]))
    assert len(edges) == len(assignment) == len(angle)
    assert set(assignment) <= ASSIGNMENTS
    # the edges are exactly the faces' sides, each once
    keys = {tuple(sorted(e)) for e in edges.tolist()}
    assert len(keys) == len(edges) and all(a != b for a, b in edges.tolist())
    incident = {}
    for f, face in enumerate(faces.tolist()):
        for k in range(3):
            u, v = face[k], face[(k + 1) % 3]
            incident.setdefault(tuple(sorted((u, v))), []).append((f, (u, v)))
    assert set(incident) == keys
    # manifold and orientable: at most two faces per edge, traversing it in opposite directions
    assert all(len(faces_of) <= 2 for faces_of in incident.values())
    assert all(faces_of[0][1] != faces_of[1][1] for faces_of in incident.values() if len(faces_of) == 2)
    dihedrals = np.zeros(len(edges))
    for index, (edge, kind) in enumerate(zip(edges.tolist(), assignment)):
        faces_of = incident[tuple(sorted(edge))]
        assert (kind == "B") == (len(faces_of) == 1), (edge, kind)
        assert -180.0 <= angle[index] <= 180.0
        if kind == "B":
            assert angle[index] == 0.0
            continue
        (f, directed), (g, _) = faces_of
        dihedrals[index] = _dihedral(vertices, faces, directed, f, g)
        if kind == "V":
            assert angle[index] > 0
        elif kind == "M":
            assert angle[index] < 0
        elif kind == "F":
            assert angle[index] == 0.0
    assert ("joins" in document["frame_attributes"]) == ("J" in assignment)
    for f, g, s in document.get("faceOrders", []):
        assert 0 <= f < len(faces) and 0 <= g < len(faces) and s in (-1, 0, 1)
    return incident, dihedrals


def _interior_angles_match_mesh(document, dihedrals, tolerance=1e-6):
    """edges_foldAngle equals the dihedral computed from vertices_coords (|180°| up to the convention's sign)."""
    angle = np.array(document["edges_foldAngle"], dtype=float)
    interior = np.array([k != "B" for k in document["edges_assignment"]])
    difference = np.abs(angle - dihedrals)
    difference = np.minimum(difference, 360.0 - difference)  # ±180° are the same dihedral
    assert difference[interior].max() < tolerance


def test_fold_documents_satisfy_the_fold_spec(general, tmp_path):
    for result in general.branches:
        origami = result.origami
        path = tmp_path / f"{result.name}.fold"
        export.write_fold(origami, path)
        document = json.loads(path.read_text())
        _, dihedrals = validate_fold(document)
        _interior_angles_match_mesh(document, dihedrals)
        assignment = np.array(document["edges_assignment"])
        angle = np.array(document["edges_foldAngle"])
        edges = np.array(document["edges_vertices"])
        n = origami.left.vertices.shape[0]
        # crease edges: the n − 1 segments between consecutive crease points, all M or V
        crease = document["symfold:crease_vertices"]
        crease_keys = {tuple(sorted(p)) for p in zip(crease, crease[1:])}
        is_crease = np.array([tuple(sorted(e)) in crease_keys for e in edges.tolist()])
        assert is_crease.sum() == n - 1
        assert set(assignment[is_crease]) <= {"M", "V"}
        # the triangulation edges are joins (FOLD 1.2), not flat creases a simulator would flatten
        assert set(assignment[~is_crease]) <= {"B", "J"} and "J" in set(assignment)
        joins = assignment == "J"
        assert 0.01 < np.abs(angle[joins]).max() < 20.0  # the flanks bend: O(h) dihedrals on this coarse mesh
        # |crease fold angle| is the angle between the flanks' normals at the crease (eq:normal), up to O(h²)
        nl, nr = origami.left.surface_normal, origami.right.surface_normal
        dihedral = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", nl, nr), -1, 1)))
        station_of = {v: i for i, v in enumerate(crease)}
        station = np.array([min(station_of[a], station_of[b]) for a, b in edges[is_crease]])
        expected = 0.5 * (dihedral[station + 1] + dihedral[station])
        assert np.allclose(np.abs(angle[is_crease]), expected, atol=0.25)
        assert "faceOrders" not in document and "selfTouching" not in document["frame_attributes"]


def test_overlaid_fold_has_face_orders_that_agree_with_its_crease(degenerate, tmp_path):
    overlaid = [r for r in degenerate.branches if export.coincident_flanks(r.origami)]
    assert len(overlaid) == 2
    for result in overlaid:
        origami = result.origami
        document = export.write_fold(origami, tmp_path / "o.fold")
        document = json.loads((tmp_path / "o.fold").read_text())
        _, dihedrals = validate_fold(document)
        _interior_angles_match_mesh(document, dihedrals)
        assert "selfTouching" in document["frame_attributes"]
        crease = set(np.flatnonzero([k in "MV" for k in document["edges_assignment"]]))
        crease_angles = {document["edges_foldAngle"][i] for i in crease}
        sign = export.overlaid_fold_sign(origami)
        assert crease_angles == {180.0 * sign}
        # faceOrders: [left face, right face, s]; valley: the left lies on the side of the right face's normal
        orders = np.array(document["faceOrders"])
        mesh = export.sheet_mesh(origami)
        assert np.all(mesh.side[orders[:, 0]] == 0) and np.all(mesh.side[orders[:, 1]] == 1)
        assert np.all(orders[:, 2] == sign)
        # equal strip widths: the coincident faces pair off one to one, and they really coincide
        assert len(orders) == np.count_nonzero(mesh.side == 1) == np.count_nonzero(mesh.side == 0)
        vertices, faces = np.array(document["vertices_coords"]), np.array(document["faces_vertices"])
        left_c, right_c = vertices[faces[orders[:, 0]]].mean(axis=1), vertices[faces[orders[:, 1]]].mean(axis=1)
        assert np.abs(left_c - right_c).max() < 1e-9
        normals = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]], vertices[faces[:, 2]] - vertices[faces[:, 0]])
        assert np.all(np.einsum("ij,ij->i", normals[orders[:, 0]], normals[orders[:, 1]]) < 0)  # opposite normals


def test_overlaid_layer_order_is_the_limit_of_the_neighbouring_folds():
    """κgL + κgR → 0⁻: the crease angle of each overlaid branch tends to σL · 180°, the convention of the export."""
    exact = {r.name: export.overlaid_fold_sign(r.origami) for r in fold_spec(degenerate_spec(stations=40)).branches
             if export.coincident_flanks(r.origami)}
    for epsilon in (1e-2, 1e-3):
        near = fold_spec(degenerate_spec(right_curvature=-0.5 - epsilon, stations=40))
        for result in near.branches:
            if result.name in exact:
                low, high = export.crease_fold_angle_range(result.origami)
                assert np.sign(low) == np.sign(high) == exact[result.name]
                assert 180.0 - abs(low) < 100 * epsilon  # approaching ±180°
    # from the other side the neighbours have the other sign: the geometry alone does not decide
    above = fold_spec(degenerate_spec(right_curvature=-0.5 + 1e-3, stations=40))
    for result in above.branches:
        if result.name in exact:
            assert np.sign(export.crease_fold_angle_range(result.origami)[0]) == -exact[result.name]


def test_overlaid_face_orders_with_unequal_widths():
    """Strips of different widths: faces overlap partially; every right face over the left flank is ordered."""
    results = fold_spec(degenerate_spec(right_width=0.4))
    origami = next(r.origami for r in results.branches if export.coincident_flanks(r.origami))
    orders = export.fold_arrays(origami)["face_orders"]
    mesh = export.sheet_mesh(origami)
    tri = mesh.parameter[mesh.faces]  # (s, u) triangles
    centroid = tri.mean(axis=1)

    def inside(point, triangle):
        edge = [triangle[(k + 1) % 3] - triangle[k] for k in range(3)]
        d = [e[0] * (point - q)[1] - e[1] * (point - q)[0] for e, q in zip(edge, triangle)]
        return all(x >= -1e-12 for x in d) or all(x <= 1e-12 for x in d)

    partners = {}
    for left, right, _ in orders:
        partners.setdefault(int(right), []).append(int(left))
    length_left = np.interp(centroid[:, 0], origami.left.s, origami.left.length_used)
    right_faces = np.flatnonzero((mesh.side == 1) & (centroid[:, 1] < length_left - 1e-9))
    assert right_faces.size > 0 and len(orders) > right_faces.size
    for face in right_faces:
        assert any(inside(centroid[face], tri[left]) for left in partners.get(int(face), [])), face


def test_fold_angle_sign_convention_on_two_triangles():
    """A valley fold (the +z sides of two faces turn towards each other) has a positive FOLD angle."""
    phi = math.radians(40)
    vertices = np.array([[0, 0, 0], [0, 1, 0], [-1, 0, 0], [math.cos(phi), 0, math.sin(phi)]], dtype=float)
    faces = np.array([[0, 1, 2], [1, 0, 3]])  # both counter-clockwise seen from +z before folding
    angle = export.crease_fold_angles(vertices, faces, np.array([0]), np.array([1]), np.array([0]), np.array([1]))
    assert angle[0] == pytest.approx(40.0)
    assert _dihedral(vertices, faces, (0, 1), 0, 1) == pytest.approx(40.0)
    vertices[3, 2] *= -1  # the right face turned down: a mountain fold
    angle = export.crease_fold_angles(vertices, faces, np.array([0]), np.array([1]), np.array([0]), np.array([1]))
    assert angle[0] == pytest.approx(-40.0)


# --------------------------------------------------------------------------------------------------
# the cutting pattern
# --------------------------------------------------------------------------------------------------

def _points(element):
    return np.array([[float(v) for v in q.split(",")] for q in element.get("points").split()])


def _arclength_to(polyline, point):
    """Arclength along ``polyline`` to its nearest point to ``point`` (and that distance)."""
    a, b = polyline[:-1], polyline[1:]
    edge = b - a
    t = np.clip(np.einsum("ij,ij->i", point - a, edge) / np.einsum("ij,ij->i", edge, edge), 0, 1)
    closest = a + t[:, None] * edge
    distance = np.linalg.norm(closest - point, axis=1)
    k = int(np.argmin(distance))
    lengths = np.linalg.norm(edge, axis=1)
    return float(lengths[:k].sum() + t[k] * lengths[k]), float(distance[k])


def _piece(root, side):
    group = root.find(f".//svg:g[@id='{side}-strip']", SVG)
    runs = [_points(p) for p in group.findall("svg:polyline", SVG) if p.get("class", "").startswith("crease")]
    crease = np.concatenate([runs[0]] + [r[1:] for r in runs[1:]])
    ticks = [_points(p) for p in group.findall("svg:polyline[@class='tick']", SVG)]
    numbers = [t.text for t in group.findall("svg:text[@class='tick-label']", SVG)]
    label = [t.text for t in group.findall("svg:text[@class='strip-label']", SVG)]
    return group, crease, ticks, numbers, label


@pytest.mark.parametrize("unit, factor", [("mm", 1.0), ("cm", 10.0)])
def test_flat_svg_legend_labels_ticks_and_true_scale(general, tmp_path, unit, factor):
    result = general.branches[0]
    origami = result.origami
    path = tmp_path / "flat.svg"
    drawn = pattern.write_flat_svg(origami, path, unit, title="test origami", tick_spacing=0.5)
    root = ET.parse(path).getroot()
    # true scale: the page is in mm and one user unit is one mm
    width, height = float(root.get("width").removesuffix("mm")), float(root.get("height").removesuffix("mm"))
    assert [float(v) for v in root.get("viewBox").split()] == pytest.approx([0, 0, width, height])
    bar = [_points(p) for p in root.findall(".//svg:polyline[@class='scale-bar']", SVG)]
    assert max(np.ptp(p[:, 0]) for p in bar) == pytest.approx(10.0)
    # visible title and legend (text elements, not only <desc>), strip labels
    texts = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
    title = root.find(".//svg:g[@id='legend']/svg:text[@class='title']", SVG).text
    assert title.startswith("test origami") and any(t.startswith("cut along") for t in texts)
    assert any("registration ticks every" in t for t in texts) and any("true scale" in t for t in texts)
    # the legend's fold angle is the report's (report.json)
    low, high = (result.report["mesh"]["crease_fold_angle_deg"][k] for k in ("min", "max"))
    assert any(pattern.fold_angle_text(low, high) in t for t in texts)
    # both pieces: crease at true scale, ticks at equal arclength s_k = k·Δ, numbered 0..K
    expected = np.arange(0.0, origami.crease.length + 1e-9, 0.5) * factor
    for side in ("left", "right"):
        group, crease, ticks, numbers, label = _piece(root, side)
        assert label == [f"{side} strip ({'R1' if side == 'left' else 'R2'})"]
        assert group.find(f"svg:polygon[@id='{side}-outline']", SVG) is not None
        assert np.sum(np.linalg.norm(np.diff(crease, axis=0), axis=1)) == pytest.approx(
            origami.crease.length * factor, rel=1e-4)
        assert len(ticks) == len(expected) == len(drawn.tick_arclengths)
        assert numbers == [str(k) for k in range(len(expected))]
        for s_k, tick in zip(expected, ticks):
            s, off = _arclength_to(crease, tick[0])
            assert abs(s - s_k) < 1e-3 * factor and off < 1e-3 * factor  # on the crease, at s_k
            # the tick points into its piece (the outline's interior): its end is inside the outline
        outline = _points(group.find(f"svg:polygon[@id='{side}-outline']", SVG))
        ends = np.array([t[1] for t in ticks[1:-1]])
        assert np.all([_inside(e, outline) for e in ends])


def _inside(point, polygon):
    x, y = point
    crossings = 0
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0)):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            crossings += 1
    return crossings % 2 == 1


def test_flat_svg_pieces_apart_and_glue_tabs_outside(tmp_path):
    """The helical example's strips touch at the origin in the spec: the pattern moves the right piece away."""
    results = fold_spec(load_spec(EXAMPLES / "helical_crease.toml").with_mesh(stations=80))
    origami = results.branches[0].origami
    path = tmp_path / "flat.svg"
    pattern.write_flat_svg(origami, path, "mm", glue_tabs=True)
    root = ET.parse(path).getroot()
    left = _points(root.find(".//svg:polygon[@id='left-outline']", SVG))
    right = _points(root.find(".//svg:polygon[@id='right-outline']", SVG))
    tabs = [_points(p) for p in root.findall(".//svg:g[@id='glue-tabs']/svg:polygon[@class='tab']", SVG)]
    assert len(tabs) >= 10
    for shape in [right] + tabs:
        assert not any(_inside(p, left) for p in shape) and not any(_inside(p, shape) for p in left)
    for tab in tabs:  # outside the right piece: only the base corners touch its crease
        assert not any(_inside(p, right) for p in tab[1:-1])
    texts = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
    assert any(t.startswith("glue tabs") for t in texts) and any("moved by" in t for t in texts)
    # the two pieces keep their true shape: the crease on each is as long as the crease
    for side in ("left", "right"):
        crease = _piece(root, side)[1]
        assert np.sum(np.linalg.norm(np.diff(crease, axis=0), axis=1)) == pytest.approx(150.0, rel=1e-4)


def test_interface_points_are_the_interface(general):
    """R(s), T(s) between stations (cubic Hermite from the flanks' own data) against the interface curve."""
    spec, origami = general.spec, general.branches[0].origami
    s = np.linspace(0, origami.crease.length, 333)
    for flank, curve in ((origami.left, spec.left_interface), (origami.right, spec.right_interface)):
        p, t = pattern.interface_points(flank, s)
        assert np.abs(p - curve.point(s)).max() < 1e-5
        assert np.abs(t - curve.tangent(s)).max() < 1e-4


def test_flat_pdf_pages_and_true_scale(tmp_path):
    """A4 tiles with overlaps; the 50 mm check bar and the 10 mm scale bar measure 50 and 10 mm in the PDF."""
    import matplotlib

    results = fold_spec(load_spec(EXAMPLES / "helical_crease.toml").with_mesh(stations=60))
    origami = results.branches[0].origami
    with matplotlib.rc_context({"pdf.compression": 0}):
        layout = pattern.write_flat_pdf(origami, tmp_path / "flat.pdf", "mm", paper="A4", glue_tabs=True)
        single = pattern.write_flat_pdf(origami, tmp_path / "one.pdf", "mm", paper=None)
    data = (tmp_path / "flat.pdf").read_bytes()
    assert data.startswith(b"%PDF") and data.count(b"/Type /Page\n") + data.count(b"/Type /Page ") >= layout["pages"]
    boxes = re.findall(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    mm = 72 / 25.4
    assert len(boxes) == layout["pages"] >= 2
    assert all(sorted((float(w), float(h))) == pytest.approx([210 * mm, 297 * mm], abs=0.01) for w, h in boxes)
    # windows cover the pattern with 10 mm overlaps
    canvas = pattern.cutting_pattern(origami, "mm", glue_tabs=True)
    x0 = min(w[0] for w in layout["windows"])
    x1 = max(w[2] for w in layout["windows"])
    assert x0 <= 0 and x1 >= canvas.width
    segments = [tuple(map(float, m)) for m in re.findall(rb"([\d.]+) ([\d.]+) m\s+([\d.]+) ([\d.]+) l", data)]
    horizontal = [abs(b[2] - b[0]) for b in segments if abs(b[3] - b[1]) < 1e-6]
    assert any(abs(length - 50 * mm) < 0.01 for length in horizontal)  # the check bar on every page
    assert any(abs(length - 10 * mm) < 0.01 for length in horizontal)  # the pattern's own scale bar
    plain = pattern.cutting_pattern(origami, "mm")
    assert single["pages"] == 1 and single["page_mm"] == pytest.approx((plain.width, plain.height))


def test_page_layout_rejects_unknown_paper():
    with pytest.raises(ValueError, match="unknown paper size 'B5'"):
        pattern.page_layout(300, 300, "B5")


def _polygon_distance(a, b):
    """The exact least distance between two disjoint closed polygons (vertices against edges, both ways)."""
    def vertices_to_edges(points, polygon):
        start, end = polygon, np.roll(polygon, -1, axis=0)
        edge = end - start
        t = np.clip(np.einsum("pij,ij->pi", points[:, None, :] - start[None], edge) / np.sum(edge**2, axis=1), 0, 1)
        nearest = start[None] + t[..., None] * edge[None]
        return float(np.sqrt(np.min(np.sum((points[:, None, :] - nearest) ** 2, axis=2))))
    return min(vertices_to_edges(a, b), vertices_to_edges(b, a))


def test_separating_long_pieces_keeps_the_gap_with_bounded_sampling(monkeypatch):
    """Two overlapping 30 m strips: moved apart by at least the gap less its sampling tolerance (gap/4), while
    the pairwise distance test never sees more than MAX_BOUNDARY_SAMPLES points a piece (at gap/4 = 2 mm
    these would be 30,000; the fuzz test found a spec that took minutes and gigabytes there)."""
    s = np.linspace(0.0, 30_000.0, 1201)
    bend = 40.0 * np.sin(s / 3000.0)
    left = np.concatenate([np.stack([s, bend], axis=1), np.stack([s[::-1], bend[::-1] + 20.0], axis=1)])
    right = left + np.array([5.0, 10.0])  # overlapping the left piece along its whole length
    groups = {"left-strip": [pattern.Shape(left, "cut", "#000", 0.3, closed=True)],
              "right-strip": [pattern.Shape(right, "cut", "#000", 0.3, closed=True)]}
    sizes = []
    least = pattern._least_distance

    def recorded(a, b, *args):
        sizes.append((len(a), len(b)))
        return least(a, b, *args)

    monkeypatch.setattr(pattern, "_least_distance", recorded)
    gap = 8.0
    shift = pattern._separate(groups, gap=gap)
    moved = groups["right-strip"][0].points
    assert np.allclose(moved, right + shift)
    assert _polygon_distance(left, moved) >= gap - gap / 4
    assert sizes and max(max(pair) for pair in sizes) <= pattern.MAX_BOUNDARY_SAMPLES + 1
