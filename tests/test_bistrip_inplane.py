"""The bistrip with a finite in-plane stiffness (symfold.bistrip.inplane) and its limit, the rigid model."""
import json

import numpy as np
import pytest

from symfold.bistrip.inplane import convergence_to_rigid, solve_in_plane
from symfold.bistrip.presets import solve_mode
from symfold.cli import main
from symfold.errors import SpecError
from symfold.numerics.strategy import Collocation, SolverOptions

MESH_24 = Collocation(intervals=24, grading=0.5)


@pytest.fixture(scope="module")
def mode1():
    return solve_mode(1, solver=SolverOptions(estimate_error=False))


def test_the_finite_model_converges_to_the_rigid_one_at_first_order(mode1):
    """Mode 1 (κg = (0.3, −0.27), torsion ≠ 0): max |Δκ|, |Δτ|, |Δmi2| fall as 1/EI_g, EI_g/EI = 1e2 ... 1e5
    (observed rates 1.04, 1.005, 1.0005 for κ; the differences are 9.6e-3 ... 8.6e-6, far above the
    collocation error of either model, 1e-8)."""
    rows = convergence_to_rigid(mode1, ratios=(1e2, 1e3, 1e4, 1e5))
    assert [row["ratio"] for row in rows] == [1e2, 1e3, 1e4, 1e5]
    for key in ("curvature", "torsion", "in_plane_moments"):
        values = [row[key] for row in rows]
        assert all(a > b for a, b in zip(values, values[1:])), (key, values)
        assert abs(rows[-1][f"rate_{key}"] - 1.0) < 0.01, (key, rows[-1])
        assert abs(rows[-2][f"rate_{key}"] - 1.0) < 0.02, (key, rows[-2])
    assert 5e-6 < rows[-1]["curvature"] < 2e-5


def test_the_finite_solution_balances_and_keeps_the_end_conditions(mode1):
    finite = solve_in_plane(mode1, 100.0)
    M = finite.global_moment
    assert abs(M[0, 0]) < 1e-9 and abs(M[0, 1]) < 1e-9  # M1 = M2 = 0 at s = 0
    assert np.allclose(finite.internal_force[0], mode1.applied_force, atol=1e-10)
    assert abs(finite.curvature[0] - finite.curvature[-1]) < 1e-9
    assert abs(finite.torsion[0] - finite.torsion[-1]) < 1e-9  # torsion ends "same"
    # N is constant in the fixed frame: |N| is constant along the crease
    assert np.ptp(np.linalg.norm(finite.internal_force, axis=1)) < 1e-9
    # the geodesic curvature is a field now: it leaves κg, by about |m_i2| / EI_g
    deviation = np.max(np.abs(finite.geodesic_curvatures - np.array(mode1.parameters.geodesic_curvatures)))
    assert 1e-4 < deviation < 2 * np.max(np.abs(mode1.m12)) / 100.0 + 2 * np.max(np.abs(mode1.m22)) / 100.0


def test_bad_in_plane_stiffness_is_refused(mode1, capsys):
    with pytest.raises(SpecError, match="in_plane_stiffness"):
        solve_in_plane(mode1, -1.0)
    assert main(["bistrip", "--mode", "1", "--in-plane-stiffness", "0", "--json"]) == 2
    assert "in-plane-stiffness" in capsys.readouterr().err
    assert main(["bistrip", "--ends", "pinned", "--load", "0.1", "--in-plane-stiffness", "10"]) == 2


def test_cli_reports_the_finite_model(capsys):
    assert main(["bistrip", "--mode", "2", "--in-plane-stiffness", "1000", "--json"]) == 0
    finite = json.loads(capsys.readouterr().out)["report"]["in_plane"]
    assert finite["in_plane_stiffness"] == 1000.0
    assert 1e-4 < finite["difference_to_rigid"]["curvature"] < 1e-3  # 7.5e-4 (mode 2's row of docs/bistrip.md)
    assert len(finite["in_plane_moments"]) == len(finite["s"])


@pytest.mark.slow
def test_the_finite_model_passes_the_flat_state_where_the_rigid_one_stops():
    """Load 4 of the seeded random set (docs/bistrip.md, "Any load"; 12 graded intervals): the rigid path from
    zero load stops where κ reaches |κg| at s = 0 (λ = 0.31). From its last point the finite model
    (EI_g = 1e3 EI, pseudo-arclength in the load) goes on: the strips' normal curvature κ sin αi at s = 0
    changes sign (λ ≈ 0.35: they pass through the flat state and bend the other way) with bounded in-plane
    moments, and the load then has a limit point (λ ≈ 0.41), after which the branch turns back."""
    from symfold.bistrip.inplane import continue_load
    from symfold.bistrip.problem import BistripProblem
    from symfold.bistrip.reach import Unreachable, reach

    rng = np.random.default_rng(11)
    loads = np.column_stack([rng.uniform(-0.25, 0.25, 40), rng.uniform(-0.075, 0.075, 40),
                             rng.uniform(-0.075, 0.075, 40)])
    problem = BistripProblem.build(tuple(loads[4]), "same")
    with pytest.raises(Unreachable) as stopped:
        reach(problem, nodes=12, grading=0.5, state="appendix")  # the rigid model in Appendix B's state
    leg = stopped.value.legs[0]
    assert leg.walk.stop_reason == "curvature_bound" and 0.2 < leg.walk.points[-1].parameter < 0.4
    rigid = leg.curve.result(leg.walk.points[-2])
    assert np.all(np.sin(rigid.alpha) > 0)
    start = leg.walk.points[-2].parameter
    final, rows, reason = continue_load(solve_in_plane(rigid, 1e3), rigid, loads[4], max_steps=60)
    load = np.array([start + r["fraction"] * (1 - start) for r in rows])
    normal = np.array([min(r["min_normal_curvature"]) for r in rows])
    assert normal[0] > 0 and normal.min() < -0.05  # through the flat state
    crossing = load[np.argmax(normal < 0)]
    assert 0.33 < crossing < 0.38 and 0.40 < load.max() < 0.43  # then a limit point of the load
    assert reason == "turned_back" and final is None
    assert max(r["max_in_plane_moment"] for r in rows) < 0.2  # no blow-up at the crossing


