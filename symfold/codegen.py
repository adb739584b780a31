"""Emit the SymPy derivations as readable Python that builds CasADi SX functions.

One function, :func:`generate_all`, renders every file of ``generated/``; ``symfold regenerate``
writes its result, and ``symfold regenerate --check`` and the in-sync test compare against it.
SymPy is imported here only: this module is the code-generation tool, never used by the solvers.
"""
from __future__ import annotations

import difflib
import hashlib
import importlib
import json
import pkgutil
import textwrap
from pathlib import Path

HEADER = '''"""{title}

Generated from derivations/{module}.py by `symfold regenerate` — do not edit.
Derivation sha256: {digest} (over {hashed})
"""
# fmt: off
import functools

import casadi as ca
'''

IMPORTS = "import functools\n\nimport casadi as ca\n"

INIT_TEXT = '''"""CasADi functions emitted from derivations/ by `symfold regenerate` — do not edit.

Each module here is generated from the derivation of the same name; MANIFEST.json records the
derivation hashes, tool versions, signatures and operation counts.
"""
'''

#: Manifest fields that depend on the installed tools rather than on the derivations.
VOLATILE_MANIFEST_KEYS = ("tool_versions",)


def _printer_class():
    import sympy as sp
    from sympy.printing.pycode import PythonCodePrinter

    unary = {
        "sin": "ca.sin", "cos": "ca.cos", "tan": "ca.tan", "asin": "ca.asin", "acos": "ca.acos",
        "atan": "ca.atan", "sinh": "ca.sinh", "cosh": "ca.cosh", "tanh": "ca.tanh", "exp": "ca.exp",
        "log": "ca.log", "sign": "ca.sign", "floor": "ca.floor", "ceiling": "ca.ceil",
    }

    class CasadiPrinter(PythonCodePrinter):
        """Prints SymPy expressions as CasADi SX arithmetic."""

        def __init__(self, names):
            super().__init__({"fully_qualified_modules": False, "strict": False})
            self._names = names

        def _print_Symbol(self, expr):
            return self._names.get(expr, expr.name)

        def _print_Function(self, expr):
            name = type(expr).__name__
            if name in unary:
                return f"{unary[name]}({self._print(expr.args[0])})"
            raise NotImplementedError(f"no CasADi mapping for function {name}")

        _print_sin = _print_cos = _print_tan = _print_asin = _print_acos = _print_atan = _print_Function
        _print_sinh = _print_cosh = _print_tanh = _print_exp = _print_log = _print_sign = _print_Function
        _print_floor = _print_ceiling = _print_Function

        def _print_atan2(self, expr):
            return f"ca.atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"

        def _print_Abs(self, expr):
            return f"ca.fabs({self._print(expr.args[0])})"

        def _print_Max(self, expr):
            out = self._print(expr.args[0])
            for arg in expr.args[1:]:
                out = f"ca.fmax({out}, {self._print(arg)})"
            return out

        def _print_Min(self, expr):
            out = self._print(expr.args[0])
            for arg in expr.args[1:]:
                out = f"ca.fmin({out}, {self._print(arg)})"
            return out

        def _print_Pow(self, expr, rational=False):
            base, exponent = expr.args
            if exponent == sp.Rational(1, 2):
                return f"ca.sqrt({self._print(base)})"
            if exponent == -sp.Rational(1, 2):
                return f"1/ca.sqrt({self._print(base)})"
            if exponent == -1:
                return f"1/{self.parenthesize(base, 100)}"
            if exponent.is_Integer and exponent > 0:
                return f"{self.parenthesize(base, 100)}**{int(exponent)}"
            return f"{self.parenthesize(base, 100)}**({self._print(exponent)})"

        def _print_Rational(self, expr):
            return repr(float(expr))

        _print_Half = _print_Rational

        def _print_Float(self, expr):
            return repr(float(expr))

        def _print_Integer(self, expr):
            return f"{int(expr)}"

        def _print_Pi(self, expr):
            return "ca.pi"

        def _print_Infinity(self, expr):
            return "ca.inf"

        def _print_NegativeInfinity(self, expr):
            return "-ca.inf"

        def _print_Piecewise(self, expr):
            *cases, (last_value, last_cond) = expr.args
            out = self._print(last_value)
            if last_cond != True:  # noqa: E712 - SymPy truth value
                out = f"ca.if_else({self._print(last_cond)}, {out}, ca.nan)"
            for value, cond in reversed(cases):
                out = f"ca.if_else({self._print(cond)}, {self._print(value)}, {out})"
            return out

        def _print_Relational(self, expr):
            return f"({self._print(expr.lhs)} {expr.rel_op} {self._print(expr.rhs)})"

        def _print_And(self, expr):
            out = self._print(expr.args[0])
            for arg in expr.args[1:]:
                out = f"ca.logic_and({out}, {self._print(arg)})"
            return out

        def _print_Or(self, expr):
            out = self._print(expr.args[0])
            for arg in expr.args[1:]:
                out = f"ca.logic_or({out}, {self._print(arg)})"
            return out

        def _print_Not(self, expr):
            return f"ca.logic_not({self._print(expr.args[0])})"

        def _print_BooleanTrue(self, expr):
            return "1"

        def _print_BooleanFalse(self, expr):
            return "0"

    return CasadiPrinter


