"""Load–shortening paths of the degenerate origami (symfold.mechanics.path) and the `symfold path` command.

Evidence asked for by the large-deformation issue: the δy → 0 limit of the path is the critical load
of `symfold buckle` (to 3 digits, in fact to about 1e-7), the multiplier load equals the energy slope, and
loading and unloading agree where the path is stable (the load's observed order under mesh refinement is in
tests/test_convergence_orders.py).
"""
import json

import numpy as np
import pytest

from symfold.cli import main
from symfold.mechanics import buckling
from symfold.mechanics.path import (
    MODE_BRANCHES,
    _crease_shape,
    admissibility,
    build_continuation,
    energy_check,
    extrapolate_to_zero,
    trace_path,
)
from symfold.numerics.strategy import Collocation, SolverOptions


@pytest.fixture(scope="module")
def short_paths():
    return {mode: trace_path(mode, 0.3, 12, unload=True, geometry=False) for mode in ("overlaid", "symmetric")}


@pytest.fixture(scope="module")
def buckle_loads():
    return {mode: buckling.critical_load(mode, solver=SolverOptions(tol=1e-9)).load_coefficient
            for mode in ("overlaid", "symmetric")}


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_small_shortening_limit_is_the_buckling_load(short_paths, buckle_loads, mode):
    path = short_paths[mode]
    # 3 significant digits asked; the two routes (different meshes, extrapolations) agree far better,
    # within the path's own bound on its δy → 0 limit
    assert path.critical_load_coefficient == pytest.approx(buckle_loads[mode], rel=5e-4)
    assert abs(path.critical_load_coefficient - buckle_loads[mode]) <= path.critical_load_coefficient_error + 1e-9
    assert path.critical_load_coefficient_error < 1e-6
    # the slope of the energy along the path at δy → 0 gives the same load
    assert path.energy_slope_at_zero == pytest.approx(buckle_loads[mode], abs=1e-6)


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_multiplier_load_is_the_energy_slope(short_paths, mode):
    path = short_paths[mode]
    # ΔE/Δδy is the mean load over the step up to O(Δδy² c''): Δδy = 0.025, c'' small
    assert path.energy_check["max_rel_difference"] < 1e-5
    d, e, c = path.shortening, path.energy, path.load_coefficient
    # higher order: the energy gained equals the integral of the load (cubic spline quadrature)
    from scipy.interpolate import CubicSpline

    work = CubicSpline(d, c * np.pi).antiderivative()
    assert np.max(np.abs((work(d[-1]) - work(d[0])) - (e[-1] - e[0]))) < 1e-7


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_loading_and_unloading_agree_where_stable(short_paths, mode):
    path = short_paths[mode]
    assert np.all(path.stable)
    assert all(p.stable for p in path.unloading)
    assert len(path.unloading) >= 12
    assert path.unloading[-1].shortening == pytest.approx(path.points[0].shortening, abs=1e-12)
    assert path.loading_unloading_difference < 1e-6
    assert not path.limit_points
    # the only bifurcation is the one from the flat state, at the critical load
    assert [b["kind"] for b in path.bifurcations] == ["bifurcation_from_trivial_branch"]
    assert path.bifurcations[0]["load"] == path.critical_load_coefficient
    # the load grows with the shortening beyond buckling in both modes
    assert np.all(np.diff(path.load_coefficient) > 0)


def test_extrapolation_and_energy_check_helpers():
    d = np.linspace(0.001, 0.007, 7)
    assert extrapolate_to_zero(d, 2.0 + 3.0 * d - d**2, count=7) == pytest.approx(2.0, abs=1e-12)
    check = energy_check(d, np.pi * (2.0 * d), np.full(7, 2.0))
    assert check["max_abs_difference"] == pytest.approx(0.0, abs=1e-12)


def _load_at(mode, nodes, degree, shortening):
    nlp, continuation = build_continuation(mode, collocation=Collocation(intervals=nodes, degree=degree))
    relative = shortening / nlp.length  # the NLP's shortening is in units of the crease length
    return continuation.start(relative, nlp.initial_guess(relative)).load


@pytest.mark.parametrize("mode", ["overlaid", "symmetric"])
def test_branch_of_each_mode_matches_its_definition(mode):
    # overlaid: D_R = D_L; symmetric: D_R − r = (I − 2 b⊗b)(D_L − r)  (Sec. 2.4)
    nlp, continuation = build_continuation(mode)
    point = continuation.start(0.3 / nlp.length, nlp.initial_guess(0.3 / nlp.length))
    crease = _crease_shape(nlp, point.w)
    ok, report, folded = admissibility(crease, mode, 180.0)
    assert folded is not None, report
    left = folded.left.vertices - folded.crease.position[:, None, :]
    right = folded.right.vertices - folded.crease.position[:, None, :]
    if mode == "overlaid":
        assert np.max(np.abs(left - right)) < 1e-9
    else:
        b = folded.crease.binormal
        mirrored = left - 2.0 * np.einsum("nmk,nk->nm", left, b)[:, :, None] * b[:, None, :]
        assert np.max(np.abs(mirrored - right)) < 1e-9
    assert folded.branch.signs == MODE_BRANCHES[mode]
    crossing = report["flanks_intersect"]
    assert not crossing["left_strip_crosses_itself"] and not crossing["right_strip_crosses_itself"]
    # the overlaid flanks coincide: their mutual crossing is not tested (stacked sheets in contact)
    assert isinstance(crossing["strips_cross_each_other"], str) if mode == "overlaid" else (
        crossing["strips_cross_each_other"] is False)
    # the NLP's generator field is the flank's cot β in the interior of the crease
    s = folded.left.s
    t_nlp = np.interp(s, crease["s"] - crease["s"][0], crease["generator_cot_beta"])
    interior = (s > 0.1 * s[-1]) & (s < 0.9 * s[-1])
    assert np.max(np.abs(folded.left.cot_beta[interior] - t_nlp[interior])) < 2e-2


