"""Euler buckling of the degenerate curved-crease origami as energy minimisation (Section 3.2, eq:eP1, eq:eP2).

The crease of two mirror-image reference arcs (geodesic curvature κg, arc angle θ, length θ/κg) is a
space curve with curvature κ = sqrt(κg² + κn²). Its Sadowsky energy E = ∫ D ω (1 + t²)² κn² ds (both
flanks, t = cot β the generator field) is minimised over the crease shape subject to

* the Frenet–Serret kinematics of position and frame (eq:frenet), with the torsion tied to the normal
  curvature and the generator field, τ = κg κn'/κ² − t κn (derivations/mechanics.py, regular form);
* pinned ends free to rotate: r(0) = 0 with the reference frame at s = 0 (this removes the rigid
  motions) and the end-to-end distance |r(L)| = c0 − δy, c0 = 2 sin(θ/2)/κg the reference chord;
* the mode: ``overlaid`` (torsion free), ``symmetric`` (τ ≡ 0, planar crease), ``circular``
  (κn constant, τ = t = 0).

Regular unknowns: the signed normal curvature κn is a state (κn' = q a control) and the generator field
t = cot β a control, so the energy density is a polynomial and nothing is 0/0 at the flat state κn = 0;
the torsion is eliminated (overlaid) or the generator relation t κn = κg κn'/κ² is a constraint
(symmetric). Direct collocation on :class:`symfold.mechanics.collocation.Mesh`, IPOPT with the exact Hessian.

Units inside the NLP: D ω = κg = 1, so energies are in D ω κg and the shortening in 1/κg. The
critical load P = c π D ω κg² is lim δy→0 dE/dδy, which is the multiplier λ of the shortening
constraint; E(δy) = P δy + O(δy²) and λ(δy) = P + O(δy), so 2E/δy − λ = P + O(δy²) removes the
leading bias (checked by a second solve at half the shortening).
"""
from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from symfold import validate
from symfold.errors import SolverError, SpecError
from symfold.generated import mechanics as generated_mechanics
from symfold.geometry.frenet import integrate_frenet
from symfold.mechanics.collocation import SCHEMES, Mesh
from symfold.results import Result, SolverInfo

MODES = ("overlaid", "symmetric", "circular")
#: The crease's position and Frenet frame, entry by entry as generated/mechanics.py names them
#: (crease_frenet_rhs), then the signed normal curvature κn: the NLP's state at each station.
FRENET_STATE = generated_mechanics.ELEMENTS["state"]
STATE = FRENET_STATE + ("normal_curvature",)
STATE_SIZE = len(STATE)
FRENET = slice(0, len(FRENET_STATE))  # the state entries crease_frenet_rhs integrates
POSITION = slice(STATE.index("position_x"), STATE.index("position_z") + 1)
FRAME = slice(STATE.index("tangent_x"), STATE.index("binormal_z") + 1)
NORMAL_CURVATURE = STATE.index("normal_curvature")
#: r(0) = 0 with the reference frame (t, n, b) = (e1, e2, e3) at s = 0: removes the rigid motions.
START = np.array([1.0 if name in ("tangent_x", "normal_y", "binormal_z") else 0.0 for name in FRENET_STATE])
DEFAULT_NODES = 40
DEFAULT_RELATIVE_SHORTENING = 5e-4  # δy / reference chord (δy = 1e-3/κg for the semicircle)


def _validate(mode, arc_angle_deg, nodes, degree, scheme):
    """The checked arc angle (degrees); SpecError naming the first bad argument."""
    validate.choice(mode, "mode", MODES)
    angle = validate.arc_angle(arc_angle_deg)
    validate.integer(nodes, "nodes", low=4, high=5000, what="an integer number of mesh intervals")
    validate.integer(degree, "degree", low=1, high=9, what="an integer collocation degree")
    validate.choice(scheme, "scheme", SCHEMES)
    return angle


def reference_chord(arc_angle_deg: float) -> float:
    """Chord 2 sin(θ/2)/κg of the reference arc (κg = 1)."""
    return 2.0 * math.sin(math.radians(arc_angle_deg) / 2.0)


