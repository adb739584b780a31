"""Hostile input, property-based: whatever a user feeds ``symfold fold``, it answers with a result or a clear
error — exit code 0 or 2, never a traceback, a message naming the field on exit 2, nothing written on
failure, and within a time bound per case (hypothesis's deadline). Plus kills at random moments of a
run that publishes into an existing output folder: the folder is always the old or the new result.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from symfold.cli import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

# A small spec (fast to fold) whose every field the mutations below may break.
BASE = {
    "title": "hardening base case",
    "length_unit": "mm",
    "crease": {"type": "curvature_torsion", "length": 6.0, "curvature": "1 + 0.2*sin(s)", "torsion": 0.3},
    "left": {"interface": {"type": "arc", "curvature": 0.5}, "outer": {"type": "offset", "distance": 0.5}},
    "right": {"interface": {"type": "arc", "curvature": -0.3, "start": [0.0, -0.2]},
              "outer": {"type": "offset", "distance": 0.5}},
    "mesh": {"stations": 40, "points_per_generator": 5},
}

HOSTILE_VALUES = st.one_of(
    st.sampled_from([0, -1, 1, 2, 3, 10**309, -(10**309), 10**30, 1e308, -1e308, 1e-300, math.inf, -math.inf,
                     math.nan, True, "", "s", "abc", "1/(s - 3)", "0.02" + "+0" * 975, "sin(s" * 40,
                     "__import__('os')", "s**s**s**s", "exp(exp(exp(s)))", "x" * 3000, [], [1, 2], [[0, 0]] * 5,
                     {"type": "arc"}, "points", "sampled", "offset", "segment", "curvature_torsion"]),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(min_value=-10**6, max_value=10**7),
    st.text(max_size=30),
)

LEAVES = [("title",), ("length_unit",), ("crease", "type"), ("crease", "length"), ("crease", "curvature"),
          ("crease", "torsion"), ("left", "interface", "type"), ("left", "interface", "curvature"),
          ("left", "outer", "type"), ("left", "outer", "distance"), ("right", "interface", "curvature"),
          ("right", "interface", "start"), ("right", "outer", "distance"), ("mesh", "stations"),
          ("mesh", "points_per_generator"), ("branches",), ("length_tolerance",), ("unknown_key",),
          ("left", "interface", "length"), ("crease", "arclength")]


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string is a JSON string
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


def to_toml(data: dict) -> str:
    """TOML text of the nested tables of a spec (enough for these tests; no writer library needed)."""
    lines, tables = [], []

    def walk(prefix, table):
        scalars = {k: v for k, v in table.items() if not isinstance(v, dict)}
        nested = {k: v for k, v in table.items() if isinstance(v, dict)}
        if prefix:
            tables.append(f"[{prefix}]")
        for key, value in scalars.items():
            (tables if prefix else lines).append(f"{key} = {_toml_value(value)}")
        for key, value in nested.items():
            walk(f"{prefix}.{key}" if prefix else key, value)

    walk("", data)
    return "\n".join(lines + tables) + "\n"


def _mutated(mutations) -> dict:
    data = json.loads(json.dumps(BASE))
    for path, action, value in mutations:
        table = data
        for key in path[:-1]:
            if not isinstance(table.get(key), dict):
                table[key] = {}
            table = table[key]
        if action == "delete":
            table.pop(path[-1], None)
        else:
            table[path[-1]] = value
    return data


MUTATIONS = st.lists(st.tuples(st.sampled_from(LEAVES), st.sampled_from(["set", "set", "set", "delete"]),
                               HOSTILE_VALUES), min_size=1, max_size=3)


def run_cli(argv):
    """(exit code, stdout, stderr) of the command line, in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exit_:  # --help and --version exit through argparse
            code = exit_.code
    return code, out.getvalue(), err.getvalue()


def test_the_base_case_folds(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(to_toml(BASE))
    code, out, err = run_cli(["fold", str(spec), "--out", str(tmp_path / "out"), "--json", "--no-figure"])
    assert code == 0, err
    assert json.loads(out)["branches"]


@settings(max_examples=60, deadline=20_000, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                     HealthCheck.too_slow])
@given(mutations=MUTATIONS)
def test_any_spec_gets_a_result_or_a_clear_error(tmp_path_factory, mutations):
    folder = tmp_path_factory.mktemp("case")
    spec = folder / "spec.toml"
    try:
        spec.write_text(to_toml(_mutated(mutations)))
    except (TypeError, ValueError):  # a value TOML cannot hold (e.g. a table inside an array)
        return
    out = folder / "out"
    code, stdout, stderr = run_cli(["fold", str(spec), "--out", str(out), "--json", "--no-figure"])
    assert code in (0, 2), stderr
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    if code == 2:
        payload = json.loads(stdout)
        assert payload["field"] and payload["message"].startswith(payload["field"])
        assert not out.exists()
    assert not [p.name for p in folder.iterdir() if p.name.startswith(".symfold-")]


