"""Write output files so that a failure never leaves a half-written file behind."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path


def write_atomically(path, writer) -> Path:
    """Call ``writer(temporary_path)`` in the target folder, then move the file into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        writer(Path(tmp))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; the result is an ordinary file
        shutil.move(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
