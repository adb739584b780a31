"""The two strips of a solved bistrip as narrow developable surfaces, and whether they intersect."""
from __future__ import annotations

import numpy as np

from symfold.bistrip.model import CURVATURE_DERIVATIVE
from symfold.errors import GeometryError
from symfold.geometry import fold as fold_module
from symfold.geometry.crease import Crease
from symfold.geometry.curves import Arc
from symfold.geometry.intersection import flanks_intersect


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


def surfaces_intersect(left, right, left_edge=None, right_edge=None) -> dict:
    """Whether the folded origami (both strips) intersects itself: each pair and each strip alone.
    ``left_edge``, ``right_edge``: each strip's ``regression_edge`` for :func:`flanks_intersect`."""
    return {"strips_cross_each_other": flanks_intersect(left, right),
            "left_strip_crosses_itself": flanks_intersect(left, regression_edge=left_edge),
            "right_strip_crosses_itself": flanks_intersect(right, regression_edge=right_edge)}

