"""The outer design problem: SLSQP over the curvature coefficients with the loads' exact gradients (docs/design.md).

* target: the design nearest the start, min ½‖(b − b₀)/b̄₀‖² subject to c(b) = c*;
* max / min: ∓ c(b)/c(b₀);

with the coefficients' bounds, the total turning's (linear) and each [[constraint]]'s c_m(b) ≥ min, ≤ max.
Every load is evaluated on a fixed mesh and shortening (those the adaptive forward solve chose at the
start), its three IPOPT solves warm-started from the previous iterate's creases, and its gradient from the
NLP's sensitivity (:mod:`symfold.inverse.sensitivity`). The design is then written as a CURVE.toml and its
loads re-solved forward from that file, adaptively, with their error bars; if the forward solve chose
another mesh, the design is repeated on that mesh from its optimum (at most twice).
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from symfold import validate
from symfold.errors import GeometryError, SolverError, SpecError
from symfold.inverse import outer_ipopt
from symfold.inverse.goal import DesignGoal, load_goal
from symfold.inverse.sensitivity import ModeLoad
from symfold.inverse.shape import ShapeGoal, design_shape, is_shape_goal
from symfold.mechanics.buckling import critical_load
from symfold.mechanics.path import trace_path
from symfold.mechanics.reference_curve import parse_curve
from symfold.numerics.strategy import SolverOptions
from symfold.results import Result

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

ACTIVE = 1e-7  # a bound or constraint within this (relative) of its limit counts as active
ROUNDS = 3
#: continuation steps of the forward path solve for a load at a given shortening
PATH_STEPS = 10
#: SLSQP's stopping tolerance on the objective (of order 1) and on the constraints (relative); the target itself
#: is then checked against goal.tol
FTOL = 1e-10


class _InnerFailure(Exception):
    def __init__(self, error, b):
        super().__init__(str(error))
        self.error, self.b = error, np.array(b)


@dataclass(frozen=True)
class DesignResult(Result):
    """A design: its curve, the loads re-solved forward from its CURVE.toml, the optimality evidence, the cost."""

    goal: dict
    mode: str
    shortening: float | None  # the goal's end shortening (length unit) for a path load, else None
    objective: str
    target: float | None
    achieved: float  # c of the goal's mode, re-solved forward from the written curve
    load_coefficient_error: float | None  # that forward solve's bound
    design_mesh_value: float  # c on the design's fixed mesh and shortening
    coefficients: np.ndarray  # κg's Bernstein coefficients, per length unit
    turning_deg: float
    length: float
    length_unit: str
    load: float  # P/(D ω) per length unit², forward
    constraints: tuple  # ({where, mode, min, max, achieved, load_coefficient_error, met}, ...)
    optimality: dict  # KKT residual, active bounds and constraints, multipliers
    history: tuple  # ({iteration, value, objective, coefficients}, ...) per outer iteration
    converged: bool  # every round's outer solver reported success (else see rounds' status)
    outer_iterations: int
    inner_solves: int
    inner_iterations: int
    evaluations: int
    rounds: tuple  # ({intervals, shortening, iterations}, ...)
    wall_time_s: float
    curve_toml: str


@dataclass(frozen=True)
class _Forward:
    """A load re-solved forward (adaptive mesh): c, its bar, P/(D ω), the mesh and shortening it chose."""

    load_coefficient: float
    load_coefficient_error: float | None
    load: float
    intervals: int
    shortening: float  # δy/L of the solve (the first of the three for a critical load)


def _forward(goal: DesignGoal, b, mode, at_shortening=None):
    """The load of ``mode`` on the curve of b, re-solved from its CURVE.toml: the critical load, or (the goal's
    ``shortening``) the path's load at that shortening (symfold path, its bar); (_Forward, the TOML text)."""
    text = goal.family.curve_toml(b, goal.title, goal.length_unit)
    curve = parse_curve(tomllib.loads(text))
    if at_shortening is None:
        r = critical_load(mode, curve=curve, solver=SolverOptions(tol=goal.tol))
        return _Forward(r.load_coefficient, r.load_coefficient_error, r.load, int(r.solver.extra["mesh_intervals"]),
                        float(r.error_budget["shortening_relative_to_length"])), text

    path = trace_path(mode, at_shortening, PATH_STEPS, curve=curve, solver=SolverOptions(tol=goal.tol),
                      geometry=False)
    point = path.points[-1]
    if abs(point.shortening - at_shortening) > 1e-9 * curve.length:
        raise SolverError(f"the {mode} path did not reach the shortening {at_shortening:g}", status="path_short")
    return _Forward(point.load_coefficient, point.load_coefficient_error, point.load, int(path.nodes),
                    at_shortening / curve.length), text


