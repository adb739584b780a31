"""Numerical methods that know nothing of origami: deflation (more than one solution of a square system).

The layer sits above the foundation and below geometry, mechanics and bistrip (tests/test_layers.py).
"""
