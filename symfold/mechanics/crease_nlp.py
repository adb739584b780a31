"""The finite-shortening energy-minimisation NLP of the degenerate crease (Section 3), by direct collocation.

The crease of a degenerate origami on a reference curve of geodesic curvature κg(s) (two circular
arcs in the paper; any curve here, :mod:`symfold.mechanics.reference_curve`) is a space curve with
curvature κ = sqrt(κg² + κn²). Its Sadowsky energy E = ∫ D ω (1 + t²)² κn² ds (both flanks, t = cot β
the generator field) is minimised over the crease shape subject to

* the Frenet–Serret kinematics of position and frame (eq:frenet), the torsion tied to the normal
  curvature and the generator field, τ = (κg κn' − κn κg')/κ² − t κn (derivations/degenerate_crease.py);
* pinned ends free to rotate: r(0) = 0 with the reference frame at s = 0 (this removes the rigid
  motions) and the end-to-end distance |r(L)| = c0 − δy, c0 the chord of the flat curve;
* the mode: ``overlaid`` (torsion free), ``symmetric`` (τ ≡ 0, planar crease), ``circular``
  (κn constant, τ = t = 0; arcs only).

Regular unknowns: κn is a state (κn' = q a control) and t a control, so the energy density is a
polynomial and nothing is 0/0 at the flat state κn = 0. The NLP is dimensionless — arclength σ = s/L,
lengths in units of L, κ̃ = L κ, δ̃ = δy/L, Ẽ = E L/(D ω) — so that arcs from 3° to 358° and curves in
any unit are equally well scaled. κ̃g(σ) and κ̃g'(σ) at the collocation points and the chord are
parameters: one IPOPT solver per mode and mesh serves every curve and shortening.

The chord c0 in the shortening constraint is the one of the *discrete* flat state (the collocation
solution with κn = 0, :func:`flat_state`): the flat crease is then exactly feasible at δy = 0, and
the discretisation error of the flat curve's chord (which an exact c0 would divide by δy) stays out
of the load.
"""
from __future__ import annotations

import functools
import math
import sys
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from symfold import cache, validate
from symfold.errors import SolverError, SpecError
from symfold.generated import degenerate_crease as generated_kinematics
from symfold.generated import finite_width as generated_width
from symfold.generated import mechanics as generated_mechanics
from symfold.numerics import buffers
from symfold.numerics.collocation import SCHEMES, Mesh
from symfold.numerics.sparse_lu import BandedLU

MODES = ("overlaid", "symmetric", "circular")
#: The crease's position and Frenet frame, entry by entry as generated/mechanics.py names them
#: (crease_frenet_rhs), then the signed normal curvature κn: the NLP's state at each station.
FRENET_STATE = generated_mechanics.ELEMENTS["state"]
STATE = FRENET_STATE + ("normal_curvature",)
STATE_SIZE = len(STATE)
FRENET = slice(0, len(FRENET_STATE))
POSITION = slice(STATE.index("position_x"), STATE.index("position_z") + 1)
FRAME = slice(STATE.index("tangent_x"), STATE.index("binormal_z") + 1)
NORMAL_CURVATURE = STATE.index("normal_curvature")
#: r(0) = 0 with the reference frame (t, n, b) = (e1, e2, e3) at s = 0: removes the rigid motions.
START = np.array([1.0 if name in ("tangent_x", "normal_y", "binormal_z") else 0.0 for name in FRENET_STATE])
CONTROLS = {"overlaid": ("normal_curvature_derivative", "generator_cot_beta"),
            "symmetric": ("normal_curvature_derivative", "generator_cot_beta"),
            "circular": ()}
#: the finest crease meshes: at most MAX_INTERVALS intervals and intervals x degree² at most MAX_WORK, so that a
#: fixed-mesh `symfold buckle` (that mesh and its halves) takes 15-26 s of one core and 0.3-0.5 GB at the
#: limit (measured: 512 x degree 3 15 s and 0.49 GB, 56 x degree 9 26 s and 0.27 GB, 170 x degree 9 55 s;
#: 2000 x 3 took 57 s and 1.5 GB; the cost grows about as intervals x degree²; docs/buckling.md)
MAX_INTERVALS = 512
MAX_WORK = 512 * 3**2


