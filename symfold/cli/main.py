"""The ``symfold`` command line: one sub-command per module in ``symfold/cli/commands``.

A command module defines ``NAME``, ``HELP`` (one line), ``DESCRIPTION`` (the --help text),
``add_arguments(parser)`` and ``run(args) -> int``, and optionally ``OPTION_FIELDS`` ({library
field: option}) for errors whose field is not simply the option's name. Every command gets
``--json``. Errors a user can cause (bad options included) exit with code 2 and name the option at
fault; with ``--json`` they are also printed as a JSON object on standard output. When standard output
is a pipe whose reader has stopped (``symfold buckle --json | head -c 1``), the command ends quietly with
exit code 141 (128 + SIGPIPE, what a shell reports for a program the signal ended), whether the work
succeeded or failed: no traceback, no message.
"""
from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import pkgutil
import re
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

import symfold.cli.commands as package
from symfold import __version__
from symfold.cli.options import check_outputs
from symfold.errors import SpecError, SymfoldError

#: a value that argparse would take for an option because it starts with "-": -5, -0.2,3,1, -inf, -1e-3
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)

#: the commands whose process loads OpenBLAS (NumPy's and SciPy's copies) with one thread, unless the user set
#: OPENBLAS_NUM_THREADS: their dense linear algebra is small (3 x 3 frames, one collocation interval's block), so
#: a pool of threads only spins; on 2 cores it cost ``symfold bistrip`` 0.13-0.2 s of CPU, a sixth of a load,
#: with the same output to the last digit (docs/performance.md)
SINGLE_THREADED_BLAS = frozenset({"bistrip"})


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are SpecErrors naming the option (not a usage message and exit)."""

    def error(self, message):
        match = re.match(r"argument ([^:]+): (.*)", message, flags=re.S)
        if match:
            raise SpecError(match.group(1).split("/")[-1], match.group(2))
        match = re.match(r"the following arguments are required: (.*)", message)
        if match:
            raise SpecError(match.group(1).split(",")[0].strip(), "missing required option")
        raise SpecError(self.prog.split()[-1], message)


def command_modules():
    """The command modules, in the order of their ``ORDER`` attribute."""
    modules = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"symfold.cli.commands.{info.name}")
        if hasattr(module, "NAME") and hasattr(module, "run"):
            modules.append(module)
    return sorted(modules, key=lambda m: (getattr(m, "ORDER", 100), m.NAME))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="symfold",
        description="Geometry and mechanics of non-Euclidean curved-crease origami "
        "(SymPy derivations -> CasADi functions -> collocation + IPOPT).",
    )

    parser.add_argument("--version", action="version", version=f"symfold {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in command_modules():
        p = sub.add_parser(module.NAME, help=module.HELP, description=getattr(module, "DESCRIPTION", module.HELP),
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("--json", action="store_true", help="print the result as JSON on standard output")
        module.add_arguments(p)
        p.set_defaults(_module=module, _parser=p)
    return parser


def _join_negative_values(argv: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """``--force -5,3,1`` -> ``--force=-5,3,1``: a value starting with "-" is not taken for an option."""
    takes_value = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                takes_value |= {o for a in sub._actions if a.nargs != 0 for o in a.option_strings}
    out, k = [], 0
    while k < len(argv):
        token = argv[k]
        if token in takes_value and k + 1 < len(argv) and _NEGATIVE_VALUE.match(argv[k + 1]):
            out.append(f"{token}={argv[k + 1]}")
            k += 2
            continue
        out.append(token)
        k += 1
    return out


def _as_option(error: SymfoldError, module, parser) -> SymfoldError:
    """The error with its field renamed to the command-line option it came from (``nodes`` -> ``--nodes``)."""
    field = getattr(error, "field", None)
    if not isinstance(error, SpecError) or not field or field.startswith("-") or parser is None:
        return error
    options = dict(getattr(module, "OPTION_FIELDS", {}))
    files = set()  # options naming an input file (--curve): a field inside it stays named (curve.length)
    for action in parser._actions:  # the sub-command's own options, by destination
        if action.option_strings:
            options.setdefault(action.dest, action.option_strings[-1])
            if action.type is Path:
                files.add(action.option_strings[-1])
    head = field.split(".")[0].split("[")[0]
    option = options.get(field) or options.get(head)
    if option is None:
        return error
    if option in files and field != head:
        return error  # a field inside the file (curve.length), named as a fold spec's fields are
    message = str(error)
    if message.startswith(field + ": "):
        message = message[len(field) + 2:]
    return SpecError(option, message)


def _report(error: SymfoldError, command: str, as_json: bool) -> None:
    if as_json:
        payload = {"error": type(error).__name__, "message": str(error)}
        for key in ("field", "station", "status", "iterations"):
            if getattr(error, key, None) is not None:
                payload[key] = getattr(error, key)
        print(json.dumps(payload, indent=2))
    print(f"symfold {command}: error: {error}", file=sys.stderr)


def _save_traceback(command: str):
    """Write the current exception's traceback to a file in the temporary folder; its path (or a note)."""
    try:
        fd, name = tempfile.mkstemp(prefix=f"symfold-{command}-crash-{time.strftime('%Y%m%d-%H%M%S')}-",
                                    suffix=".txt")
        with os.fdopen(fd, "w") as handle:
            handle.write(f"symfold {' '.join(sys.argv[1:])}\n\n")
            traceback.print_exc(file=handle)
        return name
    except OSError:
        return "(could not be saved)"


