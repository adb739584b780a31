"""Contact as a constraint with gaps that slide: a strip's boundary against a strip's ruled surface.

The gap rows of ``symfold.bistrip.contact_nlp`` are planes of triangles found before a step, so a contact that
slides within the step leaves its pair set. Here each contact candidate carries the surface coordinates of its
closest point as NLP variables, and its gap stays valid while the contact slides over the step:

    point:  x = r_a(s_k) + v_k g_a(s_k), a vertex of strip a's outer edge (v = w) or end ruling, against
            X(ξ, v) = r_b(ξ) + v g_b(ξ) on one mesh interval of strip b (ξ its local coordinate):
            (x − X)·X_ξ = 0,  (x − X)·X_v = 0,  o (x − X)·N ≥ c,  N = X_ξ × X_v / |X_ξ × X_v|;
    edge:   the outer edges E_a(ξ1) = r_a + w g_a and E_b(ξ2) of two intervals (edges crossing like an X,
            where no point of either lies over the other surface):
            (E_a − E_b)·E_a′ = 0,  (E_a − E_b)·E_b′ = 0,  o (E_a − E_b)·M ≥ c,  M = E_a′ × E_b′ / |E_a′ × E_b′|.

The two equalities make (ξ, v) the foot of the normal from x (the closest point, where it lies inside), so the
gap is the signed distance along the surface normal. r, the frame and κ at ξ are the interval's collocation
interpolant (degree d through its start and its d collocation points), κ′ and τ the Lagrange interpolant of
its d collocation controls, and g = l1 t + l2 n + l3 b the strip's generator from the derived flank geometry
(``contact_nlp.ruled_generator``, eq:l1l2l3left): the ruled surface X = r + v g is pure geometry of the state.
ξ is bounded to XI_MARGIN past its interval (the interpolant's extension) and v to a strip width past the
strip: a contact that slides farther is moved to the neighbouring interval at the next step. o is the side at
the step's admissible start, c the clearance. The candidates: the boundary vertices within ``activation`` of
a strip's surface at least ``window`` away along the crease, whose foot lies on the strip (within V_MARGIN
widths), and the crossing outer edges within ``activation``, found at the step's start and at the secant's
predicted state, then at each solution (added until none is new). Interior points of a strip are not
candidates: the contact of the degenerate pair is a strip's two ends, boundary against surface.

Where the two ends of one strip meet corner to corner (the degenerate pair: the ring closes, each strip's
corner at s = 0 on its corner at s = L), every such gap has its foot on the strips' boundaries (measured: all
active edge pairs at their parameters' bounds), and IPOPT stalled within 0.012 ℓ0 of first contact. There
each strip's two corner patches (the vertices within CORNER_WIDTHS strip widths of either end) are kept on
either side of a plane m·x = c whose unit normal and offset are NLP unknowns,

    m·p − c ≥ c/2 for the vertices p of one patch,   c − m·q ≥ c/2 for those of the other,   |m|² = 1,

started at the step's start from the plane farthest from both patches (or the previous step's plane). Two
nearly flat patches that do not cross have such a plane (a sufficient condition, not a necessary one: curved
patches may be held apart by up to their sag from the plane). Point and edge candidates that such a plane
covers (one strip's two end ranges) are left out. The contact force is the sum of all rows' multipliers.

Past first contact the pushed ends turn their rulings until neighbouring rulings meet inside the width (ũ < w,
eq:threshold): the full-width developable strip would have its edge of regression inside the material, and on
fine meshes the strip then folds over itself. Each step between neighbouring stations whose outer edge advances
by less than RULING_ACTIVATION of the crease step (at the step's start, the predicted state or a solution) gets
the row (E_k+1 − E_k)·c / |c|² ≥ 0 (E the outer edge, c the crease step): its two rulings do not meet inside the
width. That row is a secant estimate only: where it sits at its bound the rulings may still meet inside the width
(on 24 intervals at d = 4.19, ũ = 0.815 w at s = 0.644, and the strip folded there); it is now off
(RULING_ACTIVATION = 0). Instead each station and each midpoint between two whose crossing threshold (eq:threshold,
from the derived station geometry with κ″, τ′ the derivatives of the controls' interpolant) is below
THRESHOLD_ACTIVATION widths gets the row J = sin β − w (κg + β′) ≥ 0, the area element at the outer edge (ũ ≥ w
where the generators meet on the strip's side). The rows' multipliers are reported per point
(``threshold_multipliers``; ``ruling_multipliers`` for the secant rows where they are on), not counted in the
contact force, and each point reports its smallest ũ / w over the stations and midpoints (``crossing_threshold``).

Each interval's controls κ′, τ are the interpolant of its own collocation values, so they and the generator g jump
at a mesh node while r and t do not: where the ruling that starts an interval turns back behind the one that ends
the last, the two intervals' ruled surfaces overlap and the strip folds at the node whatever ũ is inside the
intervals (the 24-interval stop at d = 4.4045). Each node whose outer-edge advance w (g_k(0) − g_k−1(1))·t is below
SEAM_ACTIVATION widths gets that advance as a row ≥ 0 (``seam_multipliers``; the smallest advance ``seam_advance``).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from symfold.bistrip.contact_nlp import (
    IPOPT_OPTIONS,
    MAX_PAIR_UPDATES,
    POINTS_PER_RULING,
    ContactModel,
    ContactPoint,
    contact_grids,
    model_width,
    ruled_generator,
)
from symfold.bistrip.stability import NY
from symfold.errors import SolverError
from symfold.generated import geometry as generated_geometry
from symfold.geometry.fold import grid_triangles
from symfold.geometry.intersection import (
    flanks_intersect,
    grid_triangle_vertices,
    overlapping_boxes,
    point_triangle_closest,
    segment_hits_triangle,
    surface_gap,
)

#: a closest point's local coordinate ξ may leave its interval by this much (the interpolant's extension)
XI_MARGIN = 0.25
#: a point candidate's foot must lie within this many strip widths of the strip (v in [−m w, (1 + m) w])
V_MARGIN_WIDTHS = 0.0
#: a corner patch: the vertices within this many strip widths of a strip's end along the crease and at least
#: CORNER_ACROSS of the width from the crease (where the degenerate pair's ends meet). With 0.3 the 12-interval
#: path stopped at d = 4.2278 (0.841 ℓ0) where a vertex 0.25 from the end, just inside the patches' reach, went
#: through the other end (the contact spreading past the plane's hold); 0.6 reaches 0.9 ℓ0, with the accepted
#: states' smallest vertex-triangle distance up to 0.0099 (0.8 % of the width) where the ends press on each other
#: (the plane's sag over the longer patches, or the vertex sampling of an edge-on-edge contact: not separated)
CORNER_WIDTHS = 0.6
CORNER_ACROSS = 0.0
#: rows keeping a step's outer edge advancing along the crease (the sampled estimate of ũ ≥ w), for the steps whose
#: outer edge advances by less than this fraction of the crease step at the step's start or its predicted state
#: (0: none). Off: the threshold rows below hold ũ ≥ w itself; with both (0.5) the 24-interval path stopped at
#: d = 3.7914 (IPOPT's iteration limit), with the threshold rows alone it passes d = 4.19
RULING_ACTIVATION = 0.0
#: rows J = sin β − w (κg + β′) ≥ 0 (the rulings do not meet inside the width, eq:threshold, at the NLP's stations and
#: the midpoints between them) where ũ < this many widths at the step's start, its predicted state or a solution
#: (0: none). Without them the 24-interval path stopped at d = 4.1917, folding at s = 0.644 where the ruling row of
#: that step sat at its bound (the outer edge not advancing) while ũ = 0.815 w there
THRESHOLD_ACTIVATION = 1.2
#: rows w (g_k(0) − g_k−1(1))·t ≥ 0 at each mesh node between two intervals (the ruling that starts the next interval
#: does not turn back against the crease behind the one that ends the last: the two intervals' ruled surfaces do not
#: overlap at the node) where that advance is below this many widths at the step's start, its predicted state or a
#: solution (None: none). The controls κ′, τ are the Lagrange interpolants of each interval's own collocation controls,
#: so they and the rulings jump at a node; without these rows the 24-interval path stopped at d = 4.4045, its strip
#: folding at the node s = 0.644 where the rulings jumped 0.62° backward (an advance of −0.0133 = −0.011 w) while
#: ũ ≥ 1.0025 w inside each interval. Away from the contact the advances are within ±4e-5 w (the discretisation's
#: jumps), so rows start at nearly every node: rows begun only below −1e-4 w left that step's start 0.01 w behind at
#: two nodes, and IPOPT stopped on its iteration limit where rows at every node below 0.01 w let it pass
SEAM_ACTIVATION = 0.01
#: Newton iterations of the numeric projection (converges in 3-6 from a triangle's closest point)
PROJECTION_ITERATIONS = 40


def _lagrange(tau, xi):
    """The Lagrange basis on the points ``tau`` at the (symbolic) ``xi``."""
    return [_product([(xi - tau[m]) / (tau[j] - tau[m]) for m in range(len(tau)) if m != j])
            for j in range(len(tau))]


def _product(factors):
    value = 1.0
    for factor in factors:
        value = value * factor
    return value


def _lagrange_derivative(tau, xi: float) -> list:
    """d/dξ of the Lagrange basis on the points ``tau`` at the number ``xi``."""
    out = []
    for j in range(len(tau)):
        others = [m for m in range(len(tau)) if m != j]
        out.append(sum(_product([(xi - tau[n]) / (tau[j] - tau[n]) for n in others if n != m]) / (tau[j] - tau[m])
                       for m in others))
    return out


def _interval_columns(model: ContactModel, interval: int) -> tuple:
    """(states, controls) of mesh interval ``interval``: the NY-columns at its start and its collocation points, and
    the 2-columns (κ′, τ) at its collocation points, as slices of the unknowns."""
    nlp, w = model.nlp, model.w
    n_nodes, n_colloc = nlp.n_nodes, nlp.n_colloc
    degree = len(nlp.mesh.tau) - 1
    columns = [w[interval * NY:(interval + 1) * NY]]
    base = NY * n_nodes
    columns += [w[base + (interval * degree + m) * NY: base + (interval * degree + m + 1) * NY] for m in range(degree)]
    controls = NY * (n_nodes + n_colloc)
    control_columns = [w[controls + 2 * (interval * degree + m): controls + 2 * (interval * degree + m + 1)]
                       for m in range(degree)]
    return columns, control_columns


def _interval_state(model: ContactModel, interval: int, xi):
    """(Y(ξ), U(ξ)): the collocation interpolant of the states and the Lagrange interpolant of the controls on
    mesh interval ``interval`` at its local coordinate ξ."""
    tau = np.asarray(model.nlp.mesh.tau, dtype=float)
    columns, control_columns = _interval_columns(model, interval)
    Y = sum((weight * column for weight, column in zip(_lagrange(tau, xi), columns)), ca.SX.zeros(NY, 1))
    U = sum((weight * column for weight, column in zip(_lagrange(tau[1:], xi), control_columns)), ca.SX.zeros(2, 1))
    return Y, U


def _surface(model: ContactModel, side: int, interval: int, xi):
    """(r(ξ), g(ξ)) of strip ``side`` on mesh interval ``interval``."""
    Y, U = _interval_state(model, interval, xi)
    sigma, delta = model.sides[side]
    r, _, g = ruled_generator(Y, U, model.parameters.geodesic_curvatures[side], sigma, delta)
    return r, g


#: an edge's descriptor: a mesh interval (≥ 0) of the outer edge, or one of the two end rulings
START_RULING, END_RULING = -1, -2


def _curve(model: ContactModel, side: int, descriptor: int, parameter):
    """A boundary curve of strip ``side`` and its derivative in its parameter: the outer edge r + w g on a mesh
    interval (parameter ξ), or an end ruling r + u w g (parameter u in [0, 1])."""
    width = model.parameters.strip_width
    if descriptor >= 0:
        r, g = _surface(model, side, descriptor, parameter)
        edge = r + width * g
        return edge, ca.jacobian(edge, parameter)
    last = model.nlp.n_nodes - 2
    r, g = _surface(model, side, 0 if descriptor == START_RULING else last, 0.0 if descriptor == START_RULING else 1.0)
    return r + parameter * width * g, width * g


def _rows(model: ContactModel, key, z):
    """The two closest-point equalities and the unoriented gap of candidate ``key`` with surface coordinates z."""
    kind, a, first, b, second = key
    if kind == "point":
        xi, v = z[0], z[1]
        r, g = _surface(model, b, second, xi)
        surface = r + v * g
        along = ca.jacobian(surface, xi)
        point = model.vertices[a][:, first]
        normal = ca.cross(along, g)
        offset = point - surface
        return ca.vertcat(ca.dot(offset, along), ca.dot(offset, g)), ca.dot(offset, normal) / ca.norm_2(normal)
    edge_a, along_a = _curve(model, a, first, z[0])
    edge_b, along_b = _curve(model, b, second, z[1])
    normal = ca.cross(along_a, along_b)
    offset = edge_a - edge_b
    return (ca.vertcat(ca.dot(offset, along_a), ca.dot(offset, along_b)),
            ca.dot(offset, normal) / ca.norm_2(normal))


def _projection(model: ContactModel, key) -> ca.Function:
    """(w, z) -> (the equalities, their Jacobian in z, the gap), built once per candidate."""
    cached = model.cache.get(("projection", key))
    if cached is None:
        z = ca.SX.sym("z", 2)
        equalities, gap = _rows(model, key, z)
        cached = ca.Function("contact_projection", [model.w, z], [equalities, ca.jacobian(equalities, z), gap])
        model.cache[("projection", key)] = cached
    return cached


def _intervals(model: ContactModel):
    nodes = np.asarray(model.nlp.mesh.nodes, dtype=float) * model.parameters.length
    return nodes[:-1], np.diff(nodes)


def _local(model, station):
    """(interval, ξ) of a crease station."""
    starts, lengths = _intervals(model)
    interval = int(np.clip(np.searchsorted(starts, station, side="right") - 1, 0, starts.size - 1))
    return interval, (station - starts[interval]) / lengths[interval]


def _station(model, descriptor: int, value: float) -> float:
    """The crease station of an interval's ξ (descriptor ≥ 0) or of an end ruling."""
    if descriptor == START_RULING:
        return 0.0
    if descriptor == END_RULING:
        return float(model.parameters.length)
    starts, lengths = _intervals(model)
    return float(starts[descriptor] + value * lengths[descriptor])


