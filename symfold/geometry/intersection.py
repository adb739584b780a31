"""Closest points and signed gaps between triangulated surfaces (numpy + scipy KD-trees).

Used for contact between folded strips: :func:`point_triangle_closest` is the exact closest point of a
point on a triangle (by the triangle's Voronoi regions), :func:`surface_gap` the smallest distance between
two structured grids of vertices (n, m, 3) away from pairs a caller excludes, and, where the surfaces
cross, the depth by which one passes through the other (a negative gap).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symfold.geometry.fold import grid_triangles


def grid_triangle_vertices(vertices) -> tuple:
    """The triangles of a structured (n, m, 3) grid as (k, 3, 3) coordinates, with each triangle's quad
    (station i, row j) (``symfold.geometry.fold.grid_triangles``)."""
    vertices = np.asarray(vertices, dtype=float)
    n, m, _ = vertices.shape
    indices = grid_triangles(n, m)
    return vertices.reshape(-1, 3)[indices], indices[:, 0] // m, indices[:, 0] % m


def point_triangle_closest(points, triangles) -> tuple:
    """The closest point of each triangle (k, 3, 3) to each point (k, 3), and whether it lies inside the
    triangle (not on an edge or a vertex). Vectorised over k: the point's region (a vertex, an edge, the
    face) is found from the barycentric signs, as in the textbook construction."""
    p = np.asarray(points, dtype=float)
    a, b, c = (np.asarray(triangles, dtype=float)[:, k] for k in range(3))
    ab, ac, ap = b - a, c - a, p - a

    def dot(u, v):
        return np.einsum("ij,ij->i", u, v)

    d1, d2 = dot(ab, ap), dot(ac, ap)
    bp, cp = p - b, p - c
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    closest = np.empty_like(p)
    inside = np.zeros(len(p), dtype=bool)
    done = np.zeros(len(p), dtype=bool)

    def assign(mask, value):
        mask = mask & ~done
        closest[mask] = value[mask] if np.ndim(value) == 2 else value
        done[mask] = True
        return mask

    assign((d1 <= 0) & (d2 <= 0), a)
    assign((d3 >= 0) & (d4 <= d3), b)
    assign((d6 >= 0) & (d5 <= d6), c)
    with np.errstate(divide="ignore", invalid="ignore"):
        v_ab = d1 / (d1 - d3)
        v_ac = d2 / (d2 - d6)
        w_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        denominator = 1.0 / (va + vb + vc)
    assign((vc <= 0) & (d1 >= 0) & (d3 <= 0), a + v_ab[:, None] * ab)
    assign((vb <= 0) & (d2 >= 0) & (d6 <= 0), a + v_ac[:, None] * ac)
    assign((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), b + w_bc[:, None] * (c - b))
    face = ~done
    closest[face] = (a + (vb * denominator)[:, None] * ab + (vc * denominator)[:, None] * ac)[face]
    inside[face] = True
    return closest, inside


def segment_closest(p0, p1, q0, q1, minimum_sine: float = 0.1) -> tuple:
    """The distance between the lines of segments p0p1 and q0q1 (k, 3 each) at their closest points, and
    whether those points lie strictly inside both segments (then it is the segments' distance too) with the
    segments at least ``minimum_sine`` from parallel (nearer parallel the closest points are ill defined)."""
    u = np.asarray(p1, dtype=float) - p0
    v = np.asarray(q1, dtype=float) - q0
    r = np.asarray(p0, dtype=float) - q0

    def dot(x, y):
        return np.einsum("ij,ij->i", x, y)

    a, b, c, d, e = dot(u, u), dot(u, v), dot(v, v), dot(u, r), dot(v, r)
    denominator = a * c - b * b  # |u × v|²
    skew = denominator > minimum_sine ** 2 * a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(skew, (b * e - c * d) / denominator, 0.5)
        t = np.where(skew, (a * e - b * d) / denominator, 0.5)
    distance = np.linalg.norm(r + s[:, None] * u - t[:, None] * v, axis=1)
    return distance, skew & (s > 0) & (s < 1) & (t > 0) & (t < 1)


@dataclass(frozen=True)
class Gap:
    """The closest approach of two surfaces: the distance (negative: minus the penetration depth) and where."""

    distance: float  # the smallest distance between the surfaces; minus the penetration depth where they cross
    station_a: float | None  # the arclength station of surface a at the closest pair (or the deepest point)
    station_b: float | None  # the same on surface b
    point: np.ndarray | None  # the vertex of that pair (fixed frame)
    candidate_pairs: int  # vertex-triangle pairs measured exactly


def _prepared(vertices, stations):
    triangles, station, _ = grid_triangle_vertices(vertices)
    centre = triangles.mean(axis=1)
    radius = np.linalg.norm(triangles - centre[:, None], axis=2).max(axis=1)
    normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    stations = np.asarray(stations, dtype=float)
    middle = 0.5 * (stations[station] + stations[station + 1])  # a quad spans stations i and i + 1
    return triangles, centre, radius, normal, middle, _dual_edges(triangles)


def _dual_edges(triangles):
    """Per triangle (a, b, c) the vectors q1, q2 in its plane with (p − a)·q1, (p − a)·q2 the barycentric
    coordinates of b and c of p's projection (the dual basis of ab, ac); None rows where it is degenerate."""
    e1, e2 = triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    g11, g12, g22 = (np.einsum("ij,ij->i", x, y) for x, y in ((e1, e1), (e1, e2), (e2, e2)))
    determinant = g11 * g22 - g12 * g12
    degenerate = determinant <= 1e-12 * g11 * g22
    safe = np.where(degenerate, 1.0, determinant)[:, None]
    return (g22[:, None] * e1 - g12[:, None] * e2) / safe, (g11[:, None] * e2 - g12[:, None] * e1) / safe, degenerate


#: nearest triangle centres of each vertex from which the smallest-distance pass takes its search radius
_NEAREST_CENTRES = 16
#: slack of the projection pre-test of the crossing pass (barycentric coordinates, relative height)
_PROJECTION_SLACK = 1e-9


def _candidates(tree_points, tree_centres, distance, own, middle, window):
    """Vertex-triangle index pairs with centres within ``distance``, pairs nearer than ``window`` in arclength
    left out: (vertex, triangle, centre distance)."""
    matrix = tree_points.sparse_distance_matrix(tree_centres, distance, output_type="ndarray")
    vertex, triangle, apart = matrix["i"].astype(int), matrix["j"].astype(int), matrix["v"]
    keep = np.abs(own[vertex] - middle[triangle]) >= window
    return vertex[keep], triangle[keep], apart[keep]


def _one_way(vertices, stations, other, window, reach, prune):
    """Exact closest points of the vertices of one grid on the triangles of ``other`` within ``reach``,
    pairs closer than ``window`` in arclength left out: (vertex station, triangle station, distance,
    signed distance along the triangle's normal, closest point inside the triangle, vertex index).

    ``prune`` (the smallest distance is wanted): the pairs with centres within ρ + R are measured (R the largest
    triangle's radius), ρ the smaller of ``reach`` and an upper bound of the smallest distance (the nearest
    admissible centre among each vertex's ``_NEAREST_CENTRES`` nearest, plus R): a pair farther out is at least
    its centre distance − R > ρ away, so none can be closer; and of a vertex's pairs only the triangles that can
    hold its closest point are measured. Otherwise (the crossing pass, which wants each vertex's closest
    triangle it lies over) only the pairs whose vertex projects into the triangle within ``reach`` of its plane
    are measured (a cheap pre-test with slack; the exact test decides)."""
    from scipy.spatial import cKDTree

    triangles, centre, radius, normal, middle, (dual1, dual2, degenerate) = other
    points = vertices.reshape(-1, 3)
    own = np.repeat(np.asarray(stations, dtype=float)[: vertices.shape[0]], vertices.shape[1])
    tree_points, tree_centres = cKDTree(points), cKDTree(centre)
    largest = float(radius.max())
    search = reach
    if prune:
        apart, index = tree_centres.query(points, k=min(_NEAREST_CENTRES, len(centre)))
        admissible = np.abs(own[:, None] - middle[index]) >= window
        search = min(reach, float(np.min(np.where(admissible, apart, np.inf))) + largest)
    vertex, triangle, apart = _candidates(tree_points, tree_centres, search + largest, own, middle, window)
    if prune:  # a triangle whose centre is farther than the nearest centre plus two radii holds no closest point
        nearest = np.full(points.shape[0], np.inf)
        np.minimum.at(nearest, vertex, apart)
        keep = apart <= nearest[vertex] + 2.0 * largest
    else:  # the vertex over the triangle's face (barycentric coordinates ≥ 0) within reach of its plane
        offset = points[vertex] - triangles[triangle, 0]
        u = np.einsum("ij,ij->i", offset, dual1[triangle])
        v = np.einsum("ij,ij->i", offset, dual2[triangle])
        height = np.abs(np.einsum("ij,ij->i", offset, normal[triangle]))
        slack = _PROJECTION_SLACK
        keep = degenerate[triangle] | ((u >= -slack) & (v >= -slack) & (u + v <= 1.0 + slack)
                                       & (height <= reach * (1.0 + slack) + slack * largest))
    vertex, triangle = vertex[keep], triangle[keep]
    closest, inside = point_triangle_closest(points[vertex], triangles[triangle])
    offset = points[vertex] - closest
    distance = np.linalg.norm(offset, axis=1)
    return (own[vertex], middle[triangle], distance, np.einsum("ij,ij->i", offset, normal[triangle]), inside, vertex)


def surface_gap(vertices_a, vertices_b, stations_a, stations_b, window: float, crossing: bool,
                reach: float) -> Gap:
    """The gap between two structured surfaces (n, m, 3) whose rows i sit at the arclength ``stations``,
    between points at least ``window`` apart in arclength (nearer pairs are a surface's own neighbourhood,
    or the crease two strips share). The same surface twice gives its self-gap.

    Not crossing: the smallest vertex-triangle distance both ways within ``reach`` (exact per pair; the
    edge-edge distance it does not measure differs from it by at most the sampling's sagitta); +inf when no
    pair lies within ``reach``. Crossing (``crossing`` from an exact triangle test): each vertex within
    ``reach`` whose closest point lies inside a triangle of the other surface is on one side of it (the sign
    along that triangle's normal); the side with fewer such vertices is the part that has passed through,
    and minus its largest distance is the gap (the penetration depth, 0 when no vertex has passed yet).
    """
    a = np.asarray(vertices_a, dtype=float)
    b = np.asarray(vertices_b, dtype=float)
    forward = _one_way(a, stations_a, _prepared(b, stations_b), window, reach, not crossing)
    same = vertices_a is vertices_b and stations_a is stations_b  # a self-gap: both ways are the same
    ways = (forward, forward if same else _one_way(b, stations_b, _prepared(a, stations_a), window, reach,
                                                     not crossing))
    candidates = int(sum(way[0].size for way in ways))
    best = None  # (distance, station on a, station on b, point)
    for index, (own, other, distance, signed, inside, vertex) in enumerate(ways):
        grid = a if index == 0 else b
        if not crossing:
            if distance.size:
                k = int(np.argmin(distance))
                pair = (own[k], other[k]) if index == 0 else (other[k], own[k])
                if best is None or distance[k] < best[0]:
                    best = (float(distance[k]), *pair, grid.reshape(-1, 3)[vertex[k]])
            continue
        near = inside & (distance <= reach)
        if not np.any(near):
            continue
        # each vertex once, with its closest inside triangle
        order = np.lexsort((distance[near], vertex[near]))
        picked = [x[near][order] for x in (own, other, distance, signed, vertex)]
        first = np.concatenate([[True], picked[4][1:] != picked[4][:-1]])
        own_s, other_s, d, sd, v = (x[first] for x in picked)
        positive = sd > 0
        minority = positive if np.count_nonzero(positive) < np.count_nonzero(~positive) else ~positive
        if np.any(minority):
            k = int(np.argmax(np.where(minority, d, -1.0)))
            pair = (own_s[k], other_s[k]) if index == 0 else (other_s[k], own_s[k])
            if best is None or -d[k] < best[0]:
                best = (-float(d[k]), *pair, grid.reshape(-1, 3)[v[k]])
    if best is None:
        return Gap(0.0 if crossing else float("inf"), None, None, None, candidates)
    distance, station_a, station_b, point = best
    return Gap(distance, float(station_a), float(station_b), point, candidates)


__all__ = ["Gap", "flanks_intersect", "grid_triangle_vertices", "overlapping_boxes", "point_triangle_closest",
           "segment_closest", "segment_hits_triangle", "surface_gap"]


def segment_hits_triangle(p0, p1, tri, eps=1e-12):
    """Möller–Trumbore for many segments against many triangles (broadcast); boolean array."""
    v0, v1, v2 = tri[..., 0, :], tri[..., 1, :], tri[..., 2, :]
    e1, e2 = v1 - v0, v2 - v0
    direction = p1 - p0
    h = np.cross(direction, e2)
    a = np.einsum("...k,...k->...", e1, h)
    ok = np.abs(a) > eps
    f = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    svec = p0 - v0
    u = f * np.einsum("...k,...k->...", svec, h)
    q = np.cross(svec, e1)
    v = f * np.einsum("...k,...k->...", direction, q)
    t = f * np.einsum("...k,...k->...", e2, q)
    return ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)


