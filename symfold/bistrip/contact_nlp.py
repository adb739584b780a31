"""Contact as a constraint: pinned compression past the strips' first contact (IPOPT, non-penetration).

Pinned ends under displacement control are the stationary points of the potential-energy NLP of
``symfold.bistrip.stability`` (min ∫W ds under the collocation kinematics, the frame at s = 0 and the chord
|r(L)| = ℓ0 − d). Here it gets inequality constraints, one per candidate pair of a strip point and a
triangle of a strip (the same one or the other; the triangles the admissibility test uses) at least
``window`` away along the crease:

    gap = o (p_a − c0) · n / |n| ≥ 0,   n = (c1 − c0) × (c2 − c0),   p = r(s) + v g_i(s),

with g_i = l1 t + l2 n + l3 b the strip's generator from the derived flank geometry
(``generated.geometry.flank_station_geometry``: κ, κ′, τ and κgi, the branch σ of the built strips) and
c0, c1, c2 the corners of a triangle of strip j (points p of its rulings). The states r, the frame and κ
are the NLP's own (mesh points and collocation points); κ′ and τ, controls at the collocation points, are
carried to the mesh points by each interval's Lagrange interpolant. The pairs: each strip point over the
inside of a triangle within ``activation`` (every such triangle), and each two grid edges whose closest points
lie inside both within ``EDGE_ACTIVATION_WIDTHS`` strip widths, with the gap their lines' distance along
(p1 − p0) × (q1 − q0) (an edge through an edge, which no point-triangle pair sees: the cause of the crossing at
d = 3.872 on 12 intervals). o is each pair's side at the step's admissible start; each gap is at least a
clearance of ``CLEARANCE_WIDTHS`` strip widths. After each solve the pairs are found again at the solution
and added, until none is new (an active-set loop). The multiplier of a gap is the contact force of its pair
(≥ 0, in units of the load), and the load P = dE/dd is the chord constraint's multiplier.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from symfold.bistrip import formulation
from symfold.bistrip.ends import BINORMAL, NORMAL, POSITION, TANGENT
from symfold.bistrip.solve import solve_bistrip
from symfold.bistrip.stability import NY, energy_nlp, energy_point
from symfold.errors import SolverError, SpecError
from symfold.generated import geometry as generated_geometry
from symfold.geometry.fold import grid_triangles
from symfold.geometry.intersection import flanks_intersect, point_triangle_closest, segment_closest, surface_gap
from symfold.numerics.path_result import PathResult
from symfold.numerics.strategy import Collocation, SolverOptions
from symfold.results import Result

#: strip points per ruling (as the built strips, symfold.bistrip.strips)
POINTS_PER_RULING = 6
#: pairs closer than this many strip widths are constrained
ACTIVATION_WIDTHS = 0.5
#: edge pairs closer than this many strip widths are constrained (a wider band adds hundreds of edge pairs whose
#: line distances, away from the contact, stalled IPOPT)
EDGE_ACTIVATION_WIDTHS = 0.1
#: the shortening step past first contact, in strip widths (0.03 of the default width 1.25 reached 0.82 of the
#: chord on 12 intervals; larger steps lose the contact pairs sooner)
STEP_WIDTHS = 0.024
#: each imposed gap is at least this many strip widths: a touching strip point then stays on its side of the
#: triangle by more than IPOPT's constraint violation (~1e-9 measured); with a zero bound a touching point sat
#: 2e-9 on the far side of its triangle at d = 4.112 and the exact crossing test reported it
CLEARANCE_WIDTHS = 1e-6
#: outer iterations (solve, find the pairs again)
MAX_PAIR_UPDATES = 6
#: a step that fails is halved at most this many times in a row (past 0.78 of the chord on 12 intervals steps of a
#: quarter and an eighth of the nominal one converge where the nominal one does not)
MAX_HALVINGS = 5
#: a solve that converges takes 12-40 iterations here; one that does not is stopped early and its step halved
IPOPT_OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-10, "ipopt.max_iter": 150,
                 "ipopt.mu_strategy": "adaptive", "ipopt.sb": "yes"}


@dataclass(frozen=True)
class ContactPoint(Result):
    """One equilibrium of pinned compression with the strips' non-penetration imposed."""

    shortening: float
    load: float  # P = dE/dd, the chord constraint's multiplier
    energy: float
    contact_force: float  # the sum of the gap multipliers (≥ 0)
    largest_pair_force: float
    active_pairs: int  # pairs with a positive multiplier
    contact_stations: tuple  # crease stations of the touching strip points (s_a, s_b), each active pair
    smallest_constraint_gap: float  # the imposed gaps' smallest value at the solution
    smallest_multiplier: float
    gap: float | None  # surface_gap of the NLP's strips after the solve (negative: they cross)
    crosses: bool  # the exact triangle test on the NLP's strips
    ipopt_status: str
    iterations: int
    pair_updates: int
    off_strip: int = 0  # contacts held by a surface's extension past its edge (sliding gaps only)
    #: (crease station, v / w) where neighbouring rulings of a strip meet nearest the crease, if inside its width
    #: (ũ < w, eq:threshold, sampled on the NLP's stations; sliding gaps only), else ()
    generator_crossing: tuple = ()
    #: ((strip, s, multiplier), ...) of each imposed ruling row (E_k+1 − E_k)·c / |c|² ≥ 0 (s the middle of its step;
    #: the multiplier ≥ 0 in units of energy, the strip's reaction against its rulings meeting; not in the contact
    #: force; sliding gaps only)
    ruling_multipliers: tuple = ()
    #: ((strip, s, multiplier), ...) of each imposed threshold row J = sin β − w (κg + β′) ≥ 0 (eq:threshold's area
    #: element at the outer edge; s its sample, a station or the midpoint between two; not in the contact force)
    threshold_multipliers: tuple = ()
    #: ((strip, s, multiplier), ...) of each imposed seam row w (g_k(0) − g_k−1(1))·t ≥ 0 at a mesh node s (the ruling
    #: starting an interval does not turn back behind the one ending the last; not in the contact force)
    seam_multipliers: tuple = ()
    #: (strip, s, advance / w) of the smallest outer-edge advance w (g_k(0) − g_k−1(1))·t across a mesh node s
    #: (negative: the two intervals' ruled surfaces overlap there; sliding gaps only)
    seam_advance: tuple = ()
    #: (strip, s, ũ / w, between) of the smallest crossing threshold ũ of eq:threshold over the NLP's stations and
    #: the midpoints between them (between: at a midpoint); below 1 the rulings meet inside the width there; ()
    #: where they meet on neither strip's side (sliding gaps only)
    crossing_threshold: tuple = ()


