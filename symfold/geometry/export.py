"""Meshes of a folded shape and the files made of them: OBJ (folded and flat) and FOLD 1.2.

The two flanks of a ``FoldedOrigami`` are triangulated ruled surfaces D(s, u) = r(s) + u g(s)
(eq:developable_surface) sampled at the crease stations and along each generator. ``folded.obj`` and
``flat.obj`` list the same vertices in the same order (left flank, then right flank) with the same
faces, so the isometry of the fold can be checked edge by edge; a generator of zero length (cut at a
strip's end) contributes its crease point only, so no vertex goes unused. The FOLD file merges the
two flanks along the crease into one connected sheet: crease edges are mountain or valley folds,
triangulation edges are FOLD 1.2 join edges (``J``) carrying their true dihedral angle. The
``origami-simulator`` flavour (``origami_simulator.fold``) is the same sheet with those edges as ``F``,
the one assignment of theirs that Origami Simulator knows.

The cutting pattern (SVG, PDF) is in ``symfold.geometry.pattern``, the PNG figures in
``symfold.geometry.figures``; their functions are also reachable from here.
"""
from __future__ import annotations

import contextlib
import gc
import importlib
import json
import weakref
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from symfold.units import FOLD_UNITS

__all__ = [
    "SheetMesh", "sheet_mesh", "merged_mesh", "write_obj", "write_folded_obj", "write_flat_obj",
    "fold_arrays", "fold_document", "write_fold", "edge_length_error", "face_edge_lengths", "crease_fold_angles",
    "crease_fold_angle_range", "coincident_flanks", "overlaid_fold_sign", "degenerate_mode", "FOLD_FLAVORS",
    "ORIGAMI_SIMULATOR_ASSIGNMENTS", "ORIGAMI_SIMULATOR_MAX_VERTICES", "check_fold_flavor",
    "origami_simulator_document", "write_flavored_fold",
]
# write_flat_svg, write_flat_pdf (symfold.geometry.pattern), plot_configurations, plot_degenerate
# (symfold.geometry.figures) are also reachable from here, imported on first use

_ELSEWHERE = {"write_flat_svg": "pattern", "write_flat_pdf": "pattern", "cutting_pattern": "pattern",
              "plot_configurations": "figures", "plot_degenerate": "figures"}


