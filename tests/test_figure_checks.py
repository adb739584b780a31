"""Every figure checked for what a reader would notice (docs/figures.md, the checklist): no text outside the
figure, no legend over data, no empty panel. Each figure is drawn from a small real solve and inspected as it
is written (Figure.savefig is wrapped to keep the figure)."""
import numpy as np
import pytest
from matplotlib.figure import Figure

import symfold
from symfold import plotting
from symfold.numerics.strategy import Collocation, SolverOptions


@pytest.fixture
def drawn(monkeypatch):
    """The figures saved while the test runs."""
    figures = []
    original = Figure.savefig

    def keep(self, *args, **kwargs):
        result = original(self, *args, **kwargs)
        figures.append(self)
        return result

    monkeypatch.setattr(Figure, "savefig", keep)
    return figures


def _inside(extent, box, what: str) -> None:
    assert (extent.x0 >= box.x0 - 1 and extent.x1 <= box.x1 + 1 and extent.y0 >= box.y0 - 1
            and extent.y1 <= box.y1 + 1), f"{what} leaves the figure: {extent} outside {box}"


def check(figure) -> None:
    renderer = plotting.renderer_of(figure)
    box = figure.bbox
    for text in figure.texts:  # the figure's own texts (suptitle, notes); the panels' below
        if text.get_visible() and text.get_text().strip():
            _inside(text.get_window_extent(renderer), box, f"text {text.get_text()!r}")
    for legend in figure.legends:
        _inside(legend.get_window_extent(renderer), box, "the figure's legend")
    for ax in figure.axes:
        assert ax.lines or ax.collections or ax.patches or ax.images, f"an empty panel: {ax.get_title()!r}"
        if ax.name == "3d":  # its axis labels (n of bistrip mode 6 was cut by the figure's edge)
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                if axis.label.get_visible() and axis.label.get_text():
                    extent = axis.label.get_window_extent(renderer)
                    _inside(extent, box, f"the 3D axis label {axis.label.get_text()!r}")
                    for other in figure.axes:  # nor under another 3D panel, drawn over it (fem modes' z)
                        if other is not ax and other.name == "3d":
                            assert not other.bbox.overlaps(extent), f"{axis.label.get_text()!r} under another panel"
        if ax.name != "3d":  # (a 3D panel's tick labels are placed by its projection: looked at by eye)
            # the drawn tick labels, axis labels, title and legend of the panel
            _inside(ax.get_tightbbox(renderer), box, f"the panel {ax.get_title()!r} with its labels")
        legend = ax.get_legend()
        if legend is not None and ax.name != "3d":
            under = plotting.data_points_under(ax, legend.get_window_extent(renderer))
            assert under == 0, f"the legend of {ax.get_title()!r} covers {under} data points"


def test_the_legend_placer_moves_off_the_data(tmp_path):
    with plotting.figure(tmp_path / "x.png", 4, 3) as fig:
        ax = fig.subplots()
        x = np.linspace(0, 1, 50)
        ax.plot(x, x, label="diagonal")  # the upper left and lower right corners are free
        ax.plot(x, 0.95 + 0 * x, label="top")  # not any more the upper ones
        legend = plotting.legend_off_data(ax)
        assert plotting.data_points_under(ax, legend.get_window_extent(plotting.renderer_of(fig))) == 0
        assert legend._loc not in (2, 1), "an upper corner holds the top line"


@pytest.mark.slow  # three solves and a mode-5 path: 15-30 s
def test_bistrip_figures(drawn, tmp_path):
    from symfold.bistrip.path_plots import plot_path_panels
    from symfold.bistrip.plots import plot_results

    mode = symfold.bistrip_mode(1)
    plot_results([mode] * 4, [f"mode 1, copy {k}" for k in range(4)], tmp_path / "modes.png")  # 2 slots empty
    plot_results([mode], ["mode 1"], tmp_path / "one.png")
    preset = symfold.bistrip.MODES[5]
    family = symfold.trace_bistrip_path(preset.applied_force, preset.torsion_ends, preset.parameters, steps=6,
                                        collocation=Collocation(intervals=preset.nodes, grading=preset.grading),
                                        compare_direct=False)
    pinned = symfold.trace_bistrip_path(ends="pinned", shortening=2.0, steps=6, compare_direct=False)
    assert family.start["kind"] == "branch_point", "mode 5 leaves the unloaded family at a branch point"
    plot_path_panels([([pinned], ["pinned"]), ([family], ["mode 5"])], ["pinned", "mode 5 from zero load"],
                     tmp_path / "paths.png")
    assert len(drawn) == 3
    assert len(drawn[0].legends) == 1, "the legend fills the empty slots"
    for figure in drawn:
        check(figure)
    labels = [t.get_text() for t in drawn[-1].axes[1].get_legend().get_texts()]
    assert "along the unloaded family (zero load)" in labels, "the stretch at zero load is drawn and named"


