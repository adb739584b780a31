"""Design objective (c), symfold design with a [shape] goal: a helix recovered, the written spec folded, bad goals."""
import json
import math
import sys

import numpy as np
import pytest

from symfold.cli import main
from symfold.errors import SpecError
from symfold.geometry.spec import load_spec
from symfold.inverse.shape import distances_to_crease, parse_shape_goal

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

KAPPA, TAU, LENGTH = 0.02, 0.008, 150.0


def helix(s):
    """The helix of curvature KAPPA and torsion TAU from r = 0 with (t, n, b) = (e1, e2, e3), in closed form:
    t(s) turns about the Darboux axis (τ, 0, κ)/θ at the rate θ = √(κ² + τ²)."""
    s = np.atleast_1d(s)
    theta = math.hypot(KAPPA, TAU)
    axis = np.array([TAU, 0.0, KAPPA]) / theta
    along = TAU / theta * axis
    return (np.outer(s, along) + np.outer(np.sin(theta * s) / theta, np.array([1.0, 0, 0]) - along)
            + np.outer((1 - np.cos(theta * s)) / theta, np.array([0.0, KAPPA / theta, 0.0])))


def goal_text(points, coefficients=2, extra=""):
    rows = ",\n  ".join("[" + ", ".join(f"{x:.15g}" for x in p) + "]" for p in points)
    return f"""title = "helix"
length_unit = "mm"
[design]
family = "frenet"
length = {LENGTH}
curvature_coefficients = {coefficients}
torsion_coefficients = {coefficients}
curvature_start = 0.015
torsion_start = 0.0
{extra}
[design.left]
geodesic_curvature = 0.01
[design.right]
geodesic_curvature = -0.006
distance = 18.0
[shape]
tol = 1e-4
points = [
  {rows}
]
"""


