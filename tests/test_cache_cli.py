"""`symfold cache info` summarises per problem (--all lists every entry); `symfold cache build --only PATTERN`
compiles only the matching NLPs."""
import json

import pytest

import symfold
from symfold.cli import main
from symfold.numerics.strategy import Collocation, SolverOptions


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMFOLD_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("SYMFOLD_CACHE", raising=False)
    monkeypatch.delenv("SYMFOLD_CACHE_COMPILE", raising=False)
    return tmp_path / "cache"


def test_info_summarises_and_all_lists(folder, capsys):
    from symfold.mechanics import crease_nlp

    crease_nlp.parametric_solver.cache_clear()  # as in a new process: solvers this worker built are recorded anew
    for nodes in (4, 5):
        symfold.critical_load("overlaid", collocation=Collocation(intervals=nodes),
                              solver=SolverOptions(estimate_error=False))
    assert main(["cache", "info"]) == 0
    summary = capsys.readouterr().out.splitlines()
    assert any(line.strip().startswith("crease_overlaid: 2 recorded, 0 compiled") for line in summary), summary
    assert not any("crease_overlaid_4" in line for line in summary), "the summary names problems, not meshes"
    assert main(["cache", "info", "--all"]) == 0
    listing = capsys.readouterr().out
    assert "crease_overlaid_4_3_0" in listing and "crease_overlaid_5_3_0" in listing


def test_build_only_compiles_the_matching_names(folder, capsys, monkeypatch):
    from symfold import cache

    symfold.critical_load("overlaid", collocation=Collocation(intervals=7),
                          solver=SolverOptions(estimate_error=False))  # a mesh no other test here builds (the
    compiled = []                                                     # process keeps built NLPs in memory)
    monkeypatch.setattr(cache, "compiler", lambda: "cc")
    monkeypatch.setattr(cache, "compile_solver", lambda solver, name, key, builder=None: compiled.append(name))
    assert main(["cache", "build", "--only", "bistrip*", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == [] and compiled == []
    assert main(["cache", "build", "--only", "crease_overlaid*", "--json"]) == 0
    assert [item["name"] for item in json.loads(capsys.readouterr().out)] == ["crease_overlaid_7_3_0"]
    assert compiled == ["crease_overlaid_7_3_0"]


def test_only_belongs_to_build(folder, capsys):
    assert main(["cache", "info", "--only", "x"]) == 2
    assert "--only" in capsys.readouterr().err