def overlapping_boxes(lo_a, hi_a, lo_b, hi_b, chunk: int = 1 << 21):
    """Index pairs (a, b) of overlapping axis-aligned boxes, in chunks of at most ~``chunk`` pairs.

    Sweep and prune: the b boxes sorted by their lower corner along the axis with the fewest candidate pairs;
    box a can only meet those whose lower corner lies in [lo_a − widest b box, hi_a] there, and the
    pairs of those windows are then tested axis by axis (each test on the pairs left by the one before)."""
    extent = np.maximum(hi_b - lo_b, 0.0).max(axis=0)
    best = None
    for axis in range(lo_b.shape[1]):
        order = np.argsort(lo_b[:, axis], kind="stable")
        lower = lo_b[order, axis]
        first = np.searchsorted(lower, lo_a[:, axis] - extent[axis], side="left")
        count = np.searchsorted(lower, hi_a[:, axis], side="right") - first
        if best is None or count.sum() < best[0]:
            best = (count.sum(), axis, order, first, count)
    _, axis, order, first, count = best
    columns = [tuple(np.ascontiguousarray(corner[:, k]) for corner in (lo_a, hi_a, lo_b, hi_b))
               for k in [axis] + [k for k in range(lo_b.shape[1]) if k != axis]]
    bounds = np.concatenate([[0], np.cumsum(count)])
    begin = 0
    while begin < len(count):
        end = int(np.searchsorted(bounds, bounds[begin] + chunk, side="right")) - 1
        end = min(max(end, begin + 1), len(count))
        n = count[begin:end]
        a = np.repeat(np.arange(begin, end), n)
        offset = np.arange(a.size) - np.repeat(bounds[begin:end] - bounds[begin], n)
        b = order[np.repeat(first[begin:end], n) + offset]
        for low_a, high_a, low_b, high_b in columns:
            hit = (low_a[a] <= high_b[b]) & (low_b[b] <= high_a[a])
            a, b = a[hit], b[hit]
        if a.size:
            yield a, b
        begin = end


