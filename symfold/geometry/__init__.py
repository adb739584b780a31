"""Geometry (Section 2): reference curves, the crease and its Frenet frame, folding, specs and exports.

Modules: ``curves`` (planar reference curves), ``crease`` (the deformed crease from points or from
curvature and torsion), ``frenet`` (Frenet–Serret integration), ``fold`` (flanks, branches and the
admissible domain), ``spec`` (the TOML fold spec), ``export`` (OBJ, SVG, FOLD, PNG) and
``pipeline`` (fold a spec and write every branch).
"""
