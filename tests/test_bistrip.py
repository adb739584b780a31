"""Bistrip solver: end conditions, mesh convergence, agreement with solve_bvp, modes of Fig. 6, bad input."""
import json
import os

import numpy as np
import pytest

from symfold import bistrip
from symfold.bistrip import model, presets, strips, transcription
from symfold.bistrip.problem import BistripProblem
from symfold.cli import main
from symfold.cli.commands import bistrip as bistrip_command
from symfold.cli.commands import buckle as buckle_command
from symfold.errors import GeometryError, SolverError, SpecError
from symfold.geometry import intersection
from symfold.numerics.strategy import Collocation, SolverOptions

SMALL = bistrip.MODES[2]


@pytest.fixture(scope="module")
def mode_results():
    out = {}
    for number, preset in bistrip.MODES.items():
        out[number] = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                            initial_guess=preset.guess,
                                            collocation=Collocation(intervals=preset.nodes, degree=preset.degree,
                                                                    grading=preset.grading))
    return out


# ---- the intersection test itself ---------------------------------------------------------
def _grid(origin, a, b, n=6, m=4):
    u = np.linspace(0, 1, n)[:, None, None]
    v = np.linspace(0, 1, m)[None, :, None]
    return np.asarray(origin) + u * np.asarray(a) + v * np.asarray(b)


def test_intersection_of_crossing_strips():
    left = _grid([0, 0, 0], [4, 0, 0], [0, 1, 0])  # strip in z = 0
    right = _grid([2, 0.5, -1], [0, 0.1, 0], [0, 0, 2])  # a strip piercing it
    assert strips.flanks_intersect(left, right)


def _spiral_strip(reach):
    """A spiral crease turning 2.4 pi: its first part carries a vertical wall, its last part a
    horizontal strip reaching inwards by ``reach``. Returns (vertices, crease arclength)."""
    s = np.linspace(0, 1, 61)
    angle, radius = 2.4 * np.pi * s, 1 + 0.3 * s
    crease = np.stack([radius * np.cos(angle), radius * np.sin(angle), np.zeros_like(s)], axis=1)
    inward = -crease / radius[:, None]
    width = np.linspace(0, 1, 5)[None, :, None]
    direction = np.where(s[:, None] < 0.5, np.array([0.0, 0.0, 0.5]), reach * inward)
    out = crease[:, None, :] + width * direction[:, None, :]
    out[s >= 0.5, :, 2] += 0.25
    arclength = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(crease, axis=0), axis=1))])
    return out, arclength


def test_self_intersection_of_a_strip_that_passes_through_itself():
    """The spiral's inner strip reaching through the wall (crossing), or stopping short (no crossing)."""
    assert strips.flanks_intersect(_spiral_strip(0.5)[0])  # reaches radius < 1.05: through the wall
    assert not strips.flanks_intersect(_spiral_strip(0.1)[0])  # stops at radius > 1.15: no crossing


def test_sweep_and_prune_finds_exactly_the_overlapping_boxes():
    """intersection.overlapping_boxes against all pairs, for boxes of very different sizes and a flat axis,
    in chunks smaller than the answer."""
    rng = np.random.default_rng(3)
    lo_a, lo_b = rng.uniform(0, 10, (300, 3)), rng.uniform(0, 10, (250, 3))
    lo_a[:, 2] = lo_b[:, 2] = 1.0  # every box at one height: that axis separates nothing
    hi_a = lo_a + rng.uniform(0, 1.5, (300, 3)) * np.array([1, 1, 0])
    hi_b = lo_b + rng.exponential(0.4, (250, 3)) * np.array([1, 1, 0])
    brute = {(int(i), int(j)) for i, j in np.argwhere(np.all((lo_a[:, None] <= hi_b[None]) &
                                                              (lo_b[None] <= hi_a[:, None]), axis=2))}
    for chunk in (1, 97, 1 << 21):
        found = [(int(i), int(j)) for a, b in intersection.overlapping_boxes(lo_a, hi_a, lo_b, hi_b, chunk=chunk)
                 for i, j in zip(a, b)]
        assert len(found) == len(set(found)) and set(found) == brute and len(brute) > 300


