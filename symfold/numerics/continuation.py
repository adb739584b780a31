"""Pseudo-arclength continuation of a parametric NLP (``symfold.numerics.kkt``), with stability.

The solution curve of ``F(w, λ, p) = 0`` is followed by a tangent predictor and either

* ``corrector="ipopt"``: IPOPT at the predicted ``p`` with a primal-dual warm start (the predicted
  ``w`` and ``λ``), which costs a few iterations per step where the path is stable and monotone
  in ``p``; near a limit point of ``p`` (|dp/ds| small), where the state is unstable, or when
  IPOPT fails, the step falls back to the Newton corrector;
* ``corrector="newton"``: Newton's method on ``F = 0`` bordered by the pseudo-arclength equation
  ``⟨z − z_pred, t⟩ = 0``, which passes limit points of ``p`` and follows unstable branches.

Every point carries its Morse index (``KKTSystem.morse_index``); special points along the path
(limit points, bifurcations) are located by ``symfold.numerics.stability``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from symfold.errors import SolverError, SpecError
from symfold.numerics.kkt import KKTSystem, ParametricNLP
from symfold.numerics.path_result import PathResult
from symfold.numerics.stability import SpecialPoint, detect_special_points
from symfold.results import Result, SolverInfo, internal

__all__ = ["CORRECTORS", "Continuation", "ContinuationResult", "ParametricNLP", "PathPoint", "SpecialPoint",
           "WARM_STARTS", "detect_special_points"]

CORRECTORS = ("ipopt", "newton")


@dataclass(frozen=True)
class PathPoint(Result):
    """One equilibrium on the path: parameter, load, energy, stability, and the solver's effort."""

    arclength: float
    parameter: float
    load: float
    energy: float
    w: np.ndarray = internal()
    multipliers: np.ndarray = internal()
    tangent: np.ndarray = internal()  # unit tangent (dw, dλ, dp)/ds in the continuation metric
    morse_index: int = 0  # negative eigenvalues of the reduced Hessian
    stable: bool = True
    iterations: int = 0
    corrector: str = ""

    @property
    def parameter_slope(self) -> float:
        """dp/ds along the path (its sign change marks a limit point of the parameter)."""
        return float(self.tangent[-1])

    def to_dict(self, with_state: bool = False) -> dict:
        out = {**super().to_dict(), "parameter_slope": self.parameter_slope}
        if with_state:
            out["w"] = self.w
        return out


@dataclass(frozen=True)
class ContinuationResult(PathResult):
    """A traced path: its points, detected special points and how the solver did."""

    COLUMNS = ("parameter", "load", "energy", "stable")

    points: tuple
    special_points: tuple
    solver: SolverInfo
    stop_reason: str = ""

    @property
    def parameter(self) -> np.ndarray:
        return self.sample("parameter")["parameter"]


DEFAULT_IPOPT = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                 "ipopt.tol": 1e-10, "ipopt.max_iter": 500}
WARM_IPOPT = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
              "ipopt.warm_start_mult_bound_push": 1e-9, "ipopt.mu_init": 1e-9,
              # a warm start that wanders is abandoned early for the Newton corrector
              "ipopt.max_iter": 30}
WARM_STARTS = ("primal-dual", "primal", "none")


