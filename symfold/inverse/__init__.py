"""Inverse design of the degenerate crease: the reference curve whose Euler buckling load meets a goal.

``goal`` reads GOAL.toml, ``family`` holds the curve families (κg(s) a Bernstein polynomial; one
coefficient is the arc), ``sensitivity`` the load's gradient from the buckling NLP, ``optimise`` the outer
problem (:func:`symfold.inverse.optimise.design`, SLSQP), ``outer_ipopt`` IPOPT as its alternative outer
solver, ``shape`` objective (c): the folded crease through given 3D points (κ, τ and the interfaces' κg),
``plots`` the figures (docs/design.md).
"""
