"""Running CalculiX (``ccx``): found on PATH, run in a temporary folder with a timeout, failures explained.

Nothing is written where the user asked for output: the deck and every file ccx writes live in a
temporary folder that is removed afterwards; the texts of the .dat, .frd and the log are returned.
"""
from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from symfold import validate
from symfold.errors import SolverError

JOB = "symfold"
DEFAULT_TIMEOUT_S = 900.0
#: ccx threads: on 2 cores two gain 6-16 % alone and run 3-9x slower while another process holds a core
#: (benchmarks/bench_fem_threads.py; docs/fem.md, Run times)
DEFAULT_THREADS = 1
#: the longest run allowed (a week) and the shortest (ccx needs about half a second to start)
TIMEOUT_RANGE_S = (1.0, 7 * 24 * 3600.0)
INSTALL_HINT = "install CalculiX, e.g. `apt-get install calculix-ccx`, so that `ccx` is on PATH"


def check_run_options(timeout_s, threads) -> tuple[float, int]:
    """(timeout, threads) checked: a timeout in TIMEOUT_RANGE_S seconds, 1 to the usable cores threads (None:
    DEFAULT_THREADS); SpecError naming ``timeout`` or ``threads``."""
    low, high = TIMEOUT_RANGE_S
    timeout_s = validate.number(timeout_s, "timeout", low=low, high=high)
    return timeout_s, DEFAULT_THREADS if threads is None else validate.threads(threads)


def find_ccx() -> str | None:
    """The ccx executable on PATH, or None."""
    return shutil.which("ccx")


def require_ccx() -> str:
    """The ccx executable, or a SolverError that says how to install it."""
    path = find_ccx()
    if path is None:
        raise SolverError("CalculiX (ccx) is not on PATH", status="ccx_not_found", hint=INSTALL_HINT)
    return path


@dataclass(frozen=True)
class CcxOutput:
    """What one ccx run left behind: the .dat and .frd texts, the console log, the wall time."""

    dat: str
    frd: str
    log: str
    wall_time_s: float
    version: str | None
    threads: int

    def log_tail(self, lines: int = 15) -> str:
        return tail(self.log, lines)


def tail(text: str, lines: int = 15) -> str:
    kept = [ln for ln in text.splitlines() if ln.strip()]
    return "\n".join(kept[-lines:])


def run_ccx(deck_text: str, timeout_s: float = DEFAULT_TIMEOUT_S, threads: int | None = None,
            on_line=None) -> CcxOutput:
    """Run ccx on ``deck_text`` in a temporary folder; SolverError if it fails, times out or errs.

    ``on_line`` (optional) is called with every line ccx prints, as it prints it (progress bars).
    """
    timeout_s, threads = check_run_options(timeout_s, threads)
    executable = require_ccx()
    env = dict(os.environ)
    env.update({"OMP_NUM_THREADS": str(threads), "CCX_NPROC_EQUATION_SOLVER": str(threads),
                "CCX_NPROC_STIFFNESS": str(threads), "CCX_NPROC_RESULTS": str(threads)})
    with tempfile.TemporaryDirectory(prefix="symfold-ccx-") as folder:
        folder = Path(folder)
        (folder / f"{JOB}.inp").write_text(deck_text)
        start = time.perf_counter()
        process = subprocess.Popen([executable, "-i", JOB], cwd=folder, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True, start_new_session=True)
        expired = threading.Event()

        def kill():
            expired.set()
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)

        watchdog = threading.Timer(timeout_s, kill)
        watchdog.start()
        lines = []
        try:
            for line in process.stdout:
                lines.append(line)
                if on_line is not None:
                    on_line(line)
            process.wait()
        finally:
            watchdog.cancel()
        log = "".join(lines)
        if expired.is_set():
            saved = save_log(log, "timeout")
            raise SolverError(f"ccx did not finish within {timeout_s:g} s and was stopped; the full log is in {saved}",
                              status="timeout", hint="a coarser --mesh or a longer --timeout")
        wall = time.perf_counter() - start
        dat = _read(folder / f"{JOB}.dat")
        frd = _read(folder / f"{JOB}.frd")
    log = log or ""
    errors = [ln.strip() for ln in log.splitlines() if "*ERROR" in ln]
    if process.returncode != 0 or errors or "Job finished" not in log:
        status = _status(log, process.returncode)
        saved = save_log(log, status)
        raise SolverError(f"ccx failed: {_cause(errors, process.returncode)}; the full log is in {saved}",
                          status=status, hint=_hint(status))
    match = re.search(r"Version\s+([0-9][0-9.]*[0-9])", log)
    return CcxOutput(dat=dat, frd=frd, log=log, wall_time_s=wall, version=match.group(1) if match else None,
                     threads=threads)


def _cause(errors: list[str], code: int) -> str:
    """One line: ccx's first error message, else how it ended."""
    if errors:
        return " ".join(errors[0].split())[:200]
    if code < 0:
        try:
            return f"ccx was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"ccx was killed by signal {-code}"
    if code != 0:
        return f"ccx exited with code {code} without an error message"
    return "ccx stopped before its end (no 'Job finished')"


def save_log(log: str, status: str) -> str:
    """Write a failed run's console log to a file in the temporary folder; its path (or a note)."""
    try:
        fd, name = tempfile.mkstemp(prefix=f"symfold-ccx-{status}-", suffix=".log")
        with os.fdopen(fd, "w") as handle:
            handle.write(log)
        return name
    except OSError:
        return "(could not be saved)"


def _read(path: Path) -> str:
    return path.read_text(errors="replace") if path.exists() else ""


def _status(log: str, code: int) -> str:
    text = log.lower()
    if "increment size smaller than minimum" in text or "too many cutbacks" in text:
        return "ccx_no_convergence"
    if "nonpositive jacobian" in text:
        return "ccx_bad_element"
    if "*error" in text:
        return "ccx_error"
    return f"ccx_exit_{code}"


def _hint(status: str) -> str | None:
    return {"ccx_no_convergence": "a smaller --max-shortening, more --increments or a finer mesh",
            "ccx_bad_element": "check --width against --radius (the strip must not reach the arc's centre)"}.get(status)
