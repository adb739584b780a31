"""symfold.numerics.buffers: a Function evaluated through its buffer gives the numbers of a call, to the bit."""
import casadi as ca
import numpy as np
import pytest

from symfold.numerics import buffers


def _function():
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2, 2)
    zero = ca.SX(1, 1)  # a structural zero
    sparse = ca.vertcat(ca.horzcat(x[0] * x[1], zero), ca.horzcat(zero, ca.sin(x[2]) + y[1, 0]))
    return ca.Function("f", [x, y], [ca.exp(x) * y[0, 1], sparse, ca.mtimes(y, y)])


def test_outputs_equal_a_call_dense_in_shape_sparse_as_nonzeros():
    f = _function()
    x, y = np.array([0.3, -1.7, 2.2]), np.array([[1.0, 2.5], [-0.5, 4.0]])
    dense, sparse, square = buffers.call(f, x, y)
    expected = f(x, y)
    assert np.array_equal(dense, np.asarray(expected[0])) and dense.shape == (3, 1)
    assert np.array_equal(sparse, np.array(expected[1].nonzeros())) and sparse.shape == (2,)
    assert np.array_equal(square, np.asarray(expected[2]))  # a matrix input is taken column-major


def test_a_mapped_function_and_a_scalar_input():
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    f = ca.Function("f", [a, b], [a * b])
    g = ca.Function("g", [a, b], [a * ca.cos(b), a + b]).map(4)
    values = np.linspace(0.1, 0.9, 4)
    first, second = buffers.call(g, values, 2.0 * values)
    assert np.array_equal(first, np.asarray(g(values[None, :], 2.0 * values[None, :])[0]))
    assert np.array_equal(second.ravel(), 3.0 * values)
    assert buffers.call(f, 1.5, 2.0)[0].shape == (1, 1) and buffers.call(f, 1.5, 2.0)[0][0, 0] == 3.0


def test_a_wrong_number_of_inputs_or_of_numbers_is_refused_by_name():
    f = _function()
    with pytest.raises(ValueError, match="takes 2 inputs"):
        buffers.call(f, np.zeros(3))
    with pytest.raises(ValueError, match="input i1 needs 4 numbers, got 3"):
        buffers.call(f, np.zeros(3), np.zeros(3))


def test_an_ipopt_solve_through_its_buffer_is_the_call_and_returns_its_own_statistics():
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p")
    solver = ca.nlpsol("s", "ipopt", {"x": x, "p": p, "f": (x[0] - p) ** 2 + 10 * (x[1] - x[0] ** 2) ** 2,
                                      "g": x[0] + x[1]}, {"ipopt.print_level": 0, "print_time": False,
                                                          "ipopt.sb": "yes"})
    inputs = {"x0": [0.5, 0.5], "p": 1.5, "lbx": -10, "ubx": 10, "lbg": -1, "ubg": 3, "lam_x0": 0, "lam_g0": 0}
    called = solver(**inputs)
    iterations = solver.stats()["iter_count"]
    padded = [np.broadcast_to(np.asarray(inputs[solver.name_in(k)], float), (solver.nnz_in(k),))
              for k in range(solver.n_in())]
    outputs, stats = buffers.call_with_stats(solver, *padded)
    assert np.array_equal(outputs[0].ravel(), np.asarray(called["x"]).ravel())
    assert np.array_equal(outputs[4].ravel(), np.asarray(called["lam_g"]).ravel())
    assert stats["iter_count"] == iterations and stats["return_status"] == "Solve_Succeeded"