@dataclass(frozen=True)
class CreaseNLP:
    """The finite-shortening energy-minimisation NLP of one mode (no small-deformation simplification)."""

    mode: str
    arc_angle_deg: float
    mesh: Mesh
    w: ca.SX
    shortening: ca.SX
    energy: ca.SX
    g: ca.SX
    lbg: np.ndarray
    ubg: np.ndarray
    lbw: np.ndarray
    ubw: np.ndarray
    shortening_constraint_index: int
    controls: tuple = ()
    layout: dict = field(default_factory=dict, repr=False)

    # ------------------------------------------------------------------ unpacking
    def _split(self, w):
        w = np.asarray(w, dtype=float).ravel()
        N, d, nu = self.mesh.intervals, self.mesh.degree, len(self.controls)
        a = STATE_SIZE * (N + 1)
        b = a + STATE_SIZE * N * d
        x_nodes = w[:a].reshape(N + 1, STATE_SIZE).T
        x_colloc = w[a:b].reshape(N * d, STATE_SIZE).T
        u = w[b:].reshape(N * d, nu).T if nu else np.zeros((0, N * d))
        return x_nodes, x_colloc, u

    def _pack(self, x_nodes, x_colloc, u):
        parts = [np.asarray(x_nodes).T.ravel(), np.asarray(x_colloc).T.ravel()]
        if len(self.controls):
            parts.append(np.asarray(u).T.ravel())
        return np.concatenate(parts)

    def decode(self, w) -> dict:
        """Crease fields at the collocation stations (and the states at the mesh points) from ``w``."""
        x_nodes, x_colloc, u = self._split(w)
        s = self.mesh.collocation_stations.ravel()
        kn = x_colloc[NORMAL_CURVATURE]
        q = u[0] if "normal_curvature_derivative" in self.controls else np.zeros_like(kn)
        t = u[1] if "generator_cot_beta" in self.controls else np.zeros_like(kn)
        if self.mode == "overlaid":
            kappa, tau = _curvature_torsion_numeric(kn, q, t)
        else:
            kappa = np.sqrt(1.0 + kn**2)
            tau = np.zeros_like(kn)
        return {
            "s": s,
            "normal_curvature": kn,
            "normal_curvature_derivative": q,
            "torsion": tau,
            "generator_cot_beta": t,
            "curvature": kappa,
            "crease_xyz": x_colloc[POSITION].T.copy(),
            "s_nodes": self.mesh.nodes,
            "crease_xyz_nodes": x_nodes[POSITION].T.copy(),
            "normal_curvature_nodes": x_nodes[NORMAL_CURVATURE].copy(),
            "frame_nodes": x_nodes[FRAME].T.reshape(-1, 3, 3).copy(),
        }

    # ------------------------------------------------------------------ initial guess
    def initial_guess(self, shortening: float) -> np.ndarray:
        """A buckled guess of this mode whose end shortening is close to ``shortening``."""
        shortening = float(shortening)
        if not (math.isfinite(shortening) and 0.0 < shortening < reference_chord(self.arc_angle_deg)):
            raise SpecError("shortening", f"must lie between 0 and the reference chord, got {shortening!r}")
        amplitude = 0.5 * math.sqrt(shortening)
        w = None
        for _ in range(3):
            w, achieved = self._guess_with_amplitude(amplitude)
            if achieved <= 0:
                break
            ratio = shortening / achieved
            amplitude *= math.sqrt(ratio)
            if abs(ratio - 1.0) < 2e-2:
                break
        return w

    def _guess_with_amplitude(self, amplitude):
        mesh = self.mesh
        L = mesh.length
        s_nodes = mesh.nodes
        s_colloc = mesh.collocation_stations.ravel()

        def profile(s):
            x = np.pi * s / L
            if self.mode == "overlaid":
                return amplitude * np.sin(x), amplitude * np.pi / L * np.cos(x), np.zeros_like(s)
            if self.mode == "symmetric":
                kn = amplitude * (1.0 + 0.5 * np.sin(x) ** 2)
                q = amplitude * 0.5 * np.pi / L * np.sin(2 * x)
                return kn, q, q / ((1.0 + kn**2) * kn)
            return amplitude * np.ones_like(s), np.zeros_like(s), np.zeros_like(s)

        # the crease of the profile (κ, τ from the generated kinematics) through every mesh and
        # collocation station, by the shared Frenet–Serret integrator
        stations = np.unique(np.concatenate([s_nodes, s_colloc]))

        def curvature_torsion(s):
            kn, q, t = profile(np.asarray(s, dtype=float))
            if self.mode != "overlaid":
                q, t = np.zeros_like(kn), np.zeros_like(kn)
            kappa, tau = _curvature_torsion_numeric(kn, q, t)
            return kappa, (tau if self.mode == "overlaid" else np.zeros_like(kn))

        curve = integrate_frenet(stations, lambda s: curvature_torsion(s)[0], lambda s: curvature_torsion(s)[1],
                                 method="exponential", substeps=2)
        columns = {f"{vector}_{axis}": getattr(curve, vector)[:, k] for k, axis in enumerate("xyz")
                   for vector in ("position", "tangent", "normal", "binormal")}
        geometry = np.stack([columns[name] for name in FRENET_STATE], axis=1)
        row = {float(si): k for k, si in enumerate(stations)}

        def states(s):
            kn, q, t = profile(s)
            geo = geometry[[row[float(si)] for si in s]].T
            return np.vstack([geo, kn[None, :]]), q, t

        x_nodes, _, _ = states(s_nodes)
        x_colloc, q, t = states(s_colloc)
        u = []
        if "normal_curvature_derivative" in self.controls:
            u.append(q)
        if "generator_cot_beta" in self.controls:
            u.append(t)
        u = np.vstack(u) if u else np.zeros((0, s_colloc.size))
        end = x_nodes[POSITION, -1]
        achieved = reference_chord(self.arc_angle_deg) - float(np.linalg.norm(end))
        return self._pack(x_nodes, x_colloc, u), achieved


