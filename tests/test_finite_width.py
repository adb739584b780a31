"""Finite-width flanks (derivations/finite_width.py) and the buckling load at a strip width (symfold buckle --width)."""
import json
import math
import shutil
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

from symfold.derivations import finite_width as F
from symfold.derivations import geometry as G
from symfold.errors import SpecError
from symfold.generated import finite_width as generated
from symfold.generated import mechanics as generated_mechanics
from symfold.mechanics import buckling
from symfold.numerics.strategy import Collocation, SolverOptions

t, tp, kg, W = F.generator_cot_beta, F.generator_cot_beta_derivative, F.geodesic_curvature, F.strip_width
kn, v, beta, beta_prime = F.normal_curvature, F.ruling_distance, F.beta, F.beta_prime


def test_area_element_vanishes_at_the_geometry_threshold():
    # J = sin β − v (κg + β') (left flank), zero at ũ = sin β/(ωκg + β') of derivations/geometry.py (eq:threshold)
    jacobian = F.development(1)["jacobian"]
    assert sp.simplify(jacobian - (sp.sin(beta) - v * (kg + beta_prime))) == 0
    threshold = G.derived_threshold().subs({G.orientation: 1, G.geodesic_curvature: kg, G.beta: beta,
                                            G.beta_prime: beta_prime})
    assert sp.simplify(jacobian.subs(v, threshold)) == 0
    # κ1 = κn/(sin β J): κn (1 + t²) at the crease (the Sadowsky curvature), 1/(1 − v/ũ) across
    kappa1 = F.principal_curvature()
    assert sp.simplify(kappa1 - kn / (sp.sin(beta) * jacobian)) == 0


def test_narrow_limit_and_first_order_coefficient():
    limit = F.narrow_limit()
    assert sp.simplify(limit["limit"] - limit["sadowsky_over_width"]) == 0
    assert sp.simplify(limit["sadowsky_over_width"] - F.bending_stiffness * kn**2 * (1 + t**2) ** 2) == 0
    assert sp.simplify(limit["first_order"] - (kg * (1 + 2 * t**2) - tp) / 2) == 0
    assert sp.simplify(F.first_order_coefficient() - limit["first_order"]) == 0


def test_every_flank_lies_on_the_concave_side_and_both_flanks_share_the_rulings():
    sides = F.flank_sides()
    assert len(sides["sides"]) == 4 and all(sp.simplify(value - kg) == 0 for value in sides["sides"].values())
    branches = generated_mechanics.DEGENERATE_MODE_BRANCHES
    (overlaid,) = [b[2:] for b in branches["overlaid"] if b[:2] == (1, -1)]
    (symmetric,) = [b[2:] for b in branches["symmetric"] if b[:2] == (1, -1)]
    assert sides["right_minus_left_t"][overlaid][0] == 0  # one surface: the same rulings for any torsion
    assert sides["right_minus_left_t"][symmetric][1] == 0  # mirror images: the same t at τ = 0


@pytest.mark.parametrize("point", [(0.3, 0.1, 1.0, 1 / 3), (-0.4, -0.3, 0.7, 0.2), (0.05, 0.6, 1.3, 0.05)])
def test_generated_density_is_the_quadrature_across_the_flank(point):
    # independent: ½ D κ1² J integrated over v ∈ [0, v_max] by mpmath, v_max the ruling's meeting with the offset circle
    cot, rate, curvature, width = point
    normal = 0.7
    b = mpmath.atan2(1, cot)  # β ∈ (0, π)
    b_prime = -rate / (1 + cot**2)
    radius = 1 / curvature
    v_max = radius * mpmath.sin(b) - mpmath.sqrt(radius**2 * mpmath.sin(b) ** 2 - 2 * radius * width + width**2)
    jacobian = lambda x: mpmath.sin(b) - x * (curvature + b_prime)  # noqa: E731
    exact = 2 * mpmath.quad(lambda x: 0.5 * (normal / (mpmath.sin(b) * jacobian(x))) ** 2 * jacobian(x), [0, v_max])
    value = float(generated.finite_width_energy_density()(normal, cot, rate, curvature, width, 1.0))
    assert value == pytest.approx(float(exact), rel=1e-12)
    narrow = float(generated_mechanics.crease_energy_density()(normal, cot, 1.0, width))
    first = float(F.first_order_coefficient().subs({t: cot, tp: rate, kg: curvature}))
    assert abs(value / narrow - 1 - width * first) < 2 * width**2 * (1 + abs(rate)) ** 2


