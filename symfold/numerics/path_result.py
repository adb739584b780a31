"""The base of every traced path: its columns (load, energy, stability, …) as arrays by name.

A path is a sequence of equilibria along a parameter: the crease path (``symfold.mechanics.path.LoadPath``),
the continuation it runs on (``symfold.numerics.continuation.ContinuationResult``), the bistrip's
(``symfold.bistrip.path.BistripPath``, and ``symfold.bistrip.contact_nlp.ContactPath`` past first contact)
and the shell's (``symfold.fem.path.FemPathResult``). Each stores either a tuple of point results (one
field per quantity) or, as the shell path, one array per quantity; :meth:`PathResult.sample` reads both the
same way, and ``load``, ``energy``, ``stable`` are the columns the paths share. The base adds no dataclass
field, so a path's fields, its ``to_dict()`` and its JSON keys are its own.
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np

from symfold.errors import SpecError
from symfold.results import Result

#: the columns the paths share (each path has those of them its equilibria carry)
SHARED_COLUMNS = ("load", "energy", "stable")


class PathResult(Result):
    """A traced path: ``sample(*names)`` gives its columns as arrays, ``load``/``energy``/``stable`` the shared ones.

    A subclass (a frozen dataclass) names its columns in ``COLUMNS``; ``BRANCHES`` names its fields holding
    points (the first is the default; e.g. ``points`` and ``unloading``), or is empty when the columns are
    array fields of the result itself.
    """

    COLUMNS: ClassVar[tuple[str, ...]] = SHARED_COLUMNS
    BRANCHES: ClassVar[tuple[str, ...]] = ("points",)

    def sample(self, *names: str, branch: str | None = None) -> dict[str, np.ndarray]:
        """{name: the column's array, one entry per point} for ``names`` (default: every one of ``COLUMNS``),
        read from the points of ``branch`` (default: the first of ``BRANCHES``). Any field of the points is a
        column; SpecError naming the column (or the branch) that the path does not have."""
        names = names or self.COLUMNS
        if not self.BRANCHES:
            if branch is not None:
                raise SpecError("branch", f"{type(self).__name__} has no branches of points")
            return {name: np.asarray(self._array_field(name)) for name in names}
        branch = self.BRANCHES[0] if branch is None else branch
        if branch not in self.BRANCHES:
            raise SpecError("branch", f"{type(self).__name__} has no branch {branch!r} (its branches: "
                                      f"{', '.join(self.BRANCHES)})")
        points = getattr(self, branch)
        out = {}
        for name in names:
            if points and not hasattr(points[0], name):
                raise SpecError(name, f"no such column of {type(self).__name__} (its columns: "
                                      f"{', '.join(self.COLUMNS)})")
            out[name] = np.array([getattr(point, name) for point in points])
        return out

    def _array_field(self, name: str):
        if name not in self.COLUMNS:
            raise SpecError(name, f"no such column of {type(self).__name__} (its columns: {', '.join(self.COLUMNS)})")
        return getattr(self, name)

    @property
    def load(self) -> np.ndarray:
        """The load at every point (in the path's own unit: c, P/(D ω), λ|N0| or P)."""
        return self.sample("load")["load"]

    @property
    def energy(self) -> np.ndarray:
        """The stored energy at every point."""
        return self.sample("energy")["energy"]

    @property
    def stable(self) -> np.ndarray:
        """Whether each point is stable (its Morse index 0)."""
        return self.sample("stable")["stable"]