@dataclass(frozen=True)
class ContactPath(PathResult):
    """Pinned compression traced past first contact with non-penetration constraints."""

    COLUMNS = ("shortening", "load", "energy", "contact_force")

    start_shortening: float
    points: tuple
    parameters: object
    nodes: int
    degree: int
    window: float
    activation: float
    clearance: float = 0.0  # the imposed gaps' lower bound
    note: str = ""
    stop_reason: str = "reached"
    energy_check: dict = field(default_factory=dict)  # P against the finite difference of E along the path

    @property
    def shortening(self) -> np.ndarray:
        return self.sample("shortening")["shortening"]


def _lagrange_to_ends(mesh) -> tuple[np.ndarray, np.ndarray]:
    """Weights (degree,) carrying collocation values of one interval to its left and right ends."""
    tau = np.asarray(mesh.tau[1:], dtype=float)

    def weights(x):
        return np.array([np.prod([(x - tau[m]) / (tau[j] - tau[m]) for m in range(tau.size) if m != j])
                         for j in range(tau.size)])

    return weights(0.0), weights(1.0)


@lru_cache(maxsize=4)
def _generator_function():
    return generated_geometry.flank_station_geometry()


def ruled_generator(Y, U, kappa_g, sigma, delta):
    """The crease point r, the tangent t and the strip's generator g = l1 t + l2 n + l3 b (each 3 × columns) of
    states ``Y`` (κ, frame) and controls ``U`` (κ′, τ), from the derived flank geometry (eq:l1l2l3left)."""
    names = [name for name, _ in generated_geometry.SIGNATURES["flank_station_geometry"]["inputs"]]
    outputs = [name for name, _ in generated_geometry.SIGNATURES["flank_station_geometry"]["outputs"]]
    count = Y.shape[1]
    values = {"curvature": Y[0, :], "curvature_derivative": U[0, :], "torsion": U[1, :],
              "geodesic_curvature": ca.DM.ones(1, count) * kappa_g}
    args = [values.get(name, ca.DM.zeros(1, count) + (sigma if name == "sigma" else delta if name == "delta" else 0))
            for name in names]
    result = dict(zip(outputs, _generator_function().map(count)(*args)))
    frame = Y[1:, :]
    t, n, b = frame[TANGENT, :], frame[NORMAL, :], frame[BINORMAL, :]
    g = (ca.repmat(result["l1"], 3, 1) * t + ca.repmat(result["l2"], 3, 1) * n
         + ca.repmat(result["l3"], 3, 1) * b)
    return frame[POSITION, :], t, g


