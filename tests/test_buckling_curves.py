"""Buckling of a degenerate origami on any reference curve (CURVE.toml, symfold.mechanics.reference_curve)."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from symfold.cli import main
from symfold.errors import GeometryError, SpecError
from symfold.mechanics import buckling
from symfold.mechanics.intrinsic_curve import EllipseArc
from symfold.mechanics.path import MODE_BRANCHES, _crease_shape, admissibility, build_continuation
from symfold.mechanics.reference_curve import from_planar, load_curve, parse_curve
from symfold.numerics.strategy import Collocation, SolverOptions

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_an_arc_in_every_format_gives_the_arc_angle_load(mode):
    reference = buckling.critical_load(mode, 180.0)
    for name in ("curve_semicircle_arc", "curve_semicircle_curvature", "curve_semicircle_sampled"):
        r = buckling.critical_load(mode, curve=EXAMPLES / f"{name}.toml")
        assert abs(r.load_coefficient - reference.load_coefficient) <= (r.load_coefficient_error
                                                                        + reference.load_coefficient_error), name
        # radius 50 mm: P/(D ω) = c π κg² per mm², P L²/(D ω) the same for every size
        assert r.load == pytest.approx(r.load_coefficient * math.pi * 0.02**2, rel=1e-12)
        assert r.normalised_load == pytest.approx(reference.normalised_load, rel=1e-5)
        assert r.curve["length_unit"] == "mm" and r.curve["turning_angle_deg"] == pytest.approx(180.0, abs=1e-6)
    assert load_curve(EXAMPLES / "curve_semicircle_arc.toml").is_arc
    assert not load_curve(EXAMPLES / "curve_semicircle_sampled.toml").is_arc  # a spline: κg constant to 7e-8 only


def test_a_clockwise_curve_is_its_mirror_image():
    data = {"curve": {"type": "curvature", "curvature": "-0.02*(1 + 0.3*s/150)", "length": 150.0}}
    clockwise = parse_curve(data)
    counter = parse_curve({"curve": {"type": "curvature", "curvature": "0.02*(1 + 0.3*s/150)", "length": 150.0}})
    assert clockwise.mirrored and not counter.mirrored
    a = buckling.critical_load("symmetric", curve=clockwise)
    b = buckling.critical_load("symmetric", curve=counter)
    assert a.load_coefficient == pytest.approx(b.load_coefficient, abs=1e-12)


def test_varying_curvature_adaptive_load_agrees_with_a_fine_mesh():
    """Half ellipse of aspect ratio 3/2 (exact κg(s)): the adaptive load is within its bound of 64 intervals (the
    order on 8 ... 64 intervals is in tests/test_convergence_orders.py)."""
    curve = from_planar(EllipseArc(1.5, 1.0), kind="ellipse")
    fine = buckling.critical_load("symmetric", curve=curve, collocation=Collocation(intervals=64),
                                  solver=SolverOptions(estimate_error=False, tol=1e-9),
                                  shortening=3e-4).load_coefficient
    adaptive = buckling.critical_load("symmetric", curve=curve, solver=SolverOptions(tol=1e-8))
    assert abs(adaptive.load_coefficient - fine) <= adaptive.load_coefficient_error + 1e-8
    # the ellipse is no arc: its coefficient uses the mean geodesic curvature Θ/L and differs from the circle's
    assert abs(adaptive.load_coefficient - 0.9740016) > 0.05


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_the_fold_pipeline_sees_the_derived_kinematics(mode):
    # the crease of a varying-κg curve, folded by the geometry pipeline (its own α' with κg', eq:beta):
    # the mode's branch relation holds and the flank's cot β is the NLP's generator field
    curve = from_planar(EllipseArc(1.5, 1.0), kind="ellipse")
    nlp, continuation = build_continuation(mode, collocation=Collocation(intervals=16), curve=curve)
    point = continuation.start(0.05, nlp.initial_guess(0.05))
    crease = _crease_shape(nlp, point.w)
    ok, report, folded = admissibility(crease, mode, curve, panel_width=0.1)
    assert folded is not None, report
    assert folded.branch.signs == MODE_BRANCHES[mode]
    left = folded.left.vertices - folded.crease.position[:, None, :]
    right = folded.right.vertices - folded.crease.position[:, None, :]
    if mode == "overlaid":
        assert np.max(np.abs(left - right)) < 1e-8
    else:
        b = folded.crease.binormal
        mirrored = left - 2.0 * np.einsum("nmk,nk->nm", left, b)[:, :, None] * b[:, None, :]
        assert np.max(np.abs(mirrored - right)) < 1e-8
    s = folded.left.s
    t_nlp = np.interp(s, crease["s"] - crease["s"][0], crease["generator_cot_beta"])
    interior = (s > 0.1 * s[-1]) & (s < 0.9 * s[-1])
    scale = max(1.0, float(np.max(np.abs(t_nlp[interior]))))
    assert np.max(np.abs(folded.left.cot_beta[interior] - t_nlp[interior])) < 2e-2 * scale


@pytest.mark.parametrize("table, field", [
    ({"type": "curvature", "curvature": "0.01*(s - 50)", "length": 100.0}, "curve.curvature"),  # inflection
    ({"type": "curvature", "curvature": "0.01*s", "length": 100.0}, "curve.curvature"),  # κg = 0 at s = 0
    ({"type": "curvature", "curvature": "1/(s - 50)", "length": 100.0}, "curve.curvature"),  # not finite
    ({"type": "curvature", "curvature": 0.02, "length": 314.159265}, "curve.curvature"),  # closes on itself
    ({"type": "curvature", "curvature": 0.02, "length": 400.0}, "curve.curvature"),  # turns by more than 360°
    ({"type": "curvature", "curvature": 0.02, "length": -1.0}, "curve.length"),
    ({"type": "curvature", "curvature": 0.02}, "curve.length"),
    ({"type": "arc", "curvature": 0.02}, "curve.length"),
    ({"type": "segment", "length": 10.0}, "curve.type"),
    ({"type": "spline", "length": 10.0}, "curve.type"),
    ({"type": "curvature", "curvature": 0.02, "length": 10.0, "torsion": 0.0}, "curve.torsion"),
    ({"type": "sampled", "points": [[0, 0], [1, 1], [2, 0]]}, "curve.points"),  # too few points
    ({"type": "sampled", "points": [[0, 0], [1, 1], [1, 1], [2, 0], [3, 1]]}, "curve.points"),
    ({"type": "sampled", "points": [[0, 0], [1, 0.1], [2, 0], [3, -0.1], [4, 0]]}, "curve.points"),  # inflection
    ({"type": "curvature", "curvature": [0.02, 0.02, 0.02], "length": 10.0}, "curve.curvature"),
])
def test_bad_curves_name_the_field(table, field):
    with pytest.raises((SpecError, GeometryError)) as info:
        parse_curve({"curve": table})
    assert info.value.field == field, str(info.value)
    if isinstance(info.value, GeometryError) and "inflection" in str(info.value):
        assert info.value.station is not None and "s =" in str(info.value)


def test_circular_mode_needs_an_arc():
    curve = parse_curve({"curve": {"type": "curvature", "curvature": "0.02*(1 + s/300)", "length": 100.0}})
    with pytest.raises(SpecError) as info:
        buckling.critical_load("circular", curve=curve)
    assert info.value.field == "mode"


def test_cli_curve(tmp_path, capsys):
    assert main(["buckle", "--curve", str(EXAMPLES / "curve_half_ellipse.toml"), "--mode", "symmetric",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["curve"]["kind"] == "sampled" and data["load_coefficient_error"] < 1e-6
    assert main(["buckle", "--curve", str(EXAMPLES / "curve_spiral.toml")]) == 0
    text = capsys.readouterr().out
    assert "P/(D ω) =" in text and "per mm²" in text and "mean geodesic curvature" in text
    bad = tmp_path / "bad.toml"
    bad.write_text('[curve]\ntype = "curvature"\ncurvature = "0.01*(s - 50)"\nlength = 100.0\n')
    assert main(["buckle", "--curve", str(bad), "--json"]) == 2
    error = json.loads(capsys.readouterr().out)
    assert error["field"] == "curve.curvature" and "inflection" in error["message"]
    assert main(["buckle", "--curve", str(tmp_path / "missing.toml"), "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["field"] == "--curve"


def test_path_on_a_curve(capsys):
    assert main(["path", "--curve", str(EXAMPLES / "curve_spiral.toml"), "--mode", "symmetric", "--steps", "4",
                 "--max-shortening", "5", "--json", "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    steps = [p for p in data["points"] if p["kind"] == "step"]
    assert [p["shortening"] for p in steps] == pytest.approx([1.25, 2.5, 3.75, 5.0])
    assert data["curve"]["length_unit"] == "mm" and data["tolerance_met"]
    buckle = buckling.critical_load("symmetric", curve=EXAMPLES / "curve_spiral.toml")
    assert abs(data["critical_load_coefficient"] - buckle.load_coefficient) <= (
        data["critical_load_coefficient_error"] + buckle.load_coefficient_error)
    assert all(p["admissible"] for p in data["points"])  # the symmetric mode stays admissible here
