"""Bistrip end conditions of a compression test (issue 12): paper, pinned and clamped ends.

Each end condition: the collocation system is square and nonsingular at a generic solution; the end
conditions hold at the solution; pinned ends have zero resultant moments at both ends (including the
component of M(L) that is not imposed) and the force along the chord; clamped ends keep the prescribed
frames; the balance laws of the two rods hold along the solution, checked from the state alone (an
independent numpy implementation of eq:N&Mcomponent, eq:localmoment and eq:creasemomentprojection with
the restoring crease spring); their observed orders under mesh refinement are in
tests/test_convergence_orders.py.
"""
import dataclasses
import json

import numpy as np
import pytest
import scipy.sparse as sparse

from symfold import bistrip
from symfold.bistrip import ends as end_module
from symfold.bistrip import equations, transcription
from symfold.bistrip.problem import BistripProblem
from symfold.cli import main
from symfold.errors import SpecError
from symfold.numerics.collocation import Mesh
from symfold.numerics.strategy import Collocation, SolverOptions

#: A generic (non-symmetric) bistrip: unequal geodesic curvatures and stiffnesses, a rest curvature.
GENERIC = dataclasses.replace(bistrip.BistripParameters(), geodesic_curvatures=(0.3, -0.27), length=8.26,
                              bending_stiffness=(1.0, 1.3), torsional_stiffness=(0.9, 1.1), rest_curvatures=(0.02, 0.0))
MESH = {"nodes": 12, "grading": 0.5}
COLLOCATION = Collocation(intervals=MESH["nodes"], grading=MESH["grading"])


@pytest.fixture(scope="module")
def solutions():
    out = {
        "paper": bistrip.presets.solve_mode(3, build_strips=False),
        "pinned": bistrip.solve_bistrip(None, parameters=GENERIC, ends="pinned", load=0.3, build_strips=False,
                                        collocation=COLLOCATION),
        "pinned_shortening": bistrip.solve_bistrip(None, parameters=GENERIC, ends="pinned", shortening=0.6,
                                                   build_strips=False, collocation=COLLOCATION),
        "clamped": bistrip.solve_bistrip(None, parameters=GENERIC, ends="clamped", load=0.3, build_strips=False,
                                         collocation=COLLOCATION),
        "clamped_shortening": bistrip.solve_bistrip(None, parameters=GENERIC, ends="clamped", shortening=0.05,
                                                    build_strips=False, collocation=COLLOCATION),
    }
    return out


def _extreme_singular_values(J, iterations: int = 60):
    """(smallest, largest) singular value of a sparse square matrix: power iterations on (JᵀJ)⁻¹ through its
    sparse LU, and on JᵀJ."""
    from scipy.sparse.linalg import splu

    matrix = sparse.csc_matrix(J)
    rng = np.random.default_rng(0)
    try:
        lu = splu(matrix)
    except RuntimeError:
        return 0.0, 1.0
    x = rng.standard_normal(matrix.shape[0])
    for _ in range(iterations):
        x = lu.solve(lu.solve(x), trans="T")
        growth = np.linalg.norm(x)
        x /= growth
    y = rng.standard_normal(matrix.shape[0])
    for _ in range(iterations):
        y = matrix.T @ (matrix @ y)
        size = np.linalg.norm(y)
        y /= size
    return 1.0 / np.sqrt(growth), np.sqrt(size)


def _jacobian(result, nodes, grading):
    mesh = Mesh(intervals=nodes, degree=5, scheme="legendre", length=1.0, grading=grading)
    w0, _, p, ends = transcription.nlp_inputs(mesh, result.problem, result)
    system = equations.collocation_system(nodes, 5, "legendre", grading, ends)
    g, nonzeros = system.residual_and_jacobian(w0, p)
    J = sparse.csc_matrix((np.array(nonzeros).ravel(), system.jacobian_indices, system.jacobian_pointers),
                          shape=(w0.size, w0.size))
    return np.array(g).ravel(), J


@pytest.mark.parametrize("name", ["paper", "pinned", "clamped", "pinned_shortening", "clamped_shortening"])
def test_collocation_system_is_square_and_nonsingular_at_a_generic_solution(solutions, name):
    """8 (paper) or 20 (pinned, clamped: the frame and position carried along) unknowns per point, as many
    equations; the smallest singular value of the Jacobian at the solution is well away from zero."""
    result = solutions[name]
    preset = bistrip.MODES[3]
    nodes, grading = (preset.nodes, preset.grading) if name == "paper" else (MESH["nodes"], MESH["grading"])
    g, J = _jacobian(result, nodes, grading)
    assert J.shape[0] == J.shape[1]
    nx = 8 if name == "paper" else 20
    assert J.shape[0] == nx * (nodes + 1 + 5 * nodes)
    assert np.max(np.abs(g)) < 1e-9
    assert _extreme_singular_values(J)[0] / _extreme_singular_values(J)[1] > 1e-8


