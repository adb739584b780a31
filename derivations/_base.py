"""The unit of code generation: a named SymPy function with named inputs and outputs."""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class SymbolicFunction:
    """A SymPy map ``inputs -> outputs`` to be emitted as one CasADi ``Function``.

    ``inputs`` and ``outputs`` are ``(name, expression)`` pairs; an input is a ``Symbol`` or a
    column ``Matrix`` of symbols, an output a scalar expression or a ``Matrix``. ``doc`` is one
    line that says what the function is and cites the paper's equation label.
    """

    name: str
    inputs: tuple
    outputs: tuple
    doc: str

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
