"""``symfold reproduce`` publishes as ``fold`` does: sections into a staging folder, the summary last, one atomic
exchange. A failure or a SIGKILL at any moment leaves the old or the new output (never a mix), the next run
removes the staging folders of killed runs, and the worker processes die with their parent."""
from __future__ import annotations

import importlib
import json
import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from symfold.cli import main

reproduce_package = importlib.import_module("symfold.reproduce")  # the package, not its function

#: a stand-in for the sections (the real ones take seconds to minutes): writes SECTION/a.txt, b.txt and c.txt
#: with pauses between them, so that a kill can land anywhere in a run; then runs the command line
SCRIPT = textwrap.dedent("""
    import importlib, sys, time, types
    from pathlib import Path
    package = importlib.import_module("symfold.reproduce")

    def section(name, pause):
        def reproduce_section(outdir, show_progress):
            folder = Path(outdir) / name
            folder.mkdir(parents=True, exist_ok=True)
            for item in "abc":
                (folder / f"{item}.txt").write_text(f"{name} {item} {sys.argv[1]}")
                time.sleep(pause)
            return {"title": name, "markdown": f"{name} {sys.argv[1]}", "files": [f"{name}/a.txt"]}
        return types.SimpleNamespace(NAME=name, reproduce_section=reproduce_section)

    package.section_module = lambda name: section(name, float(sys.argv[2]))
    from symfold.cli import main
    sys.exit(main(["reproduce", "--quiet", "--out", sys.argv[3], *sys.argv[4:]]))
""")


def _start(version: str, out: Path, pause: float, *options: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", SCRIPT, version, str(pause), str(out), *options],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)


def _snapshot(folder: Path) -> dict:
    """Every file's bytes (the summaries without their section times, which differ from run to run)."""
    files = {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}
    if "summary.json" in files:
        summary = json.loads(files["summary.json"])
        files["summary.json"] = {name: {k: v for k, v in s.items() if k != "seconds"} for name, s in summary.items()}
    if "summary.md" in files:
        files["summary.md"] = [ln for ln in files["summary.md"].splitlines() if not ln.startswith(b"_Section time")]
    return files


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_a_failing_section_leaves_the_old_output(tmp_path, monkeypatch):
    import types

    out = tmp_path / "out"
    (out / "geometry").mkdir(parents=True)
    (out / "geometry" / "old.txt").write_text("old")
    (out / "summary.md").write_text("old summary")
    old = _snapshot(out)

    def broken(outdir, show_progress):
        (Path(outdir) / "geometry").mkdir()
        (Path(outdir) / "geometry" / "half.txt").write_text("half")
        raise RuntimeError("the section failed")

    monkeypatch.setattr(reproduce_package, "section_module",
                        lambda name: types.SimpleNamespace(NAME=name, reproduce_section=broken))
    with pytest.raises(RuntimeError):
        reproduce_package.reproduce(out, only=["geometry"], show_progress=False, jobs=1)
    assert _snapshot(out) == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging folder left


def test_bad_out_is_refused_before_any_section_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(reproduce_package, "section_module", lambda name: pytest.fail("no work before the check"))
    (tmp_path / "afile").write_text("x")
    monkeypatch.chdir(tmp_path)
    for out in ("afile", "afile/sub", "", "/dev/null", "/proc/zz", "x" * 300, "/".join(["abcdefghi"] * 500)):
        assert main(["reproduce", "--out", out, "--json"]) == 2, out
        assert json.loads(capsys.readouterr().out)["field"] == "--out"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_a_kill_at_any_moment_leaves_the_old_or_the_new_output(tmp_path):
    out = tmp_path / "out"
    assert _start("old", out, 0.0, "--only", "geometry", "--only", "path", "--jobs", "1").wait() == 0
    (out / "mine.txt").write_text("the user's file, kept by every run")
    old = _snapshot(out)
    reference = tmp_path / "reference"
    assert _start("new", reference, 0.0, "--only", "geometry", "--only", "path", "--jobs", "1").wait() == 0
    new = {**_snapshot(reference), "mine.txt": old["mine.txt"]}
    rng = random.Random(30)
    outcomes = set()
    for _ in range(6):
        process = _start("new", out, 0.05, "--only", "geometry", "--only", "path", "--jobs", "1")
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and process.poll() is None and not list(tmp_path.glob(".symfold-stage-*")):
            time.sleep(0.01)  # the run has started writing
        time.sleep(rng.uniform(0.0, 0.4))  # its six files take 0.3 s, then the summary and the exchange
        process.send_signal(signal.SIGKILL)
        process.wait()
        now = _snapshot(out)
        assert now in (old, new), "a kill left a mix of the old and the new output"
        outcomes.add("new" if now == new else "old")
        if now == new:  # the next kill starts from the old output again
            assert _start("old", out, 0.0, "--only", "geometry", "--only", "path", "--jobs", "1").wait() == 0
            assert _snapshot(out) == old
    assert _start("new", out, 0.0, "--only", "geometry", "--only", "path", "--jobs", "1").wait() == 0
    assert _snapshot(out) == new
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "reference"]  # stale staging removed
    assert "old" in outcomes


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the parent-death signal is Linux's")
def test_workers_die_with_their_parent(tmp_path):
    out = tmp_path / "out"
    process = _start("new", out, 5.0, "--only", "geometry", "--only", "path", "--jobs", "2")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(_children(process.pid)) < 2:
        time.sleep(0.1)
    workers = _children(process.pid)
    assert len(workers) >= 2, process.stderr.read() if process.poll() is not None else "no workers started"
    while time.monotonic() < deadline and not list(tmp_path.glob(".symfold-stage-*/*/a.txt")):
        time.sleep(0.1)  # the workers are writing
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    stop = time.monotonic() + 5
    while time.monotonic() < stop and any(_alive(pid) for pid in workers):
        time.sleep(0.05)
    assert not any(_alive(pid) for pid in workers), "worker processes outlived their parent"
    assert not out.exists()  # nothing published
    assert _start("new", out, 0.0, "--only", "geometry", "--jobs", "1").wait() == 0
    assert not list(tmp_path.glob(".symfold-*"))  # the killed run's staging removed by the next run


