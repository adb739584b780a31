"""The unit of code generation: a named SymPy function with named inputs, outputs and vector elements."""
from __future__ import annotations

import random
from dataclasses import dataclass, field

import sympy as sp


@dataclass(frozen=True)
class Domain:
    """Where a function's inputs make sense, for sampling test points (the generated-code contract test).

    Each input symbol is drawn uniformly from ``ranges[symbol]`` (default ``DEFAULT_RANGE``) or from
    ``choices[symbol]`` (symbols declared positive: ``POSITIVE_RANGE``); a point is kept when every
    relation in ``conditions`` holds.
    """

    ranges: dict = field(default_factory=dict)
    choices: dict = field(default_factory=dict)
    conditions: tuple = ()

    DEFAULT_RANGE = (-1.5, 1.5)
    POSITIVE_RANGE = (0.2, 1.5)  # for symbols declared positive or non-negative

    def sample(self, symbols, count: int, seed: int) -> list[dict]:
        """``count`` points {symbol: value} satisfying the conditions, reproducibly from ``seed``."""
        rng = random.Random(seed)
        checks = [sp.lambdify(list(symbols), condition, "math") for condition in self.conditions]
        points, tries = [], 0
        while len(points) < count:
            tries += 1
            if tries > 1000 * count:
                raise ValueError("the domain's conditions reject almost every point of its ranges")
            values = []
            for symbol in symbols:
                if symbol in self.choices:
                    values.append(rng.choice(self.choices[symbol]))
                else:
                    default = self.POSITIVE_RANGE if symbol.is_positive or symbol.is_nonnegative else self.DEFAULT_RANGE
                    low, high = self.ranges.get(symbol, default)
                    values.append(rng.uniform(low, high))
            if all(bool(check(*values)) for check in checks):
                points.append(dict(zip(symbols, values)))
        return points


@dataclass(frozen=True)
class SymbolicFunction:
    """A SymPy map ``inputs -> outputs`` to be emitted as one CasADi ``Function``.

    ``inputs`` and ``outputs`` are ``(name, expression)`` pairs; an input is a ``Symbol`` or a
    column ``Matrix`` of symbols, an output a scalar expression or a ``Matrix``. ``elements`` names
    the entries of vector inputs and outputs ({name: (element names, in order)}); the generated
    module exports these names so that the numerics index vectors by name. ``doc`` is one line that
    says what the function is and cites the paper's equation label; ``domain`` says where the
    inputs make sense (for the contract test of the generated code).
    """

    name: str
    inputs: tuple
    outputs: tuple
    doc: str
    elements: dict = field(default_factory=dict)
    domain: Domain = field(default_factory=Domain)

    def __post_init__(self):
        seen = set()
        for label, value in self.inputs:
            symbols = list(value) if isinstance(value, sp.MatrixBase) else [value]
            for symbol in symbols:
                if not isinstance(symbol, sp.Symbol):
                    raise TypeError(f"{self.name}: input {label!r} must be symbols, got {symbol!r}")
                if symbol in seen:
                    raise ValueError(f"{self.name}: symbol {symbol} appears twice among the inputs")
                seen.add(symbol)
        free = set()
        for _, value in self.outputs:
            free |= sp.sympify(value).free_symbols
        missing = free - seen
        if missing:
            raise ValueError(f"{self.name}: outputs depend on symbols that are not inputs: {sorted(map(str, missing))}")
        shapes = {label: (value.shape[0] * value.shape[1] if isinstance(value, sp.MatrixBase) else 1)
                  for label, value in self.inputs + self.outputs}
        for label, names in self.elements.items():
            if label not in shapes:
                raise ValueError(f"{self.name}: elements given for {label!r}, which is not an input or output")
            if len(names) != shapes[label] or len(set(names)) != len(names):
                raise ValueError(f"{self.name}: {label!r} has {shapes[label]} entries but {len(names)} distinct "
                                 f"element names")
        for label, size in shapes.items():
            if size > 1 and label not in self.elements:
                raise ValueError(f"{self.name}: vector {label!r} needs element names (elements={{...}})")

    @property
    def input_symbols(self) -> list:
        """Every input symbol, in the order of the inputs and their entries."""
        out = []
        for _, value in self.inputs:
            out.extend(list(value) if isinstance(value, sp.MatrixBase) else [value])
        return out
