"""Sweeps: one command over a grid or list of options, built once per mesh, solved many times, on Dask.

``symfold.sweep(SWEEP.toml or a mapping, out=DIR)`` (this module is callable; also
:func:`run_sweep`) solves every point missing from ``DIR``'s store (:mod:`symfold.sweep.store`) —
serially (``workers=0``), on a local Dask cluster (default: the usable cores) or on an existing one
(``scheduler=ADDRESS``) — then writes the table (``results.csv``, ``results.jsonl``: a row per point with
its inputs, outputs, error bars, solver status, error and time), ``sweep.json`` and one PNG per output
against each numeric swept option. A point that fails is a row with its error (docs/sweeps.md).
"""
from __future__ import annotations

import json
import sys
import time
import types
from dataclasses import dataclass
from pathlib import Path

from symfold import validate
from symfold.atomic import check_output, write_atomically
from symfold.results import Result, jsonable
from symfold.sweep import engine, targets
from symfold.sweep.plots import plot_sweep
from symfold.sweep.spec import SweepSpec, code_version, load_sweep, parse_sweep
from symfold.sweep.store import Store, write_table

__all__ = ["SweepResult", "SweepSpec", "load_sweep", "parse_sweep", "run_sweep", "code_version"]


@dataclass(frozen=True)
class SweepResult(Result):
    """The rows of a sweep (in its order) and how they were obtained."""

    title: str
    target: str
    out: str
    rows: tuple
    swept: tuple
    points: int
    computed: int  # solved in this run (the others were in the store)
    failed: int
    workers: int  # 0: serial in this process
    scheduler: str | None
    code_version: str
    wall_time_s: float
    files: tuple  # written into ``out``


def run_sweep(sweep, out, workers: int | None = None, scheduler: str | None = None, progress=None,
              figures: bool = True) -> SweepResult:
    """Solve ``sweep`` (a SWEEP.toml path, a mapping as TOML parses it, or a SweepSpec) into the folder ``out``.

    ``workers`` 0 runs serially in this process, None a LocalCluster on the usable cores, n > 0 one of n
    workers; ``scheduler`` an existing Dask cluster's address. ``progress(n)`` is called per finished point.
    """
    start = time.perf_counter()
    spec = sweep if isinstance(sweep, SweepSpec) else parse_sweep(sweep) if isinstance(sweep, dict) \
        else load_sweep(sweep)
    if workers is not None:
        validate.integer(workers, "workers", low=0, high=1024, what="a number of workers")
    out = check_output(Path(out), "--out", folder=True)
    store = Store(out)
    run = engine.execute(spec, store, workers=workers, scheduler=scheduler, progress=progress)
    rows = []
    for point in spec.points:
        record = store.get(point.key) or run.get("lost", {}).get(point.key)
        if record is None:  # written by a worker and then lost: an error row, never a missing one
            record = {"key": point.key, "index": point.index, "inputs": point.options, "outputs": {},
                      "errors": {}, "status": "missing", "error": "the point's record was not stored"}
        record = dict(record, index=point.index)
        rows.append({k: record.get(k) for k in ("index", "key", "inputs", "outputs", "errors", "status",
                                                  "tolerance_met", "error", "time_s")})
    files = [p.name for p in write_table(out, rows)]
    if figures:
        files += plot_sweep(rows, spec.swept, targets.TARGETS[spec.target].OUTPUTS, out)
    result = SweepResult(title=spec.title, target=spec.target, out=str(out), rows=tuple(rows), swept=spec.swept,
                         points=len(rows), computed=run["computed"], failed=sum(r["error"] is not None for r in rows),
                         workers=run["workers"], scheduler=run["scheduler"], code_version=code_version(),
                         wall_time_s=time.perf_counter() - start, files=tuple(files) + ("sweep.json",))
    summary = {k: v for k, v in jsonable(result).items() if k != "rows"}
    write_atomically(out / "sweep.json", lambda tmp: Path(tmp).write_text(json.dumps(summary, indent=2)),
                     field="--out")
    return result


class _CallableModule(types.ModuleType):
    """``symfold.sweep(...)`` is :func:`run_sweep` (the package and its entry point share the name)."""

    def __call__(self, *args, **kwargs):
        return run_sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