class Continuation(KKTSystem):
    """Pseudo-arclength continuation of a :class:`ParametricNLP`: IPOPT and Newton correctors, stability."""

    def __init__(self, problem: ParametricNLP, *, ipopt_options: dict | None = None,
                 state_weight: float = 1.0, load_weight: float | None = None, parameter_weight: float = 1.0,
                 newton_tolerance: float = 1e-9, max_newton_iterations: int = 15,
                 inertia_regularisation: float = 1e-9):
        super().__init__(problem, state_weight=state_weight, load_weight=load_weight,
                         parameter_weight=parameter_weight, inertia_regularisation=inertia_regularisation)
        self.newton_tolerance = newton_tolerance
        self.max_newton_iterations = max_newton_iterations
        options = dict(DEFAULT_IPOPT)
        options.update(ipopt_options or {})
        self._cold = ca.nlpsol("continuation_cold", "ipopt", self._nlp, options)
        warm = dict(options)
        warm.update(WARM_IPOPT)
        self._warm = ca.nlpsol("continuation_warm", "ipopt", self._nlp, warm)
        self._chord = None

    # -- correctors ---------------------------------------------------------------------------
    def solve_at(self, parameter: float, w0, multipliers0=None, warm: bool = True):
        """IPOPT at fixed parameter; returns z = (w, λ, p) and the iteration count."""
        solver = self._warm if (warm and multipliers0 is not None) else self._cold
        args = {"x0": np.ravel(w0), "p": float(parameter), "lbg": self.lbg, "ubg": self.lbg}
        if self.lbw is not None:
            args["lbx"] = self.lbw
        if self.ubw is not None:
            args["ubx"] = self.ubw
        if multipliers0 is not None:
            args["lam_g0"] = np.ravel(multipliers0)
        sol = solver(**args)
        stats = solver.stats()
        iterations = int(stats.get("iter_count", 0))
        self.counters["ipopt_solves"] += 1
        self.counters["ipopt_iterations"] += iterations
        if not stats.get("success", False):
            raise SolverError(f"IPOPT failed at parameter {parameter:.6g}",
                              status=stats.get("return_status", "unknown"),
                              iterations=iterations, hint="a smaller continuation step or a better initial guess")
        z = self.pack(np.array(sol["x"]).ravel(), np.array(sol["lam_g"]).ravel(), parameter)
        return z, iterations

    def newton(self, z_predicted, t, fix_parameter: bool = False):
        """Chord-Newton on F(z) = 0, ⟨z − z_pred, t_ref⟩ = 0 (the pseudo-arclength corrector).

        The bordered matrix [J(z_ref); (M t_ref)ᵀ] and its sparse LU are reused from step to step
        while the iteration contracts fast; the hyperplane uses the same t_ref, which is a valid
        transversal section of the path for moderate steps. A slow contraction refactors at the
        current iterate (plain Newton from there on). ``fix_parameter``: the section p = p_pred
        instead (to land exactly on a prescribed parameter value).
        """
        z = z_predicted.copy()
        cache = self._chord
        stale = cache is None or not cache.get("valid", False) or cache.get("fixed", False) != fix_parameter
        if not stale and not fix_parameter:
            # the frozen section must stay transversal to the path: refactor when the tangent turned
            row_norm = np.sqrt(max(cache["row"] @ cache["t"], 1e-300))
            stale = abs(cache["row"] @ t) / row_norm < 0.9
        if stale:
            cache = self._factor_chord(z, t, fix_parameter)
        refactored = cache["z"] is z
        previous_norm = None
        for iteration in range(1, self.max_newton_iterations + 1):
            f = self.residual(z)
            arc = cache["row"] @ (z - z_predicted)
            dz = cache["lu"].solve(-np.concatenate([f, [arc]]))
            self.counters["newton_iterations"] += 1
            if not np.all(np.isfinite(dz)):
                return None, iteration
            z = z + dz
            norm = float(np.max(np.abs(dz)))
            if np.max(np.abs(self.residual(z))) < self.newton_tolerance and norm < 1e-6 * (1 + np.max(np.abs(z))):
                return z, iteration
            if previous_norm is not None and norm > 0.25 * previous_norm:
                if refactored and norm > previous_norm:
                    break  # diverging even with a fresh Jacobian
                cache = self._factor_chord(z, t, fix_parameter)
                refactored = True
            previous_norm = norm
        # failed: the cached factorisation is stale for the next attempt
        if self._chord is not None:
            self._chord["valid"] = False
        return None, self.max_newton_iterations

    def _factor_chord(self, z, t, fix_parameter: bool = False):
        if fix_parameter:
            row = np.zeros_like(t)
            row[-1] = 1.0
        else:
            row = self.metric_vector(t, z)
        matrix = sparse.vstack([self.jacobian(z), sparse.csr_matrix(row[None, :])]).tocsc()
        try:
            lu = sparse_linalg.splu(matrix)
        except RuntimeError:
            lu = None
        self.counters["lu_factorisations"] += 1
        if lu is None:
            self._chord = None
            raise SolverError("singular bordered Jacobian in the continuation corrector", status="singular_jacobian",
                              hint="the path is degenerate here (rigid-body mode or a singular point)")
        self._chord = {"lu": lu, "row": row, "t": t.copy(), "z": z, "valid": True, "fixed": fix_parameter}
        return self._chord

    def _bounds_ok(self, z) -> bool:
        w = z[: self.n]
        if self.lbw is not None and np.any(w < self.lbw - 1e-9):
            return False
        if self.ubw is not None and np.any(w > self.ubw + 1e-9):
            return False
        return True

    def point(self, z, arclength, t, iterations, corrector, jac=None) -> PathPoint:
        jac = self.jacobian(z) if jac is None else jac
        index = self.morse_index(z, jac)
        w, lam, p = self.unpack(z)
        return PathPoint(arclength=float(arclength), parameter=p, load=self.load(z),
                         energy=float(self._energy(w)), w=w.copy(), multipliers=lam.copy(), tangent=t.copy(),
                         morse_index=index, stable=index == 0, iterations=int(iterations), corrector=corrector)

    def start(self, parameter: float, w0, multipliers0=None, direction: float = +1.0) -> PathPoint:
        """Solve at ``parameter`` from the guess ``w0`` (cold IPOPT) and make the first path point."""
        z, iterations = self.solve_at(parameter, w0, multipliers0, warm=multipliers0 is not None)
        if self._weights[1] is None:
            self._weights = (self._weights[0], 1.0 / max(1.0, abs(self.load(z))) ** 2, self._weights[2])
        t = self.tangent(z)
        if np.sign(t[-1]) != np.sign(direction) and t[-1] != 0:
            t = -t
        return self.point(z, 0.0, t, iterations, "ipopt")

    # -- the path -----------------------------------------------------------------------------
    def trace(self, start: PathPoint, *, steps: int, parameter_step: float | None = None,
              arclength_step: float | None = None, max_arclength_step: float | None = None,
              parameter_stop: tuple | None = None, corrector: str = "ipopt", warm_start: str = "primal-dual",
              cold_guess=None,
              fold_threshold: float = 0.1, exact_tangent: bool = False, progress=None) -> ContinuationResult:
        """Follow the path from ``start`` for at most ``steps`` steps.

        ``parameter_step``: aim each step at this change of p (arclength = Δp/|dp/ds|, capped by
        ``max_arclength_step``); otherwise a fixed ``arclength_step``. The path stops when p leaves
        ``parameter_stop = (low, high)``; the last point is then corrected onto the bound.
        ``warm_start``: "primal-dual" (IPOPT from the predicted w and λ), "primal" (from the
        predicted w, IPOPT estimating λ) or "none" (from ``cold_guess(p)``, the no-warm-start
        baseline; the Newton fallback is then disabled).
        ``exact_tangent``: the tangent from the bordered Jacobian at every point (one more sparse
        factorisation per step) instead of the secant through the last two points.
        """
        if warm_start not in WARM_STARTS:
            raise SpecError("warm_start", f"must be one of {WARM_STARTS}, got {warm_start!r}")
        if warm_start == "none" and cold_guess is None:
            raise SpecError("cold_guess", "warm_start='none' needs cold_guess(p), the initial guess at each step")
        if corrector not in CORRECTORS:
            raise SpecError("corrector", f"must be one of {CORRECTORS}, got {corrector!r}")
        if not (isinstance(steps, (int, np.integer)) and steps >= 1):
            raise SpecError("steps", f"must be a positive integer, got {steps!r}")
        if parameter_step is None and arclength_step is None:
            raise SpecError("parameter_step", "give parameter_step or arclength_step")
        begin = time.perf_counter()
        counters0 = dict(self.counters)
        points = [start]
        z = self.pack(start.w, start.multipliers, start.parameter)
        t = start.tangent
        cap = max_arclength_step if max_arclength_step is not None else np.inf
        stop_reason = "steps"
        failures = 0
        k = 0
        while k < steps:
            if parameter_step is not None:
                slope = abs(t[-1]) * np.sqrt(self._weights[2])
                ds = min(parameter_step / max(slope, 1e-12), cap)
            else:
                ds = min(arclength_step, cap)
            ds *= 0.5 ** failures
            z_pred = z + ds * t
            clamped = False
            if parameter_stop is not None:
                low, high = parameter_stop
                if not (low - 1e-12 <= z_pred[-1] <= high + 1e-12) and abs(t[-1]) > 1e-3:
                    clamped = True
                    bound = high if z_pred[-1] > high else low
                    fraction = (bound - z[-1]) / (z_pred[-1] - z[-1])
                    z_pred = z + fraction * ds * t
                    z_pred[-1] = bound
            new_z, iterations, used = None, 0, corrector
            near_fold = abs(t[-1]) * np.sqrt(self._weights[2]) < fold_threshold
            if corrector == "ipopt" and not near_fold and points[-1].stable:
                try:
                    w_pred, lam_pred, p_pred = self.unpack(z_pred)
                    if warm_start == "primal-dual":
                        new_z, iterations = self.solve_at(p_pred, w_pred, lam_pred, warm=True)
                    elif warm_start == "primal":
                        new_z, iterations = self.solve_at(p_pred, w_pred, None, warm=False)
                    else:
                        new_z, iterations = self.solve_at(p_pred, cold_guess(p_pred), None, warm=False)
                    # IPOPT must stay on this branch: reject a jump away from the prediction
                    if warm_start != "none" and self.inner(new_z - z_pred, new_z - z_pred, z) > (0.5 * ds) ** 2 + 1e-14:
                        new_z = None
                except SolverError:
                    new_z = None
                used = "ipopt"
            if new_z is None and not (corrector == "ipopt" and warm_start == "none"):
                new_z, newton_iterations = self.newton(z_pred, t, fix_parameter=clamped)
                iterations += newton_iterations
                used = "newton"
            if new_z is None or not self._bounds_ok(new_z):
                failures += 1
                if failures > 8:
                    stop_reason = "corrector_failed"
                    break
                continue
            failures = 0
            jac = self.jacobian(new_z)
            if exact_tangent:
                new_t = self.tangent(new_z, previous=t, jac=jac)
            else:
                # secant direction: no extra factorisation; orientation follows the path
                chord = new_z - z
                new_t = chord / np.sqrt(max(self.inner(chord, chord, z), 1e-300))
            arclength = points[-1].arclength + np.sqrt(max(self.inner(new_z - z, new_z - z, z), 0.0))
            points.append(self.point(new_z, arclength, new_t, iterations, used, jac))
            z, t = new_z, new_t
            k += 1
            if progress is not None:
                progress(k)
            if parameter_stop is not None:
                low, high = parameter_stop
                if z[-1] >= high - 1e-12 or z[-1] <= low + 1e-12:
                    stop_reason = "parameter_bound"
                    break
        elapsed = time.perf_counter() - begin
        used = {key: self.counters[key] - counters0[key] for key in self.counters}
        info = SolverInfo(status=stop_reason, success=stop_reason in ("steps", "parameter_bound"),
                          iterations=used["ipopt_iterations"] + used["newton_iterations"], wall_time_s=elapsed,
                          nodes=self.n, extra={"steps": len(points) - 1, **used, "corrector": corrector,
                                               "warm_start": warm_start})
        return ContinuationResult(points=tuple(points), special_points=tuple(detect_special_points(points)),
                                  solver=info, stop_reason=stop_reason)
