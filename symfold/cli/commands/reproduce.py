"""``symfold reproduce``: the main job — every figure and table of the paper that symfold computes."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.cli.options import output_path
from symfold.errors import SpecError
from symfold.reproduce import SECTIONS, reproduce

NAME = "reproduce"
ORDER = 1
HELP = "reproduce the paper's figures and tables into reproduction/ with a summary.md"
DESCRIPTION = f"""\
Run every reproduction section (one per capability) and write the figures (PNG), data (JSON) and a
summary.md that compares each computed value with the paper. Sections, in order:
  {', '.join(SECTIONS)}

Everything is written into a staging folder beside --out, the summary last, and swapped in with one
atomic rename: after a failure or a kill --out holds the old output or the new one, never a mix (folders
of sections not run this time are kept). The sections are tasks of the engine of `symfold sweep`, by default
on a local cluster of one worker process per usable core (--jobs N: N; --jobs 1: one after another in this
process, with progress bars), whose worker processes die with the command; staging folders of
killed runs are removed by the next run. A bad --out is refused before any section runs (exit 2).
"""


def add_arguments(parser):
    parser.add_argument("--out", type=output_path, default=Path("reproduction"),
                        help="output folder (default: reproduction/)")
    parser.add_argument("--only", action="append", default=None, metavar="SECTION", choices=SECTIONS,
                        help=f"run only this section (repeatable): {', '.join(SECTIONS)}")
    parser.add_argument("--jobs", type=int, default=None, metavar="N",
                        help="sections run at once on the sweep engine's local Dask cluster of N worker processes "
                             "(at most one per section, quietly; default: one per usable core); 1: one after another "
                             "in this process, with progress bars")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")


def run(args) -> int:
    verbose = not args.quiet and not args.json
    if args.jobs is not None and args.jobs < 1:
        raise SpecError("--jobs", f"must be at least 1, got {args.jobs}")
    summary = reproduce(args.out, only=args.only, show_progress=not args.quiet, jobs=args.jobs,
                        log=(lambda line: print(line, flush=True)) if verbose else None)
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        print(f"wrote {Path(args.out) / 'summary.md'}")
    return 0
