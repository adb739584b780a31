"""The two strips of a solved bistrip as narrow developable surfaces, and whether they intersect."""
from __future__ import annotations

import numpy as np

from symfold.bistrip.model import CURVATURE_DERIVATIVE
from symfold.errors import GeometryError


# --------------------------------------------------------------------------------------------
# shape features: S-shape (inflection of the projected crease)
# --------------------------------------------------------------------------------------------
def projected_inflections(points, minimum_turning: float = 0.1) -> int:
    """Inflections of the crease projected on its best-fit plane (an S-shape has exactly one).

    The projection's tangent angle θ is split into lobes of one turning direction; lobes turning by
    less than ``minimum_turning`` (rad) are ignored (wiggles at the free ends, round-off), and the
    inflections are the sign changes between the remaining lobes.
    """
    points = np.asarray(points, dtype=float)
    centred = points - points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    xy = centred @ vt[:2].T
    step = np.diff(xy, axis=0)
    theta = np.unwrap(np.arctan2(step[:, 1], step[:, 0]))
    turning = np.diff(theta)
    if turning.size == 0:
        return 0
    signs = np.sign(turning)
    lobes, start = [], 0
    for i in range(1, turning.size + 1):
        if i == turning.size or signs[i] != signs[start]:
            lobes.append(float(np.sum(turning[start:i])))
            start = i
    kept = [np.sign(v) for v in lobes if abs(v) >= minimum_turning]
    return int(np.count_nonzero(np.diff(kept) != 0)) if len(kept) > 1 else 0


# --------------------------------------------------------------------------------------------
# strips and their intersection
# --------------------------------------------------------------------------------------------
def build_and_test_strips(curve, X, alpha, parameters):
    """The two strips as narrow developable surfaces (symfold.geometry.fold.fold_flank); do they intersect?"""
    from symfold.geometry import fold as fold_module
    from symfold.geometry.crease import Crease
    from symfold.geometry.curves import Arc

    crease = Crease.from_frenet(curve, X[CURVATURE_DERIVATIVE])
    frame = np.stack([curve.normal, curve.binormal, curve.tangent], axis=1)  # rows D1, D2, D3
    flanks = []
    chosen = []
    for index, side in enumerate(("left", "right")):
        interface = Arc(curvature=parameters.geodesic_curvatures[index], length=parameters.length)
        # the strip's surface normal d_i2 = −sin αi D1 + cos αi D2 (eq:framerela)
        d2 = (-np.sin(alpha[index])[:, None] * frame[:, 0] + np.cos(alpha[index])[:, None] * frame[:, 1])
        best = None
        for sigma in (1, -1):
            delta = -sigma if side == "left" else sigma
            try:
                flank = fold_module.fold_flank(crease, interface, None, side, sigma, delta,
                                               points_per_generator=6, generator_length=parameters.strip_width)
            except GeometryError:
                continue
            off_plane = float(np.max(np.abs(np.einsum("ij,ij->i", flank.generator, d2))))
            if best is None or off_plane < best[0]:
                best = (off_plane, flank, sigma, delta)
        if best is None:
            raise GeometryError(f"no admissible {side} strip for the solved crease", field="strip")
        flanks.append(best[1])
        chosen.append({"side": side, "sigma": best[2], "delta": best[3],
                       "generator_off_tangent_plane": best[0]})
    # where a strip is cut at its generators' crossing threshold it ends on its edge of regression;
    # contacts there within one strip width of arclength are the two sheets touching, not crossing
    edges = [(flank.s, flank.length_used < parameters.strip_width * (1.0 - 1e-9), parameters.strip_width)
             for flank in flanks]
    for entry, (_, cut, _) in zip(chosen, edges):
        entry["stations_cut_at_crossing_threshold"] = int(np.count_nonzero(cut))
    tests = surfaces_intersect(flanks[0].vertices, flanks[1].vertices, *edges)
    return any(tests.values()), (flanks[0].vertices, flanks[1].vertices), {"strips": chosen, "intersection": tests}