def _evaluator(goal, mode, forward, method, previous=None, on_path=False) -> ModeLoad:
    load = ModeLoad(mode, goal.family, nodes=forward.intervals, shortening=forward.shortening, tolerance=goal.tol,
                    method=method, single=on_path)
    if previous is not None:
        load.solves, load.iterations = previous.solves, previous.iterations
        load.take_warm_start(previous)
    return load


class _Problem:
    """The SLSQP functions of one round; every load evaluated through the ModeLoad cache, failures caught."""

    def __init__(self, goal: DesignGoal, loads: dict, reference: float):
        self.goal, self.loads, self.reference = goal, loads, reference
        self.scale = float(np.mean(goal.start))
        self.evaluations = 0

    def load(self, mode, b):
        try:
            self.evaluations += 1
            return self.loads[mode](b)
        except (SolverError, GeometryError) as error:
            raise _InnerFailure(error, b) from None

    def objective(self, b):
        g = self.goal
        if g.objective == "target":
            d = (b - g.start) / self.scale
            return 0.5 * float(d @ d), d / self.scale
        c, dc = self.load(g.mode, b)
        sign = -1.0 if g.objective == "max" else 1.0
        return sign * c / self.reference, sign * dc / self.reference

    def constraints(self):
        """SLSQP constraint dicts and, beside each, (name, kind, limit) for the report."""
        g, out, names = self.goal, [], []
        family = g.family

        def linear(limit, sign):
            return {"type": "ineq", "fun": lambda b: sign * (family.turning(b) - limit),
                    "jac": lambda b: sign * family.turning_gradient()}

        if g.family.size > 1:
            if g.turning_min == g.turning_max:
                out.append({"type": "eq", "fun": lambda b: family.turning(b) - g.turning_min,
                            "jac": lambda b: family.turning_gradient()})
                names.append(("design.turning_deg", "eq", g.turning_min))
            else:
                out += [linear(g.turning_min, 1.0), linear(g.turning_max, -1.0)]
                names += [("design.turning_min_deg", "ineq", g.turning_min),
                          ("design.turning_max_deg", "ineq", g.turning_max)]
        if g.objective == "target":
            out.append({"type": "eq", "fun": lambda b: (self.load(g.mode, b)[0] - g.target) / g.target,
                        "jac": lambda b: self.load(g.mode, b)[1] / g.target})
            names.append(("goal.target", "eq", g.target))
        for bound in g.constraints:
            for limit, sign, key in ((bound.low, 1.0, "min"), (bound.high, -1.0, "max")):
                if limit is None:
                    continue
                out.append({"type": "ineq",
                            "fun": lambda b, m=bound.mode, a=limit, s=sign: s * (self.load(m, b)[0] - a),
                            "jac": lambda b, m=bound.mode, s=sign: s * self.load(m, b)[1]})
                names.append((f"{bound.where}.{key}", "ineq", limit))
        return out, names


def _solve_round(goal, problem, start, history, outer="slsqp"):
    from scipy.optimize import minimize

    constraints, names = problem.constraints()

    def record(b):
        value = problem.load(goal.mode, b)[0]
        history.append({"iteration": len(history), "value": value, "objective": problem.objective(b)[0],
                        "coefficients": (np.asarray(b) / goal.family.length).tolist()})

    if not history:  # iteration 0: the start
        record(start)

    if outer == "ipopt":  # the history then lists the accepted end point of each round only
        result = outer_ipopt.solve(problem.objective, constraints, start, goal.lower, goal.upper, goal.max_iterations)
        record(np.clip(result.x, goal.lower, goal.upper))
        return result, constraints, names
    result = minimize(lambda b: problem.objective(b)[0], start, jac=lambda b: problem.objective(b)[1],
                      method="SLSQP", bounds=list(zip(goal.lower, goal.upper)), constraints=constraints,
                      callback=record, options={"maxiter": goal.max_iterations, "ftol": FTOL})
    return result, constraints, names


