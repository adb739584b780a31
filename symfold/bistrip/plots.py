"""Figures of bistrip solutions: crease and strips in 3D, κ(s) and τ(s) (PNG, in the style of ``symfold.plotting``).

Each mode is seen along the normal of its crease's best-fit plane, the plane on which the S-shape is
measured (``symfold.bistrip.strips.projected_inflections``), so an S-shaped crease looks like an S.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from symfold import plotting


def _crease_line(result):
    # the strips' crease row (j = 0) samples the crease 4x finer than the mesh points
    return result.strips[0][:, 0, :] if result.strips else np.asarray(result.crease_xyz, dtype=float)


def _draw_shape(ax, result, title):
    """Crease + strips in 3D, equal scales, in the frame of the crease's best-fit plane, seen mostly along its normal.

    Axes: p1, p2 the in-plane principal directions, n the normal (the S-shape test's projection plane).
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    line = _crease_line(result)
    centre, frame = plotting.plane_frame(line)

    def local(points):
        return (np.asarray(points, dtype=float) - centre) @ frame.T

    strips = [local(v) for v in result.strips]
    line = local(line)
    quads, colours = [], []
    for vertices, key in zip(strips, ("left", "right")):
        q, normal = plotting.grid_quads(vertices, max_rows=90, max_cols=6)
        quads.append(q)
        colours.append(plotting.shade(normal, plotting.COLOURS[key]))
    if quads:
        ax.add_collection3d(Poly3DCollection(np.concatenate(quads), facecolors=np.concatenate(colours),
                                             edgecolors=(0.2, 0.2, 0.2, 0.12), linewidths=0.1))
    for vertices, key in zip(strips, ("left", "right")):
        # each strip's free edge drawn over the surfaces: a strip hidden behind the other (modes 1, 2: they
        # nearly coincide, seen from above) still shows where it is
        ax.plot(vertices[:, -1, 0], vertices[:, -1, 1], vertices[:, -1, 2], color=plotting.COLOURS[key], lw=1.6,
                zorder=9)
    ax.plot(line[:, 0], line[:, 1], line[:, 2], color=plotting.COLOURS["crease"], lw=1.8, zorder=10)
    ax.scatter(*line[0], color=plotting.COLOURS["crease"], s=14, zorder=11)  # s = 0 (end a)
    ax.view_init(elev=60, azim=-75)  # 30° off the plane's normal: the S reads as an S, the depth stays visible
    points = np.concatenate([line] + [v.reshape(-1, 3) for v in strips])
    plotting.equal_axes_3d(ax, plotting.cube_limits(points), ticks=3, zoom=1.0, labels=("p1", "p2", "n"))
    flag = " — NOT admissible: the strips intersect" if result.surfaces_intersect else ""
    force = ", ".join(f"{v:g}" for v in result.applied_force)
    g1, g2 = result.parameters.geodesic_curvatures
    ax.set_title(f"{title}{flag}\nN0 = ({force}), τ ends {result.torsion_ends}, κg = ({g1:.3g}, {g2:.3g})",
                 fontsize=9)


def _draw_fields(ax, result):
    """κ(s) and τ(s) from the solver's own interpolant between the mesh points."""
    stations = np.linspace(result.s[0], result.s[-1], 8 * (result.s.size - 1) + 1)
    fields = result.states_at(stations)
    ax.plot(stations, fields[0], color=plotting.COLOURS["curvature"], label="curvature κ")
    ax.plot(stations, fields[2], color=plotting.COLOURS["torsion"], label="torsion τ")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlim(stations[0], stations[-1])
    ax.set_xlabel("arclength s [length]")
    ax.set_ylabel("κ, τ [1/length]")
    # each curve named at its right end, outside the axes (a legend inside covers a curve in some mode)
    ends = {"κ": fields[0][-1], "τ": fields[2][-1]}
    low, high = ax.get_ylim()
    gap = 0.14 * (high - low)
    if abs(ends["κ"] - ends["τ"]) < gap:  # keep the two names apart
        middle = 0.5 * (ends["κ"] + ends["τ"])
        upper = "κ" if ends["κ"] >= ends["τ"] else "τ"
        ends = {name: middle + (0.5 if name == upper else -0.5) * gap for name in ends}
    for name, key in (("κ", "curvature"), ("τ", "torsion")):
        ax.annotate(name, xy=(1.0, ends[name]), xycoords=("axes fraction", "data"), xytext=(4, 0),
                    textcoords="offset points", va="center", ha="left", fontsize=10, color=plotting.COLOURS[key],
                    annotation_clip=False)


def _strip_handles():
    return plotting.flank_handles(left="strip 1 (geodesic curvature κg1)", right="strip 2 (κg2)",
                                  crease="crease (dot: s = 0)")


def _field_handles():
    from matplotlib.lines import Line2D

    return [Line2D([], [], color=plotting.COLOURS["curvature"], label="curvature κ(s)"),
            Line2D([], [], color=plotting.COLOURS["torsion"], label="torsion τ(s)")]


def plot_results(results, titles, path: Path):
    """One panel per solution (3D shape above, κ and τ below); three columns at most."""
    results, titles = list(results), list(titles)
    columns = min(3, len(results))
    rows = (len(results) + columns - 1) // columns
    width = 4.4 * columns if columns > 1 else 6.0
    height = 5.6 * rows + 1.5 if columns > 1 else 8.0
    with plotting.figure(path, width, height, layout=None) as fig:
        # 1.35 in above the panels: the two-line figure title, then each panel's two-line title
        outer = fig.add_gridspec(rows, columns, left=0.08 if columns > 1 else 0.13, right=0.94,
                                 top=1 - 1.35 / height, bottom=1.0 / height, wspace=0.3, hspace=0.22)
        for index, (result, title) in enumerate(zip(results, titles)):
            r, c = divmod(index, columns)
            cell = outer[r, c].subgridspec(2, 1, height_ratios=[2.3, 1.0], hspace=0.08)
            _draw_shape(fig.add_subplot(cell[0], projection="3d"), result, title)
            _draw_fields(fig.add_subplot(cell[1]), result)
        if rows * columns > len(results):  # the legend in the first empty slot rather than leave it blank
            box = outer[rows - 1, len(results) % columns:].get_position(fig)
            fig.legend(handles=_strip_handles() + _field_handles(), loc="center", ncol=1, frameon=False,
                       bbox_to_anchor=(box.x0, box.y0, box.width, box.height), fontsize=10,
                       title="strips are drawn with their free edge on top;\nκ, τ named at each curve's end",
                       title_fontsize=9)
        else:
            fig.legend(handles=_strip_handles(), loc="lower center", ncol=3, frameon=False)
        fig.suptitle("bistrip model: p1, p2 span the best-fit plane of each crease, n is its normal\n"
                     "(lengths in the model's unit, EI = GJ = 1)", fontsize=10.5 if columns > 1 else 9.5,
                     y=1 - 0.12 / height, va="top")
