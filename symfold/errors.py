"""Errors raised for bad input and failed solves; each names the field or station at fault."""
from __future__ import annotations


class SymfoldError(Exception):
    """Base class of every error symfold raises on purpose."""

    def __reduce__(self):
        # rebuilt from its text and attributes (field, station, status, ...), not by calling __init__ again:
        # an error raised in a worker or forked process reaches the parent as itself
        return _rebuild, (type(self), str(self), dict(self.__dict__))


def _rebuild(cls, text: str, state: dict):
    error = cls.__new__(cls)
    Exception.__init__(error, text)
    error.__dict__.update(state)
    return error


class SpecError(SymfoldError, ValueError):
    """A malformed, incomplete or inconsistent input specification; names the field."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"{field}: {message}")


class GeometryError(SymfoldError, ValueError):
    """Input geometry that admits no folded state; names the arclength station at fault."""

    def __init__(self, message: str, station: float | None = None, field: str | None = None):
        self.station = station
        self.field = field
        where = []
        if field:
            where.append(field)
        if station is not None:
            where.append(f"at s = {station:.6g}")
        prefix = (" ".join(where) + ": ") if where else ""
        super().__init__(prefix + message)


class SolverError(SymfoldError, RuntimeError):
    """IPOPT (or another solver) did not converge; carries its status and what to try."""

    def __init__(self, message: str, status: str, iterations: int | None = None, hint: str | None = None):
        self.message = message  # without the status and hint (for a message that wraps this one)
        self.status = status
        self.iterations = iterations
        self.hint = hint
        text = f"{message} (solver status: {status}"
        if iterations is not None:
            text += f", {iterations} iterations"
        text += ")"
        if hint:
            text += f". Try: {hint}"
        super().__init__(text)


class OutputError(SymfoldError, OSError):
    """An output that cannot be written (a bad target, a full disk, a read-only folder); names the option."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"{field}: {message}")