def max_intervals(degree: int) -> int:
    """The most mesh intervals allowed at collocation degree ``degree`` (512 up to degree 3, 56 at degree 9)."""
    return min(MAX_INTERVALS, MAX_WORK // int(degree) ** 2)


def validate_intervals(intervals, degree, field: str = "intervals") -> int:
    """``intervals`` mesh intervals, 4 to max_intervals(degree) (``degree`` already checked)."""
    return validate.integer(intervals, field, low=4, high=max_intervals(degree),
                            what=f"an integer number of mesh intervals at degree {degree}")


#: The bending energy of the flanks: the narrow-strip (Sadowsky) limit, or flanks of finite width W
#: integrated exactly across (derivations/finite_width.py). With a width the generator field t is a state too
#: (its derivative t' enters the energy), with t' a third control and the control t tied to it.
ENERGIES = ("sadowsky", "finite_width")
WIDTH_STATE = STATE + ("generator_cot_beta",)
GENERATOR = WIDTH_STATE.index("generator_cot_beta")


def energy_of(width) -> str:
    """The energy model of a strip width: ``sadowsky`` for 0 (the narrow limit), ``finite_width`` above."""
    return "sadowsky" if float(width) == 0.0 else "finite_width"


def state_size(energy: str) -> int:
    return len(WIDTH_STATE) if energy == "finite_width" else STATE_SIZE


def validate_mesh(intervals, degree, scheme):
    validate.integer(degree, "degree", low=1, high=9, what="an integer collocation degree")
    validate_intervals(intervals, degree)
    validate.choice(scheme, "scheme", SCHEMES)


# ---------------------------------------------------------------------- the transcription
@functools.lru_cache(maxsize=64)
def _transcription(mode, nodes, degree, scheme, energy="sadowsky"):
    """Collocation on σ ∈ [0, 1]; parameters p = (δ̃, chord c̃0, κ̃g at the N·d points, κ̃g' there) and, for the
    ``finite_width`` energy, the strip width W̃ = W/L last."""
    unit = Mesh(intervals=int(nodes), degree=int(degree), scheme=scheme, length=1.0)
    N, d = unit.intervals, unit.degree
    points = N * d
    wide = energy == "finite_width"
    controls = CONTROLS[mode] + (("generator_cot_beta_derivative",) if wide and CONTROLS[mode] else ())
    nu = len(controls)
    size = state_size(energy)
    X_nodes = ca.SX.sym("x_nodes", size, N + 1)
    X_colloc = ca.SX.sym("x_colloc", size, points)
    U = ca.SX.sym("u", nu, points) if nu else ca.SX(0, points)
    shortening = ca.SX.sym("shortening")
    chord = ca.SX.sym("chord")
    KG = ca.SX.sym("geodesic_curvature", 1, points)
    KGP = ca.SX.sym("geodesic_curvature_derivative", 1, points)
    width = ca.SX.sym("strip_width") if wide else ca.SX(0, 1)

    x = ca.SX.sym("x", size)
    u = ca.SX.sym("u", nu) if nu else ca.SX(0, 1)
    kg, kgp, scale = ca.SX.sym("kg"), ca.SX.sym("kgp"), ca.SX.sym("scale")
    kn = x[NORMAL_CURVATURE]
    kinematics = generated_kinematics.crease_curvature_torsion()
    generator_scale = _generator_scale(mode, unit)
    if mode == "overlaid":
        q, t = u[0], u[1] / scale
        kappa, _, tau = kinematics(kg, kgp, kn, q, t)
        path = ca.SX(0, 1)
    elif mode == "symmetric":
        q, t = u[0], u[1] / scale
        kappa = kinematics(kg, kgp, kn, q, t)[0]
        tau = ca.SX(0)
        path = generated_kinematics.generator_field_residual()(kg, kgp, kn, q, 0.0, t)
    else:
        q, t = ca.SX(0), ca.SX(0)
        kappa = kinematics(kg, 0.0, kn, 0.0, 0.0)[0]
        tau = ca.SX(0)
        path = ca.SX(0, 1)
    rhs = ca.vertcat(generated_mechanics.crease_frenet_rhs()(x[FRENET], kappa, tau), q)
    if not wide:
        density = generated_mechanics.crease_energy_density()(kn, t, 1.0, 1.0)
    elif nu:  # t is the state x[GENERATOR], t' the last control, the generator control tied to the state; the
        # density per unit width (Ẽ = E L/(D W), as the narrow limit's Ẽ = E L/(D ω))
        rhs = ca.vertcat(rhs, u[2])
        path = ca.vertcat(path, u[1] - scale * x[GENERATOR])
        density = generated_width.finite_width_energy_density()(kn, x[GENERATOR], u[2], kg, width, 1.0) / width
    else:  # circular: t = t' = 0, the state t stays 0
        rhs = ca.vertcat(rhs, 0.0)
        density = generated_width.finite_width_energy_density()(kn, 0.0, 0.0, kg, width, 1.0) / width
    point = ca.Function("crease_point", [x, u, kg, kgp, scale, width], [rhs, density, path])
    F, densities, path_values = point.map(points)(X_colloc, U, KG, KGP, ca.DM(generator_scale).T, width)

    g_parts = [unit.defects(X_nodes, X_colloc, F)]
    if path_values.numel():
        g_parts.append(ca.vec(path_values))
    bounds = []  # (index in g, count, lower, upper) of inequality rows
    if wide and mode == "overlaid":
        # where κn → 0 (the pinned ends) the energy does not see the rulings, so nothing else keeps neighbouring
        # rulings apart: a ≤ CROSSING_GUARD and Q ≥ DISCRIMINANT_GUARD as inequalities at every collocation point
        admissible = generated_width.finite_width_admissibility().map(points)
        discriminant, ratio = admissible(X_colloc[GENERATOR, :], U[2, :], KG, width)
        start = sum(part.numel() for part in g_parts)
        g_parts += [ca.vec(ratio), ca.vec(discriminant)]
        bounds += [(start, points, -np.inf, generated_width.CROSSING_GUARD),
                   (start + points, points, generated_width.DISCRIMINANT_GUARD, np.inf)]
    end = X_nodes[POSITION, N]
    g_parts.append(ca.sqrt(ca.sumsqr(end)) - (chord - shortening))
    g = ca.vertcat(*g_parts)
    w = ca.vertcat(ca.vec(X_nodes), ca.vec(X_colloc), ca.vec(U))
    nw = w.shape[0]
    lbw, ubw = -np.inf * np.ones(nw), np.inf * np.ones(nw)
    lbw[FRENET] = ubw[FRENET] = START  # the first mesh point's position and frame (w starts with X_nodes[:, 0])
    if wide:  # the strip's ends are rulings perpendicular to the crease (radial ends, as the shell's): t = 0 there
        for node in ((0, N) if nu else (0,)):  # circular: t' = 0, so t(0) = 0 is all
            lbw[node * size + GENERATOR] = ubw[node * size + GENERATOR] = 0.0
    curve_parameters = ca.vertcat(chord, KG.T, KGP.T, width)
    return {"w": w, "shortening": shortening, "p": ca.vertcat(shortening, curve_parameters),
            "curve_parameters": curve_parameters, "energy": unit.integral(densities), "g": g,
            "lbw": lbw, "ubw": ubw, "controls": controls, "unit": unit, "generator_scale": generator_scale,
            "energy_model": energy, "inequalities": tuple(bounds)}


def _generator_scale(mode, unit: Mesh) -> np.ndarray:
    """The NLP's generator control is t·ŝ(σ): ŝ = sin(πσ) for the overlaid mode, whose κn vanishes at the pinned
    ends. There t acts only through t κn (torsion) and (1 + t²)² κn² (energy), so without the scale its KKT
    entries fall like κn² towards the ends and fine meshes (≥ 400 intervals) become too ill-conditioned for
    IPOPT's inertia test. A fixed diagonal change of variable: the problem and its solution are unchanged."""
    sigma = unit.collocation_stations.ravel()
    return np.sin(np.pi * sigma) if mode == "overlaid" else np.ones_like(sigma)


@functools.lru_cache(maxsize=16)
def _frenet_matrix():
    """A(κ, τ) of the linear Frenet–Serret system x' = A x (the Jacobian of the generated right-hand side)."""
    state = ca.SX.sym("state", len(FRENET_STATE))
    kappa, tau = ca.SX.sym("kappa"), ca.SX.sym("tau")
    rhs = generated_mechanics.crease_frenet_rhs()(state, kappa, tau)
    return ca.Function("frenet_matrix", [kappa, tau], [ca.densify(ca.jacobian(rhs, state))])


@functools.lru_cache(maxsize=64)
def _mapped(make, points: int) -> ca.Function:
    """The Function ``make()`` mapped over ``points`` columns (a map is built once per size, not per call)."""
    return make().map(int(points))


def flat_state(unit: Mesh, kappa, tau=None):
    """The collocation solution of the Frenet–Serret equations with curvature ``kappa`` and torsion ``tau``
    at the collocation points (numpy; the frame at σ = 0 is the reference one): (x_nodes, x_colloc) (12 rows)."""
    kappa = np.asarray(kappa, dtype=float).ravel()
    tau = np.zeros_like(kappa) if tau is None else np.asarray(tau, dtype=float).ravel()
    (matrices,) = buffers.call(_mapped(_frenet_matrix, kappa.size), kappa, tau)
    n = len(FRENET_STATE)
    matrices = matrices.reshape(n, kappa.size, n).transpose(1, 0, 2)  # CasADi stacks the mapped outputs sideways
    return unit.solve_linear(matrices, START)


# ---------------------------------------------------------------------- the problem of one curve
@dataclass(frozen=True)
class CreaseNLP:
    """The dimensionless finite-shortening NLP of one mode on one reference curve and mesh.

    ``w``, ``shortening`` (δ̃ = δy/L), ``energy`` (Ẽ = E L/(D ω)) and ``g`` are CasADi SX with the curve's
    data substituted; ``parameters`` are the curve data (chord, κ̃g, κ̃g', and W/L for a strip width W > 0)
    for the parametric solver. Physical values: s = L σ, δy = L δ̃, E = D ω Ẽ/L, P/(D ω) = (dẼ/dδ̃)/L²
    (ω = W when W > 0; ω scaled out in the narrow limit W = 0).
    """

    mode: str
    curve: object  # ReferenceCurve
    mesh: Mesh  # physical mesh on [0, L]
    unit: Mesh  # the same mesh on [0, 1]
    w: ca.SX
    shortening: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray
    lbw: np.ndarray
    ubw: np.ndarray
    shortening_constraint_index: int
    parameters: np.ndarray
    geodesic_curvature: np.ndarray  # κ̃g at the collocation points
    geodesic_curvature_derivative: np.ndarray
    flat_chord: float  # c̃0 of the discrete flat state
    generator_scale: np.ndarray = field(repr=False, default=None)  # the generator control is t·ŝ
    controls: tuple = ()
    transcription: dict = field(repr=False, default=None)  # the mesh's parametric SX (energy, g, curve parameters)
    width: float = 0.0  # strip width W in the curve's length unit (0: the narrow limit)

    @property
    def length(self) -> float:
        return float(self.curve.length)

    @property
    def energy_model(self) -> str:
        """``sadowsky`` (W = 0) or ``finite_width``."""
        return energy_of(self.width)

    @property
    def solver_key(self) -> tuple:
        """(mode, intervals, degree, scheme, energy model): what selects this problem's :func:`parametric_solver`."""
        return (self.mode, self.unit.intervals, self.unit.degree, self.unit.scheme, self.energy_model)

    @functools.cached_property
    def _substituted(self):
        # the parametric solver takes the curve data as parameters; only the path's KKT system needs the SX
        # with them substituted, so it is formed on first use (saves ~2 ms per mesh in the buckling loads)
        tr = self.transcription
        return ca.substitute([tr["energy"], tr["g"]], [tr["curve_parameters"]], [ca.DM(self.parameters)])

    @property
    def energy(self) -> ca.SX:
        """Ẽ(w) with this curve's data substituted."""
        return self._substituted[0]

    @property
    def g(self) -> ca.SX:
        """The constraints g(w, δ̃) with this curve's data substituted (the shortening's last)."""
        return self._substituted[1]

    # ------------------------------------------------------------------ unpacking
    def _split(self, w):
        w = np.asarray(w, dtype=float).ravel()
        N, d, nu = self.unit.intervals, self.unit.degree, len(self.controls)
        size = state_size(self.energy_model)
        a = size * (N + 1)
        b = a + size * N * d
        return (w[:a].reshape(N + 1, size).T, w[a:b].reshape(N * d, size).T,
                w[b:].reshape(N * d, nu).T if nu else np.zeros((0, N * d)))

    def _pack(self, x_nodes, x_colloc, u):
        if self.energy_model == "finite_width" and np.shape(x_nodes)[0] == STATE_SIZE:
            x_nodes, x_colloc, u = self._with_generator_state(x_nodes, x_colloc, u)
        parts = [np.asarray(x_nodes).T.ravel(), np.asarray(x_colloc).T.ravel()]
        if len(self.controls):
            parts.append(np.asarray(u).T.ravel())
        return np.concatenate(parts)

    def _with_generator_state(self, x_nodes, x_colloc, u):
        """The finite-width layout from the narrow one: t' by differencing the control t at the collocation
        points, the state t integrated from it (exactly on the collocation equations), the control t tied to it."""
        points = self.unit.collocation_stations.size
        if not len(self.controls):
            return (np.vstack([x_nodes, np.zeros((1, x_nodes.shape[1]))]),
                    np.vstack([x_colloc, np.zeros((1, points))]), u)
        t = np.asarray(u[1]) / self.generator_scale
        sigma = self.unit.collocation_stations.ravel()
        rate = np.gradient(t, sigma) if points > 1 else np.zeros(points)
        t_nodes, t_colloc = self.unit.solve_linear(np.zeros((points, 1, 1)), [t[0] - rate[0] * sigma[0]],
                                                   rate[None, :])
        u = np.vstack([u[0], t_colloc[0] * self.generator_scale, rate])
        t_nodes[0, [0, -1]] = 0.0  # the ends' rulings (the bounds)
        return np.vstack([x_nodes, t_nodes]), np.vstack([x_colloc, t_colloc]), u

    def admissibility(self, w) -> dict:
        """Q (≥ 0: each ruling reaches the far edge) and a (< 1: the rulings do not meet inside the flank) at
        the collocation stations (derivations/finite_width.py); empty for the narrow limit."""
        if self.energy_model != "finite_width":
            return {}
        x_nodes, x_colloc, u = self._split(w)
        points = self.unit.collocation_stations.size
        t = x_colloc[GENERATOR]
        rate = u[2] if len(self.controls) else np.zeros(points)
        width = self.width / self.length
        discriminant, ratio = (np.asarray(v).ravel() for v in generated_width.finite_width_admissibility()(
            ca.DM(t).T, ca.DM(rate).T, ca.DM(self.geodesic_curvature).T, width))
        return {"s": self.length * self.unit.collocation_stations.ravel(), "far_edge_discriminant": discriminant,
                "crossing_ratio": ratio}

    def fields(self, kn, q, t):
        """(κ̃, κ̃', τ̃) at the collocation points from κ̃n, κ̃n', t (dimensionless, generated kinematics)."""
        kinematics = _mapped(generated_kinematics.crease_curvature_torsion, np.size(kn))
        kgp = self.geodesic_curvature_derivative if self.mode != "circular" else np.zeros_like(kn)
        kappa, kappa_prime, tau = (v.ravel() for v in buffers.call(kinematics, self.geodesic_curvature, kgp, kn,
                                                                    np.broadcast_to(q, np.shape(kn)),
                                                                    np.broadcast_to(t, np.shape(kn))))
        if self.mode != "overlaid":
            tau = np.zeros_like(tau)
        return kappa, kappa_prime, tau

    def mode_fields(self, w) -> tuple[np.ndarray, np.ndarray]:
        """(κ̃n, τ̃) at the collocation points (dimensionless): what the mode-shape check of each solve reads,
        without the rest of :meth:`decode` (τ̃ ≡ 0 but for the overlaid mode, whose τ̃ alone is evaluated)."""
        _, x_colloc, u = self._split(w)
        kn = x_colloc[NORMAL_CURVATURE]
        if self.mode != "overlaid":
            return kn, np.zeros_like(kn)
        return kn, self.fields(kn, u[0], u[1] / self.generator_scale)[2]

    def decode(self, w) -> dict:
        """Crease fields at the collocation stations, in the curve's length unit, from ``w``."""
        x_nodes, x_colloc, u = self._split(w)
        L = self.length
        kn = x_colloc[NORMAL_CURVATURE]
        q = u[0] if self.controls else np.zeros_like(kn)
        t = u[1] / self.generator_scale if self.controls else np.zeros_like(kn)
        kappa, kappa_prime, tau = self.fields(kn, q, t)
        rate = u[2] if self.energy_model == "finite_width" and self.controls else np.zeros_like(kn)
        return {"s": L * self.unit.collocation_stations.ravel(), "normal_curvature": kn / L,
                "generator_cot_beta_derivative": rate / L,
                "normal_curvature_derivative": q / L**2, "torsion": tau / L, "generator_cot_beta": t,
                "curvature": kappa / L, "curvature_derivative": kappa_prime / L**2,
                "geodesic_curvature": self.geodesic_curvature / L, "crease_xyz": L * x_colloc[POSITION].T,
                "frame": x_colloc[FRAME].T.reshape(-1, 3, 3).copy(),  # rows t, n, b at each collocation station
                "s_nodes": L * self.unit.nodes, "crease_xyz_nodes": L * x_nodes[POSITION].T,
                "normal_curvature_nodes": x_nodes[NORMAL_CURVATURE] / L,
                "frame_nodes": x_nodes[FRAME].T.reshape(-1, 3, 3).copy()}

    def end_shortening(self, w) -> float:
        """δ̃ achieved by ``w``: flat chord − |r̃(1)|."""
        x_nodes, _, _ = self._split(w)
        return self.flat_chord - float(np.linalg.norm(x_nodes[POSITION, -1]))

    # ------------------------------------------------------------------ initial guess
    def initial_guess(self, shortening: float, scale: float = 1.0) -> np.ndarray:
        """A buckled crease of this mode, exactly on the collocation equations, shortened by about δ̃
        (``scale`` < 1: the same shape with a smaller amplitude, a second starting point)."""
        shortening = float(shortening)
        if not (math.isfinite(shortening) and 0.0 < shortening < self.flat_chord):
            raise SpecError("shortening", f"must lie between 0 and the chord, got {shortening!r} (units of L)")
        amplitude = math.sqrt(shortening) * (2.0 if self.mode == "circular" else 1.0)
        w, achieved = self._guess(amplitude)
        for _ in range(3):
            if not achieved > 0 or abs(shortening / achieved - 1.0) < 1e-2:
                break
            amplitude *= math.sqrt(shortening / achieved)
            w, achieved = self._guess(amplitude)
        return w if scale == 1.0 else self._guess(scale * amplitude)[0]

    def rescaled(self, w, factor: float) -> np.ndarray:
        """The crease of ``w`` with κn, κn' scaled by ``factor`` (t kept), its frame re-integrated: the guess at
        a shortening about factor² times that of ``w``, exactly on the collocation equations."""
        x_nodes, x_colloc, u = self._split(w)
        if not self.controls:  # circular: κn constant
            return self._integrated(constant=(x_nodes[NORMAL_CURVATURE:] * factor,
                                              x_colloc[NORMAL_CURVATURE:] * factor))
        return self._integrated(x_nodes[NORMAL_CURVATURE, 0] * factor, u[0] * factor, u[1] / self.generator_scale)

    def extrapolated(self, last, before, factor: float, factor_before: float) -> np.ndarray:
        """The crease 2·(``last`` rescaled by ``factor``) − (``before`` rescaled by ``factor_before``) in κn(0), κn'
        and t, its frame integrated on this problem's curve: the guess of a sweep's next point from its two
        previous ones on this mesh (linear in the swept number), exactly on the collocation equations."""
        if not self.controls:
            return self.rescaled(last, factor)
        (x_last, _, u_last), (x_before, _, u_before) = self._split(last), self._split(before)
        kn0 = 2.0 * factor * x_last[NORMAL_CURVATURE, 0] - factor_before * x_before[NORMAL_CURVATURE, 0]
        return self._integrated(kn0, 2.0 * factor * u_last[0] - factor_before * u_before[0],
                                (2.0 * u_last[1] - u_before[1]) / self.generator_scale)

    def transferred(self, source: CreaseNLP, w) -> np.ndarray:
        """The crease of ``w``, a solution of the same mode on ``source``'s mesh (the curve of this problem),
        on this mesh: κn(0), κn' and t interpolated from ``source``'s collocation polynomials and the rest
        integrated, exactly on this mesh's collocation equations (the guess for a finer mesh)."""
        x_nodes, _, u = source._split(w)
        kn0 = float(x_nodes[NORMAL_CURVATURE, 0])
        if not self.controls:  # circular: κn constant
            return self._integrated(constant=(np.full((1, self.unit.intervals + 1), kn0),
                                              np.full((1, self.unit.collocation_stations.size), kn0)))
        stations = self.unit.collocation_stations.ravel()
        q, t = source.unit.interpolate_controls(np.vstack([u[0], u[1] / source.generator_scale]), stations)
        return self._integrated(kn0, q, t)

    def _integrated(self, kn0=None, q=None, t=None, constant=None) -> np.ndarray:
        """w from κn(0), κn' and t at the collocation points, κn and the frame integrated; for the circular
        mode (no controls) from ``constant``, κn at the nodes and at the collocation points."""
        if constant is not None:
            kn_nodes, kn_colloc = constant
            q = t = np.zeros(kn_colloc.shape[1])
        else:
            kn_nodes, kn_colloc = self.unit.solve_linear(np.zeros((q.size, 1, 1)), [kn0], q[None, :])
        if self.mode == "symmetric":  # keep the planarity condition
            kn = kn_colloc[0]
            t = (self.geodesic_curvature * q - kn * self.geodesic_curvature_derivative) / (
                (self.geodesic_curvature**2 + kn**2) * kn)
        kappa, _, tau = self.fields(kn_colloc[0], q, t)
        frenet_nodes, frenet_colloc = flat_state(self.unit, kappa, tau)
        u_new = np.vstack([q, t * self.generator_scale]) if self.controls else np.zeros((0, q.size))
        return self._pack(np.vstack([frenet_nodes, kn_nodes]), np.vstack([frenet_colloc, kn_colloc]), u_new)

    def _guess(self, amplitude):
        sigma = self.unit.collocation_stations.ravel()
        x = np.pi * sigma
        if self.mode == "overlaid":  # κn vanishes at the pinned ends, t = 0
            q = amplitude * np.pi * np.cos(x)
            start = 0.0
        elif self.mode == "symmetric":
            q = amplitude * 0.5 * np.pi * np.sin(2 * x)
            start = amplitude
        else:
            q = np.zeros_like(sigma)
            start = amplitude
        points = sigma.size
        kn_nodes, kn_colloc = self.unit.solve_linear(np.zeros((points, 1, 1)), [start], q[None, :])
        kn = kn_colloc[0]
        if self.mode == "symmetric":  # t from the planarity condition t κn = (κg κn' − κn κg')/κ²
            kappa2 = self.geodesic_curvature**2 + kn**2
            t = (self.geodesic_curvature * q - kn * self.geodesic_curvature_derivative) / (kappa2 * kn)
        else:
            t = np.zeros_like(kn)
        kappa, _, tau = self.fields(kn, q, t)
        frenet_nodes, frenet_colloc = flat_state(self.unit, kappa, tau)
        x_nodes = np.vstack([frenet_nodes, kn_nodes])
        x_colloc = np.vstack([frenet_colloc, kn_colloc])
        u = np.vstack([q, t * self.generator_scale]) if self.controls else np.zeros((0, points))
        w = self._pack(x_nodes, x_colloc, u)
        return w, self.end_shortening(w)


def build_problem(mode, curve, nodes, degree=3, scheme="legendre", width=0.0) -> CreaseNLP:
    """The CreaseNLP of ``mode`` on ``curve`` (a ReferenceCurve) with ``nodes`` ≥ 2 intervals of ``degree``;
    ``width`` W > 0 (curve length unit) the finite-width energy of flanks of that width."""
    validate.choice(mode, "mode", MODES)
    validate.integer(nodes, "nodes", low=2, high=MAX_INTERVALS, what="an integer number of mesh intervals")
    if mode == "circular" and not curve.is_arc:
        raise SpecError("mode", "the circular mode (κn constant) exists only on a circular arc")
    energy = energy_of(width)
    tr = _transcription(mode, int(nodes), int(degree), scheme, energy)
    unit = tr["unit"]
    kg, kgp = curve.dimensionless(unit.collocation_stations.ravel())
    flat_nodes, _ = flat_state(unit, kg)
    flat_chord = float(np.linalg.norm(flat_nodes[POSITION, -1]))
    parameters = np.concatenate([[flat_chord], kg, kgp] + ([[float(width) / curve.length]] if width else []))
    ng = tr["g"].shape[0]
    lbg, ubg = np.zeros(ng), np.zeros(ng)
    for start, count, lower, upper in tr["inequalities"]:
        lbg[start:start + count], ubg[start:start + count] = lower, upper
    return CreaseNLP(mode=mode, curve=curve, mesh=Mesh(intervals=int(nodes), degree=int(degree), scheme=scheme,
                                                       length=curve.length),
                     unit=unit, w=tr["w"], shortening=tr["shortening"], lbg=lbg,
                     ubg=ubg, lbw=tr["lbw"].copy(), ubw=tr["ubw"].copy(), shortening_constraint_index=ng - 1,
                     parameters=parameters, geodesic_curvature=kg, geodesic_curvature_derivative=kgp,
                     flat_chord=flat_chord, generator_scale=tr["generator_scale"], controls=tr["controls"],
                     transcription=tr, width=float(width))


# ---------------------------------------------------------------------- solving
# MUMPS's default matrix scaling made the KKT factorisation of fine meshes (>~150 intervals) fail
# (Infeasible_Problem_Detected, Restoration_Failed, or an early stop at a wrong point); unscaled, the
# same meshes converge. The retry ladder of solve_shortening tries the other scaling if a solve stalls.
#: MUMPS in the approximate minimum degree order (mumps_pivot_order 0) rather than its automatic choice: the
#: same iterates (multipliers within 1e-12), each solve 1.1-1.4x faster for the overlaid mode on 8-64
#: intervals and 1.7-2x for every mode on 128, as fast otherwise (2 IPOPT iterations from the buckling
#: solver's warm starts, where MUMPS's analysis and factorisations are most of the time;
#: benchmarks/bench_ipopt_order.py)
MUMPS_ORDER = {"ipopt.mumps_pivot_order": 0}
IPOPT_OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12,
                 "ipopt.max_iter": 300, "ipopt.mumps_scaling": 0, **MUMPS_ORDER}