def test_the_finite_model_starts_from_a_rigid_solution_through_a_flat_crossing():
    """Load 2 of the random set (N0 = (0.051, -0.023, 0.066), same torsion ends) crosses the flat state with
    M1 != 0, where the rigid multipliers blow up. The finite model starts from its fold angles with the sign of
    κni (α2 on the sheet of α1 − θ) at a soft EI_g = 10 EI and solves there; EI_g = 300 EI is reached by raising
    EI_g from it (on 24 intervals Newton from the rigid state at 300 EI does not converge), and every
    in-plane moment is finite. That raised branch has no rigid limit (docs/bistrip.md, "Finite in-plane
    stiffness"; the next tests)."""
    from symfold import bistrip

    rigid = bistrip.solve_bistrip((0.051, -0.023, 0.066), "same", collocation=MESH_24, build_strips=False)
    assert rigid.report["multipliers_blow_up"]
    soft = solve_in_plane(rigid, 10.0)
    assert np.all(np.isfinite(soft.in_plane_moments)) and np.max(np.abs(soft.in_plane_moments)) < 1.0
    stiffer = solve_in_plane(rigid, 300.0)
    assert "raised from 10" in stiffer.solver.extra["method"]
    assert np.all(np.isfinite(stiffer.in_plane_moments))
    # the fold angle α1 − α2 of the finite model stays on the rigid solution's sheet (within the crease's range)
    fold = stiffer.alpha[:, 0] - stiffer.alpha[:, 1]
    assert np.all((fold > -2 * np.pi) & (fold < 0))


def test_the_mesh_study_of_a_load_without_a_crossing_falls_like_one_over_the_in_plane_stiffness():
    """Load 5 of the random set (N0 = (0.214, 0.030, -0.028), opposite torsion ends; no flat crossing): on 12
    and 24 intervals (the second solved from the first) the finite model's difference to the rigid solution
    falls by a factor 10 per decade of EI_g (measured rate 0.98), and the mesh's own change (9e-4 at 1e3)
    is a tenth of the difference (1.0e-2; 2.4e-5 from 24 to 48): the rate is the model's, not the mesh's."""
    from symfold import bistrip
    from symfold.bistrip.inplane import mesh_study

    rigid = bistrip.solve_bistrip((0.21410551148018475, 0.02960416331044466, -0.02785205569442207), "opposite",
                                  collocation=MESH_24, build_strips=False)
    assert not rigid.report.get("multipliers_blow_up")
    rows = mesh_study(rigid, ratios=(1e2, 1e3), meshes=(12, 24))
    assert [row["meshes"] for row in rows] == [[12, 24], [12, 24]]
    for row in rows:
        assert row["mesh_changes"][-1] < 0.1 * row["curvature"], row
    assert rows[1]["curvature"] < 0.2 * rows[0]["curvature"]
    assert abs(rows[1]["rate_curvature"] - 1.0) < 0.1, rows[1]
    assert abs(rows[1]["rate_curvature_inside"] - 1.0) < 0.1, rows[1]


@pytest.mark.slow
def test_through_a_flat_crossing_the_branch_from_the_rigid_state_approaches_it_away_from_the_crossing():
    """Load 2 (flat crossings at s/L = 0.055 and 0.945 with M1 != 0, where the rigid multipliers blow up): on
    96 intervals Newton from the rigid state converges at EI_g = 100 and 1e4 EI; away from the crossings
    (s/L in [0.1, 0.9]) the difference falls at first order (measured 0.97 for κ, 1.05 for τ), the in-plane
    moments stay finite (max 0.27 and 0.77). The soft start's branch (10 EI, raised) moves away instead:
    its κ at the ends grows with EI_g (0.43 at 10, 1.07 at 100 EI)."""
    from symfold import bistrip
    from symfold.bistrip.inplane import mesh_study

    load_2 = (0.05074917881167873, -0.02313781893665407, 0.06615089919771523)  # the seeded draw, unrounded
    rigid = bistrip.solve_bistrip(load_2, "same", collocation=MESH_24, build_strips=False)
    assert rigid.report["multipliers_blow_up"]
    rows = mesh_study(rigid, ratios=(1e2, 1e4), meshes=(96,))
    assert all(row["failed"] is None for row in rows), rows
    assert "lowered from" in rows[0]["route"] and "lowered from" in rows[1]["route"]
    for key in ("curvature_inside", "torsion_inside"):
        assert 0.8 < rows[1][f"rate_{key}"] < 1.2, (key, rows)
    assert rows[1]["max_in_plane_moment"] < 2.0
    soft = mesh_study(rigid, ratios=(1e1, 1e2), meshes=(24,), soft_start=True)
    assert soft[1]["end_curvature"] > 2.0 * soft[0]["end_curvature"] > 0.8, soft