def _python_name(label: str) -> str:
    if not label.isidentifier():
        raise ValueError(f"input/output name {label!r} is not a Python identifier")
    return label


def render_function(fn) -> tuple[str, dict]:
    """Render one :class:`SymbolicFunction` as a cached builder; return (text, signature)."""
    import sympy as sp

    names = {}
    input_lines = []
    signature_inputs = []
    for label, value in fn.inputs:
        label = _python_name(label)
        if isinstance(value, sp.MatrixBase):
            symbols = list(value)
            input_lines.append(f'    {label} = ca.SX.sym("{label}", {len(symbols)})')
            for index, symbol in enumerate(symbols):
                names[symbol] = f"{label}[{index}]"
            signature_inputs.append([label, len(symbols), 1])
        else:
            input_lines.append(f'    {label} = ca.SX.sym("{label}")')
            names[value] = label
            signature_inputs.append([label, 1, 1])

    flat, shapes = [], []
    for label, value in fn.outputs:
        if isinstance(value, sp.MatrixBase):
            shapes.append((label, value.shape))
            flat.extend(list(value.T))  # column-major, as CasADi stores matrices
        else:
            shapes.append((label, (1, 1)))
            flat.append(sp.sympify(value))

    temporaries, reduced = sp.cse(flat, symbols=sp.numbered_symbols("w"), order="canonical")
    printer = _printer_class()(names)
    body = []
    for symbol, expr in temporaries:
        names[symbol] = symbol.name
        body.append(f"    {symbol.name} = {printer.doprint(expr)}")

    out_lines, cursor, signature_outputs = [], 0, []
    for label, (rows, cols) in shapes:
        label = _python_name(label)
        count = rows * cols
        parts = [printer.doprint(e) for e in reduced[cursor:cursor + count]]
        cursor += count
        if count == 1:
            out_lines.append(f"    {label} = ca.SX({parts[0]})")
        else:
            joined = ",\n        ".join(parts)
            out_lines.append(f"    {label} = ca.reshape(ca.vertcat(\n        {joined}), {rows}, {cols})")
        signature_outputs.append([label, rows, cols])

    def listing(items):
        wrapped = textwrap.wrap(", ".join(items), width=88, break_long_words=False, break_on_hyphens=False)
        return "[" + "\n         ".join(wrapped) + "]"

    in_names = listing(_python_name(label) for label, _ in fn.inputs)
    out_names = listing(_python_name(label) for label, _ in fn.outputs)
    in_quoted = listing(f'"{label}"' for label, _ in fn.inputs)
    out_quoted = listing(f'"{label}"' for label, _ in fn.outputs)
    text = "\n".join(
        [
            "@functools.lru_cache(maxsize=None)",
            f"def {fn.name}() -> ca.Function:",
            f'    """{fn.doc}"""',
            *input_lines,
            *body,
            *out_lines,
            "    return ca.Function(",
            f'        "{fn.name}",',
            f"        {in_names},",
            f"        {out_names},",
            f"        {in_quoted},",
            f"        {out_quoted},",
            "    )",
            "",
        ]
    )
    signature = {"inputs": signature_inputs, "outputs": signature_outputs, "cse_temporaries": len(temporaries)}
    return text, signature


