"""Active-set continuation (symfold.numerics.active_set) on a problem whose active set changes at a known point.

min ½(x − 1)² + ½y² s.t. x + y = p, y ≤ ½: y = (p − 1)/2 and P = dE*/dp = (p − 1)/2 for p ≤ 2; y = ½ and
P = p − 3/2 beyond (the row becomes active at p = 2, where both loads are ½, and is released there on the way back).
"""
import dataclasses

import casadi as ca
import numpy as np
import pytest

from symfold.errors import SolverError
from symfold.numerics.active_set import ActiveSetContinuation


def _problem():
    w, p = ca.SX.sym("w", 2), ca.SX.sym("p")
    return ActiveSetContinuation(w, p, 0.5 * (w[0] - 1) ** 2 + 0.5 * w[1] ** 2, ca.vertcat(w[0] + w[1] - p, w[1]),
                                 [0.0, -np.inf], [0.0, 0.5])


def _advance(continuation, point, target):
    stop = (0.0, target) if target > point.parameter else (target, np.inf)
    return continuation.trace(point, steps=4, parameter_step=1.5 * abs(target - point.parameter),
                              parameter_stop=stop).points[-1]


def _load(p):
    return (p - 1) / 2 if p <= 2 else p - 1.5


def test_the_switch_is_located_where_the_row_reaches_its_bound_and_where_it_is_released():
    tracer = _problem()
    current = tracer.identify(0.5, np.array([0.75, -0.25]))
    assert current.active == ()
    loading = [current]
    for target in (1.5, 2.5, 3.0):
        loading.append(tracer.advance(loading[-1], target, _advance))
    assert [item.active for item in loading[1:]] == [(), ((1, 1),), ((1, 1),)]
    for item in loading:
        assert item.point.load == pytest.approx(_load(item.point.parameter), abs=1e-9)
    (switch,) = tracer.switches
    assert switch.kind == "activated" and switch.parameter == pytest.approx(2.0, abs=1e-9)
    assert switch.load == pytest.approx(0.5, abs=1e-9)
    last = loading[-1]
    back = dataclasses.replace(last, point=dataclasses.replace(last.point, tangent=-last.point.tangent))
    back = tracer.advance(back, 1.0, _advance)
    assert back.active == () and back.point.load == pytest.approx(0.0, abs=1e-9)
    released = tracer.switches[-1]
    assert released.kind == "released" and released.parameter == pytest.approx(2.0, abs=1e-9)
    report = tracer.report(loading + [back])
    assert report["inequality_rows"] == 1 and len(report["switches"]) == 2
    assert report["least_active_multiplier"] >= 0 and report["least_inactive_slack"] >= 0


def test_a_start_on_the_bound_is_identified_with_the_row_active():
    tracer = _problem()
    start = tracer.identify(3.0, np.array([2.5, 0.5]))
    assert start.active == ((1, 1),) and start.point.load == pytest.approx(1.5, abs=1e-9)
    # a row within reach of its bound but pulling the wrong way is dropped from the set (p = 2 − 1e-7)
    near = tracer.identify(2.0 - 1e-7, np.array([1.5, 0.5 - 5e-8]))
    assert near.active == () and near.point.load == pytest.approx(_load(2.0 - 1e-7), abs=1e-9)


def test_a_path_the_solver_cannot_continue_is_an_error_carrying_a_status():
    tracer = _problem()
    start = tracer.identify(0.5, np.array([0.75, -0.25]))

    def wrong(continuation, point, target):
        raise SolverError("no step", status="stalled")

    with pytest.raises(SolverError) as error:
        tracer.advance(start, 2.5, wrong)
    assert error.value.status == "active_set_stalled" and "parameter 0.5" in str(error.value)
