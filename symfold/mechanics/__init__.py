"""Mechanics (Section 3): collocation, Euler buckling, independent references, continuation and paths.

Modules: ``collocation`` (meshes and collocation equations), ``buckling`` (the finite-shortening
energy-minimisation NLP and the critical load), ``buckling_reference`` (independent methods),
``continuation`` (pseudo-arclength continuation with stability), ``path`` (load–shortening paths)
and ``plots``.
"""
