"""The bistrip model (Section 4, Appendix B): the crease as two anisotropic Kirchhoff rods.

Modules, bottom to top (docs/architecture.md): ``frames`` (the fixed-frame layout, the frame guess),
``model`` (parameters, the generated right-hand side, results), ``guess`` (initial shapes), ``formulation``
(the regular state or Appendix B's), ``ends`` (paper, pinned and clamped end conditions), ``problem`` (what is
solved: one object for direct solves, paths and searches), ``assemble`` (a solved state as a result),
``equations`` (the collocation equations on one mesh), ``backends`` (``ipopt``, ``newton``, ``fatrop``: one
file each), ``transcription`` (one mesh: the options, the NLP inputs, the back ends in turn), ``accuracy``,
``continuation`` / ``unloaded`` / ``reach`` (the load factor from zero), ``solve`` (the strategy: direct,
continuation, the second route, accuracy), ``stability`` (the energy's second variation), ``branches`` (every
equilibrium at a load, by deflation), ``path`` and ``path_plots`` (force-displacement paths); at the side
``strips`` (the strips as developable surfaces and their intersection test), ``crosscheck`` (scipy
``solve_bvp``), ``contact``, ``contact_nlp`` and ``contact_surface`` (contact as a constraint), ``presets``
(the six modes of Fig. 6), ``plots`` and ``summary``.
"""
from symfold.bistrip.branches import bistrip_branches
from symfold.bistrip.crosscheck import compare, solve_bistrip_scipy
from symfold.bistrip.guess import InitialGuess, uniform_state_curvature
from symfold.bistrip.model import STATE_NAMES, TORSION_ENDS, BistripParameters, BistripResult
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.presets import MODES, PAPER_FEATURES, ModePreset, feature_check, mode_features
from symfold.bistrip.solve import solve_bistrip
from symfold.bistrip.transcription import METHODS

__all__ = ["BistripParameters", "BistripResult", "InitialGuess", "MODES", "METHODS", "ModePreset",
           "PAPER_FEATURES", "STATE_NAMES", "TORSION_ENDS", "bistrip_branches", "compare", "feature_check",
           "mode_features",
           "solve_bistrip", "solve_bistrip_scipy", "trace_bistrip_path", "uniform_state_curvature"]
