"""The layers stay apart: numerics never import SymPy at run time; derivations never import numerics."""
import ast
import pkgutil
import subprocess
import sys
from pathlib import Path

import symfold

ROOT = Path(symfold.__file__).resolve().parents[1]


def test_numerics_do_not_import_sympy():
    modules = [f"symfold.{m.name}" for m in pkgutil.iter_modules(symfold.__path__) if m.name != "codegen"]
    modules += [f"symfold.cli.commands.{m.name}" for m in pkgutil.iter_modules([str(ROOT / "symfold" / "commands")])]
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
