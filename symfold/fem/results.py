"""Reading CalculiX results: buckling factors (.dat), nodal result blocks (.frd), *NODE PRINT tables (.dat)."""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from symfold.errors import SolverError


def buckling_factors(dat: str) -> np.ndarray:
    """The buckling factors listed under 'B U C K L I N G   F A C T O R   O U T P U T', in mode order."""
    marker = "B U C K L I N G   F A C T O R   O U T P U T"
    if marker not in dat:
        raise SolverError("the .dat file has no buckling factors", status="ccx_no_buckling_output")
    values = []
    for line in dat.split(marker, 1)[1].splitlines():
        fields = line.split()
        if len(fields) == 2 and fields[0].isdigit():
            values.append(float(fields[1]))
        elif values and line.strip() and not fields[0].isdigit():
            break
    return np.array(values)


@dataclass(frozen=True)
class FrdBlock:
    """One nodal result block of a .frd file: e.g. DISP of buckling mode k (value = its factor)."""

    name: str
    value: float
    step: int
    node_ids: np.ndarray
    values: np.ndarray  # (nodes, components)

    def by_node(self, ids) -> np.ndarray:
        """The rows for the given node ids (in that order)."""
        position = {int(n): k for k, n in enumerate(self.node_ids)}
        try:
            return self.values[[position[int(n)] for n in ids]]
        except KeyError as missing:
            raise SolverError(f"node {missing} has no {self.name} result in the .frd file",
                              status="ccx_missing_result") from None


def frd_blocks(frd: str, name: str = "DISP") -> list:
    """Every nodal result block called ``name`` (short ASCII format: node I10, values E12.5)."""
    blocks, current, reading = [], None, False
    for line in frd.splitlines():
        if line.startswith("  100C"):
            value = float(line[12:24])
            current = {"value": value, "step": int(line[58:63]) if len(line) >= 63 and line[58:63].strip() else 0,
                       "ids": [], "rows": []}
            reading = False
        elif line.startswith(" -4") and current is not None:
            reading = line.split()[1] == name
        elif line.startswith(" -1") and reading:
            current["ids"].append(int(line[3:13]))
            body = line[13:]
            current["rows"].append([float(body[12 * k:12 * k + 12]) for k in range(len(body) // 12)])
        elif line.startswith(" -3") and current is not None:
            if reading and current["ids"]:
                width = min(len(r) for r in current["rows"])
                blocks.append(FrdBlock(name=name, value=current["value"], step=current["step"],
                                       node_ids=np.array(current["ids"]),
                                       values=np.array([r[:width] for r in current["rows"]])))
            current, reading = None, False
    return blocks


_HEADER = re.compile(r"^\s*(total\s+)?(?P<what>[a-z ]+?)\s+\((?P<comps>[^)]*)\)\s+for set\s+(?P<set>\S+)"
                     r"\s+and time\s+(?P<time>\S+)")


@dataclass(frozen=True)
class PrintTable:
    """One *NODE PRINT table of the .dat file at one time: per-node rows or the set's total."""

    quantity: str  # "displacement", "force", ... (singular: totals and per-node tables alike)
    set_name: str
    time: float
    total: bool
    node_ids: np.ndarray
    values: np.ndarray


def node_print_tables(dat: str) -> list:
    """Every *NODE PRINT table in the .dat text, in file order."""
    tables, lines, k = [], dat.splitlines(), 0
    while k < len(lines):
        match = _HEADER.match(lines[k])
        k += 1
        if not match:
            continue
        total = bool(match.group(1))
        rows = []
        while k < len(lines) and not lines[k].strip():
            k += 1
        while k < len(lines) and lines[k].strip() and not _HEADER.match(lines[k]):
            rows.append([float(v) for v in lines[k].split()])
            k += 1
        if total:
            ids, values = np.zeros(0, dtype=int), np.array(rows[:1])
        else:
            ids, values = np.array([int(r[0]) for r in rows]), np.array([r[1:] for r in rows])
        tables.append(PrintTable(quantity=match.group("what").strip().rstrip("s"), set_name=match.group("set"),
                                 time=float(match.group("time")), total=total, node_ids=ids, values=values))
    return tables


def history(tables, quantity: str, set_name: str, total: bool) -> tuple:
    """(times, values) of one quantity of one set over the increments (the last table per time)."""
    chosen = {}
    for t in tables:
        if t.quantity == quantity.rstrip("s") and t.set_name.upper() == set_name.upper() and t.total == total:
            chosen[t.time] = t
    times = np.array(sorted(chosen))
    if total:
        return times, np.array([chosen[t].values[0] for t in times]).reshape(len(times), -1)
    return times, np.array([chosen[t].values for t in times])
