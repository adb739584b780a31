"""Active-set continuation of a parametric NLP with inequality rows (the finite-width overlaid path).

``min_w E(w)  s.t.  lbg ≤ g(w, p) ≤ ubg`` with some rows inequalities (lbg < ubg). On a stretch of the path
where the same rows sit at a bound, the problem is the equality-constrained one with those rows held at their
bounds, which :class:`symfold.numerics.continuation.Continuation` follows (its KKT system, tangent, Morse
index and error bounds unchanged). :class:`ActiveSetContinuation` identifies the active set at the start,
verifies every new point against the full problem — an active row's multiplier must keep its sign
(λ ≥ 0 at an upper bound, ≤ 0 at a lower one, CasADi's sign of L = E + λᵀ g) and an inactive row must stay
within its bounds — and where one of these fails between two points it locates the switch: the zero of that
multiplier or slack along the path of the old set (regula falsi in p, each iterate a solve of the old set),
where the two sets' solutions coincide, and continues from there with the row released or added. A point
returned is a KKT point of the full problem; the switches are reported with their parameter and load.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import casadi as ca
import numpy as np

from symfold.errors import SolverError
from symfold.numerics.continuation import Continuation, ParametricNLP
from symfold.results import Result

#: a row within this distance of a bound is a candidate for the active set (the rows are O(1): a ≤ 0.99, Q ≥ 0.01)
ACTIVE_DISTANCE = 1e-6
#: an inactive row beyond its bound by more than this, or an active row's multiplier of the wrong sign by more
#: than this, is a change of the active set (the corrected points satisfy the KKT system to ~1e-10)
FEASIBILITY_TOLERANCE = 1e-9
MULTIPLIER_TOLERANCE = 1e-10
MAX_SWITCHES = 50
#: where a step fails a check, it is retraced in this many pieces before a switch is located in the first failing one
SUBSTEPS = 8
#: a piece whose solve fails is halved at most this many times in a row before the path is reported stalled
MAX_HALVINGS = 3


@dataclass(frozen=True)
class Switch(Result):
    """Where the active set changes along the path: the row, what happened, and the located parameter and load."""

    row: int
    kind: str  # "released" (its multiplier reached zero) or "activated" (it reached its bound)
    parameter: float
    load: float
    iterations: int  # solves of the old set spent locating it


@dataclass(frozen=True)
class ActivePoint:
    """A path point with the active set it was found with: rows and their sides (+1 upper, −1 lower bound)."""

    point: object  # continuation.PathPoint
    active: tuple  # ((row, side), ...) sorted


class ActiveSetContinuation:
    """Continuation of ``min E s.t. lbg ≤ g ≤ ubg`` (some rows inequalities) by active sets.

    ``continuation_options`` are :class:`Continuation`'s keywords, the same for every active set's problem.
    """

    def __init__(self, w, parameter, energy, g, lbg, ubg, *, lbw=None, ubw=None, load_scale: float = 1.0,
                 continuation_options: dict | None = None):
        self.w, self.parameter, self.energy, self.g = w, parameter, energy, g
        self.lbg = np.asarray(lbg, dtype=float).ravel()
        self.ubg = np.asarray(ubg, dtype=float).ravel()
        self.lbw, self.ubw, self.load_scale = lbw, ubw, load_scale
        self.options = dict(continuation_options or {})
        self.inequality = np.flatnonzero(self.lbg != self.ubg)
        self.equality = np.flatnonzero(self.lbg == self.ubg)
        self._g = ca.Function("active_set_g", [w, parameter], [g])
        self._continuations = {}
        self.switches: list[Switch] = []
        self.stalled_at = None  # the parameter where the path stalled (status active_set_stalled)
        self.counters = {"active_sets": 0, "switch_solves": 0}

    # ------------------------------------------------------------------ one active set
    def continuation(self, active: tuple) -> Continuation:
        """The equality-constrained problem of ``active`` (equality rows, then the active rows at their bounds)."""
        if active not in self._continuations:
            rows = np.concatenate([self.equality, np.array([r for r, _ in active], dtype=int)]).astype(int)
            bounds = np.concatenate([self.lbg[self.equality],
                                     [self.ubg[r] if side > 0 else self.lbg[r] for r, side in active]])
            problem = ParametricNLP(w=self.w, parameter=self.parameter, energy=self.energy,
                                    g=self.g[rows.tolist()], lbg=bounds, ubg=bounds, lbw=self.lbw, ubw=self.ubw,
                                    load_scale=self.load_scale)
            continuation = Continuation(problem, **self.options)
            if self._continuations:  # the same metric on every stretch (the load weight set at the first start)
                continuation._weights = next(iter(self._continuations.values()))._weights
            self._continuations[active] = continuation
            self.counters["active_sets"] += 1
        return self._continuations[active]

    def values(self, w, parameter) -> np.ndarray:
        """g(w, p), every row."""
        return np.asarray(self._g(w, parameter)).ravel()

    def _row_multipliers(self, continuation, point, active) -> dict:
        """The multiplier of each active row at ``point`` (the active rows follow the equality rows)."""
        lam = point.multipliers
        base = self.equality.size
        return {row: float(lam[base + k]) for k, (row, _) in enumerate(active)}

    def violation(self, point, active):
        """The first failed check of ``point`` against the full problem, as (row, kind, value), or None: an active
        row whose signed multiplier is negative ("released"), an inactive row beyond its bound ("activated")."""
        continuation = self.continuation(active)
        lam = self._row_multipliers(continuation, point, active)
        worst = None
        for row, side in active:
            signed = side * lam[row]
            if signed < -MULTIPLIER_TOLERANCE and (worst is None or signed < worst[2]):
                worst = (row, "released", signed)
        if worst is not None:
            return worst
        g = self.values(point.w, point.parameter)
        taken = {r for r, _ in active}
        free = np.array([r for r in self.inequality if r not in taken], dtype=int)
        if free.size:
            slack = np.minimum(g[free] - self.lbg[free], self.ubg[free] - g[free])
            k = int(np.argmin(slack))
            if slack[k] < -FEASIBILITY_TOLERANCE:
                return (int(free[k]), "activated", float(slack[k]))
        return None

    def _monitor(self, row, kind, active):
        """The quantity whose zero is the switch: the signed multiplier of a row to release, the slack of a row to
        add (positive on the old set's admissible side)."""
        def value(point):
            if kind == "released":
                side = dict(active)[row]
                return side * self._row_multipliers(self.continuation(active), point, active)[row]
            g = self.values(point.w, point.parameter)[row]
            return min(g - self.lbg[row], self.ubg[row] - g)
        return value

    def _changed(self, active, row, kind, point) -> tuple:
        if kind == "released":
            return tuple(sorted((r, s) for r, s in active if r != row))
        g = self.values(point.w, point.parameter)[row]
        side = +1 if abs(g - self.ubg[row]) <= abs(g - self.lbg[row]) else -1
        return tuple(sorted(active + ((row, side),)))

    @property
    def n(self) -> int:
        return int(self.w.shape[0])

    @property
    def m(self) -> int:
        """Every constraint row of the full problem (equalities and inequalities)."""
        return int(self.g.shape[0])

    @property
    def all_counters(self) -> dict:
        """The counters of every active set's continuation summed, with the active-set counters."""
        out = dict(self.counters)
        for continuation in self._continuations.values():
            for key, value in continuation.counters.items():
                out[key] = out.get(key, 0) + value
        return out

    def report(self, points) -> dict:
        """The active sets along ``points`` (ActivePoints) and how well each point satisfies the full problem's
        sign and bound conditions (the least signed multiplier of an active row, the least slack of an inactive
        one: both ≥ 0 up to the tolerances)."""
        least_multiplier, least_slack = np.inf, np.inf
        for item in points:
            lam = self._row_multipliers(self.continuation(item.active), item.point, item.active)
            for row, side in item.active:
                least_multiplier = min(least_multiplier, side * lam[row])
            g = self.values(item.point.w, item.point.parameter)
            taken = {r for r, _ in item.active}
            free = np.array([r for r in self.inequality if r not in taken], dtype=int)
            if free.size:
                least_slack = min(least_slack, float(np.min(np.minimum(g[free] - self.lbg[free],
                                                                         self.ubg[free] - g[free]))))
        sets = []
        for item in points:
            if not sets or sets[-1]["rows"] != [r for r, _ in item.active]:
                sets.append({"rows": [r for r, _ in item.active], "sides": [s for _, s in item.active],
                             "from_parameter": float(item.point.parameter)})
        return {"inequality_rows": int(self.inequality.size), "active_sets": sets,
                "switches": [s.to_dict() for s in self.switches],
                "least_active_multiplier": None if not np.isfinite(least_multiplier) else float(least_multiplier),
                "least_inactive_slack": None if not np.isfinite(least_slack) else float(least_slack)}

    # ------------------------------------------------------------------ the path
    def identify(self, parameter: float, w) -> ActivePoint:
        """The active set at ``parameter`` from a solution ``w`` of the full problem: the rows within
        ACTIVE_DISTANCE of a bound, less any whose multiplier comes out with the wrong sign once they are held
        there (re-solved without it), checked against the full problem."""
        g = self.values(w, parameter)
        active = []
        for row in self.inequality:
            if g[row] >= self.ubg[row] - ACTIVE_DISTANCE:
                active.append((int(row), +1))
            elif g[row] <= self.lbg[row] + ACTIVE_DISTANCE:
                active.append((int(row), -1))
        active = tuple(sorted(active))
        for _ in range(self.inequality.size + 1):
            point = self.continuation(active).start(parameter, w)
            found = self.violation(point, active)
            if found is None:
                return ActivePoint(point, active)
            active = self._changed(active, found[0], found[1], point)
            w = point.w
        raise SolverError(f"no consistent active set of the inequality rows at parameter {parameter:.6g}",
                          status="active_set_not_identified", hint="a smaller start shortening or another mesh")

    def advance(self, start: ActivePoint, target: float, advance) -> ActivePoint:
        """Continue from ``start`` to the parameter ``target`` by ``advance(continuation, point, target)`` (a
        PathPoint at ``target`` exactly), switching the active set where a check fails on the way."""
        current = start
        for _ in range(MAX_SWITCHES):
            reached, found = self._attempt(current, target, advance)
            if reached is not None and found is None:
                return ActivePoint(reached, current.active)
            # a long step can fail, or land on another solution of the old set (a row pulling the wrong way): walk
            # the same way in SUBSTEPS pieces (each halved where the solver fails), and locate the switch inside the
            # first piece whose end fails a check
            begin = current.point.parameter
            for k in range(1, SUBSTEPS + 1):
                current, reached, found = self._walk(current, begin + k * (target - begin) / SUBSTEPS, advance)
                if found is not None:
                    break
            if found is None:  # every piece holds: the long step had jumped
                return current
            current = self._switch(current, reached, found)
        raise SolverError(f"the active set changed more than {MAX_SWITCHES} times before parameter {target:.6g}",
                          status="active_set_cycling", hint="smaller steps or another mesh")

    def _attempt(self, current: ActivePoint, goal: float, advance):
        """(the point at ``goal`` on ``current``'s set and its failed check or None), or (None, None) where the
        solver does not get there."""
        try:
            reached = advance(self.continuation(current.active), current.point, goal)
        except SolverError:
            return None, None
        return reached, self.violation(reached, current.active)

    def _walk(self, current: ActivePoint, goal: float, advance):
        """Advance ``current`` to ``goal`` on its set, halving the step where the solver fails (at most
        MAX_HALVINGS times in a row): (the last point that passed its checks, the first that failed them or None,
        that failed check or None)."""
        while current.point.parameter != goal:
            step_goal = goal
            for _ in range(MAX_HALVINGS):
                reached, found = self._attempt(current, step_goal, advance)
                if reached is not None:
                    break
                step_goal = current.point.parameter + 0.5 * (step_goal - current.point.parameter)
            else:
                self.stalled_at = current.point.parameter
                raise SolverError(f"the continuation of the active set of {len(current.active)} inequality rows "
                                  f"stalled at parameter {current.point.parameter:.6g} (no solve of that set, and no "
                                  f"failed check to switch at, within 1/2^{MAX_HALVINGS} of a step beyond)",
                                  status="active_set_stalled", hint="smaller steps, another mesh, or a narrower strip")
            if found is not None:
                return current, reached, found
            current = ActivePoint(reached, current.active)
        return current, None, None

    def _switch(self, before: ActivePoint, after, found) -> ActivePoint:
        """Locate the zero of the failed multiplier or slack between ``before`` (where it holds) and ``after`` (a
        solve of the same set where it fails) and start the changed set there."""
        row, kind, _ = found
        active = before.active
        continuation = self.continuation(active)
        value = self._monitor(row, kind, active)
        low, high = before.point, after
        f_low, f_high = value(low), value(high)
        if not f_low >= 0:
            raise SolverError(f"row {row} changed sign before the step began", status="active_set_not_bracketed")
        side_low = side_high = 0
        located, count = high, 0
        while count < 40:
            count += 1  # regula falsi with the Illinois modification
            weight_low, weight_high = (0.5 if side_high >= 2 else 1.0), (0.5 if side_low >= 2 else 1.0)
            fraction = weight_low * f_low / (weight_low * f_low - weight_high * f_high)
            p = low.parameter + fraction * (high.parameter - low.parameter)
            w_guess = low.w + fraction * (high.w - low.w)
            lam_guess = low.multipliers + fraction * (high.multipliers - low.multipliers)
            z, _ = continuation.solve_at(p, w_guess, lam_guess, warm=True)
            self.counters["switch_solves"] += 1
            located = continuation.point(z, 0.0, low.tangent, 0, "ipopt")
            f = value(located)
            if abs(f) <= MULTIPLIER_TOLERANCE or abs(high.parameter - low.parameter) <= 1e-13 * max(1.0, abs(p)):
                break
            if f > 0:
                low, f_low, side_low, side_high = located, f, 0, side_high + 1
            else:
                high, f_high, side_high, side_low = located, f, 0, side_low + 1
        changed = self._changed(active, row, kind, located)
        direction = 1.0 if after.parameter >= before.point.parameter else -1.0
        start = self.continuation(changed).start(located.parameter, located.w, direction=direction)
        step = np.concatenate([located.w - before.point.w, [located.parameter - before.point.parameter]])
        weights = continuation._weights
        start = dataclasses.replace(start, arclength=before.point.arclength + float(np.sqrt(
            weights[0] * step[:-1] @ step[:-1] + weights[2] * step[-1] ** 2)))
        self.switches.append(Switch(row=int(row), kind=kind, parameter=float(located.parameter),
                                    load=float(start.load), iterations=count))
        return ActivePoint(start, changed)


def path_points(points) -> list:
    """The PathPoints of a list of PathPoints or ActivePoints."""
    return [item.point if isinstance(item, ActivePoint) else item for item in points]
