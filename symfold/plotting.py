"""One figure style for every PNG symfold writes: sizes, fonts, colours, 3D axes, legends, saving.

Every figure module (``symfold.geometry.figures``, ``symfold.mechanics.plots``, ``symfold.bistrip.plots``,
``symfold.reproduce.*``) draws through :func:`figure`, which applies :data:`RC` and writes the PNG
atomically at :data:`DPI`; the colours of flanks, strips, modes and the paper's values are the
entries of :data:`COLOURS`. Figures are plain ``matplotlib.figure.Figure`` objects (no pyplot, no
global backend switch), so calling symfold from a notebook leaves its backend alone.
"""
from __future__ import annotations

import contextlib
import math

import numpy as np

from symfold.atomic import write_atomically

#: Resolution of every PNG (pixels per inch): an 8-inch-wide figure is 1200 px wide.
DPI = 150

#: The colours used for one thing in every figure (colour-blind safe, after P. Tol's palette).
COLOURS = {
    "left": "#4477aa",       # left flank / strip 1 (R1)
    "right": "#ee7733",      # right flank / strip 2 (R2)
    "crease": "#1a1a1a",
    "overlaid": "#aa3377",   # buckling / path modes
    "symmetric": "#228833",
    "circular": "#777777",
    "curvature": "#004488",  # κ, κn
    "torsion": "#bb5566",    # τ
    "symfold": "#cc3311",    # symfold's critical loads (red triangles, as in the paper's Fig. 5a)
    "paper": "#000000",      # the paper's printed values (open black markers)
    "mountain": "#d62728",
    "valley": "#1f77b4",
    "generator": "#8c8c8c",
}

#: Matplotlib settings applied inside :func:`figure` (fonts readable at the written size).
RC = {
    "font.size": 10,
    "axes.titlesize": 10.5,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "figure.titlesize": 12,
    "lines.linewidth": 1.7,
    "lines.markersize": 5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.framealpha": 0.9,
    "mathtext.fontset": "dejavusans",
    "savefig.dpi": DPI,
}


@contextlib.contextmanager
def figure(path, width: float, height: float, layout: str | None = "constrained"):
    """A Figure of ``width`` × ``height`` inches in the symfold style; written to ``path`` (PNG) on exit.

    Nothing is written if the body raises (the PNG is replaced atomically, never half-written).
    """
    import matplotlib
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the "3d" projection)
    from matplotlib.figure import Figure

    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(width, height), layout=layout)
        yield fig
        write_atomically(path, lambda target: fig.savefig(target, format="png", dpi=DPI))


# --------------------------------------------------------------------------------------------------
# 3D axes
# --------------------------------------------------------------------------------------------------

def cube_limits(points, pad: float = 0.04):
    """Axis limits (3 pairs) around ``points`` (…, 3) with equal scales, padded by a fraction of the span."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = hi - lo
    half = 0.5 * np.maximum(span, 1e-3 * max(float(span.max()), 1e-300)) + pad * float(span.max())
    centre = 0.5 * (lo + hi)
    return [(float(centre[k] - half[k]), float(centre[k] + half[k])) for k in range(3)]


def equal_axes_3d(ax, limits, unit: str = "", ticks: int = 4, labels=("x", "y", "z"), zoom: float = 0.9) -> None:
    """Equal-scale 3D axes over ``limits`` with a few labelled ticks and axis labels carrying ``unit``."""
    from matplotlib.ticker import MaxNLocator

    (x0, x1), (y0, y1), (z0, z1) = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0), zoom=zoom)
    suffix = f" [{unit}]" if unit else ""
    spans = np.array([x1 - x0, y1 - y0, z1 - z0])
    for axis, label, span in zip((ax.xaxis, ax.yaxis, ax.zaxis), labels, spans):
        # fewer ticks on an axis that is short beside the others
        count = max(2, min(ticks, int(round(ticks * span / spans.max())) + 1))
        axis.set_major_locator(MaxNLocator(count, min_n_ticks=2))
        axis.set_label_text(label + suffix, fontsize=9)
        axis.labelpad = 2
        # the z ticks' marks point at their labels: with no pad a tick mark runs into a minus sign
        axis.set_tick_params(labelsize=8, pad=3 if axis is ax.zaxis else 0)
        axis.pane.set_alpha(0.35)
    ax.grid(True, alpha=0.25)


def view_along_normal(points, prefer_up=(0.0, 0.0, 1.0)) -> tuple[float, float]:
    """(elev, azim) in degrees of a camera looking along the normal of the best-fit plane of ``points``.

    Of the two opposite normals the one closer to ``prefer_up`` is the camera's side. Use it for
    curves whose shape is seen in projection (the bistrip's S-shape is measured on the same plane,
    ``symfold.bistrip.strips.projected_inflections``).
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    _, _, vt = np.linalg.svd(points - points.mean(axis=0), full_matrices=False)
    normal = vt[2]
    if float(normal @ np.asarray(prefer_up, dtype=float)) < 0:
        normal = -normal
    elev = math.degrees(math.asin(float(np.clip(normal[2], -1.0, 1.0))))
    azim = math.degrees(math.atan2(float(normal[1]), float(normal[0])))
    return elev, azim


