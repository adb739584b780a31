"""Inverse design (symfold design, symfold.design): the load gradient, a known optimum, the written curve, bad goals."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from symfold.cli import main
from symfold.errors import SpecError
from symfold.inverse.family import BernsteinFamily, bernstein
from symfold.inverse.goal import parse_goal
from symfold.inverse.sensitivity import ModeLoad
from symfold.mechanics import buckling
from symfold.mechanics.reference_curve import load_curve, parse_curve

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_bernstein_basis_and_expression():
    u = np.linspace(0.0, 1.0, 11)
    values, slopes = bernstein(3, u)
    assert np.allclose(values.sum(axis=1), 1.0) and np.allclose(slopes.sum(axis=1), 0.0, atol=1e-12)
    h = 1e-6
    numeric = (bernstein(3, u[1:-1] + h)[0] - bernstein(3, u[1:-1] - h)[0]) / (2 * h)
    assert np.allclose(numeric, slopes[1:-1], atol=1e-8)
    family = BernsteinFamily(4, 120.0)
    b = np.array([2.0, 4.0, 3.0, 1.5])
    curve = parse_curve({"curve": {"type": "curvature", "curvature": family.expression(b), "length": 120.0}})
    s = np.linspace(0.0, 120.0, 7)
    assert np.allclose(curve.curvature(s) * 120.0, family.profile(b, s / 120.0)[0], rtol=1e-13)
    assert curve.turning_angle == pytest.approx(family.turning(b), rel=1e-10)


@pytest.mark.parametrize("mode, b, single", [("overlaid", [2.5, 3.3, 3.0], False),
                                             ("symmetric", [2.5, 3.3, 3.0], False), ("overlaid", [2.2], False),
                                             ("overlaid", [2.5, 3.3, 3.0], True)])
def test_load_gradient_matches_central_differences(mode, b, single):
    # dc/db from the KKT sensitivity (one solve per shortening) against central differences of c itself on
    # the same mesh and shortening; measured agreement with h = 1e-4: 2e-9 to 7e-9 relative (h = 1e-3: up to 4e-7,
    # the differences' truncation error)
    b = np.array(b)
    # single: the path's load at δ̃ = 0.04 (one solve), the critical load otherwise (three)
    load = ModeLoad(mode, BernsteinFamily(b.size, 150.0), nodes=8, shortening=0.04 if single else 1e-3,
                    tolerance=1e-6, single=single)
    c, gradient = load(b)
    h = 1e-4
    for k in range(b.size):
        e = np.zeros(b.size)
        e[k] = h
        numeric = (load(b + e, gradient=False)[0] - load(b - e, gradient=False)[0]) / (2 * h)
        assert gradient[k] == pytest.approx(numeric, rel=1e-6), k
    assert load.solves == (1 if single else 3) * (1 + 2 * b.size)


def test_arc_target_from_a_start_20_percent_away(tmp_path, capsys):
    # start at 139°, 0.8 × the answer 173.85° (c(139°) = 1.227); the arc angle found gives c = 0.85
    # in symfold buckle --arc-angle, and the written curve re-solved gives the same value
    out = tmp_path / "design"
    assert main(["design", str(EXAMPLES / "design_target_arc.toml"), "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    tol = report["goal"]["tol"]
    assert report["mode"] == "overlaid" and report["target"] == 0.85
    assert abs(report["achieved"] - 0.85) <= report["load_coefficient_error"] + tol
    assert abs(report["design_mesh_value"] - 0.85) <= 1e-9
    assert report["optimality"]["active"] == ["goal.target"]
    assert report["inner_solves"] > 0 and report["outer_iterations"] > 0
    written = buckling.critical_load("overlaid", curve=out / "design.toml")
    assert written.load_coefficient == pytest.approx(report["achieved"], abs=1e-12)
    arc = buckling.critical_load("overlaid", arc_angle_deg=report["turning_deg"])
    assert abs(arc.load_coefficient - 0.85) <= arc.load_coefficient_error + tol
    assert load_curve(out / "design.toml").is_arc
    for name in ("design.json", "history.png", "curvature.png"):
        assert (out / name).stat().st_size > 0


@pytest.mark.slow
def test_maximum_load_example_is_a_kkt_point():
    from symfold.inverse.optimise import design

    result = design(EXAMPLES / "design_max_load.toml")
    assert result.turning_deg == pytest.approx(180.0, abs=1e-9)
    assert result.optimality["kkt_residual"] < 1e-6 and result.optimality["multiplier_signs_ok"]
    assert "design.turning_deg" in result.optimality["active"]
    semicircle = buckling.critical_load("overlaid", 180.0)
    assert result.achieved > semicircle.load_coefficient  # the arc is admissible: the optimum is not worse
    assert all(c["met"] for c in result.constraints)


def _goal(**changes):
    data = {"design": {"family": "bezier", "length": 100.0, "coefficients": 3, "turning_deg": 180.0,
                       "curvature_min": 0.01, "curvature_max": 0.05}, "goal": {"mode": "overlaid", "target": 0.8}}
    for key, value in changes.items():
        table, name = key.split("__")
        if value is None:
            data[table].pop(name, None)
        else:
            data.setdefault(table, {})[name] = value
    return data


@pytest.mark.parametrize("changes, field", [
    ({"design__curvature_min": 0.06}, "design.curvature_min"),  # min above max
    ({"design__turning_deg": None, "design__turning_min_deg": 200.0, "design__turning_max_deg": 100.0},
     "design.turning_min_deg"),
    ({"design__curvature_max": 0.02, "design__turning_deg": 300.0}, "design.turning_deg"),  # no admissible member
    ({"design__coefficients": 20}, "design.coefficients"),
    ({"goal__objective": "max"}, "goal.target"),
    ({"goal__mode": "circular"}, "goal.mode"),
    ({"design__family": "spiral"}, "design.family"),
])
def test_bad_goals_name_the_field(changes, field):
    with pytest.raises(SpecError) as error:
        parse_goal(_goal(**changes))
    assert error.value.field == field


def test_contradictory_constraints_are_refused():
    data = _goal()
    data["constraint"] = [{"mode": "overlaid", "min": 0.9}]
    with pytest.raises(SpecError, match="contradicts goal.target"):
        parse_goal(data)
    data["constraint"] = [{"mode": "symmetric", "min": 1.2}, {"mode": "symmetric", "max": 1.0}]
    with pytest.raises(SpecError, match="contradicts constraint") as error:
        parse_goal(data)
    assert error.value.field == "constraint[1]"


def test_a_target_out_of_reach_ends_with_the_best_point(tmp_path, capsys):
    # c falls from 0.99 to 0.69 between 150° and 200°: c = 0.5 is out of reach; the best point is the bound 200°
    goal = tmp_path / "goal.toml"
    goal.write_text('[design]\nfamily = "arc"\nlength = 100.0\narc_angle_deg = 170.0\narc_angle_min_deg = 150.0\n'
                    'arc_angle_max_deg = 200.0\n[goal]\nmode = "overlaid"\ntarget = 0.5\n')
    out = tmp_path / "out"
    assert main(["design", str(goal), "--out", str(out)]) == 2
    message = capsys.readouterr().err
    assert "goal.target: 0.5 cannot be met" in message and "arc angle 200°" in message
    assert "Traceback" not in message and not out.exists()
    assert math.isfinite(float(message.split("overlaid c = ")[1].split()[0]))


def test_the_python_entry_point_is_the_design_function():
    import symfold

    assert callable(symfold.design) and symfold.design.__module__ == "symfold.inverse.optimise"


def test_circular_target_meets_the_closed_form():
    # the circular mode's load has a derived closed form c(θ) (generated/small_deformation.py): the designed
    # arc angle must give the target through it, within the forward solve's bar
    from symfold.generated import small_deformation
    from symfold.inverse.optimise import design

    goal = parse_goal({"design": {"family": "arc", "length": 100.0, "arc_angle_deg": 160.0},
                       "goal": {"mode": "circular", "target": 1.1}})
    result = design(goal)
    exact = float(small_deformation.circular_load_coefficient()(math.radians(result.turning_deg)))
    assert abs(exact - 1.1) <= result.load_coefficient_error + goal.tol
    assert abs(result.achieved - exact) <= result.load_coefficient_error


@pytest.mark.slow
def test_path_load_target_agrees_with_symfold_path(tmp_path, capsys):
    # objective (b): the overlaid load at 6 mm of shortening on the path; the written curve traced by symfold path
    out = tmp_path / "design"
    assert main(["design", str(EXAMPLES / "design_path_load.toml"), "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["shortening"] == 6.0 and abs(report["achieved"] - 0.85) <= report["load_coefficient_error"] + 1e-6
    from symfold.mechanics.path import trace_path

    path = trace_path("overlaid", 6.0, 12, curve=out / "design.toml", geometry=False)
    point = path.points[-1]
    assert point.shortening == pytest.approx(6.0, abs=1e-12)
    assert abs(point.load_coefficient - report["achieved"]) <= point.load_coefficient_error + report[
        "load_coefficient_error"]
