"""Readers of TOML tables (as ``tomllib`` parses them): each checks one field and names it in its SpecError."""
from __future__ import annotations

import csv
import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from symfold import validate
from symfold.errors import GeometryError, SpecError

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

__all__ = ["check_keys", "renamed", "number", "integer", "string", "array", "arclength", "read_csv", "read_toml",
           "points", "with_field"]


def field_name(where: str, key: str) -> str:
    """The dotted name of ``key`` inside the table at ``where`` (``left.outer`` + ``distance``)."""
    return f"{where}.{key}" if where else key


def check_keys(table: dict, allowed: set[str], required: set[str], where: str):
    """The table has only ``allowed`` keys and every ``required`` one."""
    if not isinstance(table, dict):
        raise SpecError(where, f"must be a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise SpecError(f"{where}.{key}" if where else key,
                            f"unknown key (allowed here: {', '.join(sorted(allowed))})")
    for key in sorted(required):
        if key not in table:
            raise SpecError(f"{where}.{key}" if where else key, "missing required field")


def renamed(table, key, old, where) -> str:
    """The key a table spells a field with: ``key``, or ``old``, its earlier name (still read; docs/spec.md), not
    both (SpecError naming the old one)."""
    if key in table and old in table:
        raise SpecError(field_name(where, old), f"give {key} or its old name {old}, not both")
    return old if old in table else key


def number(table, key, where, default=None, positive=False, nonnegative=False):
    """A finite number at ``table[key]`` (``default`` if absent; required when the default is None)."""
    name = field_name(where, key)
    if key not in table:
        if default is None:
            raise SpecError(name, "missing required field")
        return default
    value = table[key]
    if not isinstance(value, (int, float)):
        raise SpecError(name, f"must be a number, got {type(value).__name__} {value!r}")
    return validate.number(value, name, positive=positive, nonnegative=nonnegative)


def integer(table, key, where, default, minimum):
    """An integer of at least ``minimum`` at ``table[key]`` (``default`` if absent)."""
    name = field_name(where, key)
    if key not in table:
        return default
    return validate.integer(table[key], name, low=minimum)