def _triangles(vertices):
    """Triangles of a structured (n, m, 3) grid (``symfold.geometry.fold.grid_triangles``) as vertex
    coordinates, with the (i, j) index of each triangle's quad."""
    from symfold.geometry.fold import grid_triangles

    n, m, _ = vertices.shape
    indices = grid_triangles(n, m)
    return vertices.reshape(-1, 3)[indices], indices[:, 0] // m, indices[:, 0] % m


def _segment_hits_triangle(p0, p1, tri, eps=1e-12):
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


def _overlapping_boxes(lo_a, hi_a, lo_b, hi_b, chunk: int = 1 << 21):
    """Index pairs (a, b) of overlapping axis-aligned boxes, in chunks of at most ~``chunk`` pairs.

    Sweep and prune: the b boxes sorted by their lower corner along the axis that separates them best;
    box a can only meet those whose lower corner lies in [lo_a − widest b box, hi_a] there, and the
    pairs of those windows are then tested on all three axes."""
    extent = np.maximum(hi_b - lo_b, 0.0).max(axis=0)
    spread = np.ptp(np.concatenate([lo_a, lo_b]), axis=0)
    axis = int(np.argmax(spread / np.maximum(extent, 1e-300)))
    order = np.argsort(lo_b[:, axis], kind="stable")
    lower = lo_b[order, axis]
    first = np.searchsorted(lower, lo_a[:, axis] - extent[axis], side="left")
    count = np.searchsorted(lower, hi_a[:, axis], side="right") - first
    bounds = np.concatenate([[0], np.cumsum(count)])
    begin = 0
    while begin < len(count):
        end = int(np.searchsorted(bounds, bounds[begin] + chunk, side="right")) - 1
        end = min(max(end, begin + 1), len(count))
        n = count[begin:end]
        a = np.repeat(np.arange(begin, end), n)
        offset = np.arange(a.size) - np.repeat(bounds[begin:end] - bounds[begin], n)
        b = order[np.repeat(first[begin:end], n) + offset]
        hit = np.all((lo_a[a] <= hi_b[b]) & (lo_b[b] <= hi_a[a]), axis=1)
        if np.any(hit):
            yield a[hit], b[hit]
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
    tl, il, jl = _triangles(left)
    tr_, ir, jr = (tl, il, jl) if same else _triangles(right)
    at_edge = None
    if same and regression_edge is not None:
        stations, cut, window = regression_edge
        stations, cut = np.asarray(stations, dtype=float), np.asarray(cut, dtype=bool)
        # a quad (i, j) spans stations i, i+1; it touches the cut edge if it is in the outer row there
        at_edge = (jl == left.shape[1] - 2) & (cut[il] | cut[il + 1])
    lo_l, hi_l = tl.min(axis=1), tl.max(axis=1)
    lo_r, hi_r = tr_.min(axis=1), tr_.max(axis=1)
    for a, b in _overlapping_boxes(lo_l, hi_l, lo_r, hi_r):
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
            if np.any(_segment_hits_triangle(A[:, k], A[:, (k + 1) % 3], B)):
                return True
            if np.any(_segment_hits_triangle(B[:, k], B[:, (k + 1) % 3], A)):
                return True
    return False


def surfaces_intersect(left, right, left_edge=None, right_edge=None) -> dict:
    """Whether the folded origami (both strips) intersects itself: each pair and each strip alone.
    ``left_edge``, ``right_edge``: each strip's ``regression_edge`` for :func:`flanks_intersect`."""
    return {"strips_cross_each_other": flanks_intersect(left, right),
            "left_strip_crosses_itself": flanks_intersect(left, regression_edge=left_edge),
            "right_strip_crosses_itself": flanks_intersect(right, regression_edge=right_edge)}

