"""The layers stay apart: numerics never import SymPy at run time; derivations never import numerics."""
import ast
import pkgutil
import subprocess
import sys
from pathlib import Path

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