RETRY_OPTIONS = ({}, {"ipopt.mumps_scaling": 77}, {"ipopt.nlp_scaling_method": "none", "ipopt.mu_strategy": "adaptive"})


def _nlp(mode, nodes, degree, scheme, energy="sadowsky") -> dict:
    tr = _transcription(mode, nodes, degree, scheme, energy)
    return {"x": tr["w"], "p": tr["p"], "f": tr["energy"], "g": tr["g"]}


def _solver_options(variant: int) -> dict:
    return {"expand": True, **IPOPT_OPTIONS, **RETRY_OPTIONS[variant]}


def _solver_name(mode, nodes, degree, scheme, variant, energy):
    """Unique per NLP: what is cached by a solver's name (the compiled library, ``_KKT_ASSEMBLY``) must not
    mix two schemes or energies of one mesh (a Radau solver's KKT assembly used for a Legendre one moved its
    loads by 0.2 % and its error bars by five orders)."""
    width = "_width" if energy == "finite_width" else ""
    points = "" if scheme == "legendre" else f"_{scheme}"
    return f"crease_{mode}{width}{points}_{nodes}_{degree}_{variant}"


def in_memory_solver(mode, nodes, degree, scheme, variant=0, energy="sadowsky"):
    """The IPOPT solver built in memory (what ``symfold cache build`` compiles)."""
    return ca.nlpsol(_solver_name(mode, nodes, degree, scheme, variant, energy), "ipopt",
                     _nlp(mode, nodes, degree, scheme, energy), _solver_options(variant))