def _strip_grid(Y, U, kappa_g, sigma, delta, width):
    """The strip's vertices (3, stations·POINTS_PER_RULING) and each station's crease point and unit normal."""
    r, t, g = ruled_generator(Y, U, kappa_g, sigma, delta)
    count = Y.shape[1]
    normal = ca.horzcat(*[ca.cross(t[:, k], g[:, k]) for k in range(count)])
    normal = normal / ca.repmat(ca.sqrt(ca.sum1(normal ** 2)), 3, 1)
    v = np.linspace(0.0, width, POINTS_PER_RULING)
    vertices = ca.horzcat(*[r[:, k] + vj * g[:, k] for k in range(count) for vj in v])
    return vertices, r, normal


@dataclass
class ContactModel:
    nlp: object
    w: ca.SX
    d: ca.SX
    energy: ca.SX
    g: ca.SX
    stations: np.ndarray
    vertices: list  # per side: SX (3, stations·m)
    rulings: list  # per side: (r, normal) SX (3, stations)
    functions: ca.Function  # w -> vertices, rulings (numeric)
    lower: np.ndarray
    base_hessian: ca.Function = None  # (w, d, lam_f, lam_eq) -> triu ∇²(lam_f E + lam_eqᵀ g), built once
    base_jacobian: ca.Function = None  # (w, d) -> ∂g/∂w of the equality constraints, built once
    sides: tuple = ()  # per strip: (σ, δ) of its built strip
    cache: dict = field(default_factory=dict)  # functions a gap formulation builds once per model
    parameters: object = None  # the BistripParameters