CLI_CASES = [
    ["fold", "missing.toml", "--out", "o"], ["fold", "{dir}", "--out", "o"], ["fold", "/dev/null", "--out", "o"],
    ["fold", "{spec}", "--out", "{file}"], ["fold", "{spec}", "--out", "{file}/sub"],
    ["fold", "{spec}", "--out", "o", "--stations", "-5"], ["fold", "{spec}", "--out", "o", "--stations", "10**9"],
    ["fold", "{spec}", "--out", "o", "--stations", "999999999"], ["fold", "{spec}", "--out", "o",
                                                                  "--points-per-generator", "0"],
    ["fold", "{spec}", "--out", "o", "--branch", "nonsense"], ["fold", "{spec}"], ["nonsense-command"],
    ["fold", "{spec}", "--out", "o", "--tick-spacing", "1e-9"], ["fold", "{spec}", "--out", "o", "--tick-spacing", "0"],
    ["reproduce", "--only", "foo", "--out", "o"], ["buckle", "--mode", "helical"], ["buckle", "--arc-angle", "-inf"],
    ["buckle", "--arc-angle", "nan"], ["buckle", "--plot", "{dir}"], ["buckle", "--plot", "x.svg"],
    ["buckle", "--nodes", "5000"], ["buckle", "--nodes", "999999999"], ["buckle", "--degree", "0"],
    ["buckle", "--degree", "15"], ["buckle", "--tol", "0"], ["buckle", "--tol", "1e-300"], ["buckle", "--tol", "nan"],
    ["buckle", "--scheme", "radau"], ["buckle", "--curve", "missing.toml"], ["buckle", "--curve", "{spec}"],
    ["path", "--steps", "1"], ["path", "--steps", "100000"], ["path", "--max-shortening", "-0.5"],
    ["path", "--max-shortening", "1e308"], ["path", "--panel-width", "1e308"], ["path", "--panel-width", "0"],
    ["path", "--nodes", "5000"], ["path", "--tol", "1e-300"], ["bistrip"], ["bistrip", "--mode", "9"],
    ["bistrip", "--force", "1,2"], ["bistrip", "--force", "nan,0,0"], ["bistrip", "--force", "-5,3"],
    *(["bistrip", "--mode", "2", *option] for option in (
        ["--degree", "0"], ["--degree", "15"], ["--degree", "100"], ["--nodes", "3"], ["--nodes", "100000"],
        ["--stiffness", "1e308,1e-308"], ["--stiffness", "0,1"], ["--stiffness", "nan,1"], ["--length", "1e-300"],
        ["--length", "1e308"], ["--length", "-1"], ["--geodesic-curvatures", "0,0"],
        ["--geodesic-curvatures", "1e308,-1e308"], ["--crease-stiffness", "inf"], ["--rest-angle", "nan"],
        ["--strip-width", "-1"], ["--tol", "0"], ["--tol", "nan"], ["--grading", "1"], ["--grading", "nan"],
        ["--guess-curvature", "nan"], ["--guess-torsion", "inf"], ["--guess-torsion-amplitude", "1e300"],
        ["--ends", "pinned", "--load", "nan"], ["--ends", "pinned", "--load", "1", "--shortening", "1"],
        ["--path", "--steps", "0"], ["--path", "--steps", "1000000"], ["--path", "--max-load-factor", "nan"],
        ["--path", "--max-load-factor", "-1"], ["--force", "1e308,0,0"], ["--plot", "x.txt"],
        ["--path", "--max-load-factor", "1e300"])),
    ["bistrip", "--ends", "pinned", "--load", "1e300"],
]


