"""The cache never loads a damaged entry: a truncated or altered library, a record or library that is a symlink
(to /dev/zero), a folder or not a JSON object is ignored with one warning line and the NLP built in memory;
writes are atomic, so concurrent writers leave one valid entry."""
from __future__ import annotations

import json
import multiprocessing
import os

import pytest
from test_cache import OPTIONS, small_problem, solve

from symfold import cache
from symfold.cli import main


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMFOLD_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("SYMFOLD_CACHE", raising=False)
    monkeypatch.delenv("SYMFOLD_CACHE_COMPILE", raising=False)
    monkeypatch.setattr(cache, "_warned", set())
    return tmp_path / "cache"


def _compiled(folder):
    if cache.compiler() is None:
        pytest.skip("no C compiler")
    solver = cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    library = cache.compile_solver(solver, "toy", {"scale": 1.0})
    record = json.loads(library.with_suffix(".json").read_text())
    assert record["library_bytes"] == library.stat().st_size and len(record["library_sha256"]) == 64
    return library


def _rebuilt(capsys):
    """The toy NLP solved after the damage: built in memory (never loaded), with one warning line."""
    solver = cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    assert solve(solver)[1] == "Solve_Succeeded"
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})  # warned once per process
    warnings = [line for line in capsys.readouterr().err.splitlines() if "cache entry" in line]
    assert len(warnings) == 1 and "ignored" in warnings[0] and "built in memory" in warnings[0]
    return warnings[0]


@pytest.mark.parametrize("damage", ["truncate", "flip", "dev_zero", "folder"])
def test_a_damaged_library_is_never_loaded(folder, capsys, damage):
    library = _compiled(folder)
    size = library.stat().st_size
    if damage == "truncate":  # loading it killed the process with a bus error
        os.truncate(library, size // 2)
    elif damage == "flip":  # same size, other bytes: only the checksum tells
        data = bytearray(library.read_bytes())
        data[size // 2] ^= 0xFF
        library.write_bytes(bytes(data))
    elif damage == "dev_zero":
        library.unlink()
        library.symlink_to("/dev/zero")
    else:
        library.unlink()
        library.mkdir()
    line = _rebuilt(capsys)
    expected = {"truncate": "truncated", "flip": "checksum", "dev_zero": "symbolic link", "folder": "not a regular"}
    assert expected[damage] in line
    assert main(["cache", "info", "--json"]) == 0
    (entry,) = json.loads(capsys.readouterr().out)["entries"]
    assert not entry["compiled"]
    assert main(["cache", "clear"]) == 0 and not any(folder.iterdir())


@pytest.mark.parametrize("content", ["[1, 2]", "null", "3", '"text"', "{", '{"name": "toy"}', "dev_zero", "folder"])
def test_a_bad_record_is_ignored_by_every_command(folder, capsys, content):
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    (meta,) = folder.glob("*.json")
    meta.unlink()
    if content == "dev_zero":  # read whole, it grew memory without limit
        meta.symlink_to("/dev/zero")
    elif content == "folder":
        meta.mkdir()
    else:
        meta.write_text(content)
    assert cache.entries() == []
    assert solve(cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0}))[1] == "Solve_Succeeded"
    for argv in (["cache", "info"], ["cache", "info", "--all", "--json"], ["cache", "clear", "--stale"]):
        assert main(argv) == 0, argv
    if cache.compiler() is not None:
        assert main(["cache", "build", "--json"]) == 0
    err = capsys.readouterr().err
    assert "Traceback" not in err and "ignored" in err


def test_an_oversized_record_is_not_read(folder, capsys, monkeypatch):
    cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    monkeypatch.setattr(cache, "MAX_RECORD_BYTES", 16)
    assert cache.entries() == []
    assert "more than the limit" in capsys.readouterr().err


def _compile_toy(directory: str) -> None:
    os.environ["SYMFOLD_CACHE_DIR"] = directory
    solver = cache.nlpsol("toy", small_problem, OPTIONS, {"scale": 1.0})
    cache.compile_solver(solver, "toy", {"scale": 1.0})


def test_concurrent_writers_leave_one_valid_entry(folder, capsys):
    if cache.compiler() is None:
        pytest.skip("no C compiler")
    context = multiprocessing.get_context("fork" if hasattr(os, "fork") else "spawn")
    workers = [context.Process(target=_compile_toy, args=(str(folder),)) for _ in range(3)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(120)
        assert worker.exitcode == 0
    assert sorted(p.suffix for p in folder.iterdir()) == [".json", ".so"]  # no temporary file left
    (entry,) = cache.entries()
    assert entry["compiled"]
    loaded = cache.nlpsol("toy", lambda: pytest.fail("a valid compiled entry must be loaded"), OPTIONS, {"scale": 1.0})
    assert solve(loaded)[1] == "Solve_Succeeded"
    assert "ignored" not in capsys.readouterr().err
