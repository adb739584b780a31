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

from symfold.errors import SolverError

JOB = "symfold"
DEFAULT_TIMEOUT_S = 900.0
#: ccx threads: on 2 cores two gain 6-16 % alone and run 3-9x slower while another process holds a core
#: (benchmarks/bench_fem_threads.py; docs/fem.md, Run times)
DEFAULT_THREADS = 1
INSTALL_HINT = "install CalculiX, e.g. `apt-get install calculix-ccx`, so that `ccx` is on PATH"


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
    executable = require_ccx()
    threads = DEFAULT_THREADS if threads is None else max(1, int(threads))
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
            raise SolverError(f"ccx did not finish within {timeout_s:g} s; last output:\n{tail(log)}",
                              status="timeout", hint="a coarser --mesh or a longer --timeout")
        wall = time.perf_counter() - start
        dat = _read(folder / f"{JOB}.dat")
        frd = _read(folder / f"{JOB}.frd")
    log = log or ""
    errors = [ln.strip() for ln in log.splitlines() if "*ERROR" in ln]
    if process.returncode != 0 or errors or "Job finished" not in log:
        status = _status(log, process.returncode)
        raise SolverError(f"ccx failed (exit code {process.returncode}); last output:\n{tail(log)}", status=status,
                          hint=_hint(status))
    match = re.search(r"Version\s+([0-9][0-9.]*[0-9])", log)
    return CcxOutput(dat=dat, frd=frd, log=log, wall_time_s=wall, version=match.group(1) if match else None,
                     threads=threads)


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
