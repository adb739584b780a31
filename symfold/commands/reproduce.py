"""``symfold reproduce``: the main job — every figure and table of the paper that symfold computes."""
from __future__ import annotations

import json
import time
from pathlib import Path

NAME = "reproduce"
ORDER = 1
HELP = "reproduce the paper's figures and tables into reproduction/ with a summary.md"
DESCRIPTION = """\
Run every reproduction section (one per capability: geometry, buckling, bistrip, ...) and write
the figures (PNG), data (JSON) and a summary.md that compares each computed value with the paper.
Sections come from the command modules that define reproduce_section(); they run in order.
"""


def add_arguments(parser):
    parser.add_argument("--out", type=Path, default=Path("reproduction"), help="output folder (default: reproduction/)")
    parser.add_argument("--only", action="append", default=None, help="run only this section (repeatable)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")


def sections():
    from symfold.cli import command_modules

    return [m for m in command_modules() if hasattr(m, "reproduce_section")]


def run(args) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    chosen = [m for m in sections() if not args.only or m.NAME in args.only]
    for module in chosen:
        start = time.perf_counter()
        if not args.quiet and not args.json:
            print(f"[reproduce] {module.NAME} ...", flush=True)
        section = module.reproduce_section(out, show_progress=not args.quiet)
        section["seconds"] = round(time.perf_counter() - start, 2)
        section.setdefault("name", module.NAME)
        results.append(section)
        if not args.quiet and not args.json:
            print(f"[reproduce] {module.NAME} done in {section['seconds']} s", flush=True)
    lines = ["# symfold reproduction", "",
             "Every number below is computed by this run; the paper's values are quoted beside them.", ""]
    for section in results:
        lines += [f"## {section['title']}", "", section["markdown"].rstrip(), "",
                  f"_Section time: {section['seconds']} s._", ""]
    (out / "summary.md").write_text("\n".join(lines))
    summary = {s["name"]: {k: v for k, v in s.items() if k != "markdown"} for s in results}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    if args.json:
        print(json.dumps(summary, indent=2, default=str))
    else:
        print(f"wrote {out / 'summary.md'}")
    return 0