@functools.lru_cache(maxsize=48)
def parametric_solver(mode, nodes, degree, scheme, variant=0, energy="sadowsky"):
    """One IPOPT solver per mode, mesh, energy model and option variant (RETRY_OPTIONS), parameters
    p = (δ̃, curve data); from the NLP cache's compiled library when there is one (symfold.cache)."""
    key = {"mode": mode, "nodes": int(nodes), "degree": int(degree), "scheme": scheme, "variant": int(variant)}
    if energy != "sadowsky":
        key["energy"] = energy
    return cache.nlpsol(_solver_name(mode, nodes, degree, scheme, variant, energy),
                        lambda: _nlp(mode, nodes, degree, scheme, energy),
                        _solver_options(variant), key, builder="symfold.mechanics.crease_nlp:in_memory_solver")


@dataclass(frozen=True)
class ShorteningSolve:
    """One solve at a prescribed shortening δ̃ (dimensionless): energy, multiplier, residuals, the crease."""

    shortening: float
    energy: float  # Ẽ corrected to first order for the constraint violation left, Ẽ(w) + λᵀ g(w)
    multiplier: float  # λ of the shortening constraint: dẼ/dδ̃
    status: str
    iterations: int
    constraint_violation: float
    energy_error: float  # |λᵀ g(w)|: the size of that correction
    dual_infeasibility: float  # IPOPT's final ‖∇E + Jᵀλ‖∞ (unscaled)
    multiplier_error: float  # |δλ| of one KKT Newton step at the end point: the multiplier's stopping error
    attempts: int
    w: np.ndarray = field(repr=False)
    multipliers: np.ndarray = field(repr=False, default=None)
    #: dλ/dδ̃ of the shortening's multiplier (the discrete problem's parametric sensitivity, from the KKT matrix
    #: of the multiplier's Newton step), when asked for (``derivative``); else None
    multiplier_derivative: float | None = None


