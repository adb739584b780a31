"""Force–displacement figures of bistrip paths (PNG via matplotlib): stable solid, unstable dashed, special points,
the stretch past the strips' first contact grey dashed."""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from symfold import plotting
from symfold.atomic import write_atomically

_MARKERS = {"limit_point": ("v", "limit point"), "bifurcation": ("o", "bifurcation")}
#: one marker per path in a panel, so paths that run on top of each other stay told apart
_POINT_MARKERS = ("o", "s", "^", "D", "v")
#: the axis labels, with units: loads in EI/L² of the strips (EI = 1 by default), displacements in the length unit
LOAD_LABEL = {"paper": "load |λ N0| [EI/length²]", "other": "axial load P [EI/length²] (compression > 0)"}
DISPLACEMENT_LABEL = {"paper": "end displacement along N0 [length] (work-conjugate)",
                      "other": "end shortening d [length]"}


def _labels(path) -> tuple:
    key = "paper" if path.ends == "paper" else "other"
    return DISPLACEMENT_LABEL[key], LOAD_LABEL[key]


def draw_path(ax, path, label: str = "", colour=None, marker: str = "o", family_label: bool = True):
    """Load against its work-conjugate displacement: stable solid, unstable dashed, unknown (paper ends) dotted;
    each computed point marked (grey where the strips pass through each other); a path that leaves the unloaded
    state at a branch point of the family of unloaded equilibria gets that stretch drawn at zero load (grey band)
    and the branch point marked."""
    displacement = np.array([p.end_displacement for p in path.points])
    load = np.array([p.load for p in path.points])
    stable = [p.stable for p in path.points]
    admissible = [p.admissible is not False for p in path.points]
    line = None
    for k in range(len(path.points) - 1):
        if not (admissible[k] and admissible[k + 1]):
            continue  # drawn below, as not physical
        state = stable[k] if stable[k] == stable[k + 1] else None
        style = {True: "-", False: "--", None: ":"}[state]
        line, = ax.plot(displacement[k:k + 2], load[k:k + 2], style, color=colour if line is None else
                        line.get_color(), lw=1.6, label=label if line is None else None, zorder=3)
    colour = line.get_color() if line is not None else colour
    ok = np.array(admissible, dtype=bool)
    ax.plot(displacement[ok], load[ok], marker, ls="none", ms=3.5, mfc="none", mec=colour, mew=0.9, zorder=4)
    ax.plot(displacement[~ok], load[~ok], marker, ls="none", ms=3.5, mfc="none", mec="0.55", mew=0.9, zorder=4)
    draw_contact(ax, path, displacement, load, admissible, colour, family_label or line is None,
                 label if line is None else "")
    if path.start.get("kind") == "branch_point" and len(path.points):
        # the uniform state (displacement 0) to the branch point: the unloaded family, at zero load
        ax.plot([0.0, displacement[0]], [0.0, 0.0], color="0.55", lw=4.5, alpha=0.45, solid_capstyle="butt",
                zorder=2, label="along the unloaded family (zero load)" if family_label else None)
        ax.plot(displacement[0], load[0], "*", color=colour, ms=10, mec="k", mew=0.6, zorder=5,
                label="branch point: the path leaves the unloaded family" if family_label else None)
    for branch in (path.switched_branch, path.unloading):
        if branch:
            ax.plot([p.end_displacement for p in branch], [p.load for p in branch], "-.", lw=1.0, color=colour,
                    alpha=0.6)
    seen = set()
    for special in path.special_points:
        marker_style, name = _MARKERS.get(special["kind"], ("x", special["kind"]))
        ax.plot(special["end_displacement"], special["load"], marker_style, color="k", ms=6, mfc="none",
                label=name if name not in seen else None)
        seen.add(name)
    return line


def draw_contact(ax, path, displacement, load, admissible, colour, legend: bool = True, label: str = "") -> None:
    """The stretch of a path whose strips pass through each other (symfold.bistrip.contact) in grey dashes, from
    its first contact (marked with a cross) on; ``label``: the path's own, when no stretch of it is admissible."""
    first = path.first_contact
    if not first.get("found"):
        return
    bad = [k for k, ok in enumerate(admissible) if not ok]
    if first.get("displacement_bracket"):
        at = (float(first["end_displacement"]), float(first["load"]))
        start = first.get("after_point", bad[0])
        xs = np.concatenate([[at[0]], displacement[start + 1:]])
        ys = np.concatenate([[at[1]], load[start + 1:]])
    else:
        at = (float(displacement[bad[0]]), float(load[bad[0]]))
        xs, ys = displacement[bad[0]:], load[bad[0]:]
        start = bad[0]
    if start > 0 and first.get("displacement_bracket"):  # the admissible piece up to the contact
        ax.plot([displacement[start], at[0]], [load[start], at[1]], "-" if path.points[start].stable else ":",
                color=colour, lw=1.6, zorder=3)
    name = "strips pass through each other (not physical)"
    ax.plot(xs, ys, "--", color="0.55", lw=1.6, zorder=3,
            label=(f"{label}: {name}" if label else name) if legend else None)
    ax.plot(*at, "X", color="k", ms=8, mfc="0.9", mew=1.0, zorder=6, label="first contact" if legend else None)


def _draw_panel(ax, paths, labels, title: str) -> None:
    family = True
    for index, (path, label) in enumerate(zip(paths, labels)):
        draw_path(ax, path, label, marker=_POINT_MARKERS[index % len(_POINT_MARKERS)], family_label=family)
        family = family and path.start.get("kind") != "branch_point"
    x_label, y_label = _labels(paths[0])
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    ax.axhline(0, color="0.8", lw=0.6, zorder=1)
    ax.set_title(textwrap.fill(title, 58), fontsize=10)
    if any(label for label in labels) or any(path.special_points or path.first_contact.get("found")
                                             for path in paths):
        plotting.legend_off_data(ax, fontsize=8)


def plot_path(path, target: Path, title: str | None = None, contact=None) -> None:
    """One path: force against displacement (and its continuation with contact, ``contact``)."""
    plot_paths([path], [title or ""], target, contact=contact)


def draw_contact_path(ax, contact, colour="k") -> None:
    """A path continued with the strips' non-penetration imposed (symfold.bistrip.contact_nlp): solid, squares."""
    if not contact.points:
        return
    ax.plot(contact.shortening, contact.load, "-s", color=colour, lw=1.2, ms=3, mfc="none", zorder=5,
            label="with contact (non-penetration imposed)")


def plot_paths(paths, labels, target: Path, title: str = "", contact=None) -> None:
    """Several paths in one force-displacement figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def draw(out):
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        if contact is not None:
            draw_contact_path(ax, contact)
        _draw_panel(ax, paths, labels, title or "bistrip force-displacement: stable solid, unstable dashed, "
                    "stability undefined dotted, strips passing through each other grey dashed")
        fig.tight_layout()
        fig.savefig(out, dpi=130, format="png")
        plt.close(fig)

    write_atomically(Path(target), draw)


def plot_path_panels(groups, titles, target: Path) -> None:
    """Side-by-side force-displacement panels, one per group of paths [(paths, labels)]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def draw(out):
        fig, axes = plt.subplots(1, len(groups), figsize=(6.4 * len(groups), 5.0), squeeze=False)
        for ax, (paths, labels), title in zip(axes[0], groups, titles):
            _draw_panel(ax, paths, labels, title)
        fig.tight_layout()
        fig.savefig(out, dpi=130, format="png")
        plt.close(fig)

    write_atomically(Path(target), draw)
