"""Interactive pages (symfold.view): self-contained HTML for a fold, a bistrip solution and a path; the CLI's
--html options; and each page loaded by a real browser (headless Chromium) without console messages and
with a screenshot that is not blank."""
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import symfold
from symfold import view
from symfold.cli import main
from symfold.numerics.strategy import Collocation, SolverOptions

pytest.importorskip("plotly", reason="the interactive pages need plotly (the test extra installs it)")

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
#: what a headless browser without a GPU says about WebGL read-backs: performance notes, not the page's errors
BROWSER_NOTES = ("GL Driver Message (OpenGL, Performance", "willReadFrequently")


@pytest.fixture(scope="module")
def pages():
    spec = symfold.load_spec(EXAMPLES / "helical_crease.toml").with_mesh(40, None, None)
    folds = symfold.fold_spec(spec)
    bistrip = symfold.bistrip_mode(3)
    path = symfold.trace_path("overlaid", 0.3, 6, collocation=Collocation(intervals=10),
                              solver=SolverOptions(estimate_error=False), geometry=False)
    bistrip_path = symfold.trace_bistrip_path(ends="pinned", shortening=2.0, steps=6, compare_direct=False)
    return {"fold": (view.fold_page(folds), folds), "bistrip": (view.bistrip_page(bistrip), bistrip),
            "path": (view.path_page(path), path), "bistrip_path": (view.path_page(bistrip_path), bistrip_path)}


@pytest.mark.parametrize("name", ["fold", "bistrip", "path", "bistrip_path"])
def test_a_page_is_self_contained(pages, name):
    html, _ = pages[name]
    assert "Plotly.newPlot" in html and len(html) > 3_000_000, "plotly's bundle is inside the page"
    assert not re.search(r"<script[^>]+src=", html), "no script is fetched when the page is opened"


def test_the_fold_page_shows_every_configuration(pages):
    html, folds = pages["fold"]
    for branch in folds.branches:
        assert html.count(branch.name) >= 2, "a 3D view and a flat pattern for each configuration"


@pytest.mark.parametrize("name", ["path", "bistrip_path"])
def test_a_path_page_carries_each_points_shape(pages, name):
    html, path = pages[name]
    shapes = json.loads(re.search(r"var shapes = (\[.*?\]);\n", html, flags=re.S).group(1))
    assert len(shapes) == len(path.points)
    first = np.array(shapes[0]).T
    expected = path.points[0].crease["crease_xyz"] if name == "path" else None
    if expected is not None:
        assert np.allclose(first, expected, atol=1e-6)
    assert all(len(shape) == 3 for shape in shapes)


def test_html_options_name_themselves(tmp_path, capsys):
    assert main(["path", "--html", str(tmp_path / "x.txt")]) == 2
    assert "--html" in capsys.readouterr().err
    assert main(["bistrip", "--mode", "3", "--html", str(tmp_path)]) == 2
    assert "--html" in capsys.readouterr().err


def test_fold_writes_its_page_beside_the_files(tmp_path):
    out = tmp_path / "folded"
    assert main(["fold", str(EXAMPLES / "helical_crease.toml"), "--out", str(out), "--stations", "40",
                 "--no-figure", "--html", "--json"]) == 0
    assert (out / "view.html").stat().st_size > 3_000_000


def _browse(page: Path, folder: Path, probe: str = ""):
    """Console lines and the screenshot (an RGB array) of ``page`` opened by headless Chromium."""
    import matplotlib.image

    if probe:
        page.write_text(page.read_text(encoding="utf-8").replace("</body>", f"<script>{probe}</script></body>"),
                        encoding="utf-8")
    shot = folder / f"{page.stem}.png"
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               f"--user-data-dir={folder / ('profile-' + page.stem)}", "--enable-logging=stderr", "--v=0",
               "--enable-unsafe-swiftshader", "--window-size=1200,800", "--virtual-time-budget=4000",
               f"--screenshot={shot}", page.resolve().as_uri()]
    run = subprocess.run(command, capture_output=True, text=True, timeout=240, check=False)
    console = [line for line in run.stderr.splitlines() if ":CONSOLE" in line]
    assert shot.exists(), f"no screenshot (exit {run.returncode}): {run.stderr[-2000:]}"
    return console, matplotlib.image.imread(shot)[..., :3]


HOVER_PROBE = """window.addEventListener('load', function () { setTimeout(function () {
  var plot = document.querySelector('.plotly-graph-div');
  plot.emit('plotly_hover', {points: [{curveNumber: 0, customdata: 3}]});
  setTimeout(function () { console.log('probe: ' + plot.data[3].name); }, 300);
}, 500); });"""


@pytest.mark.slow  # a browser start and a WebGL render per page: 25-55 s each on a busy two-core machine
@pytest.mark.xdist_group("browser")  # one browser at a time (conftest.py)
@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed: apt-get install chromium (as .ci/run does)")
@pytest.mark.parametrize("name", ["fold", "bistrip", "path"])
def test_a_browser_shows_the_page_without_errors(pages, name, tmp_path):
    html, _ = pages[name]
    page = tmp_path / f"{name}.html"
    page.write_text(html, encoding="utf-8")
    console, image = _browse(page, tmp_path, HOVER_PROBE if name == "path" else "")
    messages = [line for line in console if not any(note in line for note in BROWSER_NOTES)]
    if name == "path":
        probe = [line for line in messages if "probe: " in line]
        assert probe and "crease at point 3" in probe[0], "hovering point 3 draws its crease"
        messages = [line for line in messages if line not in probe]
    assert not messages, messages
    ink = np.any(image < 0.9, axis=-1).mean()
    assert ink > 0.05, f"only {ink:.1%} of the screenshot is not white"
    assert np.unique(image.reshape(-1, 3), axis=0).shape[0] > 50, "more than a few colours: the shapes are drawn"


