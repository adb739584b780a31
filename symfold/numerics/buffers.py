"""Evaluating a CasADi Function on numpy arrays through its zero-copy buffer.

Calling a Function from Python converts every input to a DM and every output back, entry by entry: for the
Frenet matrices of a 32-interval crease (13,824 numbers) the call takes 0.3 ms and the conversion of its
output 1.2 ms, against 0.1 ms for the same evaluation through ``Function.buffer`` into a numpy array
(benchmarks/bench_buffers.py). The numbers are the same to the bit: the same compiled expression graph runs
either way; an IPOPT solve through its buffer returns the same iterate as a call and saves about 1.3 ms of
the 12 ms of a warm-started 32-interval crease solve. Each thread keeps one buffer per Function (a buffer
has its own memory: for an NLP solver, its own IPOPT application, which is slow to make), so :func:`call`
is safe from any thread; a solver's statistics are the buffer's own (:func:`call_with_stats`).
"""
from __future__ import annotations

import threading

import casadi as ca
import numpy as np

_local = threading.local()  # per thread: its buffers by Function, and the statistics of its last evaluation
_MAX_BUFFERS = 256


def _buffer(function: ca.Function):
    """This thread's (buffer, evaluate) of ``function``, made on first use."""
    table = getattr(_local, "buffers", None)
    if table is None:
        table = _local.buffers = {}
    entry = table.get(id(function))
    if entry is None or entry[0] is not function:  # (an id reused by another Function)
        if len(table) >= _MAX_BUFFERS:
            table.clear()
        entry = table[id(function)] = (function, *function.buffer())
    return entry[1], entry[2]


def call(function: ca.Function, *inputs) -> tuple:
    """The outputs of ``function`` at ``inputs`` (numbers or numpy arrays, each with as many entries as the
    input has nonzeros, taken in column-major order) as numpy arrays: a dense output in its shape, a sparse
    one as its nonzeros in CasADi's column-compressed order."""
    if len(inputs) != function.n_in():
        raise ValueError(f"{function.name()} takes {function.n_in()} inputs, got {len(inputs)}")
    buffer, evaluate = _buffer(function)
    held = []
    for index, value in enumerate(inputs):
        values = np.ascontiguousarray(np.asarray(value, dtype=float).ravel(order="F"))
        expected = function.nnz_in(index)
        if values.size != expected:
            raise ValueError(f"{function.name()}: input {function.name_in(index)} needs {expected} numbers, "
                             f"got {values.size}")
        buffer.set_arg(index, memoryview(values))
        held.append(values)
    outputs = []
    for index in range(function.n_out()):
        out = np.empty(function.nnz_out(index))
        buffer.set_res(index, memoryview(out))
        outputs.append(out)
    evaluate()
    _local.stats = buffer.stats
    if buffer.ret():  # the evaluation failed, where a call raises
        raise RuntimeError(f"{function.name()}: evaluation failed (return code {buffer.ret()})")
    shaped = []
    for index, out in enumerate(outputs):
        sparsity = function.sparsity_out(index)
        shaped.append(out.reshape(sparsity.shape, order="F") if sparsity.is_dense() else out)
    return tuple(shaped)


def call_with_stats(function: ca.Function, *inputs) -> tuple:
    """(outputs, stats): :func:`call` and the statistics of that evaluation (an NLP solver's ``stats()``)."""
    outputs = call(function, *inputs)
    return outputs, _local.stats()