def _optimality(goal, problem, b, constraints, names) -> dict:
    """KKT evidence at b: the least-squares multipliers of the active set and the residual ‖∇f − Jᵀμ‖∞."""
    gradient = problem.objective(b)[1]
    rows, labels, signs = [], [], []
    for k in range(b.size):
        for limit, sign, which in ((goal.lower[k], 1.0, "lower"), (goal.upper[k], -1.0, "upper")):
            if abs(b[k] - limit) <= ACTIVE * max(1.0, abs(limit)):
                e = np.zeros(b.size)
                e[k] = sign
                rows.append(e)
                labels.append(f"coefficient[{k}] {which} bound")
                signs.append(1.0)
    values = []
    for spec, (name, kind, _) in zip(constraints, names):
        value = float(spec["fun"](b))
        values.append({"constraint": name, "value": value})
        if kind == "eq" or abs(value) <= ACTIVE * max(1.0, abs(_)):
            rows.append(np.asarray(spec["jac"](b), dtype=float))
            labels.append(name)
            signs.append(0.0 if kind == "eq" else 1.0)
    if rows:
        J = np.array(rows)
        mu = np.linalg.lstsq(J.T, gradient, rcond=None)[0]
        residual = float(np.max(np.abs(gradient - J.T @ mu)))
    else:
        mu, residual = np.zeros(0), float(np.max(np.abs(gradient)))
    sign_ok = all(s == 0.0 or m >= -1e-8 for s, m in zip(signs, mu))
    return {"kkt_residual": residual, "gradient_norm": float(np.max(np.abs(gradient))), "active": labels,
            "multipliers": [float(m) for m in mu], "multiplier_signs_ok": bool(sign_ok), "constraint_values": values}


def _unmet(goal, problem, b, names, constraints) -> str | None:
    """The first goal field not met at b (target within tol, constraints within tol), or None."""
    c = problem.load(goal.mode, b)[0]
    if goal.objective == "target" and abs(c - goal.target) > goal.tol * max(1.0, goal.target):
        return "goal.target"
    for spec, (name, kind, limit) in zip(constraints, names):
        value = float(spec["fun"](b))
        slack = goal.tol * max(1.0, abs(limit))
        if (kind == "eq" and abs(value) > slack) or (kind == "ineq" and value < -slack):
            return name
    return None


def _best_point(goal, problem, b) -> str:
    """The design b in words, with its loads (``problem`` None: without them)."""
    a = np.asarray(b) / goal.family.length
    where = (f"arc angle {math.degrees(b[0]):.6g}°" if goal.family.size == 1 else
             f"κg coefficients {', '.join(f'{x:.6g}' for x in a)} per {goal.length_unit}, turning "
             f"{math.degrees(goal.family.turning(b)):.5g}°")
    if problem is None:
        return where
    parts = []
    for mode in [goal.mode] + [c.mode for c in goal.constraints if c.mode != goal.mode]:
        try:  # re-solved forward (adaptive, from the generic guess), as a design would be
            r = _forward(goal, b, mode, goal.shortening if mode == goal.mode else None)[0]
            parts.append(f"{mode} c = {r.load_coefficient:.7g} ± {r.load_coefficient_error:.1e}")
        except (SolverError, GeometryError) as error:
            parts.append(f"{mode}: no forward solve ({error})")
    return f"{where}: {', '.join(parts)}"


