"""Frenet–Serret integration reproduces a helix (constant κ, τ) to integration tolerance."""
import numpy as np
import pytest

from symfold.errors import GeometryError
from symfold.geometry.frenet import integrate_frenet


def test_helix():
    a, c = 2.0, 0.5
    kappa, tau = a / (a * a + c * c), c / (a * a + c * c)
    s = np.linspace(0, 10, 201)
    curve = integrate_frenet(s, lambda _: kappa, lambda _: tau)
    # the helix has constant pitch: the tangent makes a fixed angle with the Darboux axis
    axis = tau * curve.tangent + kappa * curve.binormal
    assert np.allclose(axis, axis[0], atol=1e-9)
    # its points lie on a cylinder of radius a about that axis
    axis0 = axis[0] / np.linalg.norm(axis[0])
    centre = curve.position[0] + a * curve.normal[0]
    radial = curve.position - centre
    radial -= np.outer(radial @ axis0, axis0)
    assert np.allclose(np.linalg.norm(radial, axis=1), a, atol=1e-8)
    assert np.allclose(np.linalg.norm(curve.tangent, axis=1), 1, atol=1e-10)


def test_bad_samples():
    s = np.linspace(0, 1, 5)
    with pytest.raises(GeometryError, match="curvature at s = 0.5: curvature is not finite"):
        integrate_frenet(s, [1, 1, np.nan, 1, 1], np.zeros(5))


@pytest.mark.parametrize("count", [1, 2, 3, 7, 64, 1000, 4097])
def test_the_stacked_products_equal_einsum_to_the_last_digit(count):
    """The exponential method's 3×3 products (the prefix scan on the entries as rows, the stacked products) sum
    each entry as np.einsum does: the same values bit for bit, exact zeros included (τ = 0 rows)."""
    from symfold.geometry import frenet

    rng = np.random.default_rng(count)
    a, b = rng.normal(size=(count, 3, 3)), rng.normal(size=(count, 3, 3))
    a[::3, 0, 2] = a[::3, 2, 0] = 0.0
    assert np.array_equal(frenet._stacked_product(a, b), np.einsum("kij,kjl->kil", a, b))
    steps = np.eye(3) + 0.05 * a
    expected, shift = steps.copy(), 1
    while shift < count:  # the same scan with einsum's products
        expected[shift:] = np.einsum("kij,kjl->kil", expected[shift:], expected[:-shift])
        shift *= 2
    assert np.array_equal(frenet._cumulative_products(steps), expected)