def test_the_paper_ends_are_singular_at_zero_load():
    """The counter-example the previous test must distinguish: the paper's conditions at the unloaded uniform
    state (a one-parameter family of unloaded equilibria passes through it)."""
    result = bistrip.solve_bistrip((0.0, 0.0, 0.0), "same", collocation=Collocation(intervals=8, grading=0.5),
                                   solver=SolverOptions(method="newton"), build_strips=False,
                                   continuation="never")
    _, J = _jacobian(result, 8, 0.5)
    smallest, largest = _extreme_singular_values(J)
    assert smallest / largest < 1e-12


def test_pinned_ends_have_zero_moments_and_the_force_along_the_chord(solutions):
    for name in ("pinned", "pinned_shortening"):
        result = solutions[name]
        assert np.max(np.abs(result.end_moments)) < 1e-9, result.end_moments
        chord = result.end_to_end / np.linalg.norm(result.end_to_end)
        force = result.force_fixed
        assert np.linalg.norm(np.cross(force, chord)) < 1e-9 * np.linalg.norm(force)
        hyper = end_module.hypermoment(result.states()[:, [0, -1]], result.parameters)
        assert np.max(np.abs(hyper)) < 1e-9  # the fold angle is free at both ends
    assert solutions["pinned"].load == pytest.approx(0.3, abs=1e-10)
    assert -solutions["pinned"].force_fixed @ chord > 0  # compression pushes the far end back
    assert solutions["pinned_shortening"].shortening == pytest.approx(0.6, abs=1e-10)


def test_clamped_ends_keep_the_prescribed_frames(solutions):
    for name in ("clamped", "clamped_shortening"):
        result = solutions[name]
        reference = end_module.reference(result.parameters)
        frames = result.frames_at(result.s[[0, -1]])
        assert np.max(np.abs(frames[:, 0] - end_module.FRAME_AT_START)) < 1e-12
        assert np.max(np.abs(frames[:9, 1] - reference.frame_at_end[:9])) < 1e-9
        assert result.curvature[0] == pytest.approx(reference.curvature, abs=1e-10)
        assert result.curvature[-1] == pytest.approx(reference.curvature, abs=1e-10)
        for lateral in reference.lateral:  # the far end slides along the unloaded chord only
            assert abs(result.end_to_end @ lateral) < 1e-10
    assert solutions["clamped"].load == pytest.approx(0.3, abs=1e-10)
    assert solutions["clamped_shortening"].shortening == pytest.approx(0.05, abs=1e-10)
    # clamped ends carry end moments: the rig holds the frames
    assert np.linalg.norm(solutions["clamped"].end_moments[0]) > 1e-3


def test_paper_ends_report_the_couples_they_imply(solutions):
    """Mode 3 (issue 12: |M(L)| about 2): M1 = M2 = 0 at s = 0 leaves a twisting couple there."""
    result = solutions["paper"]
    couples = result.report["implied_end_couples"]
    assert abs(couples["start_twisting_couple"]) > 1.0 and couples["end_moment_magnitude"] > 1.5
    # at s = 0 the moment is along the tangent t(0) = x of the fixed frame
    assert np.max(np.abs(result.end_moments[0][1:])) < 1e-9
    # the force in the fixed frame is N0 in the crease frame at s = 0 (x = t, y = n, z = b)
    assert np.allclose(result.force_fixed, [result.applied_force[2], result.applied_force[0],
                                            result.applied_force[1]], atol=1e-12)


