"""Symbolic derivations of symfold (pure SymPy; never imports numerics).

Each module ``derivations/<name>.py`` derives named expressions from the paper's premises and
exposes ``functions()``: the list of :class:`SymbolicFunction` that ``symfold regenerate`` emits
into ``generated/<name>.py`` as CasADi SX functions.
"""
from ._base import SymbolicFunction

__all__ = ["SymbolicFunction"]
