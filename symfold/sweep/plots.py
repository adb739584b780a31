"""One PNG per output against each numeric swept option: a series per value of the other swept options,
error bars where the output has one, failed points left out."""
from __future__ import annotations

import json
from pathlib import Path

from symfold.plotting import figure


def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _text(value) -> str:
    return value if isinstance(value, str) else json.dumps(value, sort_keys=True)[:40]


def plot_sweep(rows: list[dict], swept: tuple, outputs: dict, folder) -> list[str]:
    """Write ``<output>_vs_<option>.png`` into ``folder``; the file names written."""
    written = []
    for option in swept:
        if not all(_number(r["inputs"].get(option)) for r in rows):
            continue  # a series label, not an axis (mode, a curve table)
        others = [o for o in swept if o != option]
        for output, error_name in outputs.items():
            good = [r for r in rows if r["error"] is None and _number(r["outputs"].get(output))]
            if not good:
                continue
            series: dict = {}
            for row in good:
                label = ", ".join(f"{o} {_text(row['inputs'].get(o))}" for o in others)
                series.setdefault(label, []).append(row)
            name = f"{output}_vs_{option}.png"

            with figure(Path(folder) / name, 6.0, 4.0) as fig:
                ax = fig.add_subplot()
                for label, members in series.items():
                    members = sorted(members, key=lambda r: r["inputs"][option])
                    x = [r["inputs"][option] for r in members]
                    y = [r["outputs"][output] for r in members]
                    bars = [r["errors"].get(error_name) or 0.0 for r in members] if error_name else None
                    ax.errorbar(x, y, yerr=bars, marker="o", ms=3, capsize=2, label=label or None)
                ax.set_xlabel(option.replace("_", " "))
                ax.set_ylabel(output.replace("_", " "))
                if any(series):
                    ax.legend(fontsize=7)
                ax.grid(alpha=0.3)
            written.append(name)
    return written
