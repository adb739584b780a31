"""Numerical methods that know nothing of origami.

Modules: ``collocation`` (meshes, grading and the collocation equations), ``kkt`` (the KKT system of a
parametric NLP and its Morse index), ``continuation`` (pseudo-arclength continuation of a parametric NLP),
``active_set`` (the same with inequality rows), ``arclength`` (pseudo-arclength continuation of a square
system, limit and branch points), ``stability`` (special points along a path), ``sparse_lu`` (SuperLU in a
bandwidth-reducing order) and ``deflation`` (more than one solution of a square system).

The layer sits above the foundation and below geometry, mechanics and bistrip (tests/test_layers.py).
"""
