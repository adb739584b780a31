"""The shared collocation layer reaches its theoretical order on an ODE with a known solution."""
import casadi as ca
import numpy as np
import pytest

from symfold.numerics.collocation import Mesh, coefficients


def solve_oscillator(mesh: Mesh) -> float:
    """x'' = -x, x(0) = 0, x'(0) = 1 on [0, length]; returns the largest error at the mesh points."""
    n, d = mesh.intervals, mesh.degree
    x_nodes = ca.SX.sym("xn", 2, n + 1)
    x_colloc = ca.SX.sym("xc", 2, n * d)
    f = ca.vertcat(x_colloc[1, :], -x_colloc[0, :])
    g = ca.vertcat(mesh.defects(x_nodes, x_colloc, f), x_nodes[0, 0], x_nodes[1, 0] - 1)
    w = ca.vertcat(ca.vec(x_nodes), ca.vec(x_colloc))
    solve = ca.rootfinder("r", "newton", ca.Function("g", [w], [g]))
    sol = np.array(solve(np.zeros(w.shape[0]))).ravel()
    x = sol[: 2 * (n + 1)].reshape(n + 1, 2)[:, 0]
    return float(np.max(np.abs(x - np.sin(mesh.nodes))))


@pytest.mark.parametrize("scheme, degree, order", [("legendre", 2, 4), ("legendre", 3, 6), ("radau", 2, 3), ("radau",
                                                                                                             3, 5)])
def test_observed_order(scheme, degree, order):
    errors = [solve_oscillator(Mesh(n, degree, scheme, length=3.0)) for n in (8, 16, 32)]
    observed = np.log2(errors[-2] / errors[-1])
    # measured on 16 -> 32: 4.00, 6.00 (Legendre 2, 3), 2.97, 4.99 (Radau 2, 3)
    assert abs(observed - order) < 0.1, (errors, observed)


def test_quadrature_exact_for_polynomials():
    mesh = Mesh(4, 3, "legendre", length=2.0)
    s = mesh.collocation_stations.ravel()
    value = float(mesh.integral(ca.DM(s[None, :] ** 5)))
    assert value == pytest.approx(2.0**6 / 6, rel=1e-12)


def test_bad_arguments():
    with pytest.raises(ValueError, match="scheme"):
        coefficients(3, "chebyshev")
    with pytest.raises(ValueError, match="intervals"):
        Mesh(1)