def test_circular_mode_load_is_the_closed_form_times_the_logarithm():
    # κn constant, t = t' = 0: a = W κg, so ε = ε_Sadowsky (−log(1 − W κg)/(W κg)) and c(W) = c(0) × that factor
    w = sp.Rational(1, 3)
    factor = sp.simplify(F.energy_density().subs({t: 0, tp: 0, kg: 1, W: w}) /
                         (F.bending_stiffness * kn**2 * w))
    assert sp.simplify(factor - (-sp.log(1 - w) / w)) == 0
    result = buckling.critical_load("circular", width=1 / 3)
    assert result.energy == "finite_width" and result.width == pytest.approx(1 / 3)
    assert abs(result.load_coefficient - float(factor)) <= result.load_coefficient_error + 1e-9
    assert result.load_coefficient_error < 1e-5


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_small_width_slope_is_the_derived_first_order_coefficient(mode):
    # envelope theorem: dc/dW at 0 = c0 ∫ ε0 ½ (κg (1 + 2t²) − t') ds / ∫ ε0 ds on the narrow solution
    # (measured: overlaid 0.4381 derived, 0.4383 from c(1e-3); symmetric 0.5113, 0.5116)
    narrow = buckling.critical_load(mode, solver=SolverOptions(tol=1e-9))
    s, kn_, t_ = narrow.s, narrow.normal_curvature, narrow.generator_cot_beta
    rate = np.gradient(t_, s)
    weight = kn_**2 * (1 + t_**2) ** 2
    slope = narrow.load_coefficient * np.sum(weight * 0.5 * (1 + 2 * t_**2 - rate)) / np.sum(weight)
    width = 1e-3
    wide = buckling.critical_load(mode, width=width, solver=SolverOptions(tol=1e-9))
    measured = (wide.load_coefficient - narrow.load_coefficient) / width
    assert measured == pytest.approx(slope, rel=3e-3)


def test_a_width_reaching_the_centre_is_refused_naming_the_station():
    with pytest.raises(SpecError, match="width") as error:
        buckling.critical_load("overlaid", width=1.0)
    assert "station s =" in str(error.value)
    with pytest.raises(SpecError, match="width"):
        buckling.critical_load("overlaid", width=-0.1)


