"""Force–displacement figures of bistrip paths (PNG via matplotlib): stable solid, unstable dashed, special points."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from symfold.atomic import write_atomically

_MARKERS = {"limit_point": ("v", "limit point"), "bifurcation": ("o", "bifurcation")}


def draw_path(ax, path, label: str = "", colour=None):
    """Load against its work-conjugate displacement: stable solid, unstable dashed, unknown (paper ends) dotted."""
    displacement = np.array([p.end_displacement for p in path.points])
    load = np.array([p.load for p in path.points])
    stable = [p.stable for p in path.points]
    line = None
    for k in range(len(path.points) - 1):
        state = stable[k] if stable[k] == stable[k + 1] else None
        style = {True: "-", False: "--", None: ":"}[state]
        line, = ax.plot(displacement[k:k + 2], load[k:k + 2], style, color=colour if line is None else
                        line.get_color(), lw=1.6, label=label if k == 0 else None)
    for branch in (path.switched_branch, path.unloading):
        if branch:
            ax.plot([p.end_displacement for p in branch], [p.load for p in branch], "-.", lw=1.0,
                    color=line.get_color() if line is not None else colour, alpha=0.6)
    seen = set()
    for special in path.special_points:
        marker, name = _MARKERS.get(special["kind"], ("x", special["kind"]))
        ax.plot(special["end_displacement"], special["load"], marker, color="k", ms=6, mfc="none",
                label=name if name not in seen else None)
        seen.add(name)
    return line


def plot_path(path, target: Path, title: str | None = None) -> None:
    """One path: force against displacement."""
    plot_paths([path], [title or ""], target)


def plot_paths(paths, labels, target: Path, title: str = "") -> None:
    """Several paths in one force-displacement figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def draw(out):
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        for path, label in zip(paths, labels):
            draw_path(ax, path, label)
        first = paths[0]
        load = "axial load P (compression > 0)" if first.ends != "paper" else "load |λ N0| (sign of λ)"
        displacement = ("end shortening d" if first.ends != "paper" else
                        "end displacement along N0 (work-conjugate)")
        ax.set_xlabel(displacement)
        ax.set_ylabel(load)
        ax.axhline(0, color="0.8", lw=0.6)
        ax.set_title(title or "bistrip force-displacement: stable solid, unstable dashed, stability undefined dotted",
                     fontsize=8)
        if any(label for label in labels) or any(path.special_points for path in paths):
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out, dpi=110, format="png")
        plt.close(fig)

    write_atomically(Path(target), draw)


def plot_path_panels(groups, titles, target: Path) -> None:
    """Side-by-side force-displacement panels, one per group of paths [(paths, labels)]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def draw(out):
        fig, axes = plt.subplots(1, len(groups), figsize=(6.0 * len(groups), 4.6), squeeze=False)
        for ax, (paths, labels), title in zip(axes[0], groups, titles):
            for path, label in zip(paths, labels):
                draw_path(ax, path, label)
            first = paths[0]
            ax.set_xlabel("end shortening d" if first.ends != "paper" else
                          "end displacement along N0 (work-conjugate)")
            ax.set_ylabel("axial load P (compression > 0)" if first.ends != "paper" else "load |λ N0|")
            ax.axhline(0, color="0.8", lw=0.6)
            ax.set_title(title, fontsize=8)
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out, dpi=110, format="png")
        plt.close(fig)

    write_atomically(Path(target), draw)
