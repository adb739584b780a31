"""The bistrip's rooms: one problem object for every solve, one equation set under the three back ends."""
import numpy as np

from symfold import bistrip
from symfold.bistrip import transcription
from symfold.bistrip.backends import fatrop, ipopt, newton
from symfold.bistrip.equations import collocation_residual, collocation_system
from symfold.bistrip.problem import BistripProblem
from symfold.numerics.collocation import Mesh
from symfold.numerics.strategy import Collocation, SolverOptions

PRESET = bistrip.MODES[2]
MESH = {"intervals": 12, "degree": 5, "scheme": "legendre", "grading": 0.5}


def test_solve_bistrip_takes_the_problem_object_the_path_takes():
    problem = BistripProblem.build(PRESET.applied_force, PRESET.torsion_ends, PRESET.parameters)
    options = {"collocation": Collocation(intervals=12, grading=0.5), "solver": SolverOptions(estimate_error=False),
               "initial_guess": PRESET.guess, "build_strips": False}
    from_problem = bistrip.solve_bistrip(problem, **options)
    from_arguments = bistrip.solve_bistrip(PRESET.applied_force, PRESET.torsion_ends, PRESET.parameters, **options)
    assert from_problem.problem == from_arguments.problem == problem
    assert np.array_equal(from_problem.curvature, from_arguments.curvature)
    assert np.array_equal(from_problem.internal_force, from_arguments.internal_force)


def test_the_three_back_ends_solve_the_same_equations():
    """IPOPT, damped Newton and fatrop from the same start on the same mesh: each meets the residual of
    ``equations.collocation_residual`` and the three solutions agree to the solvers' tolerance."""
    problem = BistripProblem.build(PRESET.applied_force, PRESET.torsion_ends, PRESET.parameters)
    mesh = Mesh(length=1.0, **MESH)
    w0, lower, p, ends = transcription.nlp_inputs(mesh, problem, PRESET.guess)
    n, d, scheme, grading = MESH["intervals"], MESH["degree"], MESH["scheme"], MESH["grading"]
    solutions = {
        "ipopt": ipopt.solve_ipopt(ipopt.ipopt_transcription(n, d, scheme, 0.0, 300, "zero", 1e-10, grading, ends),
                                   w0, p, lower),
        "newton": newton.damped_newton(collocation_system(n, d, scheme, grading, ends), w0, p, lower, tol=1e-10),
        "fatrop": fatrop.solve_stage(fatrop.stage_nlp(n, d, scheme, grading, ends, 300, 1e-10), w0, p, lower, n, d),
    }
    residual = collocation_residual(n, d, scheme, grading, ends)
    for name, (w, iterations, status) in solutions.items():
        assert iterations > 0 and status in ("Solve_Succeeded", "Solved_To_Acceptable_Level"), (name, status)
        assert np.max(np.abs(np.asarray(residual(w, p)).ravel())) < 1e-7, name
    reference = solutions["newton"][0]
    scale = np.max(np.abs(reference))
    for name in ("ipopt", "fatrop"):
        assert np.max(np.abs(solutions[name][0] - reference)) < 1e-6 * scale, name


def test_the_ipopt_solver_builds_no_lagrangian_gradient():
    """The parameters' multipliers are never read, so nlpsol must not differentiate the Lagrangian through the
    whole residual at set-up (it was most of building the solver: 0.24 s at 40 intervals); its constraint
    Jacobian is still the per-point block one."""
    problem = BistripProblem.build(PRESET.applied_force, PRESET.torsion_ends, PRESET.parameters)
    mesh = Mesh(length=1.0, **MESH)
    ends = transcription.nlp_inputs(mesh, problem, PRESET.guess)[3]
    n, d, scheme, grading = MESH["intervals"], MESH["degree"], MESH["scheme"], MESH["grading"]
    solver = ipopt.ipopt_transcription(n, d, scheme, 0.0, 300, "zero", 1e-10, grading, ends).solver
    assert not solver.has_function("nlp_grad")
    assert solver.has_function("nlp_jac_g")