def contact_model(problem, nodes, degree, scheme, grading, sides) -> ContactModel:
    parameters = problem.parameters
    # the contact NLP is built on the energy NLP of Appendix B's state (κ first, κ ≥ max|κg| + margin)
    nlp = energy_nlp(nodes, degree, scheme, float(grading), "pinned", "shortening", parameters,
                     state=formulation.APPENDIX)
    base = nlp.system.problem
    w, n_nodes, n_colloc = base.w, nlp.n_nodes, nlp.n_colloc
    mesh = nlp.mesh
    Yn = ca.reshape(w[: NY * n_nodes], NY, n_nodes)
    Yc = ca.reshape(w[NY * n_nodes: NY * (n_nodes + n_colloc)], NY, n_colloc)
    Uc = ca.reshape(w[NY * (n_nodes + n_colloc): NY * (n_nodes + n_colloc) + 2 * n_colloc], 2, n_colloc)
    left, right = _lagrange_to_ends(mesh)
    Un = []
    for k in range(n_nodes):
        interval, weights = (k, left) if k < n_nodes - 1 else (k - 1, right)
        Un.append(ca.mtimes(Uc[:, interval * degree:(interval + 1) * degree], ca.DM(weights)))
    Un = ca.horzcat(*Un)
    # every station in arclength order: node k, then its interval's collocation points
    columns, stations = [], []
    s_nodes, s_colloc = mesh.nodes * parameters.length, mesh.collocation_stations.ravel() * parameters.length
    for k in range(n_nodes):
        columns.append((Yn[:, k], Un[:, k]))
        stations.append(s_nodes[k])
        if k < n_nodes - 1:
            for j in range(degree):
                columns.append((Yc[:, k * degree + j], Uc[:, k * degree + j]))
                stations.append(s_colloc[k * degree + j])
    Y = ca.horzcat(*[c[0] for c in columns])
    U = ca.horzcat(*[c[1] for c in columns])
    vertices, rulings = [], []
    for index, (sigma, delta) in enumerate(sides):
        v, r, normal = _strip_grid(Y, U, parameters.geodesic_curvatures[index], sigma, delta, parameters.strip_width)
        vertices.append(v)
        rulings.append((r, normal))
    functions = ca.Function("contact_geometry", [w], [*vertices, *[x for pair in rulings for x in pair]])
    lower = -np.inf * np.ones(w.shape[0])
    kappa_min = parameters.minimum_curvature
    lower[: NY * n_nodes: NY] = kappa_min  # κ at the mesh points
    lower[NY * n_nodes: NY * (n_nodes + n_colloc): NY] = kappa_min  # and at the collocation points
    lam_f, lam_eq = ca.SX.sym("lam_f"), ca.SX.sym("lam_eq", base.g.shape[0])
    hessian = ca.triu(ca.hessian(lam_f * base.energy + ca.dot(lam_eq, base.g), w)[0])
    base_hessian = ca.Function("contact_base_hessian", [w, base.parameter, lam_f, lam_eq], [hessian])
    base_jacobian = ca.Function("contact_base_jacobian", [w, base.parameter], [ca.jacobian(base.g, w)])
    return ContactModel(nlp, w, base.parameter, base.energy, base.g, np.asarray(stations), vertices, rulings, functions,
                  lower, base_hessian, base_jacobian, tuple(sides), parameters=parameters)


def _solver(model: ContactModel, gaps):
    """IPOPT on the energy and the equality constraints with ``gaps`` ≥ 0 appended; the equality part's
    Jacobian and Hessian are the model's (derived once), the gaps' are derived here (a few rows)."""
    k, m_eq = int(gaps.shape[0]), int(model.g.shape[0])
    x, p = ca.MX.sym("x", model.w.shape[0]), ca.MX.sym("p")
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", m_eq + k)
    lam_gap = ca.SX.sym("lam_gap", k)
    gap_hessian = ca.Function("contact_gap_hessian", [model.w, lam_gap],
                              [ca.triu(ca.hessian(ca.dot(lam_gap, gaps), model.w)[0])])
    gap_function = ca.Function("contact_gaps", [model.w], [gaps])
    gap_jacobian = ca.Function("contact_gap_jacobian", [model.w], [ca.jacobian(gaps, model.w)])
    hessian = model.base_hessian(x, p, lam_f, lam_g[:m_eq]) + gap_hessian(x, lam_g[m_eq:])
    equality = ca.Function("contact_equality", [model.w, model.d], [model.g])
    g = ca.vertcat(equality(x, p), gap_function(x))
    energy = ca.Function("contact_energy", [model.w, model.d], [model.energy])
    options = dict(IPOPT_OPTIONS)
    options["hess_lag"] = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [hessian],
                                      ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
    options["jac_g"] = ca.Function("nlp_jac_g", [x, p], [g, ca.vertcat(model.base_jacobian(x, p), gap_jacobian(x))],
                                   ["x", "p"], ["g", "jac_g_x"])
    return ca.nlpsol("contact", "ipopt", {"x": x, "p": p, "f": energy(x, p), "g": g}, options)


def contact_grids(model: ContactModel, w):
    """The strips' vertex grids (stations, POINTS_PER_RULING, 3) and rulings (r, unit normal) of the state ``w``."""
    out = model.functions(w)
    m = POINTS_PER_RULING
    grids = [np.asarray(out[k]).T.reshape(-1, m, 3) for k in range(2)]
    rulings = [(np.asarray(out[2 + 2 * k]).T, np.asarray(out[3 + 2 * k]).T) for k in range(2)]
    return grids, rulings


