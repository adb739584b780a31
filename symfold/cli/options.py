"""Checks of command-line values shared by several commands (the library checks everything else)."""
from __future__ import annotations

from pathlib import Path

from symfold.errors import SpecError


def check_png(path: Path | None, option: str) -> None:
    """A figure path must name a .png file (or be absent)."""
    if path is not None and Path(path).suffix.lower() != ".png":
        raise SpecError(option, f"must name a .png file, got {str(path)!r}")
