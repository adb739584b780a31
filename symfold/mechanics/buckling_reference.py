"""Independent cross-check of the symmetric buckling mode: the reduced BVP (eq:em2_simple, as derived) by scipy.

With D ω = κg = 1 the derived reduced equation of the planar (symmetric) mode is

    1 − 2t² − 3t⁴ − 2(1 + 3t²) t' = (P/2) (cos(s − θ/2) − cos(θ/2)),   t(0) = t(θ) = 0,

a first-order equation for the generator field t with the load P = c π as eigenvalue (its right-hand
side is emitted to generated/mechanics.py). The crease then has κn ∝ exp(∫ t ds), and the load also
follows from energy over shortening, E/δy = ∫ (1 + t²)² κn² ds / ∫ lever · κn²/2 ds, which checks the
eigenvalue against the energy route.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.integrate import cumulative_trapezoid, solve_bvp

from symfold import validate
from symfold.errors import SolverError
from symfold.generated import degenerate_crease as generated_kinematics
from symfold.generated import mechanics as generated_mechanics
from symfold.generated import small_deformation as generated_small_deformation
from symfold.geometry.frenet import integrate_frenet
from symfold.results import Result, SolverInfo


@dataclass(frozen=True)
class ReducedSymmetricResult(Result):
    """Load coefficient of the symmetric mode from the reduced BVP, by eigenvalue and by E/δy."""

    arc_angle_deg: float
    load_coefficient: float
    energy_ratio_coefficient: float
    s: np.ndarray
    generator_cot_beta: np.ndarray
    normal_curvature_shape: np.ndarray
    solver: SolverInfo



def solve_reduced_symmetric(arc_angle_deg=180.0, tol=1e-10, initial_mesh=60) -> ReducedSymmetricResult:
    """Solve the reduced symmetric-mode BVP with scipy.integrate.solve_bvp (eq:em2_simple, derived)."""
    angle = validate.arc_angle(arc_angle_deg)
    theta = math.radians(angle)
    rhs_fn = generated_small_deformation.symmetric_reduced_rhs()
    lever_fn = generated_small_deformation.chord_lever_arm()
    circular = float(generated_small_deformation.circular_load_coefficient()(theta))
    start = time.perf_counter()

    def rhs(s, y, p):
        out = rhs_fn(ca.DM(s).T, ca.DM(y[0]).T, p[0], theta)
        return np.asarray(out).reshape(1, -1)

    def bc(ya, yb, p):
        return np.array([ya[0], yb[0]])

    s0 = np.linspace(0.0, theta, initial_mesh)
    y0 = np.zeros((1, s0.size))
    sol = solve_bvp(rhs, bc, s0, y0, p=[circular], tol=tol, max_nodes=200000)
    wall = time.perf_counter() - start
    if sol.status != 0:
        raise SolverError("solve_bvp did not converge for the reduced symmetric-mode equation", status=str(sol.status),
                          hint="a looser tol or a finer initial mesh")
    s = np.linspace(0.0, theta, 4001)
    t = sol.sol(s)[0]
    log_kn = cumulative_trapezoid(t, s, initial=0.0)
    kn2 = np.exp(2.0 * (log_kn - log_kn.max()))
    lever = np.asarray(lever_fn(ca.DM(s).T, theta)).ravel()
    energy = np.trapezoid((1.0 + t**2) ** 2 * kn2, s)
    shortening = np.trapezoid(lever * kn2 / 2.0, s)
    return ReducedSymmetricResult(arc_angle_deg=angle, load_coefficient=float(sol.p[0]),
                                  energy_ratio_coefficient=float(energy / shortening / math.pi), s=s,
                                  generator_cot_beta=t, normal_curvature_shape=np.sqrt(kn2),
                                  solver=SolverInfo(status=str(sol.message), success=True, iterations=int(sol.niter),
                                                    wall_time_s=wall, nodes=int(sol.x.size),
                                                    extra={"method": "scipy solve_bvp", "tol": tol}))


# ---------------------------------------------------------------------- trial-shape check (any mode)
@dataclass(frozen=True)
class TrialShapeResult(Result):
    """E/δy of a prescribed crease shape at small amplitude: an upper bound of the critical load."""

    arc_angle_deg: float
    load_coefficient_upper_bound: float
    ratios: tuple
    amplitudes: tuple
    wall_time_s: float



def trial_shape_load(shape, generator, arc_angle_deg=180.0, amplitudes=(0.02, 0.01)) -> TrialShapeResult:
    """E/δy of the crease κn = A·shape(s), t = generator(s), extrapolated to A → 0 (A², A⁴ terms).

    ``shape`` and ``generator`` are callables of arclength (κg = 1) returning value and, with
    ``nu=1``, derivative (e.g. scipy CubicSpline). The torsion is τ = κg κn'/κ² − t κn (overlaid
    kinematics); ``generator=None`` is the planar crease (τ = 0, t = κg κn'/(κ² κn), the symmetric
    and circular modes). The crease is integrated
    by the shared Frenet–Serret integrator (adaptive DOP853), the energy by adaptive quadrature; the
    shortening is c0 − |r(L)|. Every admissible shape gives E/δy ≥ P (the minimum over shapes), so this is
    an independent upper bound of the load the optimisation finds.
    """
    from scipy.integrate import simpson

    angle = float(arc_angle_deg)
    theta = math.radians(angle)
    gen = generated_mechanics
    ct = generated_kinematics.crease_curvature_torsion()
    density = gen.crease_energy_density()
    chord = 2.0 * math.sin(theta / 2.0)
    start = time.perf_counter()
    ratios = []
    stations = np.linspace(0.0, theta, 8001)
    shape_values = np.asarray(shape(stations), dtype=float)
    shape_slope = np.asarray(shape(stations, 1), dtype=float)
    for A in amplitudes:
        kn, q = A * shape_values, A * shape_slope
        if generator is None:
            kappa = np.sqrt(1.0 + kn**2)
            tau = np.zeros_like(kn)
            t = q / (kappa**2 * kn)
        else:
            t = np.asarray(generator(stations), dtype=float)
            kappa, _, tau = (np.asarray(x).ravel() for x in ct(1.0, 0.0, ca.DM(kn).T, ca.DM(q).T, ca.DM(t).T))
        curve = integrate_frenet(stations, kappa, tau, rtol=1e-11, atol=1e-14)
        shortening = chord - float(np.linalg.norm(curve.position[-1]))
        values = np.asarray(density(ca.DM(kn).T, ca.DM(t).T, 1.0, 1.0)).ravel()
        energy = simpson(values, x=stations)
        ratios.append(float(energy / shortening / math.pi))
    a1, a2 = amplitudes[0] ** 2, amplitudes[1] ** 2
    extrapolated = (a1 * ratios[1] - a2 * ratios[0]) / (a1 - a2)  # R(A) = P + c A² + O(A⁴)
    return TrialShapeResult(arc_angle_deg=angle, load_coefficient_upper_bound=float(extrapolated),
                            ratios=tuple(ratios), amplitudes=tuple(amplitudes),
                            wall_time_s=time.perf_counter() - start)


# ---------------------------------------------------------------------- linearised overlaid problem
@dataclass(frozen=True)
class LinearisedResult(Result):
    """Critical load from the small-amplitude (second-variation) eigenproblem on a uniform grid."""

    arc_angle_deg: float
    load_coefficient: float
    grid_points: tuple
    values: tuple
    generator_coefficients: tuple
    s: np.ndarray
    normal_curvature_shape: np.ndarray
    generator_cot_beta: np.ndarray
    wall_time_s: float



def _linearised_matrices(theta, points):
    """Grid operators of the small-amplitude problem (second-order finite differences, trapezoid rule)."""
    s = np.linspace(0.0, theta, points)
    h = s[1] - s[0]
    weights = np.full(points, h)
    weights[[0, -1]] = h / 2
    cumulative = np.zeros((points, points))  # (T f)_i = ∫0^s_i f by the trapezoid rule
    for i in range(1, points):
        cumulative[i, :i + 1] = h
        cumulative[i, 0] = cumulative[i, i] = h / 2
    sin, cos = np.sin(s), np.cos(s)
    # ζ'' + ζ = w = k' − t k, ζ(0) = ζ'(0) = 0, by variation of constants with k' integrated by parts
    # (no differentiation of k, so no grid-scale null space):
    #   ζ  = −sin s k(0) + ∫0^s cos(s−σ) k dσ − ∫0^s sin(s−σ) t k dσ
    #   ζ' = k(s) − cos s k(0) − ∫0^s sin(s−σ) k dσ − ∫0^s cos(s−σ) t k dσ
    sin_kernel = sin[:, None] * cumulative * cos[None, :] - cos[:, None] * cumulative * sin[None, :]
    cos_kernel = cos[:, None] * cumulative * cos[None, :] + sin[:, None] * cumulative * sin[None, :]
    first = np.zeros((points, points))
    first[:, 0] = 1.0
    zeta_k = -sin[:, None] * first + cos_kernel
    zeta_prime_k = np.eye(points) - cos[:, None] * first - sin_kernel
    density = generated_small_deformation.second_order_shortening_density()
    row = ca.DM(s).T

    def coefficient(shape, z, zp):
        return np.asarray(density(row, theta, shape, z, zp)).ravel()

    return {"s": s, "weights": weights, "zeta_k": zeta_k, "zeta_tk": -sin_kernel, "zeta_prime_k": zeta_prime_k,
            "zeta_prime_tk": -cos_kernel,
            "a_zeta": coefficient(0.0, 1.0, 0.0), "a_shape": coefficient(1.0, 0.0, 0.0),
            "a_zeta_prime": coefficient(0.0, 0.0, 1.0)}


def _linearised_load(ops, theta, generator_values):
    """min over κn shapes of E/δy for a given generator field t(s): a generalised symmetric eigenproblem."""
    from scipy.sparse.linalg import eigsh

    W = ops["weights"]
    A = ops["zeta_k"] + ops["zeta_tk"] * generator_values[None, :]  # ζ = A k (w = k' − t k, κg = 1)
    B = ops["zeta_prime_k"] + ops["zeta_prime_tk"] * generator_values[None, :]  # ζ' = B k
    Z = W @ A
    chord = 2.0 * math.sin(theta / 2.0)
    Q = (A.T @ ((W * ops["a_zeta"])[:, None] * A) + np.diag(W * ops["a_shape"])
         + B.T @ ((W * ops["a_zeta_prime"])[:, None] * B) - np.outer(Z, Z) / (2.0 * chord))
    Q = 0.5 * (Q + Q.T)
    scale = 1.0 / np.sqrt(W * (1.0 + generator_values**2) ** 2)  # E is diagonal: E^(-1/2) Q E^(-1/2)
    S = scale[:, None] * Q * scale[None, :]
    values, vectors = eigsh(S, k=1, which="LA", tol=1e-14, v0=np.ones(S.shape[0]))
    return 1.0 / (math.pi * values[-1]), scale * vectors[:, -1]


def linearised_overlaid(arc_angle_deg=180.0, grids=(401, 801), generator_terms=3) -> LinearisedResult:
    """Overlaid critical load from the second variation: for a generator field t(s) (odd Legendre
    polynomials about the midpoint, coefficients optimised by scipy), the best κn shape solves
    Q k = μ E k with E = ∫(1 + t²)² k², Q = δy/A² (derived in second_order_shortening); P = 1/μ_max.
    Second-order grid operators; the two grids are Richardson-extrapolated (error O(h²))."""
    from scipy.optimize import minimize

    angle = validate.arc_angle(arc_angle_deg)
    theta = math.radians(angle)
    start = time.perf_counter()
    values, coefficients = [], np.zeros(generator_terms)
    ops = None
    for points in grids:
        ops = _linearised_matrices(theta, points)
        x = 2.0 * ops["s"] / theta - 1.0
        basis = np.stack([np.polynomial.legendre.Legendre.basis(2 * j + 1)(x) for j in range(generator_terms)], axis=1)

        def objective(b, ops=ops, basis=basis):
            return _linearised_load(ops, theta, basis @ b)[0]

        best = minimize(objective, coefficients, method="BFGS", options={"gtol": 1e-7, "eps": 1e-6})
        coefficients = best.x
        values.append(float(best.fun))
    h2 = [(theta / (n - 1)) ** 2 for n in grids]
    extrapolated = (h2[0] * values[1] - h2[1] * values[0]) / (h2[0] - h2[1])
    x = 2.0 * ops["s"] / theta - 1.0
    basis = np.stack([np.polynomial.legendre.Legendre.basis(2 * j + 1)(x) for j in range(generator_terms)], axis=1)
    _, shape = _linearised_load(ops, theta, basis @ coefficients)
    shape = shape / shape[np.argmax(np.abs(shape))]
    return LinearisedResult(arc_angle_deg=angle, load_coefficient=float(extrapolated), grid_points=tuple(grids),
                            values=tuple(values), generator_coefficients=tuple(float(c) for c in coefficients),
                            s=ops["s"], normal_curvature_shape=shape, generator_cot_beta=basis @ coefficients,
                            wall_time_s=time.perf_counter() - start)