def test_no_intersection_for_a_plain_fold_or_separated_strips():
    crease_row = [4, 0, 0]
    left = _grid([0, 0, 0], crease_row, [0, 1, 0])
    right = _grid([0, 0, 0], crease_row, [0, 0.3, 1])  # shares the crease row j = 0, folded by ~73 degrees
    assert not strips.flanks_intersect(left, right)
    far = _grid([0, 0, 5], crease_row, [0, 1, 0])
    assert not strips.flanks_intersect(left, far)


def test_projected_inflections_counts_an_s_but_not_a_c_or_end_wiggles():
    s = np.linspace(0, 1, 401)

    def curve(tangent_angle):
        xy = np.cumsum(np.stack([np.cos(tangent_angle), np.sin(tangent_angle)], 1), 0) / s.size
        return np.column_stack([xy, 0.01 * s])

    assert strips.projected_inflections(curve(np.where(s < 0.5, 2 * np.pi * s, 2 * np.pi * (1 - s)))) == 1
    assert strips.projected_inflections(curve(np.pi * s)) == 0
    # a C whose first 2 % turn back by 0.02 rad: not an inflection of the shape
    assert strips.projected_inflections(curve(np.pi * s - 0.03 * np.exp(-((s / 0.02) ** 2)))) == 0


# ---- end conditions and the equations ------------------------------------------------------
def test_end_conditions_hold(mode_results):
    for number, result in mode_results.items():
        preset = bistrip.MODES[number]
        X = np.vstack([result.curvature, result.curvature_derivative, result.torsion, result.m12, result.m22,
                       result.internal_force.T])
        residual = model.boundary_residual(X[:, 0], X[:, -1], preset.applied_force,
                                             bistrip.TORSION_ENDS[preset.torsion_ends], preset.parameters)
        assert np.max(np.abs(residual)) < 1e-8, number
        assert result.report["global_moment_start"][:2] == pytest.approx([0, 0], abs=1e-8)
        assert result.curvature.min() > max(abs(g) for g in preset.parameters.geodesic_curvatures)
        # the crease rebuilt by Frenet-Serret has unit speed: consecutive points closer than the arclength step
        steps = np.linalg.norm(np.diff(result.crease_xyz, axis=0), axis=1)
        assert np.all(steps <= np.diff(result.s) + 1e-9)


def test_force_is_constant_in_space(mode_results):
    """N' = 0 (eq:N&Mvector): N resolved back in space is the same vector along the crease."""
    from symfold.geometry.frenet import integrate_frenet

    result = mode_results[3]
    curve = integrate_frenet(result.s, result.curvature, result.torsion)
    frame = np.stack([curve.normal, curve.binormal, curve.tangent], axis=1)
    spatial = np.einsum("ij,ijk->ik", result.internal_force, frame)
    assert np.max(np.abs(spatial - spatial[0])) < 1e-4


def test_every_preset_is_solved_by_ipopt_from_its_guess(mode_results):
    """The default path is IPOPT on the constrained NLP from the preset's guess, with no fallback, for all six
    modes of Fig. 6; on the 40-interval meshes of modes 5 and 6 IPOPT solves a quarter of the intervals and Newton
    the preset's mesh from that solution (the coarse start)."""
    for number, result in mode_results.items():
        preset = bistrip.MODES[number]
        assert "IPOPT" in result.solver.extra["method"], number
        methods = [a["method"] for a in result.solver.extra["attempts"]]
        expected = ["ipopt"] if preset.nodes < 32 else [f"ipopt on {preset.nodes // 4} intervals", "newton"]
        assert methods == expected, number
        assert result.solver.status == "Solve_Succeeded", number
        assert result.solver.extra["constraint_violation"] <= 1e-9, number