def _curvature_torsion_numeric(kn, q, t):
    fn = generated_mechanics.crease_curvature_torsion()
    kappa, tau = fn(1.0, ca.DM(kn).T, ca.DM(q).T, ca.DM(t).T)
    return np.asarray(kappa).ravel(), np.asarray(tau).ravel()


CONTROLS = {"overlaid": ("normal_curvature_derivative", "generator_cot_beta"),
            "symmetric": ("normal_curvature_derivative", "generator_cot_beta"),
            "circular": ()}


@functools.lru_cache(maxsize=64)
def _transcription(mode, nodes, degree, scheme):
    """Collocation transcription on the unit interval σ = s/L with the arc angle θ = κg L a parameter."""
    gen = generated_mechanics
    unit = Mesh(intervals=int(nodes), degree=int(degree), scheme=scheme, length=1.0)
    N, d = unit.intervals, unit.degree
    controls = CONTROLS[mode]
    nu = len(controls)

    X_nodes = ca.SX.sym("x_nodes", STATE_SIZE, N + 1)
    X_colloc = ca.SX.sym("x_colloc", STATE_SIZE, N * d)
    U = ca.SX.sym("u", nu, N * d) if nu else ca.SX(0, N * d)
    shortening = ca.SX.sym("shortening")
    theta = ca.SX.sym("arc_angle")  # radians; the arc length is θ/κg with κg = 1

    # per-point right-hand side, energy density and path constraint, mapped over the collocation points
    x = ca.SX.sym("x", STATE_SIZE)
    u = ca.SX.sym("u", nu) if nu else ca.SX(0, 1)
    kn = x[NORMAL_CURVATURE]
    density_fn = gen.crease_energy_density()
    frenet_fn = gen.crease_frenet_rhs()
    if mode == "overlaid":
        q, t = u[0], u[1]
        kappa, tau = gen.crease_curvature_torsion()(1.0, kn, q, t)
        path = ca.SX(0, 1)
    elif mode == "symmetric":
        q, t = u[0], u[1]
        kappa, _ = gen.crease_curvature_torsion()(1.0, kn, q, t)
        tau = ca.SX(0)
        path = gen.generator_field_residual()(1.0, kn, q, 0.0, t)
    else:
        q, t = ca.SX(0), ca.SX(0)
        kappa, _ = gen.crease_curvature_torsion()(1.0, kn, 0.0, 0.0)
        tau = ca.SX(0)
        path = ca.SX(0, 1)
    rhs = ca.vertcat(frenet_fn(x[FRENET], kappa, tau), q)
    point = ca.Function("crease_point", [x, u], [rhs, density_fn(kn, t, 1.0, 1.0), path])
    F, density, path_values = point.map(N * d)(X_colloc, U)

    defects = unit.defects(X_nodes, X_colloc, theta * F)  # dx/dσ = θ dx/ds
    energy = theta * unit.integral(density)
    end = X_nodes[POSITION, N]
    chord = 2.0 * ca.sin(theta / 2.0)
    shortening_row = ca.sqrt(ca.sumsqr(end)) - (chord - shortening)

    g_parts = [defects]
    if path_values.numel():
        g_parts.append(ca.vec(path_values))
    g_parts.append(shortening_row)
    g = ca.vertcat(*g_parts)
    w = ca.vertcat(ca.vec(X_nodes), ca.vec(X_colloc), ca.vec(U))
    nw = w.shape[0]
    lbw = -np.inf * np.ones(nw)
    ubw = np.inf * np.ones(nw)
    lbw[FRENET] = START  # the first mesh point's position and frame (w starts with X_nodes[:, 0])
    ubw[FRENET] = START
    layout = {"nodes": (0, STATE_SIZE * (N + 1)),
              "colloc": (STATE_SIZE * (N + 1), STATE_SIZE * (N + 1 + N * d)),
              "controls": (STATE_SIZE * (N + 1 + N * d), nw)}
    return {"w": w, "shortening": shortening, "theta": theta, "energy": energy, "g": g, "lbw": lbw,
            "ubw": ubw, "controls": controls, "layout": layout}


