"""The strategy objects (symfold.numerics.strategy): checked fields, the old keywords as deprecated aliases giving the
same numbers, the same objects through every solver family and the command line's --intervals (--nodes its alias)."""
import inspect
import json
import re
import warnings

import pytest

import symfold
from symfold.cli.main import build_parser, main
from symfold.errors import SpecError
from symfold.numerics.strategy import Collocation, SolverOptions, from_keywords


@pytest.mark.parametrize("fields, field", [
    ({"intervals": 0}, "intervals"), ({"intervals": 2.5}, "intervals"), ({"intervals": True}, "intervals"),
    ({"degree": 0}, "degree"), ({"degree": 10}, "degree"), ({"scheme": "gauss"}, "scheme"),
    ({"grading": 1.0}, "grading"), ({"grading": -0.1}, "grading"), ({"grading": float("nan")}, "grading"),
])
def test_collocation_refuses_bad_fields_naming_them(fields, field):
    with pytest.raises(ValueError) as error:
        Collocation(**fields)
    assert isinstance(error.value, SpecError) and error.value.field == field


@pytest.mark.parametrize("fields, field", [
    ({"tol": 0.0}, "tol"), ({"tol": "small"}, "tol"), ({"solver_tol": -1e-10}, "solver_tol"),
    ({"max_iterations": 0}, "max_iterations"), ({"max_iterations": 2.0}, "max_iterations"), ({"method": ""}, "method"),
    ({"hessian": 1}, "hessian"), ({"estimate_error": 1}, "estimate_error"),
])
def test_solver_options_refuse_bad_fields_naming_them(fields, field):
    with pytest.raises(SpecError) as error:
        SolverOptions(**fields)
    assert error.value.field == field


def test_objects_are_frozen_values_with_dicts_and_replace():
    mesh = Collocation(intervals=16, degree=4, grading=0.5)
    assert mesh.to_dict() == {"intervals": 16, "degree": 4, "scheme": "legendre", "grading": 0.5}
    assert mesh.replace(intervals=32) == Collocation(intervals=32, degree=4, grading=0.5) and mesh.intervals == 16
    assert Collocation(degree=3).with_defaults(intervals=20, degree=5) == Collocation(intervals=20, degree=3)
    assert Collocation.of({"nodes": 12, "degree": None, "initial_guess": object()}) == Collocation(intervals=12)
    with pytest.raises(SpecError, match="given twice"):
        Collocation.of({"nodes": 12, "intervals": 12})
    with pytest.raises(SpecError):
        mesh.replace(degree=12)
    with pytest.raises(AttributeError):
        mesh.intervals = 8
    solver = SolverOptions(tol=1e-8)
    assert json.loads(solver.to_json())["tol"] == 1e-8 and solver.replace(method="newton").method == "newton"
    assert hash(mesh) == hash(Collocation(intervals=16, degree=4, grading=0.5))  # usable as a cache key
    with pytest.raises(SpecError, match="does not use"):
        SolverOptions(hessian="exact").check_unused("family", "hessian")


def test_old_keywords_warn_their_new_spelling():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh, solver = from_keywords("f", None, None, {"nodes": 8, "tol": 1e-7, "corrector": "newton"})
    assert [str(w.message).split(" is ")[0] + " " + str(w.message).split("use ")[1] for w in caught] == [
        "f(nodes=...) collocation=Collocation(intervals=...)", "f(tol=...) solver=SolverOptions(tol=...)",
        "f(corrector=...) solver=SolverOptions(method=...)"]
    assert all(w.category is DeprecationWarning for w in caught)
    assert mesh == Collocation(intervals=8) and solver == SolverOptions(tol=1e-7, method="newton")
    with pytest.warns(DeprecationWarning), pytest.raises(SpecError, match="given twice"):
        from_keywords("f", Collocation(intervals=8), None, {"nodes": 16})
    with pytest.raises(TypeError, match="unexpected keyword argument 'nodez'"):
        from_keywords("f", None, None, {"nodez": 8})
    with pytest.raises(TypeError, match="'hessian'"):
        from_keywords("f", None, None, {"hessian": "exact"}, allowed=("nodes",))
    with pytest.raises(SpecError, match="collocation"):
        from_keywords("f", {"intervals": 8}, None, {})