def _run(nlp: CreaseNLP, solver, shortening, w0, lam0=None, estimate_error: bool = True, derivative: bool = False):
    args = {"x0": w0, "p": np.concatenate([[shortening], nlp.parameters]), "lbx": nlp.lbw, "ubx": nlp.ubw,
            "lbg": nlp.lbg, "ubg": nlp.ubg, "lam_x0": 0.0, "lam_g0": 0.0 if lam0 is None else lam0}
    result, stats = _solve(solver, args)
    w = result["x"].ravel()
    g = result["g"].ravel()
    lam = result["lam_g"].ravel()
    residual = g - np.clip(g, nlp.lbg, nlp.ubg)  # inequality rows (finite widths) count only when violated
    violation = float(np.max(np.abs(residual))) if g.size else 0.0
    multiplier_error, slope = _multiplier_step(nlp, solver, args["p"], w, lam, residual, derivative) \
        if estimate_error or derivative else (float("nan"), None)
    history = stats.get("iterations") or {}
    dual = float(history["inf_du"][-1]) if history.get("inf_du") else float("nan")
    # E(w) + λᵀ g(w): the energy of the exactly feasible neighbour to first order (CasADi's λ: ∇E = −Jᵀλ)
    correction = float(lam @ residual)
    return {"w": w, "lam": lam, "energy": float(result["f"].ravel()[0]) + correction,
            "status": str(stats.get("return_status", "unknown")), "success": bool(stats.get("success", False)),
            "iterations": int(stats.get("iter_count", -1)), "violation": violation, "energy_error": abs(correction),
            "dual_infeasibility": dual, "multiplier_error": multiplier_error, "multiplier_derivative": slope}