def _triangles(model: ContactModel):
    """The strip grid's triangles (vertex indices)."""
    return grid_triangles(model.stations.size, POINTS_PER_RULING)


def _edges(model: ContactModel) -> np.ndarray:
    """The strip grid's edges (k, 2): the sides and diagonals of its triangles, each once."""
    triangles = _triangles(model)
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    return np.unique(edges, axis=0)


def _pairs(model: ContactModel, w, window, activation) -> set:
    """The pairs to constrain at ``w``, of two kinds, both between points at least ``window`` apart along the
    crease and within ``activation``: (0, side a, vertex, side b, triangle), a strip point over the inside of a
    triangle (every such triangle, not only the nearest: a point nearest to an edge is then still held by the
    triangles it lies over), and (1, side a, edge, side b, edge), two edges of the grids whose closest points lie
    inside both (an edge passing through another, which no vertex-triangle pair sees)."""
    from scipy.spatial import cKDTree

    grids, _ = contact_grids(model, w)
    triangles, edges = _triangles(model), _edges(model)
    m = POINTS_PER_RULING
    own = np.repeat(model.stations, m)
    pairs = set()
    for a in range(2):
        points = grids[a].reshape(-1, 3)
        for b in range(2):
            corners = grids[b].reshape(-1, 3)[triangles]
            centre = corners.mean(axis=1)
            radius = float(np.max(np.linalg.norm(corners - centre[:, None], axis=2)))
            middle = own[triangles].mean(axis=1)
            near = cKDTree(points).sparse_distance_matrix(cKDTree(centre), activation + radius, output_type="ndarray")
            vertex, triangle = near["i"].astype(int), near["j"].astype(int)
            keep = np.abs(own[vertex] - middle[triangle]) >= window
            vertex, triangle = vertex[keep], triangle[keep]
            if vertex.size:
                closest, inside = point_triangle_closest(points[vertex], corners[triangle])
                held = inside & (np.linalg.norm(points[vertex] - closest, axis=1) <= activation)
                pairs |= {(0, a, int(v), b, int(t)) for v, t in zip(vertex[held], triangle[held])}
            if b < a:
                continue
            ends_a, ends_b = grids[a].reshape(-1, 3)[edges], grids[b].reshape(-1, 3)[edges]
            half = 0.5 * float(np.max(np.linalg.norm(ends_a[:, 1] - ends_a[:, 0], axis=1)))
            near = cKDTree(ends_a.mean(axis=1)).sparse_distance_matrix(cKDTree(ends_b.mean(axis=1)),
                                                                       activation + 2.0 * half, output_type="ndarray")
            i, j = near["i"].astype(int), near["j"].astype(int)
            keep = np.abs(own[edges[i]].mean(axis=1) - own[edges[j]].mean(axis=1)) >= window
            if a == b:
                keep &= i < j
            i, j = i[keep], j[keep]
            if i.size:
                distance, interior = segment_closest(ends_a[i, 0], ends_a[i, 1], ends_b[j, 0], ends_b[j, 1])
                held = interior & (distance <= EDGE_ACTIVATION_WIDTHS / ACTIVATION_WIDTHS * activation)
                pairs |= {(1, a, int(e), b, int(f)) for e, f in zip(i[held], j[held])}
    return pairs


def _pair_gap(key, vertices, triangles, edges, dot, cross, sqrt):
    """The unoriented signed gap of a pair: a point's distance to its triangle's plane along the triangle's
    normal, or two edges' distance along the common normal of their lines (the line distance, which equals the
    edges' when their closest points are inside both). ``vertices``: per side, a function of a vertex index."""
    kind, a, first, b, second = key
    if kind == 0:
        point = vertices[a](first)
        c0, c1, c2 = (vertices[b](int(i)) for i in triangles[second])
        normal = cross(c1 - c0, c2 - c0)
        return dot(point - c0, normal) / sqrt(dot(normal, normal))
    p0, p1 = (vertices[a](int(i)) for i in edges[first])
    q0, q1 = (vertices[b](int(i)) for i in edges[second])
    normal = cross(p1 - p0, q1 - q0)
    return dot(p0 - q0, normal) / sqrt(dot(normal, normal))