# ---- the balance laws, from the state alone --------------------------------------------------------
def _balance_residuals(result):
    """Residuals of N' + Ω×N = 0, M' + Ω×M + D3×N = 0 and the crease projection, from κ, κ', τ, m12, m22, N and
    their derivatives (the collocation polynomial's), at the collocation points: an independent numpy
    implementation of eq:N&Mcomponent, eq:strainrela, eq:localmoment, eq:creasemomentprojection."""
    P = result.parameters
    dense = result.interpolant
    s = (dense.mesh.collocation_stations.ravel() * P.length)
    X, dX = dense(s), dense.derivative(s)
    kappa, kappa_p, tau, m12, m22 = X[:5]
    N, dN = X[5:8], dX[5:8]
    omega = np.vstack([np.zeros_like(kappa), kappa, tau])  # Ω in (D1, D2, D3)

    def frame_derivative(v, dv):
        return dv + np.cross(omega.T, v.T).T

    local = []
    for g, EI, GJ, rest, m2 in zip(P.geodesic_curvatures, P.bending_stiffness, P.torsional_stiffness,
                                    P.rest_curvatures, (m12, m22)):
        alpha = np.arccos(g / kappa)
        alpha_p = g * kappa_p / (kappa ** 2 * np.sin(alpha))  # from d/ds (κ cos α = κg)
        d1 = np.vstack([np.cos(alpha), np.sin(alpha), 0 * alpha])
        d2 = np.vstack([-np.sin(alpha), np.cos(alpha), 0 * alpha])
        d3 = np.vstack([0 * alpha, 0 * alpha, 1 + 0 * alpha])
        local.append((EI * (kappa * np.sin(alpha) - rest) * d1 + m2 * d2 + GJ * (tau + alpha_p) * d3, alpha))
    (m1, a1), (m2, a2) = local
    M = m1 + m2
    # dM/ds of the state's moment: differentiate the constitutive expressions along the dense output
    h = 1e-5 * P.length

    def moment_at(stations):
        Y = dense(stations)
        k, kp, t, q1, q2 = Y[:5]
        out = 0
        for g, EI, GJ, rest, q in zip(P.geodesic_curvatures, P.bending_stiffness, P.torsional_stiffness,
                                      P.rest_curvatures, (q1, q2)):
            a = np.arccos(g / k)
            ap = g * kp / (k ** 2 * np.sin(a))
            out = out + np.vstack([EI * (k * np.sin(a) - rest) * np.cos(a) - q * np.sin(a),
                                   EI * (k * np.sin(a) - rest) * np.sin(a) + q * np.cos(a), GJ * (t + ap)])
        return out

    def twist_difference(stations):
        Y = dense(stations)
        k, kp, t = Y[:3]
        out = []
        for g, GJ in zip(P.geodesic_curvatures, P.torsional_stiffness):
            a = np.arccos(g / k)
            out.append(GJ * (t + g * kp / (k ** 2 * np.sin(a))))
        return out[0] - out[1]

    inside = (s > 2 * h) & (s < P.length - 2 * h)
    si = s[inside]
    # fourth-order central differences of smooth functions of the state (the dense output is a polynomial
    # on each interval; the stencil stays inside one interval for these step sizes except at mesh points)
    dM = (-moment_at(si + 2 * h) + 8 * moment_at(si + h) - 8 * moment_at(si - h) + moment_at(si - 2 * h)) / (12 * h)
    dq = (-twist_difference(si + 2 * h) + 8 * twist_difference(si + h) - 8 * twist_difference(si - h)
          + twist_difference(si - 2 * h)) / (12 * h)
    Mi, Ni = M[:, inside], N[:, inside]
    D3xN = np.vstack([-Ni[1], Ni[0], np.zeros_like(Ni[0])])
    force = frame_derivative(N, dN)
    moment = dM + np.cross(omega[:, inside].T, Mi.T).T + D3xN
    difference = m1 - m2
    crease = (dq - kappa[inside] * difference[0, inside]
              - 2 * P.crease_stiffness * (a1 - a2 - P.crease_rest_angle)[inside])
    return np.max(np.abs(force)), np.max(np.abs(moment)), np.max(np.abs(crease))


@pytest.mark.parametrize("name", ["paper", "pinned", "clamped"])
def test_balance_laws_hold_from_the_state_alone(solutions, name):
    force, moment, crease = _balance_residuals(solutions[name])
    assert force < 1e-9 and moment < 1e-6 and crease < 1e-6, (force, moment, crease)


def test_balance_law_check_fails_for_a_wrong_crease_spring(solutions):
    """The same check with the crease spring's sign reversed (the paper's printed +2K) fails."""
    result = solutions["pinned"]
    wrong = dataclasses.replace(result, parameters=dataclasses.replace(result.parameters, crease_stiffness=-1.0))
    assert _balance_residuals(wrong)[2] > 1e-2


def test_moment_is_transported_by_the_force_in_the_fixed_frame(solutions):
    """M(L) − M(0) = −(r(L) − r(0)) × N (eq:N&Mvector integrated), each side from the state."""
    for name in ("paper", "pinned", "clamped"):
        r = solutions[name]
        gap = r.end_moments[1] - r.end_moments[0] + np.cross(r.end_to_end, r.force_fixed)
        assert np.max(np.abs(gap)) < 1e-8, (name, gap)