def _operation_count(name: str, text: str) -> int:
    """CasADi SX instructions of one rendered function (executes our own emitted text)."""
    namespace: dict = {}
    exec(compile(IMPORTS + text, f"<generated {name}>", "exec"), namespace)  # noqa: S102 - our own emitted text
    return int(namespace[name]().n_instructions())


def _literal(value, indent: int = 0) -> str:
    """A Python literal of nested dicts/tuples of str, int, float, one key per line at the top level."""
    if isinstance(value, dict):
        pad = " " * (indent + 4)
        items = [f"{pad}{key!r}: {_literal(item, indent + 4)}," for key, item in value.items()]
        return "{\n" + "\n".join(items) + "\n" + " " * indent + "}"
    if isinstance(value, (tuple, list)):
        inner = ", ".join(_literal(item, indent) for item in value)
        return f"({inner},)" if len(value) == 1 else f"({inner})"
    if isinstance(value, (str, int, float, bool)) or value is None:
        return repr(value)
    raise TypeError(f"cannot emit {value!r} as a constant")


def _names_block(functions, constants: dict) -> str:
    """Module constants: every function's inputs/outputs with their sizes, the vectors' element names,
    and the derivation's own constants."""
    signatures, elements = {}, {}
    for fn in functions:
        def shape(value):
            import sympy as sp

            return value.shape[0] * value.shape[1] if isinstance(value, sp.MatrixBase) else 1

        signatures[fn.name] = {"inputs": tuple((label, shape(v)) for label, v in fn.inputs),
                               "outputs": tuple((label, shape(v)) for label, v in fn.outputs)}
        for label, names in fn.elements.items():
            names = tuple(names)
            if elements.get(label, names) != names:
                raise ValueError(f"vector {label!r} has two different element lists in one derivation")
            elements[label] = names
    lines = ["", "",
             "#: Every function's inputs and outputs, in order, as (name, number of entries).",
             f"SIGNATURES = {_literal(signatures)}",
             "",
             "#: The names of the entries of each vector input and output, in order (index vectors by these).",
             f"ELEMENTS = {_literal(elements)}"]
    for name, value in constants.items():
        if not name.isidentifier() or not name.isupper():
            raise ValueError(f"derivation constant {name!r} must be an UPPER_CASE identifier")
        lines += ["", f"#: {value[1]}", f"{name} = {_literal(value[0])}"]
    return "\n".join(lines) + "\n"


def derivation_modules() -> list[str]:
    """Names of the derivation modules that define ``functions()`` (sorted)."""
    import symfold.derivations as package

    names = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"symfold.derivations.{info.name}")
        if hasattr(module, "functions"):
            names.append(info.name)
    return sorted(names)


def _derivation_imports(path: Path) -> set[str]:
    """Names of the derivation modules a derivation file imports (``from . import x``, ``from .x import``)."""
    import ast

    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and node.module:
                names.add(node.module.split(".")[0])
            elif node.level == 1:
                names.update(alias.name for alias in node.names)
            elif node.module and node.module.startswith("symfold.derivations."):
                names.add(node.module.split(".")[2])
    return names


def hashed_files(module) -> list[Path]:
    """What a generated module depends on: its derivation, the derivations it imports (transitively),
    ``_base.py`` and this code generator."""
    folder = Path(module.__file__).resolve().parent
    todo, seen = [Path(module.__file__).resolve().stem], set()
    while todo:
        name = todo.pop()
        if name in seen or not (folder / f"{name}.py").exists():
            continue
        seen.add(name)
        todo.extend(_derivation_imports(folder / f"{name}.py"))
    seen.add("_base")
    files = [folder / f"{name}.py" for name in sorted(seen)]
    return files + [Path(__file__).resolve()]