def _project(model: ContactModel, w, kind, a, first, b, guess, rulings=(None, None)):
    """Newton on the closest-point equalities from a first guess, moving an interval's coordinate to the
    neighbouring interval when ξ leaves its own: (key, z, gap) or None (no foot of the normal nearby). ``guess``:
    (station, v) of a point's foot; for an edge, each curve's station (outer edge) or u (an end ruling, whose
    descriptor ``rulings`` gives)."""
    starts, lengths = _intervals(model)
    if kind == "point":
        descriptor, xi = _local(model, guess[0])
        z, descriptors, movable = np.array([xi, guess[1]], dtype=float), [first, descriptor], (False, True)
    else:
        descriptors, z = [], []
        for value, ruling in zip(guess, rulings):
            descriptor, local = (ruling, value) if ruling is not None else _local(model, value)
            descriptors.append(descriptor)
            z.append(local)
        z, movable = np.array(z, dtype=float), tuple(d >= 0 for d in descriptors)
    slots = (0,) if kind == "point" else (0, 1)
    for _ in range(3):
        key = (kind, a, descriptors[0], b, descriptors[1])
        function = _projection(model, key)
        for _ in range(PROJECTION_ITERATIONS):
            equalities, jacobian, gap = (np.asarray(x, dtype=float) for x in function(w, z))
            try:
                step = np.linalg.solve(jacobian, equalities.ravel())
            except np.linalg.LinAlgError:
                return None
            z = z - step
            if not np.all(np.abs(z) < 10.0) or np.max(np.abs(step)) < 1e-13:
                break
        if not np.all(np.abs(z) < 10.0):
            return None
        moved = False
        for slot in slots:  # ξ of the foot (point) or each edge's parameter
            which = 1 if kind == "point" else slot
            if -XI_MARGIN <= z[slot] <= 1.0 + XI_MARGIN:
                continue
            if not movable[which]:
                return None
            interval = descriptors[which]
            new, z[slot] = _local(model, starts[interval] + z[slot] * lengths[interval])
            if new == interval:
                return None
            descriptors[which], moved = new, True
        if not moved:
            equalities, _, gap = (np.asarray(x, dtype=float) for x in function(w, z))
            if np.max(np.abs(equalities)) > 1e-9:
                return None
            return key, z, float(gap.item())
    return None


