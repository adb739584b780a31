"""Where the shell's strips first pass through each other or themselves along a path (the deck has no contact).

The path deck prescribes the shortening and ties only the crease, so nothing keeps a strip's far parts out of
each other. At every converged increment the deformed nodes (the .frd file's displacements, five digits) are
arranged as structured grids (along the crease, across from it; an S8R element's missing centre node from its
serendipity interpolant) and tested with the exact segment-triangle test of
``symfold.geometry.intersection.flanks_intersect``: each strip against itself (triangles of neighbouring
stations left out) and, where the two strips are apart, strip A against strip B (the pairs at the shared crease
left out). In the overlaid mode the strips lie on each other (u_B = u_A to the file's digits), so crossing is
not defined between them: their largest separation is reported instead. The first increment with a crossing
and the one before it bracket the first interpenetration; the increments are ccx's own (no bisection).
"""
from __future__ import annotations

import numpy as np

from symfold.fem.mesh import OrigamiMesh
from symfold.geometry.intersection import flanks_intersect

#: strips farther apart than this fraction of the width somewhere are tested against each other
APART_FRACTION = 1e-3


def grid_positions(mesh: OrigamiMesh) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Each strip node's grid position (across index i from the crease, along index j from the fixed end), read
    from its reference polar coordinates, and the grid's size (ni, nj): the nodes of S4, the corner and mid-side
    nodes of S8R (ni = 2 NA + 1, nj = 2 NL + 1)."""
    quadratic = mesh.element_type == "S8R"
    ni = (2 if quadratic else 1) * mesh.across + 1
    nj = (2 if quadratic else 1) * mesh.along + 1
    xyz = mesh.xyz[: mesh.strip_nodes]
    r = np.hypot(xyz[:, 0], xyz[:, 1])
    phi = np.arctan2(xyz[:, 1], xyz[:, 0])
    theta = np.radians(mesh.arc_angle_deg)
    i = np.rint((mesh.radius - r) / mesh.width * (ni - 1)).astype(int)
    j = np.rint((np.pi / 2 + theta / 2 - phi) / theta * (nj - 1)).astype(int)
    return i, j, ni, nj


def strip_grids(mesh: OrigamiMesh, xyz) -> tuple[np.ndarray, np.ndarray]:
    """Strip A's and strip B's nodes ``xyz`` (2n, 3) as (along, across, 3) grids, the crease row first; an S8R
    element's centre (no node) is −¼ Σ corners + ½ Σ mid-sides, its serendipity interpolant there."""
    i, j, ni, nj = grid_positions(mesh)
    n = mesh.strip_nodes
    grids = []
    for part in (xyz[:n], xyz[n: 2 * n]):
        grid = np.full((nj, ni, 3), np.nan)
        grid[j, i] = part
        for a in range(1, ni, 2):  # S8R centres: odd i and odd j
            for b in range(1, nj, 2):
                if np.isnan(grid[b, a, 0]):
                    corners = grid[b - 1, a - 1] + grid[b - 1, a + 1] + grid[b + 1, a - 1] + grid[b + 1, a + 1]
                    sides = grid[b - 1, a] + grid[b + 1, a] + grid[b, a - 1] + grid[b, a + 1]
                    grid[b, a] = -0.25 * corners + 0.5 * sides
        grids.append(grid)
    return grids[0], grids[1]


def crossings(mesh: OrigamiMesh, xyz) -> dict:
    """The deformed strips' crossings: each strip itself, and the pair where they are apart (else None), with the
    strips' largest separation."""
    a, b = strip_grids(mesh, xyz)
    separation = float(np.max(np.linalg.norm(a - b, axis=2)))
    apart = separation > APART_FRACTION * mesh.width
    return {"strip_a_crosses_itself": flanks_intersect(a), "strip_b_crosses_itself": flanks_intersect(b),
            "strips_cross_each_other": flanks_intersect(a, b) if apart else None, "separation": separation}


def first_interpenetration(mesh: OrigamiMesh, reference_xyz, displacements, shortenings) -> dict:
    """The crossings at each increment (``displacements`` (increments, 2n, 3) of the nodes from
    ``reference_xyz``, at the chord's ``shortenings``) and the first one: the bracket of shortenings between the
    last increment without a crossing and the first with one."""
    rows, first = [], None
    for shortening, u in zip(shortenings, displacements):
        tests = crossings(mesh, np.asarray(reference_xyz) + u)
        crossed = [key for key, value in tests.items() if key != "separation" and value]
        rows.append({"shortening": float(shortening), **tests, "crossed": crossed})
        if crossed and first is None:
            first = len(rows) - 1
    out = {"increments": rows, "found": first is not None}
    if first is not None:
        before = rows[first - 1]["shortening"] if first > 0 else 0.0
        out.update({"shortening_bracket": [before, rows[first]["shortening"]], "crossed": rows[first]["crossed"],
                    "increment": first})
    return out
