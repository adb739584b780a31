"""A sweep: one target command, fixed options, and a grid or an explicit list of points (SWEEP.toml).

``target`` names the command (``buckle``, ``path`` or ``bistrip``); ``[options]`` holds the options every point
shares; ``[grid]`` gives a list of values per option and the sweep takes every combination (the first
option varies slowest); ``[[points]]`` lists points explicitly (each merged over ``[options]``), after
the grid's. Option names are the command's long options (``arc-angle`` or ``arc_angle``). ``chain``
(default 8) is how many points of one mesh a task solves in order, in one process (docs/sweeps.md);
``warm_start`` (default true) starts each point of a chain from the one before it, false solves each alone.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import symfold
import symfold.generated
from symfold.errors import SpecError
from symfold.results import Result
from symfold.sweep import targets

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

MAX_POINTS = 100_000
MAX_FILE_BYTES = 1 << 20
DEFAULT_CHAIN = 8
_TOP_KEYS = {"title", "target", "options", "grid", "points", "chain", "warm_start"}


@dataclass(frozen=True)
class SweepPoint(Result):
    """One point: its index in the sweep, its options and the key its result is stored under."""

    index: int
    options: dict
    key: str


@dataclass(frozen=True)
class SweepSpec(Result):
    """A validated sweep: the target, its points in order, the swept option names, the chain length."""

    title: str
    target: str
    points: tuple
    swept: tuple  # options that take more than one value
    chain: int
    base_dir: str | None = None
    warm_start: bool = True  # each point of a chain starts from the one before it


#: option names a sweep file may use for another: ``intervals`` is the documented name of the mesh intervals, kept
#: as ``nodes`` inside (the name every stored point's key was made with, so a store made before stays valid)
OPTION_ALIASES = {"intervals": "nodes"}


def _option_name(name, where: str, target) -> str:
    if not isinstance(name, str):
        raise SpecError(where, f"option names are strings, got {name!r}")
    option = name.replace("-", "_")
    option = OPTION_ALIASES.get(option, option) if OPTION_ALIASES.get(option) in target.OPTIONS else option
    if option not in target.OPTIONS:
        known = {next((a for a, o in OPTION_ALIASES.items() if o == k), k) for k in target.OPTIONS}
        raise SpecError(where, f"unknown option {name!r} of {target.NAME}; known: "
                               f"{', '.join(sorted(o.replace('_', '-') for o in known))}")
    return option


def _value(value, where: str):
    if isinstance(value, bool) or isinstance(value, (int, float, str)):
        return value
    if isinstance(value, dict):  # an inline table (buckle's curve)
        return json.loads(json.dumps(value))
    if isinstance(value, list) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return list(value)  # a vector option given as numbers (force = [N1, N2, N3])
    raise SpecError(where, f"must be a number, string, boolean, list of numbers or table, got {value!r}")


def _options(table, where: str, target) -> dict:
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    options = {}
    for k, v in table.items():
        name = _option_name(k, f"{where}.{k}", target)
        if name in options:
            raise SpecError(f"{where}.{k}", f"the same option as {name!r} given twice (intervals and nodes are one)")
        options[name] = _value(v, f"{where}.{k}")
    return options


def code_version() -> str:
    """sha256 (20 hex digits) of the installed symfold sources and generated/ (a point's key includes it:
    a result is never reused by another version of the code)."""
    if _VERSION:
        return _VERSION[0]
    root = Path(symfold.__file__).resolve().parent
    digest = hashlib.sha256(symfold.__version__.encode())
    for folder in (root, Path(symfold.generated.__file__).resolve().parent):
        for path in sorted(folder.rglob("*.py")):
            digest.update(str(path.relative_to(folder)).encode())
            digest.update(path.read_bytes())
    _VERSION.append(digest.hexdigest()[:20])
    return _VERSION[0]


_VERSION: list = []


def _file_digest(value, base_dir) -> str | None:
    path = Path(value) if base_dir is None or Path(value).is_absolute() else Path(base_dir) / value
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else None
    except OSError:
        return None


def point_key(target: str, options: dict, base_dir=None, chain: int | None = None) -> str:
    """The store key of a point: its target, options (canonical JSON), the content of the files its options
    name (a curve file; not the CSV files inside it), the code version and, for warm-started points, the
    chain length ``chain`` (it decides which points start which)."""
    files = {name: _file_digest(options[name], base_dir) for name in targets.TARGETS[target].FILE_OPTIONS
             if isinstance(options.get(name), str)}
    payload = json.dumps({"target": target, "options": options, "files": files, "code": code_version(),
                          "warm_chain": chain}, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:24]


def parse_sweep(data: dict, base_dir=None) -> SweepSpec:
    """Validate a sweep given as a mapping (as TOML parses it); errors name the field (``grid.mode``)."""
    if not isinstance(data, dict):
        raise SpecError("sweep", "must be a table")
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise SpecError(sorted(unknown)[0], f"unknown key; a sweep has {', '.join(sorted(_TOP_KEYS))}")
    if "target" not in data:
        raise SpecError("target", f"missing required field (one of {', '.join(targets.TARGETS)})")
    name = data["target"]
    if name not in targets.TARGETS:
        raise SpecError("target", f"must be one of {', '.join(targets.TARGETS)}, got {name!r}")
    target = targets.TARGETS[name]
    title = data.get("title", f"{name} sweep")
    if not isinstance(title, str):
        raise SpecError("title", "must be a string")
    chain = data.get("chain", DEFAULT_CHAIN)
    if isinstance(chain, bool) or not isinstance(chain, int) or not 1 <= chain <= 1000:
        raise SpecError("chain", f"must be an integer from 1 to 1000, got {chain!r}")
    warm = data.get("warm_start", True)
    if not isinstance(warm, bool):
        raise SpecError("warm_start", f"must be true or false, got {warm!r}")
    base = _options(data.get("options", {}), "options", target)
    combos = []
    if "grid" in data:
        grid = data["grid"]
        if not isinstance(grid, dict) or not grid:
            raise SpecError("grid", "must be a table of option = [values]")
        names, values = [], []
        for key, listed in grid.items():
            option = _option_name(key, f"grid.{key}", target)
            if option in names:
                raise SpecError(f"grid.{key}", f"the same option as {option!r} given twice (intervals and nodes "
                                               "are one)")
            if not isinstance(listed, list) or not listed:
                raise SpecError(f"grid.{key}", "must be a non-empty list of values")
            names.append(option)
            values.append([_value(v, f"grid.{key}[{k}]") for k, v in enumerate(listed)])
        size = 1
        for listed in values:
            size *= len(listed)
        if size > MAX_POINTS:
            raise SpecError("grid", f"has {size} points; a sweep has at most {MAX_POINTS}")
        combos += [dict(zip(names, combo)) for combo in itertools.product(*values)]
    if "points" in data:
        listed = data["points"]
        if not isinstance(listed, list) or not listed:
            raise SpecError("points", "must be a non-empty list of tables ([[points]])")
        combos += [_options(p, f"points[{k}]", target) for k, p in enumerate(listed)]
    if not combos:
        raise SpecError("grid", "a sweep needs [grid] or [[points]]")
    if len(combos) > MAX_POINTS:
        raise SpecError("points", f"has {len(combos)} points; a sweep has at most {MAX_POINTS}")
    points, seen = [], set()
    for combo in combos:
        options = {**base, **combo}
        key = point_key(name, options, base_dir, chain if warm else None)
        if key in seen:
            continue  # the same point twice is solved and listed once
        seen.add(key)
        points.append(SweepPoint(index=len(points), options=options, key=key))
    swept = tuple(o for o in dict.fromkeys(k for p in points for k in p.options)
                  if len({json.dumps(p.options.get(o), sort_keys=True) for p in points}) > 1)
    return SweepSpec(title=title, target=name, points=tuple(points), swept=swept, chain=chain,
                     base_dir=None if base_dir is None else str(base_dir), warm_start=warm)



def load_sweep(path) -> SweepSpec:
    """Read and validate SWEEP.toml (paths inside, such as a curve file, are relative to its folder)."""
    path = Path(path)
    if not path.is_file():
        raise SpecError("sweep", f"file not found: {path}")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise SpecError("sweep", f"{path.name} is larger than {MAX_FILE_BYTES} bytes")
    try:
        data = tomllib.loads(path.read_text())
    except OSError as error:
        raise SpecError("sweep", f"cannot read {path}: {error.strerror or error}") from None
    except tomllib.TOMLDecodeError as error:
        raise SpecError("sweep", f"{path.name} is not valid TOML: {error}") from None
    return parse_sweep(data, base_dir=path.resolve().parent)