def _stations(model, key, z) -> tuple:
    """The crease stations of a candidate's two contact points (its own, the foot's)."""
    kind, _, first, _, second = key
    if kind == "point":
        return float(model.stations[first // POINTS_PER_RULING]), _station(model, second, z[0])
    return _station(model, first, z[0]), _station(model, second, z[1])


def _on_strip(model, key, z, window) -> bool:
    """Whether a candidate's contact is a real one: the two points at least ``window`` apart along the crease,
    a point's foot on the strip (within V_MARGIN widths across, and between the end rulings)."""
    own, foot = _stations(model, key, z)
    if abs(own - foot) < window:
        return False
    if key[1] == key[3] and {_in_corner(model, own), _in_corner(model, foot)} == {0, 1}:
        return False  # the corner pair's separating plane holds it
    if key[0] == "edge":
        return True
    width, length = model.parameters.strip_width, model.parameters.length
    margin = V_MARGIN_WIDTHS * width
    return -margin <= z[1] <= width + margin and -margin <= foot <= length + margin


def _boundary(model: ContactModel) -> np.ndarray:
    """The vertex indices of a strip's boundary off the crease: the outer edge and the two end rulings."""
    m, n = POINTS_PER_RULING, model.stations.size
    outer = np.arange(n) * m + m - 1
    ends = np.concatenate([np.arange(1, m - 1), (n - 1) * m + np.arange(1, m - 1)])
    return np.unique(np.concatenate([outer, ends]))


def find_candidates(model: ContactModel, w, window: float, activation: float) -> dict:
    """{key: (z, gap)} of the candidates at the state ``w``: boundary vertices within ``activation`` of a far
    strip surface whose foot lies on the strip, and boundary edges (outer edges, end rulings) crossing within
    ``activation``."""
    from scipy.spatial import cKDTree

    grids, _ = contact_grids(model, w)
    m, n = POINTS_PER_RULING, model.stations.size
    width = model.parameters.strip_width
    triangles = grid_triangles(n, m)
    own = np.repeat(model.stations, m)
    across = np.tile(np.linspace(0.0, width, m), n)
    boundary = _boundary(model)
    found = {}
    for a in range(2):
        points = grids[a].reshape(-1, 3)[boundary]
        for b in range(2):
            corners = grids[b].reshape(-1, 3)[triangles]
            centre = corners.mean(axis=1)
            radius = float(np.max(np.linalg.norm(corners - centre[:, None], axis=2)))
            near = cKDTree(points).sparse_distance_matrix(cKDTree(centre), activation + radius, output_type="ndarray")
            i, j = near["i"].astype(int), near["j"].astype(int)
            keep = np.abs(own[boundary[i]] - own[triangles[j]].mean(axis=1)) >= window
            i, j = i[keep], j[keep]
            if not i.size:
                continue
            closest, _ = point_triangle_closest(points[i], corners[j])
            distance = np.linalg.norm(points[i] - closest, axis=1)
            for vertex in np.unique(i):
                rows = np.flatnonzero(i == vertex)
                best = rows[np.argmin(distance[rows])]
                if distance[best] > activation:
                    continue
                guess = (own[triangles[j[best]]].mean(), across[triangles[j[best]]].mean())
                projected = _project(model, w, "point", a, int(boundary[vertex]), b, guess)
                if (projected is not None and abs(projected[2]) <= 2.0 * activation
                        and _on_strip(model, projected[0], projected[1], window)):
                    found[projected[0]] = projected[1:]
        for b in range(a, 2):
            found.update(_edge_candidates(model, w, grids, a, b, window, activation))
    return found


def _segments(model, grid):
    """The boundary segments of a strip grid: (p0, p1, ruling descriptor or None, guess at p0, guess at p1)."""
    stations, m = model.stations, POINTS_PER_RULING
    outer = [(grid[k, -1], grid[k + 1, -1], None, stations[k], stations[k + 1]) for k in range(stations.size - 1)]
    rulings = [(grid[index, j], grid[index, j + 1], descriptor, j / (m - 1), (j + 1) / (m - 1))
               for index, descriptor in ((0, START_RULING), (-1, END_RULING)) for j in range(m - 1)]
    return outer + rulings


def _edge_candidates(model, w, grids, a, b, window, activation) -> dict:
    """Boundary edges of strips a and b crossing within ``activation`` (closest points inside both segments)."""
    found = {}
    segments_b = _segments(model, grids[b])
    q0 = np.array([s[0] for s in segments_b])
    v = np.array([s[1] - s[0] for s in segments_b])
    for p0, p1, ruling_a, start_a, end_a in _segments(model, grids[a]):
        u, r = p1 - p0, p0 - q0
        aa, bb, cc = u @ u, v @ u, np.einsum("ij,ij->i", v, v)
        dd, ee = r @ u, np.einsum("ij,ij->i", v, r)
        denominator = aa * cc - bb ** 2
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (bb * ee - cc * dd) / denominator
            t = (aa * ee - bb * dd) / denominator
            distance = np.linalg.norm(r + s[:, None] * u - t[:, None] * v, axis=1)
        hits = np.flatnonzero((denominator > 1e-2 * aa * cc) & (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
                              & (distance <= activation))
        for j in hits:
            _, _, ruling_b, start_b, end_b = segments_b[j]
            guess = (start_a + s[j] * (end_a - start_a), start_b + t[j] * (end_b - start_b))
            projected = _project(model, w, "edge", a, None, b, guess, (ruling_a, ruling_b))
            if projected is None or not _on_strip(model, projected[0], projected[1], window):
                continue
            own, foot = _stations(model, projected[0], projected[1])
            if a != b or own < foot:  # a strip's pair once
                found[projected[0]] = projected[1:]
    return found


def _corner_patches(model: ContactModel):
    """The vertex indices of the corner patches at a strip's two ends (near s = 0, near s = L)."""
    m = POINTS_PER_RULING
    reach = CORNER_WIDTHS * model.parameters.strip_width
    across = np.flatnonzero(np.linspace(0.0, 1.0, m) >= CORNER_ACROSS - 1e-12)
    stations = model.stations
    first = [k * m + j for k in np.flatnonzero(stations <= reach) for j in across]
    second = [k * m + j for k in np.flatnonzero(stations >= stations[-1] - reach) for j in across]
    return np.array(first), np.array(second)


def _in_corner(model, station) -> int:
    """0 or 1: the end whose corner patch covers a crease station; −1: neither."""
    reach = CORNER_WIDTHS * model.parameters.strip_width
    return 0 if station <= reach else 1 if station >= model.parameters.length - reach else -1


def _separating_plane(model, first_points, second_points, guess=None):
    """(m, c, margin): the plane m·x = c (|m| = 1) farthest from both point sets, the first on its positive side."""
    key = ("separating_plane", len(first_points), len(second_points))
    solver = model.cache.get(key)
    if solver is None:
        unknown = ca.SX.sym("plane", 5)  # m, c, margin
        points = ca.SX.sym("points", 3, len(first_points) + len(second_points))
        normal, offset, margin = unknown[:3], unknown[3], unknown[4]
        rows = [ca.dot(normal, points[:, i]) - offset - margin for i in range(len(first_points))]
        rows += [offset - ca.dot(normal, points[:, len(first_points) + i]) - margin for i in range(len(second_points))]
        rows.append(1.0 - ca.dot(normal, normal))
        solver = ca.nlpsol("separating_plane", "ipopt", {"x": unknown, "p": ca.vec(points), "f": -margin,
                                                          "g": ca.vertcat(*rows)},
                           {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12})
        model.cache[key] = solver
    direction = first_points.mean(axis=0) - second_points.mean(axis=0)
    direction /= np.linalg.norm(direction)
    middle = 0.5 * (first_points.mean(axis=0) + second_points.mean(axis=0))
    x0 = np.concatenate([direction, [direction @ middle, 0.0]]) if guess is None else np.append(guess, 0.0)
    solution = solver(x0=x0, p=np.concatenate([first_points, second_points]).T.ravel(order="F"), lbg=0.0,
                      ubg=np.inf)
    plane = np.asarray(solution["x"]).ravel()
    return plane[:3] / np.linalg.norm(plane[:3]), plane[3] / np.linalg.norm(plane[:3]), float(plane[4])


def _corner_planes(model: ContactModel, w_reference, activation, also=None) -> list:
    """[(side, first patch, second patch, (m, c))]: each strip whose two corner patches lie within
    ``activation`` of each other at ``w_reference`` (or at ``also``), with its separating plane there."""
    first, second = _corner_patches(model)
    planes = []
    for state in [w_reference] + ([] if also is None else [also]):
        grids, _ = contact_grids(model, state)
        for side in range(2):
            flat = grids[side].reshape(-1, 3)
            distance = np.min(np.linalg.norm(flat[first][:, None] - flat[second][None], axis=2))
            if distance <= activation and side not in {p[0] for p in planes}:
                reference = contact_grids(model, w_reference)[0][side].reshape(-1, 3)
                normal, offset, margin = _separating_plane(model, reference[first], reference[second],
                                                           model.cache.get(("last_plane", side)))
                if margin <= 0.0:
                    raise SolverError(f"no plane separates strip {side}'s corner patches at the step's start "
                                      f"(margin {margin:.3g})", status="not separable")
                planes.append((side, first, second, np.concatenate([normal, [offset]])))
    return planes


def _ruling_rows(model: ContactModel, steps) -> list:
    """Per (strip, step between neighbouring stations k, k + 1) of ``steps``, (E_k+1 − E_k)·c / |c|² ≥ 0 (E the
    outer edge, c the crease step): the two rulings do not meet inside the width (ũ ≥ w, eq:threshold, sampled on
    the NLP's stations)."""
    m, rows = POINTS_PER_RULING, []
    for side, k in steps:
        vertices = model.vertices[side]
        crease = vertices[:, (k + 1) * m] - vertices[:, k * m]
        outer = vertices[:, (k + 1) * m + m - 1] - vertices[:, k * m + m - 1]
        rows.append(ca.dot(outer, crease) / ca.dot(crease, crease))
    return rows


def _ruling_steps(model: ContactModel, states) -> tuple:
    """The (strip, step) pairs whose outer edge advances by less than RULING_ACTIVATION of the crease step at any of
    ``states`` (their rulings nearing each other within the width)."""
    steps = set()
    for state in states:
        grids, _ = contact_grids(model, state)
        for side, grid in enumerate(grids):
            crease = grid[1:, 0] - grid[:-1, 0]
            outer = grid[1:, -1] - grid[:-1, -1]
            ratio = np.einsum("ij,ij->i", outer, crease) / np.einsum("ij,ij->i", crease, crease)
            steps |= {(side, int(k)) for k in np.flatnonzero(ratio < RULING_ACTIVATION)}
    return tuple(sorted(steps))


def _solver(model: ContactModel, keys, planes=(), steps=(), samples=(), seams=()):
    """IPOPT on the energy and the equality constraints with each candidate's surface coordinates appended to
    the unknowns, its two closest-point equalities and its gap (oriented by ``keys``' signs) appended to g; then
    each corner pair's separating plane (unit normal m and offset c as unknowns, |m|² = 1, and m·p − c ≥ 0 for
    the vertices p of one corner patch, c − m·q ≥ 0 for those of the other)."""
    m_eq, n_w = int(model.g.shape[0]), int(model.w.shape[0])
    z = ca.SX.sym("z", 2 * len(keys) + 4 * len(planes))
    equalities, gaps = [], []
    for index, (key, sign) in enumerate(keys):
        rows, gap = _rows(model, key, z[2 * index: 2 * index + 2])
        equalities.append(rows)
        gaps.append(sign * gap)
    for index, (side, first, second) in enumerate(planes):
        plane = z[2 * len(keys) + 4 * index: 2 * len(keys) + 4 * index + 4]
        normal, offset = plane[:3], plane[3]
        vertices = model.vertices[side]
        equalities.append(ca.dot(normal, normal) - 1.0)
        gaps += [ca.dot(normal, vertices[:, int(i)]) - offset for i in first]
        gaps += [offset - ca.dot(normal, vertices[:, int(i)]) for i in second]
    gaps += _ruling_rows(model, steps)
    gaps += _threshold_rows(model, samples)
    gaps += _seam_rows(model, seams)
    contact = ca.vertcat(*equalities, *gaps)
    unknowns = ca.vertcat(model.w, z)
    lam_contact = ca.SX.sym("lam_contact", contact.shape[0])
    contact_function = ca.Function("contact_rows", [unknowns], [contact])
    contact_jacobian = ca.Function("contact_rows_jacobian", [unknowns], [ca.jacobian(contact, unknowns)])
    contact_hessian = ca.Function("contact_rows_hessian", [unknowns, lam_contact],
                                  [ca.triu(ca.hessian(ca.dot(lam_contact, contact), unknowns)[0])])
    x, p = ca.MX.sym("x", n_w + z.shape[0]), ca.MX.sym("p")
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", m_eq + contact.shape[0])
    x_w = x[:n_w]
    hessian = (ca.diagcat(model.base_hessian(x_w, p, lam_f, lam_g[:m_eq]), ca.MX(z.shape[0], z.shape[0]))
               + contact_hessian(x, lam_g[m_eq:]))
    equality = ca.Function("contact_equality", [model.w, model.d], [model.g])
    g = ca.vertcat(equality(x_w, p), contact_function(x))
    jacobian = ca.vertcat(ca.horzcat(model.base_jacobian(x_w, p), ca.MX(m_eq, z.shape[0])), contact_jacobian(x))
    energy = ca.Function("contact_energy", [model.w, model.d], [model.energy])
    options = dict(IPOPT_OPTIONS)
    options["hess_lag"] = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hessian],
                                      ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
    options["jac_g"] = ca.Function("nlp_jac_g", [x, p], [g, jacobian], ["x", "p"], ["g", "jac_g_x"])
    return ca.nlpsol("contact", "ipopt", {"x": x, "p": p, "f": energy(x_w, p), "g": g}, options)


def _solve(model: ContactModel, w0, shortening, window, activation, clearance, predicted=None):
    """One shortening from the admissible state ``w0`` with the candidates found at ``w0`` and at ``predicted``,
    then with those found at each solution added (projected and oriented at ``w0``), until none is new."""
    w0 = np.asarray(w0, dtype=float)
    start = find_candidates(model, w0, window, activation)
    if predicted is not None:
        start.update({key: value for key, value in find_candidates(model, predicted, window, activation).items()
                      if key not in start})
    candidates = _at_start(model, w0, start, window)
    planes = _corner_planes(model, w0, activation, predicted)
    steps = _ruling_steps(model, [w0] + ([] if predicted is None else [predicted])) if RULING_ACTIVATION > 0 else ()
    near = _threshold_samples_near(model, [w0] + ([] if predicted is None else [predicted]))
    samples = near if THRESHOLD_ACTIVATION > 0 else ()
    seams = _seams_near(model, [w0] + ([] if predicted is None else [predicted])) if SEAM_ACTIVATION is not None else ()
    m_eq, n_w, updates = int(model.g.shape[0]), int(model.w.shape[0]), 0
    width = model.parameters.strip_width
    while True:
        keys = sorted(candidates)
        solver = _solver(model, [(key, candidates[key][1]) for key in keys], [plane[:3] for plane in planes], steps,
                         samples, seams)
        z0 = np.concatenate([candidates[key][0] for key in keys] + [plane[3] for plane in planes] + [np.zeros(0)])
        lower_z, upper_z = [], []
        for key in keys:
            if key[0] == "point":
                lower_z += [-XI_MARGIN, -width]
                upper_z += [1.0 + XI_MARGIN, 2.0 * width]
            else:
                lower_z += [-XI_MARGIN, -XI_MARGIN]
                upper_z += [1.0 + XI_MARGIN, 1.0 + XI_MARGIN]
        lower_z += [-np.inf] * (4 * len(planes))
        upper_z += [np.inf] * (4 * len(planes))
        k, eq = len(keys), 2 * len(keys) + len(planes)
        rows = k + sum(len(plane[1]) + len(plane[2]) for plane in planes)
        solution = solver(x0=np.concatenate([w0, z0]), p=shortening,
                          lbx=np.concatenate([model.lower, lower_z]),
                          ubx=np.concatenate([np.full(n_w, np.inf), upper_z]),
                          lbg=np.concatenate([np.zeros(m_eq + eq), np.full(k, clearance),
                                              np.full(rows - k, 0.5 * clearance),
                                              np.zeros(len(steps) + len(samples) + len(seams))]),
                          ubg=np.concatenate([np.zeros(m_eq + eq),
                                              np.full(rows + len(steps) + len(samples) + len(seams), np.inf)]))
        stats = solver.stats()
        if not stats["success"]:
            raise SolverError(f"IPOPT with the sliding contact gaps failed at shortening {shortening:.6g} "
                              f"({k} candidates)", status=stats["return_status"])
        x = np.asarray(solution["x"]).ravel()
        w = x[:n_w]
        updates += 1
        new = {key: value for key, value in find_candidates(model, w, window, activation).items()
               if key[:4] not in {c[:4] for c in candidates}}
        new = _at_start(model, w0, new, window)
        more = [plane for plane in _corner_planes(model, w, activation) if plane[0] not in {p[0] for p in planes}]
        extra = set(_ruling_steps(model, [w])) - set(steps) if RULING_ACTIVATION > 0 else set()
        closer = set(_threshold_samples_near(model, [w])) - set(samples) if THRESHOLD_ACTIVATION > 0 else set()
        behind = set(_seams_near(model, [w])) - set(seams) if SEAM_ACTIVATION is not None else set()
        if (not new and not more and not extra and not closer and not behind) or updates >= MAX_PAIR_UPDATES:
            break
        seams = tuple(sorted(set(seams) | behind))
        steps = tuple(sorted(set(steps) | extra))
        samples = tuple(sorted(set(samples) | closer))
        candidates.update(new)
        planes += [plane for plane in _corner_planes(model, w0, activation, w) if plane[0] in {p[0] for p in more}]
    for index, plane in enumerate(planes):  # the next step's plane starts from this one
        model.cache[("last_plane", plane[0])] = x[n_w + 2 * k + 4 * index: n_w + 2 * k + 4 * index + 4]
    multipliers = np.asarray(solution["lam_g"]).ravel()
    z = x[n_w:n_w + 2 * k].reshape(-1, 2)
    gap_values = np.asarray(solution["g"]).ravel()[m_eq + eq:m_eq + eq + rows]
    # CasADi's multiplier of an active lower bound g >= c is negative: the contact force is its negative
    forces = -multipliers[m_eq + eq:m_eq + eq + rows]
    first = m_eq + eq + rows
    rulings = tuple((side, k, float(-value)) for (side, k), value in zip(steps, multipliers[first:first + len(steps)]))
    first += len(steps)
    thresholds = tuple((side, index, float(-value)) for (side, index), value in
                       zip(samples, multipliers[first:first + len(samples)]))
    first += len(samples)
    seam_forces = tuple((side, index, float(-value)) for (side, index), value in
                        zip(seams, multipliers[first:first + len(seams)]))
    return (w, keys, z, multipliers[:m_eq], forces, gap_values, stats, updates, tuple(plane[0] for plane in planes),
            rulings, thresholds, seam_forces)


def _at_start(model, w0, found: dict, window) -> dict:
    """{key: (z at w0, side o)}: each candidate projected at the step's admissible start (dropped if it has no
    foot there), oriented by the sign of its gap there."""
    out = {}
    for key, (z, _) in found.items():
        kind, a, first, b, second = key
        if kind == "point":
            projected = _project(model, w0, kind, a, first, b, (_station(model, second, z[0]), z[1]))
        else:
            guess = tuple(value if d < 0 else _station(model, d, value) for d, value in zip((first, second), z))
            rulings = tuple(d if d < 0 else None for d in (first, second))
            projected = _project(model, w0, kind, a, None, b, guess, rulings)
        if projected is not None and projected[0] not in out and _on_strip(model, projected[0], projected[1], window):
            out[projected[0]] = (projected[1], 1.0 if projected[2] >= 0 else -1.0)
    return out


def _plane_stations(model, grids, sides, active) -> tuple:
    """(s_p, s_q) of each active separating-plane row: the crease station of its patch vertex p and that of the
    nearest vertex q of the strip's other corner patch (``sides``: the strips whose planes are imposed, in the
    rows' order; each plane's rows are its first patch's vertices, then its second's, as in _solver)."""
    first, second = _corner_patches(model)
    per_plane = first.size + second.size
    out = []
    for index, side in enumerate(sides):
        flat = grids[side].reshape(-1, 3)
        for row in np.flatnonzero(active[index * per_plane:(index + 1) * per_plane]):
            own, other = (first[row], second) if row < first.size else (second[row - first.size], first)
            nearest = other[np.argmin(np.linalg.norm(flat[other] - flat[own], axis=1))]
            out.append((float(model.stations[own // POINTS_PER_RULING]),
                        float(model.stations[nearest // POINTS_PER_RULING])))
    return tuple(out)


def generator_crossings(model: ContactModel, grid) -> list:
    """[(s, v)]: each step between neighbouring stations of a strip's grid (s its middle) whose two rulings meet
    inside the width, v < w from the crease: the developable strip's edge of regression enters it there (ũ < w,
    eq:threshold, sampled on the NLP's stations), and its rows beyond v run backward along the crease. With
    x = r + v g on both rulings, the row at v advances along the crease step c by |c|² + v (Δg·c), which
    vanishes at v = −|c|² / (Δg·c)."""
    width = model.parameters.strip_width
    crease = grid[1:, 0] - grid[:-1, 0]
    change = (grid[1:, -1] - grid[:-1, -1] - crease) / width
    along = np.einsum("ij,ij->i", change, crease)
    squared = np.einsum("ij,ij->i", crease, crease)
    meet = np.full(along.shape, np.inf)
    meet[along < 0] = -squared[along < 0] / along[along < 0]
    middle = 0.5 * (model.stations[1:] + model.stations[:-1])
    return [(float(middle[k]), float(meet[k])) for k in np.flatnonzero(meet < width)]


def _threshold_samples(model: ContactModel) -> tuple:
    """(interval, ξ, between) of the crossing threshold's samples: each NLP station of an interval (its start and
    its collocation points; the last interval's end too) and the midpoint between each two neighbouring ones."""
    tau = np.asarray(model.nlp.mesh.tau, dtype=float)
    local = np.concatenate([tau, [1.0]]) if tau[-1] < 1.0 else tau
    samples = []
    intervals = model.nlp.n_nodes - 1
    for interval in range(intervals):
        for k in range(local.size - 1):
            samples.append((interval, float(local[k]), False))
            samples.append((interval, float(0.5 * (local[k] + local[k + 1])), True))
    samples.append((intervals - 1, 1.0, False))
    return tuple(samples)


def _threshold_expressions(model: ContactModel) -> tuple:
    """(ũ / w, J) (each SX (2, samples)) of both strips at the threshold samples, from the derived station geometry
    (``flank_station_geometry``, eq:threshold) with κ, κ′, τ from the interval's interpolants and κ″, τ′ the
    derivatives of the controls' Lagrange interpolant: ũ / w the crossing threshold (+∞ where neighbouring
    generators do not meet on the strip's side) and J = sin β − w (κg + β′) the area element at the outer edge
    v = w (finite_width's J(s, v); J ≥ 0 ⇔ the rulings do not meet inside the width, ũ ≥ w or ũ = +∞)."""
    cached = model.cache.get("threshold_expressions")
    if cached is not None:
        return cached
    tau = np.asarray(model.nlp.mesh.tau, dtype=float)
    _, lengths = _intervals(model)
    width = model.parameters.strip_width
    geometry = generated_geometry.flank_station_geometry()
    names = [name for name, _ in generated_geometry.SIGNATURES["flank_station_geometry"]["inputs"]]
    outputs = [name for name, _ in generated_geometry.SIGNATURES["flank_station_geometry"]["outputs"]]
    thresholds, areas = [], []
    for side, (sigma, delta) in enumerate(model.sides):
        row_threshold, row_area = [], []
        for interval, xi, _ in _threshold_samples(model):
            Y, U = _interval_state(model, interval, xi)
            _, control_columns = _interval_columns(model, interval)
            derivative = sum((weight * column for weight, column in
                              zip(_lagrange_derivative(tau[1:], xi), control_columns)), ca.SX.zeros(2, 1))
            derivative = derivative / lengths[interval]
            inputs = {"curvature": Y[0], "curvature_derivative": U[0], "curvature_second_derivative": derivative[0],
                      "torsion": U[1], "torsion_derivative": derivative[1],
                      "geodesic_curvature": model.parameters.geodesic_curvatures[side], "sigma": sigma,
                      "delta": delta}
            station = dict(zip(outputs, geometry(*[inputs.get(name, 0.0) for name in names])))
            row_threshold.append(station["crossing_threshold"] / width)
            row_area.append(ca.sin(station["beta"]) - width * station["threshold_denominator"])
        thresholds.append(ca.horzcat(*row_threshold))
        areas.append(ca.horzcat(*row_area))
    cached = (ca.vertcat(*thresholds), ca.vertcat(*areas))
    model.cache["threshold_expressions"] = cached
    return cached


def _threshold_function(model: ContactModel) -> ca.Function:
    """w -> ũ / w (2, samples) of eq:threshold at the threshold samples (``_threshold_expressions``)."""
    cached = model.cache.get("crossing_threshold")
    if cached is None:
        cached = ca.Function("crossing_thresholds", [model.w], [_threshold_expressions(model)[0]])
        model.cache["crossing_threshold"] = cached
    return cached


def _threshold_rows(model: ContactModel, samples) -> list:
    """J = sin β − w (κg + β′) ≥ 0 (the area element at the outer edge, eq:threshold) at each (strip, sample index)
    of ``samples``: the rulings do not meet inside the width there, between the stations too."""
    area = _threshold_expressions(model)[1]
    return [area[side, index] for side, index in samples]


def _threshold_samples_near(model: ContactModel, states) -> tuple:
    """The (strip, sample index) pairs whose crossing threshold is below THRESHOLD_ACTIVATION widths at any of
    ``states``."""
    near = set()
    for state in states:
        values = np.asarray(_threshold_function(model)(state), dtype=float)
        near |= {(int(side), int(index)) for side, index in zip(*np.nonzero(values < THRESHOLD_ACTIVATION))}
    return tuple(sorted(near))


def _seam_expressions(model: ContactModel):
    """SX (2, interior nodes): w (g_k(0) − g_k−1(1))·t at each mesh node k between two intervals of both strips, the
    outer edge's advance along the crease where the ruling jumps from the end of interval k − 1 to the start of
    interval k (each interval's controls are its own interpolant, so κ′ and the generator g of eq:l1l2l3left jump
    there; r and t do not). Negative: the next interval's first ruling turns back behind the last one's, and the two
    intervals' ruled surfaces overlap at the node."""
    cached = model.cache.get("seam_expressions")
    if cached is not None:
        return cached
    width = model.parameters.strip_width
    rows = []
    for side, (sigma, delta) in enumerate(model.sides):
        kappa_g = model.parameters.geodesic_curvatures[side]
        row = []
        for node in range(1, model.nlp.n_nodes - 1):
            _, _, before = ruled_generator(*_interval_state(model, node - 1, 1.0), kappa_g, sigma, delta)
            _, tangent, after = ruled_generator(*_interval_state(model, node, 0.0), kappa_g, sigma, delta)
            row.append(width * ca.dot(after - before, tangent))
        rows.append(ca.horzcat(*row))
    cached = ca.vertcat(*rows)
    model.cache["seam_expressions"] = cached
    return cached


def _seam_function(model: ContactModel) -> ca.Function:
    """w -> the outer edge's advance across each interior mesh node (``_seam_expressions``), (2, nodes − 2)."""
    cached = model.cache.get("seam_function")
    if cached is None:
        cached = ca.Function("ruling_seams", [model.w], [_seam_expressions(model)])
        model.cache["seam_function"] = cached
    return cached


def seam_advances(model: ContactModel, w) -> np.ndarray:
    """(2, interior nodes) of the state ``w``: w (g_k(0) − g_k−1(1))·t at each mesh node between two intervals, the
    outer edge's advance along the crease across the node (negative: the intervals' ruled surfaces overlap there)."""
    return np.asarray(_seam_function(model)(w), dtype=float)


def _seams_near(model: ContactModel, states) -> tuple:
    """The (strip, interior node index) pairs whose advance across the node is below SEAM_ACTIVATION widths at any of
    ``states``."""
    near = set()
    for state in states:
        values = seam_advances(model, state) / model.parameters.strip_width
        near |= {(int(side), int(index)) for side, index in zip(*np.nonzero(values < SEAM_ACTIVATION))}
    return tuple(sorted(near))


def _seam_rows(model: ContactModel, seams) -> list:
    """w (g_k(0) − g_k−1(1))·t ≥ 0 at each (strip, interior node index) of ``seams``: the intervals' ruled surfaces
    do not overlap at the node."""
    advance = _seam_expressions(model)
    return [advance[side, index] for side, index in seams]


def _smallest_seam(model: ContactModel, w) -> tuple:
    """(strip, s, advance / w) of the smallest outer-edge advance across a mesh node of the state ``w``, or ()."""
    values = seam_advances(model, w) / model.parameters.strip_width
    if not values.size:
        return ()
    side, index = np.unravel_index(int(np.argmin(values)), values.shape)
    return int(side), _node_station(model, int(index)), float(values[side, index])


def _node_station(model: ContactModel, index: int) -> float:
    """The crease station of interior mesh node ``index`` (node index + 1)."""
    return float(model.nlp.mesh.nodes[index + 1] * model.parameters.length)


def crossing_thresholds(model: ContactModel, w) -> tuple:
    """(strip, s, ũ / w, between) of the smallest crossing threshold (eq:threshold) of the state ``w`` over both
    strips' samples (the NLP's stations and the midpoints between them; ``between``: at a midpoint), or () where
    neighbouring generators meet on neither strip's side (ũ = +∞ everywhere). Below 1 the rulings meet inside the
    width there."""
    values = np.asarray(_threshold_function(model)(w), dtype=float)
    if not np.any(np.isfinite(values)):
        return ()
    side, index = np.unravel_index(int(np.argmin(values)), values.shape)
    interval, xi, between = _threshold_samples(model)[index]
    return int(side), _station(model, interval, xi), float(values[side, index]), bool(between)


def self_crossing_stations(model: ContactModel, grid) -> tuple:
    """(lowest, highest) crease station of the triangles of a strip's grid that cross the strip itself (pairs of
    neighbouring stations excluded, as in flanks_intersect), or None."""
    triangles, station, _ = grid_triangle_vertices(grid)
    hits = []
    for a, b in overlapping_boxes(triangles.min(axis=1), triangles.max(axis=1), triangles.min(axis=1),
                                  triangles.max(axis=1)):
        keep = np.abs(station[a] - station[b]) > 1
        a, b = a[keep], b[keep]
        for k in range(3):
            hit = segment_hits_triangle(triangles[a, k], triangles[a, (k + 1) % 3], triangles[b])
            hits += list(station[a[hit]]) + list(station[b[hit]])
    return (float(model.stations[min(hits)]), float(model.stations[max(hits)])) if hits else None


def _nearest_generator_crossing(model, grids) -> tuple:
    """(s, v / w) of the two strips' rulings meeting nearest the crease inside the width, or ()."""
    found = [item for grid in grids for item in generator_crossings(model, grid)]
    if not found:
        return ()
    s, v = min(found, key=lambda item: item[1])
    return float(s), float(v / model.parameters.strip_width)


def _fold_reason(model, w, grids, each_other: bool, itself, window: float) -> str | None:
    """Why a step's strips cross, where a strip crosses only itself within ``window`` along the crease (the gap
    measure's neighbourhood, where it measures no depth): a strip folding over itself. Where eq:threshold's ũ < w at
    a station or a midpoint between two there, a limit of the developable model; where only the secant estimate of
    two neighbouring rulings meets inside the width, the triangulated strip's fold between two stations; otherwise a
    fold no row holds; each named by its stations, none a contact."""
    if each_other:
        return None
    width = model.parameters.strip_width
    values = np.asarray(_threshold_function(model)(w), dtype=float)
    samples = _threshold_samples(model)
    for side, crosses in enumerate(itself):
        span = self_crossing_stations(model, grids[side]) if crosses else None
        if span is None or span[1] - span[0] >= window:
            continue
        strip = ("left", "right")[side]
        triangles = (f"crossing triangles at s = {span[0]:.3g}-{span[1]:.3g}, within {window:.3g} along the crease, "
                     "where the gap measures no depth")
        exact = [(_station(model, interval, xi), float(values[side, index]))
                 for index, (interval, xi, _) in enumerate(samples)
                 if values[side, index] < 1.0 and span[0] <= _station(model, interval, xi) <= span[1]]
        secant = [(s, v / width) for s, v in generator_crossings(model, grids[side]) if span[0] <= s <= span[1]]
        if exact:
            s, v = min(exact, key=lambda item: item[1])
            return (f"the {strip} strip's generators cross inside its width at crease station s = {s:.3g} "
                    f"(neighbouring rulings meet {v:.2f} of the width from the crease: ũ < w, eq:threshold) "
                    f"and the strip folds over itself there ({triangles}): "
                    "the developable strip's edge of regression inside the width, a limit of the model, not a contact")
        if secant:
            s, v = min(secant, key=lambda item: item[1])
            return (f"the {strip} strip's triangulated grid folds over itself ({triangles}) where the secant estimate "
                    f"of two neighbouring rulings has them meet {v:.2f} of the width from the crease (s = {s:.3g}) "
                    "while eq:threshold's ũ ≥ w at the stations and midpoints there: the sampled strip's fold between "
                    "two stations, not a contact")
        return (f"the {strip} strip folds over itself ({triangles}) with its rulings apart within the width at "
                "every station and midpoint there: a fold that no row holds, not a contact")
    return None


def surface_attempt(model, w, d, window, activation, clearance, predicted=None):
    """Sliding closest-point gaps (boundary points and outer edges against the ruled surfaces, the foot's surface
    coordinates as NLP unknowns): (w, ContactPoint) of one step, or why it was not accepted (str)."""
    try:
        w, keys, z, equality, forces, gap_values, stats, updates, sides, rulings, thresholds, seams = _solve(
            model, w, d, window, activation, clearance, predicted)
    except SolverError as failure:
        return str(failure)
    grids, _ = contact_grids(model, w)
    active = forces > 1e-9
    k = len(z)
    stations = tuple(_stations(model, keys[index], z[index]) for index in np.flatnonzero(active[:k]))
    stations += _plane_stations(model, grids, sides, active[k:])
    off_strip = sum(not _on_strip(model, keys[index], z[index], 0.0) for index in np.flatnonzero(active[:k]))
    verdicts = [flanks_intersect(grids[0], grids[1])] + [flanks_intersect(g) for g in grids]
    crosses = any(verdicts)
    measured = [surface_gap(grids[a], grids[b], model.stations, model.stations, window, crosses,
                            2.0 * model_width(grids)) for a, b in ((0, 1), (0, 0), (1, 1))]
    finite = [g.distance for g in measured if np.isfinite(g.distance)]
    names = ("each other", "the first itself", "the second itself")
    # the pair named is one the exact test finds crossing (the smallest distance may be another pair's)
    pair, closest = min(((name, gap) for name, gap, verdict in zip(names, measured, verdicts)
                         if verdict or not crosses), key=lambda item: item[1].distance)
    energy = float(ca.Function("energy", [model.w, model.d], [model.energy])(w, d))
    point = ContactPoint(shortening=d, load=float(equality[-2]), energy=energy,
                         contact_force=float(np.sum(forces[active])),
                         largest_pair_force=float(np.max(forces, initial=0.0)), active_pairs=int(np.sum(active)),
                         contact_stations=tuple(stations),
                         smallest_constraint_gap=float(np.min(gap_values, initial=np.inf)),
                         smallest_multiplier=float(np.min(forces, initial=0.0)),
                         gap=min(finite) if finite else None, crosses=bool(crosses),
                         ipopt_status=str(stats["return_status"]), iterations=int(stats["iter_count"]),
                         pair_updates=int(updates), off_strip=off_strip,
                         generator_crossing=_nearest_generator_crossing(model, grids),
                         ruling_multipliers=tuple((side, float(0.5 * (model.stations[k] + model.stations[k + 1])),
                                                   value) for side, k, value in rulings),
                         threshold_multipliers=tuple((side, _station(model, *_threshold_samples(model)[index][:2]),
                                                      value) for side, index, value in thresholds),
                         seam_multipliers=tuple((side, _node_station(model, index), value)
                                                for side, index, value in seams),
                         seam_advance=_smallest_seam(model, w),
                         crossing_threshold=crossing_thresholds(model, w))
    if point.crosses:
        fold = _fold_reason(model, w, grids, verdicts[0], verdicts[1:], window)
        if fold is not None:
            return fold
        return (f"the strips cross there although the sliding gaps hold (smallest {point.smallest_constraint_gap:.2g};"
                f" {pair}: gap {_number(point.gap)} at crease stations {_number(closest.station_a)} / "
                f"{_number(closest.station_b)}): a contact no candidate covers")
    return w, point


def _number(value) -> str:
    return "beyond reach" if value is None or not np.isfinite(value) else f"{value:.3g}"


__all__ = ["crossing_thresholds", "find_candidates", "generator_crossings", "seam_advances", "self_crossing_stations",
           "surface_attempt"]