def grid_quads(grid, max_rows: int = 48, max_cols: int = 9):
    """Quadrilaterals (k, 4, 3) and unit normals (k, 3) of an (n, m, 3) grid of surface points, subsampled."""
    grid = np.asarray(grid, dtype=float)
    n, m = grid.shape[:2]
    rows = np.unique(np.linspace(0, n - 1, min(n, max_rows)).round().astype(int))
    cols = np.unique(np.linspace(0, m - 1, min(m, max_cols)).round().astype(int))
    grid = grid[np.ix_(rows, cols)]
    quads = np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]], axis=2).reshape(-1, 4, 3)
    normal = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
    normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
    return quads, normal


def plane_frame(points):
    """(centre, rows p1, p2, n): the principal axes of the best-fit plane of ``points`` and its normal (right-handed).

    Coordinates (x − centre) @ frame.T put the plane's two in-plane principal directions on the first
    two axes and its normal on the third.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    frame = np.array([vt[0], vt[1], np.cross(vt[0], vt[1])])
    return centre, frame


def shade(normals, colour, light=(-0.45, -0.35, 0.82), ambient: float = 0.5):
    """Face colours (k, 3): ``colour`` lit by a directional light, two-sided (|n·l|)."""
    from matplotlib.colors import to_rgb

    normals = np.asarray(normals, dtype=float)
    light = np.asarray(light, dtype=float) / np.linalg.norm(light)
    intensity = ambient + (1.0 - ambient) * np.abs(normals @ light)
    return np.clip(np.asarray(to_rgb(colour))[None, :] * intensity[:, None], 0.0, 1.0)


# --------------------------------------------------------------------------------------------------
# legends and marks
# --------------------------------------------------------------------------------------------------

def flank_handles(left: str = "left flank (strip 1, R1)", right: str = "right flank (strip 2, R2)",
                  crease: str | None = "crease r(s)"):
    """Legend handles: the two flanks' colours and the crease line."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(facecolor=COLOURS["left"], edgecolor="none", label=left),
               Patch(facecolor=COLOURS["right"], edgecolor="none", label=right)]
    if crease:
        handles.append(Line2D([], [], color=COLOURS["crease"], lw=2, label=crease))
    return handles


def plain_log_axis(axis, ticks) -> None:
    """Major ticks of a log axis at ``ticks``, written as plain numbers (0.5, 1, 2 — not 5×10⁻¹); no minor labels."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    axis.set_major_locator(FixedLocator(list(ticks)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_formatter(NullFormatter())


def paper_marker(**overrides) -> dict:
    """Keyword arguments of ``ax.plot`` for a value printed in the paper (open black diamond)."""
    style = {"marker": "D", "ms": 7, "mfc": "none", "mec": COLOURS["paper"], "mew": 1.4, "ls": "none"}
    style.update(overrides)
    return style


def mode_colour(mode: str) -> str:
    """The colour of a buckling/path mode (overlaid, symmetric, circular)."""
    return COLOURS.get(mode, "#444444")


def renderer_of(figure):
    """The figure's renderer (an Agg canvas attached to a bare Figure), its layout settled: the positions
    measured with it are the ones drawn."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(figure.canvas, "get_renderer"):
        FigureCanvasAgg(figure)
    figure.draw_without_rendering()
    return figure.canvas.get_renderer()


def data_points_under(ax, box) -> int:
    """How many plotted data points (lines' vertices, scatter offsets) of ``ax`` lie inside ``box`` (display
    coordinates, a matplotlib Bbox): the check that a legend does not hide data."""
    count = 0
    for line in ax.get_lines():
        if not line.get_visible() or line.get_transform() != ax.transData:
            continue  # axhline/axvline (axes-fraction lines) are guides, not data
        xy = np.asarray(line.get_xydata(), dtype=float).reshape(-1, 2)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy):
            count += int(box.count_contains(ax.transData.transform(_densify(xy))))
    for collection in ax.collections:
        offsets = np.asarray(collection.get_offsets(), dtype=float)
        if offsets.size:
            count += int(box.count_contains(collection.get_offset_transform().transform(offsets)))
    return count


def _densify(xy, per_segment: int = 8):
    """Points along a polyline (its vertices and ``per_segment`` between each pair): a line under a legend counts
    even where no vertex is."""
    if len(xy) < 2:
        return xy
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)
    between = xy[:-1, None, :] + t[None, :, None] * (xy[1:] - xy[:-1])[:, None, :]
    return np.concatenate([between.reshape(-1, 2), xy[-1:]])


def legend_off_data(ax, **options):
    """A legend placed where it covers no data point: the first of the axes' corners and edges that is free,
    else outside the axes on the right. Returns the legend."""
    figure = ax.figure
    renderer = renderer_of(figure)
    for loc in ("upper left", "upper right", "lower right", "lower left", "center left", "center right",
                "upper center", "lower center"):
        legend = ax.legend(loc=loc, **options)
        if data_points_under(ax, legend.get_window_extent(renderer)) == 0:
            return legend
        legend.remove()
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **options)
