"""Every function of generated/geometry.py equals its SymPy expression at seeded random points."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from symfold.derivations import geometry as geo
from symfold.generated import geometry as generated_geometry

SEED = 4242
BRANCH_SIGNS = ((1, -1), (-1, 1), (1, 1), (-1, -1))


def random_inputs(symbols, count, rng):
    values = {}
    k = rng.uniform(0.5, 3.0, count)
    for name, symbol in symbols:
        if name == "curvature":
            values[name] = k
        elif name == "geodesic_curvature":
            values[name] = rng.uniform(-0.95, 0.95, count) * k
        elif name in ("sigma", "delta"):
            continue
        else:
            values[name] = rng.uniform(-1.5, 1.5, count)
    return values


@pytest.mark.parametrize("function", geo.functions(), ids=lambda f: f.name)
def test_generated_function_equals_sympy(function):
    rng = np.random.default_rng(SEED)
    compiled = getattr(generated_geometry, function.name)()
    assert compiled.name_in() == [name for name, _ in function.inputs]
    assert compiled.name_out() == [name for name, _ in function.outputs]
    symbols = [symbol for _, symbol in function.inputs]
    count = 200
    checked = 0
    for sigma, delta in BRANCH_SIGNS:
        values = random_inputs(function.inputs, count, rng)
        values["sigma"] = np.full(count, float(sigma))
        values["delta"] = np.full(count, float(delta))
        args = [values[name] for name, _ in function.inputs]
        mapped = compiled.map(count)
        generated = [np.asarray(out.full()).ravel() for out in mapped(*[a[None, :] for a in args])]
        for (name, expr), got in zip(function.outputs, generated):
            expected = np.broadcast_to(np.asarray(sp.lambdify(symbols, expr, "numpy")(*args), dtype=float), (count,))
            finite = np.isfinite(expected)
            assert np.array_equal(finite, np.isfinite(got)), name
            assert np.allclose(got[finite], expected[finite], rtol=1e-11, atol=1e-12), name
            checked += 1
    assert checked == 4 * len(function.outputs)


def test_threshold_is_infinite_exactly_where_generators_cross_outside():
    """Both the +∞ and the finite branch of eq:threshold occur at the random points."""
    rng = np.random.default_rng(SEED + 1)
    fn = generated_geometry.flank_station_geometry()
    count = 400
    values = random_inputs(geo.STATION_INPUTS, count, rng)
    args = [values.get(name, np.ones(count)) for name, _ in geo.STATION_INPUTS]
    args[-1] = -np.ones(count)  # (σ, δ) = (+1, −1): a left branch
    out = dict(zip(fn.name_out(), (np.asarray(o.full()).ravel() for o in fn.map(count)(*[a[None, :] for a in args]))))
    positive = out["threshold_denominator"] > 0
    assert positive.any() and (~positive).any()
    assert np.all(np.isinf(out["crossing_threshold"][~positive]))
    assert np.allclose(out["crossing_threshold"][positive],
                       np.sin(out["beta"][positive]) / out["threshold_denominator"][positive])
