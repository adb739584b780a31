"""The cache of compiled NLPs: an NLP built in memory is recorded, compiled once, loaded by later calls with
the same solution; a changed key is a different entry; without a cache everything still works."""
from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

from symfold import cache
from symfold.cli import main
from symfold.numerics.strategy import Collocation

OPTIONS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12}


def small_problem(scale: float = 1.0):
    """A parametric Rosenbrock NLP with one equality constraint (fast to compile)."""
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p")
    return {"x": x, "p": p, "f": (1 - x[0]) ** 2 + 100 * scale * (x[1] - x[0] ** 2) ** 2,
            "g": x[0] + x[1] - p}


def solve(solver, p=1.5):
    result = solver(x0=[0.5, 0.5], p=p, lbg=0, ubg=0)
    return np.array(result["x"]).ravel(), solver.stats()["return_status"]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMFOLD_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("SYMFOLD_CACHE", raising=False)
    monkeypatch.delenv("SYMFOLD_CACHE_COMPILE", raising=False)
    return tmp_path / "cache"


def test_records_then_compiles_then_loads(folder):
    key = {"scale": 1.0}
    first = cache.nlpsol("toy", lambda: small_problem(1.0), OPTIONS, key)
    x_memory, status = solve(first)
    assert status == "Solve_Succeeded"
    (entry,) = cache.entries()
    assert entry["name"] == "toy" and not entry["compiled"] and entry["current"]
    if cache.compiler() is None:
        pytest.skip("no C compiler: the cache records but cannot compile")
    library = cache.compile_solver(first, "toy", key)
    assert library.exists() and cache.entries()[0]["compiled"]
    loaded = cache.nlpsol("toy", lambda: pytest.fail("a cached NLP must not be rebuilt"), OPTIONS, key)
    x_loaded, status = solve(loaded)
    assert status == "Solve_Succeeded"
    assert np.allclose(x_loaded, x_memory, atol=1e-10)
    # another key is another entry, built in memory
    other = cache.nlpsol("toy", lambda: small_problem(2.0), OPTIONS, {"scale": 2.0})
    assert solve(other)[1] == "Solve_Succeeded" and len(cache.entries()) == 2
    assert cache.clear() >= 3 and cache.entries() == []


def test_off_and_unwritable_caches_still_solve(folder, monkeypatch):
    monkeypatch.setenv("SYMFOLD_CACHE", "off")
    assert solve(cache.nlpsol("toy", small_problem, OPTIONS, {}))[1] == "Solve_Succeeded"
    assert not folder.exists()
    monkeypatch.setenv("SYMFOLD_CACHE", "on")
    folder.parent.mkdir(exist_ok=True)
    folder.write_text("a file where the cache folder should be")
    assert solve(cache.nlpsol("toy", small_problem, OPTIONS, {}))[1] == "Solve_Succeeded"


def test_cache_command(folder, capsys):
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    assert main(["cache", "info", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["folder"] == str(folder) and len(data["entries"]) == 1
    assert main(["cache", "clear"]) == 0
    assert "removed" in capsys.readouterr().out


@pytest.mark.slow
def test_a_compiled_buckling_nlp_gives_the_same_load(folder, monkeypatch):
    """The buckling solver through the cache: recorded on a cold run, compiled by `symfold cache build`,
    loaded on the next run with the same critical load to the last digits."""
    if cache.compiler() is None:
        pytest.skip("no C compiler")
    from symfold.mechanics import buckling, crease_nlp

    crease_nlp.parametric_solver.cache_clear()  # as in a new process: no solver built yet
    cold = buckling.critical_load("circular", collocation=Collocation(intervals=4))
    assert any(e["name"].startswith("crease_circular_4") for e in cache.entries())
    assert main(["cache", "build", "--only", "crease_circular_4*", "--json"]) == 0  # only what this test needs
    crease_nlp.parametric_solver.cache_clear()  # a new process would start without the in-memory solver
    try:
        warm = buckling.critical_load("circular", collocation=Collocation(intervals=4))
        assert all(e["compiled"] for e in cache.entries() if e["name"].startswith("crease_circular_4"))
        assert warm.load_coefficient == pytest.approx(cold.load_coefficient, rel=1e-12, abs=1e-13)
    finally:  # the compiled solver agrees to 1e-12, not to the last bit: later tests get in-memory ones again
        crease_nlp.parametric_solver.cache_clear()
        crease_nlp._KKT_ASSEMBLY.clear()


def test_stale_entries_are_summarised_and_cleared_alone(folder, monkeypatch, capsys):
    """Entries of other code (here: another generated-code digest) are counted, listed only with --all, and
    `clear --stale` removes them and nothing else."""
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    monkeypatch.setattr(cache, "_generated_digest", lambda: "other equations")
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})  # recorded under the other digest
    monkeypatch.undo()
    monkeypatch.setenv("SYMFOLD_CACHE_DIR", str(folder))
    data = cache.info()
    assert len(data["entries"]) == 2 and data["stale"] == 1
    assert main(["cache", "info"]) == 0
    out = capsys.readouterr().out
    assert "1 NLPs of this code recorded" in out and "1 stale entries" in out and "(stale" not in out
    assert main(["cache", "info", "--all"]) == 0
    assert "(stale: other code)" in capsys.readouterr().out
    assert main(["cache", "clear", "--stale", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"removed": 1}
    (left,) = cache.entries()
    assert left["current"]
    assert main(["cache", "info", "--stale"]) == 2  # --stale belongs to clear
    assert "--stale" in capsys.readouterr().err
