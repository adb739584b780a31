"""Shell meshes: the degenerate origami's two coincident strips (Sec. 2.4, Fig. 5a) and a flat rectangle.

The crease is the circular reference arc of radius R = 1/κg and arc angle θ, centred on the y axis
(apex at (0, R)), so its chord lies along x between the ends (∓R sin(θ/2), R cos(θ/2)). Each strip is
the annular sector of width ω on the concave side of the arc (radii R − ω to R): the left strip of a
left-turning interface and the right strip of its mirror image both lie towards the centre, so the
flat-folded origami is two coincident sectors. Strip A holds nodes 1..n, strip B nodes n+1..2n in
the same order (node k + n of B sits on node k of A); the crease nodes (r = R) are doubled.

Elements: S4 (four nodes) or S8R (eight nodes, corners then mid-sides), counter-clockwise seen
from +z so every shell normal is +z (opposite normals would make CalculiX build knots).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from symfold.errors import SpecError

#: the most shell elements per strip (or plate) a run may mesh: measured (CPU time of one core, wall about 5x on
#: the shared 2-core machine) `fem buckle --no-compare` with its half-mesh check at 4 x 64, 8 x 128, 16 x 256
#: elements 1.9, 7.8, 39 s (0.07, 0.27, 1.2 GB), growing as elements^1.15: 6000 is about a minute (docs/fem.md)
MAX_ELEMENTS = 6000


def check_element_count(first: int, second: int) -> None:
    """A mesh of first x second elements (per strip, or the plate) within MAX_ELEMENTS, refused naming --mesh."""
    if first * second > MAX_ELEMENTS:
        raise SpecError("mesh", f"at most {MAX_ELEMENTS} elements per strip or plate (about a minute of one core for a "
                                f"buckling run; 16 x 256 took 39 s), got {first},{second} = {first * second}")

ELEMENT_TYPES = ("S4", "S8R")


@dataclass(frozen=True)
class StripGrid:
    """One strip's nodes and elements on a structured (across, along) grid, 0-based node indices."""

    xyz: np.ndarray  # (n, 3)
    elements: np.ndarray  # (m, 4) or (m, 8), 0-based indices into xyz
    crease: np.ndarray  # node indices on the crease r = R, from the first end to the second
    across: int
    along: int
    element_type: str


