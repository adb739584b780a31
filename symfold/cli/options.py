"""Checks of command-line values shared by several commands (the library checks everything else)."""
from __future__ import annotations

import argparse
from pathlib import Path

from symfold.atomic import check_output
from symfold.errors import SpecError

#: the output options of every command, by destination: what each must name (checked before any work)
OUTPUT_OPTIONS = {"out": "folder", "plot": "png", "html": "file", "deck": "file", "pdf": "file"}


def output_path(text: str) -> Path:
    """argparse type of an output option: a path, never the empty string (which Path would read as ".")."""
    if not str(text).strip():
        raise argparse.ArgumentTypeError("must name a file or folder, got an empty string")
    return Path(text)


def check_png(path: Path | None, option: str) -> None:
    """A figure path must name a .png file that can be written (or be absent); checked before any work."""
    if path is None:
        return
    if Path(path).is_dir():
        raise SpecError(option, f"{path} is a folder; give a file name ending in .png")
    if Path(path).suffix.lower() != ".png":
        raise SpecError(option, f"must name a .png file, got {str(path)!r}")
    check_output(path, option)


def check_outputs(args, parser) -> None:
    """Every output option a command was given (--out, --plot, --html, --deck, --pdf as paths) refused up
    front when it cannot be written, naming the option (exit 2, before any work)."""
    options = {action.dest: action.option_strings[-1] for action in parser._actions if action.option_strings}
    for dest, kind in OUTPUT_OPTIONS.items():
        value = getattr(args, dest, None)
        if not isinstance(value, (str, Path)):
            continue  # absent, or a flag of the same name
        option = options.get(dest, f"--{dest}")
        if kind == "png":
            check_png(value, option)
        else:
            check_output(value, option, folder=kind == "folder")