def test_a_helix_is_recovered_and_its_spec_folds_through_the_points(tmp_path, capsys):
    # six points of the closed-form helix; the family (κ, τ linear) holds it. The design mesh (RK4, 16 steps a
    # gap) has a measured error of 1.4e-6 mm, observed order 4.0, i.e. a κ error of about 1.4e-6 / L² ≈ 6e-11 per
    # mm (3e-9 relative); measured 2e-10 per mm (1e-8 relative), so 1e-6 relative leaves a margin of 100. The
    # spec's crease (symfold fold's own integrator, 200 stations) passes within 5.7e-7 mm of the points
    # (measured): 1e-5 mm is the mesh error's bar (1.4e-6) with a margin of 7.
    points = helix(np.linspace(0.0, LENGTH, 7)[1:])
    goal = tmp_path / "goal.toml"
    goal.write_text(goal_text(points))
    out = tmp_path / "out"
    assert main(["design", str(goal), "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert np.allclose(report["curvature_coefficients"], KAPPA, rtol=1e-6)
    assert np.allclose(report["torsion_coefficients"], TAU, rtol=1e-6)
    assert report["left_curvature"] == pytest.approx(0.01) and report["right_curvature"] == pytest.approx(-0.006)
    assert abs(report["observed_order"] - 4.0) < 0.1 and report["mesh_error"] < 1e-5  # RK4: measured 4.00
    assert report["residual_rms"] < report["tol"] and report["converged"]
    assert {p.split("/")[-1].split("\\")[-1] for p in report["files"]} == {"fold.toml", "design.json", "shape.png"}
    spec = load_spec(out / "fold.toml")  # symfold fold's reader
    assert np.max(distances_to_crease(spec.crease(), points)) < 1e-5
    assert main(["fold", str(out / "fold.toml"), "--out", str(tmp_path / "folded"), "--json"]) == 0
    folded = json.loads(capsys.readouterr().out)
    assert folded  # the four configurations folded without error


def test_distance_to_a_sampled_crease_is_accurate_between_stations():
    from symfold.geometry.crease import crease_from_curvature_torsion

    crease = crease_from_curvature_torsion(lambda s: np.full(np.shape(s), KAPPA), lambda s: np.full(np.shape(s), TAU),
                                           LENGTH, 200)
    on = helix(np.array([25.0, 50.3, 149.9]))
    assert np.max(distances_to_crease(crease, on)) < 1e-7  # the Hermite interpolant's error, h⁴ κ³/384 ~ 1e-8
    normal = np.array([0.0, 1.0, 0.0])  # the normal at s = 0: a point 0.5 mm off the start
    assert distances_to_crease(crease, [0.5 * -normal])[0] == pytest.approx(0.5, rel=1e-9)


def test_too_few_points_are_named():
    data = tomllib.loads(goal_text(helix([50.0, 100.0]), coefficients=3))
    with pytest.raises(SpecError, match="shape.points.*too few points: 2 point.*at least 3"):
        parse_shape_goal(data)


def test_an_interface_reads_geodesic_curvature_or_its_old_name_curvature():
    """κg of [design.left]/[design.right] is geodesic_curvature (bounds geodesic_curvature_min/_max); the old keys
    curvature, curvature_min, curvature_max, which shared their name with the crease's κ, are still read."""
    new = goal_text(helix([50.0, 100.0, 150.0]), coefficients=3).replace(
        "[design.left]\ngeodesic_curvature = 0.01",
        "[design.left]\ngeodesic_curvature = 0.01\ngeodesic_curvature_min = 0.005\ngeodesic_curvature_max = 0.012")
    old = new.replace("geodesic_curvature", "curvature")
    assert "geodesic" not in old
    goals = [parse_shape_goal(tomllib.loads(text)) for text in (new, old)]
    assert goals[0].requested == goals[1].requested == (0.01, -0.006)
    for a, b in ((goals[0].lower, goals[1].lower), (goals[0].upper, goals[1].upper), (goals[0].start, goals[1].start)):
        assert np.array_equal(a, b)
    assert goals[0].lower[-2:].tolist() == [0.005, -0.006] and goals[0].upper[-2:].tolist() == [0.012, -0.006]
    both = tomllib.loads(new.replace("geodesic_curvature = -0.006", "geodesic_curvature = -0.006\ncurvature = -0.006"))
    with pytest.raises(SpecError, match="not both") as error:
        parse_shape_goal(both)
    assert error.value.field == "design.right.curvature"
    for text, field in ((new, "design.left.geodesic_curvature"), (old, "design.left.curvature")):
        outside = tomllib.loads(text.replace("curvature = 0.01\n", "curvature = 0.02\n", 1))
        with pytest.raises(SpecError, match=r"outside \[(geodesic_)?curvature_min") as error:
            parse_shape_goal(outside)
        assert error.value.field == field
    with pytest.raises(SpecError, match="missing required field") as error:
        parse_shape_goal(tomllib.loads(new.replace("geodesic_curvature = -0.006\n", "")))
    assert error.value.field == "design.right.geodesic_curvature"


def test_points_beyond_the_crease_length_exit_2(tmp_path, capsys):
    goal = tmp_path / "goal.toml"
    goal.write_text(goal_text([[100.0, 0.0, 0.0], [100.0, 60.0, 0.0]]))
    assert main(["design", str(goal), "--out", str(tmp_path / "out")]) == 2
    message = capsys.readouterr().err
    assert "shape.points" in message and "no crease of the family reaches them" in message and "160" in message
    assert not (tmp_path / "out").exists()


def test_points_no_admissible_crease_reaches_exit_2_with_the_best_point(tmp_path, capsys):
    # the helix needs κ = 0.02; the family is capped at 0.012, so the best admissible crease misses the points
    goal = tmp_path / "goal.toml"
    goal.write_text(goal_text(helix(np.linspace(0.0, LENGTH, 4)[1:]), coefficients=1,
                              extra="curvature_max = 0.012\ncurvature_start = 0.011").replace(
        "curvature_start = 0.015\n", "", 1))
    assert main(["design", str(goal)]) == 2
    message = capsys.readouterr().err
    assert "shape.points" in message and "no admissible crease" in message and "RMS distance" in message


def test_the_example_starts_from_the_points_discrete_curvature_and_torsion():
    # examples/design_shape.toml: points of κ = 0.02 − 0.006 u, τ = 0.004 + 0.008 u (u = s/L); the start fitted to
    # the polyline's discrete κ, τ lies within 5 % (κ) and 0.002 per mm (τ) of the Bernstein coefficients
    from pathlib import Path

    from symfold.inverse.shape import load_shape_goal

    goal = load_shape_goal(Path(__file__).resolve().parent.parent / "examples" / "design_shape.toml")
    assert np.allclose(goal.start[:3], [0.02, 0.017, 0.014], rtol=0.05)
    assert np.allclose(goal.start[3:6], [0.004, 0.008, 0.012], atol=0.002)
    assert goal.branches and len(goal.points) == 8


def test_points_from_a_csv_file_beside_the_goal(tmp_path):
    from symfold.inverse.shape import load_shape_goal

    points = helix(np.linspace(0.0, LENGTH, 5)[1:])
    np.savetxt(tmp_path / "points.csv", points, delimiter=",", header="x,y,z", comments="")
    text = goal_text(points)
    text = text[:text.index("points = [")] + 'file = "points.csv"\nconfiguration = "sL+1_dL-1_sR+1_dR+1"\n'
    goal = load_shape_goal(_write(tmp_path / "goal.toml", text))
    assert np.allclose(goal.points, points) and goal.branches == ["sL+1_dL-1_sR+1_dR+1"]
    with pytest.raises(SpecError, match="shape.configuration"):
        load_shape_goal(_write(tmp_path / "bad.toml", text.replace('"sL+1_dL-1_sR+1_dR+1"', '"sideways"')))


def _write(path, text):
    path.write_text(text)
    return path


def test_an_interface_too_curved_for_the_crease_moves_only_as_far_as_admissibility_needs():
    # the helix has κ = 0.02; the left interface asks for κg = 0.025 within [0.002, 0.025] and a margin of 0.001:
    # the crease is unchanged and κg comes out at κ − margin = 0.019 (to the κ coefficient's recovery, 1e-6)
    from symfold.inverse.shape import design_shape

    text = goal_text(helix(np.linspace(0.0, LENGTH, 4)[1:]), coefficients=1, extra="curvature_margin = 0.001")
    text = text.replace("[design.left]\ngeodesic_curvature = 0.01",
                        "[design.left]\ngeodesic_curvature = 0.025\ngeodesic_curvature_min = 0.002")
    data = tomllib.loads(text)
    result = design_shape(parse_shape_goal(data))
    assert result.curvature_coefficients[0] == pytest.approx(KAPPA, rel=1e-5)
    assert result.left_curvature == pytest.approx(result.curvature_coefficients[0] - 0.001, abs=1e-12)
    assert result.right_curvature == pytest.approx(-0.006) and result.residual_rms < result.tol
    assert "kappa[0] >= |kappa_g left| + margin" in result.active


def test_too_many_rk4_steps_are_refused():
    data = tomllib.loads(goal_text(helix(np.linspace(0.0, LENGTH, 7)[1:])).replace("tol = 1e-4", "steps = 400"))
    with pytest.raises(SpecError, match="shape.steps.*2400 RK4 steps; at most 2000"):
        parse_shape_goal(data)


def test_the_example_meets_its_tolerance_and_recovers_its_crease(capsys):
    # the points are the crease's to 0.001 mm; the design meets them to 3.0e-4 mm RMS (docs/design.md) and returns
    # κ, τ within 5e-6 per mm of the coefficients they were made from (measured 3e-6: the rounding's effect)
    from pathlib import Path

    example = Path(__file__).resolve().parent.parent / "examples" / "design_shape.toml"
    assert main(["design", str(example), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["residual_rms"] < 1e-3 < report["tol"]
    assert np.allclose(report["curvature_coefficients"], [0.02, 0.017, 0.014], atol=5e-6)
    assert np.allclose(report["torsion_coefficients"], [0.004, 0.008, 0.012], atol=5e-6)
    assert (report["left_curvature"], report["right_curvature"]) == pytest.approx((0.01, -0.006), abs=1e-15)
