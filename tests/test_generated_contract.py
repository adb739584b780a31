"""The contract of every generated function: names, shapes and values against its SymPy derivation.

One test per derivation module × function (SymForce's compare-or-update, PyDy's backend equality):
the emitted CasADi function has the derivation's input and output names in order, the sizes the
module's SIGNATURES and the MANIFEST state, element names for every vector, and equals the SymPy
expressions (evaluated independently by ``lambdify`` with mpmath) at seeded points of the
function's declared domain.
"""
from __future__ import annotations

import importlib
import json

import numpy as np
import pytest
import sympy as sp

from symfold import codegen

SEED = 20261215
POINTS = 12


def _cases():
    for module_name in codegen.derivation_modules():
        module = importlib.import_module(f"symfold.derivations.{module_name}")
        for fn in module.functions():
            yield pytest.param(module_name, fn, id=f"{module_name}.{fn.name}")


def _size(value):
    return value.shape[0] * value.shape[1] if isinstance(value, sp.MatrixBase) else 1


@pytest.fixture(scope="module")
def manifest():
    return json.loads((codegen.generated_dir() / "MANIFEST.json").read_text())


@pytest.mark.parametrize("module_name, fn", list(_cases()))
def test_generated_function_contract(module_name, fn, manifest):
    generated = importlib.import_module(f"symfold.generated.{module_name}")
    compiled = getattr(generated, fn.name)()
    # names and order
    assert compiled.name_in() == [label for label, _ in fn.inputs]
    assert compiled.name_out() == [label for label, _ in fn.outputs]
    # sizes: the CasADi function, the module's SIGNATURES and the MANIFEST agree with the derivation
    signature = generated.SIGNATURES[fn.name]
    assert signature["inputs"] == tuple((label, _size(v)) for label, v in fn.inputs)
    assert signature["outputs"] == tuple((label, _size(v)) for label, v in fn.outputs)
    for k, (_, value) in enumerate(fn.inputs):
        assert compiled.size_in(k) == ((value.shape[0] * value.shape[1], 1) if _size(value) > 1 else (1, 1))
    for k, (label, value) in enumerate(fn.outputs):
        shape = value.shape if isinstance(value, sp.MatrixBase) else (1, 1)
        assert compiled.size_out(k) == shape
        if _size(value) > 1:
            assert len(generated.ELEMENTS[label]) == _size(value)
    for label, names in fn.elements.items():
        assert generated.ELEMENTS[label] == tuple(names)
    recorded = manifest["modules"][module_name]["functions"][fn.name]
    assert recorded["inputs"] == [[label, _size(v), 1] for label, v in fn.inputs]
    assert recorded["n_instructions"] == compiled.n_instructions()
    # values: SymPy (mpmath, 30 digits) against the generated CasADi function at seeded points
    symbols = fn.input_symbols
    expected = sp.lambdify(symbols, [sp.Matrix(v) if isinstance(v, sp.MatrixBase) else sp.Matrix([v])
                                     for _, v in fn.outputs], "mpmath")
    checked = 0
    for point in fn.domain.sample(symbols, POINTS, SEED):
        values = [point[symbol] for symbol in symbols]
        args, cursor = [], 0
        for _, value in fn.inputs:
            n = _size(value)
            args.append(np.array(values[cursor:cursor + n], dtype=float))
            cursor += n
        got = compiled(*args)
        got = got if isinstance(got, (list, tuple)) else [got]
        for (label, _), g_value, e_value in zip(fn.outputs, got, expected(*values)):
            g_array = np.asarray(g_value, dtype=float).ravel(order="F")
            e_array = np.array([complex(x).real if abs(complex(x).imag) < 1e-20 else np.nan
                                for x in np.array(e_value.T.tolist(), dtype=object).ravel()], dtype=float)
            finite = np.isfinite(e_array)
            assert np.array_equal(finite, np.isfinite(g_array)), (label, point)
            np.testing.assert_allclose(g_array[finite], e_array[finite], rtol=1e-10, atol=1e-12,
                                       err_msg=f"{fn.name}.{label} at {point}")
            checked += 1
    assert checked == POINTS * len(fn.outputs)


def test_every_derivation_function_is_covered(manifest):
    """The parametrisation above reaches every function of generated/ (the in-sync test ties it to the derivations)."""
    emitted = {(module, name) for module, data in manifest["modules"].items() for name in data["functions"]}
    covered = {(module, fn.name) for module, fn in (case.values for case in _cases())}
    assert emitted == covered
