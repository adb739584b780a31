"""The sweep's store: one JSON record per finished point, ``DIR/points/<key>.json``, written atomically.

The key hashes the point's target, options and the code version (:func:`symfold.sweep.spec.point_key`),
so a rerun finds what is done, a killed run leaves only whole records, and another version of the
code never reuses a result. The table (``results.csv``, ``results.jsonl``) is rebuilt from the store in
the sweep's order, one row per point, so no row is lost or duplicated whatever the runs before.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

from symfold.atomic import write_atomically
from symfold.results import jsonable

MAX_RECORD_BYTES = 1 << 20


class Store:
    """Finished points under ``folder/points``."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.points = self.folder / "points"

    def path(self, key: str) -> Path:
        return self.points / f"{key}.json"

    def get(self, key: str) -> dict | None:
        """The record of ``key``, or None if absent or unreadable (then it is computed again)."""
        path = self.path(key)
        try:
            if not path.is_file() or path.stat().st_size > MAX_RECORD_BYTES:
                return None
            record = json.loads(path.read_text())
        except (OSError, ValueError):
            return None
        return record if isinstance(record, dict) and record.get("key") == key else None

    def put(self, record: dict) -> None:
        text = json.dumps(jsonable(record), sort_keys=True)
        write_atomically(self.path(record["key"]), lambda tmp: Path(tmp).write_text(text), field="--out")


def columns(rows: list[dict]) -> list[str]:
    """index, the inputs, the outputs and their error bars, status, error, time (first-seen order)."""
    names = ["index", "key"]
    for group in ("inputs", "outputs", "errors"):
        for row in rows:
            names += [k for k in row.get(group, {}) if k not in names]
    return names + ["status", "tolerance_met", "error", "time_s"]


def flat(row: dict) -> dict:
    """One row as a flat mapping (tables given as options appear as their JSON text)."""
    out = {"index": row["index"], "key": row["key"]}
    for group in ("inputs", "outputs", "errors"):
        for name, value in row.get(group, {}).items():
            out[name] = json.dumps(value, sort_keys=True) if isinstance(value, (dict, list)) else value
    out.update({k: row.get(k) for k in ("status", "tolerance_met", "error", "time_s")})
    return out


def write_table(folder, rows: list[dict]) -> tuple[Path, Path]:
    """results.csv and results.jsonl in ``folder`` (atomically), one row per point."""
    folder = Path(folder)
    names = columns(rows)

    def write_csv(tmp):
        with open(tmp, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=names, extrasaction="ignore")
            writer.writeheader()
            for row in rows:
                writer.writerow({k: ("" if v is None else v) for k, v in flat(row).items()})

    lines = "".join(json.dumps(jsonable(row), sort_keys=True) + "\n" for row in rows)
    csv_path = write_atomically(folder / "results.csv", write_csv, field="--out")
    jsonl_path = write_atomically(folder / "results.jsonl", lambda tmp: Path(tmp).write_text(lines), field="--out")
    return csv_path, jsonl_path