def _solve(solver, args: dict) -> tuple[dict, dict]:
    """({output name: numpy array}, stats) of one solve: a CasADi solver through its buffer
    (symfold.numerics.buffers: no DM conversions, 1.3 ms of a 12 ms warm solve), any other callable with
    ``stats()`` (a test's wrapper) by a call."""
    if not isinstance(solver, ca.Function):
        result = solver(**args)
        return {name: np.asarray(value, dtype=float) for name, value in result.items()}, solver.stats()
    inputs = [np.broadcast_to(np.asarray(args[solver.name_in(k)], dtype=float), (solver.nnz_in(k),))
              for k in range(solver.n_in())]
    outputs, stats = buffers.call_with_stats(solver, *inputs)
    return dict(zip(solver.name_out(), outputs)), stats


def _multiplier_step(nlp: CreaseNLP, solver, p, w, lam, residual, derivative: bool = False) -> tuple:
    """(|δλ|, dλ/dδ̃): |δλ| of the shortening multiplier in one Newton step on the KKT system at IPOPT's end
    point (the first-order error its stopping tolerance leaves in the load), NaN if the KKT matrix is
    singular; with ``derivative`` also dλ/dδ̃ from the same factorisation (K [dw; dλ] = [0; −∂g/∂δ̃], the
    shortening row g = |r̃(1)| − (c̃0 − δ̃) the only one that holds δ̃), else None (and None for finite widths).

    The system is assembled by one CasADi function per solver and set of free variables
    (``_KKT_ASSEMBLY``); see ``_solve_sparse`` for its factorisation."""
    free = np.flatnonzero(~(np.isfinite(nlp.lbw) & (nlp.lbw == nlp.ubw)))
    try:
        assembly = _kkt_assembly(solver, free)
        kkt, gradient = buffers.call(assembly.function, w, p, lam)  # the matrix's nonzeros (CSC) and a column
    except (RuntimeError, ValueError):  # a solver without these functions (or of another parameter layout)
        return float("nan"), None
    rhs = -np.concatenate([gradient.ravel(), residual])
    inequality = nlp.lbg != nlp.ubg
    if np.any(inequality):  # finite widths: the Newton step on the active set (inactive inequality rows dropped)
        return _active_set_step(nlp, assembly, kkt, rhs, free.size, w, p, inequality), None
    row = free.size + nlp.shortening_constraint_index
    if derivative:
        sensitivity = np.zeros_like(rhs)
        sensitivity[row] = -1.0
        rhs = np.column_stack([rhs, sensitivity])
    try:
        # the slope enters the load itself: always SuperLU, so that it does not depend on whether this process
        # has imported SciPy (CSparse and SuperLU differ in the last bits)
        step = _solve_sparse(assembly, kkt, rhs, nlp.mode, superlu=derivative)
    except RuntimeError:  # the factorisation failed (singular KKT matrix)
        return float("nan"), None
    step = step.reshape(rhs.shape)
    if not np.all(np.isfinite(step)):
        return float("nan"), None
    return abs(float(step[row] if step.ndim == 1 else step[row, 0])), float(step[row, 1]) if derivative else None