def string(table, key, where, choices=None, default=None):
    name = field_name(where, key)
    if key not in table:
        if default is None:
            raise SpecError(name, "missing required field")
        return default
    value = table[key]
    if not isinstance(value, str):
        raise SpecError(name, f"must be a string, got {type(value).__name__} {value!r}")
    if choices is not None and value not in choices:
        raise SpecError(name, f"must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
    return value


def arclength(table, where, length):
    """The optional ``arclength`` samples of a table (None if absent): increasing from 0 to ``length``."""
    if "arclength" not in table:
        return None
    name = field_name(where, "arclength")
    stations = array(table["arclength"], name, min_rows=4)
    if not np.all(np.diff(stations) > 0) or abs(stations[0]) > 1e-12 * length \
            or abs(stations[-1] - length) > 1e-9 * length:
        raise SpecError(name, f"must increase from 0 to {field_name(where, 'length')}")
    return stations


def array(value, name, columns=None, min_rows=2):
    """A finite float array from a TOML list (of numbers, or of rows of ``columns`` numbers)."""
    if not isinstance(value, list):
        raise SpecError(name, f"must be a list, got {type(value).__name__}")
    fast = _plain(value, columns)
    if fast is not None and fast.shape[0] >= min_rows and len(value) <= MAX_CSV_POINTS:
        return fast
    for i, row in enumerate(value):
        items = row if columns is not None else [row]
        if columns is not None and (not isinstance(row, list) or len(row) != columns):
            raise SpecError(f"{name}[{i}]", f"must be a list of {columns} numbers, got {row!r}")
        for item in items:
            if isinstance(item, bool) or not isinstance(item, (int, float)):
                raise SpecError(f"{name}[{i}]", f"must contain numbers only, got {item!r}")
            validate.number(item, f"{name}[{i}]")
    if len(value) > MAX_CSV_POINTS:
        raise SpecError(name, f"{len(value)} entries; at most {MAX_CSV_POINTS}")
    array = np.asarray(value, dtype=float)
    if array.shape[0] < min_rows:
        raise SpecError(name, f"needs at least {min_rows} entries, got {array.shape[0]}")
    return array


def _plain(value: list, columns):
    """The float array of a list of plain ints and floats (rows: lists of ``columns`` of them), all finite; None
    for anything else (``array`` then checks item by item and names the one at fault)."""
    number = (int, float)
    if columns is None:
        plain = all(type(item) in number for item in value)
    else:
        plain = all(type(row) is list and len(row) == columns and all(type(item) in number for item in row)
                    for row in value)
    if not plain:
        return None
    try:
        out = np.asarray(value, dtype=float)
    except OverflowError:
        return None
    return out if np.all(np.isfinite(out)) else None


#: Largest CSV of points read (bytes): far more points than any crease needs.
MAX_CSV_BYTES = 20_000_000
MAX_CSV_POINTS = 100_000


def _delimiter(line: str) -> str | None:
    """The separator of a data line: semicolon (then commas may be decimal commas), comma, tab, or None for
    runs of spaces."""
    for separator in (";", ",", "\t"):
        if separator in line:
            return separator
    return None


def read_csv(path: Path, columns: int, name: str) -> np.ndarray:
    """Rows of ``columns`` numbers from a text file of points, one per line, separated by commas (or
    semicolons, tabs, spaces); an optional first line of column names; ``#`` comments and blank lines."""
    path = Path(path)
    if not path.exists():
        raise SpecError(name, f"file not found: {path}")
    if path.is_dir():
        raise SpecError(name, f"{path} is a folder, not a file of points")
    if not path.is_file():
        raise SpecError(name, f"{path} is not a regular file (a device or a pipe?)")
    size = path.stat().st_size
    if size > MAX_CSV_BYTES:
        raise SpecError(name, f"{path.name} has {size} bytes; at most {MAX_CSV_BYTES} are read")
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise SpecError(name, f"cannot read {path}: {error.strerror or error}") from None
    if b"\0" in raw:
        raise SpecError(name, f"{path.name} is not text (it holds NUL bytes: binary, or UTF-16?); save it as UTF-8 "
                              "text with one point per line")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise SpecError(name, f"{path.name} is not UTF-8 text (byte {error.start}); save it as UTF-8") from None
    rows, header_seen = [], False
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        separator = _delimiter(stripped)
        cells = [c.strip() for c in (next(csv.reader([stripped], delimiter=separator)) if separator
                                     else stripped.split())]
        cells = [c for c in cells if c]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows and not header_seen:
                header_seen = True  # a first line of column names
                continue
            column = next(k for k, c in enumerate(cells, start=1) if not _is_number(c))
            bad = cells[column - 1]
            hint = " (decimal commas are not read: use a decimal point)" if separator == ";" and "," in bad else ""
            # the file's text is not echoed: the path may name a file the user did not write
            raise SpecError(name, f"{path.name} line {number}, value {column}: not a number{hint}") from None
        if len(values) != columns:
            raise SpecError(name, f"{path.name} line {number}: expected {columns} numbers, got {len(values)}")
        if not all(math.isfinite(v) for v in values):
            raise SpecError(name, f"{path.name} line {number}: a number is not finite")
        rows.append(values)
        if len(rows) > MAX_CSV_POINTS:
            raise SpecError(name, f"{path.name}: more than {MAX_CSV_POINTS} points")
    if len(rows) < 4:
        raise SpecError(name, f"{path.name}: needs at least 4 points of {columns} numbers, found {len(rows)}")
    return np.asarray(rows, dtype=float)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def points(table, where, columns, base_dir):
    has_points, has_file = "points" in table, "file" in table
    if has_points == has_file:
        raise SpecError(f"{where}.points", "give exactly one of 'points' (inline list) or 'file' (CSV path)")
    if has_points:
        return array(table["points"], f"{where}.points", columns=columns, min_rows=4), f"{where}.points"
    file = string(table, "file", where)
    path = Path(file)
    if not path.is_absolute():
        path = (base_dir or Path.cwd()) / path
    return read_csv(path, columns, f"{where}.file"), f"{where}.file"


def with_field(where: str, build: Callable):
    """Run a curve constructor, re-raising its GeometryError with the spec's field path."""
    try:
        return build()
    except GeometryError as error:
        text = str(error)
        prefix = []
        if error.field:
            prefix.append(error.field)
        if error.station is not None:
            prefix.append(f"at s = {error.station:.6g}")
        if prefix and text.startswith(" ".join(prefix) + ": "):
            text = text[len(" ".join(prefix)) + 2:]
        sub = error.field
        if sub and "." in sub:
            field_name = sub
        elif not sub or sub in ("arc", "rays") or where.endswith("." + sub):
            field_name = where
        else:
            field_name = f"{where}.{sub}"
        raise GeometryError(text, station=error.station, field=field_name) from None


#: Largest spec file read (bytes); inline point lists included.
MAX_SPEC_BYTES = 20_000_000


def read_toml(path, field: str = "spec", max_bytes: int = MAX_SPEC_BYTES) -> dict:
    """The table of a TOML file, or a SpecError naming ``field`` saying why it cannot be read (missing, a folder,
    not UTF-8, not TOML, more than ``max_bytes``): the one reader of fold specs and curve files."""
    path = Path(path)
    if not path.exists():
        raise SpecError(field, f"file not found: {path}")
    if not path.is_file():
        raise SpecError(field, f"{path} is not a regular file")
    if path.stat().st_size > max_bytes:
        raise SpecError(field, f"{path.name} has {path.stat().st_size} bytes; at most {max_bytes} are read")
    try:
        return tomllib.loads(path.read_bytes().decode("utf-8-sig"))
    except OSError as error:
        raise SpecError(field, f"cannot read {path}: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise SpecError(field, f"{path.name} is not UTF-8 text (byte {error.start})") from None
    except tomllib.TOMLDecodeError as error:
        raise SpecError(field, f"{path.name} is not valid TOML: {error}") from None
    except (ValueError, RecursionError, MemoryError) as error:  # e.g. an integer of more than 4300 digits
        raise SpecError(field, f"{path.name} cannot be read as TOML: {str(error)[:200]}") from None