#: the exit code of a command whose standard output was closed by its reader (128 + SIGPIPE)
BROKEN_PIPE_EXIT = 141


def main(argv=None) -> int:
    """Run one command; its exit code (0, 2 for a user's error, 1 for a bug, 130 interrupted, 141 broken pipe)."""
    try:
        code = _main(argv)
        sys.stdout.flush()  # inside the guard: a closed pipe fails here, not at the interpreter's exit
        return code
    except BrokenPipeError:
        # the reader stopped: later writes (and the interpreter's final flush) go nowhere instead of failing
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
        return BROKEN_PIPE_EXIT


def _main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    with _blas_threads(next((a for a in argv if not a.startswith("-")), "")):
        return _parse_and_dispatch(argv)


@contextlib.contextmanager
def _blas_threads(command: str):
    """OPENBLAS_NUM_THREADS=1 while one of ``SINGLE_THREADED_BLAS`` runs (read when NumPy and SciPy load their
    OpenBLAS, which happens inside: building the parser imports NumPy), then the environment as it was."""
    if command not in SINGLE_THREADED_BLAS or "OPENBLAS_NUM_THREADS" in os.environ:
        yield
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    try:
        yield
    finally:
        os.environ.pop("OPENBLAS_NUM_THREADS", None)


def _parse_and_dispatch(argv: list[str]) -> int:
    parser = build_parser()
    argv = _join_negative_values(argv, parser)
    try:
        args = parser.parse_args(argv)
    except SpecError as error:
        command = next((a for a in argv if not a.startswith("-")), "")
        _report(error, command or "", "--json" in argv)
        return 2
    if not getattr(args, "_module", None):
        parser.print_help()
        return 2
    # warnings (NumPy's, SciPy's) are never the only explanation: dropped when an error explains the failure,
    # printed as one line each after a successful run
    with warnings.catch_warnings(record=True) as caught:
        code = _dispatch(args)
    if code == 0:
        for line in dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught):
            print(f"symfold {args.command}: warning: {line}", file=sys.stderr)
    return code


def _dispatch(args) -> int:
    """Run the command; errors reported (exit 2 for a user's, 1 for a bug), never a raw traceback."""
    try:
        check_outputs(args, args._parser)  # every output option, before any work
        return int(args._module.run(args) or 0)
    except SymfoldError as raised:
        _report(_as_option(raised, args._module, args._parser), args.command, getattr(args, "json", False))
        return 2
    except KeyboardInterrupt:
        print(f"symfold {args.command}: interrupted (nothing was published half-written)", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the output was piped into a program that stopped reading: main() ends quietly
        raise
    except Exception as error:  # noqa: BLE001 - the top-level guard: a one-line message, never a raw traceback
        saved = _save_traceback(args.command)
        print(f"symfold {args.command}: internal error: {type(error).__name__}: {str(error)[:300]} "
              f"(this is a bug in symfold; the traceback is in {saved})", file=sys.stderr)
        if getattr(args, "json", False):
            print(json.dumps({"error": "InternalError", "type": type(error).__name__, "message": str(error)[:300],
                              "traceback_file": str(saved)}, indent=2))
        return 1


if __name__ == "__main__":
    sys.exit(main())
