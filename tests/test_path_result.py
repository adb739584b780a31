"""One path-result base (symfold.numerics.path_result): every traced path's columns by name, nothing solved."""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numpy as np
import pytest

from symfold.bistrip.contact_nlp import ContactPath
from symfold.bistrip.path import BistripPath
from symfold.errors import SpecError
from symfold.fem.path import FemPathResult
from symfold.mechanics.path import LoadPath
from symfold.numerics.continuation import ContinuationResult, PathPoint
from symfold.numerics.path_result import SHARED_COLUMNS, PathResult
from symfold.results import Result, SolverInfo

SOLVER = SolverInfo(status="ok", success=True, iterations=0, wall_time_s=0.0, nodes=4)


def _point(k: int) -> PathPoint:
    return PathPoint(arclength=0.1 * k, parameter=0.01 * k, load=1.0 + k, energy=0.5 * k * k,
                     w=np.zeros(2), multipliers=np.zeros(1), tangent=np.array([0.0, 0.0, 1.0 - 0.2 * k]),
                     morse_index=int(k > 2), stable=k <= 2)


def test_every_traced_path_is_a_path_result_whose_shared_columns_are_columns():
    for cls in (LoadPath, ContinuationResult, BistripPath, ContactPath, FemPathResult):
        assert issubclass(cls, PathResult), cls
        own = {f.name for f in dataclasses.fields(cls)}
        assert set(cls.BRANCHES) <= own, cls  # every branch is a field of points
        assert not own & {"load", "energy", "stable"}, cls  # the base's columns are not redeclared as fields
    for cls in (LoadPath, ContinuationResult, BistripPath):
        assert set(SHARED_COLUMNS) <= set(cls.COLUMNS), cls


def test_sample_reads_columns_by_name_from_the_points():
    points = tuple(_point(k) for k in range(5))
    path = ContinuationResult(points=points, special_points=(), solver=SOLVER)
    columns = path.sample()
    assert list(columns) == list(ContinuationResult.COLUMNS)
    np.testing.assert_array_equal(columns["load"], [1.0, 2.0, 3.0, 4.0, 5.0])
    np.testing.assert_array_equal(path.energy, [0.0, 0.5, 2.0, 4.5, 8.0])
    np.testing.assert_array_equal(path.stable, [True, True, True, False, False])
    np.testing.assert_array_equal(path.parameter, 0.01 * np.arange(5))
    assert path.stable.dtype == bool
    # any field of the points is a column, in the order asked
    assert list(path.sample("morse_index", "arclength")) == ["morse_index", "arclength"]
    np.testing.assert_array_equal(path.sample("morse_index")["morse_index"], [0, 0, 0, 1, 1])
    with pytest.raises(SpecError, match="curvature: no such column of ContinuationResult"):
        path.sample("curvature")
    with pytest.raises(SpecError, match="branch: ContinuationResult has no branch 'unloading'"):
        path.sample("load", branch="unloading")
    empty = ContinuationResult(points=(), special_points=(), solver=SOLVER)
    assert empty.load.shape == (0,)


def test_a_second_branch_and_a_path_of_arrays():
    @dataclass(frozen=True)
    class Point(Result):
        load: float
        energy: float
        stable: bool

    @dataclass(frozen=True)
    class TwoWay(PathResult):
        BRANCHES = ("points", "unloading")

        points: tuple
        unloading: tuple = ()

    path = TwoWay(points=(Point(1.0, 0.1, True), Point(2.0, 0.4, False)), unloading=(Point(1.5, 0.2, True),))
    np.testing.assert_array_equal(path.load, [1.0, 2.0])
    np.testing.assert_array_equal(path.sample("load", branch="unloading")["load"], [1.5])
    assert json.loads(path.to_json()).keys() == {"points", "unloading"}  # the base adds no key

    @dataclass(frozen=True)
    class Arrays(PathResult):
        COLUMNS = ("shortening", "load_coefficient")
        BRANCHES = ()

        shortening: np.ndarray
        load_coefficient: np.ndarray

    shell = Arrays(shortening=np.array([0.0, 0.1]), load_coefficient=np.array([0.0, 0.9]))
    np.testing.assert_array_equal(shell.sample()["load_coefficient"], [0.0, 0.9])
    with pytest.raises(SpecError, match="energy: no such column of Arrays"):
        _ = shell.energy
    with pytest.raises(SpecError, match="branch: Arrays has no branches"):
        shell.sample("shortening", branch="points")
