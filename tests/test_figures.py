"""Every figure writes a readable PNG (smoke tests: files written, sizes sensible, not blank; never pixels)
and the figure style's helpers do what they say."""
import numpy as np
import pytest

from symfold import plotting
from symfold.geometry.pipeline import degenerate_mode, fold_spec
from symfold.numerics.strategy import Collocation
from symfold.reproduce.geometry import degenerate_case_spec, general_case_spec


def _png(path, min_width=800, min_height=500):
    import matplotlib.image

    image = matplotlib.image.imread(path)
    assert image.ndim == 3 and image.shape[1] >= min_width and image.shape[0] >= min_height, image.shape
    assert image[..., :3].std() > 0.05  # not blank
    return image.shape


def test_view_along_normal_and_plane_frame():
    rng = np.random.default_rng(1)
    normal = np.array([1.0, -2.0, 2.0]) / 3.0
    a = np.cross(normal, [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(normal, a)
    points = rng.normal(size=(200, 1)) * 3 * a + rng.normal(size=(200, 1)) * b + [4.0, 5.0, 6.0]
    elev, azim = plotting.view_along_normal(points)
    eye = [np.cos(np.radians(elev)) * np.cos(np.radians(azim)), np.cos(np.radians(elev)) * np.sin(np.radians(azim)),
           np.sin(np.radians(elev))]
    assert np.allclose(eye, normal, atol=1e-9)  # the camera sits on the plane's normal (the +z side)
    centre, frame = plotting.plane_frame(points)
    assert np.allclose(frame @ frame.T, np.eye(3), atol=1e-12) and np.linalg.det(frame) == pytest.approx(1.0)
    assert abs(abs(frame[2] @ normal) - 1) < 1e-9 and abs(frame[0] @ a) > 0.99  # p1 along the long direction


def test_plain_log_ticks_and_atomic_figure(tmp_path):
    path = tmp_path / "f.png"
    with plotting.figure(path, 4, 3) as fig:
        ax = fig.subplots()
        ax.plot([1, 2, 3], [0.5, 2, 6])
        ax.set_yscale("log")
        plotting.plain_log_axis(ax.yaxis, [0.5, 1, 2, 5])
        fig.canvas.draw()
        labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels == ["0.5", "1", "2", "5"]
    assert _png(path, 590, 440)[:2] == (450, 600)  # 4 × 3 inches at 150 dpi
    with pytest.raises(RuntimeError), plotting.figure(tmp_path / "g.png", 4, 3):
        raise RuntimeError("drawing failed")
    assert not (tmp_path / "g.png").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]
    with plotting.figure(path, 2, 2) as fig:  # an existing PNG is replaced
        fig.subplots().plot([0, 1], [1, 0])
    assert _png(path, 290, 290)[:2] == (300, 300)


def test_fold_figures(tmp_path):
    from symfold.geometry import figures

    general = fold_spec(general_case_spec().with_mesh(stations=40))
    spec = general.spec
    strips = ((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer))
    figures.plot_configurations([r.origami for r in general.branches], tmp_path / "four.png", unit="cm",
                                strips=strips)
    _png(tmp_path / "four.png", 1500, 1200)
    degenerate = fold_spec(degenerate_case_spec().with_mesh(stations=40))
    modes = {r.name: degenerate_mode(r.origami)["mode"] for r in degenerate.branches}
    symmetric = next(r.origami for r in degenerate.branches if modes[r.name] == "symmetric")
    overlaid = next(r.origami for r in degenerate.branches if modes[r.name] == "overlaid")
    spec = degenerate.spec
    figures.plot_degenerate(((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer)),
                            symmetric, overlaid, tmp_path / "degenerate.png", unit="cm")
    _png(tmp_path / "degenerate.png", 1500, 1000)
    # the old import path still works
    from symfold.geometry import export

    export.plot_configurations([overlaid], tmp_path / "one.png")
    _png(tmp_path / "one.png", 600, 500)


def test_mechanics_figures(tmp_path):
    from symfold.mechanics import buckling
    from symfold.mechanics.path import trace_path
    from symfold.mechanics.plots import plot_load_vs_arc_angle, plot_paths, plot_shapes

    results = [buckling.critical_load(mode, 180.0, collocation=Collocation(intervals=8)) for mode in ("overlaid",
                                                                                                      "symmetric")]
    plot_shapes(results, tmp_path / "shapes.png")
    _png(tmp_path / "shapes.png", 1300, 500)
    angles = [60, 120, 180, 240]
    table = {"overlaid": [5.9, 1.6, 0.806, 0.55], "symmetric": [7.0, 1.9, 0.974, 0.66],
             "circular": [7.1, 1.95, 1.0, 0.69]}
    plot_load_vs_arc_angle(angles, table, tmp_path / "angle.png",
                           paper={"overlaid": 0.809, "symmetric": 0.974, "circular": 1.0})
    _png(tmp_path / "angle.png", 1000, 650)
    path = trace_path("symmetric", 0.1, 4, geometry=False, collocation=Collocation(intervals=6))
    plot_paths([path], tmp_path / "path.png", {"symmetric": results[1].load_coefficient}, paper={"symmetric": 0.974})
    _png(tmp_path / "path.png", 1000, 700)


def test_bistrip_figures(tmp_path):
    from symfold import bistrip
    from symfold.bistrip.plots import plot_results

    preset = bistrip.MODES[1]
    result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                   initial_guess=preset.guess,
                                   collocation=Collocation(intervals=preset.nodes, degree=preset.degree,
                                                           grading=preset.grading))
    plot_results([result], ["mode 1"], tmp_path / "one.png")
    assert _png(tmp_path / "one.png", 880, 1100)[:2] == (1200, 900)  # the single-mode plot: 6 × 8 inches
    plot_results([result] * 4, [f"mode {k}" for k in range(4)], tmp_path / "four.png")
    _png(tmp_path / "four.png", 1900, 1700)