def _gap_expressions(model: ContactModel, pairs, orientation):
    """The gap of each pair (``_pair_gap``) on the NLP's strips, oriented to be positive at the step's
    admissible start (``orientation``)."""
    vertices = [lambda i, v=v: v[:, i] for v in model.vertices]
    triangles, edges = _triangles(model), _edges(model)
    rows = [orientation[key] * _pair_gap(key, vertices, triangles, edges, ca.dot, ca.cross, ca.sqrt)
            for key in pairs]
    return ca.vertcat(*rows) if rows else ca.SX.zeros(0, 1)


def _orientation(model: ContactModel, w_reference, pairs) -> dict:
    """+1 or −1 per pair: the sign of its gap in the admissible state ``w_reference`` (the start of the step)."""
    grids, _ = contact_grids(model, w_reference)
    flat = [g.reshape(-1, 3) for g in grids]
    vertices = [lambda i, g=g: g[i] for g in flat]
    triangles, edges = _triangles(model), _edges(model)
    return {key: 1.0 if _pair_gap(key, vertices, triangles, edges, np.dot, np.cross, np.sqrt) >= 0 else -1.0
            for key in pairs}


def model_width(grids) -> float:
    return float(np.max(np.linalg.norm(grids[0][:, -1] - grids[0][:, 0], axis=1)))


def _solve(model: ContactModel, w0, shortening, window, activation, clearance: float = 0.0, predicted=None):
    """One shortening from the admissible state ``w0``: IPOPT with the pairs found at ``w0`` (and at the
    ``predicted`` state, the secant's), then with the pairs found at each solution added (oriented at ``w0``),
    until no new pair appears."""
    w = np.asarray(w0, dtype=float)
    pairs = _pairs(model, w, window, activation)
    if predicted is not None:  # the pairs the step will need, found before it: fewer re-solves from a crossed state
        pairs |= _pairs(model, predicted, window, activation)
    m_eq, updates = int(model.g.shape[0]), 0
    while True:
        orientation = _orientation(model, w0, sorted(pairs))
        ordered = sorted(orientation)
        gaps = _gap_expressions(model, ordered, orientation)
        solver = _solver(model, gaps)
        k = int(gaps.shape[0])
        solution = solver(x0=w, p=shortening, lbx=model.lower, ubx=np.inf,
                          lbg=np.concatenate([np.zeros(m_eq), np.full(k, clearance)]),
                          ubg=np.concatenate([np.zeros(m_eq), np.full(k, np.inf)]))
        stats = solver.stats()
        if not stats["success"]:
            raise SolverError(f"IPOPT with the contact constraints failed at shortening {shortening:.6g} "
                              f"({len(ordered)} pairs)", status=stats["return_status"])
        w = np.asarray(solution["x"]).ravel()
        updates += 1
        found = _pairs(model, w, window, activation)
        if found <= pairs or updates >= MAX_PAIR_UPDATES:
            break
        pairs = pairs | found
    multipliers = np.asarray(solution["lam_g"]).ravel()
    gap_values = np.asarray(solution["g"]).ravel()[m_eq:]
    # CasADi's multiplier of an active lower bound g >= 0 is negative: the contact force is its negative
    return w, ordered, multipliers[:m_eq], -multipliers[m_eq:], gap_values, stats, updates


