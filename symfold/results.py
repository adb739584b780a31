"""Helpers for result objects: small frozen dataclasses with ``.to_json()``."""
from __future__ import annotations

import dataclasses
import json
import math

import numpy as np


def jsonable(value):
    """Convert dataclasses, numpy arrays and scalars into JSON-ready Python objects."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        if hasattr(value, "to_dict"):
            return jsonable(value.to_dict())
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    return value


def to_json(value, indent: int | None = 2) -> str:
    return json.dumps(jsonable(value), indent=indent)


@dataclasses.dataclass(frozen=True)
class SolverInfo:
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
