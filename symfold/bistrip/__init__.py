"""The bistrip model (Section 4, Appendix B): the crease as two anisotropic Kirchhoff rods.

Modules, bottom to top: ``model`` (parameters, the generated right-hand side, results), ``guess``
(initial shapes), ``transcription`` (collocation, IPOPT and Newton), ``strips`` (the strips as
developable surfaces and their intersection test), ``crosscheck`` (scipy ``solve_bvp``),
``presets`` (the six modes of Fig. 6) and ``plots``.
"""
from symfold.bistrip.crosscheck import compare, solve_bistrip_scipy
from symfold.bistrip.guess import InitialGuess, uniform_state_curvature
from symfold.bistrip.model import STATE_NAMES, TORSION_ENDS, BistripParameters, BistripResult
from symfold.bistrip.presets import MODES, PAPER_FEATURES, ModePreset, feature_check, mode_features
from symfold.bistrip.transcription import METHODS, solve_bistrip

__all__ = ["BistripParameters", "BistripResult", "InitialGuess", "MODES", "METHODS", "ModePreset",
           "PAPER_FEATURES", "STATE_NAMES", "TORSION_ENDS", "compare", "feature_check", "mode_features",
           "solve_bistrip", "solve_bistrip_scipy", "uniform_state_curvature"]
