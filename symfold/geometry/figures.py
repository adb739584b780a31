"""PNG figures of folded shapes: the configurations of one crease (Fig. 1) and the degenerate case (Fig. 3).

Drawn in the style of ``symfold.plotting``: equal-scale 3D axes with ticks and units, the left flank
blue and the right orange (legend), the crease black. Where the two flanks coincide (the overlaid
mode) the right flank is drawn offset along the left flank's normal, on the side the FOLD file's
layer order puts it (``symfold.geometry.export.overlaid_fold_sign``), so the picture shows two stacked
sheets instead of z-fighting.
"""
from __future__ import annotations

import numpy as np

from symfold import plotting
from symfold.geometry.export import coincident_flanks, degenerate_mode, overlaid_fold_sign

__all__ = ["plot_configurations", "plot_degenerate", "draw_origami", "draw_reference_strips", "draw_side_view"]

#: The offset of a coincident right flank, as a fraction of the figure's largest extent.
OVERLAID_OFFSET = 0.025


def _quads(flank, shift=None):
    grid = np.asarray(flank.vertices, dtype=float)
    if shift is not None:
        grid = grid + shift[:, None, :]
    return plotting.grid_quads(grid)


def _extent(origamis):
    points = np.concatenate([np.asarray(f.vertices, dtype=float).reshape(-1, 3)
                             for o in origamis for f in (o.left, o.right)])
    return points, float(np.ptp(points, axis=0).max())


def draw_origami(ax, origami, limits, unit: str = "", elev: float = 25.0, azim: float = -60.0) -> bool:
    """Both flanks of one configuration in a 3D axes (depth-sorted faces); True if they coincide."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    coincide = coincident_flanks(origami)
    if coincide:
        size = max(hi - lo for lo, hi in limits)
        normal = np.asarray(origami.left.surface_normal, dtype=float)  # N_L: the left faces' +z side
        shift = (overlaid_fold_sign(origami) * OVERLAID_OFFSET * size) * normal
        _draw_stacked(ax, origami, shift, _view_direction(elev, azim))
    else:
        quads, colours = [], []
        for flank, key in ((origami.left, "left"), (origami.right, "right")):
            q, normal = _quads(flank)
            quads.append(q)
            colours.append(plotting.shade(normal, plotting.COLOURS[key]))
        ax.add_collection3d(Poly3DCollection(np.concatenate(quads), facecolors=np.concatenate(colours),
                                             edgecolors=(0.2, 0.2, 0.2, 0.18), linewidths=0.15))
    r = np.asarray(origami.crease.position, dtype=float)
    ax.plot(r[:, 0], r[:, 1], r[:, 2], color=plotting.COLOURS["crease"], lw=1.8, zorder=10)
    ax.view_init(elev=elev, azim=azim)
    plotting.equal_axes_3d(ax, limits, unit)
    return coincide


def _draw_stacked(ax, origami, shift, view) -> None:
    """Two stacked sheets (the right flank offset by ``shift``, one vector per station) without interleaving.

    One depth-sorted collection interleaves the faces of two sheets this close (a notched sliver), so
    the stations are cut into runs over which the offset points the same way relative to the viewer;
    in each run the sheet on the viewer's side is drawn over the other, and the runs far to near.
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    facing = (shift @ view) > 0
    cuts = np.flatnonzero(np.diff(facing.astype(int))) + 1
    starts, stops = np.concatenate([[0], cuts]), np.concatenate([cuts + 1, [facing.size]])  # runs share a row
    runs = []
    for start, stop in zip(starts, stops):
        rows = slice(start, max(stop, start + 2))
        sheets = []
        for flank, key, offset in ((origami.left, "left", None), (origami.right, "right", shift[rows])):
            grid = np.asarray(flank.vertices, dtype=float)[rows]
            q, normal = plotting.grid_quads(grid if offset is None else grid + offset[:, None, :])
            sheets.append((q, plotting.shade(normal, plotting.COLOURS[key])))
        if not facing[start]:
            sheets = sheets[::-1]  # the left sheet is on the viewer's side here: drawn last
        runs.append((float(np.mean(sheets[0][0].reshape(-1, 3) @ view)), sheets))
    ax.computed_zorder = False
    order = 0
    for _, sheets in sorted(runs, key=lambda run: run[0]):  # farthest run first
        for q, colour in sheets:
            order += 1
            ax.add_collection3d(Poly3DCollection(q, facecolors=colour, edgecolors=(0.2, 0.2, 0.2, 0.18),
                                                 linewidths=0.15, zorder=1 + order / (2 * len(runs) + 1)))