def test_graded_mesh_keeps_the_order_and_clusters_points_at_the_ends():
    """A graded mesh is a smooth map of the uniform one: nested under refinement, same observed order
    (Gauss-Legendre degree 3: 6), intervals shortest at the ends; quadrature and the interpolant
    use the per-interval widths."""
    graded = [Mesh(n, 3, "legendre", length=3.0, grading=0.7) for n in (8, 16, 32)]
    assert np.allclose(graded[1].nodes[::2], graded[0].nodes)
    widths = graded[0].widths
    assert widths.sum() == pytest.approx(3.0) and widths[0] < widths[len(widths) // 2]
    assert widths[0] == pytest.approx(widths[-1])
    errors = [solve_oscillator(mesh) for mesh in graded]
    assert abs(np.log2(errors[-2] / errors[-1]) - 6) < 0.1, errors  # measured 5.99
    mesh = graded[0]
    s = mesh.collocation_stations.ravel()
    assert float(mesh.integral(ca.DM(s[None, :] ** 5))) == pytest.approx(3.0**6 / 6, rel=1e-12)
    cubic = lambda x: 1 + x - 2 * x**3  # noqa: E731 - degree 3 is reproduced exactly by the interpolant
    stations = np.linspace(0, 3.0, 37)
    assert np.allclose(mesh.interpolate(cubic(mesh.nodes), cubic(s), stations)[0], cubic(stations), atol=1e-12)
    with pytest.raises(ValueError, match="graded"):
        _ = mesh.h
    with pytest.raises(ValueError, match="grading"):
        Mesh(8, 3, grading=1.0)


@pytest.mark.parametrize("scheme", ["legendre", "radau"])
@pytest.mark.parametrize("degree", range(1, 10))
def test_coefficients_are_exact_to_round_off(scheme, degree):
    # C differentiates, D extrapolates and B integrates polynomials of the degree exactly, to ~1e-14 (products of
    # numpy.poly1d factors were off by 3e-10 at degree 9, which let the buckling NLP shorten the crease for free)
    tau, C, D, B = coefficients(degree, scheme)
    for power in range(degree + 1):
        values = tau**power
        assert np.max(np.abs(C.T @ values - power * tau ** max(power - 1, 0) * (power > 0))) < 2e-13
        assert abs(D @ values - 1.0) < 1e-14
        assert abs(B @ values - 1.0 / (power + 1)) < 1e-14
    assert np.max(np.abs(C.sum(axis=0))) < 1e-13  # the derivative of a constant


def test_solve_linear_satisfies_the_collocation_equations():
    mesh = Mesh(6, 3, length=2.0)
    points = mesh.collocation_stations.ravel()
    matrices = np.stack([np.array([[0.0, 1.0], [-1.0 - 0.3 * s, 0.0]]) for s in points])
    forcing = np.vstack([np.zeros_like(points), np.cos(points)])
    x_nodes, x_colloc = mesh.solve_linear(matrices, [0.5, -0.2], forcing)
    rhs = np.einsum("kab,bk->ak", matrices, x_colloc) + forcing
    residual = mesh.defects(ca.DM(x_nodes), ca.DM(x_colloc), ca.DM(rhs))
    assert np.max(np.abs(np.asarray(residual))) < 1e-13
    assert np.allclose(x_nodes[:, 0], [0.5, -0.2])


def test_interpolate_controls_is_exact_for_polynomials_of_degree_below_d():
    mesh = Mesh(5, 4, length=1.5, grading=0.3)
    stations = np.linspace(0.0, 1.5, 37)
    for power in range(4):  # degree d − 1 = 3 at most: exact
        values = mesh.collocation_stations.ravel() ** power
        assert np.allclose(mesh.interpolate_controls(values, stations)[0], stations ** power, atol=1e-12)


def _stage_by_stage_defects(mesh: Mesh, x_nodes, x_colloc, f_colloc):
    """The collocation equations written out stage by stage (the definition the products must reproduce)."""
    d, C, D = mesh.degree, mesh.C, mesh.D
    out = []
    for k in range(mesh.intervals):
        points = [x_nodes[:, k]] + [x_colloc[:, k * d + j] for j in range(d)]
        end = float(D[0]) * points[0]
        for j in range(1, d + 1):
            slope = float(C[0, j]) * points[0]
            for r in range(1, d + 1):
                slope = slope + float(C[r, j]) * points[r]
            out.append(slope - float(mesh.widths[k]) * f_colloc[:, k * d + j - 1])
            end = end + float(D[j]) * points[j]
        out.append(end - x_nodes[:, k + 1])
    return ca.vertcat(*out)


@pytest.mark.parametrize("scheme", ["legendre", "radau"])
@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_defects_equal_the_stage_by_stage_equations(scheme, degree):
    """Mesh.defects (one product per interval) gives bit-identical values and the same Jacobian pattern
    and values as the stage-by-stage sums, on a graded mesh (Radau's D has exact zeros)."""
    mesh = Mesh(7, degree, scheme, length=2.5, grading=0.6)
    nx = 4
    x_nodes, x_colloc = ca.SX.sym("xn", nx, 8), ca.SX.sym("xc", nx, 7 * degree)
    f = ca.SX.sym("f", nx, 7 * degree)
    w = ca.vertcat(ca.vec(x_nodes), ca.vec(x_colloc), ca.vec(f))
    ours, reference = mesh.defects(x_nodes, x_colloc, f), _stage_by_stage_defects(mesh, x_nodes, x_colloc, f)
    assert ca.jacobian(ours, w).sparsity() == ca.jacobian(reference, w).sparsity()
    evaluate = ca.Function("both", [w], [ours, reference, ca.jacobian(ours, w), ca.jacobian(reference, w)])
    point = np.random.default_rng(degree).standard_normal(w.shape[0])
    values = [np.array(v.full()) for v in evaluate(point)]
    assert np.array_equal(values[0], values[1]) and np.array_equal(values[2], values[3])
