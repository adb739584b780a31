"""The ``symfold`` command line: one sub-command per module in ``symfold/cli/commands``.

A command module defines ``NAME``, ``HELP`` (one line), ``DESCRIPTION`` (the --help text),
``add_arguments(parser)`` and ``run(args) -> int``, and optionally ``OPTION_FIELDS`` ({library
field: option}) for errors whose field is not simply the option's name. Every command gets
``--json``. Errors a user can cause exit with code 2 and name the option at fault.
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
    import symfold.cli.commands as package

    modules = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"symfold.cli.commands.{info.name}")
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
        p.set_defaults(_module=module, _parser=p)
    return parser


def _as_option(error: SymfoldError, module, parser) -> SymfoldError:
    """The error with its field renamed to the command-line option it came from (``nodes`` -> ``--nodes``)."""
    from symfold.errors import SpecError

    field = getattr(error, "field", None)
    if not isinstance(error, SpecError) or not field or field.startswith("-"):
        return error
    options = dict(getattr(module, "OPTION_FIELDS", {}))
    for action in parser._actions:  # the sub-command's own options, by destination
        if action.option_strings:
            options.setdefault(action.dest, action.option_strings[-1])
    head = field.split(".")[0].split("[")[0]
    option = options.get(field) or options.get(head)
    if option is None:
        return error
    message = str(error)
    if message.startswith(field + ": "):
        message = message[len(field) + 2:]
    return SpecError(option, message)


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_module", None):
        parser.print_help()
        return 2
    try:
        return int(args._module.run(args) or 0)
    except SymfoldError as raised:
        error = _as_option(raised, args._module, args._parser)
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
