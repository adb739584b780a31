"""A safe evaluator for functions of arclength written as text in specs (``"1 + 0.2*sin(s)"``).

Parsed with ``ast``: numbers, ``s``, + − * / ** and a fixed list of numpy functions; nothing else is
accepted (no attribute access, no other names, no keywords), so evaluating a spec never runs
arbitrary code. Evaluation carries the exact derivative along (forward mode).
"""
from __future__ import annotations

import ast
import math
from collections.abc import Callable

import numpy as np

from symfold.errors import SpecError

__all__ = ["Expression"]


def _d_sqrt(u):
    return 0.5 / np.sqrt(u)


#: name -> (value, derivative of the value with respect to its argument)
_FUNCTIONS: dict[str, tuple[Callable, Callable]] = {
    "sin": (np.sin, np.cos),
    "cos": (np.cos, lambda u: -np.sin(u)),
    "tan": (np.tan, lambda u: 1.0 / np.cos(u) ** 2),
    "arcsin": (np.arcsin, lambda u: 1.0 / np.sqrt(1.0 - u * u)),
    "arccos": (np.arccos, lambda u: -1.0 / np.sqrt(1.0 - u * u)),
    "arctan": (np.arctan, lambda u: 1.0 / (1.0 + u * u)),
    "sinh": (np.sinh, np.cosh),
    "cosh": (np.cosh, np.sinh),
    "tanh": (np.tanh, lambda u: 1.0 / np.cosh(u) ** 2),
    "exp": (np.exp, np.exp),
    "log": (np.log, lambda u: 1.0 / u),
    "log10": (np.log10, lambda u: 1.0 / (u * math.log(10.0))),
    "sqrt": (np.sqrt, _d_sqrt),
    # abs keeps an imaginary perturbation (u·sign(Re u)) so complex-step differentiation stays exact
    "abs": (lambda u: u * np.sign(u.real) if np.iscomplexobj(u) else np.abs(u), lambda u: np.sign(np.real(u))),
}
_FUNCTIONS["asin"] = _FUNCTIONS["arcsin"]
_FUNCTIONS["acos"] = _FUNCTIONS["arccos"]
_FUNCTIONS["atan"] = _FUNCTIONS["arctan"]
_CONSTANTS = {"pi": math.pi, "e": math.e}
_MAX_EXPRESSION = 2000  # characters
_MAX_DEPTH = 50  # nesting of operations and calls (evaluation recurses this deep)


def _depth(root) -> int:
    """Nesting depth of an expression tree (iteratively: a deep tree must not exhaust the stack)."""
    deepest, todo = 0, [(root, 1)]
    while todo:
        node, level = todo.pop()
        deepest = max(deepest, level)
        todo.extend((child, level + 1) for child in ast.iter_child_nodes(node)
                    if not isinstance(child, (ast.operator, ast.unaryop, ast.expr_context)))
    return deepest