def design(goal, progress=None, gradient: str = "sensitivity", outer: str = "slsqp") -> DesignResult:
    """Solve a design goal (a DesignGoal or a GOAL.toml path); SpecError naming the unmet field otherwise.
    ``gradient`` "differences" replaces the sensitivity by central differences, ``outer`` "ipopt" SLSQP by
    IPOPT with an L-BFGS Hessian (both for the benchmarks' comparisons). A goal with a [shape] table (objective
    (c)) is solved by :func:`symfold.inverse.shape.design_shape` instead."""
    if isinstance(goal, ShapeGoal) or (not isinstance(goal, DesignGoal) and is_shape_goal(goal)):
        return design_shape(goal, progress=progress)
    goal = goal if isinstance(goal, DesignGoal) else load_goal(goal)
    validate.choice(gradient, "gradient", ("sensitivity", "differences"))
    validate.choice(outer, "outer", ("slsqp", "ipopt"))
    started = time.perf_counter()
    say = progress or (lambda text: None)
    modes = [goal.mode] + [c.mode for c in goal.constraints if c.mode != goal.mode]
    b = goal.start.copy()
    def at(mode):  # the goal's own mode at the goal's shortening (objective (b)); constraints: critical loads
        return goal.shortening if mode == goal.mode else None

    forward = {mode: _forward(goal, b, mode, at(mode))[0] for mode in modes}
    loads = {mode: _evaluator(goal, mode, forward[mode], gradient, on_path=at(mode) is not None) for mode in modes}
    history, rounds, evaluations, iterations = [], [], 0, 0
    for round_index in range(ROUNDS):
        problem = _Problem(goal, loads, reference=abs(forward[goal.mode].load_coefficient))
        say(f"round {round_index + 1}: {loads[goal.mode].nodes} intervals, shortening "
            f"{loads[goal.mode].shortening:.3g} L")
        try:
            result, constraints, names = _solve_round(goal, problem, b, history, outer)
        except _InnerFailure as failure:
            where = _best_point(goal, None, failure.b)
            raise SolverError(f"an inner buckling solve failed at a design iterate ({where}): {failure.error}",
                              status=getattr(failure.error, "status", "inner_failure")) from None
        evaluations += problem.evaluations
        iterations += int(result.nit)
        rounds.append({"intervals": loads[goal.mode].nodes, "shortening": loads[goal.mode].shortening,
                       "iterations": int(result.nit), "status": str(result.message),
                       "success": bool(result.success)})
        b = np.clip(np.asarray(result.x, dtype=float), goal.lower, goal.upper)
        unmet = _unmet(goal, problem, b, names, constraints)
        if unmet is not None:
            best = _closest(goal, problem, b) if unmet == "goal.target" else b
            limit = next(limit for name, _, limit in names if name == unmet)
            raise SpecError(unmet, f"{limit:g} cannot be met by the {goal.family_name} family within its bounds "
                                   f"(optimiser: {result.message}); the best point found is "
                                   f"{_best_point(goal, problem, best)}")
        say(f"  {result.nit} iterations, {goal.mode} c = {problem.load(goal.mode, b)[0]:.9g}; forward re-solve")
        forward, text = {}, None
        for mode in modes:
            forward[mode], curve_text = _forward(goal, b, mode, at(mode))
            text = text or curve_text
        if all(forward[m].intervals == loads[m].nodes for m in modes):
            break
        loads = {m: _evaluator(goal, m, forward[m], gradient, loads[m], at(m) is not None) for m in modes}
    optimality = _optimality(goal, problem, b, constraints, names)
    head = forward[goal.mode]
    report = []
    for bound in goal.constraints:
        r = forward[bound.mode]
        c, err = r.load_coefficient, r.load_coefficient_error or 0.0
        met = (bound.low is None or c >= bound.low - err - goal.tol) and (bound.high is None or
                                                                            c <= bound.high + err + goal.tol)
        report.append({"where": bound.where, "mode": bound.mode, "min": bound.low, "max": bound.high, "achieved": c,
                       "load_coefficient_error": r.load_coefficient_error, "met": bool(met)})
    return DesignResult(
        goal=goal.describe(), mode=goal.mode, shortening=goal.shortening, objective=goal.objective, target=goal.target,
        achieved=head.load_coefficient, load_coefficient_error=head.load_coefficient_error,
        design_mesh_value=float(problem.load(goal.mode, b)[0]), coefficients=b / goal.family.length,
        turning_deg=math.degrees(goal.family.turning(b)), length=goal.family.length, length_unit=goal.length_unit,
        load=head.load, constraints=tuple(report), optimality=optimality, history=tuple(history),
        converged=all(r["success"] for r in rounds), outer_iterations=iterations,
        inner_solves=sum(x.solves for x in loads.values()),
        inner_iterations=sum(x.iterations for x in loads.values()), evaluations=evaluations, rounds=tuple(rounds),
        wall_time_s=time.perf_counter() - started, curve_toml=text)


def _closest(goal, problem, b):
    """The admissible point nearest the target: min ((c − c*)/c*)² over the bounds and other constraints."""
    from scipy.optimize import minimize

    def misfit(x):
        c, dc = problem.load(goal.mode, x)
        r = (c - goal.target) / goal.target
        return r * r, 2.0 * r * dc / goal.target

    others = [c for c, (name, _, _) in zip(*problem.constraints()) if name != "goal.target"]
    try:
        result = minimize(lambda x: misfit(x)[0], b, jac=lambda x: misfit(x)[1], method="SLSQP",
                          bounds=list(zip(goal.lower, goal.upper)), constraints=others,
                          options={"maxiter": goal.max_iterations, "ftol": FTOL})
        return np.clip(result.x, goal.lower, goal.upper)
    except _InnerFailure:
        return b