@dataclass(frozen=True)
class OrigamiMesh:
    """Two coincident strips joined at the crease; node ids are 1-based as in the deck."""

    radius: float
    arc_angle_deg: float
    width: float
    element_type: str
    across: int
    along: int
    xyz: np.ndarray  # (2n, 3): strip A then strip B
    elements_a: np.ndarray  # (m, k) 1-based node ids
    elements_b: np.ndarray
    crease_a: np.ndarray  # 1-based node ids of strip A's crease, first end to second end
    crease_b: np.ndarray
    strip_nodes: int  # n, nodes per strip
    extra: dict = field(default_factory=dict)

    @property
    def fixed_end(self) -> int:
        """Strip A's crease node at x = −R sin(θ/2): all translations fixed."""
        return int(self.crease_a[0])

    @property
    def sliding_end(self) -> int:
        """Strip A's crease node at x = +R sin(θ/2): slides along the chord (x)."""
        return int(self.crease_a[-1])

    @property
    def apex(self) -> int:
        """Strip A's crease node at the middle of the arc (on the y axis)."""
        return int(self.crease_a[len(self.crease_a) // 2])

    @property
    def chord(self) -> float:
        return 2.0 * self.radius * math.sin(math.radians(self.arc_angle_deg) / 2.0)

    def strip_a_ids(self) -> np.ndarray:
        return np.arange(1, self.strip_nodes + 1)

    def strip_b_ids(self) -> np.ndarray:
        return np.arange(self.strip_nodes + 1, 2 * self.strip_nodes + 1)


def _grid_points(across: int, along: int, quadratic: bool):
    """(i, j) grid positions of the nodes, across-index first, skipping quadratic centre nodes."""
    ni = 2 * across + 1 if quadratic else across + 1
    nj = 2 * along + 1 if quadratic else along + 1
    index = -np.ones((ni, nj), dtype=int)
    count = 0
    for j in range(nj):
        for i in range(ni):
            if quadratic and i % 2 == 1 and j % 2 == 1:
                continue
            index[i, j] = count
            count += 1
    return index, ni, nj


def _connectivity(index, across: int, along: int, quadratic: bool) -> np.ndarray:
    """Counter-clockwise (normal +z) element connectivity on the (i, j) grid."""
    rows = []
    for j in range(along):
        for i in range(across):
            if not quadratic:
                rows.append([index[i, j], index[i + 1, j], index[i + 1, j + 1], index[i, j + 1]])
                continue
            a, b = 2 * i, 2 * j
            rows.append([index[a, b], index[a + 2, b], index[a + 2, b + 2], index[a, b + 2],
                         index[a + 1, b], index[a + 2, b + 1], index[a + 1, b + 2], index[a, b + 1]])
    return np.asarray(rows, dtype=int)


def annular_strip(radius: float, arc_angle_deg: float, width: float, across: int, along: int,
                  element_type: str = "S4") -> StripGrid:
    """The annular sector R − ω ≤ r ≤ R, |φ − π/2| ≤ θ/2, meshed across × along.

    Index i runs inwards from the crease (i = 0 is r = R) and j along the arc from φ = π/2 + θ/2
    (x < 0) to φ = π/2 − θ/2, which makes (i, j) → (x, y) orientation-preserving for normal +z.
    """
    quadratic = element_type == "S8R"
    index, ni, nj = _grid_points(across, along, quadratic)
    theta = math.radians(arc_angle_deg)
    xyz = np.zeros((int(index.max()) + 1, 3))
    for j in range(nj):
        phi = math.pi / 2 + theta / 2 - theta * j / (nj - 1)
        for i in range(ni):
            k = index[i, j]
            if k < 0:
                continue
            r = radius - width * i / (ni - 1)
            xyz[k] = (r * math.cos(phi), r * math.sin(phi), 0.0)
    crease = np.array([index[0, j] for j in range(nj)], dtype=int)
    return StripGrid(xyz=xyz, elements=_connectivity(index, across, along, quadratic), crease=crease,
                     across=across, along=along, element_type=element_type)


def origami_mesh(radius: float, arc_angle_deg: float, width: float, across: int, along: int,
                 element_type: str = "S4") -> OrigamiMesh:
    """The degenerate origami: strip A and its coincident copy B, crease nodes doubled."""
    grid = annular_strip(radius, arc_angle_deg, width, across, along, element_type)
    n = grid.xyz.shape[0]
    return OrigamiMesh(radius=radius, arc_angle_deg=arc_angle_deg, width=width, element_type=element_type,
                       across=across, along=along, xyz=np.vstack([grid.xyz, grid.xyz]),
                       elements_a=grid.elements + 1, elements_b=grid.elements + 1 + n,
                       crease_a=grid.crease + 1, crease_b=grid.crease + 1 + n, strip_nodes=n)


@dataclass(frozen=True)
class RectangleMesh:
    """A flat a × b plate on [0, a] × [0, b], S4 or S8R; edges as 1-based node ids."""

    length: float
    width: float
    xyz: np.ndarray
    elements: np.ndarray  # 1-based
    edges: dict  # "x0", "x1", "y0", "y1" -> node ids in order along the edge


def rectangle_mesh(length: float, width: float, nx: int, ny: int, element_type: str = "S4") -> RectangleMesh:
    """A structured mesh of the rectangle, counter-clockwise elements (normal +z)."""
    quadratic = element_type == "S8R"
    index, ni, nj = _grid_points(nx, ny, quadratic)
    xyz = np.zeros((int(index.max()) + 1, 3))
    for j in range(nj):
        for i in range(ni):
            if index[i, j] >= 0:
                xyz[index[i, j]] = (length * i / (ni - 1), width * j / (nj - 1), 0.0)
    elements = _connectivity(index, nx, ny, quadratic) + 1

    def edge(values):
        return np.array([v + 1 for v in values if v >= 0], dtype=int)

    edges = {"x0": edge(index[0, :]), "x1": edge(index[-1, :]), "y0": edge(index[:, 0]), "y1": edge(index[:, -1])}
    return RectangleMesh(length=length, width=width, xyz=xyz, elements=elements, edges=edges)


def edge_load_weights(count: int, element_type: str) -> np.ndarray:
    """Consistent nodal weights of a uniform line load along an edge of ``count`` nodes (sum 1)."""
    if element_type == "S8R":
        segments = (count - 1) // 2
        w = np.zeros(count)
        for e in range(segments):
            w[2 * e:2 * e + 3] += np.array([1.0, 4.0, 1.0]) / 6.0
        return w / segments
    w = np.ones(count)
    w[0] = w[-1] = 0.5
    return w / (count - 1)
