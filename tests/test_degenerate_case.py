"""Section 2.4: symmetric reference arcs (κgR = −κgL) on a planar crease (τ = 0). Which branches give
the symmetric mode D_R − r = (I − 2b⊗b)(D_L − r) and which the overlaid mode D_R = D_L is computed
from the built surfaces (Fig. 3 caption prints the two lists swapped: ERRATA, Geometry)."""
from __future__ import annotations

import numpy as np
import pytest

from symfold.geometry import crease as crease_module
from symfold.geometry import curves, fold

GEODESIC_CURVATURE = 0.8
LENGTH = 2.0
WIDTH = 0.3
FIG3_PRINTED_SYMMETRIC = {(1, -1, -1, -1), (-1, 1, 1, 1)}
FIG3_PRINTED_OVERLAID = {(1, -1, 1, 1), (-1, 1, -1, -1)}


def build(torsion=0.0, stations=161):
    left = curves.Arc(GEODESIC_CURVATURE, LENGTH)
    right = curves.Arc(-GEODESIC_CURVATURE, LENGTH)  # the mirror image of the left interface
    crease = crease_module.crease_from_curvature_torsion(lambda s: 1.3 + 0.25 * s + 0.1 * np.sin(3 * s),
                                                  lambda s: torsion + 0.0 * s, LENGTH, stations=stations)
    configurations = fold.fold_all(crease, left, curves.Offset(left, WIDTH), right, curves.Offset(right, -WIDTH),
                                   points_per_generator=15)
    return crease, {c.branch.signs: c for c in configurations}


def mirror(crease, vectors):
    """(I − 2 b⊗b) applied per station to (n, m, 3) vectors."""
    b = crease.binormal[:, None, :]
    return vectors - 2.0 * np.sum(vectors * b, axis=2, keepdims=True) * b


def residuals(crease, configuration):
    r = crease.position[:, None, :]
    left, right = configuration.left.vertices, configuration.right.vertices
    symmetric = float(np.max(np.abs((right - r) - mirror(crease, left - r))))
    overlaid = float(np.max(np.abs(right - left)))
    return symmetric, overlaid


@pytest.fixture(scope="module")
def planar():
    return build()


def test_crease_is_planar_and_strips_are_symmetric(planar):
    crease, configurations = planar
    assert np.allclose(crease.binormal, crease.binormal[0], atol=1e-9)
    assert np.allclose(crease.position[:, 2], 0.0, atol=1e-9)
    c = next(iter(configurations.values()))
    assert np.allclose(c.left.geodesic_curvature, -c.right.geodesic_curvature)
    # αR = π − αL (Section 2.4 prints αL = αR)
    assert np.allclose(c.right.alpha, np.pi - c.left.alpha)


def test_branches_give_symmetric_and_overlaid_modes(planar):
    crease, configurations = planar
    modes = {}
    for signs, configuration in configurations.items():
        symmetric, overlaid = residuals(crease, configuration)
        assert min(symmetric, overlaid) < 1e-12
        assert max(symmetric, overlaid) > 1e-2  # exactly one of the two relations holds
        modes[signs] = "symmetric" if symmetric < overlaid else "overlaid"
        assert configuration.branch.degenerate_mode == modes[signs]
    symmetric = {s for s, mode in modes.items() if mode == "symmetric"}
    overlaid = {s for s, mode in modes.items() if mode == "overlaid"}
    assert symmetric == {(1, -1, 1, 1), (-1, 1, -1, -1)}  # σR = σL
    assert overlaid == {(1, -1, -1, -1), (-1, 1, 1, 1)}  # σR = −σL
    assert symmetric == FIG3_PRINTED_OVERLAID and overlaid == FIG3_PRINTED_SYMMETRIC  # the caption's swap


def test_printed_caption_fails(planar):
    crease, configurations = planar
    for signs in FIG3_PRINTED_SYMMETRIC:
        assert residuals(crease, configurations[signs])[0] > 1e-2
    for signs in FIG3_PRINTED_OVERLAID:
        assert residuals(crease, configurations[signs])[1] > 1e-2


def test_normals_and_normal_curvatures_of_the_modes(planar):
    """Section 3: overlaid n0+ = −n0− (κn+ = −κn−), symmetric n0+·n = n0−·n (κn+ = κn−)."""
    crease, configurations = planar
    for (sl, _, sr, _), c in configurations.items():
        if sr == -sl:
            assert np.allclose(c.left.surface_normal, -c.right.surface_normal, atol=1e-12)
            assert np.allclose(c.left.normal_curvature, -c.right.normal_curvature)
        else:
            assert np.allclose(c.left.normal_curvature, c.right.normal_curvature)


def test_two_branches_of_a_mode_are_mirror_images(planar):
    """The four configurations degenerate to two shapes: the second branch of each mode is the first
    reflected in the crease plane."""
    crease, c = planar
    r = crease.position[:, None, :]
    a, b = c[(1, -1, 1, 1)], c[(-1, 1, -1, -1)]  # symmetric: reflection swaps the flanks' shapes
    assert np.allclose(b.left.vertices - r, mirror(crease, a.left.vertices - r), atol=1e-12)
    assert np.allclose(b.left.vertices, a.right.vertices, atol=1e-12)
    a, b = c[(1, -1, -1, -1)], c[(-1, 1, 1, 1)]  # overlaid
    for side in ("left", "right"):
        assert np.allclose(getattr(b, side).vertices - r, mirror(crease, getattr(a, side).vertices - r), atol=1e-12)


def test_torsion_breaks_only_the_symmetric_mode():
    """With τ ≠ 0 the mirror relation fails for every branch, but the overlaid mode survives: it needs
    the symmetric strips only (the two strips stack as one strip on any crease)."""
    crease, configurations = build(torsion=0.3, stations=81)
    assert np.ptp(crease.binormal, axis=0).max() > 0.1  # not planar
    for (sl, _, sr, _), configuration in configurations.items():
        symmetric, overlaid = residuals(crease, configuration)
        assert symmetric > 1e-2
        if sr == -sl:
            assert overlaid < 1e-12
        else:
            assert overlaid > 1e-2
