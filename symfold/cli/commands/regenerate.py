"""``symfold regenerate``: emit generated/ from derivations/, or check that it is in sync."""
from __future__ import annotations

import json
import sys

from symfold.cli.options import output_path

NAME = "regenerate"
ORDER = 0
HELP = "emit generated/ from the SymPy derivations (or --check that it is up to date)"
DESCRIPTION = """\
Run every derivation in derivations/ and emit it as readable, CSE'd Python that builds CasADi SX
functions, one module per derivation, plus generated/MANIFEST.json (derivation hashes, tool
versions, signatures, operation counts).

With --check nothing is written: the command prints a diff of every stale file and exits 1 if
generated/ differs from what the derivations give now (the test suite runs the same check).
"""


def add_arguments(parser):
    parser.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 with a diff if stale")
    parser.add_argument("--out", type=output_path, default=None,
                        help="folder to write or check (default: the installed generated/)")


def run(args) -> int:
    from symfold import codegen

    directory = args.out or codegen.generated_dir()
    files = codegen.generate_all()
    if args.check:
        problems = codegen.check(directory, files)
        if args.json:
            print(json.dumps({"directory": str(directory), "in_sync": not problems, "stale": len(problems)}, indent=2))
        for problem in problems:
            sys.stderr.write(problem + ("\n" if not problem.endswith("\n") else ""))
        if problems:
            print(f"generated/ is stale ({len(problems)} file(s)); run `symfold regenerate`", file=sys.stderr)
            return 1
        if not args.json:
            print(f"generated/ is in sync with derivations/ ({len(files)} files)")
        return 0
    changed = codegen.write_all(directory, files)
    if args.json:
        print(json.dumps({"directory": str(directory), "changed": changed}, indent=2))
    else:
        print(f"wrote {len(changed)} changed file(s) to {directory}: {', '.join(changed) or 'none'}")
    return 0