def trace_contact_path(problem, start, shortenings, *, nodes: int, degree: int = 5, scheme: str = "legendre",
                       grading: float = 0.0, window: float | None = None, activation: float | None = None,
                       progress=None, time_limit_s: float | None = None, on_point=None,
                       attempt=None) -> ContactPath:
    """Pinned compression from the admissible solution ``start`` (a BistripResult of ``problem``'s kind, on the
    same mesh) through the increasing ``shortenings``, with the strips' non-penetration imposed. ``time_limit_s``:
    no step is begun after that many seconds (the stop reason says so); ``on_point``: called with each accepted
    ContactPoint; ``attempt``: one step's solve, (model, w, d, window, activation, clearance, predicted) ->
    (w, ContactPoint) or why it was not accepted (default: the triangle-plane pairs of this module;
    ``symfold.bistrip.contact_surface.surface_attempt``: the sliding closest-point gaps)."""
    attempt = _attempt if attempt is None else attempt
    if problem.ends != "pinned" or problem.control != "shortening":
        raise SpecError("contact", "contact constraints are built for pinned ends under displacement control "
                        "(--ends pinned --shortening D)")
    parameters = problem.parameters
    width = parameters.strip_width
    window = 2.0 * width if window is None else float(window)
    activation = ACTIVATION_WIDTHS * width if activation is None else float(activation)
    clearance = CLEARANCE_WIDTHS * width
    sides = []
    for entry in start.report.get("strips", []):
        sides.append((int(entry["sigma"]), int(entry["delta"])))
    if len(sides) != 2:
        raise SpecError("start", "the starting state must carry its built strips (solve with build_strips=True)")
    model = contact_model(problem, nodes, degree, scheme, grading, tuple(sides))
    w = energy_point(start, model.nlp)
    points, stop, halvings = [], "reached", 0
    queue = [float(d) for d in shortenings]
    # halved steps resume from each accepted point: no step shorter than the first one over 2^MAX_HALVINGS
    minimum_step = (queue[1] - queue[0]) / 2 ** MAX_HALVINGS if len(queue) > 1 else 0.0
    current, previous = None, None  # the last accepted shortening, and the one before with its state
    began = time.perf_counter()
    while queue:
        if time_limit_s is not None and time.perf_counter() - began > time_limit_s:
            stop = f"stopped at shortening {current:.6g}: the time limit of {time_limit_s:g} s"
            break
        d = queue[0]
        predicted = None if previous is None else w + (w - previous[1]) * (d - current) / (current - previous[0])
        failure = attempt(model, w, d, window, activation, clearance, predicted)
        if isinstance(failure, str):
            # a step that fails or lets the strips cross is halved (from the same admissible state), at most
            # MAX_HALVINGS times in a row
            if current is None or halvings >= MAX_HALVINGS or 0.5 * (d - current) < minimum_step:
                stop = f"stopped at shortening {d:.6g}: {failure}"
                break
            queue.insert(0, 0.5 * (current + d))
            halvings += 1
            continue
        if current is not None:
            previous = (current, w)
        w, point = failure
        queue.pop(0)
        points.append(point)
        current, halvings = d, 0
        if progress is not None:
            progress(1)
        if on_point is not None:
            on_point(point)
    energies = np.array([p.energy for p in points])
    loads = np.array([p.load for p in points])
    s = np.array([p.shortening for p in points])
    check = {}
    if len(points) > 2:
        slope = np.diff(energies) / np.diff(s)
        middle = 0.5 * (loads[1:] + loads[:-1])
        check = {"max_relative_difference": float(np.max(np.abs(slope - middle)) / max(np.max(np.abs(loads)), 1e-300)),
                 "note": "dE/dd by differences of the path's energies against the mean multiplier P of each step"}
    return ContactPath(start_shortening=float(start.shortening), points=tuple(points), parameters=parameters,
                       nodes=int(nodes), degree=int(degree), window=window, activation=activation,
                       clearance=clearance, energy_check=check, stop_reason=stop,
                       note=(attempt.__doc__ or "").splitlines()[0])


def _attempt(model, w, d, window, activation, clearance, predicted=None):
    """Triangle-plane gaps (point-triangle and edge-edge pairs found before each solve): (w, ContactPoint) of one
    step, or why it was not accepted (str)."""
    try:
        w, pairs, equality, forces, gap_values, stats, updates = _solve(model, w, d, window, activation, clearance,
                                                                        predicted)
    except SolverError as failure:
        return str(failure)
    grids, _ = contact_grids(model, w)
    point = _point(model, w, d, pairs, equality, forces, gap_values, stats, updates, grids, window)
    if point.crosses:
        return (f"the strips cross there although the imposed gaps hold (smallest "
                f"{point.smallest_constraint_gap:.2g}; gap {point.gap:.3g}): a contact that the pairs found at the "
                "previous state do not cover")
    return w, point


