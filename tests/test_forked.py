"""symfold.forked: a job in a child process returns its value, re-raises its error, honours a deadline,
and runs in this process where forking is not possible or not wanted."""
import os
import threading
import time
from pathlib import Path

import pytest

from symfold import forked
from symfold.errors import OutputError, SolverError

HELICAL = Path(__file__).resolve().parents[1] / "examples" / "helical_crease.toml"

# the forked children on one worker, one after another (deadlines are measured; conftest.py: --dist loadgroup)
pytestmark = [pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork on this platform"),
              pytest.mark.xdist_group("forked")]


def test_the_result_comes_from_a_child_process():
    job = forked.start(lambda: (os.getpid(), [1.5, "x"]), fork=True)
    assert job.forked
    pid, value = job.result()
    assert pid != os.getpid() and value == [1.5, "x"]
    with pytest.raises(RuntimeError, match="already taken"):
        job.result()


def test_the_childs_exception_is_raised_here_with_its_type():
    def fail():
        raise OutputError("--out", "cannot write here")

    with pytest.raises(OutputError, match="cannot write here") as caught:
        forked.start(fail, fork=True).result()
    assert caught.value.field == "--out"

    def diverge():
        raise SolverError("IPOPT did not converge", status="Maximum_Iterations_Exceeded", iterations=300)

    with pytest.raises(SolverError) as caught:
        forked.start(diverge, fork=True).result()
    assert caught.value.status == "Maximum_Iterations_Exceeded" and caught.value.iterations == 300

    class Unpicklable(Exception):
        def __init__(self, a, b):
            super().__init__(f"{a} {b}")

    def odd():
        raise Unpicklable(1, 2)

    with pytest.raises(RuntimeError, match="Unpicklable"):
        forked.start(odd, fork=True).result()


def test_a_child_that_outlives_its_deadline_is_killed():
    job = forked.start(lambda: time.sleep(30), fork=True)
    pid = job._pid
    begin = time.monotonic()
    with pytest.raises(TimeoutError):
        job.result(timeout=0.3)
    assert time.monotonic() - begin < 5
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # reaped, gone


def test_without_fork_the_job_runs_here_when_asked(monkeypatch):
    calls = []
    job = forked.start(lambda: calls.append(os.getpid()) or "done", fork=False)
    assert not job.forked and calls == []
    assert job.result() == "done" and calls == [os.getpid()]
    monkeypatch.setenv("SYMFOLD_FORK", "off")
    assert not forked.can_fork() and not forked.can_fork(parallel=False)


def test_no_fork_while_another_thread_runs():
    release = threading.Event()
    thread = threading.Thread(target=release.wait)
    thread.start()
    try:
        assert not forked.can_fork(parallel=False)
    finally:
        release.set()
        thread.join()
    assert forked.can_fork(parallel=False) == (os.environ.get("SYMFOLD_FORK", "on") != "off")


def test_a_child_that_dies_is_reported_and_the_figure_drawn_here(tmp_path, monkeypatch):
    """A child killed (or crashed in native code) sends nothing: ChildLost; fold then draws the PNG itself."""
    import signal

    from symfold.geometry import figures, pipeline

    with pytest.raises(forked.ChildLost):
        forked.start(lambda: os.kill(os.getpid(), signal.SIGKILL), fork=True).result()
    original = figures.plot_configurations
    parent = os.getpid()

    def crash_in_child(*args, **kwargs):
        if os.getpid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
        original(*args, **kwargs)

    monkeypatch.setattr(figures, "plot_configurations", crash_in_child)
    written = pipeline.write_results(pipeline.fold_spec(HELICAL), tmp_path / "out")
    assert (tmp_path / "out" / pipeline.FIGURE).stat().st_size > 10_000 and len(written) == 4 * 5 + 1


def test_a_failing_figure_leaves_no_output(tmp_path, monkeypatch):
    """fold's PNG is drawn in a child (a second core) while the files are written: its failure is the
    command's failure, and --out is left as it was."""
    from symfold.geometry import figures, pipeline

    results = pipeline.fold_spec(HELICAL)

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(figures, "plot_configurations", broken)
    out = tmp_path / "out"
    with pytest.raises(OutputError, match="No space left"):
        pipeline.write_results(results, out)
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".symfold-")]