def _active_set_step(nlp: CreaseNLP, assembly, kkt, rhs, free_count, w, p, inequality) -> float:
    """|δλ| of the shortening multiplier from the KKT system restricted to the free variables, the equality
    rows and the inequality rows at a bound (within 1e-9); NaN if that system is singular."""
    import scipy.sparse as sparse
    import scipy.sparse.linalg as sparse_linalg

    g = np.asarray(ca.Function("g", [nlp.transcription["w"], nlp.transcription["p"]],
                               [nlp.transcription["g"]])(w, p)).ravel()
    active = ~inequality | (np.abs(g - nlp.lbg) <= 1e-9) | (np.abs(g - nlp.ubg) <= 1e-9)
    keep = np.concatenate([np.arange(free_count), free_count + np.flatnonzero(active)])
    size = assembly.sparsity.size1()
    matrix = sparse.csc_matrix((kkt, assembly.indices, assembly.indptr), shape=(size, size))
    with np.errstate(all="ignore"):
        step = sparse_linalg.spsolve(matrix[keep][:, keep].tocsc(), rhs[keep])
    if not np.all(np.isfinite(step)):
        return float("nan")
    position = int(np.flatnonzero(keep == free_count + nlp.shortening_constraint_index)[0])
    return abs(float(step[position]))


#: KKT systems up to this order are factorised by CasADi's CSparse LU when SciPy is not imported yet, which
#: saves importing it (~0.2 s of a cold process); CSparse orders no columns, so larger systems (and all, once
#: SciPy is loaded) go to SciPy's SuperLU (factorise, below). Measured per factorisation
#: of the overlaid mode, CSparse vs SuperLU COLAMD (vs SuperLU banded): 442 unknowns 3.1 vs 3.7 ms, 882 (the
#: default tolerance's finest mesh) 20 vs 6 ms, 1762 unknowns 103 vs 10.5 vs 3.3 ms, 3522 0.81 s vs 27 vs 9 ms.
CSPARSE_LIMIT = 1000


@dataclass(frozen=True)
class _KKTAssembly:
    """The KKT matrix [[H, Jᵀ], [J, 0]] on the free variables and the Lagrangian's gradient as one CasADi
    function of (w, p, λ), with the matrix's fixed pattern (CSC) beside it."""

    function: ca.Function
    sparsity: ca.Sparsity
    indptr: np.ndarray
    indices: np.ndarray


_KKT_ASSEMBLY = {}


def _kkt_assembly(solver, free: np.ndarray) -> _KKTAssembly:
    key = (solver.name(), free.tobytes())
    if key not in _KKT_ASSEMBLY:
        hess, grad, jac = (solver.get_function(name) for name in ("nlp_hess_l", "nlp_grad", "nlp_jac_g"))
        w = ca.MX.sym("w", hess.size1_in(0))
        p = ca.MX.sym("p", hess.size1_in(1))
        lam = ca.MX.sym("lam", hess.size1_in(3))
        rows = free.tolist()
        hessian = ca.triu2symm(hess(w, p, 1.0, lam))[rows, rows]  # IPOPT's Hessian: the upper triangle
        jacobian = jac(w, p)[1][:, rows]
        m = jacobian.size1()
        kkt = ca.blockcat([[hessian, jacobian.T], [jacobian, ca.MX(m, m)]])
        gradient = grad(w, p, 1.0, lam)[2][rows]
        function = ca.Function("crease_kkt", [w, p, lam], [kkt, gradient])
        sparsity = function.sparsity_out(0)
        colind, row = sparsity.get_ccs()
        _KKT_ASSEMBLY[key] = _KKTAssembly(function, sparsity, np.asarray(colind), np.asarray(row))
    return _KKT_ASSEMBLY[key]


