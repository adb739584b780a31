"""Writers for folded shapes: OBJ meshes (folded and flat), the SVG cutting pattern, FOLD files and PNG figures.

The two flanks of a ``FoldedOrigami`` are triangulated ruled surfaces D(s, u) = r(s) + u g(s)
(eq:developable_surface) sampled at the crease stations and along each generator. ``folded.obj`` and
``flat.obj`` list the same vertices in the same order (left flank, then right flank) with the same
faces, so the isometry of the fold can be checked edge by edge. The FOLD file merges the two
flanks along the crease into one connected sheet whose crease edges are mountain or valley folds.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from symfold.units import FOLD_UNITS, LENGTH_UNITS_MM

__all__ = [
    "SheetMesh", "sheet_mesh", "merged_mesh", "write_obj", "write_folded_obj", "write_flat_obj",
    "fold_arrays", "fold_document", "write_fold", "write_flat_svg", "plot_configurations", "plot_degenerate",
    "edge_length_error", "crease_fold_angles",
]



@dataclass(frozen=True)
class SheetMesh:
    """The two flanks as one triangle mesh with duplicated crease vertices (left first, then right)."""

    folded: np.ndarray  # (V, 3)
    flat: np.ndarray  # (V, 2) reference-plane coordinates of the same vertices
    faces: np.ndarray  # (F, 3), counter-clockwise in the reference plane (seen from +z)
    side: np.ndarray  # (F,) 0 for faces of the left flank, 1 for the right flank
    left_shape: tuple  # (n, m) grid of the left flank's vertices
    right_shape: tuple


def _flank_arrays(flank, offset=0):
    """Vertices, flat vertices and faces of one flank; generators of zero length collapse onto the crease."""
    vertices = np.asarray(flank.vertices, dtype=float)
    flat = np.asarray(flank.flat_vertices, dtype=float)
    faces = np.asarray(flank.triangles(), dtype=np.int64).reshape(-1, 3)
    n, m = vertices.shape[:2]
    index = np.arange(n * m).reshape(n, m)
    scale = max(float(np.ptp(flat.reshape(-1, 2), axis=0).max()), 1e-300)
    collapsed = np.asarray(flank.length_used, dtype=float) <= 1e-12 * scale
    index[collapsed, :] = index[collapsed, :1]  # every point of a zero-length generator is its crease point
    faces = index.ravel()[faces]
    return vertices, flat, faces + offset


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


def sheet_mesh(origami) -> SheetMesh:
    """Concatenate the left and right flanks (crease vertices duplicated: R1(s) ≠ R2(s) in the plane)."""
    lv, lf, lt = _flank_arrays(origami.left)
    n_left = lv.shape[0] * lv.shape[1]
    rv, rf, rt = _flank_arrays(origami.right, offset=n_left)
    folded = np.concatenate([lv.reshape(-1, 3), rv.reshape(-1, 3)])
    flat = np.concatenate([lf.reshape(-1, 2), rf.reshape(-1, 2)])
    left_faces = _orient(flat, lt)
    right_faces = _orient(flat, rt)
    faces = np.concatenate([left_faces, right_faces])
    side = np.concatenate([np.zeros(len(left_faces), dtype=np.int8), np.ones(len(right_faces), dtype=np.int8)])
    return SheetMesh(folded, flat, faces, side, lv.shape[:2], rv.shape[:2])


def merged_mesh(origami):
    """One connected folded sheet: the right flank's crease vertices are the left flank's.

    Returns ``(vertices (V, 3), faces (F, 3), crease_vertex_ids (n,))`` with the crease vertices in
    station order.
    """
    mesh = sheet_mesh(origami)
    n, m = mesh.left_shape
    n_right, m_right = mesh.right_shape
    if n_right != n:
        raise ValueError("left and right flanks must share the crease stations")
    n_left = n * m
    left_crease = np.arange(n) * m
    right_crease = n_left + np.arange(n) * m_right
    gap = np.max(np.linalg.norm(mesh.folded[left_crease] - mesh.folded[right_crease], axis=1))
    scale = max(float(np.ptp(mesh.folded, axis=0).max()), 1e-300)
    if gap > 1e-9 * scale:
        raise ValueError(f"the flanks do not share the crease (gap {gap:.3g}); the first generator point must be r(s)")
    total = mesh.folded.shape[0]
    alias = np.arange(total)
    alias[right_crease] = left_crease  # the right flank's crease points are the left flank's
    faces = alias[mesh.faces]
    used = np.zeros(total, dtype=bool)
    used[faces.ravel()] = True
    used[left_crease] = True
    new_id = np.cumsum(used) - 1  # drop points no face uses (collapsed zero-length generators)
    return mesh.folded[used], new_id[faces], new_id[left_crease]


# --------------------------------------------------------------------------------------------------
# OBJ
# --------------------------------------------------------------------------------------------------

def write_obj(path, vertices, faces, comment: str = "") -> None:
    """A Wavefront OBJ: ``v x y z`` lines then 1-based ``f i j k`` lines."""
    vertices = np.asarray(vertices, dtype=float)
    if vertices.shape[1] == 2:
        vertices = np.column_stack([vertices, np.zeros(len(vertices))])
    lines = [f"# {line}" for line in comment.splitlines()] if comment else []
    lines += list(map("v {:.12g} {:.12g} {:.12g}".format, *vertices.T.tolist()))
    lines += list(map("f {} {} {}".format, *(np.asarray(faces, dtype=np.int64) + 1).T.tolist()))
    Path(path).write_text("\n".join(lines) + "\n")


def _header(origami, what):
    b = origami.branch
    return (f"symfold {what}: branch {b.name} (sigma_L={b.sigma_left:+d}, delta_L={b.delta_left:+d}, "
            f"sigma_R={b.sigma_right:+d}, delta_R={b.delta_right:+d})\n"
            "vertices: left flank then right flank, station-major, crease point first on each generator")


def write_folded_obj(origami, path) -> None:
    """folded.obj: the 3D flanks D_L, D_R (eq:developable_surface_left, eq:developable_surface_right)."""
    mesh = sheet_mesh(origami)
    write_obj(path, mesh.folded, mesh.faces, _header(origami, "folded configuration"))


def write_flat_obj(origami, path) -> None:
    """flat.obj: the same vertices in the reference plane (z = 0), same order and faces (the cutting pattern)."""
    mesh = sheet_mesh(origami)
    write_obj(path, mesh.flat, mesh.faces, _header(origami, "reference (flat) configuration, z = 0"))


def edge_length_error(mesh: SheetMesh) -> float:
    """Largest |edge length folded − edge length flat| over all face edges (the isometry error)."""
    edges = np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]])
    folded = np.linalg.norm(mesh.folded[edges[:, 0]] - mesh.folded[edges[:, 1]], axis=1)
    flat = np.linalg.norm(mesh.flat[edges[:, 0]] - mesh.flat[edges[:, 1]], axis=1)
    return float(np.max(np.abs(folded - flat))) if len(edges) else 0.0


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
    there); it is symmetric in the two faces.
    """
    normals = _face_normals(vertices, faces)
    e = vertices[b] - vertices[a]
    e /= np.maximum(np.linalg.norm(e, axis=1), 1e-300)[:, None]
    n1, n2 = normals[f1], normals[f2]
    return np.degrees(np.arctan2(np.einsum("ij,ij->i", np.cross(n2, n1), e), np.einsum("ij,ij->i", n1, n2)))