def build_crease_nlp(mode, arc_angle_deg=180.0, nodes=DEFAULT_NODES, degree=3, scheme="legendre") -> CreaseNLP:
    """Transcribe the buckling problem of ``mode`` by direct collocation (``nodes`` mesh intervals)."""
    angle = _validate(mode, arc_angle_deg, nodes, degree, scheme)
    tr = _transcription(mode, int(nodes), int(degree), scheme)
    theta = math.radians(angle)
    energy, g = ca.substitute([tr["energy"], tr["g"]], [tr["theta"]], [ca.SX(theta)])
    mesh = Mesh(intervals=int(nodes), degree=int(degree), scheme=scheme, length=theta)
    ng = g.shape[0]
    return CreaseNLP(mode=mode, arc_angle_deg=angle, mesh=mesh, w=tr["w"], shortening=tr["shortening"],
                     energy=energy, g=g, lbg=np.zeros(ng), ubg=np.zeros(ng), lbw=tr["lbw"].copy(),
                     ubw=tr["ubw"].copy(), shortening_constraint_index=ng - 1, controls=tr["controls"],
                     layout=dict(tr["layout"]))


# ---------------------------------------------------------------------- solving
# MUMPS's default matrix scaling makes the KKT factorisation of fine meshes (>~150 intervals) fail
# (IPOPT then reports Infeasible_Problem_Detected / Restoration_Failed, or stops early at a wrong
# point); unscaled, the same meshes converge in ~12 iterations (tests/test_buckling.py, fine meshes).
IPOPT_OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12,
                 "ipopt.max_iter": 200, "ipopt.mumps_scaling": 0}


@functools.lru_cache(maxsize=32)
def _parametric_solver(mode, nodes, degree, scheme):
    """One IPOPT solver per mode and mesh, with parameters p = (shortening, arc angle in radians)."""
    tr = _transcription(mode, nodes, degree, scheme)
    return ca.nlpsol(f"buckling_{mode}", "ipopt",
                     {"x": tr["w"], "p": ca.vertcat(tr["shortening"], tr["theta"]), "f": tr["energy"], "g": tr["g"]},
                     {"expand": True, **IPOPT_OPTIONS})


class _AngleSolver:
    """The parametric solver seen as a solver of one arc angle's CreaseNLP (p = shortening)."""

    def __init__(self, solver, theta):
        self._solver, self._theta = solver, theta

    def __call__(self, **kwargs):
        kwargs["p"] = ca.vertcat(kwargs["p"], self._theta)
        return self._solver(**kwargs)

    def stats(self):
        return self._solver.stats()


@functools.lru_cache(maxsize=128)
def _cached_problem(mode, arc_angle_deg, nodes, degree, scheme):
    nlp = _light_nlp(mode, arc_angle_deg, nodes, degree, scheme)
    return nlp, _AngleSolver(_parametric_solver(mode, nodes, degree, scheme), math.radians(arc_angle_deg))


def _light_nlp(mode, arc_angle_deg, nodes, degree, scheme) -> CreaseNLP:
    """A CreaseNLP for decoding and initial guesses, sharing the parametric transcription's symbols."""
    angle = _validate(mode, arc_angle_deg, nodes, degree, scheme)
    tr = _transcription(mode, int(nodes), int(degree), scheme)
    ng = tr["g"].shape[0]
    mesh = Mesh(intervals=int(nodes), degree=int(degree), scheme=scheme, length=math.radians(angle))
    return CreaseNLP(mode=mode, arc_angle_deg=angle, mesh=mesh, w=tr["w"], shortening=tr["shortening"],
                     energy=tr["energy"], g=tr["g"], lbg=np.zeros(ng), ubg=np.zeros(ng), lbw=tr["lbw"],
                     ubw=tr["ubw"], shortening_constraint_index=ng - 1, controls=tr["controls"],
                     layout=dict(tr["layout"]))


