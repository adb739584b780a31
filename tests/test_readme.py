"""The README's Python examples run as written, and the public API is whole: the top-level names, the help
table and the CLI's defaults (one place defines them)."""
import inspect
import json
import re
import shutil
from pathlib import Path

import pytest

import symfold
from symfold.cli import main
from symfold.cli.main import build_parser
from symfold.numerics.strategy import SolverOptions

ROOT = Path(__file__).resolve().parent.parent
BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), flags=re.S)


def test_the_readme_has_python_examples():
    assert len(BLOCKS) >= 2


@pytest.mark.slow  # end-to-end runs (30 s, and the FEM block a CalculiX model on the ccx worker, conftest.py)
@pytest.mark.xdist_group("ccx")
@pytest.mark.parametrize("number", range(len(BLOCKS)))
def test_a_readme_example_runs(number, tmp_path, monkeypatch, capsys):
    code = BLOCKS[number]
    if "fem_" in code:
        if shutil.which("ccx") is None:
            pytest.skip("CalculiX (ccx) is not on PATH: apt-get install calculix-ccx")
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)  # files the example writes land here
    exec(compile(code, f"README.md python block {number + 1}", "exec"), {"__name__": "__readme__"})
    printed = capsys.readouterr().out
    assert printed.strip(), "every example prints what it computed"
    if "write_results" in code:
        assert any((tmp_path / "folded").rglob("flat.svg"))


def test_dir_lists_the_api_alone():
    names = dir(symfold)
    assert names == sorted(symfold.__all__)
    assert not {"annotations", "importlib"} & set(names)
    for name in names:
        assert getattr(symfold, name) is not None


def test_help_table_names_every_function():
    table = symfold.__doc__
    functions = [name for name in symfold.__all__ if name[0].islower() and not name.startswith("_")]
    missing = [name for name in functions if f"``{name}``" not in table]
    assert not missing, f"help(symfold) leaves out {missing}"


def test_bistrip_path_takes_the_solves_arguments():
    solve = inspect.signature(symfold.solve_bistrip).parameters
    trace = inspect.signature(symfold.trace_bistrip_path).parameters
    for name in ("applied_force", "torsion_ends", "parameters", "ends", "load", "shortening", "collocation",
                 "solver"):
        assert name in trace, name
        assert trace[name].default == solve[name].default, name
    with pytest.raises(symfold.SpecError, match="shortening"):
        symfold.trace_bistrip_path((0.1, 0.0, 0.0), shortening=1.0)  # the paper's ends take a force


def _defaults(*argv):
    parser = build_parser()
    return vars(parser.parse_args(list(argv)))


def test_fem_commands_default_to_the_library():
    """Options the CLI leaves unset (None) take the library's defaults; those it sets equal them."""
    cases = {("fem", "buckle"): symfold.fem_buckle, ("fem", "path"): symfold.fem_path}
    names = {"arc_angle": "arc_angle_deg", "timeout": "timeout_s"}
    for argv, function in cases.items():
        args = _defaults(*argv)
        signature = inspect.signature(function).parameters
        for option, value in args.items():
            parameter = names.get(option, option)
            if parameter in signature and value is not None and option not in ("mode",):
                assert value == signature[parameter].default, (argv, option)


def test_bistrip_cli_and_library_choose_the_same_mesh(capsys):
    """The same call from the CLI and from Python: the same intervals (the mesh doubles from 8 intervals until the
    default tolerance is met, with or without --tol)."""
    assert main(["bistrip", "--force", "0.05,0.01,0", "--torsion-ends", "same", "--tol", "1e-6", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    library = symfold.solve_bistrip((0.05, 0.01, 0.0), "same", solver=SolverOptions(tol=1e-6))
    assert cli["solver"]["nodes"] == library.solver.nodes
    assert main(["bistrip", "--ends", "pinned", "--shortening", "2", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    library = symfold.solve_bistrip(ends="pinned", shortening=2.0)
    assert cli["solver"]["nodes"] == library.solver.nodes and library.report["accuracy"]["met"]