def test_a_stray_temporary_file_of_a_killed_run_is_not_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / ".symfold-a1b2c3.png").write_bytes(b"")  # what a killed write used to leave
    (out / "mine.txt").write_text("kept")
    assert _start("new", out, 0.0, "--only", "geometry", "--jobs", "1").wait() == 0
    assert sorted(p.name for p in out.iterdir()) == ["geometry", "mine.txt", "summary.json", "summary.md"]


@pytest.mark.slow
def test_the_geometry_section_killed_at_a_random_moment(tmp_path):
    """The real (smallest) section: a SIGKILL while it writes leaves the old output, or the complete new one;
    the next run succeeds and leaves no staging folder (about 3 runs of the section, 15 s each on 2 busy cores)."""
    out = tmp_path / "out"
    command = [sys.executable, "-m", "symfold.cli", "reproduce", "--only", "geometry", "--jobs", "1", "--quiet",
               "--out", str(out)]
    assert subprocess.run(command, capture_output=True).returncode == 0
    (out / "mine.txt").write_text("kept")
    old = _snapshot(out)
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None and not list(tmp_path.glob(".symfold-stage-*")):
        time.sleep(0.02)
    time.sleep(random.Random(30).uniform(0.0, 3.0))
    process.send_signal(signal.SIGKILL)
    process.wait()
    if _snapshot(out) != old:  # the run had published: everything its summary lists is there
        summary = json.loads((out / "summary.json").read_text())
        assert all((out / name).is_file() for name in summary["geometry"]["files"])
        assert (out / "mine.txt").read_text() == "kept"
    assert subprocess.run(command, capture_output=True).returncode == 0
    assert not list(tmp_path.glob(".symfold-*")) and (out / "mine.txt").exists()