# ---- input and the command line ----------------------------------------------------------------------
def test_bad_end_condition_combinations_are_named():
    with pytest.raises(SpecError, match="ends"):
        bistrip.solve_bistrip((0.1, 0, 0), "same", ends="hinged")
    with pytest.raises(SpecError, match="load"):
        bistrip.solve_bistrip(None, ends="pinned")
    with pytest.raises(SpecError, match="load"):
        bistrip.solve_bistrip(None, ends="pinned", load=0.1, shortening=0.1)
    with pytest.raises(SpecError, match="force"):
        bistrip.solve_bistrip((0.1, 0, 0), "same", ends="clamped", load=0.1)
    with pytest.raises(SpecError, match="load"):
        bistrip.solve_bistrip((0.1, 0, 0), "same", load=0.1)
    closed = dataclasses.replace(GENERIC, length=2 * np.pi / bistrip.uniform_state_curvature(GENERIC))
    with pytest.raises(SpecError, match="length"):  # a full turn: no chord to load along
        BistripProblem.build(None, parameters=closed, ends="pinned", load=0.1)


def test_cli_pinned_json_and_summary(capsys):
    assert main(["bistrip", "--ends", "pinned", "--load", "0.2", "--nodes", "12", "--grading", "0.5", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["ends"] == "pinned" and payload["load"] == pytest.approx(0.2)
    assert len(payload["end_moments"]) == 2 and len(payload["force_fixed"]) == 3
    assert main(["bistrip", "--mode", "2"]) == 0
    text = capsys.readouterr().out
    assert "end_moments" in text and "force_fixed" in text and "twisting couple" in text
    assert main(["bistrip", "--ends", "clamped", "--json"]) == 2
    assert "--load" in json.loads(capsys.readouterr().out)["message"]


# ---- the degenerate pair under pinned compression, beside the Sadowsky ribbon ------------------------
def _knee(parameters, steps=40, nodes=16):
    """The pinned path to 0.95 of the chord: (path, knee load at the smallest dP/dd, P at d = 0.1 l0)."""
    from symfold.bistrip.path import trace_bistrip_path

    chord = end_module.reference(parameters).chord_length
    problem = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=0.95 * chord)
    path = trace_bistrip_path(problem, steps=steps, collocation=Collocation(intervals=nodes, grading=0.5),
                              compare_direct=False)
    P, d = path.load, path.end_displacement
    slope = np.diff(P) / np.diff(d)
    return path, 0.5 * (P[1:] + P[:-1])[np.argmin(slope)], float(np.interp(0.1 * chord, d, P))


def _stable_where_admissible(path) -> bool:
    """Every admissible point stable (Morse index 0); past the strips' first contact no stability is claimed
    (symfold.bistrip.contact), though the Morse index is still 0."""
    return all(p.stable if p.admissible else p.stable is None for p in path.points) and all(
        p.morse_index == 0 for p in path.points)


@pytest.mark.slow
def test_degenerate_pair_under_pinned_compression():
    """κg1 = −κg2, identical strips, pinned, displacement control to 0.95 of the unloaded chord: the planar path has
    no limit point and no bifurcation and stays stable, so there is no critical load in Euler's sense; its knee
    (smallest dP/dd) is at P ≈ 0.864 = 3.05 π EI κg² (docs/bistrip.md). For the Sadowsky comparison's geometry (the
    flat semicircle's length π/κg) and a vanishing crease spring (K = 0.01: almost flat at rest) the knee moves to
    c = 1.04 and P(d = 0.1 l0) to c = 0.84: they bracket the symmetric Sadowsky mode's c = 0.974 of symfold buckle."""
    from symfold.mechanics.buckling import critical_load

    path, knee, _ = _knee(bistrip.BistripParameters())
    assert path.stop_reason == "reached" and not path.special_points and _stable_where_admissible(path)
    assert 0.85 < knee < 0.88
    unit = np.pi * 1.0 * 0.3 ** 2  # π EI κg² (EI of one strip ↔ D ω of one flank)
    flat = dataclasses.replace(bistrip.BistripParameters(), length=np.pi / 0.3, crease_stiffness=0.01)
    path, knee, early = _knee(flat)
    assert not path.special_points and _stable_where_admissible(path)
    sadowsky = critical_load("symmetric").load_coefficient
    assert early / unit < sadowsky < knee / unit, (early / unit, sadowsky, knee / unit)
