"""symfold: geometry and mechanics of non-Euclidean curved-crease origami.

SymPy derives the equations (``derivations/``), ``symfold regenerate`` emits them as CasADi
functions (``generated/``), and the numerics here build folded shapes and solve boundary-value
problems by direct collocation with IPOPT. Nothing here imports SymPy at run time.

One entry point per capability (each imported on first use, so ``import symfold`` is cheap); their
defaults are the CLI's:

=====================  =====================================================================
``load_spec``          read and validate a TOML fold spec (``FoldSpec``); ``parse_spec`` from a dict
``fold_spec``          fold every branch of a spec (``FoldResults``); ``write_results`` writes files
``fold_file``          ``load_spec`` then ``fold_spec`` of a TOML file
``critical_load``      Euler buckling load of the two-arc origami (``BucklingResult``)
``trace_path``         load–shortening path beyond buckling (``LoadPath``)
``solve_bistrip``      bistrip large-deformation BVP at a load (``BistripResult``)
``trace_bistrip_path`` bistrip force–displacement path, same arguments as ``solve_bistrip``
``bistrip_mode``       one of the six presets of Fig. 6, solved
``design``             the crease curve whose buckling load meets a goal (``DesignResult``)
``fem_buckle``         CalculiX shell buckling modes beside the reduced model (needs ``ccx``)
``fem_path``           CalculiX nonlinear load–shortening path beside ``trace_path``
``fem_width_sweep``    CalculiX loads as the strip width goes to zero, extrapolated
``reproduce``          every figure and table of the paper into a folder
``sweep``              a command over a grid of options, on Dask, resumable (``SweepResult``)
``regenerate``         emit ``generated/`` from ``derivations/`` (needs SymPy)
=====================  =====================================================================

Results: ``FoldResults``, ``BucklingResult``, ``LoadPath``, ``BistripResult``, ``BistripParameters``,
``SolverInfo``; the strategy objects every solve takes: ``Collocation`` (the mesh), ``SolverOptions`` (method,
tolerances, limits); errors: ``SymfoldError`` and its kinds ``SpecError``, ``GeometryError``, ``SolverError``.
"""
import importlib as _importlib

__version__ = "0.1.0"

#: public name -> "module:attribute" (imported on first access)
_ENTRY_POINTS = {
    "load_spec": "symfold.geometry.spec:load_spec",
    "parse_spec": "symfold.geometry.spec:parse_spec",
    "FoldSpec": "symfold.geometry.spec:FoldSpec",
    "fold_spec": "symfold.geometry.pipeline:fold_spec",
    "fold_file": "symfold.geometry.pipeline:fold_file",
    "write_results": "symfold.geometry.pipeline:write_results",
    "FoldResults": "symfold.geometry.pipeline:FoldResults",
    "critical_load": "symfold.mechanics.buckling:critical_load",
    "BucklingResult": "symfold.mechanics.buckling:BucklingResult",
    "trace_path": "symfold.mechanics.path:trace_path",
    "LoadPath": "symfold.mechanics.path:LoadPath",
    "solve_bistrip": "symfold.bistrip.solve:solve_bistrip",
    "trace_bistrip_path": "symfold.bistrip.path:trace_bistrip_path",
    "bistrip_mode": "symfold.bistrip.presets:solve_mode",
    "BistripParameters": "symfold.bistrip.model:BistripParameters",
    "BistripResult": "symfold.bistrip.model:BistripResult",
    "design": "symfold.inverse.optimise:design",
    "DesignResult": "symfold.inverse.optimise:DesignResult",
    "fem_buckle": "symfold.fem.buckling:buckle",
    "fem_path": "symfold.fem.path:trace_path",
    "fem_width_sweep": "symfold.fem.study:width_sweep",
    "reproduce": "symfold.reproduce:reproduce",
    "sweep": "symfold.sweep:",  # the package itself, callable: symfold.sweep(SWEEP.toml, out=DIR)
    "regenerate": "symfold.codegen:regenerate",
    "SolverInfo": "symfold.results:SolverInfo",
    "Collocation": "symfold.numerics.strategy:Collocation",
    "SolverOptions": "symfold.numerics.strategy:SolverOptions",
    "SymfoldError": "symfold.errors:SymfoldError",
    "SpecError": "symfold.errors:SpecError",
    "GeometryError": "symfold.errors:GeometryError",
    "SolverError": "symfold.errors:SolverError",
}

__all__ = sorted(_ENTRY_POINTS) + ["__version__"]


def __getattr__(name):
    target = _ENTRY_POINTS.get(name)
    if target is None:
        raise AttributeError(f"module 'symfold' has no attribute {name!r}")
    module, attribute = target.split(":")
    value = _importlib.import_module(module)
    value = getattr(value, attribute) if attribute else value
    globals()[name] = value
    return value


def __dir__():
    return list(__all__)
