"""The TOML spec: examples parse, the expression evaluator is safe and exact, bad input names its field."""
import copy
import math
from pathlib import Path

import numpy as np
import pytest

from symfold.errors import GeometryError, SpecError
from symfold.geometry.curves import Arc, Offset, Sampled
from symfold.geometry.fold import ALL_BRANCHES
from symfold.geometry.spec import Expression, load_spec, parse_spec

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
RNG = np.random.default_rng(7)

BASE = {
    "title": "test",
    "crease": {"type": "curvature_torsion", "length": 10.0, "curvature": 0.5, "torsion": 0.1},
    "left": {"interface": {"type": "arc", "curvature": 0.2}, "outer": {"type": "offset", "distance": 1.0}},
    "right": {"interface": {"type": "arc", "curvature": -0.1}, "outer": {"type": "offset", "distance": 1.0}},
    "mesh": {"stations": 40, "points_per_generator": 5},
}


def spec_with(path, value, base=BASE):
    """A copy of ``base`` with the dotted ``path`` set to ``value`` (or removed when value is ...)."""
    data = copy.deepcopy(base)
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node[key]
    if value is ...:
        del node[last]
    else:
        node[last] = value
    return data


# ------------------------------------------------------------------------------------ examples
def test_examples_parse():
    helical = load_spec(EXAMPLES / "helical_crease.toml")
    assert helical.crease_length == 150.0 and helical.length_unit == "mm"
    assert isinstance(helical.left_interface, Arc) and isinstance(helical.left_outer, Offset)
    assert helical.left_outer.distance == 12.0 and helical.right_outer.distance == -18.0  # right: to the right
    assert helical.branches == ALL_BRANCHES
    assert (helical.stations, helical.points_per_generator) == (200, 30)
    crease = helical.crease()
    assert np.allclose(crease.curvature, 0.02) and np.allclose(crease.torsion, 0.008)

    degenerate = load_spec(EXAMPLES / "degenerate_arcs.toml")
    assert degenerate.left_interface.geodesic_curvature == -degenerate.right_interface.geodesic_curvature
    assert np.allclose(degenerate.crease().torsion, 0.0)

    sampled = load_spec(EXAMPLES / "sampled_crease.toml")
    assert abs(sampled.left_interface.length - sampled.crease_length) <= 1e-6 * sampled.crease_length
    assert [b.name for b in sampled.branches] == ["sL+1_dL-1_sR+1_dR+1", "sL-1_dL+1_sR-1_dR-1"]
    crease = sampled.crease(60)
    s = crease.s
    L = sampled.crease_length
    # the CSV samples a crease with κ = 0.025 (1 + 0.3 sin 2πs/L), τ = 0.004 + 0.003 cos 2πs/L
    assert L == pytest.approx(120.0, rel=1e-8)
    # measured: 4.2e-6 at the end stations (spline end conditions), 3e-8 inside; torsion 7.3e-5
    assert np.allclose(crease.curvature, 0.025 * (1 + 0.3 * np.sin(2 * np.pi * s / L)), atol=1e-5)
    assert np.allclose(crease.curvature[5:-5], 0.025 * (1 + 0.3 * np.sin(2 * np.pi * s / L))[5:-5], atol=1e-7)
    assert np.allclose(crease.torsion, 0.004 + 0.003 * np.cos(2 * np.pi * s / L), atol=2e-4)


def test_with_mesh_overrides():
    spec = parse_spec(BASE)
    other = spec.with_mesh(stations=25, points_per_generator=3, branches=["sL-1_dL+1_sR+1_dR+1"])
    assert other.crease().s.size == 25 and other.points_per_generator == 3
    assert [b.name for b in other.branches] == ["sL-1_dL+1_sR+1_dR+1"]
    with pytest.raises(SpecError, match=r"^branches\[0\]: unknown branch 'nope'"):
        spec.with_mesh(branches=["nope"])