def _page_data(html: str) -> list:
    """The traces of a written page (plotly's newPlot data)."""
    return json.loads(re.search(r"Plotly\.newPlot\(\s*\"[^\"]+\",\s*(\[.*?\]),\s*\{", html, flags=re.S).group(1))


@pytest.mark.parametrize("name", ["bistrip", "path", "bistrip_path"])
def test_view_draws_a_saved_result_as_the_solve_did(pages, name, tmp_path, capsys):
    html, result = pages[name]
    saved = tmp_path / f"{name}.json"
    saved.write_text(result.to_json(), encoding="utf-8")
    out = tmp_path / f"{name}.html"
    assert main(["view", str(saved), "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == ("bistrip" if name == "bistrip" else "path")
    written = _page_data(out.read_text(encoding="utf-8"))
    original = _page_data(html)
    assert [t.get("name") for t in written] == [t.get("name") for t in original]
    for new, old in zip(written, original):
        if new["type"].startswith("scatter") and new["type"] != "scatter3d":  # κ(s), τ(s), load against displacement
            assert new["x"] == old["x"] and new["y"] == old["y"]
    if name == "bistrip":  # the strips rebuilt from the saved mesh fields (25 stations, against the solve's 97
        # from its interpolant): bounding boxes measured 3.4e-4 of the extent apart, bar 0.5 %
        for new, old in zip(written[:2], original[:2]):
            extent = np.ptp(np.array(old["z"] + old["x"]))
            for axis in "xyz":
                assert abs(max(new[axis]) - max(old[axis])) < 0.005 * extent
                assert abs(min(new[axis]) - min(old[axis])) < 0.005 * extent


def test_a_saved_bistrip_names_both_forces_and_view_reads_the_earlier_key(pages, tmp_path, capsys):
    """The JSON's applied force is applied_force (N0), N(s) is internal_force; a result saved before the rename
    (N(s) under "force") is still drawn, the same page."""
    html, result = pages["bistrip"]
    payload = json.loads(result.to_json())
    assert "force" not in payload and len(payload["applied_force"]) == 3
    assert np.array(payload["internal_force"]).shape == (len(payload["s"]), 3)
    payload["force"] = payload.pop("internal_force")
    saved = tmp_path / "earlier.json"
    saved.write_text(json.dumps(payload), encoding="utf-8")
    out = tmp_path / "earlier.html"
    assert main(["view", str(saved), "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == "bistrip"
    assert [t.get("name") for t in _page_data(out.read_text(encoding="utf-8"))] == \
        [t.get("name") for t in _page_data(html)]


def test_view_draws_the_path_of_a_contact_result(pages, tmp_path, capsys):
    """symfold bistrip --path --contact --json writes {"path": ..., "contact": ...}: the path is drawn as saved
    alone, and the title says the contact points are not; a "path" that is not a path is refused."""
    html, result = pages["bistrip_path"]
    saved = tmp_path / "contact.json"
    saved.write_text(f'{{"path": {result.to_json()}, "contact": {{"points": []}}}}', encoding="utf-8")
    out = tmp_path / "contact.html"
    assert main(["view", str(saved), "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == "path"
    page = out.read_text(encoding="utf-8")
    assert [t.get("name") for t in _page_data(page)] == [t.get("name") for t in _page_data(html)]
    assert "points are not drawn" in page
    saved.write_text('{"path": 3, "contact": {}}', encoding="utf-8")
    assert main(["view", str(saved), "--out", str(tmp_path / "bad.html")]) == 2
    assert "RESULT" in capsys.readouterr().err and not (tmp_path / "bad.html").exists()


def test_view_refuses_what_it_cannot_draw(tmp_path, capsys):
    (tmp_path / "x.json").write_text('{"mode": "overlaid"}', encoding="utf-8")
    assert main(["view", str(tmp_path / "x.json"), "--out", str(tmp_path / "x.html")]) == 2
    assert "RESULT" in capsys.readouterr().err and not (tmp_path / "x.html").exists()
    assert main(["view", str(tmp_path / "x.json"), "--out", str(tmp_path / "x.txt")]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["view", str(tmp_path / "none.json"), "--out", str(tmp_path / "y.html")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_view_folds_a_spec_into_its_page(tmp_path, capsys):
    out = tmp_path / "fold.html"
    assert main(["view", str(EXAMPLES / "helical_crease.toml"), "--out", str(out), "--json", "--title", "helix"]) == 0
    assert json.loads(capsys.readouterr().out)["kind"] == "fold"
    html = out.read_text(encoding="utf-8")
    names = [t["name"] for t in _page_data(html) if t.get("name")]
    assert "left flank" in names and "right flank" in names and "crease" in names and "helix" in html