def fold_arrays(origami) -> dict:
    """The merged sheet as arrays: vertices, faces, edges, their assignment (M/V/B/F) and fold angles, crease ids."""
    vertices, faces, crease_ids = merged_mesh(origami)
    edges, count, directed, owner, first, second = _edges(faces, len(vertices))
    is_crease_vertex = np.zeros(len(vertices), dtype=bool)
    is_crease_vertex[crease_ids] = True
    assignment = np.where(count == 1, "B", "F").astype(object)
    fold_angle = np.zeros(len(edges))
    crease_edge = np.flatnonzero(is_crease_vertex[edges[:, 0]] & is_crease_vertex[edges[:, 1]] & (count == 2))
    if crease_edge.size:
        f1, f2 = first[crease_edge], second[crease_edge]
        angles = crease_fold_angles(vertices, faces, directed[f1, 0], directed[f1, 1], owner[f1], owner[f2])
        fold_angle[crease_edge] = angles
        assignment[crease_edge] = np.where(angles > 0, "V", np.where(angles < 0, "M", "F"))
    return {"vertices": vertices, "faces": faces, "edges": edges, "assignment": assignment,
            "fold_angle": fold_angle, "crease_vertices": crease_ids}


def fold_document(origami, length_unit: str = "mm") -> dict:
    """The FOLD v1.1 document of the folded sheet (one connected mesh, crease edges M/V, boundary B, rest F)."""
    arrays = fold_arrays(origami)
    vertices, faces, edges = arrays["vertices"], arrays["faces"], arrays["edges"]
    assignment, fold_angle, crease_ids = arrays["assignment"], arrays["fold_angle"], arrays["crease_vertices"]
    b = origami.branch
    return {
        "file_spec": 1.1,
        "file_creator": "symfold",
        "file_classes": ["singleModel"],
        "file_title": f"curved-crease origami, branch {b.name}",
        "frame_title": f"folded configuration {b.name}",
        "frame_classes": ["foldedForm"],
        "frame_attributes": ["3D", "manifold", "orientable"],
        "frame_unit": length_unit if length_unit in FOLD_UNITS else "unit",
        "vertices_coords": np.round(vertices, 12).tolist(),
        "faces_vertices": faces.tolist(),
        "edges_vertices": edges.tolist(),
        "edges_assignment": assignment.tolist(),
        "edges_foldAngle": np.round(fold_angle, 9).tolist(),
        "symfold:branch": {"sigma_left": b.sigma_left, "delta_left": b.delta_left,
                           "sigma_right": b.sigma_right, "delta_right": b.delta_right},
        "symfold:crease_vertices": crease_ids.tolist(),
        "symfold:fold_angle_convention": "degrees; valley > 0, mountain < 0, seen from the +z side of the "
                                         "reference plane (the printed side of flat.svg)",
    }