def test_cli_width_json_and_refusal():
    run = subprocess.run([sys.executable, "-m", "symfold.cli", "buckle", "--mode", "symmetric", "--width", "0.25",
                          "--json"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["width"] == 0.25 and data["energy"] == "finite_width" and data["load_coefficient_error"] < 1e-5
    narrow = subprocess.run([sys.executable, "-m", "symfold.cli", "buckle", "--mode", "circular", "--json"],
                            capture_output=True, text=True)
    assert json.loads(narrow.stdout)["energy"] == "sadowsky"
    refused = subprocess.run([sys.executable, "-m", "symfold.cli", "buckle", "--width", "1.5"], capture_output=True,
                             text=True)
    assert refused.returncode == 2 and "width" in refused.stderr


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) is not on PATH")
def test_overlaid_load_at_a_sixth_is_the_shells():
    # a small shell run (S8R 2 × 32, ω κg = 1/6, ν = 0): the stored 4 × 64 sweep has 0.884372, the model 0.884958
    from symfold import fem

    shell = fem.buckle(180.0, width=1 / 6, mesh=(2, 32), compare=False).lowest("overlaid").load_coefficient
    model = buckling.critical_load("overlaid", width=1 / 6).load_coefficient
    assert abs(model / shell - 1) < 2e-3


def test_path_at_a_width_starts_at_the_finite_width_load():
    from symfold.mechanics import path

    traced = path.trace_path("symmetric", 0.05, 4, width=1 / 3, collocation=Collocation(intervals=8),
                             solver=SolverOptions(estimate_error=False), geometry=False)
    assert traced.width == pytest.approx(1 / 3) and traced.to_dict()["energy"] == "finite_width"
    assert traced.critical_load_coefficient == pytest.approx(1.1967412, abs=2e-5)  # symfold buckle --width 1/3
    assert all(np.diff(traced.load_coefficient) > 0)


def test_overlaid_path_at_a_width_follows_the_inequality_problem():
    # the overlaid mode's crossing rows are continued by active sets: each point is the full (inequality) NLP's
    # IPOPT solution at its shortening, the path's δy → 0 limit is symfold buckle --width's load (0.979121 at
    # W κg = 1/3 to its crossing-guard bound 9.8e-5), and every point is a KKT point of the full problem
    from symfold.mechanics import path
    from symfold.mechanics.crease_nlp import solve_shortening

    traced = path.trace_path("overlaid", 0.2, 4, width=1 / 3, collocation=Collocation(intervals=8),
                             solver=SolverOptions(estimate_error=False), geometry=False)
    assert traced.to_dict()["energy"] == "finite_width" and traced.active_set["inequality_rows"] > 0
    assert traced.active_set["least_active_multiplier"] >= 0 and traced.active_set["least_inactive_slack"] >= 0
    assert [len(s["rows"]) for s in traced.active_set["active_sets"]] == [2]  # the first and last station
    nlp, _ = path.build_continuation("overlaid", collocation=Collocation(intervals=8), width=1 / 3)
    scale = 1 / (math.pi * nlp.curve.turning_angle**2)
    for point in traced.points[-3:]:
        direct = solve_shortening(nlp, point.shortening / nlp.length, estimate_error=False)
        assert point.load_coefficient == pytest.approx(scale * direct.multiplier, abs=1e-9)
    assert traced.critical_load_coefficient == pytest.approx(0.979121, abs=2e-4)
    assert all(np.diff(traced.load_coefficient) > 0)


def test_path_cli_at_a_width_both_modes_and_the_fold_checks_strip():
    run = subprocess.run([sys.executable, "-m", "symfold.cli", "path", "--mode", "overlaid", "--width", "0.25",
                          "--max-shortening", "0.1", "--steps", "2", "--nodes", "8", "--quiet", "--json"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["width"] == 0.25 and data["energy"] == "finite_width" and data["active_set"]["switches"] == []
    assert data["active_set"]["max_crossing_guard"] > 0 and data["tolerance"] == 1e-6
    last = data["points"][-1]
    assert last["admissible"] and last["admissibility"]["finite_width"]["max_crossing_ratio"] < 1
    refused = subprocess.run([sys.executable, "-m", "symfold.cli", "path", "--mode", "overlaid", "--width", "0.25",
                              "--panel-width", "0.3", "--steps", "2", "--quiet"], capture_output=True, text=True)
    assert refused.returncode == 2 and "--panel-width" in refused.stderr and "0.25" in refused.stderr


@pytest.mark.slow
def test_overlaid_path_at_a_third_rises_as_the_shells():
    # the shell's nonlinear path (docs/fem.md, S8R 2 x 32, ξ → 0, ν = 0, ω κg = 1/3): c = 0.99528 at δy κg = 0.1,
    # 0.02204 above its linear load 0.97325; the narrow model's path has 0.82363 there and rises by 0.01767
    from symfold.mechanics import path

    traced = path.trace_path("overlaid", 0.1, 2, width=1 / 3, collocation=Collocation(intervals=20), geometry=False)
    last = traced.points[-1]
    assert last.load_coefficient_error < 2e-4  # the crossing guard's part (1.0e-4) and the mesh's
    assert abs(last.load_coefficient / 0.99528 - 1) < 1e-2
    rise = last.load_coefficient - traced.critical_load_coefficient
    assert rise / 0.02204 == pytest.approx(1.0, abs=0.02)
