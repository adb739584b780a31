"""One validator per kind of option or field: each returns the checked value or raises SpecError naming the field.

Shared by the TOML specs, the Python API and (through the command line's option mapping) the CLI, so
that the same kind of value is refused with the same words everywhere.
"""
from __future__ import annotations

import math
import os

from symfold.errors import SpecError


def number(value, field: str, *, positive: bool = False, nonnegative: bool = False, low: float | None = None,
           high: float | None = None, unit: str = "") -> float:
    """A finite real number (not a bool), optionally positive, non-negative or within [low, high]."""
    suffix = f" {unit}" if unit else ""
    if isinstance(value, bool):
        raise SpecError(field, f"must be a number{suffix}, got {value!r}")
    try:
        result = float(value)
    except OverflowError:
        digits = int(value.bit_length() * math.log10(2)) + 1 if isinstance(value, int) else None
        what = f"an integer of about {digits} digits" if digits else "a huge number"
        raise SpecError(field, f"is too large for a floating-point number (at most about 1.8e308), "
                               f"got {what}") from None
    except (TypeError, ValueError):
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise SpecError(field, f"must be a number{suffix}, got {type(value).__name__} {shown}") from None
    if not math.isfinite(result):
        raise SpecError(field, f"must be a finite number{suffix}, got {value!r}")
    if positive and result <= 0:
        raise SpecError(field, f"must be positive, got {result:g}")
    if nonnegative and result < 0:
        raise SpecError(field, f"must not be negative, got {result:g}")
    if low is not None and result < low:
        raise SpecError(field, f"must be at least {low:g}{suffix}, got {result:g}")
    if high is not None and result > high:
        raise SpecError(field, f"must be at most {high:g}{suffix}, got {result:g}")
    return result


def integer(value, field: str, *, low: int | None = None, high: int | None = None, what: str = "an integer") -> int:
    """An integer (not a bool, not a float) within [low, high]."""
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise SpecError(field, f"must be {what}, got {type(value).__name__} {value!r}")
    result = int(value)
    if low is not None and high is not None and not low <= result <= high:
        raise SpecError(field, f"must be {what} from {low} to {high}, got {result}")
    if low is not None and result < low:
        raise SpecError(field, f"must be at least {low}, got {result}")
    if high is not None and result > high:
        raise SpecError(field, f"must be at most {high}, got {result}")
    return result


def choice(value, field: str, choices) -> str:
    """One of the given strings."""
    choices = tuple(choices)
    if value not in choices:
        raise SpecError(field, f"must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def numbers(value, field: str, count) -> tuple:
    """``count`` finite numbers (``count`` an int or a tuple of allowed counts) from "a,b,c" or a sequence."""
    counts = count if isinstance(count, tuple) else (count,)
    wanted = " or ".join(str(c) for c in counts)
    if isinstance(value, str):
        parts = [part.strip() for part in value.split(",")]
    else:
        try:
            parts = list(value)
        except TypeError:
            raise SpecError(field, f"must be {wanted} numbers, got {value!r}") from None
    if len(parts) not in counts:
        raise SpecError(field, f"must be {wanted} comma-separated numbers, got {value!r}")
    out = []
    for part in parts:
        try:
            number_value = float(part)
        except (TypeError, ValueError, OverflowError):
            raise SpecError(field, f"must be {wanted} comma-separated numbers, got {value!r}") from None
        if not math.isfinite(number_value):
            raise SpecError(field, f"must be finite numbers, got {value!r}")
        out.append(number_value)
    return tuple(out)


#: the arc angles (degrees) the buckling solvers are verified for (tests/test_buckling.py sweeps the ends)
ARC_ANGLE_RANGE = (0.1, 359.99)


def arc_angle(value, field: str = "arc_angle") -> float:
    """The arc angle of the reference arcs, in degrees, within ``ARC_ANGLE_RANGE``."""
    angle = number(value, field, unit="degrees")
    low, high = ARC_ANGLE_RANGE
    if not low <= angle <= high:
        raise SpecError(field, f"must lie between {low:g} and {high:g} degrees (below, the load c ~ 24/(pi theta^2) "
                               f"loses its precision; at 360 the arcs close), got {angle:g}")
    return angle


def tolerance(value, field: str = "tol", low: float = 1e-12, high: float = 0.1) -> float:
    """A requested accuracy: positive, and within what double precision and the solvers can deliver."""
    result = number(value, field, positive=True)
    if not low <= result <= high:
        raise SpecError(field, f"must lie between {low:g} and {high:g} (below {low:g} round-off dominates), "
                               f"got {result:g}")
    return result


#: Poisson's ratio of an isotropic elastic material: -1 < nu < 1/2 (the bulk and shear moduli positive)
POISSON_RANGE = (-1.0, 0.5)


def poisson(value, field: str = "poisson") -> float:
    """Poisson's ratio, strictly between -1 and 0.5 (at either end D = E h^3/(12 (1 - nu^2)) or the bulk
    modulus is infinite)."""
    result = number(value, field)
    low, high = POISSON_RANGE
    if not low < result < high:
        raise SpecError(field, f"must lie strictly between {low:g} and {high:g} (an isotropic elastic material), "
                               f"got {result:g}")
    return result


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity where the platform reports it, else all)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def threads(value, field: str = "threads") -> int:
    """A thread count: 1 to the cores this process may use."""
    return integer(value, field, low=1, high=usable_cores(), what="a thread count (at most the cores this process "
                                                                   "may use)")