@dataclass(frozen=True)
class ShorteningSolve:
    """One solve at a prescribed shortening: energy, multiplier, and the decoded crease."""

    shortening: float
    energy: float
    multiplier: float
    status: str
    iterations: int
    constraint_violation: float
    w: np.ndarray = field(repr=False)


def solve_shortening(nlp: CreaseNLP, solver, shortening: float, w0=None) -> ShorteningSolve:
    """Minimise the energy at one end shortening; raise SolverError unless IPOPT converged."""
    w0 = nlp.initial_guess(shortening) if w0 is None else w0
    result = solver(x0=w0, p=shortening, lbx=nlp.lbw, ubx=nlp.ubw, lbg=nlp.lbg, ubg=nlp.ubg)
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    iterations = int(stats.get("iter_count", -1))
    w = np.asarray(result["x"]).ravel()
    g = np.asarray(result["g"]).ravel()
    violation = float(np.max(np.abs(g - nlp.lbg))) if g.size else 0.0
    if not stats.get("success", False) or violation > 1e-8:
        raise SolverError(f"IPOPT did not converge for the {nlp.mode} mode at shortening {shortening:g} "
                          f"(max constraint violation {violation:.2e})", status=status, iterations=iterations,
                          hint="more nodes (--nodes), a smaller shortening, or another scheme/degree")
    return ShorteningSolve(shortening=float(shortening), energy=float(result["f"]),
                           multiplier=float(np.asarray(result["lam_g"]).ravel()[nlp.shortening_constraint_index]),
                           status=status, iterations=iterations, constraint_violation=violation, w=w)


def load_estimate(solve: ShorteningSolve) -> float:
    """P ≈ 2E/δy − λ: E = Pδy + O(δy²) and λ = dE/dδy = P + O(δy) cancel the first-order bias."""
    return 2.0 * solve.energy / solve.shortening - solve.multiplier


@dataclass(frozen=True)
class BucklingResult(Result):
    """Critical load P = c π D ω κg² of one mode, the crease at buckling and how the solve went."""

    mode: str
    arc_angle_deg: float
    load_coefficient: float
    s: np.ndarray
    normal_curvature: np.ndarray
    torsion: np.ndarray
    generator_cot_beta: np.ndarray
    curvature: np.ndarray
    crease_xyz: np.ndarray
    shortening: float
    energy_ratio_coefficient: float
    multiplier_coefficient: float
    solver: SolverInfo


def _order(scheme, degree):
    return 2 * degree if scheme == "legendre" else 2 * degree - 1


def _check_mode_shape(nlp: CreaseNLP, decoded: dict, solve: ShorteningSolve | None = None):
    """Reject solutions that are not a buckled crease of the requested mode."""
    if solve is not None:
        ratio = solve.energy / solve.shortening
        # E = Pδy + O(δy²) and λ = P + O(δy): a physical branch has E/δy ≈ λ > 0; a spurious
        # zero-energy mode of the discretisation (κn vanishing at every quadrature point) has neither
        if not (ratio > 1e-6 and abs(solve.multiplier - ratio) <= 0.05 * ratio):
            raise SolverError(f"the {nlp.mode} solve converged to a non-physical state (E/δy = {ratio:.3g}, "
                              f"multiplier {solve.multiplier:.3g})", status="invalid_mode_shape",
                              hint="the Gauss-Legendre scheme (Radau quadrature misses the end value of the "
                                   "normal curvature), more nodes, or a smaller shortening")
    kn = decoded["normal_curvature"]
    amplitude = float(np.max(np.abs(kn)))
    if not np.all(np.isfinite(kn)) or amplitude <= 0:
        raise SolverError(f"the {nlp.mode} solve returned no buckled crease", status="invalid_mode_shape",
                          hint="a smaller shortening or more nodes")
    if nlp.mode == "overlaid" and float(np.max(np.abs(decoded["torsion"]))) < 1e-3 * amplitude:
        raise SolverError("the overlaid solve converged to a torsion-free (planar) crease", status="invalid_mode_shape",
                          hint="another initial guess or more nodes")
    if nlp.mode == "circular" and float(np.ptp(kn)) > 1e-8 * amplitude:
        raise SolverError("the circular solve has a non-constant normal curvature", status="invalid_mode_shape")


