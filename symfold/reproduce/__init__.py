"""``symfold reproduce``: every figure and table of the paper that symfold computes, one section per capability.

Each section module defines ``NAME`` and ``reproduce_section(outdir, show_progress) -> dict`` with
``title``, ``markdown`` and ``files``; :func:`reproduce` runs the chosen ones in order and writes
``summary.md`` and ``summary.json``.
"""
from __future__ import annotations

import importlib
import json
import time
from pathlib import Path

from symfold.errors import SpecError

#: The sections, in the order they run and appear in the summary.
SECTIONS = ("geometry", "buckling", "path", "bistrip", "fem")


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


def reproduce(out="reproduction", only=None, show_progress: bool = True, log=None) -> dict:
    """Run the sections (all, or those named in ``only``) into ``out``; returns {name: section result}.

    ``log``, if given, is called with a line of text before and after each section.
    """
    chosen = list(SECTIONS) if not only else list(dict.fromkeys(only))
    modules = [section_module(name) for name in chosen]  # every name is checked before any work
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for module in modules:
        start = time.perf_counter()
        if log:
            log(f"[reproduce] {module.NAME} ...")
        section = module.reproduce_section(out, show_progress=show_progress)
        section["seconds"] = round(time.perf_counter() - start, 2)
        section.setdefault("name", module.NAME)
        results.append(section)
        if log:
            log(f"[reproduce] {module.NAME} done in {section['seconds']} s")
    lines = ["# symfold reproduction", "",
             "Every number below is computed by this run; the paper's values are quoted beside them.", ""]
    for section in results:
        lines += [f"## {section['title']}", "", section["markdown"].rstrip(), "",
                  f"_Section time: {section['seconds']} s._", ""]
    (out / "summary.md").write_text("\n".join(lines))
    summary = {s["name"]: {k: v for k, v in s.items() if k != "markdown"} for s in results}
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return summary