def test_the_coarse_start_solves_the_mesh_tighter_than_ipopt_and_within_the_bar():
    """Mode 5 on its 40 intervals: the coarse start's solution (IPOPT on 10 intervals, Newton on 40) leaves a
    collocation residual below 1e-12 where IPOPT from the guess on 40 stops at about 2e-11, and the two differ in
    κ by less than the field-error bound of either (they differ by about 1.2e-8: the system's conditioning)."""
    preset = bistrip.MODES[5]
    common = dict(collocation=Collocation(intervals=preset.nodes, degree=preset.degree, grading=preset.grading),
                  initial_guess=preset.guess, build_strips=False)
    coarse = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters, **common)
    options = transcription.solve_options(preset.nodes, preset.degree, "legendre", "ipopt", "zero", 1e-10, 300,
                                          0.0, preset.grading)
    direct = transcription.solve_problem(coarse.problem, initial_guess=preset.guess, build_strips=False,
                                         coarse_start=False, **options)
    assert [a["method"] for a in direct.solver.extra["attempts"]] == ["ipopt"]
    assert coarse.solver.extra["constraint_violation"] < 1e-12 < direct.solver.extra["constraint_violation"]
    difference = bistrip.compare(coarse, direct)
    assert difference["max_curvature_difference"] < coarse.field_error
    assert difference["max_torsion_difference"] < coarse.field_error


@pytest.mark.parametrize("number", [1, 4, 6])
def test_newton_and_ipopt_find_the_same_solution(mode_results, number):
    """The two solvers of the same collocation equations agree (IPOPT is the default path); mode 4
    is the far-guess case that needs IPOPT without second-order corrections."""
    preset = bistrip.MODES[number]
    common = dict(collocation=Collocation(intervals=preset.nodes, degree=preset.degree, grading=preset.grading),
                  initial_guess=preset.guess, build_strips=False)
    newton = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   solver=SolverOptions(method="newton", estimate_error=False),
                                   **common)
    ipopt = mode_results[number]
    assert "Newton" in newton.solver.extra["method"]
    difference = bistrip.compare(newton, ipopt)
    assert difference["max_curvature_difference"] < 1e-8
    assert difference["max_torsion_difference"] < 1e-8
    assert newton.solver.extra["constraint_violation"] <= 1e-10


def test_zero_and_exact_hessian_reach_the_same_solution():
    """The square zero-objective NLP's primal step from a given iterate does not depend on the Hessian
    block; the duals, and through them IPOPT's barrier updates, do. With the structurally empty Hessian
    and with CasADi's exact one IPOPT reaches the same solution in about as many iterations (modes 3
    and 6 from their guesses on their meshes, without the coarse start: 10 / 10 and 9 / 10)."""
    for number in (3, 6):
        preset = bistrip.MODES[number]
        problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
        zero, exact = (transcription.solve_problem(
            problem, initial_guess=preset.guess, build_strips=False, coarse_start=False,
            **transcription.solve_options(preset.nodes, preset.degree, "legendre", "ipopt", h, 1e-10, 300, 0.0,
                                          preset.grading)) for h in ("zero", "exact"))
        assert "zero Hessian" in zero.solver.extra["method"] and "exact Hessian" in exact.solver.extra["method"]
        assert abs(zero.solver.iterations - exact.solver.iterations) <= 2, number
        difference = bistrip.compare(zero, exact)
        assert difference["max_curvature_difference"] < 1e-9, number
        assert difference["max_torsion_difference"] < 1e-9, number


def test_auto_falls_back_to_newton_after_an_ipopt_failure():
    """From a guess with negative mean torsion (one of the benchmark's pool), IPOPT does not converge
    on mode 4's problem within 20 iterations and damped Newton does (9 iterations): "auto" returns
    Newton's."""
    preset = bistrip.MODES[4]
    k = bistrip.uniform_state_curvature(bistrip.MODES[3].parameters)
    guess = bistrip.InitialGuess(torsion=-0.5 * k)
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   collocation=Collocation(intervals=preset.nodes, grading=preset.grading),
                                   solver=SolverOptions(method="auto", max_iterations=20, estimate_error=False),
                                   initial_guess=guess, build_strips=False)
    attempts = result.solver.extra["attempts"]
    assert [a["method"] for a in attempts] == ["ipopt", "newton"]
    assert attempts[0]["status"] == "Maximum_Iterations_Exceeded"
    assert "Newton" in result.solver.extra["method"]


