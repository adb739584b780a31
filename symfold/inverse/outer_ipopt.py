"""IPOPT as the design's outer solver: the loads and their gradients as CasADi callbacks (benchmarked beside SLSQP).

The objective and the constraints (each a value and a gradient function of the coefficients, as SLSQP takes
them) become two CasADi ``Callback`` functions with their Jacobians supplied, and IPOPT solves the outer NLP
with a limited-memory (L-BFGS) Hessian. An error raised inside a callback (an inner solve that failed) is
kept and raised again after IPOPT returns.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

IPOPT_OUTER_OPTIONS = {"ipopt.hessian_approximation": "limited-memory", "ipopt.print_level": 0, "print_time": False,
                       "ipopt.sb": "yes", "ipopt.tol": 1e-10, "ipopt.constr_viol_tol": 1e-10}


@dataclass(frozen=True)
class OuterResult:
    """What the round needs of an outer solve (the fields SLSQP's result has too)."""

    x: np.ndarray
    nit: int
    message: str
    success: bool


class _Vector(ca.Callback):
    """x ↦ the stacked values of ``parts`` (each (value, gradient) functions), with its Jacobian."""

    def __init__(self, name, parts, n, failures):
        ca.Callback.__init__(self)
        self.parts, self.n, self.failures = parts, n, failures
        self.construct(name, {"enable_fd": False})

    def get_n_in(self):
        return 1

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(len(self.parts), 1)

    def eval(self, arg):
        x = np.asarray(arg[0], dtype=float).ravel()
        try:
            return [ca.DM([float(value(x)) for value, _ in self.parts])]
        except Exception as error:  # noqa: BLE001 - kept and raised again once IPOPT has returned
            self.failures.append(error)
            raise

    def has_jacobian(self):
        return True

    def get_jacobian(self, name, inames, onames, opts):
        self.jacobian = _Jacobian(name, self.parts, self.n, self.failures, opts)
        return self.jacobian


class _Jacobian(ca.Callback):
    def __init__(self, name, parts, n, failures, opts):
        ca.Callback.__init__(self)
        self.parts, self.n, self.failures = parts, n, failures
        self.construct(name, opts)

    def get_n_in(self):
        return 2

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n, 1) if i == 0 else ca.Sparsity.dense(len(self.parts), 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(len(self.parts), self.n)

    def eval(self, arg):
        x = np.asarray(arg[0], dtype=float).ravel()
        try:
            return [ca.DM(np.array([np.asarray(gradient(x), dtype=float).ravel() for _, gradient in self.parts]))]
        except Exception as error:  # noqa: BLE001
            self.failures.append(error)
            raise


def solve(objective, constraints, start, lower, upper, max_iterations) -> OuterResult:
    """min objective over [lower, upper] with SLSQP-style ``constraints`` ({type, fun, jac}) by IPOPT."""
    n = len(start)
    failures = []
    f = _Vector("design_objective", [(lambda x: objective(x)[0], lambda x: objective(x)[1])], n, failures)
    x = ca.MX.sym("x", n)
    nlp = {"x": x, "f": f(x)}
    lbg, ubg = [], []
    if constraints:
        g = _Vector("design_constraints", [(c["fun"], c["jac"]) for c in constraints], n, failures)
        nlp["g"] = g(x)
        for c in constraints:
            lbg.append(0.0)
            ubg.append(0.0 if c["type"] == "eq" else np.inf)
    solver = ca.nlpsol("design_outer", "ipopt", nlp, {**IPOPT_OUTER_OPTIONS, "ipopt.max_iter": int(max_iterations)})
    args = {"x0": np.asarray(start, dtype=float), "lbx": np.asarray(lower), "ubx": np.asarray(upper)}
    if constraints:
        args.update(lbg=lbg, ubg=ubg)
    try:
        result = solver(**args)
    except RuntimeError:
        if failures:
            raise failures[0] from None
        raise
    if failures:
        raise failures[0]
    stats = solver.stats()
    return OuterResult(x=np.asarray(result["x"]).ravel(), nit=int(stats.get("iter_count", -1)),
                       message=str(stats.get("return_status", "unknown")), success=bool(stats.get("success", False)))
