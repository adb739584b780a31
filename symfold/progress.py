"""Progress bars on standard error (so ``--json`` output on standard output stays clean)."""
from __future__ import annotations

import sys

from tqdm import tqdm


class _Bar(tqdm):
    """tqdm without its monitor thread (a process with no other thread can fork: symfold.forked)."""

    monitor_interval = 0


def progress(iterable=None, *, total=None, desc=None, enabled=True):
    """A tqdm bar on stderr; silent when ``enabled`` is false or stderr is not wanted."""
    return _Bar(iterable, total=total, desc=desc, file=sys.stderr, disable=not enabled,
                leave=False, dynamic_ncols=True)
