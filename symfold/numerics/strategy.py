"""How a boundary-value problem is discretised and solved, as two objects that travel whole.

:class:`Collocation` is the mesh (intervals, degree, scheme, grading) and :class:`SolverOptions` the solver's
method, tolerances and limits. Every solver family takes them as ``collocation=`` and ``solver=``: the
buckling load (``symfold.mechanics.buckling.critical_load``), the crease path
(``symfold.mechanics.path.trace_path``), the bistrip (``symfold.solve_bistrip``, ``trace_bistrip_path``) and the
reduced models of ``symfold.fem``. A field left None takes the family's own default (the crease NLP collocates
at degree 3, the bistrip at degree 5; ``intervals`` None asks for the mesh the tolerance needs). A family checks
the values against its own ranges, and refuses a field it does not use (``SpecError`` naming it) rather than
ignoring it.

:func:`from_keywords` reads the loose keywords these functions took before (``nodes``, ``degree``, ``tol``, …):
they keep working for one release, each with a ``DeprecationWarning`` naming its new spelling.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

from symfold import validate
from symfold.errors import SpecError
from symfold.results import Result

SCHEMES = ("legendre", "radau")
MAX_DEGREE = 9


@dataclass(frozen=True)
class Collocation(Result):
    """A collocation mesh: ``intervals`` (None: refined until the tolerance is met), Gauss points of ``degree``
    per interval (None: the family's default), ``scheme`` "legendre" or "radau", and ``grading`` in [0, 1)
    clustering the mesh points towards both ends (None: the family's default; 0 uniform)."""

    intervals: int | None = None
    degree: int | None = None
    scheme: str = "legendre"
    grading: float | None = None

    def __post_init__(self):
        if self.intervals is not None:
            object.__setattr__(self, "intervals", validate.integer(self.intervals, "intervals", low=1,
                                                                   what="an integer number of intervals"))
        if self.degree is not None:
            object.__setattr__(self, "degree", validate.integer(self.degree, "degree", low=1, high=MAX_DEGREE,
                                                                what="an integer collocation degree"))
        validate.choice(self.scheme, "scheme", SCHEMES)
        if self.grading is not None:
            grading = validate.number(self.grading, "grading", nonnegative=True)
            if grading >= 1.0:
                raise SpecError("grading", f"must be a number in [0, 1), got {grading:g}")
            object.__setattr__(self, "grading", grading)

    @classmethod
    def of(cls, options: dict) -> Collocation:
        """The mesh of a dict of mesh options (``intervals``, its old name ``nodes``, ``degree``, ``scheme``,
        ``grading``; other keys ignored), as presets and sweep points give it."""
        if options.get("intervals") is not None and options.get("nodes") is not None:
            raise SpecError("intervals", "given twice: as intervals and as nodes")
        intervals = options.get("intervals", options.get("nodes"))
        return cls(intervals=intervals, degree=options.get("degree"), scheme=options.get("scheme") or "legendre",
                   grading=options.get("grading"))

    def replace(self, **changes) -> Collocation:
        """A copy with ``changes`` (checked as the constructor checks them)."""
        return dataclasses.replace(self, **changes)

    def with_defaults(self, **defaults) -> Collocation:
        """A copy whose fields left None take ``defaults`` (a family's own)."""
        return self.replace(**{name: value for name, value in defaults.items() if getattr(self, name) is None})


@dataclass(frozen=True)
class SolverOptions(Result):
    """How the discretised problem is solved: ``method`` (the family's own choices; None its default), ``tol`` (the
    accuracy wanted of the result, which sets the mesh when ``Collocation.intervals`` is None), ``solver_tol`` (the
    solver's stopping tolerance on the residual), ``max_iterations``, ``hessian`` (the NLP's Hessian: "exact" or
    the family's approximation) and ``estimate_error`` (False: one solve, no error bound claimed)."""

    method: str | None = None
    tol: float | None = None
    solver_tol: float | None = None
    max_iterations: int | None = None
    hessian: str | None = None
    estimate_error: bool = True

    def __post_init__(self):
        for name in ("method", "hessian"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, str) or not value):
                raise SpecError(name, f"must be the name of a choice, got {value!r}")
        for name in ("tol", "solver_tol"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, validate.number(getattr(self, name), name, positive=True))
        if self.max_iterations is not None:
            object.__setattr__(self, "max_iterations", validate.integer(self.max_iterations, "max_iterations",
                                                                        low=1))
        if not isinstance(self.estimate_error, bool):
            raise SpecError("estimate_error", f"must be true or false, got {self.estimate_error!r}")

    def replace(self, **changes) -> SolverOptions:
        """A copy with ``changes`` (checked as the constructor checks them)."""
        return dataclasses.replace(self, **changes)

    def check_unused(self, family: str, *names: str) -> None:
        """Refuse the fields ``names`` that ``family`` does not use when they are set (SpecError naming one)."""
        default = SolverOptions()
        for name in names:
            if getattr(self, name) != getattr(default, name):
                raise SpecError(name, f"{family} does not use solver option {name!r} (leave it unset), "
                                      f"got {getattr(self, name)!r}")


#: the loose keywords the solve functions took before the strategy objects, by the field each became
COLLOCATION_KEYWORDS = {"nodes": "intervals", "intervals": "intervals", "degree": "degree", "scheme": "scheme",
                        "grading": "grading"}
SOLVER_KEYWORDS = {"method": "method", "tol": "tol", "solver_tol": "solver_tol", "max_iterations": "max_iterations",
                   "hessian": "hessian", "estimate_error": "estimate_error", "field_error": "estimate_error",
                   "corrector": "method"}


def from_keywords(function: str, collocation: Collocation | None, solver: SolverOptions | None, keywords: dict,
                  allowed=None) -> tuple[Collocation, SolverOptions]:
    """(collocation, solver) from the objects and the old loose ``keywords`` of ``function`` (each a deprecated
    alias, warned with its new spelling; ``allowed``: the names ``function`` took, default all).

    A keyword the function never took is a TypeError, as Python's own; a field given twice (in an object and as
    a keyword) a SpecError naming it.
    """
    collocation = Collocation() if collocation is None else collocation
    solver = SolverOptions() if solver is None else solver
    if not isinstance(collocation, Collocation):
        raise SpecError("collocation", f"must be a Collocation, got {type(collocation).__name__}")
    if not isinstance(solver, SolverOptions):
        raise SpecError("solver", f"must be a SolverOptions, got {type(solver).__name__}")
    known = set(COLLOCATION_KEYWORDS) | set(SOLVER_KEYWORDS) if allowed is None else set(allowed)
    mesh, solve = {}, {}
    for name, value in keywords.items():
        if name not in known:
            raise TypeError(f"{function}() got an unexpected keyword argument {name!r}")
        target, field, kind = (mesh, COLLOCATION_KEYWORDS[name], "collocation=Collocation") \
            if name in COLLOCATION_KEYWORDS else (solve, SOLVER_KEYWORDS[name], "solver=SolverOptions")
        warnings.warn(f"{function}({name}=...) is deprecated and will be removed in the next release: use "
                      f"{kind}({field}=...)", DeprecationWarning, stacklevel=3)
        if value is None:
            continue  # the family's default, as before
        holder = collocation if target is mesh else solver
        if field in target or getattr(holder, field) != getattr(type(holder)(), field):
            raise SpecError(field, f"given twice: as {name}= and in {kind.split('=')[0]}=")
        target[field] = value
    return (collocation.replace(**mesh) if mesh else collocation), (solver.replace(**solve) if solve else solver)