def _view_direction(elev: float, azim: float) -> np.ndarray:
    """The unit vector from the scene towards a viewer at elevation ``elev`` and azimuth ``azim`` (degrees)."""
    e, a = np.radians(elev), np.radians(azim)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def draw_reference_strips(ax, strips, unit: str = "") -> None:
    """The two reference strips in the plane: interface (black) and outer boundary, filled in the flank colours.

    ``strips`` is ((left_interface, left_outer), (right_interface, right_outer)) of PlanarCurves.
    """
    for (interface, outer), key, name in zip(strips, ("left", "right"), ("R1", "R2")):
        p = interface.point(np.linspace(0, interface.length, 240))
        q = outer.point(np.linspace(0, outer.length, 240))
        polygon = np.concatenate([p, q[::-1]])
        ax.fill(polygon[:, 0], polygon[:, 1], color=plotting.COLOURS[key], alpha=0.55, lw=0)
        ax.plot(p[:, 0], p[:, 1], color=plotting.COLOURS["crease"], lw=1.6)
        middle = 0.5 * (p[len(p) // 2] + q[len(q) // 2])
        ax.text(middle[0], middle[1], name, fontsize=9, ha="center", va="center")
    ax.set_aspect("equal")
    suffix = f" [{unit}]" if unit else ""
    ax.set_xlabel("x" + suffix)
    ax.set_ylabel("y" + suffix)


def _signs(branch):
    return f"({branch.sigma_left:+d}, {branch.delta_left:+d}, {branch.sigma_right:+d}, {branch.delta_right:+d})"


def _mode_note(origami):
    mode = degenerate_mode(origami)["mode"]
    return "" if mode == "neither" else f" — {mode} mode"


def _overlaid_note(limits, unit=""):
    size = max(hi - lo for lo, hi in limits)
    suffix = f" {unit}" if unit else ""
    return (f"coincident flanks: the right one drawn offset by {OVERLAID_OFFSET * size:.2g}{suffix} "
            "along the left's normal")


def plot_configurations(origamis, path, title: str = "", elev: float = 25.0, azim: float = -60.0, unit: str = "",
                        strips=None) -> None:
    """The configurations (Fig. 1b analogue) from one viewpoint with common equal-scale axes; (a) the strips.

    ``strips`` (optional): ((left_interface, left_outer), (right_interface, right_outer)) for panel (a).
    """
    origamis = list(origamis)
    count = len(origamis)
    cols = 2 if count == 4 else max(count, 1)
    rows = 2 if count == 4 else 1
    extra = 1 if strips is not None else 0
    width = 4.3 * cols + 3.2 * extra
    height = 4.3 * rows + 0.8
    points, _ = _extent(origamis)
    limits = plotting.cube_limits(points)
    # a fixed layout: a constrained one costs a second draw of every 3D axes (+60 % time)
    with plotting.figure(path, width, height, layout=None) as fig:
        grid = fig.add_gridspec(rows, cols + extra, width_ratios=[0.75] * extra + [1.0] * cols,
                                left=0.06 if extra else 0.02, right=0.97, top=1 - 0.75 / height,
                                bottom=0.55 / height, wspace=0.12, hspace=0.12)
        if strips is not None:
            ax = fig.add_subplot(grid[:, 0])
            draw_reference_strips(ax, strips, unit)
            ax.set_title("(a) reference strips")
        coincide_any = False
        for k, origami in enumerate(origamis):
            r, c = divmod(k, cols)
            ax = fig.add_subplot(grid[r, c + extra], projection="3d")
            coincide_any |= draw_origami(ax, origami, limits, unit, elev, azim)
            label = f"(b{k + 1}) " if strips is not None else ""
            ax.set_title(label + "(σL, δL, σR, δR) = " + _signs(origami.branch)
                         + _mode_note(origami), fontsize=9.5)
        handles = plotting.flank_handles()
        if coincide_any:
            from matplotlib.patches import Patch

            handles.append(Patch(facecolor="none", edgecolor="none", label=_overlaid_note(limits, unit)))
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False)
        fig.suptitle((title or "configurations of one crease") + " — one viewpoint, common axes")


def draw_side_view(ax, origami, direction, shift_size: float, unit: str = "") -> None:
    """Both flanks projected along ``direction`` (a side view, orthographic, far faces drawn first)."""
    from matplotlib.collections import PolyCollection

    direction = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    up = np.array([0.0, 0.0, 1.0]) - direction[2] * direction
    up /= np.linalg.norm(up)
    across = np.cross(up, direction)
    shift = None
    if coincident_flanks(origami):
        normal = np.asarray(origami.left.surface_normal, dtype=float)
        shift = (overlaid_fold_sign(origami) * OVERLAID_OFFSET * shift_size) * normal
    polygons, colours, depth = [], [], []
    for flank, key, offset in ((origami.left, "left", None), (origami.right, "right", shift)):
        q, normal = _quads(flank, offset)
        polygons.append(np.stack([q @ across, q @ up], axis=-1))
        colours.append(plotting.shade(normal, plotting.COLOURS[key]))
        depth.append((q @ direction).mean(axis=1))
    order = np.argsort(-np.concatenate(depth))  # farthest first
    ax.add_collection(PolyCollection(np.concatenate(polygons)[order], facecolors=np.concatenate(colours)[order],
                                     edgecolors=(0.2, 0.2, 0.2, 0.18), linewidths=0.15))
    r = np.asarray(origami.crease.position, dtype=float)
    ax.plot(r @ across, r @ up, color=plotting.COLOURS["crease"], lw=1.8)
    ax.autoscale_view()
    ax.set_aspect("equal")
    suffix = f" [{unit}]" if unit else ""
    ax.set_xlabel("across the chord" + suffix)
    ax.set_ylabel("z" + suffix)


def plot_degenerate(curves, symmetric, overlaid, path, elev: float = 25.0, azim: float = -60.0,
                    unit: str = "") -> None:
    """Fig. 3 analogue: (a) the reference strips, (b) the symmetric and (c) the overlaid mode, with side views.

    ``curves`` is ((left_interface, left_outer), (right_interface, right_outer)) of PlanarCurves. The
    top row is seen from one viewpoint; the bottom row looks along the crease's chord (side views).
    """
    from matplotlib.patches import Patch

    points, size = _extent([symmetric, overlaid])
    limits = plotting.cube_limits(points)
    r = np.asarray(symmetric.crease.position, dtype=float)
    chord = r[-1] - r[0]
    with plotting.figure(path, 12.0, 7.6) as fig:
        grid = fig.add_gridspec(2, 3, width_ratios=[0.75, 1.0, 1.0], height_ratios=[1.5, 1.0])
        ax = fig.add_subplot(grid[:, 0])
        draw_reference_strips(ax, curves, unit)
        ax.set_title("(a) reference strips, κgR = −κgL")
        side_axes = []
        for k, (origami, label) in enumerate(((symmetric, "(b) symmetric mode"), (overlaid, "(c) overlaid mode"))):
            ax = fig.add_subplot(grid[0, k + 1], projection="3d")
            draw_origami(ax, origami, limits, unit, elev, azim)
            ax.set_title(f"{label}: " + _signs(origami.branch))
            side = fig.add_subplot(grid[1, k + 1])
            draw_side_view(side, origami, chord, max(hi - lo for lo, hi in limits), unit)
            side.set_title("side view along the chord r(L) − r(0)", fontsize=9)
            side_axes.append(side)
        low = min(a.get_ylim()[0] for a in side_axes)
        high = max(a.get_ylim()[1] for a in side_axes)
        for a in side_axes:
            a.set_ylim(low, high)
        handles = plotting.flank_handles()
        handles.append(Patch(facecolor="none", edgecolor="none", label=_overlaid_note(limits, unit)))
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False)
        fig.suptitle("degenerate case: symmetric reference arcs on a planar crease (Fig. 3 analogue)")
