"""The layers stay apart: numerics never import SymPy at run time; derivations never import numerics."""
import ast
import functools
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import symfold

ROOT = Path(symfold.__file__).resolve().parents[1]


def test_numerics_do_not_import_sympy():
    modules = [m.name for m in pkgutil.walk_packages(symfold.__path__, "symfold.")
               if m.name != "symfold.codegen" and not m.name.startswith("symfold.derivations")
               and not m.name.endswith(".__main__")]
    assert {"symfold.bistrip.transcription", "symfold.cli.commands.fold", "symfold.reproduce.path"} <= set(modules)
    modules += [f"symfold.generated.{p.stem}" for p in (ROOT / "generated").glob("*.py")]
    code = ("import importlib, sys\n"
            f"for name in {modules!r}: importlib.import_module(name)\n"
            "from symfold import generated\n"
            "print('sympy' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False", "a numerics module imported SymPy"


def test_derivations_import_only_sympy_and_the_standard_library():
    forbidden = {"numpy", "scipy", "casadi", "matplotlib", "symfold"}
    for path in (ROOT / "derivations").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            for name in names:
                assert name.split(".")[0] not in forbidden, f"{path.name} imports {name}"


def test_each_layer_imports_only_the_layers_below():
    """Foundation < numerics < geometry < mechanics < bistrip < fem < inverse < sweep < view < reproduce < cli
    (docs/architecture.md)."""
    order = ["foundation", "numerics", "geometry", "mechanics", "bistrip", "fem", "inverse", "sweep", "view",
             "reproduce", "cli"]

    def layer(module):
        parts = module.split(".")
        return parts[1] if len(parts) >= 2 and parts[1] in order else "foundation"

    for path in (ROOT / "symfold").rglob("*.py"):
        module = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        own = order.index(layer(module)) if layer(module) in order else 0
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("symfold."):
                target = node.module
            elif isinstance(node, ast.Import):
                target = next((a.name for a in node.names if a.name.startswith("symfold.")), None)
            else:
                continue
            if target is None or target.startswith(("symfold.generated", "symfold.derivations")):
                continue
            assert order.index(layer(target)) <= own, f"{module} imports {target} from a layer above it"


def test_public_api_resolves_and_import_is_cheap():
    """Every name in symfold.__all__ resolves; ``import symfold`` alone loads neither CasADi nor SciPy."""
    for name in symfold.__all__:
        assert getattr(symfold, name) is not None, name
    out = subprocess.run([sys.executable, "-c", "import sys, symfold; print(sorted(m for m in ('casadi', 'scipy', "
                          "'matplotlib', 'sympy') if m in sys.modules))"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_results_become_json_with_non_finite_numbers_as_null():
    """jsonable: whole arrays converted at once, NaN and ±inf (arrays, numpy and Python scalars) become null."""
    import json
    from dataclasses import dataclass

    import numpy as np

    from symfold.results import Result, jsonable

    @dataclass(frozen=True)
    class Point(Result):
        load: float
        shape: np.ndarray

    value = {1: np.array([1.5, np.nan, -np.inf]), "ints": np.arange(3, dtype=np.int32), "flag": np.bool_(True),
             "count": np.int64(7), "single": np.float32(0.5), "mixed": [np.inf, 2, True, None, "x"],
             "points": (Point(load=np.float64(np.nan), shape=np.ones((2, 2))),), "flags": np.array([True, False])}
    converted = jsonable(value)
    assert converted == {"1": [1.5, None, None], "ints": [0, 1, 2], "flag": True, "count": 7, "single": 0.5,
                         "mixed": [None, 2, True, None, "x"], "points": [{"load": None, "shape": [[1.0, 1.0]] * 2}],
                         "flags": [True, False]}
    assert type(converted["count"]) is int and type(converted["flag"]) is bool
    json.dumps(converted, allow_nan=False)


# ---------------------------------------------------------------------- the rooms: cycles, private names, lazy imports

#: the packages a function may import on first use instead of at the top: heavy or optional dependencies
#: (and the generated builders, which load CasADi, and the derivations, which load SymPy). The one list of
#: documented lazy imports (docs/architecture.md); any other import belongs at the top of its module.
LAZY_IMPORTS = frozenset({"casadi", "scipy", "matplotlib", "mpl_toolkits", "plotly", "dask", "distributed", "sympy",
                          "symfold.generated", "symfold.derivations"})
#: (module, symfold package) pairs of the same kind: a layer (the package or any module in it) whose modules load
#: CasADi and SciPy, or many modules, imported on first use so that the importing module stays light
LAZY_LAYERS = {
    ("symfold.fem.reduced", "symfold.mechanics"): "the reduced models; symfold.fem (curve files, decks, the plate "
                                                  "check) is used without them",
    ("symfold.reproduce", "symfold.sweep"): "the sweep engine runs the sections; the command line reads SECTIONS "
                                            "from symfold.reproduce while building its parser (symfold --help), "
                                            "0.07 s of imports without the engine, 0.69 s with it",
    **{("symfold.sweep.targets", layer): "each adapter imports its own solver on first use, so that a sweep's "
                                         "worker loads only its target's (0.94 s of imports with buckle's, 1.96 s "
                                         "with every target's)"
       for layer in ("symfold.mechanics", "symfold.bistrip", "symfold.fem", "symfold.inverse")},
    **{(f"symfold.cli.commands.{path.stem}", layer): "the command line builds its parser from every command "
                                                     "module, for `symfold --help` too, so each imports the layers "
                                                     "its command runs inside run(): the parser took 0.24-0.44 s "
                                                     "of imports, 1.6-2.8 s with these layers at the top (numpy, "
                                                     "CasADi, tqdm); what every start loads anyway (symfold.errors, "
                                                     "atomic, validate, cli.options) is imported at the top"
       for path in (ROOT / "symfold" / "cli" / "commands").glob("*.py")
       for layer in ("symfold.bistrip", "symfold.mechanics", "symfold.numerics", "symfold.fem", "symfold.geometry",
                     "symfold.inverse", "symfold.sweep", "symfold.view", "symfold.cache", "symfold.codegen",
                     "symfold.progress", "symfold.results")},
}

#: the modules still holding function-level imports outside LAZY_IMPORTS, hidden cycles or private imports while
#: codegen's source is hashed into every generated header: its one late ``import ast`` goes with the next regeneration
ALLOWED_FUNCTION_LEVEL = {"symfold.codegen": 1}
#: none left: every helper another module needs is public
ALLOWED_PRIVATE = frozenset()
#: none: the bistrip's frame guess sits below its model (bistrip/frames.py), the mesh limit in the transcription
ALLOWED_CYCLES = frozenset()


@functools.lru_cache(maxsize=1)
def _modules():
    """{module name: (its path, its syntax tree)} of every module of the package (parsed once)."""
    trees = {}
    for path in sorted((ROOT / "symfold").rglob("*.py")):
        if "generated" in path.relative_to(ROOT / "symfold").parts[:1]:
            continue
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        trees[name] = (path, ast.parse(path.read_text()))
    return trees


def _top_level(body):
    """The statements run when the module is imported (inside module-level if/try blocks too)."""
    for node in body:
        yield node
        for block in ("body", "orelse", "finalbody"):
            if isinstance(node, (ast.If, ast.Try)):
                yield from _top_level(getattr(node, block, []))
        for handler in getattr(node, "handlers", []):
            yield from _top_level(handler.body)


def _imports(module, path, tree):
    """(node, target module, imported names, at top level) for every import statement of a module."""
    top = {id(node) for node in _top_level(tree.body)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node, alias.name, [], id(node) in top
        elif isinstance(node, ast.ImportFrom):
            target = node.module or ""
            if node.level:
                base = module.split(".")[: len(module.split(".")) - node.level + (path.name == "__init__.py")]
                target = ".".join(base + ([node.module] if node.module else []))
            yield node, target, [alias.name for alias in node.names], id(node) in top


def _graph(trees):
    """{module: the package modules it imports}, at any level (a function-level import hides a cycle)."""
    edges = {name: set() for name in trees}
    for name, (path, tree) in trees.items():
        for _, target, names, _ in _imports(name, path, tree):
            for imported in names:
                if f"{target}.{imported}" in trees:
                    edges[name].add(f"{target}.{imported}")
                elif target in trees:
                    edges[name].add(target)
            if not names and target in trees:
                edges[name].add(target)
        edges[name].discard(name)
    return edges


def _cycles(edges):
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(node):
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(edges[node]):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while not component or component[-1] != node:
                component.append(stack.pop())
                on_stack.discard(component[-1])
            if len(component) > 1:
                found.append(tuple(sorted(component)))

    for node in sorted(edges):
        if node not in index:
            visit(node)
    return found


def _function_level_offenders(trees):
    offenders = {}
    for name, (path, tree) in trees.items():
        for node, target, names, top in _imports(name, path, tree):
            # `from symfold import view` imports the module symfold.view
            targets = [f"{target}.{n}" if f"{target}.{n}" in trees else target for n in names] or [target]
            lazy = all(any(t == root or t.startswith(root + ".") for root in LAZY_IMPORTS)
                       or any(name == module and (t == layer or t.startswith(layer + "."))
                              for module, layer in LAZY_LAYERS) for t in targets)
            if not top and not lazy and target != "__future__":
                offenders.setdefault(name, []).append(f"line {node.lineno}: {target}")
    return offenders


def _private_offenders(trees):
    """Imports of another module's ``_private`` name, or ``module._private`` through an imported module."""
    offenders = {}
    for name, (path, tree) in trees.items():
        modules = set()
        for node, target, names, _ in _imports(name, path, tree):
            if not target.startswith("symfold"):
                continue
            for alias in node.names:
                if isinstance(node, ast.ImportFrom) and f"{target}.{alias.name}" in trees:
                    modules.add(alias.asname or alias.name)
                elif isinstance(node, ast.Import) and alias.asname:
                    modules.add(alias.asname)
            for imported in names:
                if imported.startswith("_") and not imported.startswith("__") and target != name:
                    offenders.setdefault(name, []).append(f"{target}.{imported}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules \
                    and node.attr.startswith("_") and not node.attr.startswith("__"):
                offenders.setdefault(name, []).append(f"{node.value.id}.{node.attr}")
    return offenders


def _check(offenders, allowed, what):
    """No offender beyond ``allowed`` (a set of modules, or {module: the most offences it may hold})."""
    limit = allowed if isinstance(allowed, dict) else dict.fromkeys(allowed, float("inf"))
    unexpected = {name: found for name, found in offenders.items() if len(found) > limit.get(name, 0)}
    assert not unexpected, f"{what}: {unexpected}"
    stale = sorted(name for name in allowed if name not in offenders)
    assert not stale, f"{what}: allowed but no longer offending (remove from the list): {stale}"


def test_no_import_cycles_between_modules():
    """No two modules import each other, directly or around a loop, at any level (a function-level import
    hides a cycle, it does not remove it)."""
    cycles = _cycles(_graph(_modules()))
    unexpected = [cycle for cycle in cycles if cycle not in ALLOWED_CYCLES]
    assert not unexpected, f"import cycles: {unexpected}"
    stale = sorted(set(ALLOWED_CYCLES) - set(cycles))
    assert not stale, f"allowed cycles that are gone (remove them from the list): {stale}"


def test_no_module_imports_another_modules_private_names():
    """A helper another module needs is public where it lives (``module._helper`` is the module's own)."""
    _check(_private_offenders(_modules()), ALLOWED_PRIVATE, "private names imported from another module")


def test_function_level_imports_are_the_documented_lazy_ones():
    """Inside a function only LAZY_IMPORTS and LAZY_LAYERS (in the command line's adapters, the library they run, so
    that ``symfold --help`` stays cheap); every other import at the top of its module."""
    _check(_function_level_offenders(_modules()), ALLOWED_FUNCTION_LEVEL, "function-level imports")


def test_the_checks_find_what_they_look_for():
    """The three checks on a small made-up package: a cycle, a private import, a function-level import."""
    trees = {
        "symfold.a": (Path("a.py"), ast.parse("from symfold.b import _helper\n")),
        "symfold.b": (Path("b.py"), ast.parse("import numpy\n\ndef f():\n    from symfold import a\n"
                                              "    import scipy\n    import json\n")),
        "symfold.c": (Path("c.py"), ast.parse("from symfold import b\nb._helper()\n")),
    }
    assert _cycles(_graph(trees)) == [("symfold.a", "symfold.b")]
    assert _private_offenders(trees) == {"symfold.a": ["symfold.b._helper"], "symfold.c": ["b._helper"]}
    assert _function_level_offenders(trees) == {"symfold.b": ["line 4: symfold", "line 6: json"]}
    _check({"symfold.b": ["one"]}, {"symfold.b": 1}, "allowed")
    for offenders in ({"symfold.b": ["one", "two"]}, {}, {"symfold.c": ["one"]}):  # more, stale, another module
        with pytest.raises(AssertionError):
            _check(offenders, {"symfold.b": 1}, "allowed")


def test_the_command_line_parses_without_casadi_or_scipy():
    """Why the command modules import their library inside run(): building the parser (``symfold --help``) loads
    neither CasADi nor SciPy nor matplotlib."""
    code = ("import sys; from symfold.cli.main import build_parser; build_parser(); "
            "print(sorted(m for m in ('casadi', 'scipy', 'matplotlib', 'sympy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


#: command modules allowed beyond 200 lines, with their length (none: the bistrip command's options and help are in
#: symfold/cli/bistrip_arguments.py)
LONG_COMMANDS = {}


def test_command_modules_are_adapters_of_at_most_200_lines():
    lengths = {path.stem: len(path.read_text().splitlines())
               for path in (ROOT / "symfold" / "cli" / "commands").glob("*.py") if path.stem != "__init__"}
    assert {name: n for name, n in lengths.items() if n > LONG_COMMANDS.get(name, 200)} == {}
