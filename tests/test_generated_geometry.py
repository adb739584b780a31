"""Properties of the generated geometry functions beyond the contract test (test_generated_contract.py)."""
from __future__ import annotations

import numpy as np

from symfold.derivations import geometry as geo
from symfold.generated import geometry as generated_geometry

SEED = 4242
BRANCH_SIGNS = ((1, -1), (-1, 1), (1, 1), (-1, -1))


def random_inputs(symbols, count, rng):
    values = {}
    k = rng.uniform(0.5, 3.0, count)
    for name, _ in symbols:
        if name == "curvature":
            values[name] = k
        elif name == "geodesic_curvature":
            values[name] = rng.uniform(-0.95, 0.95, count) * k
        elif name in ("sigma", "delta"):
            continue
        else:
            values[name] = rng.uniform(-1.5, 1.5, count)
    return values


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