def test_symmetric_mode_is_admissible_along_the_path():
    path = trace_path("symmetric", 0.5, 10, geometry=True)
    assert path.first_inadmissible_step is None
    assert all(p.admissible for p in path.points)
    assert all(p.admissibility["min_curvature_excess"] > 0 for p in path.points)
    # the mirror-image flanks pass neither through each other nor through themselves (exact triangle tests)
    assert not any(v for p in path.points for v in p.admissibility["flanks_intersect"].values())


def test_cli_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "path.png"
    code = main(["path", "--mode", "symmetric", "--max-shortening", "0.1", "--steps", "4", "--unload",
                 "--json", "--quiet", "--plot", str(plot)])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert plot.exists() and plot.stat().st_size > 1000
    assert data["mode"] == "symmetric"
    first = data["points"][0]
    assert {"shortening", "load_coefficient", "energy", "stable", "crease"} <= set(first)
    assert {"s", "normal_curvature", "torsion", "generator_cot_beta", "crease_xyz"} <= set(first["crease"])
    assert data["points"][-1]["shortening"] == pytest.approx(0.1)
    assert data["unloading"] and "limit_points" in data and "bifurcations" in data
    assert data["solver"]["success"] is True


@pytest.mark.parametrize("argv, field", [
    (["--max-shortening", "-1"], "--max-shortening"),
    (["--max-shortening", "2.5"], "--max-shortening"),  # beyond the chord of the semicircle
    (["--arc-angle", "400"], "--arc-angle"),
    (["--steps", "1"], "--steps"),
    (["--mode", "circular"], "--mode"),
    (["--plot", "out.svg"], "--plot"),
    (["--corrector", "secant"], "--corrector"),
])
def test_cli_bad_input(tmp_path, capsys, argv, field):
    code = main(["path", "--json", "--quiet"] + [str(tmp_path / a) if a.endswith(".svg") else a for a in argv])
    assert code == 2
    assert json.loads(capsys.readouterr().out)["field"] == field
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_steps_are_honoured_and_extra_points_are_marked(short_paths):
    path = short_paths["symmetric"]  # 12 steps to δy = 0.3
    steps = [p for p in path.points if p.kind == "step"]
    assert len(steps) == path.steps == 12
    assert [p.shortening for p in steps] == pytest.approx([0.025 * k for k in range(1, 13)], abs=1e-12)
    near = [p for p in path.points if p.kind == "near_buckling"]
    assert len(near) == 7 and all(p.shortening < 0.025 for p in near)  # for the δy → 0 limit only


def test_every_load_has_a_bound_that_holds(short_paths):
    for mode, path in short_paths.items():
        assert path.tolerance_met and path.max_load_coefficient_error <= 1e-6
        errors = [p.load_coefficient_error for p in path.points]
        assert all(e is not None and 0 < e <= 1e-6 for e in errors)
        # independent check at δy = 0.3: the load on a 4× finer mesh lies within the bound
        fine = _load_at(mode, 48, 3, 0.3)
        assert abs(fine - path.points[-1].load_coefficient) <= path.points[-1].load_coefficient_error
        # the load in the curve's units: P/(D ω) = c π κg² (κg = 1)
        assert path.points[-1].load == pytest.approx(path.points[-1].load_coefficient * np.pi, rel=1e-12)


def test_tolerance_refines_the_mesh():
    path = trace_path("symmetric", 0.6, 3, solver=SolverOptions(tol=1e-9), geometry=False)
    meshes = [m["intervals"] for m in path.mesh_study]
    assert meshes[0] == 20 and len(meshes) >= 2 and path.nodes == meshes[-1]
    assert path.tolerance_met and path.max_load_coefficient_error <= 1e-9


def test_text_output_explains_the_end_intervals_first(capsys):
    assert main(["path", "--mode", "overlaid", "--max-shortening", "0.1", "--steps", "3", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "3 steps of Δδy = 0.0333" in text and "plus 7 points near δy → 0" in text
    admissible = [line for line in text.splitlines() if "admissible" in line or "end intervals" in line]
    assert admissible and "away from the pinned ends" in admissible[0]
    assert "fails at step 0" not in text
