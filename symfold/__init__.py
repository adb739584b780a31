"""symfold: geometry and mechanics of non-Euclidean curved-crease origami.

SymPy derives the equations (``derivations/``), ``symfold regenerate`` emits them as CasADi
functions (``generated/``), and the numerics here build folded shapes and solve boundary-value
problems by direct collocation with IPOPT. Nothing here imports SymPy at run time.
"""
__version__ = "0.1.0"
