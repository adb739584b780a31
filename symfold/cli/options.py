"""Checks of command-line values shared by several commands (the library checks everything else)."""
from __future__ import annotations

import argparse
from pathlib import Path

from symfold import validate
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


#: --path options of `symfold bistrip` (refused without --path) and the range of --steps
BISTRIP_PATH_OPTIONS = {"steps": "--steps", "max_load_factor": "--max-load-factor", "unload": "--unload",
                        "switch_branch": "--switch-branch"}
BISTRIP_STEPS_RANGE = (1, 1000)
#: --intervals and --degree of `symfold bistrip`, and the most collocation work (intervals x degree) one solve may
#: take: measured on mode 3 (CPU time of one core, wall about 5x on the shared 2-core machine), degree 5 at 40,
#: 80, 160, 320 intervals 1.7, 3.2, 6.8, 17 s (0.16-0.68 GB), degree 9 at 80 intervals 7.1 s: the time follows
#: intervals x degree (order about 1.3 at the top), so 3200 (640 x 5, 355 x 9) is about 45 s (docs/bistrip.md)
BISTRIP_NODES_RANGE = (4, 640)
BISTRIP_DEGREE_RANGE = (1, 9)
BISTRIP_MAX_WORK = 3200
BISTRIP_DEFAULT_MESH = (40, 5)  # (nodes, degree) when the option and the preset give none (presets: at most 40)


def check_bistrip_options(args) -> None:
    """The options of `symfold bistrip` that the solvers check only late, checked before any work: the --path
    options given without --path, --steps and --max-load-factor out of their range."""
    check_bistrip_mesh(args.nodes, args.degree)
    if not args.path:
        given = [option for dest, option in BISTRIP_PATH_OPTIONS.items() if getattr(args, dest, None) not in
                 (None, False)]
        if given:
            raise SpecError(given[0], "belongs to --path (the force-displacement path); add --path or leave it out")
        return
    if args.steps is not None:
        validate.integer(args.steps, "--steps", low=BISTRIP_STEPS_RANGE[0], high=BISTRIP_STEPS_RANGE[1],
                         what="a number of steps")
    if args.max_load_factor is not None:
        validate.number(args.max_load_factor, "--max-load-factor", positive=True)


def check_bistrip_mesh(nodes, degree) -> None:
    """--intervals and --degree of `symfold bistrip` within their ranges and their product within BISTRIP_MAX_WORK
    (one solve within about a minute of one core), before any work."""
    if nodes is not None:
        validate.integer(nodes, "--intervals", low=BISTRIP_NODES_RANGE[0], high=BISTRIP_NODES_RANGE[1],
                         what="a number of collocation intervals")
    if degree is not None:
        validate.integer(degree, "--degree", low=BISTRIP_DEGREE_RANGE[0], high=BISTRIP_DEGREE_RANGE[1],
                         what="a collocation degree")
    if nodes is not None or degree is not None:
        intervals = BISTRIP_DEFAULT_MESH[0] if nodes is None else nodes
        points = BISTRIP_DEFAULT_MESH[1] if degree is None else degree
        if intervals * points > BISTRIP_MAX_WORK:
            raise SpecError("--intervals" if nodes is not None else "--degree",
                            f"{intervals} intervals x degree {points} = {intervals * points} is above "
                            f"{BISTRIP_MAX_WORK} (640 x 5, 355 x 9: one solve about 45 s of one core); a coarser "
                            "mesh or a lower degree, or --tol to refine only as far as needed")


def arc_angle_option(args) -> float:
    """--arc-angle of `buckle` and `path`: refused beside --curve (the curve file sets the arc), else its value
    or 180 degrees."""
    if args.arc_angle is not None and args.curve is not None:
        raise SpecError("--arc-angle", "does not apply with --curve (the curve file sets the curve); give one of them")
    return 180.0 if args.arc_angle is None else args.arc_angle


def check_html(path: Path | None, option: str = "--html") -> None:
    """An interactive page's path must name a .html file that can be written (or be absent); checked first."""
    if path is None:
        return
    if Path(path).is_dir():
        raise SpecError(option, f"{path} is a folder; give a file name ending in .html")
    if Path(path).suffix.lower() not in (".html", ".htm"):
        raise SpecError(option, f"must name a .html file, got {str(path)!r}")
    check_output(path, option)