def _derivation_digest(module) -> tuple[str, list[str]]:
    """sha256 over the files of :func:`hashed_files` (names and contents), and their names."""
    digest = hashlib.sha256()
    names = []
    for path in hashed_files(module):
        label = "symfold/codegen.py" if path == Path(__file__).resolve() else f"derivations/{path.name}"
        names.append(label)
        digest.update(label.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest(), names


def generate_all() -> dict[str, str]:
    """Render every file of ``generated/``: ``{file name: text}``, MANIFEST.json included."""
    import casadi
    import sympy

    files = {"__init__.py": INIT_TEXT}
    manifest = {
        "tool_versions": {"sympy": sympy.__version__, "casadi": casadi.__version__},
        "modules": {},
    }
    for name in derivation_modules():
        module = importlib.import_module(f"symfold.derivations.{name}")
        digest, hashed = _derivation_digest(module)
        title = (module.__doc__ or name).strip().splitlines()[0]
        functions = module.functions()
        constants = module.constants() if hasattr(module, "constants") else {}
        parts = [HEADER.format(title=title, module=name, digest=digest, hashed=", ".join(hashed)),
                 _names_block(functions, constants)]
        signatures = {}
        for fn in functions:
            text, signature = render_function(fn)
            signature["n_instructions"] = _operation_count(fn.name, text)
            parts.append(f"\n\n# {signature['n_instructions']} CasADi SX operations\n" + text)
            signatures[fn.name] = signature
        files[f"{name}.py"] = "".join(parts)
        manifest["modules"][name] = {"derivation": f"derivations/{name}.py", "sha256": digest,
                                     "hashed_files": hashed, "functions": signatures}
    files["MANIFEST.json"] = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
    return files


def generated_dir() -> Path:
    import symfold.generated as package

    return Path(package.__file__).resolve().parent


def _comparable(name: str, text: str) -> str:
    if name != "MANIFEST.json" or not text.strip():
        return text
    data = json.loads(text)
    for key in VOLATILE_MANIFEST_KEYS:
        data.pop(key, None)
    return json.dumps(data, indent=2, sort_keys=True)


def check(directory: Path | None = None, files: dict[str, str] | None = None) -> list[str]:
    """Differences between ``directory`` and a fresh :func:`generate_all` (empty when in sync)."""
    directory = Path(directory or generated_dir())
    files = generate_all() if files is None else files
    problems = []
    for name, text in sorted(files.items()):
        path = directory / name
        current = path.read_text() if path.exists() else ""
        if _comparable(name, current) != _comparable(name, text):
            diff = difflib.unified_diff(
                current.splitlines(keepends=True), text.splitlines(keepends=True),
                fromfile=f"generated/{name} (on disk)", tofile=f"generated/{name} (regenerated)",
            )
            problems.append("".join(diff) or f"generated/{name} differs")
    for path in sorted(directory.glob("*.py")):
        if path.name not in files:
            problems.append(f"generated/{path.name} has no derivation (stale file)")
    return problems


def write_all(directory: Path | None = None, files: dict[str, str] | None = None) -> list[str]:
    """Write :func:`generate_all` into ``directory``; remove stale modules; return changed names."""
    directory = Path(directory or generated_dir())
    directory.mkdir(parents=True, exist_ok=True)
    files = generate_all() if files is None else files
    changed = []
    for name, text in files.items():
        path = directory / name
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
            changed.append(name)
    for path in directory.glob("*.py"):
        if path.name not in files:
            path.unlink()
            changed.append(path.name)
    return sorted(changed)


def regenerate(check_only: bool = False, directory: Path | None = None) -> list[str]:
    """Regenerate ``generated/`` (returns the files changed), or with ``check_only`` compare (the differences)."""
    files = generate_all()
    return check(directory, files) if check_only else write_all(directory, files)