class Expression:
    """A function of arclength parsed from text with ``ast``: numbers, ``s``, + − * / **, and numpy functions.

    Nothing else is accepted (no attribute access, no other names, no keywords), so evaluating a spec
    never runs arbitrary code. Evaluation carries the exact derivative along (forward mode).
    """

    def __init__(self, text: str, field: str, variable: str = "s"):
        self.text = text
        self.field = field
        self.variable = variable
        if len(text) > _MAX_EXPRESSION:
            raise SpecError(field, f"expression of {len(text)} characters; at most {_MAX_EXPRESSION}")
        shown = text if len(text) <= 60 else text[:57] + "..."
        try:
            tree = ast.parse(text.strip(), mode="eval")
        except SyntaxError as error:
            raise SpecError(field, f"cannot parse expression {shown!r}: {error.msg}") from None
        except (RecursionError, MemoryError, ValueError):
            raise SpecError(field, f"expression {shown!r} nests too deeply to parse") from None
        depth = _depth(tree.body)
        if depth > _MAX_DEPTH:
            raise SpecError(field, f"expression {shown!r} nests {depth} operations deep; at most {_MAX_DEPTH} "
                                   "(write it with fewer nested terms)")
        self._check(tree.body)
        self._tree = tree.body

    def _check(self, node):
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise SpecError(self.field, f"only numbers are allowed as constants, got {node.value!r}")
            try:
                if not math.isfinite(float(node.value)):
                    raise OverflowError
            except OverflowError:
                raise SpecError(self.field, "a number in the expression is too large for a floating-point "
                                            "number (at most about 1.8e308)") from None
        elif isinstance(node, ast.Name):
            if node.id != self.variable and node.id not in _CONSTANTS:
                raise SpecError(self.field, f"unknown name {node.id!r} (allowed: {self.variable}, pi, e and "
                                            f"the functions {', '.join(sorted(_FUNCTIONS))})")
        elif isinstance(node, ast.BinOp):
            if not isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)):
                raise SpecError(self.field, f"operator {type(node.op).__name__} is not allowed (use + - * / **)")
            self._check(node.left)
            self._check(node.right)
        elif isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, (ast.UAdd, ast.USub)):
                raise SpecError(self.field, f"operator {type(node.op).__name__} is not allowed")
            self._check(node.operand)
        elif isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in _FUNCTIONS:
                name = node.func.id if isinstance(node.func, ast.Name) else ast.unparse(node.func)
                raise SpecError(self.field,
                                f"function {name!r} is not allowed (allowed: {', '.join(sorted(_FUNCTIONS))})")
            if node.keywords or len(node.args) != 1:
                raise SpecError(self.field, f"{node.func.id}() takes exactly one argument")
            self._check(node.args[0])
        else:
            raise SpecError(self.field, f"{type(node).__name__} is not allowed in an expression "
                                        f"(only numbers, {self.variable}, + - * / ** and functions)")

    def _eval(self, node, s):
        """(value, d value / ds) of a checked node."""
        if isinstance(node, ast.Constant):
            return np.full(s.shape, float(node.value)), np.zeros(s.shape)
        if isinstance(node, ast.Name):
            if node.id == self.variable:
                return s.copy(), np.ones(s.shape)
            return np.full(s.shape, _CONSTANTS[node.id]), np.zeros(s.shape)
        if isinstance(node, ast.UnaryOp):
            v, d = self._eval(node.operand, s)
            return (-v, -d) if isinstance(node.op, ast.USub) else (v, d)
        if isinstance(node, ast.Call):
            v, d = self._eval(node.args[0], s)
            value, slope = _FUNCTIONS[node.func.id]
            return value(v), slope(v) * d
        a, da = self._eval(node.left, s)
        b, db = self._eval(node.right, s)
        op = node.op
        if isinstance(op, ast.Add):
            return a + b, da + db
        if isinstance(op, ast.Sub):
            return a - b, da - db
        if isinstance(op, ast.Mult):
            return a * b, da * b + a * db
        if isinstance(op, ast.Div):
            return a / b, (da * b - a * db) / (b * b)
        value = a ** b
        derivative = b * a ** (b - 1.0) * da
        if np.any(db != 0):
            derivative = derivative + value * np.log(a) * db
        return value, derivative

    def evaluate(self, s, derivative: bool = False):
        """Values (and d/ds if asked) at stations s; SpecError naming the station if not finite."""
        s = np.atleast_1d(np.asarray(s))
        s = s if np.iscomplexobj(s) else s.astype(float)  # complex input: complex-step differentiation
        with np.errstate(all="ignore"):
            value, slope = self._eval(self._tree, s)
        for name, array in (("value", value), ("derivative", slope)) if derivative else (("value", value),):
            bad = ~np.isfinite(array)
            if np.any(bad):
                station = float(s[int(np.argmax(bad))])
                raise SpecError(self.field, f"{self.text!r} is not finite ({name}) at s = {station:.6g}")
        return (value, slope) if derivative else value

    def __call__(self, s):
        return self.evaluate(s)

    def derivative(self, s):
        return self.evaluate(s, derivative=True)[1]