# ------------------------------------------------------------------------------- expressions
def test_expression_values_and_exact_derivatives():
    s = RNG.uniform(0.1, 3.0, 50)
    cases = {
        "0.02 + 0.005*sin(2*pi*s/150)": (0.02 + 0.005 * np.sin(2 * np.pi * s / 150),
                                          0.005 * np.cos(2 * np.pi * s / 150) * 2 * np.pi / 150),
        "exp(-s)*cos(3*s) - s**2/7": (np.exp(-s) * np.cos(3 * s) - s ** 2 / 7,
                                      -np.exp(-s) * np.cos(3 * s) - 3 * np.exp(-s) * np.sin(3 * s) - 2 * s / 7),
        "sqrt(1 + s) / log(2 + s) + tanh(s) - -abs(s - 1)": (
            np.sqrt(1 + s) / np.log(2 + s) + np.tanh(s) + np.abs(s - 1),
            0.5 / np.sqrt(1 + s) / np.log(2 + s) - np.sqrt(1 + s) / (np.log(2 + s) ** 2 * (2 + s))
            + 1 / np.cosh(s) ** 2 + np.sign(s - 1)),
        "s**s": (s ** s, s ** s * (np.log(s) + 1)),
        "arctan(s) + arcsin(s/4) + cosh(s)": (np.arctan(s) + np.arcsin(s / 4) + np.cosh(s),
                                              1 / (1 + s * s) + 0.25 / np.sqrt(1 - s * s / 16) + np.sinh(s)),
    }
    for text, (value, derivative) in cases.items():
        expression = Expression(text, "crease.curvature")
        v, d = expression.evaluate(s, derivative=True)
        assert np.allclose(v, value, rtol=1e-13, atol=1e-14), text
        assert np.allclose(d, derivative, rtol=1e-12, atol=1e-13), text
        # complex-step differentiation goes through the evaluator too (used for κ'')
        h = 1e-30
        assert np.allclose(expression(s + 1j * h).imag / h, derivative, rtol=1e-12, atol=1e-13), text


@pytest.mark.parametrize("text, message", [
    ("__import__('os').system('true')", "not allowed"),
    ("s.real", "Attribute is not allowed"),
    ("open('x')", "function 'open' is not allowed"),
    ("sin(s, 2)", "takes exactly one argument"),
    ("sin(x=s)", "takes exactly one argument"),
    ("t + 1", "unknown name 't'"),
    ("'abc'", "only numbers"),
    ("True", "only numbers"),
    ("s if s else 1", "IfExp is not allowed"),
    ("s < 1", "Compare is not allowed"),
    ("s % 2", "operator Mod is not allowed"),
    ("[s]", "List is not allowed"),
    ("lambda: 1", "Lambda is not allowed"),
    ("(s", "cannot parse"),
    ("np.sin(s)", "is not allowed"),
])
def test_expression_rejects_anything_else(text, message):
    with pytest.raises(SpecError, match=message) as info:
        Expression(text, "crease.torsion")
    assert info.value.field == "crease.torsion"


def test_expression_non_finite_names_station():
    with pytest.raises(SpecError, match=r"crease.curvature: 'log\(s - 2\)' is not finite \(value\) at s = 0"):
        Expression("log(s - 2)", "crease.curvature").evaluate(np.linspace(0, 4, 5))


def test_curvature_torsion_expressions_through_spec():
    data = spec_with("crease.curvature", "0.5 + 0.1*sin(s)")
    data = spec_with("crease.torsion", "0.1*cos(s/2)", data)
    crease = parse_spec(data).crease(31)
    assert np.allclose(crease.curvature, 0.5 + 0.1 * np.sin(crease.s), atol=1e-14)
    assert np.allclose(crease.curvature_derivative, 0.1 * np.cos(crease.s), atol=1e-14)
    assert np.allclose(crease.curvature_second_derivative, -0.1 * np.sin(crease.s), atol=1e-9)
    assert np.allclose(crease.torsion_derivative, -0.05 * np.sin(crease.s / 2), atol=1e-12)
    # sampled arrays (cubic spline): the same crease to interpolation accuracy
    grid = np.linspace(0, 10, 101)
    data = spec_with("crease.curvature", list(0.5 + 0.1 * np.sin(grid)))
    data = spec_with("crease.torsion", list(0.1 * np.cos(grid / 2)), data)
    data = spec_with("crease.arclength", list(grid), data)
    sampled = parse_spec(data).crease(31)
    assert np.allclose(sampled.position, crease.position, atol=1e-5)


