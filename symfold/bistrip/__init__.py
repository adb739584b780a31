"""The bistrip model (Section 4, Appendix B): the crease as two anisotropic Kirchhoff rods.

Modules, bottom to top: ``model`` (parameters, the generated right-hand side, results), ``guess``
(initial shapes), ``ends`` (paper, pinned and clamped end conditions), ``problem`` (what is solved),
``assemble`` (a solved state as a result), ``formulation`` (the regular state or Appendix B's),
``transcription`` (collocation, IPOPT and Newton), ``solve`` (direct, continuation, accuracy), ``fatrop``
(the same equations in stage form), ``strips`` (the strips as developable surfaces and their
intersection test), ``crosscheck`` (scipy ``solve_bvp``), ``continuation`` / ``unloaded`` / ``reach``
(the load factor from zero), ``stability`` (the energy's second variation), ``path`` and ``path_plots``
(force-displacement paths), ``branches`` (every equilibrium at a load, by deflation),
``presets`` (the six modes of Fig. 6), ``plots`` and ``summary``.
"""
from symfold.bistrip.crosscheck import compare, solve_bistrip_scipy
from symfold.bistrip.guess import InitialGuess, uniform_state_curvature
from symfold.bistrip.model import STATE_NAMES, TORSION_ENDS, BistripParameters, BistripResult
from symfold.bistrip.presets import MODES, PAPER_FEATURES, ModePreset, feature_check, mode_features
from symfold.bistrip.solve import solve_bistrip
from symfold.bistrip.transcription import METHODS


def trace_bistrip_path(*args, **kwargs):
    """Force-displacement path of the bistrip (``symfold.bistrip.path.trace_bistrip_path``)."""
    from symfold.bistrip.path import trace_bistrip_path as trace

    return trace(*args, **kwargs)

def bistrip_branches(*args, **kwargs):
    """The distinct equilibria at a load by deflated Newton (``symfold.bistrip.branches.bistrip_branches``)."""
    from symfold.bistrip.branches import bistrip_branches as branches

    return branches(*args, **kwargs)


__all__ = ["BistripParameters", "BistripResult", "InitialGuess", "MODES", "METHODS", "ModePreset",
           "PAPER_FEATURES", "STATE_NAMES", "TORSION_ENDS", "bistrip_branches", "compare", "feature_check",
           "mode_features",
           "solve_bistrip", "solve_bistrip_scipy", "trace_bistrip_path", "uniform_state_curvature"]