def __getattr__(name):
    if name in _ELSEWHERE:
        return getattr(importlib.import_module(f"symfold.geometry.{_ELSEWHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Meshes and FOLD arrays per origami (built once, whichever file asks first; dropped with the origami).
_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _cached(origami, key, build):
    """``build(origami)`` once per origami; its arrays are made read-only (they are shared)."""
    entry = _CACHE.setdefault(origami, {})
    if key not in entry:
        value = build(origami)
        parts = value.values() if isinstance(value, dict) else (
            vars(value).values() if hasattr(value, "__dict__") else value if isinstance(value, tuple) else ())
        for part in parts:
            if isinstance(part, np.ndarray):
                part.setflags(write=False)
        entry[key] = value
    return entry[key]


@dataclass(frozen=True)
class SheetMesh:
    """The two flanks as one triangle mesh, crease vertices duplicated (left flank first, then right).

    Only vertices that a face uses are kept; ``station`` and ``parameter`` give each vertex's crease
    station i and its (s, u) on the ruled surface, ``crease_left``/``crease_right`` the vertex of each
    station's crease point on either flank (−1 if no face uses it).
    """

    folded: np.ndarray  # (V, 3)
    flat: np.ndarray  # (V, 2) reference-plane coordinates of the same vertices
    faces: np.ndarray  # (F, 3), counter-clockwise in the reference plane (seen from +z)
    side: np.ndarray  # (F,) 0 for faces of the left flank, 1 for the right flank
    left_shape: tuple  # (n, m) grid of the left flank's generator points
    right_shape: tuple
    station: np.ndarray  # (V,) crease station of each vertex
    parameter: np.ndarray  # (V, 2) (s, u) of each vertex: D = r(s) + u g(s)
    crease_left: np.ndarray  # (n,) vertex ids of r(s_i) on the left flank
    crease_right: np.ndarray  # (n,)


def _flank_grid(flank):
    """Vertices, flat vertices, (s, u) and faces of one flank's full grid; zero-length generators collapse."""
    vertices = np.asarray(flank.vertices, dtype=float).reshape(-1, 3)
    flat = np.asarray(flank.flat_vertices, dtype=float).reshape(-1, 2)
    n, m = flank.vertices.shape[:2]
    length = np.asarray(flank.length_used, dtype=float)
    u = length[:, None] * np.linspace(0.0, 1.0, m)[None, :]
    parameter = np.stack([np.repeat(np.asarray(flank.s, dtype=float), m), u.ravel()], axis=1)
    index = np.arange(n * m).reshape(n, m)
    scale = max(float(np.ptp(flat, axis=0).max()), 1e-300)
    collapsed = length <= 1e-12 * scale
    index[collapsed, :] = index[collapsed, :1]  # every point of a zero-length generator is its crease point
    faces = index.ravel()[np.asarray(flank.triangles(), dtype=np.int64).reshape(-1, 3)]
    return vertices, flat, parameter, faces


def _orient(flat, faces):
    """Faces counter-clockwise in the reference plane; degenerate (zero-area) faces dropped."""
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
    a, b, c = flat[faces[:, 0]], flat[faces[:, 1]], flat[faces[:, 2]]
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    scale = max(float(np.ptp(flat, axis=0).max()) if flat.size else 1.0, 1e-300)
    keep = np.abs(area) > 1e-14 * scale * scale
    faces = faces[keep].copy()
    flip = area[keep] < 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    return faces


def _build_sheet(origami) -> SheetMesh:
    lv, lf, lp, lt = _flank_grid(origami.left)
    rv, rf, rp, rt = _flank_grid(origami.right)
    (n, m), (n_right, m_right) = origami.left.vertices.shape[:2], origami.right.vertices.shape[:2]
    offset = len(lv)
    folded, flat, parameter = np.concatenate([lv, rv]), np.concatenate([lf, rf]), np.concatenate([lp, rp])
    station = np.concatenate([np.repeat(np.arange(n), m), np.repeat(np.arange(n_right), m_right)])
    left_faces, right_faces = _orient(flat, lt), _orient(flat, rt + offset)
    faces = np.concatenate([left_faces, right_faces])
    used = np.zeros(len(folded), dtype=bool)
    used[faces.ravel()] = True
    new_id = np.where(used, np.cumsum(used) - 1, -1)
    crease_left, crease_right = new_id[np.arange(n) * m], new_id[offset + np.arange(n_right) * m_right]
    side = np.concatenate([np.zeros(len(left_faces), dtype=np.int8), np.ones(len(right_faces), dtype=np.int8)])
    return SheetMesh(folded[used], flat[used], new_id[faces], side, (n, m), (n_right, m_right), station[used],
                     parameter[used], crease_left, crease_right)


def sheet_mesh(origami) -> SheetMesh:
    """Concatenate the left and right flanks (crease vertices duplicated: R1(s) ≠ R2(s) in the plane)."""
    return _cached(origami, "sheet", _build_sheet)


def _build_merged(origami):
    mesh = sheet_mesh(origami)
    if mesh.left_shape[0] != mesh.right_shape[0]:
        raise ValueError("left and right flanks must share the crease stations")
    both = (mesh.crease_left >= 0) & (mesh.crease_right >= 0)
    gap = np.linalg.norm(mesh.folded[mesh.crease_left[both]] - mesh.folded[mesh.crease_right[both]], axis=1)
    scale = max(float(np.ptp(mesh.folded, axis=0).max()), 1e-300)
    if gap.size and gap.max() > 1e-9 * scale:
        raise ValueError(f"the flanks do not share the crease (gap {gap.max():.3g}); the first generator point "
                         "must be r(s)")
    alias = np.arange(len(mesh.folded))
    alias[mesh.crease_right[both]] = mesh.crease_left[both]  # the right flank's crease points are the left's
    faces = alias[mesh.faces]
    used = np.zeros(len(alias), dtype=bool)
    used[faces.ravel()] = True
    new_id = np.where(used, np.cumsum(used) - 1, -1)
    crease = np.where(mesh.crease_left >= 0, mesh.crease_left, mesh.crease_right)
    crease_stations = np.flatnonzero(crease >= 0)
    return mesh.folded[used], new_id[faces], new_id[alias[crease[crease_stations]]], crease_stations


def merged_mesh(origami):
    """One connected folded sheet: the right flank's crease vertices are the left flank's.

    Returns ``(vertices (V, 3), faces (F, 3), crease_vertex_ids (k,))``, the crease vertices in station
    order (faces in the order of ``sheet_mesh``; every vertex is used by a face).
    """
    vertices, faces, crease, _ = _cached(origami, "merged", _build_merged)
    return vertices, faces, crease


# --------------------------------------------------------------------------------------------------
# OBJ
# --------------------------------------------------------------------------------------------------

def _face_lines(faces) -> str:
    return "\n".join(map("f {} {} {}".format, *(np.asarray(faces, dtype=np.int64) + 1).T.tolist()))


def write_obj(path, vertices, faces, comment: str = "", face_lines: str | None = None) -> None:
    """A Wavefront OBJ: ``v x y z`` lines then 1-based ``f i j k`` lines (``face_lines``: those lines, preformatted)."""
    vertices = np.asarray(vertices, dtype=float)
    if vertices.shape[1] == 2:
        vertices = np.column_stack([vertices, np.zeros(len(vertices))])
    lines = [f"# {line}" for line in comment.splitlines()] if comment else []
    lines += list(map("v {:.12g} {:.12g} {:.12g}".format, *vertices.T.tolist()))
    lines.append(_face_lines(faces) if face_lines is None else face_lines)
    Path(path).write_text("\n".join(lines) + "\n")


def _header(origami, what):
    b = origami.branch
    return (f"symfold {what}: branch {b.name} (sigma_L={b.sigma_left:+d}, delta_L={b.delta_left:+d}, "
            f"sigma_R={b.sigma_right:+d}, delta_R={b.delta_right:+d})\n"
            "vertices: left flank then right flank, station-major, crease point first on each generator;\n"
            "a generator of zero length (cut at a strip's end) has its crease point only")


def write_folded_obj(origami, path) -> None:
    """folded.obj: the 3D flanks D_L, D_R (eq:developable_surface_left, eq:developable_surface_right)."""
    mesh = sheet_mesh(origami)
    write_obj(path, mesh.folded, mesh.faces, _header(origami, "folded configuration"),
              _cached(origami, "obj_faces", lambda o: _face_lines(sheet_mesh(o).faces)))


def write_flat_obj(origami, path) -> None:
    """flat.obj: the same vertices in the reference plane (z = 0), same order and faces (the cutting pattern)."""
    mesh = sheet_mesh(origami)
    write_obj(path, mesh.flat, mesh.faces, _header(origami, "reference (flat) configuration, z = 0"),
              _cached(origami, "obj_faces", lambda o: _face_lines(sheet_mesh(o).faces)))


def face_edge_lengths(mesh: SheetMesh):
    """(folded, flat) lengths of every face's three sides, (3F,) each (interior edges appear twice)."""
    edges = np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]])
    folded = np.sqrt(np.sum((mesh.folded[edges[:, 0]] - mesh.folded[edges[:, 1]]) ** 2, axis=1))
    flat = np.sqrt(np.sum((mesh.flat[edges[:, 0]] - mesh.flat[edges[:, 1]]) ** 2, axis=1))
    return folded, flat


