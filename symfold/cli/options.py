"""Checks of command-line values shared by several commands (the library checks everything else)."""
from __future__ import annotations

from pathlib import Path

from symfold.atomic import check_output
from symfold.errors import SpecError


def check_png(path: Path | None, option: str) -> None:
    """A figure path must name a .png file that can be written (or be absent); checked before any work."""
    if path is None:
        return
    if Path(path).is_dir():
        raise SpecError(option, f"{path} is a folder; give a file name ending in .png")
    if Path(path).suffix.lower() != ".png":
        raise SpecError(option, f"must name a .png file, got {str(path)!r}")
    check_output(path, option)


def check_html(path: Path | None, option: str = "--html") -> None:
    """An interactive page's path must name a .html file that can be written (or be absent); checked first."""
    if path is None:
        return
    if Path(path).is_dir():
        raise SpecError(option, f"{path} is a folder; give a file name ending in .html")
    if Path(path).suffix.lower() not in (".html", ".htm"):
        raise SpecError(option, f"must name a .html file, got {str(path)!r}")
    check_output(path, option)