@pytest.mark.slow  # nine buckling loads and a path: 10-20 s
def test_buckling_and_path_figures(drawn, tmp_path):
    from symfold.mechanics.buckling import critical_loads
    from symfold.mechanics.plots import plot_load_vs_arc_angle, plot_paths

    angles = [120.0, 180.0, 240.0]
    loads = {mode: [] for mode in ("overlaid", "symmetric", "circular")}
    for angle in angles:
        for mode, value in critical_loads(tuple(loads), angle, collocation=Collocation(intervals=8)).items():
            loads[mode].append(value)
    plot_load_vs_arc_angle(angles, loads, tmp_path / "angle.png", paper={"overlaid": 0.809, "symmetric": 0.974})
    path = symfold.trace_path("overlaid", 0.4, 8, collocation=Collocation(intervals=10),
                              solver=SolverOptions(estimate_error=False), geometry=False, unload=True)
    plot_paths([path], tmp_path / "path.png", {"overlaid": path.critical_load_coefficient}, paper={"overlaid": 0.809})
    assert len(drawn) == 2
    for figure in drawn:
        check(figure)


def test_fold_figure(drawn, tmp_path, monkeypatch):
    monkeypatch.setenv("SYMFOLD_FORK", "off")  # the figure drawn here, not in a forked child
    spec = symfold.load_spec(_example("helical_crease.toml"))
    folds = symfold.fold_spec(spec.with_mesh(40, None, None))
    symfold.write_results(folds, tmp_path / "out", pdf=False)
    assert drawn
    for figure in drawn:
        check(figure)


def _example(name):
    from pathlib import Path

    return Path(__file__).resolve().parent.parent / "examples" / name


def test_stacked_sheets_are_not_interleaved(drawn, tmp_path):
    """degenerate_case.png (c): each coincident sheet drawn as whole runs (one flank's faces per collection,
    in a fixed order), not one depth-sorted collection that interleaves them into a notched sliver."""
    from symfold.geometry import figures
    from symfold.geometry.pipeline import degenerate_mode
    from symfold.reproduce.geometry import degenerate_case_spec

    degenerate = symfold.fold_spec(degenerate_case_spec().with_mesh(60, None, None))
    mode = {r.name: degenerate_mode(r.origami)["mode"] for r in degenerate.branches}
    symmetric, overlaid = (next(r.origami for r in degenerate.branches if mode[r.name] == m)
                           for m in ("symmetric", "overlaid"))
    spec = degenerate.spec
    figures.plot_degenerate(((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer)),
                            symmetric, overlaid, tmp_path / "degenerate_case.png", unit=spec.length_unit)
    (figure,) = drawn
    check(figure)
    panel = next(ax for ax in figure.axes if ax.get_title().startswith("(c)"))
    assert not panel.computed_zorder
    sheets = [c for c in panel.collections if len(c.get_facecolors())]
    assert len(sheets) >= 2 and len(sheets) % 2 == 0
    for sheet in sheets:  # blue (left) faces have more blue than red, orange (right) the reverse
        colours = sheet.get_facecolors()
        assert len(set(colours[:, 2] > colours[:, 0])) == 1, "one flank per collection"
    assert len({c.get_zorder() for c in sheets}) == len(sheets), "a fixed drawing order"
    z_ticks = panel.zaxis.get_major_ticks()
    assert z_ticks[0].get_pad() >= 2, "a z tick's mark clear of a minus sign"


def test_the_cutting_patterns_numbers_and_tab_ticks_keep_clear():
    """flat.svg: no tick number on a corner of its piece's outline; with glue tabs, no tick across a tab."""
    from matplotlib.path import Path as Polyline

    from symfold.geometry.pattern import Label, Shape, cutting_pattern

    spec = symfold.load_spec(_example("helical_crease.toml")).with_mesh(60, None, None)
    origami = symfold.fold_spec(spec).branches[0].origami
    pattern = cutting_pattern(origami, spec.length_unit, glue_tabs=True)
    for side in ("left-strip", "right-strip"):
        items = pattern.groups[side]
        outline = next(s for s in items if isinstance(s, Shape) and s.kind == "cut").points
        a, b = outline, np.roll(outline, -1, axis=0)  # the outline's segments, closed
        for label in (i for i in items if isinstance(i, Label) and i.kind == "tick-label"):
            centre = np.array([label.x, label.y + 0.35 * label.size])
            along = np.clip(np.einsum("ij,ij->i", centre - a, b - a) / np.maximum(np.sum((b - a) ** 2, 1), 1e-12), 0, 1)
            nearest = np.min(np.linalg.norm(a + along[:, None] * (b - a) - centre, axis=1))
            assert nearest > 0.6 * label.size, f"tick number {label.text} of {side} on its outline ({nearest:.2f} mm)"
    tabs = [Polyline(s.points, closed=True) for s in pattern.groups["glue-tabs"] if s.kind == "tab"]
    ticks = [s.points for s in pattern.groups["glue-tabs"] if s.kind == "tick"]
    assert tabs and ticks
    for tick in ticks:
        inside = [t.contains_points(np.linspace(tick[0], tick[1], 20)[1:]).any() for t in tabs]
        assert not any(inside), "a registration tick crosses a glue tab"


@pytest.mark.skipif(__import__("shutil").which("ccx") is None, reason="CalculiX (ccx) is not on PATH")
@pytest.mark.xdist_group("ccx")  # with the other CalculiX runs, one after another (conftest.py)
def test_fem_modes_figure(drawn, tmp_path):
    from symfold.fem import plots
    from symfold.fem.buckling import buckle

    plots.plot_modes(buckle(180.0, mesh=(2, 32), modes=4), tmp_path / "modes.png")
    (figure,) = drawn
    check(figure)
    assert all(ax.zaxis.label.get_text() == "z [R]" for ax in figure.axes)
