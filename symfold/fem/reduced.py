"""The reduced (Sadowsky) models the shell results are compared with: ``symfold buckle`` and ``symfold path``.

The only place symfold.fem reaches the mechanics layer.
"""
from __future__ import annotations

import functools

from symfold.errors import SymfoldError

REDUCED_MODES = ("overlaid", "symmetric")


def _mechanics():
    """The reduced models, imported on first use: they load CasADi and SciPy, which ``import symfold.fem`` (a
    curve file, a deck, ``symfold fem plate``) does not need (a documented lazy import, tests/test_layers.py)."""
    from symfold.mechanics import buckling, path

    return buckling, path


@functools.lru_cache(maxsize=64)
def critical_load_coefficient(mode: str, arc_angle_deg: float, collocation=None, solver=None) -> float:
    """c of P = c π D ω κg² from ``symfold buckle`` (eq:eP1, eq:eP2) for the overlaid or symmetric mode; ``collocation``
    and ``solver`` (``symfold.numerics.strategy``) as :func:`symfold.mechanics.buckling.critical_load` takes them."""
    buckling, _ = _mechanics()
    return float(buckling.critical_load(mode, float(arc_angle_deg), collocation=collocation,
                                        solver=solver).load_coefficient)


def critical_load_coefficients(arc_angle_deg: float, collocation=None, solver=None) -> dict:
    """Both modes' reduced critical loads (an entry is missing if its solve fails)."""
    out = {}
    for mode in REDUCED_MODES:
        try:
            out[mode] = critical_load_coefficient(mode, float(arc_angle_deg), collocation, solver)
        except SymfoldError:
            continue
    return out


def load_path(mode: str, arc_angle_deg: float, max_shortening: float, steps: int, show_progress: bool = False,
              collocation=None, solver=None):
    """The reduced model's load–shortening path (``symfold path --mode MODE``): (δy κg, c) arrays; ``collocation``
    and ``solver`` as :func:`symfold.mechanics.path.trace_path` takes them."""
    _, path = _mechanics()
    result = path.trace_path(mode, max_shortening, steps, arc_angle_deg=float(arc_angle_deg), geometry=False,
                             show_progress=show_progress, collocation=collocation, solver=solver)
    return result.shortening, result.load_coefficient, result.critical_load_coefficient