def edge_length_error(mesh: SheetMesh, lengths=None) -> float:
    """Largest |edge length folded − edge length flat| over all face edges (the isometry error)."""
    folded, flat = face_edge_lengths(mesh) if lengths is None else lengths
    return float(np.max(np.abs(folded - flat))) if len(folded) else 0.0


# --------------------------------------------------------------------------------------------------
# FOLD
# --------------------------------------------------------------------------------------------------

def _face_normals(vertices, faces):
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    normal = np.cross(b - a, c - a)
    return normal / np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]


def _edges(faces, vertex_count):
    """Unique undirected edges; for each, how many faces use it and the first two of them (directed)."""
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    owner = np.tile(np.arange(len(faces)), 3)
    key = np.minimum(directed[:, 0], directed[:, 1]) * vertex_count + np.maximum(directed[:, 0], directed[:, 1])
    order = np.argsort(key, kind="stable")
    unique_keys, start, count = np.unique(key[order], return_index=True, return_counts=True)
    edges = np.stack([unique_keys // vertex_count, unique_keys % vertex_count], axis=1)
    first = order[start]
    second = order[np.minimum(start + 1, len(order) - 1)]
    return edges, count, directed, owner, first, second


def crease_fold_angles(vertices, faces, a, b, f1, f2):
    """Signed fold angles (degrees; FOLD sign: valley > 0, mountain < 0) across the edges a→b between faces f1, f2.

    The angle is the rotation from the normal of f1 to that of f2 about the edge a→b as f1 traverses
    it, seen from the side of the sheet that faces +z in the reference plane (faces counter-clockwise
    there); it is symmetric in the two faces. Used for every interior edge: crease and facet joins.
    """
    normals = _face_normals(vertices, faces)
    e = vertices[b] - vertices[a]
    e /= np.maximum(np.linalg.norm(e, axis=1), 1e-300)[:, None]
    n1, n2 = normals[f1], normals[f2]
    return np.degrees(np.arctan2(np.einsum("ij,ij->i", np.cross(n2, n1), e), np.einsum("ij,ij->i", n1, n2)))


def coincident_flanks(origami, tolerance: float = 1e-9) -> bool:
    """Whether the two flanks are one surface, D_R = D_L as ruled surfaces (the overlaid mode, Section 2.4)."""
    gap = np.max(np.linalg.norm(np.asarray(origami.left.generator) - np.asarray(origami.right.generator), axis=1))
    return bool(gap < tolerance)


def overlaid_fold_sign(origami) -> int:
    """+1 (valley, +180°) or −1 (mountain, −180°): the crease of coincident flanks, by symfold's convention.

    Where the flanks coincide the dihedral is 180° and the geometry does not say which strip lies on
    which side. symfold takes the limit κgL + κgR → 0⁻ of the neighbouring non-degenerate folds, whose
    crease angle tends to σL · 180° (measured in ``tests/test_export.py``): valley for σL = +1 (the
    strips' printed sides face each other), mountain for σL = −1 (the mirror image).
    """
    return 1 if origami.branch.sigma_left > 0 else -1


def _separated(p, q, tolerance):
    """For triangle pairs p, q (k, 3, 2): True where an edge normal of either separates them (no area overlap)."""
    separated = np.zeros(len(p), dtype=bool)
    for tri in (p, q):
        for i in range(3):
            edge = tri[:, (i + 1) % 3] - tri[:, i]
            axis = np.stack([-edge[:, 1], edge[:, 0]], axis=1)
            axis /= np.maximum(np.linalg.norm(axis, axis=1), 1e-300)[:, None]
            pp, qq = np.einsum("kvj,kj->kv", p, axis), np.einsum("kvj,kj->kv", q, axis)
            separated |= (pp.max(axis=1) <= qq.min(axis=1) + tolerance) | (qq.max(axis=1) <= pp.min(axis=1) + tolerance)
    return separated


def _overlapping_faces(mesh: SheetMesh):
    """(left face, right face) pairs of coincident flanks that overlap with positive area.

    Both flanks are the same ruled surface, so two faces overlap in space exactly where their (s, u)
    triangles overlap; faces are compared within one station interval.
    """
    tri = mesh.parameter[mesh.faces]  # (F, 3, 2) in (s, u)
    strip = mesh.station[mesh.faces].min(axis=1)
    u_low, u_high = tri[..., 1].min(axis=1), tri[..., 1].max(axis=1)
    tolerance = 1e-9 * max(float(np.ptp(mesh.parameter, axis=0).max()), 1e-300)
    left, right = np.flatnonzero(mesh.side == 0), np.flatnonzero(mesh.side == 1)
    pairs = []
    for i in np.intersect1d(strip[left], strip[right]):
        a, b = left[strip[left] == i], right[strip[right] == i]
        hit = ((u_low[a][:, None] < u_high[b][None, :] - tolerance)
               & (u_low[b][None, :] < u_high[a][:, None] - tolerance))
        ia, ib = np.nonzero(hit)
        pairs.append(np.stack([a[ia], b[ib]], axis=1))
    pairs = np.concatenate(pairs) if pairs else np.zeros((0, 2), dtype=np.int64)
    keep = ~_separated(tri[pairs[:, 0]], tri[pairs[:, 1]], tolerance)
    return pairs[keep]


def _build_fold_arrays(origami) -> dict:
    vertices, faces, crease_ids, crease_stations = _cached(origami, "merged", _build_merged)
    edges, count, directed, owner, first, second = _edges(faces, len(vertices))
    consecutive = (np.diff(crease_stations) == 1)
    crease_keys = (np.minimum(crease_ids[:-1], crease_ids[1:]) * len(vertices)
                   + np.maximum(crease_ids[:-1], crease_ids[1:]))[consecutive]
    interior = count == 2
    is_crease = np.isin(edges[:, 0] * len(vertices) + edges[:, 1], crease_keys) & interior
    fold_angle = np.zeros(len(edges))
    f1, f2 = first[interior], second[interior]
    fold_angle[interior] = crease_fold_angles(vertices, faces, directed[f1, 0], directed[f1, 1], owner[f1], owner[f2])
    overlaid = coincident_flanks(origami)
    if overlaid:  # the dihedral is ±180° up to round-off: the layer order is a convention
        fold_angle[is_crease] = 180.0 * overlaid_fold_sign(origami)
    assignment = np.full(len(edges), "J", dtype=object)
    assignment[count == 1] = "B"
    assignment[is_crease] = np.where(fold_angle[is_crease] > 0, "V", np.where(fold_angle[is_crease] < 0, "M", "F"))
    face_orders = np.zeros((0, 3), dtype=np.int64)
    if overlaid:
        # [f, g, s]: f lies on the side of g's normal (s = +1) or opposite it (s = −1); valley: the normals
        # of the coincident faces point into each other, so the left face lies on the right face's side
        pairs = _overlapping_faces(sheet_mesh(origami))
        face_orders = np.column_stack([pairs, np.full(len(pairs), overlaid_fold_sign(origami))])
    return {"vertices": vertices, "faces": faces, "edges": edges, "assignment": assignment,
            "fold_angle": fold_angle, "crease_vertices": crease_ids, "crease_stations": crease_stations,
            "crease_edges": np.flatnonzero(is_crease), "face_orders": face_orders, "coincident_flanks": overlaid}


def fold_arrays(origami) -> dict:
    """The merged sheet as arrays: vertices, faces, edges, assignment (M/V/B/J), fold angles, crease ids, faceOrders."""
    return _cached(origami, "fold", _build_fold_arrays)


def crease_fold_angle_range(origami):
    """(min, max) of the crease edges' fold angles in degrees (valley > 0), or (None, None) without crease edges."""
    arrays = fold_arrays(origami)
    angles = arrays["fold_angle"][arrays["crease_edges"]]
    return (float(angles.min()), float(angles.max())) if angles.size else (None, None)


def _fold_fields(origami, length_unit: str) -> dict:
    """The FOLD 1.2 fields, the large ones as numpy arrays (see ``fold_document``)."""
    arrays = fold_arrays(origami)
    b = origami.branch
    attributes = ["3D", "manifold", "orientable", "joins", "noCuts", "convexFaces"]
    if len(arrays["face_orders"]):
        attributes.append("selfTouching")
    fields = {
        "file_spec": 1.2,
        "file_creator": "symfold",
        "file_classes": ["singleModel"],
        "file_title": f"curved-crease origami, branch {b.name}",
        "frame_title": f"folded configuration {b.name}",
        "frame_classes": ["foldedForm"],
        "frame_attributes": attributes,
        "frame_unit": length_unit if length_unit in FOLD_UNITS else "unit",
        "vertices_coords": np.round(arrays["vertices"], 12),
        "faces_vertices": arrays["faces"],
        "edges_vertices": arrays["edges"],
        "edges_assignment": arrays["assignment"],
        "edges_foldAngle": np.round(arrays["fold_angle"], 9),
    }
    if len(arrays["face_orders"]):
        fields["faceOrders"] = arrays["face_orders"]
    fields.update({
        "symfold:branch": {"sigma_left": b.sigma_left, "delta_left": b.delta_left,
                           "sigma_right": b.sigma_right, "delta_right": b.delta_right},
        "symfold:crease_vertices": arrays["crease_vertices"],
        "symfold:fold_angle_convention": "degrees; valley > 0, mountain < 0, seen from the +z side of the "
                                         "reference plane (the printed side of flat.svg); J edges carry the "
                                         "dihedral of their two triangles",
    })
    if arrays["coincident_flanks"]:
        fields["symfold:layer_order"] = ("the flanks coincide (overlaid mode): crease at sigma_L * 180 deg, the "
                                         "limit of kgL + kgR -> 0 from below; faceOrders follow it")
    return fields


@contextlib.contextmanager
def _collector_paused():
    """Pause the cyclic garbage collector: ``tolist()`` of a mesh makes ~10⁵ small lists, and the collector
    would rescan them over and over (measured: 2–4× slower FOLD writing)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def fold_document(origami, length_unit: str = "mm") -> dict:
    """The FOLD 1.2 document of the folded sheet (as JSON-ready Python values).

    One connected mesh; crease edges ``M``/``V`` with their fold angle, boundary ``B``, triangulation
    edges ``J`` (join: "edges that are present only for modeling purposes", FOLD 1.2, ``edges_assignment``)
    with their true dihedral angle, so a simulator that keeps J-joined faces as one face sees the
    developable flanks' curvature; ``faceOrders`` for coincident faces (the overlaid mode).
    """
    return _json_values(_fold_fields(origami, length_unit))


def _json_values(fields: dict) -> dict:
    """The fields with numpy arrays as (nested) lists."""
    with _collector_paused():
        return {key: value.tolist() if isinstance(value, np.ndarray) else value for key, value in fields.items()}


def _write_document(document: dict, path) -> dict:
    """A FOLD document as JSON, one top-level key per line (each value by the C encoder)."""
    with _collector_paused():
        body = ",\n".join(f" {json.dumps(key)}: {json.dumps(value, separators=(',', ':'))}"
                          for key, value in document.items())
    Path(path).write_text("{\n" + body + "\n}\n")
    return document


def write_fold(origami, path, length_unit: str = "mm") -> dict:
    """folded.fold: the FOLD 1.2 document, one top-level key per line."""
    return _write_document(fold_document(origami, length_unit), path)


# --------------------------------------------------------------------------------------------------
# FOLD flavours for clients that predate FOLD 1.2
# --------------------------------------------------------------------------------------------------

#: The FOLD files a fold can add beside folded.fold: flavour name -> file name.
FOLD_FLAVORS = {"origami-simulator": "origami_simulator.fold"}
#: The edge assignments Origami Simulator knows (its line table in js/model.js has these keys only).
ORIGAMI_SIMULATOR_ASSIGNMENTS = ("U", "V", "M", "B", "F", "C")
#: Origami Simulator indexes vertices with 16-bit integers (Uint16Array in js/model.js).
ORIGAMI_SIMULATOR_MAX_VERTICES = 65535


def check_fold_flavor(origami, flavor: str) -> None:
    """Raise ``ValueError`` if the origami cannot be written in ``flavor`` (its client's own limits)."""
    if flavor not in FOLD_FLAVORS:
        raise ValueError(f"unknown FOLD flavour {flavor!r}; known: {', '.join(FOLD_FLAVORS)}")
    count = len(fold_arrays(origami)["vertices"])
    if flavor == "origami-simulator" and count > ORIGAMI_SIMULATOR_MAX_VERTICES:
        raise ValueError(f"branch {origami.branch.name} has {count} vertices; Origami Simulator indexes "
                         f"vertices with 16 bits (at most {ORIGAMI_SIMULATOR_MAX_VERTICES}): lower the "
                         "stations or points per generator")


def origami_simulator_document(origami, length_unit: str = "mm") -> dict:
    """The folded sheet for Origami Simulator: ``fold_document`` with every join edge ``J`` written as ``F``.

    The app's edge tables know U, V, M, B, F, C only (a ``J`` edge stops its loader); an ``F`` edge with a
    fold angle becomes one of its crease constraints aiming at fold percent × that angle, so the
    triangulation edges keep their true dihedrals, as the ``J`` edges of folded.fold do. Vertices, faces,
    edges and fold angles are those of ``fold_document``; FOLD 1.2 would want ``F`` edges at 0°, so this
    file is for the app, folded.fold for everything else.
    """
    check_fold_flavor(origami, "origami-simulator")
    fields = _fold_fields(origami, length_unit)
    assignment = fields["edges_assignment"].copy()
    assignment[assignment == "J"] = "F"
    unknown = set(assignment.tolist()) - set(ORIGAMI_SIMULATOR_ASSIGNMENTS)
    if unknown:  # the app's loader would stop at the first of them
        raise ValueError(f"edge assignments {sorted(unknown)} are unknown to Origami Simulator")
    fields["edges_assignment"] = assignment
    fields["frame_attributes"] = [name for name in fields["frame_attributes"] if name != "joins"]
    fields["file_title"] += " (for Origami Simulator)"
    fields["symfold:fold_angle_convention"] = (
        "degrees; valley > 0, mountain < 0, seen from the +z side of the reference plane (the printed side of "
        "flat.svg); F edges are folded.fold's J (triangulation) edges and carry the dihedral of their two "
        "triangles")
    return _json_values(fields)


#: Each flavour's document builder (origami, length_unit) -> dict.
_FLAVOR_DOCUMENTS = {"origami-simulator": origami_simulator_document}


def write_flavored_fold(origami, path, flavor: str, length_unit: str = "mm") -> dict:
    """The FOLD file of one flavour (``FOLD_FLAVORS``), e.g. origami_simulator.fold."""
    check_fold_flavor(origami, flavor)
    return _write_document(_FLAVOR_DOCUMENTS[flavor](origami, length_unit), path)


def degenerate_mode(origami, tolerance: float = 1e-8) -> dict:
    """Classify a configuration: symmetric D_R − r = (I − 2b⊗b)(D_L − r), overlaid D_R = D_L, or neither."""
    left = np.asarray(origami.left.vertices, dtype=float)
    right = np.asarray(origami.right.vertices, dtype=float)
    r = np.asarray(origami.crease.position, dtype=float)
    b = np.asarray(origami.crease.binormal, dtype=float)
    scale = max(float(np.ptp(np.concatenate([left.reshape(-1, 3), right.reshape(-1, 3)]), axis=0).max()), 1e-300)
    if left.shape == right.shape:
        dl, dr = left - r[:, None, :], right - r[:, None, :]
    else:  # compare the unit generators
        dl = np.asarray(origami.left.generator, dtype=float)[:, None, :]
        dr = np.asarray(origami.right.generator, dtype=float)[:, None, :]
        scale = 1.0
    mirrored = dl - 2.0 * np.einsum("ijk,ik->ij", dl, b)[..., None] * b[:, None, :]
    symmetric = float(np.max(np.linalg.norm(dr - mirrored, axis=-1))) / scale
    overlaid = float(np.max(np.linalg.norm(dr - dl, axis=-1))) / scale
    mode = "symmetric" if symmetric < tolerance else ("overlaid" if overlaid < tolerance else "neither")
    return {"mode": mode, "symmetric_residual": symmetric, "overlaid_residual": overlaid}