def _point(model, w, d, pairs, equality, forces, gap_values, stats, updates, grids, window) -> ContactPoint:
    energy = float(ca.Function("energy", [model.w, model.d], [model.energy])(w, d))
    load = float(equality[-2])  # the chord constraint chord - (l0 - d) = 0: P = dE/dd is its multiplier
    active = forces > 1e-9
    stations = model.stations
    triangles = _triangles(model)
    edges = _edges(model)
    contact = tuple((float(stations[(pairs[k][2] if pairs[k][0] == 0 else edges[pairs[k][2]][0]) // POINTS_PER_RULING]),
                     float(stations[(triangles if pairs[k][0] == 0 else edges)[pairs[k][4]][0] // POINTS_PER_RULING]))
                    for k in np.flatnonzero(active))
    crosses = flanks_intersect(grids[0], grids[1]) or any(flanks_intersect(g) for g in grids)
    gaps = [surface_gap(grids[a], grids[b], stations, stations, window, crosses, 2.0 * model_width(grids)).distance
            for a, b in ((0, 1), (0, 0), (1, 1))]
    finite = [g for g in gaps if np.isfinite(g)]
    return ContactPoint(shortening=d, load=load, energy=energy, contact_force=float(np.sum(forces[active])),
                        largest_pair_force=float(np.max(forces, initial=0.0)), active_pairs=int(np.sum(active)),
                        contact_stations=contact,
                        smallest_constraint_gap=float(np.min(gap_values, initial=np.inf)),
                        smallest_multiplier=float(np.min(forces, initial=0.0)),
                        gap=min(finite) if finite else None, crosses=bool(crosses),
                        ipopt_status=str(stats["return_status"]), iterations=int(stats["iter_count"]),
                        pair_updates=int(updates))


def continue_with_contact(path, problem, *, nodes: int, degree: int = 5, scheme: str = "legendre",
                          grading: float = 0.0, step: float | None = None, progress=None,
                          time_limit_s: float | None = None, on_point=None, attempt=None) -> ContactPath:
    """From a traced pinned path's last admissible state before its first contact (``path.first_contact``) to the
    path's largest shortening, with the strips' non-penetration imposed, in steps of ``step`` (default
    ``STEP_WIDTHS`` strip widths; the last one stretched or shortened to end there)."""
    first = path.first_contact
    if not first.get("found") or not first.get("last_admissible"):
        raise SpecError("contact", "the path has no first contact to continue from (every point is admissible, or "
                        "its first point is already inadmissible)")
    parameters = problem.parameters
    start_d = float(first["last_admissible"]["end_displacement"])
    end_d = float(max(p.end_displacement for p in path.points))
    step = STEP_WIDTHS * parameters.strip_width if step is None else float(step)
    start = solve_bistrip(None, parameters=parameters, ends="pinned", shortening=start_d,
                          collocation=Collocation(intervals=nodes, degree=degree, scheme=scheme, grading=grading),
                          solver=SolverOptions(estimate_error=False))
    # the last step ends at end_d, and is between a quarter and one and a quarter steps long (the 12-interval
    # path of the degenerate pair otherwise ended on a step of 1e-4 after 29 full ones)
    count = max(int(np.ceil((end_d - start_d) / step - 0.25)), 1)
    shortenings = np.linspace(start_d, start_d + count * step, count + 1)
    shortenings[-1] = end_d
    return trace_contact_path(problem, start, shortenings, nodes=nodes, degree=degree, scheme=scheme,
                              grading=grading, progress=progress, time_limit_s=time_limit_s, on_point=on_point,
                              attempt=attempt)


__all__ = ["ContactModel", "ContactPath", "ContactPoint", "contact_grids", "contact_model", "continue_with_contact",
           "ruled_generator", "trace_contact_path"]