def test_newton_failure_carries_status_and_bad_method_is_named():
    with pytest.raises(SolverError) as info:
        bistrip.solve_bistrip(bistrip.MODES[4].applied_force, "same", SMALL.parameters,
                              solver=SolverOptions(max_iterations=1, method="newton"),
                              initial_guess=bistrip.InitialGuess(torsion=0.2), continuation="never")
    assert info.value.status == "Maximum_Iterations_Exceeded"
    with pytest.raises(SpecError, match="method"):
        bistrip.solve_bistrip(SMALL.applied_force, "same", SMALL.parameters, solver=SolverOptions(method="bisection"))
    with pytest.raises(SpecError, match="hessian"):
        bistrip.solve_bistrip(SMALL.applied_force, "same", SMALL.parameters, solver=SolverOptions(hessian="bfgs"))
    with pytest.raises(SpecError, match="grading"):
        bistrip.solve_bistrip(SMALL.applied_force, "same", SMALL.parameters, collocation=Collocation(grading=1.0))


def test_agrees_with_solve_bvp_modes_1_and_2(mode_results):
    for number in (1, 2):
        preset = bistrip.MODES[number]
        reference = bistrip.solve_bistrip_scipy(preset.applied_force, preset.torsion_ends, preset.parameters,
                                                initial_guess=preset.guess, intervals=preset.nodes,
                                                stations=mode_results[number].s,
                                                tol=1e-9)
        difference = bistrip.compare(mode_results[number], reference)
        assert difference["max_curvature_difference"] < 1e-6, number
        assert difference["max_torsion_difference"] < 1e-6, number


def test_unequal_stiffnesses_solve_and_agree_with_solve_bvp():
    import dataclasses

    parameters = dataclasses.replace(SMALL.parameters, bending_stiffness=(1.0, 1.5), torsional_stiffness=(1.0, 0.7))
    result = bistrip.solve_bistrip(SMALL.applied_force, SMALL.torsion_ends, parameters, build_strips=False,
                                   solver=SolverOptions(estimate_error=False))
    reference = bistrip.solve_bistrip_scipy(SMALL.applied_force, SMALL.torsion_ends, parameters, stations=result.s,
                                            tol=1e-9)
    difference = bistrip.compare(result, reference)
    assert difference["max_curvature_difference"] < 1e-6
    assert difference["max_torsion_difference"] < 1e-6


# ---- the modes of Fig. 6 -------------------------------------------------------------------
@pytest.mark.parametrize("number", sorted(bistrip.MODES))
def test_mode_shows_the_papers_feature(mode_results, number):
    features = bistrip.mode_features(mode_results[number])
    if number in presets.NOT_REPRODUCED:
        pytest.xfail(presets.NOT_REPRODUCED[number])
    assert bistrip.feature_check(number, features), features


def test_result_json_has_the_promised_fields(mode_results):
    payload = json.loads(mode_results[2].to_json())
    for key in ("s", "curvature", "curvature_derivative", "torsion", "m12", "m22", "crease_xyz",
                "surfaces_intersect", "parameters", "solver"):
        assert key in payload
    assert payload["solver"]["status"] in model.SUCCESS
    assert len(payload["crease_xyz"]) == len(payload["s"])
    assert isinstance(payload["surfaces_intersect"], bool)


# ---- bad input and failure -----------------------------------------------------------------
def test_equal_geodesic_curvatures_are_singular():
    with pytest.raises(SpecError, match="alpha1 = alpha2"):
        bistrip.BistripParameters(geodesic_curvatures=(0.3, 0.3))


def test_initial_curvature_below_geodesic_curvature_names_the_station():
    guess = bistrip.InitialGuess(curvature=0.35, curvature_amplitude=0.1)
    with pytest.raises(GeometryError, match=r"initial_guess.curvature at s = .*above the largest"):
        bistrip.solve_bistrip(SMALL.applied_force, "same", SMALL.parameters, initial_guess=guess)


def test_admissibility_check_names_the_station():
    parameters = SMALL.parameters
    X = np.zeros((8, 3))
    X[0] = [0.5, 0.2, 0.5]
    with pytest.raises(GeometryError, match=r"at s = 1: .*above the crease curvature"):
        transcription.check_admissible(np.array([0.0, 1.0, 2.0]), X, parameters)


def test_ipopt_failure_carries_status():
    with pytest.raises(SolverError) as info:
        bistrip.solve_bistrip(bistrip.MODES[4].applied_force, "same", SMALL.parameters,
                              solver=SolverOptions(max_iterations=1, method="ipopt"),
                              initial_guess=bistrip.InitialGuess(torsion=0.2), continuation="never")
    assert info.value.status == "Maximum_Iterations_Exceeded"


