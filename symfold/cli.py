"""The ``symfold`` command line: one sub-command per module in ``symfold/commands``.

A command module defines ``NAME``, ``HELP`` (one line), ``DESCRIPTION`` (the --help text),
``add_arguments(parser)`` and ``run(args) -> int``. Every command gets ``--json``.
"""
from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys

from symfold.errors import SymfoldError


def command_modules():
    """The command modules, in the order of their ``ORDER`` attribute."""
    import symfold.commands as package

    modules = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"symfold.commands.{info.name}")
        if hasattr(module, "NAME") and hasattr(module, "run"):
            modules.append(module)
    return sorted(modules, key=lambda m: (getattr(m, "ORDER", 100), m.NAME))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="symfold",
        description="Geometry and mechanics of non-Euclidean curved-crease origami "
        "(SymPy derivations -> CasADi functions -> collocation + IPOPT).",
    )
    from symfold import __version__

    parser.add_argument("--version", action="version", version=f"symfold {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in command_modules():
        p = sub.add_parser(module.NAME, help=module.HELP, description=getattr(module, "DESCRIPTION", module.HELP),
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("--json", action="store_true", help="print the result as JSON on standard output")
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_module", None):
        parser.print_help()
        return 2
    try:
        return int(args._module.run(args) or 0)
    except SymfoldError as error:
        if getattr(args, "json", False):
            payload = {"error": type(error).__name__, "message": str(error)}
            for key in ("field", "station", "status", "iterations"):
                if getattr(error, key, None) is not None:
                    payload[key] = getattr(error, key)
            print(json.dumps(payload, indent=2))
        print(f"symfold {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