def test_buckling_old_and_new_spellings_agree_to_the_bit():
    from symfold.mechanics import buckling

    new = buckling.critical_load("symmetric", 120.0, collocation=Collocation(intervals=8),
                                 solver=SolverOptions(estimate_error=False))
    with pytest.warns(DeprecationWarning):
        old = buckling.critical_load("symmetric", 120.0, nodes=8, estimate_error=False)
    assert new.load_coefficient == old.load_coefficient and new.solver.nodes == 8
    with pytest.raises(SpecError) as error:
        buckling.critical_load(collocation=Collocation(intervals=3))
    assert error.value.field == "intervals"
    for solver, field in ((SolverOptions(method="newton"), "method"), (SolverOptions(hessian="exact"), "hessian")):
        with pytest.raises(SpecError) as error:
            buckling.critical_load(solver=solver)
        assert error.value.field == field
    with pytest.raises(SpecError, match="uniform"):
        buckling.critical_load(collocation=Collocation(grading=0.5))


def test_the_crease_path_takes_the_objects():
    from symfold.mechanics.path import trace_path

    mesh, solver = Collocation(intervals=8), SolverOptions(estimate_error=False, method="newton")
    path = trace_path("symmetric", 0.05, 2, collocation=mesh, solver=solver, geometry=False)
    with pytest.warns(DeprecationWarning):
        old = trace_path("symmetric", 0.05, 2, nodes=8, estimate_error=False, corrector="newton", geometry=False)
    assert list(path.load_coefficient) == list(old.load_coefficient) and path.nodes == 8
    assert path.solver.extra["corrector"] == "newton"
    with pytest.raises(SpecError) as error:
        trace_path("symmetric", 0.05, 2, collocation=Collocation(intervals=200))
    assert error.value.field == "intervals"


def test_solve_bistrip_ends_with_few_parameters_and_keeps_its_numbers():
    parameters = inspect.signature(symfold.solve_bistrip).parameters
    named = [name for name, p in parameters.items() if p.kind is not inspect.Parameter.VAR_KEYWORD]
    assert len(named) <= 12 and "collocation" in named and "solver" in named and "nodes" not in named
    trace = inspect.signature(symfold.trace_bistrip_path).parameters
    for name in ("applied_force", "torsion_ends", "parameters", "ends", "load", "shortening", "collocation",
                 "solver"):
        assert trace[name].default == parameters[name].default, name
    mesh, solver = Collocation(intervals=12, grading=0.5), SolverOptions(estimate_error=False)
    new = symfold.solve_bistrip(ends="pinned", load=0.2, collocation=mesh, solver=solver, build_strips=False)
    with pytest.warns(DeprecationWarning):
        old = symfold.solve_bistrip(ends="pinned", load=0.2, nodes=12, grading=0.5, field_error=False,
                                    build_strips=False)
    assert (new.curvature == old.curvature).all() and new.solver.nodes == 12
    with pytest.raises(SpecError) as error:
        symfold.solve_bistrip(ends="pinned", load=0.2, collocation=Collocation(intervals=3))
    assert error.value.field == "intervals"
    with pytest.raises(SpecError) as error:  # the path's corrector is its own: a method is refused, not ignored
        symfold.trace_bistrip_path(ends="pinned", load=0.2, solver=SolverOptions(method="newton"))
    assert error.value.field == "method"