def write_fold(origami, path, length_unit: str = "mm") -> dict:
    document = fold_document(origami, length_unit)
    # one top-level key per line; each value by the C encoder (an indented dump is ~10x slower)
    body = ",\n".join(f" {json.dumps(key)}: {json.dumps(value, separators=(',', ':'))}"
                      for key, value in document.items())
    Path(path).write_text("{\n" + body + "\n}\n")
    return document


# --------------------------------------------------------------------------------------------------
# SVG cutting pattern
# --------------------------------------------------------------------------------------------------

def _outline(flat_grid):
    """The boundary of a flank's flat domain: crease, last generator, far ends (reversed), first generator."""
    return np.concatenate([flat_grid[:, 0], flat_grid[-1, 1:], flat_grid[-2::-1, -1], flat_grid[0, -2:0:-1]])


def write_flat_svg(origami, path, length_unit: str = "mm", max_generators: int = 60) -> None:
    """flat.svg: the cutting pattern at true scale (millimetres): outlines, crease and generators.

    The crease is drawn red where it is a mountain fold and blue where it is a valley fold (as seen
    from the drawn side); generators are thin grey lines (every k-th station).
    """
    if length_unit not in LENGTH_UNITS_MM:
        raise ValueError(f"unknown length unit {length_unit!r}")
    scale = LENGTH_UNITS_MM[length_unit]
    left = np.asarray(origami.left.flat_vertices, dtype=float) * scale
    right = np.asarray(origami.right.flat_vertices, dtype=float) * scale
    everything = np.concatenate([left.reshape(-1, 2), right.reshape(-1, 2)])
    margin = 10.0
    lo = everything.min(axis=0) - margin
    hi = everything.max(axis=0) + margin
    width, height = hi - lo

    def xy(p):
        return f"{p[0] - lo[0]:.4f},{hi[1] - p[1]:.4f}"  # SVG y points down

    arrays = fold_arrays(origami)
    angles = arrays["fold_angle"]
    crease_ids = arrays["crease_vertices"].tolist()
    folds = np.flatnonzero(np.isin(arrays["assignment"], ["M", "V"]))
    sense = {(int(a), int(b)): kind for (a, b), kind in zip(arrays["edges"][folds], arrays["assignment"][folds])}
    n = len(crease_ids)
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{width:.4f}mm" height="{height:.4f}mm" '
        f'viewBox="0 0 {width:.4f} {height:.4f}">',
        f"<title>{escape('cutting pattern, branch ' + origami.branch.name)}</title>",
        "<desc>" + escape(f"True scale: 1 user unit = 1 mm (spec length unit: {length_unit}, 1 {length_unit} = "
                          f"{scale:g} mm). Cut along the black outlines; fold along the crease (red: mountain, "
                          "blue: valley, seen from this side); grey lines are the generators.") + "</desc>",
    ]
    for name, grid in (("left", left), ("right", right)):
        n_st, m = grid.shape[:2]
        parts.append(f'<g id="{name}-strip">')
        outline = " ".join(xy(p) for p in _outline(grid))
        parts.append(f'<polygon id="{name}-outline" points="{outline}" fill="none" stroke="black" stroke-width="0.3"/>')
        step = max(1, int(math.ceil(n_st / max_generators)))
        lines = []
        for i in range(0, n_st, step):
            lines.append(f'<line x1="{grid[i, 0, 0] - lo[0]:.4f}" y1="{hi[1] - grid[i, 0, 1]:.4f}" '
                         f'x2="{grid[i, -1, 0] - lo[0]:.4f}" y2="{hi[1] - grid[i, -1, 1]:.4f}"/>')
        parts.append(f'<g id="{name}-generators" stroke="#888888" stroke-width="0.15">' + "".join(lines) + "</g>")
        # crease, coloured by mountain / valley
        runs, current, kind_prev = [], [0], None
        for i in range(n - 1):
            kind = sense.get((min(crease_ids[i], crease_ids[i + 1]), max(crease_ids[i], crease_ids[i + 1])), "F")
            if kind_prev is not None and kind != kind_prev:
                runs.append((kind_prev, current))
                current = [i]
            current.append(i + 1)
            kind_prev = kind
        if kind_prev is not None:
            runs.append((kind_prev, current))
        for kind, stations in runs:
            colour = {"M": "#d62728", "V": "#1f77b4"}.get(kind, "#000000")
            points = " ".join(xy(grid[i, 0]) for i in stations)
            parts.append(f'<polyline class="crease crease-{kind}" points="{points}" fill="none" '
                         f'stroke="{colour}" stroke-width="0.5"/>')
        parts.append("</g>")
    bar = 10.0
    parts.append(f'<g id="scale-bar"><line x1="2" y1="{height - 3:.4f}" x2="{2 + bar}" y2="{height - 3:.4f}" '
                 f'stroke="black" stroke-width="0.4"/>'
                 f'<text x="2" y="{height - 4.5:.4f}" font-size="3">10 mm</text></g>')
    parts.append(f'<!-- crease fold angles (degrees): min {angles.min() if angles.size else 0:.3f}, '
                 f'max {angles.max() if angles.size else 0:.3f} -->')
    parts.append("</svg>")
    Path(path).write_text("\n".join(parts) + "\n")


