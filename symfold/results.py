"""The result protocol: small frozen dataclasses with ``to_dict()`` and ``to_json()``, solver facts in ``SolverInfo``.

Every result of a symfold computation subclasses :class:`Result`: ``to_dict()`` gives its fields
(numpy arrays and nested results as they are; fields marked ``serialise=False`` in their metadata,
such as interpolants or raw NLP vectors, left out) and ``to_json()`` the JSON text of that dict.
Every solved result carries a :class:`SolverInfo` (status, iterations, wall time, size).
"""
from __future__ import annotations

import dataclasses
import json
import math

import numpy as np


def jsonable(value):
    """Convert dataclasses, numpy arrays and scalars into JSON-ready Python objects (non-finite numbers
    become None)."""
    if value is None or isinstance(value, (str, bool, int)) and not isinstance(value, np.integer):
        return value
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        # whole arrays at C speed; element by element only where a non-finite value must become None
        if value.dtype.kind in "biu" or (value.dtype.kind == "f" and np.isfinite(value).all()):
            return value.tolist()
        return jsonable(value.tolist())
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        if hasattr(value, "to_dict"):
            return jsonable(value.to_dict())
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def to_json(value, indent: int | None = 2) -> str:
    """JSON text of any result, dict or array (non-finite numbers become null)."""
    return json.dumps(jsonable(value), indent=indent)


def internal(**kwargs):
    """A dataclass field left out of ``to_dict()``/``to_json()`` (interpolants, raw NLP vectors, meshes)."""
    return dataclasses.field(metadata={"serialise": False}, **kwargs)


class Result:
    """Mixin of every result dataclass: ``to_dict()`` and ``to_json()``."""

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.metadata.get("serialise", True)}

    def to_json(self, indent: int | None = 2) -> str:
        return to_json(self.to_dict(), indent=indent)


@dataclasses.dataclass(frozen=True)
class SolverInfo(Result):
    """How a numerical solve went: status, iterations, wall time, size."""

    status: str
    success: bool
    iterations: int
    wall_time_s: float
    nodes: int
    extra: dict = dataclasses.field(default_factory=dict)

    def to_dict(self):
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "extra"}
        out.update(self.extra)
        return out