def critical_load(mode, arc_angle_deg=180.0, nodes=DEFAULT_NODES, degree=3, scheme="legendre",
                  shortening=None, estimate_error=True) -> BucklingResult:
    """Critical load coefficient c (P = c π D ω κg²) of ``mode`` (eq:eP1, eq:eP2): lim δy→0 dE/dδy.

    Solves at ``shortening`` (default 5·10⁻⁴ of the reference chord) and at half of it (the bias of
    2E/δy − λ is O(δy²)); with
    ``estimate_error`` also on a mesh of half the intervals, for the discretisation error of c.
    """
    angle = _validate(mode, arc_angle_deg, nodes, degree, scheme)
    if shortening is None:
        shortening = DEFAULT_RELATIVE_SHORTENING * reference_chord(angle)
    try:
        shortening = float(shortening)
    except (TypeError, ValueError):
        raise SpecError("shortening", f"must be a number (units 1/κg), got {shortening!r}") from None
    if not (math.isfinite(shortening) and 0.0 < shortening <= 0.05 * reference_chord(angle)):
        raise SpecError("shortening", f"must be positive and at most 5% of the reference chord, got {shortening!r}")
    start = time.perf_counter()
    nlp, solver = _cached_problem(mode, angle, int(nodes), int(degree), scheme)
    first = solve_shortening(nlp, solver, shortening)
    half = solve_shortening(nlp, solver, shortening / 2.0, w0=None)
    iterations = first.iterations + half.iterations
    c_first = load_estimate(first) / math.pi
    c_half = load_estimate(half) / math.pi
    # 2E/δy − λ = P + O(δy²): extrapolate the two shortenings in δy²
    c = (4.0 * c_half - c_first) / 3.0
    shortening_bias = abs(c_half - c_first) / 3.0
    discretisation = None
    coarse_c = None
    if estimate_error and nodes >= 8:
        coarse_nlp, coarse_solver = _cached_problem(mode, angle, int(nodes) // 2, int(degree), scheme)
        coarse = solve_shortening(coarse_nlp, coarse_solver, shortening / 2.0)
        _check_mode_shape(coarse_nlp, coarse_nlp.decode(coarse.w), coarse)
        iterations += coarse.iterations
        coarse_c = load_estimate(coarse) / math.pi
        p = _order(scheme, degree)
        discretisation = abs(c_half - coarse_c) / (2.0 ** p - 1.0)
    decoded = nlp.decode(first.w)
    _check_mode_shape(nlp, decoded, first)
    _check_mode_shape(nlp, nlp.decode(half.w), half)
    wall = time.perf_counter() - start
    extra = {"degree": int(degree), "scheme": scheme, "mesh_intervals": int(nodes),
             "shortening_bias_estimate": shortening_bias,
             "discretisation_error_estimate": discretisation,
             "coarse_mesh_load_coefficient": coarse_c,
             "constraint_violation": max(first.constraint_violation, half.constraint_violation),
             "load_coefficient_at_shortening": c_first, "load_coefficient_at_half_shortening": c_half}
    info = SolverInfo(status=first.status, success=True, iterations=iterations, wall_time_s=wall,
                      nodes=int(nodes), extra=extra)
    return BucklingResult(mode=mode, arc_angle_deg=angle, load_coefficient=c, s=decoded["s"],
                          normal_curvature=decoded["normal_curvature"], torsion=decoded["torsion"],
                          generator_cot_beta=decoded["generator_cot_beta"], curvature=decoded["curvature"],
                          crease_xyz=decoded["crease_xyz"], shortening=shortening,
                          energy_ratio_coefficient=first.energy / shortening / math.pi,
                          multiplier_coefficient=first.multiplier / math.pi, solver=info)


def critical_loads(modes, arc_angle_deg: float = 180.0, nodes: int | None = None) -> dict:
    """{mode: c} of :func:`critical_load` for several modes, leaving out any mode whose solve fails
    (for marks on a plot, where one failed mode must not sink the figure)."""
    from symfold.errors import SymfoldError

    out = {}
    options = {} if nodes is None else {"nodes": nodes}
    for mode in modes:
        try:
            out[mode] = float(critical_load(mode, arc_angle_deg, **options).load_coefficient)
        except SymfoldError:
            continue
    return out