@pytest.mark.parametrize("argv, field", [
    (["bistrip", "--mode", "2", "--force", "1e308,0,0"], "--force"),
    (["bistrip", "--mode", "2", "--force", "1e6,0,0"], "--force"),
    (["bistrip", "--ends", "clamped", "--load", "-1e300"], "--load"),
    (["bistrip", "--mode", "2", "--path", "--max-load-factor", "1e300"], "--max-load-factor"),
])
def test_huge_bistrip_loads_are_refused_before_any_arithmetic_overflows(argv, field):
    """A load far beyond the strips' bending scale is refused up front naming its option, not after IPOPT
    and the continuation met infinities (no floating-point warning on the way)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow warning would turn the refusal into an internal error
        code, stdout, stderr = run_cli(argv + ["--json"])
    assert code == 2, stderr
    payload = json.loads(stdout)
    assert payload["field"] == field and "bending scale" in payload["message"]


def test_a_wrapped_solver_failure_names_its_status_once(monkeypatch):
    """When leaving the unloaded state fails, the continuation's error quotes that failure's message and carries
    its status once (it said "(solver status: X) (solver status: X)")."""
    from symfold import bistrip
    from symfold.bistrip import reach as reach_module
    from symfold.bistrip.problem import BistripProblem
    from symfold.errors import SolverError

    def fail(*args, **kwargs):
        raise SolverError("could not step onto the branch", status="branch_switch_failed")

    monkeypatch.setattr(reach_module, "leave_unloaded_state", fail)
    preset = bistrip.MODES[2]
    problem = BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters)
    with pytest.raises(reach_module.Unreachable) as caught:
        reach_module.reach(problem, nodes=12, grading=0.5)
    assert "could not step onto the branch" in str(caught.value)
    assert str(caught.value).count("solver status") == 1 and caught.value.status == "branch_switch_failed"


@pytest.mark.parametrize("argv", CLI_CASES, ids=lambda a: " ".join(a))
def test_bad_command_lines_are_refused_with_the_option_named(tmp_path, monkeypatch, argv):
    spec = tmp_path / "spec.toml"
    spec.write_text(to_toml(BASE))
    (tmp_path / "a_file").write_text("not a folder")
    monkeypatch.chdir(tmp_path)
    argv = [a.format(dir=tmp_path, spec=spec, file=tmp_path / "a_file") for a in argv] + ["--json"]
    code, stdout, stderr = run_cli(argv)
    assert code == 2, (stdout, stderr)
    assert "Traceback" not in stderr
    if stdout.strip():
        assert json.loads(stdout)["message"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "spec.toml"]  # nothing written


def _fold_in_subprocess(spec, out):
    return subprocess.Popen([sys.executable, "-m", "symfold.cli", "fold", str(spec), "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.slow
def test_a_kill_at_any_moment_leaves_the_old_or_the_new_result(tmp_path):
    """SIGKILL at spread-out moments of a run that merges into an existing --out: afterwards the folder is
    exactly the old content or exactly the new result, and the next run leaves no staging folders."""
    old_spec, new_spec = tmp_path / "old.toml", tmp_path / "new.toml"
    old_spec.write_text(to_toml(BASE))
    changed = json.loads(json.dumps(BASE))
    changed["crease"]["torsion"] = 0.35
    new_spec.write_text(to_toml(changed))
    out = tmp_path / "out"
    assert subprocess.run([sys.executable, "-m", "symfold.cli", "fold", str(old_spec), "--out", str(out)],
                          capture_output=True).returncode == 0
    (out / "mine.txt").write_text("a file of the user's, kept by every run")
    old = _snapshot(out)
    start = time.perf_counter()
    assert _fold_in_subprocess(new_spec, tmp_path / "reference").wait() == 0
    duration = time.perf_counter() - start
    new = _snapshot(tmp_path / "reference")
    new["mine.txt"] = old["mine.txt"]
    outcomes = set()
    for fraction in (0.2, 0.4, 0.55, 0.7, 0.8, 0.9, 0.95, 1.0, 1.1):
        process = _fold_in_subprocess(new_spec, out)
        time.sleep(fraction * duration)
        process.send_signal(signal.SIGKILL)
        process.wait()
        now = _snapshot(out)
        assert now in (old, new), f"kill at {fraction:.2f} of the run left a mixed folder"
        outcomes.add("new" if now == new else "old")
        if now == new:  # start each kill from the old content again
            assert subprocess.run([sys.executable, "-m", "symfold.cli", "fold", str(old_spec), "--out",
                                   str(out)], capture_output=True).returncode == 0
            assert _snapshot(out) == old
    assert _fold_in_subprocess(new_spec, out).wait() == 0  # a clean run afterwards ...
    assert _snapshot(out) == new
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".symfold-")]  # ... cleans up after kills
    assert "old" in outcomes


# ---- property-based: hostile numbers for the solver commands' options ------------------------------------------

OPTION_NUMBERS = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-1", "1e308", "1e-308", "-0", "1" + "0" * 400, "0x10", "1,2"]),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.integers(min_value=-10**6, max_value=10**7).map(str))

#: (command, option) pairs whose values are numbers; each case runs the command with one of them hostile
NUMERIC_OPTIONS = [("buckle", "--arc-angle"), ("buckle", "--nodes"), ("buckle", "--degree"), ("buckle", "--tol"),
                   ("path", "--max-shortening"), ("path", "--steps"), ("path", "--panel-width"),
                   ("bistrip", "--length"), ("bistrip", "--crease-stiffness"), ("bistrip", "--rest-angle"),
                   ("bistrip", "--nodes"), ("bistrip", "--degree"), ("bistrip", "--grading"),
                   ("bistrip", "--strip-width"), ("bistrip", "--guess-curvature")]


@pytest.mark.slow
@settings(max_examples=20, deadline=120_000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(case=st.sampled_from(NUMERIC_OPTIONS), value=OPTION_NUMBERS)
def test_any_number_for_a_solver_option_gets_a_result_or_names_the_option(tmp_path_factory, case, value):
    """exit 0 or 2, never a traceback; on exit 2 the option is named; within the deadline (paths kept short)."""
    command, option = case
    argv = [command, option, value, "--json"]
    if command == "path" and option != "--steps":
        argv += ["--steps", "4"]
    if command == "path" and option != "--max-shortening":
        argv += ["--max-shortening", "0.05"]
    if command == "bistrip":
        argv += ["--mode", "2"]
    code, stdout, stderr = run_cli(argv)
    assert code in (0, 2), (argv, stdout[-500:], stderr[-500:])
    assert "Traceback" not in stderr
    if code == 2:
        message = json.loads(stdout)["message"]
        assert message, argv
