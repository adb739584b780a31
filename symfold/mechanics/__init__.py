"""Mechanics (Section 3): the crease NLP, Euler buckling, independent references and load paths.

Modules: ``reference_curve`` and ``intrinsic_curve`` (the curve), ``crease_nlp`` (the finite-shortening
energy-minimisation NLP), ``buckling`` (the critical load), ``buckling_reference`` (independent methods),
``path`` (load–shortening paths, on ``symfold.numerics.continuation``), ``path_accuracy``, ``path_summary``,
``finite_width_study`` and ``plots``. The generic methods they use (collocation, continuation, KKT systems,
stability, sparse LU) are in ``symfold.numerics``.
"""