def test_command_line_intervals_with_nodes_as_its_alias(capsys):
    parser = build_parser()
    for command in ("buckle", "path", "bistrip"):
        for spelling in ("--intervals", "--nodes"):
            args = parser.parse_args([command, spelling, "8"])
            assert args.nodes == 8, (command, spelling)
    text = parser._subparsers._group_actions[0].choices["buckle"].format_help()
    # Python 3.13's argparse prints the metavar once ("--intervals, --nodes N"), earlier ones after each spelling
    assert re.search(r"--intervals( N)?, --nodes N", text) and "deprecated" in text
    assert main(["buckle", "--intervals", "3", "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["field"] == "--intervals"
    assert main(["bistrip", "--nodes", "3", "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["field"] == "--intervals"
    assert main(["buckle", "--intervals", "8", "--mode", "symmetric", "--json"]) == 0
    by_intervals = json.loads(capsys.readouterr().out)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)  # the command line itself uses the new spelling
        assert main(["buckle", "--nodes", "8", "--mode", "symmetric", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["load_coefficient"] == by_intervals["load_coefficient"]


def test_sweep_files_take_intervals_and_nodes():
    from symfold.sweep.spec import parse_sweep

    one = parse_sweep({"target": "buckle", "grid": {"mode": ["symmetric"], "intervals": [8, 16]}})
    two = parse_sweep({"target": "buckle", "grid": {"mode": ["symmetric"], "nodes": [8, 16]}})
    assert [p.key for p in one.points] == [p.key for p in two.points]  # the same points, the same store keys
    with pytest.raises(SpecError, match="given twice"):
        parse_sweep({"target": "buckle", "points": [{"intervals": 8, "nodes": 8}]})
    with pytest.raises(SpecError, match="intervals"):
        parse_sweep({"target": "buckle", "grid": {"nodez": [8]}})


def test_the_shell_studies_reduced_models_take_the_objects():
    from symfold.fem import reduced
    from symfold.mechanics import buckling

    mesh, solver = Collocation(intervals=8), SolverOptions(estimate_error=False)
    direct = buckling.critical_load("symmetric", 150.0, collocation=mesh, solver=solver).load_coefficient
    assert reduced.critical_load_coefficient("symmetric", 150.0, mesh, solver) == direct
    assert reduced.critical_load_coefficients(150.0, mesh, solver)["symmetric"] == direct


def test_the_presets_and_the_scipy_crosscheck_take_the_new_spellings():
    """solve_mode takes the objects (a set field overrides the preset's mesh, the others stay the preset's) and
    warns its old keywords at its caller; solve_bistrip_scipy starts on ``intervals`` (``nodes`` its old name)."""
    from symfold.bistrip.presets import MODES, solve_mode

    preset = MODES[2]
    new = solve_mode(2, collocation=Collocation(intervals=2 * preset.nodes), solver=SolverOptions(estimate_error=False),
                     build_strips=False)
    assert new.solver.nodes == 2 * preset.nodes and new.solver.extra["degree"] == preset.degree
    assert new.solver.extra["grading"] == preset.grading
    with pytest.warns(DeprecationWarning) as caught:
        old = solve_mode(2, nodes=2 * preset.nodes, field_error=False, build_strips=False)
    assert [str(w.message).split(" is ")[0] for w in caught] == ["solve_mode(nodes=...)", "solve_mode(field_error=...)"]
    assert all(w.filename == __file__ for w in caught)  # attributed to the caller
    assert (new.curvature == old.curvature).all()
    scipy = symfold.bistrip.solve_bistrip_scipy(preset.applied_force, preset.torsion_ends, preset.parameters,
                                                intervals=20, tol=1e-6)
    with pytest.warns(DeprecationWarning, match=r"solve_bistrip_scipy\(nodes=\.\.\.\).*use intervals="):
        old = symfold.bistrip.solve_bistrip_scipy(preset.applied_force, preset.torsion_ends, preset.parameters,
                                                  nodes=20, tol=1e-6)
    assert (scipy.curvature == old.curvature).all() and scipy.solver.success