#: The modes whose KKT matrices factorise faster in the banded order (symfold.numerics.sparse_lu.BandedLU).
#: The crease NLP's KKT matrices are banded, and which order is faster depends on the mode, not on the fill
#: (measured per factorisation, COLAMD against banded, 32 intervals of degree 3 on the semicircle, the 60°
#: arcs and a 2:1 half ellipse alike): overlaid 26 against 9.5 ms, circular 5.9 against 4.4 ms, symmetric 11
#: against 42 ms although the banded factors hold 14 % fewer entries (its τ ≡ 0 leaves columns whose partial
#: pivoting scatters SuperLU's supernodes); the same on the paths' polishing steps (overlaid 11.5 against
#: 5.9 ms, symmetric 5.4 against 14.8 ms).
BANDED_MODES = ("overlaid", "circular")
#: The other modes' KKT matrices up to SYMMETRIC_ORDER_LIMIT unknowns: SuperLU in the minimum-degree order of
#: Aᵀ + A with its symmetric mode (the matrix's pattern is symmetric; partial pivoting kept, the diagonal
#: preferred on ties) factorises them faster than in COLAMD's order, the same residuals (measured per
#: factorisation, symmetric mode on the 1.3 ellipse, 4, 8, 16, 32 intervals: 0.52, 1.2, 3.7, 10.2 ms against
#: 0.78, 2.1, 5.4, 11.1 ms; benchmarks/bench_buffers.py); larger ones in COLAMD's (64 intervals, 7,234
#: unknowns: 33 ms against 49)
SYMMETRIC_ORDER = {"permc_spec": "MMD_AT_PLUS_A", "options": {"SymmetricMode": True}}
SYMMETRIC_ORDER_LIMIT = 5000


def factorise(matrix, mode: str):
    """An LU factorisation of a crease-NLP KKT ``matrix`` of ``mode`` with ``solve(rhs)``, in the order faster
    for that mode: :class:`~symfold.numerics.sparse_lu.BandedLU` for ``BANDED_MODES``, else SuperLU in
    ``SYMMETRIC_ORDER`` (COLAMD's order above ``SYMMETRIC_ORDER_LIMIT`` unknowns). RuntimeError if singular."""
    if mode in BANDED_MODES:
        return BandedLU(matrix)
    import scipy.sparse.linalg as sparse_linalg

    return sparse_linalg.splu(matrix, **(SYMMETRIC_ORDER if matrix.shape[0] <= SYMMETRIC_ORDER_LIMIT else {}))


def _solve_sparse(assembly: _KKTAssembly, values: np.ndarray, rhs: np.ndarray, mode: str,
                  superlu: bool = False) -> np.ndarray:
    """x with K x = rhs for the KKT matrix of ``assembly`` with nonzeros ``values``; RuntimeError if singular.
    SuperLU once SciPy is imported anyway or ``superlu`` (in the order faster for ``mode``,
    :func:`factorise`), else CSparse up to ``CSPARSE_LIMIT`` unknowns."""
    size = assembly.sparsity.size1()
    if size <= CSPARSE_LIMIT and "scipy.sparse.linalg" not in sys.modules and not superlu:

        return np.asarray(ca.solve(ca.DM(assembly.sparsity, values), ca.DM(rhs), "csparse")).ravel()
    import scipy.sparse as sparse

    matrix = sparse.csc_matrix((values, assembly.indices, assembly.indptr), shape=(size, size))
    return factorise(matrix, mode).solve(rhs)


def solve_shortening(nlp: CreaseNLP, shortening: float, w0=None, *, solver=None, multiplier_tolerance: float = 0.0,
                     lam0=None, retry: bool = True, estimate_error: bool = True,
                     derivative: bool = False) -> ShorteningSolve:
    """Minimise Ẽ at one shortening δ̃; accept IPOPT's result or retry, else raise SolverError.

    Accepted: Solve_Succeeded; Solved_To_Acceptable_Level when the constraint violation is below 1e-8
    and the multiplier of the shortening (the load) moves by at most ``multiplier_tolerance`` in one
    Newton step on the KKT system. Otherwise (``retry``) the solve is retried from its own end point,
    from the generic guess, with MUMPS's scaling on, with IPOPT's own NLP scaling off, and from a guess
    of half the amplitude, before failing with the last IPOPT status.

    ``estimate_error`` False skips the KKT Newton step (``multiplier_error`` NaN) unless a
    ``multiplier_tolerance`` needs it to accept a Solved_To_Acceptable_Level result.
    """
    key = nlp.solver_key
    last, attempts = None, 0
    # (solver variant, start): the given guess, IPOPT's own end point, the generic guess (if a guess was
    # given), MUMPS scaling on, IPOPT's NLP scaling off, a guess of half the amplitude
    plan = [(0, "given"), (0, "last"), (0, "cold"), (1, "given"), (2, "cold"), (0, "small")]
    if w0 is None:
        plan.remove((0, "cold"))
    if solver is not None:
        plan = [("given", "given")] + plan
    if not retry:
        plan = plan[:1]
    guesses = {"given": w0}
    for variant, start in plan:
        chosen = solver if variant == "given" else parametric_solver(*key[:4], variant, energy=key[4])
        if start == "last":
            if last is None or "w" not in last:
                continue
            guess = last["w"]
        else:
            if guesses.get(start) is None:
                guesses[start] = nlp.initial_guess(shortening, scale=0.5 if start == "small" else 1.0)
            guess = guesses[start]
        attempts += 1
        try:
            run = _run(nlp, chosen, shortening, guess, lam0 if start == "given" else None, derivative=derivative,
                       estimate_error=estimate_error or multiplier_tolerance > 0)
        except RuntimeError as error:  # CasADi evaluation errors (NaN in a guess)
            last = {"status": f"evaluation_error: {error}".splitlines()[0][:120], "iterations": -1,
                    "violation": float("nan"), "w": guess}
            continue
        ok = run["success"] and run["status"] != "Solved_To_Acceptable_Level"
        acceptable = run["status"] == "Solved_To_Acceptable_Level" and run["violation"] < 1e-8 \
            and run["multiplier_error"] <= multiplier_tolerance
        if ok or acceptable:
            return ShorteningSolve(shortening=float(shortening), energy=run["energy"],
                                   multiplier=float(run["lam"][nlp.shortening_constraint_index]),
                                   status=run["status"], iterations=run["iterations"],
                                   constraint_violation=run["violation"], energy_error=run["energy_error"],
                                   dual_infeasibility=run["dual_infeasibility"],
                                   multiplier_error=run["multiplier_error"], attempts=attempts, w=run["w"],
                                   multipliers=run["lam"], multiplier_derivative=run["multiplier_derivative"])

        last = run
    raise SolverError(f"IPOPT did not converge for the {nlp.mode} mode at shortening {shortening:.3g} (units of the "
                      f"curve length) after {attempts} attempts (max constraint violation {last['violation']:.2e})",
                      status=last["status"], iterations=last["iterations"],
                      hint="another mesh (--nodes), degree or a looser --tol")