# --------------------------------------------------------------------------------------------------
# PNG figures
# --------------------------------------------------------------------------------------------------

def _subsample(grid, max_rows=70, max_cols=12):
    n, m = grid.shape[:2]
    rows = np.unique(np.linspace(0, n - 1, min(n, max_rows)).round().astype(int))
    cols = np.unique(np.linspace(0, m - 1, min(m, max_cols)).round().astype(int))
    return grid[np.ix_(rows, cols)]


def _draw_origami(ax, origami, elev, azim, limits):
    from matplotlib.colors import LightSource, to_rgb
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    quads, colours = [], []
    light = LightSource(azdeg=225, altdeg=45)
    for flank, colour in ((origami.left, "#4c9be8"), (origami.right, "#f5a742")):
        grid = _subsample(np.asarray(flank.vertices, dtype=float))
        q = np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]], axis=2).reshape(-1, 4, 3)
        normal = np.cross(q[:, 2] - q[:, 0], q[:, 3] - q[:, 1])
        normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
        shade = light.shade_normals(normal, fraction=0.8) if len(normal) else np.zeros(0)
        base = np.asarray(to_rgb(colour))
        quads.append(q)
        colours.append(np.clip(base[None, :] * (0.45 + 0.55 * np.abs(shade))[:, None], 0, 1))
    # one collection for both flanks, so matplotlib depth-sorts their faces together
    collection = Poly3DCollection(np.concatenate(quads), facecolors=np.concatenate(colours), edgecolors="#33333340",
                                  linewidths=0.2)
    ax.add_collection3d(collection)
    r = origami.crease.position
    ax.plot(r[:, 0], r[:, 1], r[:, 2], color="k", linewidth=1.5)
    ax.view_init(elev=elev, azim=azim)
    (x0, x1), (y0, y1), (z0, z1) = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0))
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])


