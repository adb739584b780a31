"""``symfold reproduce``: every figure and table of the paper that symfold computes, one section per capability.

Each section module defines ``NAME`` and ``reproduce_section(outdir, show_progress) -> dict`` with
``title``, ``markdown`` and ``files``; :func:`reproduce` runs the chosen ones in order and writes
``summary.md`` and ``summary.json``.

The output is published as ``fold`` publishes (symfold.atomic): every section is written into a staging
folder beside ``out``, the summary last, and the whole is exchanged with ``out`` in one rename, so that a
kill at any moment leaves the old or the new result (never a mix); the staging folders of killed runs are
removed by the next run. The sections run on the sweep engine's local Dask cluster (one worker per usable
core by default), whose worker processes die with their parent (a parent-death signal on Linux), or with
``jobs`` 1 one after another in this process.
"""
from __future__ import annotations

import importlib
import importlib.util
import json
import shutil
import time
from pathlib import Path

from symfold import atomic
from symfold.errors import SpecError
from symfold.validate import usable_cores  # the cores the default --jobs uses

#: The sections, in the order they run and appear in the summary.
SECTIONS = ("geometry", "buckling", "path", "bistrip", "fem")
#: The order in which worker processes start them: longest first, so that the workers finish close together
#: (section times in their workers on a 2-core machine: bistrip 10 s, path 8.6 s, buckling 7.6 s, fem 5.9 s,
#: geometry 1.2 s; two workers split them bistrip + fem + geometry against path + buckling, the best split)
START_ORDER = ("bistrip", "path", "buckling", "fem", "geometry")


def paper_values(section: str) -> dict:
    """The paper's printed values for one section, quoted in docs/paper_values.json (never typed into the
    library); empty when the file is not there (an installed wheel without the docs)."""
    path = Path(__file__).resolve().parents[2] / "docs" / "paper_values.json"
    try:
        return dict(json.loads(path.read_text())[section])
    except (OSError, KeyError, ValueError, TypeError):
        return {}


def section_module(name: str):
    """The module of one section (imported on first use)."""
    if name not in SECTIONS:
        raise SpecError("only", f"unknown section {name!r} (sections: {', '.join(SECTIONS)})")
    return importlib.import_module(f"symfold.reproduce.{name}")


def _timed(reproduce_section, name: str, out: str, show_progress: bool) -> dict:
    """``reproduce_section(out)``, timed (a top-level function, so that an engine worker can run it)."""
    start = time.perf_counter()
    section = reproduce_section(Path(out), show_progress=show_progress)
    section["seconds"] = round(time.perf_counter() - start, 2)
    section.setdefault("name", name)
    return section


def reproduce(out="reproduction", only=None, show_progress: bool = True, log=None, jobs: int | None = None) -> dict:
    """Run the sections (all, or those named in ``only``) into ``out``; returns {name: section result}.

    The sections are tasks of the sweep engine (:func:`symfold.sweep.engine.run_tasks`): by default (``jobs``
    None) at once on a local Dask cluster of one worker process per usable core (at most one per section),
    which die with this process (one after another here if Dask distributed is not installed); ``jobs`` 1: one
    after another in this process, with progress bars. ``log``, if given, is called with a line of text as each
    section starts and ends.
    """
    chosen = list(SECTIONS) if not only else list(dict.fromkeys(only))
    for name in chosen:
        section_module(name)  # every name is checked before any work
    out = atomic.check_output(out, "--out", folder=True)
    staging = atomic.staging_folder(out, "--out")
    try:
        summary = _reproduce_into(staging, chosen, show_progress, log, jobs)
        atomic.publish_folder(staging, out, "--out")
    finally:
        shutil.rmtree(staging, ignore_errors=True)  # gone already when published
    return summary


def _reproduce_into(out: Path, chosen: list[str], show_progress: bool, log, jobs: int | None) -> dict:
    """Run the sections into the staging folder ``out``, then write the summary (last)."""
    from symfold.sweep.engine import run_tasks

    if jobs is None:  # one worker per core where Dask distributed is installed (the sweep extra), else here
        jobs = usable_cores() if importlib.util.find_spec("distributed") is not None else 1
    jobs = min(max(1, int(jobs)), len(chosen))
    by_name = {}
    if jobs == 1:
        for name in chosen:
            if log:
                log(f"[reproduce] {name} ...")
            module = section_module(name)
            _, by_name[name], _ = next(run_tasks(_timed, [(module.reproduce_section, module.NAME, str(out),
                                                           show_progress)]))
            if log:
                log(f"[reproduce] {name} done in {by_name[name]['seconds']} s")
    else:
        # the sections are independent (each writes its own folder); their progress bars would interleave on
        # one terminal, so the workers run quietly and each section's end is logged. The section's function is
        # sent (not its name), so that the worker runs what this process would
        start = sorted(chosen, key=START_ORDER.index)
        tasks = [(section_module(name).reproduce_section, section_module(name).NAME, str(out), False)
                 for name in start]
        if log:
            log(f"[reproduce] {', '.join(chosen)} on {jobs} processes ...")
        for index, section, error in run_tasks(_timed, tasks, workers=jobs, field="--jobs"):
            if error is not None:
                raise error
            by_name[start[index]] = section
            if log:
                log(f"[reproduce] {start[index]} done in {section['seconds']} s")
    results = [by_name[name] for name in chosen]
    lines = ["# symfold reproduction", "",
             "Every number below is computed by this run; the paper's values are quoted beside them.", ""]
    for section in results:
        lines += [f"## {section['title']}", "", section["markdown"].rstrip(), "",
                  f"_Section time: {section['seconds']} s._", ""]
    summary = {s["name"]: {k: v for k, v in s.items() if k != "markdown"} for s in results}
    (out / "summary.md").write_text("\n".join(lines))
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return summary
