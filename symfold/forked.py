"""Work in a forked child process: a second core for an independent job, or a deadline for one that may hang.

``job = start(function)`` forks where that is safe (Linux: macOS's system libraries do not survive a
fork; more than one core; no other thread in this process; ``SYMFOLD_FORK`` not ``off``) and runs
``function()`` in the child; ``job.result()`` waits for it and returns its (pickled) return value or
re-raises its exception. Elsewhere the job
runs in this process when its result is asked for, so a caller never depends on forking. The child
leaves with ``os._exit`` (no exit handlers, no ``finally`` of the parent's stack) and is killed with
its parent on Linux, so an interrupted command leaves no process behind.
"""
from __future__ import annotations

import ctypes
import os
import pickle
import select
import signal
import sys
import threading
import time


class ChildLost(RuntimeError):
    """The child process ended without sending a result (killed, or crashed in native code)."""


def can_fork(parallel: bool = True) -> bool:
    """True where :func:`start` forks (see the module docstring); ``parallel`` False drops the
    second-core condition (a child for its deadline, not for speed)."""
    return (hasattr(os, "fork") and sys.platform.startswith("linux")
            and (not parallel or (os.cpu_count() or 1) > 1) and threading.active_count() == 1
            and os.environ.get("SYMFOLD_FORK", "on").lower() not in ("off", "0", "no", "false"))


def _die_with_parent() -> None:
    """Linux: SIGKILL this child when its parent dies (best effort; elsewhere nothing)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


class Job:
    """One ``function()`` run in a child process (or, without fork, here when its result is asked for)."""

    def __init__(self, function, fork: bool | None = None):
        self._function = function
        self._pid = None
        self._pipe = None
        self._done = False
        self.forked = bool(can_fork() if fork is None else fork)
        if self.forked:
            self._fork()

    def _fork(self):
        read, write = os.pipe()
        parent = os.getpid()
        pid = os.fork()
        if pid == 0:  # the child: run, send the outcome, leave without the parent's handlers
            status = 0
            try:
                os.close(read)
                _die_with_parent()
                if os.getppid() != parent:  # the parent died before the line above
                    raise SystemExit
                try:
                    payload = pickle.dumps(("ok", self._function()))
                except BaseException as error:  # noqa: BLE001 - re-raised in the parent
                    try:
                        payload = pickle.dumps(("error", error))
                        pickle.loads(payload)
                    except Exception:  # an exception that does not survive pickling: its text
                        payload = pickle.dumps(("error", RuntimeError(repr(error))))
                with os.fdopen(write, "wb") as pipe:
                    pipe.write(payload)
            except BaseException:  # noqa: BLE001 - never return into the parent's stack
                status = 1
            finally:
                os._exit(status)
        os.close(write)
        self._pid, self._pipe = pid, os.fdopen(read, "rb")

    def result(self, timeout: float | None = None):
        """The function's return value (its exception re-raised); TimeoutError, with the child killed,
        if it outlives ``timeout`` seconds."""
        if self._done:
            raise RuntimeError("the job's result was already taken")
        self._done = True
        if self._pid is None:
            return self._function()
        chunks = []
        end = None if timeout is None else time.monotonic() + timeout
        try:
            while True:
                remaining = None if end is None else end - time.monotonic()
                if remaining is not None and (remaining <= 0 or not select.select([self._pipe], [], [],
                                                                                  remaining)[0]):
                    self.cancel()
                    raise TimeoutError(f"the job outlived {timeout:g} s")
                chunk = os.read(self._pipe.fileno(), 1 << 20)
                if not chunk:
                    break
                chunks.append(chunk)
        finally:
            self._close()
        if not chunks:
            raise ChildLost("the child process ended without a result")
        kind, value = pickle.loads(b"".join(chunks))
        if kind == "error":
            raise value
        return value

    def cancel(self) -> None:
        """Kill the child (if any) and reap it; the job then has no result."""
        self._done = True
        if self._pid is not None:
            try:
                os.kill(self._pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self._close()

    def _close(self):
        if self._pipe is not None:
            self._pipe.close()
            self._pipe = None
        if self._pid is not None:
            os.waitpid(self._pid, 0)
            self._pid = None


def start(function, fork: bool | None = None) -> Job:
    """Start ``function()`` in a child process where :func:`can_fork` (or ``fork`` says so)."""
    return Job(function, fork)


__all__ = ["ChildLost", "Job", "can_fork", "start"]