def test_bad_force_and_end_condition():
    with pytest.raises(SpecError, match="force"):
        bistrip.solve_bistrip((0.1, 0.0), "same", SMALL.parameters)
    with pytest.raises(SpecError, match="torsion_ends"):
        bistrip.solve_bistrip((0.1, 0.0, 0.0), "both", SMALL.parameters)


# ---- command line --------------------------------------------------------------------------
def test_cli_mode_json(capsys):
    assert main(["bistrip", "--mode", "2", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["solver"]["status"] in model.SUCCESS
    assert payload["torsion_ends"] == SMALL.torsion_ends


@pytest.mark.parametrize("preset", [None, "3"])
def test_the_bistrip_command_loads_blas_on_one_thread(monkeypatch, preset):
    """OPENBLAS_NUM_THREADS=1 while ``symfold bistrip`` runs (a value the user set is kept), the environment as it
    was afterwards; other commands keep OpenBLAS's own default."""
    seen = []

    def record(args):
        seen.append(os.environ.get("OPENBLAS_NUM_THREADS"))
        return 0

    if preset is None:
        monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    else:
        monkeypatch.setenv("OPENBLAS_NUM_THREADS", preset)
    monkeypatch.setattr(bistrip_command, "run", record)
    monkeypatch.setattr(buckle_command, "run", record)
    assert main(["bistrip", "--mode", "1", "--json"]) == 0
    assert main(["buckle", "--json"]) == 0
    assert seen == ["1" if preset is None else preset, preset]
    assert os.environ.get("OPENBLAS_NUM_THREADS") == preset


def test_cli_errors_are_clear(capsys):
    assert main(["bistrip", "--force", "0.1,0", "--json"]) == 2
    assert "force" in json.loads(capsys.readouterr().out)["message"]
    assert main(["bistrip", "--force", "0.1,0,0", "--geodesic-curvatures", "0.3,0.3"]) == 2
    assert "alpha1 = alpha2" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("number", [3, 4])
def test_s_shapes_are_mesh_converged(number):
    """Modes 3 and 4 keep exactly one projected inflection, and the same crease, on a mesh twice as fine."""
    preset = bistrip.MODES[number]
    results = [bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                     collocation=Collocation(intervals=n, degree=preset.degree, grading=preset.grading),
                                     initial_guess=preset.guess)
               for n in (preset.nodes, 2 * preset.nodes)]
    assert [bistrip.mode_features(r)["projected_inflections"] for r in results] == [1, 1]
    coarse, fine = results
    # the coarse mesh points are every other fine mesh point: compare there, no interpolation
    assert np.allclose(fine.s[::2], coarse.s)
    difference = max(np.max(np.abs(getattr(coarse, name) - getattr(fine, name)[::2])) for name in ("curvature",
                                                                                                   "torsion"))
    assert difference < 1e-7  # measured ~1e-9 (degree 5); the order-8 study bounds the coarse error
    assert fine.torsion.min() < 0 < fine.torsion.max()


def test_dense_output_is_the_collocation_polynomial(mode_results):
    """states_at evaluates the solver's own interpolant: it reproduces the mesh-point values and,
    between them, converges to a finer mesh's solution (interior error O(h^6) at degree 5 versus
    O(h^10) at the mesh points, docs/bistrip.md); it is not serialised."""
    preset = bistrip.MODES[2]
    coarse = mode_results[2]
    X = coarse.states_at(coarse.s)
    assert np.max(np.abs(X[0] - coarse.curvature)) < 1e-12 and np.max(np.abs(X[2] - coarse.torsion)) < 1e-12
    fine = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                 collocation=Collocation(intervals=4 * preset.nodes, degree=preset.degree,
                                                         grading=preset.grading),
                                 solver=SolverOptions(estimate_error=False), initial_guess=coarse,
                                 build_strips=False)
    middle = 0.5 * (coarse.s[1:] + coarse.s[:-1])
    interior = np.max(np.abs(coarse.states_at(middle)[0] - fine.states_at(middle)[0]))
    at_nodes = np.max(np.abs(coarse.curvature - fine.states_at(coarse.s)[0]))
    assert interior < 1e-6  # measured 4e-8 on 12 intervals
    assert at_nodes < interior  # the mesh points are superconvergent
    assert "interpolant" not in json.loads(coarse.to_json())