def test_sampled_interface_inline_and_csv(tmp_path):
    theta = np.linspace(0.0, 10.0 * 0.2, 30)  # arc of curvature 0.2 and length 10
    points = np.c_[np.sin(theta) / 0.2, (1 - np.cos(theta)) / 0.2]
    data = spec_with("left.interface", {"type": "sampled", "points": points.tolist()})
    spec = parse_spec(data)
    assert isinstance(spec.left_interface.base, Sampled) or isinstance(spec.left_interface, Sampled)
    assert np.allclose(spec.left_interface.curvature(np.linspace(0, 10, 11)), 0.2, atol=1e-5)
    csv = tmp_path / "left.csv"
    csv.write_text("x,y\n# a comment\n" + "\n".join(f"{x},{y}" for x, y in points))
    data = spec_with("left.interface", {"type": "sampled", "file": "left.csv"})
    spec = parse_spec(data, base_dir=tmp_path)
    assert spec.left_interface.length == pytest.approx(10.0, rel=1e-6)


# --------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("path, value, field, message", [
    ("left.outer", ..., "left.outer", "missing required field"),
    ("crease.torsion", ..., "crease.torsion", "missing required field"),
    ("left.interface.radius", 3.0, "left.interface.radius", "unknown key"),
    ("colour", "red", "colour", "unknown key"),
    ("mesh.stations", "many", "mesh.stations", "must be an integer"),
    ("mesh.stations", 2, "mesh.stations", "at least 3"),
    ("mesh.points_per_generator", 1.5, "mesh.points_per_generator", "must be an integer"),
    ("left.interface.curvature", "0.2", "left.interface.curvature", "must be a number"),
    ("left.interface.curvature", True, "left.interface.curvature", "must be a number"),
    ("left.interface.curvature", math.nan, "left.interface.curvature", "finite"),
    ("right.outer.distance", math.inf, "right.outer.distance", "finite"),
    ("right.outer.distance", -1.0, "right.outer.distance", "positive"),
    ("crease.length", 0.0, "crease.length", "positive"),
    ("crease.curvature", [0.5, math.nan, 0.5, 0.5], "crease.curvature[1]", "finite"),
    ("crease.curvature", "0.5/(s - 5)", "crease.curvature", "not finite"),
    ("crease.curvature", {"a": 1}, "crease.curvature", "must be a number, an expression"),
    ("left.interface.length", 9.0, "left.interface.length", "differs from the crease length"),
    ("left.interface.type", "spiral", "left.interface.type", "must be one of"),
    ("left.interface.type", "offset", "left.interface.type", "must be one of"),  # offsets are for outer curves
    ("left.interface.start", [1.0], "left.interface.start", "at least 2"),
    ("left.outer", {"type": "arc", "curvature": 0.2}, "left.outer.length", "missing required field"),
    ("branches", ["sL+1_dL+1_sR+1_dR+1"], "branches[0]", "unknown branch"),
    ("branches", [[1, 1, 1, 1]], "branches[0]", "not an admissible branch"),
    ("branches", [], "branches", "non-empty list"),
    ("length_unit", "furlong", "length_unit", "must be one of"),
    ("crease.type", "spline", "crease.type", "must be one of"),
])
def test_bad_fields_are_named(path, value, field, message):
    with pytest.raises(SpecError, match=message) as info:
        parse_spec(spec_with(path, value))
    assert info.value.field == field
    assert str(info.value).startswith(field + ": ")