def flanks_intersect(left, right=None, crease_band: int = 1, regression_edge=None) -> bool:
    """True if the strip ``left`` (n, m, 3) crosses ``right`` anywhere away from the shared crease, or,
    with ``right=None``, crosses itself (triangles of neighbouring stations excluded).

    Edges of each triangle are tested against the other triangles (a proper triangle-triangle
    intersection always has an edge of one triangle crossing the other). Between the two strips,
    pairs of triangles both touching the crease row (j < crease_band) at neighbouring stations are
    skipped: there the strips meet by construction.

    ``regression_edge`` = (s, cut, window), self-test only: s (n,) the stations' arclength, cut (n,)
    True where the strip is cut at its generators' crossing threshold ũ < width (eq:threshold), and
    an arclength window. Pairs of outer-row triangles at cut stations closer than ``window`` are then
    skipped. There the strip ends on its edge of regression: neighbouring generators meet, the two
    sheets only touch, and the polygonal strip reports spurious crossings (docs/bistrip.md).
    """
    same = right is None
    tl, il, jl = grid_triangle_vertices(left)
    tr_, ir, jr = (tl, il, jl) if same else grid_triangle_vertices(right)
    at_edge = None
    if same and regression_edge is not None:
        stations, cut, window = regression_edge
        stations, cut = np.asarray(stations, dtype=float), np.asarray(cut, dtype=bool)
        # a quad (i, j) spans stations i, i+1; it touches the cut edge if it is in the outer row there
        at_edge = (jl == left.shape[1] - 2) & (cut[il] | cut[il + 1])
    lo_l, hi_l = tl.min(axis=1), tl.max(axis=1)
    lo_r, hi_r = tr_.min(axis=1), tr_.max(axis=1)
    for a, b in overlapping_boxes(lo_l, hi_l, lo_r, hi_r):
        neighbours = np.abs(il[a] - ir[b]) <= 1
        if same:
            excluded = neighbours
            if at_edge is not None:
                close = np.abs(stations[il[a]] - stations[ir[b]]) < window
                excluded = excluded | (at_edge[a] & at_edge[b] & close)
        else:
            excluded = (jl[a] < crease_band) & (jr[b] < crease_band) & neighbours
        keep = ~excluded
        if not np.any(keep):
            continue
        A, B = tl[a[keep]], tr_[b[keep]]
        for k in range(3):
            if np.any(segment_hits_triangle(A[:, k], A[:, (k + 1) % 3], B)):
                return True
            if np.any(segment_hits_triangle(B[:, k], B[:, (k + 1) % 3], A)):
                return True
    return False