def _strips_at(result, stations):
    """The strips of ``result`` rebuilt on ``stations`` uniform stations: (verdicts, (left, right))."""
    from symfold.geometry.frenet import integrate_frenet

    s = np.linspace(0.0, result.parameters.length, stations)
    X = result.states_at(s)
    alpha = transcription.check_admissible(s, X, result.parameters)
    _, built, report = strips.build_and_test_strips(integrate_frenet(s, X[0], X[2]), X, alpha, result.parameters)
    return report["intersection"], built


@pytest.mark.slow
def test_intersection_verdict_does_not_depend_on_strip_sampling(mode_results):
    """docs/bistrip.md's sampling study. Modes 3 and 4: no crossing on 97 or 385 strip stations; on 97
    the plain self-test (no edge-of-regression exclusion) reports one, the polygonal artefact where a
    strip is cut at its crossing threshold. Mode 5: both strips cross themselves on 97 and 385,
    between parts of the crease about 15 apart in arclength (the loop's two ends)."""
    for number in (3, 4):
        for stations in (97, 385):
            verdict, _ = _strips_at(mode_results[number], stations)
            assert not any(verdict.values()), (number, stations, verdict)
        _, (left, right) = _strips_at(mode_results[number], 97)
        assert strips.flanks_intersect(left) or strips.flanks_intersect(right)
        assert not mode_results[number].surfaces_intersect
    for stations in (97, 385):
        verdict, _ = _strips_at(mode_results[5], stations)
        assert verdict["left_strip_crosses_itself"] and verdict["right_strip_crosses_itself"]


def test_edge_of_regression_exclusion_keeps_distant_crossings():
    """The exclusion skips only outer-row contacts within the window: the spiral strip that reaches
    through its own wall (parts half the crease apart) still crosses when every station is cut."""
    strip, arclength = _spiral_strip(0.5)
    everywhere = np.ones(arclength.size, dtype=bool)
    assert strips.flanks_intersect(strip, regression_edge=(arclength, everywhere, 0.5))


#: the seeded random set's load 0 (bench_bistrip_path.random_loads(40)[0])
RANDOM_LOAD_0 = (-0.1857148986154002, -0.0700387968933857, -0.036278872221811746)


def test_a_discrete_solution_whose_fold_angle_steps_over_the_fold_closing_is_refused():
    """On 8 intervals IPOPT meets the collocation equations of random load 0 (143 iterations) with the fold angle
    stepping over θ = −2π between stations, where κ is infinite: refused as the fold closing, not returned."""
    with pytest.raises(SolverError) as caught:
        bistrip.solve_bistrip(RANDOM_LOAD_0, "same", collocation=Collocation(intervals=8, grading=0.5),
                              solver=SolverOptions(estimate_error=False), continuation="never", build_strips=False)
    assert caught.value.status == "fold_closing"
    assert "the fold closes" in str(caught.value)
    assert [a["status"] for a in caught.value.attempts] == ["Solve_Succeeded", "fold_closing"]


def test_random_load_0_is_reached_by_continuation_and_meets_the_tolerance():
    """With the spurious 8-interval solution refused, continuation from zero load reaches load 0 (one leg) and the
    mesh doubling converges (differences about 5e-6 and 1.5e-7 on 8 and 16 intervals), the fold angle inside
    (−2π, 0) at every station; the result's solver record names the route."""
    fixed = bistrip.solve_bistrip(RANDOM_LOAD_0, "same", collocation=Collocation(intervals=8, grading=0.5),
                                  solver=SolverOptions(estimate_error=False), build_strips=False)
    assert fixed.solver.extra["route"] == "continuation"
    result = bistrip.solve_bistrip(RANDOM_LOAD_0, "same", build_strips=False)
    assert result.report["accuracy"]["met"], result.report["accuracy"]
    # the returned solution is the 16-interval one; its record says how the 8-interval start was reached
    assert result.solver.nodes == 16
    assert (result.solver.extra["route"], result.solver.extra["route_intervals"]) == ("continuation", 8)
    assert result.solver.extra["legs"][0]["stop_reason"] == "reached"
    assert result.field_error <= 1e-6
    theta = result.regular_interpolant(np.linspace(0.0, result.parameters.length, 2001))[0]
    assert -2 * np.pi < theta.min() and theta.max() < 0.0