def _common_limits(origamis):
    points = np.concatenate([np.asarray(f.vertices, dtype=float).reshape(-1, 3)
                             for o in origamis for f in (o.left, o.right)])
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    half = 0.5 * np.maximum(hi - lo, 1e-9) + pad
    centre = 0.5 * (lo + hi)
    return [(centre[k] - half[k], centre[k] + half[k]) for k in range(3)]


def _signs(branch):
    return (f"({branch.sigma_left:+d}, {branch.delta_left:+d}, {branch.sigma_right:+d}, {branch.delta_right:+d})")


def plot_configurations(origamis, path, title: str = "", elev: float = 25.0, azim: float = -60.0) -> None:
    """The configurations (Fig. 1b analogue) side by side, from one viewpoint with common, equal-aspect axes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    origamis = list(origamis)
    count = len(origamis)
    cols = 2 if count == 4 else count
    rows = int(math.ceil(count / cols))
    fig = plt.figure(figsize=(5.0 * cols, 4.6 * rows))
    limits = _common_limits(origamis)
    for k, origami in enumerate(origamis):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        _draw_origami(ax, origami, elev, azim, limits)
        ax.set_title(r"$(\sigma_L, \delta_L, \sigma_R, \delta_R) = $" + _signs(origami.branch), fontsize=10)
    fig.suptitle(title or "the configurations of one crease (left flank blue, right flank orange)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_degenerate(curves, symmetric, overlaid, path, elev: float = 25.0, azim: float = -60.0) -> None:
    """Fig. 3 analogue: (a) the reference strips, (b) a symmetric-mode and (c) an overlaid-mode configuration.

    ``curves`` is ((left_interface, left_outer), (right_interface, right_outer)) of PlanarCurves.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(15, 4.8))
    ax = fig.add_subplot(1, 3, 1)
    for (interface, outer), colour, name in zip(curves, ("#4c9be8", "#f5a742"), ("left", "right")):
        p = interface.point(np.linspace(0, interface.length, 200))
        q = outer.point(np.linspace(0, outer.length, 200))
        polygon = np.concatenate([p, q[::-1]])
        ax.fill(polygon[:, 0], polygon[:, 1], color=colour, alpha=0.5, label=f"{name} strip")
        ax.plot(p[:, 0], p[:, 1], color="k", linewidth=1.5)
    ax.set_aspect("equal")
    ax.set_title("(a) reference strips (interfaces in black)")
    ax.legend(loc="best", fontsize=8)
    limits = _common_limits([symmetric, overlaid])
    for k, (origami, label) in enumerate(((symmetric, "(b) symmetric mode"), (overlaid, "(c) overlaid mode"))):
        ax = fig.add_subplot(1, 3, k + 2, projection="3d")
        _draw_origami(ax, origami, elev, azim, limits)
        ax.set_title(f"{label}: " + _signs(origami.branch), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
