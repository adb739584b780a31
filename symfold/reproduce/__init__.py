"""``symfold reproduce``: every figure and table of the paper that symfold computes, one section per capability.

Each section module defines ``NAME`` and ``reproduce_section(outdir, show_progress) -> dict`` with
``title``, ``markdown`` and ``files``; :func:`reproduce` runs the chosen ones in order and writes
``summary.md`` and ``summary.json``.

The output is published as ``fold`` publishes (symfold.atomic): every section is written into a staging
folder beside ``out``, the summary last, and the whole is exchanged with ``out`` in one rename, so that a
kill at any moment leaves the old or the new result (never a mix); the staging folders of killed runs are
removed by the next run. Worker processes die with their parent (a parent-death signal on Linux).
"""
from __future__ import annotations

import importlib
import json
import os
import shutil
import signal
import time
from pathlib import Path

from symfold import atomic
from symfold.errors import SpecError
from symfold.validate import usable_cores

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


_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """Worker initializer: this process is killed when its parent dies (Linux prctl; elsewhere the pool's own
    shutdown, when the parent exits normally, ends it)."""
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)


def _run_section(name: str, out: str, show_progress: bool) -> dict:
    """One section, timed (a top-level function, so that a worker process can run it)."""
    module = section_module(name)
    start = time.perf_counter()
    section = module.reproduce_section(Path(out), show_progress=show_progress)
    section["seconds"] = round(time.perf_counter() - start, 2)
    section.setdefault("name", module.NAME)
    return section


def reproduce(out="reproduction", only=None, show_progress: bool = True, log=None, jobs: int | None = None) -> dict:
    """Run the sections (all, or those named in ``only``) into ``out``; returns {name: section result}.

    ``jobs`` sections run at once in worker processes (default: one per core this process may use, at
    most one per section; 1 runs them one after another in this process). ``log``, if given, is called
    with a line of text as each section starts and ends.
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
    jobs = usable_cores() if jobs is None else max(1, int(jobs))
    jobs = min(jobs, len(chosen))
    by_name = {}
    if jobs == 1:
        for name in chosen:
            if log:
                log(f"[reproduce] {name} ...")
            by_name[name] = _run_section(name, str(out), show_progress)
            if log:
                log(f"[reproduce] {name} done in {by_name[name]['seconds']} s")
    else:
        from concurrent.futures import ProcessPoolExecutor, as_completed

        # the sections are independent (each writes its own folder); their progress bars would
        # interleave on one terminal, so the workers run quietly and each section's end is logged
        with ProcessPoolExecutor(max_workers=jobs, initializer=_die_with_parent, initargs=(os.getpid(),)) as pool:
            start = sorted(chosen, key=START_ORDER.index)
            futures = {pool.submit(_run_section, name, str(out), False): name for name in start}
            if log:
                log(f"[reproduce] {', '.join(chosen)} on {jobs} processes ...")
            for future in as_completed(futures):
                by_name[futures[future]] = future.result()
                if log:
                    log(f"[reproduce] {futures[future]} done in {by_name[futures[future]]['seconds']} s")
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
