"""symfold: geometry and mechanics of non-Euclidean curved-crease origami.

SymPy derives the equations (``derivations/``), ``symfold regenerate`` emits them as CasADi
functions (``generated/``), and the numerics here build folded shapes and solve boundary-value
problems by direct collocation with IPOPT. Nothing here imports SymPy at run time.
"""
__version__ = "0.1.0"


def __getattr__(name):
    """Lazy top-level API: ``symfold.fold_spec``, ``symfold.load_spec`` (imports their modules on first use)."""
    if name in ("fold_spec", "fold_file", "write_results"):
        from symfold.commands import fold as _fold_command

        return getattr(_fold_command, name)
    if name in ("load_spec", "parse_spec"):
        from symfold import spec as _spec

        return getattr(_spec, name)
    raise AttributeError(f"module 'symfold' has no attribute {name!r}")