def test_geometry_errors_name_the_field_and_station():
    with pytest.raises(GeometryError, match=r"^left.outer.distance at s = 0: offset distance 6 reaches the centre"):
        parse_spec(spec_with("left.outer.distance", 6.0))  # radius of curvature 5
    with pytest.raises(GeometryError, match=r"^crease.curvature at s = 1.5708.*inflection"):
        parse_spec(spec_with("crease.curvature", "cos(s)"))
    data = spec_with("crease", {"type": "points", "points": [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0], [4, 0, 0]]})
    with pytest.raises(GeometryError, match=r"^crease.points: the crease is straight .* everywhere"):
        parse_spec(data)  # a straight line: no Frenet frame anywhere (not an inflection at one station)
    data = spec_with("crease", {"type": "points", "points": [[0, 0, 0], [1, 0, 0], [1, 0, 0], [3, 1, 0], [4, 0, 2]]})
    with pytest.raises(GeometryError, match=r"^crease.points: sampled points 1 and 2 coincide"):
        parse_spec(data)


def test_files_and_toml_errors(tmp_path):
    with pytest.raises(SpecError, match=r"^spec: file not found"):
        load_spec(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[crease\ntype = 'points'\n")
    with pytest.raises(SpecError, match=r"^spec: bad.toml is not valid TOML"):
        load_spec(bad)
    data = spec_with("left.interface", {"type": "sampled", "file": "nowhere.csv"})
    with pytest.raises(SpecError, match=r"^left.interface.file: file not found"):
        parse_spec(data, base_dir=tmp_path)
    (tmp_path / "three.csv").write_text("1,2,3\n4,5,6\n7,8,9\n1,1,1\n")
    data = spec_with("left.interface", {"type": "sampled", "file": "three.csv"})
    with pytest.raises(SpecError, match=r"^left.interface.file: three.csv line 1: expected 2 numbers, got 3"):
        parse_spec(data, base_dir=tmp_path)
    data = spec_with("left.interface", {"type": "sampled", "file": "three.csv", "points": [[0, 0]] * 4})
    with pytest.raises(SpecError, match="exactly one of 'points'"):
        parse_spec(data, base_dir=tmp_path)


def test_sampled_example_data_regenerates(tmp_path, monkeypatch):
    """The CSV files of sampled_crease.toml are what examples/make_sampled_example.py writes."""
    import runpy

    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(EXAMPLES / "make_sampled_example.py"), run_name="__main__")
    for name in ("sampled_crease_points.csv", "sampled_left_interface.csv"):
        fresh = np.loadtxt(tmp_path / name, delimiter=",", skiprows=1)
        shipped = np.loadtxt(EXAMPLES / name, delimiter=",", skiprows=1)
        assert np.allclose(fresh, shipped, rtol=0, atol=1e-9), name


@pytest.mark.parametrize("value, field, words", [
    ([[0.0, 1.0], [2.0, "3"]], "p[1]", "numbers only"), ([[0.0, 1.0], [True, 3.0]], "p[1]", "numbers only"),
    ([[0.0, 1.0], [2.0, float("nan")]], "p[1]", "finite"), ([[0.0, 1.0], [2.0, 10**400]], "p[1]", "too large"),
    ([[0.0, 1.0], (2.0, 3.0)], "p[1]", "list of 2 numbers"), ([[0.0, 1.0], [2.0]], "p[1]", "list of 2 numbers"),
    ([[0.0, 1.0]], "p", "at least 2 entries")])
def test_a_points_list_names_the_bad_row_on_the_fast_path_too(value, field, words):
    from symfold.errors import SpecError
    from symfold.geometry import tables

    with pytest.raises(SpecError, match=words) as error:
        tables.array(value, "p", columns=2)
    assert error.value.field == field
    good = tables.array([[0, 1.5], [2, 3]], "p", columns=2)  # ints and floats: the array at once
    assert good.dtype == float and good.tolist() == [[0.0, 1.5], [2.0, 3.0]]
