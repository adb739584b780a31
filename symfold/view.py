"""Interactive views: one self-contained HTML page per result, to turn the shapes by hand in a browser.

Each page embeds plotly's JavaScript bundle (no network when it is opened) and its data:

* :func:`fold_page`: a fold's configurations (Fig. 1(b)), each folded in 3D (the two flanks, the crease,
  every few generators) above its flat pattern (the two pieces in the reference plane);
* :func:`bistrip_page`: a bistrip solution, the crease and the two strips in 3D beside κ(s) and τ(s);
* :func:`path_page`: a load path (``symfold path``'s load–shortening path or a bistrip force–displacement
  path), the load against the displacement, and the crease at the point under the pointer.

plotly is an optional dependency (``pip install -e ".[view]"``); without it :func:`write_page` raises a
``SpecError`` naming the option that asked for the page.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from symfold.atomic import write_atomically
from symfold.errors import SpecError
from symfold.geometry.frenet import integrate_frenet

#: colours of the left and right flank (strip 1 and strip 2), the crease and the generators
LEFT, RIGHT, CREASE, GENERATOR = "#4c72b0", "#dd8452", "#111111", "#555555"
PATH_COLOURS = {"stable": CREASE, "unstable": "#c44e52"}  # stability undefined: purple
GENERATORS_SHOWN = 24  # generators drawn per flank
STATIONS_SHOWN = 60  # crease stations of a surface drawn (a page stays small and quick to turn)
CAMERA = {"eye": {"x": 1.9, "y": 1.9, "z": 1.3}}  # far enough out that the whole shape is in view
FAR_CAMERA = {"eye": {"x": 2.6, "y": 2.6, "z": 1.8}}  # for one long crease (a path's, a bistrip's)


def _plotly(option: str):
    try:
        import plotly.graph_objects as go
        from plotly.subplots import make_subplots
    except ImportError:
        raise SpecError(option, "the interactive page needs plotly: pip install plotly (or the [view] extra)") from None
    return go, make_subplots


def require(option: str) -> None:
    """SpecError naming ``option`` unless plotly can be imported (checked before any work)."""
    _plotly(option)


def _round(values) -> list:
    return np.round(np.asarray(values, dtype=float), 6).tolist()


def _polyline(lines) -> tuple:
    """x, y(, z) lists of several polylines joined by None breaks (one trace for many lines)."""
    columns = [[] for _ in range(np.asarray(lines[0]).shape[1])] if len(lines) else [[], []]
    for line in lines:
        for k, column in enumerate(columns):
            column.extend(_round(np.asarray(line)[:, k]) + [None])
    return tuple(columns)


def _grid_faces(n: int, m: int) -> np.ndarray:
    i, j = np.meshgrid(np.arange(n - 1), np.arange(m - 1), indexing="ij")
    a, b, c, d = (i * m + j).ravel(), ((i + 1) * m + j).ravel(), ((i + 1) * m + j + 1).ravel(), (i * m + j + 1).ravel()
    return np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


def _surface(go, grid, colour: str, name: str, scene: str | None = None):
    """A Mesh3d of an (n, m, 3) grid of generator points."""
    grid = np.asarray(grid, dtype=float)
    grid = grid[_every(grid.shape[0], STATIONS_SHOWN)]
    n, m = grid.shape[:2]
    points = grid.reshape(-1, 3)
    faces = _grid_faces(n, m)
    trace = go.Mesh3d(x=_round(points[:, 0]), y=_round(points[:, 1]), z=_round(points[:, 2]), i=faces[:, 0],
                      j=faces[:, 1], k=faces[:, 2], color=colour, opacity=0.85, name=name, showlegend=True,
                      flatshading=True, hoverinfo="name")
    if scene:
        trace.scene = scene
    return trace


def _line3d(go, points, colour: str, name: str, width: float = 6, showlegend: bool = True):
    points = np.asarray(points, dtype=float)
    return go.Scatter3d(x=_round(points[:, 0]), y=_round(points[:, 1]), z=_round(points[:, 2]), mode="lines",
                        line={"color": colour, "width": width}, name=name, showlegend=showlegend)


def _every(n: int, count: int) -> np.ndarray:
    return np.unique(np.linspace(0, n - 1, min(n, count)).round().astype(int))


def fold_page(results, title: str = "symfold fold") -> str:
    """The HTML page of a fold (``FoldResults``): each configuration in 3D above its flat pattern."""
    go, make_subplots = _plotly("--html")
    branches = list(results.branches)
    columns = len(branches)
    figure = make_subplots(rows=2, cols=columns, row_heights=[0.62, 0.38], vertical_spacing=0.08,
                           horizontal_spacing=0.03, specs=[[{"type": "scene"}] * columns, [{"type": "xy"}] * columns],
                           subplot_titles=[b.name for b in branches] + [f"{b.name}: flat pattern" for b in branches])
    for column, branch in enumerate(branches, start=1):
        origami = branch.origami
        first = column == 1
        for flank, colour, side in ((origami.left, LEFT, "left flank"), (origami.right, RIGHT, "right flank")):
            figure.add_trace(_surface(go, flank.vertices, colour, side), row=1, col=column)
            figure.data[-1].showlegend = first
            rows = _every(flank.vertices.shape[0], GENERATORS_SHOWN)
            x, y, z = _polyline([flank.vertices[i] for i in rows])
            figure.add_trace(go.Scatter3d(x=x, y=y, z=z, mode="lines", line={"color": GENERATOR, "width": 2},
                                          name="generators", showlegend=first and side == "left flank",
                                          legendgroup="generators"), row=1, col=column)
            flat = np.asarray(flank.flat_vertices, dtype=float)
            outline = np.concatenate([flat[:, 0], flat[-1, :], flat[::-1, -1], flat[0, ::-1]])
            outline = outline[_every(len(outline), 4 * STATIONS_SHOWN)]
            figure.add_trace(go.Scatter(x=_round(outline[:, 0]), y=_round(outline[:, 1]), mode="lines", fill="toself",
                                        line={"color": colour, "width": 1}, name=side, showlegend=False,
                                        legendgroup=side), row=2, col=column)
            x, y = _polyline([flat[i] for i in rows])
            figure.add_trace(go.Scatter(x=x, y=y, mode="lines", line={"color": GENERATOR, "width": 0.7},
                                        showlegend=False, hoverinfo="skip"), row=2, col=column)
            crease = flat[_every(flat.shape[0], 4 * STATIONS_SHOWN), 0]
            figure.add_trace(go.Scatter(x=_round(crease[:, 0]), y=_round(crease[:, 1]), mode="lines",
                                        line={"color": CREASE, "width": 2.5}, name="crease", showlegend=False),
                             row=2, col=column)
        crease = origami.left.vertices[_every(origami.left.vertices.shape[0], 4 * STATIONS_SHOWN), 0]
        figure.add_trace(_line3d(go, crease, CREASE, "crease", showlegend=first),
                         row=1, col=column)
        axis = "" if column == 1 else str(column)
        figure.update_layout({f"scene{axis}": {"aspectmode": "data", "xaxis_title": "x", "yaxis_title": "y",
                                               "zaxis_title": "z", "camera": CAMERA}})
        figure.update_yaxes(scaleanchor=f"x{axis}", scaleratio=1, row=2, col=column)
        figure.update_xaxes(title_text="x (spec length unit)", row=2, col=column)
    figure.update_layout(title=title, height=900, margin={"l": 20, "r": 20, "t": 80, "b": 40},
                         legend={"orientation": "h", "y": -0.06})
    return _html(figure)


def bistrip_page(result, title: str = "symfold bistrip") -> str:
    """The HTML page of a ``BistripResult``: the crease and the two strips in 3D, κ(s) and τ(s)."""
    go, make_subplots = _plotly("--html")
    figure = make_subplots(rows=2, cols=2, row_heights=[0.6, 0.4], vertical_spacing=0.1,
                           specs=[[{"type": "scene", "colspan": 2}, None], [{"type": "xy"}, {"type": "xy"}]],
                           subplot_titles=["crease and strips", "crease curvature κ(s)", "crease torsion τ(s)"])
    for grid, colour, name in zip(result.strips, (LEFT, RIGHT), ("strip 1", "strip 2")):
        figure.add_trace(_surface(go, grid, colour, name), row=1, col=1)
    figure.add_trace(_line3d(go, result.crease_xyz, CREASE, "crease"), row=1, col=1)
    figure.add_trace(go.Scatter(x=_round(result.s), y=_round(result.curvature), mode="lines", name="κ",
                                line={"color": CREASE}), row=2, col=1)
    figure.add_trace(go.Scatter(x=_round(result.s), y=_round(result.torsion), mode="lines", name="τ",
                                line={"color": "#c44e52"}), row=2, col=2)
    for column, label in ((1, "κ (1/length)"), (2, "τ (1/length)")):
        figure.update_xaxes(title_text="arclength s (length)", row=2, col=column)
        figure.update_yaxes(title_text=label, row=2, col=column)
    figure.update_layout(title=title, height=850, scene={"aspectmode": "data", "camera": FAR_CAMERA},
                         margin={"l": 40, "r": 20, "t": 80, "b": 40})
    return _html(figure)


def _path_data(path) -> dict:
    """(displacement, load, stable, crease points) of the points of a LoadPath or a BistripPath."""
    points = list(path.points)
    if hasattr(path, "mode"):  # symfold path: c against δy, the crease of each point
        return {"x": [p.shortening for p in points], "y": [p.load_coefficient for p in points],
                "stable": [bool(p.stable) for p in points], "shapes": [p.crease["crease_xyz"] for p in points],
                "x_title": "end shortening δy (1/κg)", "y_title": "load coefficient c = P/(π D ω κg²)"}

    shapes = []
    for p in points:
        shapes.append(integrate_frenet(np.asarray(p.s), np.asarray(p.curvature), np.asarray(p.torsion)).position)
    return {"x": [p.end_displacement for p in points], "y": [p.load for p in points],
            "stable": [p.stable for p in points], "shapes": shapes,
            "x_title": "end displacement along the load (length)", "y_title": "load (EI/length²)"}


#: the page's script: the crease trace (index 3, after stable, unstable, undefined) follows the point under the pointer
HOVER_SCRIPT = """
var plot = document.getElementById('{plot_id}');
var shapes = %s;
plot.on('plotly_hover', function (event) {
  var point = event.points[0];
  if (point.curveNumber > 2) { return; }
  var shape = shapes[point.customdata];
  Plotly.restyle(plot, {x: [shape[0]], y: [shape[1]], z: [shape[2]],
                        name: ['crease at point ' + point.customdata]}, [3]);
});
"""


def path_page(path, title: str = "symfold path") -> str:
    """The HTML page of a path: load against displacement; the crease at the point under the pointer."""
    go, make_subplots = _plotly("--html")
    data = _path_data(path)
    if not data["x"]:
        raise SpecError("--html", "the path has no points to show")
    figure = make_subplots(rows=1, cols=2, column_widths=[0.45, 0.55], specs=[[{"type": "xy"}, {"type": "scene"}]],
                           subplot_titles=["load against displacement (move the pointer over a point)",
                                           "crease at that point"])
    index = np.arange(len(data["x"]))
    state = np.array([{True: 1, False: 0, None: -1}[value] for value in data["stable"]])
    for mask, name, dash in ((state == 1, "stable", "solid"), (state == 0, "unstable", "dot"),
                             (state == -1, "stability undefined (the paper's ends)", "dash")):
        figure.add_trace(go.Scatter(x=_round(np.array(data["x"])[mask]), y=_round(np.array(data["y"])[mask]),
                                    customdata=index[mask].tolist(), mode="lines+markers", name=name,
                                    line={"color": PATH_COLOURS.get(name, "#8172b3"), "dash": dash},
                                    marker={"size": 5}), row=1, col=1)
    figure.add_trace(_line3d(go, data["shapes"][0], LEFT, "crease at point 0"), row=1, col=2)
    figure.update_xaxes(title_text=data["x_title"], row=1, col=1)
    figure.update_yaxes(title_text=data["y_title"], row=1, col=1)
    every = np.concatenate([np.asarray(shape, dtype=float) for shape in data["shapes"]])
    low, high = every.min(axis=0), every.max(axis=0)
    pad = 0.05 * max(float(np.max(high - low)), 1e-12)
    scene = {"aspectmode": "data", "camera": FAR_CAMERA}  # fixed ranges: the view does not jump while hovering
    for k, axis in enumerate("xyz"):
        scene[f"{axis}axis"] = {"range": [float(low[k] - pad), float(high[k] + pad)], "title": axis}
    figure.update_layout(title=title, height=650, scene=scene, hovermode="closest",
                         margin={"l": 60, "r": 20, "t": 80, "b": 60})
    shapes = [[_round(np.asarray(s)[:, k]) for k in range(3)] for s in data["shapes"]]
    return _html(figure, HOVER_SCRIPT % json.dumps(shapes))


def _html(figure, script: str | None = None) -> str:
    return figure.to_html(include_plotlyjs=True, full_html=True, post_script=script,
                          config={"displaylogo": False, "responsive": True})


def write_page(path, html: str, option: str = "--html") -> None:
    """Write a page atomically (nothing half-written); a failure names ``option``."""
    write_atomically(path, lambda temporary: Path(temporary).write_text(html, encoding="utf-8"), option)


__all__ = ["bistrip_page", "fold_page", "path_page", "require", "write_page"]
