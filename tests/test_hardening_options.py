"""Hostile values for the newer surfaces: ``--curve`` files, the fem options and the bistrip options. Each is
refused before any work with exit 2 and the field named (curve.length, --timeout, --steps), never an internal
error, a NumPy/CasADi warning or a solver's banner; property-based cases with hypothesis beside one case per
defect found by fuzzing."""
from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from test_hardening import run_cli  # noqa: E402

from symfold.errors import GeometryError, SolverError, SpecError  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SETTINGS = settings(max_examples=25, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def _refused(argv, field):
    """Exit 2 with ``field`` named in the JSON error and nothing on stderr but the one error line."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, stdout, stderr = run_cli(argv + ["--json"])
    assert code == 2, (argv, stdout[-400:], stderr[-400:])
    payload = json.loads(stdout)
    assert field in (payload.get("field"), payload["message"].split(":")[0]), payload
    assert len(stderr.strip().splitlines()) == 1 and "Traceback" not in stderr, stderr
    return payload["message"]


# ---- --curve files ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, field, words", [
    ('[curve]\ntype = "arc"\ncurvature = 1\nlength = 0\n', "curve.length", "positive"),
    ('[curve]\ntype = "arc"\ncurvature = 1\nlength = 2\nfoo = 1\n', "curve.foo", "unknown key"),
    ('bar = 1\n[curve]\ntype = "arc"\ncurvature = 1\nlength = 2\n', "--curve", "bar: unknown key"),
    ('[curve]\ntype = "arc"\ncurvature = 1e-300\nlength = 1e300\n', "curve.length", "between 1e-09 and 1e+09"),
    ('[curve]\ntype = "sampled"\nfile = "/proc/self/mem"\n', "curve.file", "cannot read"),
    ('[curve]\ntype = "sampled"\npoints = [[0, 0], [1e300, 1e300], [2e300, 1.5e300], [3e300, 1.7e300]]\n',
     "curve.points", "at most 1e+09"),
])
def test_curve_file_errors_name_the_field(tmp_path, text, field, words):
    curve = tmp_path / "curve.toml"
    curve.write_text(text)
    assert words in _refused(["buckle", "--curve", str(curve), "--nodes", "4"], field)


def test_a_curve_file_naming_another_file_never_echoes_its_text(tmp_path):
    secret = tmp_path / "secret"
    secret.write_text("first line\nroot:$6$hash-of-a-password:20228:0:99999:7:::\n")
    curve = tmp_path / "curve.toml"
    curve.write_text(f'[curve]\ntype = "sampled"\nfile = "{secret}"\n')
    message = _refused(["buckle", "--curve", str(curve)], "curve.file")
    assert "line 2, value 1: not a number" in message and "hash-of-a-password" not in message


@pytest.mark.parametrize("command, option", [(["buckle"], "--arc-angle"), (["path"], "--arc-angle"),
                                             (["fem", "buckle"], "--arc-angle"), (["fem", "path"], "--radius")])
def test_arc_options_with_a_curve_are_refused(command, option):
    """They were ignored silently: the curve file sets the arc."""
    value = "90" if option == "--arc-angle" else "3"
    message = _refused(command + ["--curve", str(EXAMPLES / "curve_semicircle_arc.toml"), option, value], option)
    assert "--curve" in message


CURVE_NUMBERS = st.one_of(st.sampled_from([0, -1, 1e-300, 1e300, 1e308, -1e308, math.inf, math.nan, 10**400]),
                          st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**6, 10**6))


def _toml(value) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return repr(value)


@SETTINGS
@given(kind=st.sampled_from(["arc", "curvature", "sampled"]), a=CURVE_NUMBERS, b=CURVE_NUMBERS,
       scale=st.sampled_from([1e-300, 1e-12, 1.0, 1e12, 1e300]))
def test_any_curve_file_gets_a_curve_or_an_error_naming_its_field(tmp_path_factory, kind, a, b, scale):
    """parse, never a warning or an internal error; an error names a field of the curve file."""
    from symfold.mechanics.reference_curve import load_curve

    folder = tmp_path_factory.mktemp("curve")
    if kind == "arc":
        body = f"curvature = {_toml(a)}\nlength = {_toml(b)}\n"
    elif kind == "curvature":
        body = f'curvature = "0.02 + 0*s"\nlength = {_toml(a)}\n'
    else:
        points = [[scale * x, scale * y] for x, y in ((0, 0), (1, 0.4), (2, 0.6), (3, 0.5), (4, 0.1))]
        body = f"points = {json.dumps(points)}\n"
    path = folder / "curve.toml"
    try:
        path.write_text(f'[curve]\ntype = "{kind}"\n{body}')
    except ValueError:  # 10**400 has no TOML spelling here
        return
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            load_curve(path)
        except (SpecError, GeometryError) as error:
            assert error.field and error.field.startswith("curve"), error


# ---- fem options ------------------------------------------------------------------------------------------------
@pytest.fixture
def no_ccx(monkeypatch):
    """ccx replaced by an error: a case that passes every check ends there (status "stub"), none runs ccx."""
    from symfold.fem import run

    def stub():
        raise SolverError("ccx is not run by this test", status="stub")

    monkeypatch.setattr(run, "require_ccx", stub)


@pytest.mark.parametrize("argv, field", [
    (["fem", "buckle", "--timeout", "0"], "--timeout"), (["fem", "buckle", "--timeout", "-1"], "--timeout"),
    (["fem", "buckle", "--timeout", "nan"], "--timeout"), (["fem", "path", "--timeout", "0.001"], "--timeout"),
    (["fem", "buckle", "--threads", "0"], "--threads"), (["fem", "buckle", "--threads", "-1"], "--threads"),
    (["fem", "buckle", "--threads", "1000"], "--threads"), (["fem", "plate", "--poisson", "0.5"], "--poisson"),
    (["fem", "plate", "--poisson", "-1"], "--poisson"), (["fem", "buckle", "--poisson", "0.5"], "--poisson"),
    (["fem", "plate", "--width", "1e308"], "--width"), (["fem", "buckle", "--width", "1e-300"], "--width"),
    (["fem", "buckle", "--thickness", "1e-300"], "--thickness"), (["fem", "buckle", "--radius", "1e300"], "--radius"),
    (["fem", "plate", "--thickness", "1e-300"], "--thickness"),
])
def test_fem_options_are_refused_before_ccx_runs(no_ccx, argv, field):
    _refused(argv + (["--no-compare"] if argv[1] != "plate" else []), field)


def test_fem_curve_reads_buckles_curve_files_and_blames_the_file_for_a_wide_strip(no_ccx, tmp_path):
    from symfold.fem import load_curve

    arc = load_curve(EXAMPLES / "curve_semicircle_arc.toml")
    assert arc.radius == pytest.approx(50.0) and arc.arc_angle_deg == pytest.approx(180.0)
    code, stdout, _ = run_cli(["fem", "buckle", "--curve", str(EXAMPLES / "curve_semicircle_arc.toml"),
                               "--no-compare", "--json"])
    assert code == 2 and json.loads(stdout)["status"] == "stub"  # accepted: it reached ccx
    spec = tmp_path / "spec.toml"
    spec.write_text('[crease]\nlength = 3.14159\n[left.interface]\ntype = "arc"\ncurvature = 1.0\n'
                    '[left.outer]\ntype = "offset"\ndistance = 1.5\n')
    message = _refused(["fem", "buckle", "--curve", str(spec), "--no-compare"], "left.outer.distance")
    assert "radius" in message and "--width" not in message


def test_a_failed_ccx_is_one_line_with_its_log_saved(tmp_path, monkeypatch):
    import os
    import tempfile

    from symfold.fem import run

    ccx = tmp_path / "ccx"
    ccx.write_text("#!/bin/sh\necho 'CalculiX Version 2.20'\nfor k in 1 2 3 4 5 6 7 8; do echo banner $k; done\n"
                   "kill -9 $$\n")
    ccx.chmod(0o755)
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where the log is saved
    with pytest.raises(SolverError) as caught:
        run.run_ccx("*HEADING\n")
    message = str(caught.value)
    assert "killed by SIGKILL" in message and "\n" not in message and "banner" not in message
    saved = Path(message.split("the full log is in ")[1].split(" ")[0])
    assert saved.parent == tmp_path and "banner 8" in saved.read_text()


FEM_VALUES = st.one_of(st.sampled_from(["0", "-1", "nan", "inf", "1e-300", "1e300", "0.001", "0.5", "1000", "-0.99"]),
                       st.floats(allow_nan=False, allow_infinity=False, width=32).map(repr))
#: option: (subcommand, whether a value is accepted)
FEM_RANGES = {"--timeout": ("buckle", lambda v: 1 <= v <= 7 * 24 * 3600),
              "--poisson": ("plate", lambda v: -1 < v < 0.5),
              "--radius": ("buckle", lambda v: 1e-6 <= v <= 1e6),
              "--width": ("plate", lambda v: 0.01 <= v <= 100),
              "--thickness": ("buckle", lambda v: 1e-4 / 3 <= v <= 1 / 12)}


@SETTINGS
@given(option=st.sampled_from(sorted(FEM_RANGES)), value=FEM_VALUES)
def test_any_fem_option_value_is_refused_by_name_or_accepted(no_ccx, option, value):
    command, accepted = FEM_RANGES[option]
    argv = ["fem", command, option, value, "--json"] + (["--no-compare"] if command != "plate" else [])
    code, stdout, stderr = run_cli(argv)
    assert code == 2 and "Traceback" not in stderr, stderr
    payload = json.loads(stdout)
    if accepted(float(value)):
        assert payload.get("status") == "stub", payload  # every check passed: ccx would run
    else:
        assert payload["field"] == option, payload


# ---- bistrip options --------------------------------------------------------------------------------------------
@pytest.fixture
def no_path(monkeypatch):
    """The path tracer replaced by an error: a case that passes every check ends there."""
    from symfold.bistrip import path

    def stub(*args, **kwargs):
        raise SolverError("the path is not traced by this test", status="stub")

    monkeypatch.setattr(path, "trace_bistrip_path", stub)


@pytest.mark.parametrize("argv, field", [
    (["--path", "--steps", "0"], "--steps"), (["--path", "--steps", "-3"], "--steps"),
    (["--path", "--steps", "1000000"], "--steps"), (["--path", "--max-load-factor", "0"], "--max-load-factor"),
    (["--path", "--max-load-factor", "-1"], "--max-load-factor"),
    (["--path", "--max-load-factor", "nan"], "--max-load-factor"),
    (["--path", "--max-load-factor", "inf"], "--max-load-factor"),
    (["--steps", "5"], "--steps"), (["--unload"], "--unload"), (["--switch-branch"], "--switch-branch"),
    (["--max-load-factor", "2"], "--max-load-factor"),
])
def test_bistrip_path_options_are_checked_before_any_work(no_path, argv, field):
    _refused(["bistrip", "--mode", "2"] + argv, field)


@pytest.mark.parametrize("value", ["1e308", "20", "-20", "7.9"])
def test_a_shortening_beyond_the_creases_reach_is_refused(no_path, value):
    message = _refused(["bistrip", "--ends", "pinned", "--shortening", value], "--shortening")
    assert "crease length" in message


@SETTINGS
@given(steps=st.one_of(st.integers(-10, 2000), st.sampled_from([10**6])),
       factor=st.sampled_from(["0", "-1", "nan", "inf", "1e-300", "0.5", "1", "3"]))
def test_any_bistrip_path_options_are_refused_by_name_or_accepted(no_path, steps, factor):
    code, stdout, stderr = run_cli(["bistrip", "--mode", "2", "--path", "--steps", str(steps),
                                    "--max-load-factor", factor, "--json"])
    assert code == 2 and "Traceback" not in stderr
    payload = json.loads(stdout)
    if not 1 <= steps <= 1000:
        assert payload["field"] == "--steps"
    elif not (math.isfinite(float(factor)) and float(factor) > 0):
        assert payload["field"] == "--max-load-factor"
    else:
        assert payload.get("status") == "stub", payload


# ---- output paths -----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("argv, option", [
    (["fold", "{spec}", "--out", "{dir}/" + "x" * 300], "--out"),
    (["fold", "{spec}", "--out", "{dir}/" + "x" * 230], "--out"),  # no room for its staging folder's name
    (["fold", "{spec}", "--out", "{file}"], "--out"),
    (["regenerate", "--out", "/proc/zz"], "--out"),
    (["regenerate", "--out", ""], "--out"),
    (["buckle", "--plot", "/dev/null"], "--plot"),
    (["buckle", "--plot", "{dangling}"], "--plot"),
    (["path", "--plot", "/sys/shape.png"], "--plot"),
    (["bistrip", "--mode", "2", "--plot", ""], "--plot"),
    (["fem", "buckle", "--no-compare", "--plot", "/proc/modes.png"], "--plot"),
    (["fem", "buckle", "--no-compare", "--deck", "{file}/deck.inp"], "--deck"),
    (["fem", "buckle", "--no-compare", "--deck", "{dir}/" + "d/" * 2500 + "deck.inp"], "--deck"),
    (["reproduce", "--out", "{dangling}"], "--out"),
])
def test_every_output_option_is_refused_up_front(no_ccx, tmp_path, monkeypatch, argv, option):
    spec = tmp_path / "spec.toml"
    spec.write_text("title = 'never read'\n")
    (tmp_path / "a_file").write_text("x")
    (tmp_path / "dangling.png").symlink_to(tmp_path / "nowhere")
    monkeypatch.chdir(tmp_path)
    names = {"spec": spec, "dir": tmp_path, "file": tmp_path / "a_file", "dangling": tmp_path / "dangling.png"}
    _refused([a.format(**names) for a in argv], option)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "dangling.png", "spec.toml"]  # nothing written


@pytest.mark.parametrize("curvature, length", [("1e300", "1e-300"), ("1e-300", "1e300")])
def test_fem_curve_numbers_out_of_range_name_the_field(no_ccx, tmp_path, curvature, length):
    curve = tmp_path / "arc.toml"
    curve.write_text(f'type = "arc"\ncurvature = {curvature}\nlength = {length}\n')
    assert "1/R" in _refused(["fem", "buckle", "--curve", str(curve), "--no-compare"], "curve.curvature")


@pytest.mark.parametrize("fails", [True, False])
def test_warnings_are_never_the_only_explanation(monkeypatch, fails):
    """A warning raised on the way to an input error is dropped (the error explains); after a successful run
    each warning is one line naming the command."""
    from symfold.cli.commands import cache as cache_command

    def run(args):
        warnings.warn("overflow encountered in multiply", RuntimeWarning, stacklevel=1)
        if fails:
            raise SpecError("action", "refused")
        return 0

    monkeypatch.setattr(cache_command, "run", run)
    code, _, stderr = run_cli(["cache", "info"])
    lines = stderr.strip().splitlines()
    if fails:
        assert code == 2 and lines == ["symfold cache: error: action: refused"]
    else:
        assert code == 0 and lines == ["symfold cache: warning: RuntimeWarning: overflow encountered in multiply"]


# ---- limits that match cost -------------------------------------------------------------------------------------
def test_the_adaptive_path_mesh_stops_at_the_nodes_maximum():
    """--tol refines 20, 40, 80, 96 and stops there (a 4-step path at 96 intervals: about 30 s of one core), where
    it used to refine to 320 intervals; --nodes refuses a finer mesh than the refinement reaches."""
    from symfold.mechanics import path

    meshes = [path.DEFAULT_INTERVALS]
    while path.refined_mesh(meshes[-1]) is not None:
        meshes.append(path.refined_mesh(meshes[-1]))
    assert meshes == [20, 40, 80, 96] and path.MAX_INTERVALS == path.MAX_FIXED_INTERVALS == 96
    _refused(["path", "--nodes", "97"], "--intervals")


@pytest.mark.parametrize("argv, field", [
    (["fem", "buckle", "--no-compare", "--mesh", "100,100"], "--mesh"),  # 10000 elements per strip (200000 before)
    (["fem", "path", "--no-compare", "--mesh", "8,1000"], "--mesh"),
    (["fem", "plate", "--mesh", "100,100"], "--mesh"),
])
def test_fem_meshes_are_bounded_by_their_cost(no_ccx, argv, field):
    """At most 6000 elements per strip or plate (16 x 256 took 39 s of one core): refused before ccx runs."""
    assert "at most 6000 elements" in _refused(argv, field)


def test_a_fem_mesh_at_the_limit_passes_the_checks(no_ccx):
    code, stdout, _ = run_cli(["fem", "buckle", "--no-compare", "--mesh", "20,300", "--json"])
    assert code == 2 and json.loads(stdout).get("status") == "stub", stdout


@pytest.mark.parametrize("argv, field, words", [
    (["--intervals", "641"], "--intervals", "from 4 to 640"), (["--nodes", "3"], "--intervals", "from 4 to 640"),
    (["--degree", "10"], "--degree", "from 1 to 9"), (["--degree", "0"], "--degree", "from 1 to 9"),
    (["--nodes", "356", "--degree", "9"], "--intervals", "above 3200"),
    (["--nodes", "641", "--path"], "--intervals", "from 4 to 640"),
    (["--mode", "5", "--intervals", "400", "--degree", "9"], "--intervals", "above 3200"),
])
def test_bistrip_meshes_are_bounded_by_their_cost(no_path, argv, field, words):
    """--intervals 4-640, --degree 1-9, intervals x degree at most 3200 (one solve about 45 s of one core)."""
    assert words in _refused(["bistrip"] + argv, field)


def test_bistrip_meshes_at_the_limit_pass_the_checks(no_path):
    from symfold.cli.options import check_bistrip_mesh

    for nodes, degree in ((640, 5), (355, 9), (None, 9), (640, None), (4, 1)):
        check_bistrip_mesh(nodes, degree)
    code, stdout, _ = run_cli(["bistrip", "--mode", "2", "--path", "--nodes", "355", "--degree", "9", "--json"])
    assert code == 2 and json.loads(stdout).get("status") == "stub", stdout


# ---- a closed standard output -----------------------------------------------------------------------------------
@pytest.mark.parametrize("argv", [["cache", "info", "--json"], ["bistrip", "--steps", "3", "--json"]],
                         ids=["succeeds", "fails"])
def test_a_closed_pipe_ends_quietly(argv):
    """`symfold ... --json | head -c 1`: the reader gone before the command writes, it exits 141 (128 + SIGPIPE)
    with nothing on stderr, whether the command succeeded or failed."""
    import os
    import subprocess
    import sys

    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run([sys.executable, "-m", "symfold.cli", *argv], stdout=write_end, stderr=subprocess.PIPE,
                              text=True, timeout=120, cwd=ROOT)
    finally:
        os.close(write_end)
    assert done.returncode == 141 and done.stderr == "", (done.returncode, done.stderr[-400:])
