"""``symfold view``: the interactive page of a saved result (a path's or a bistrip's JSON) or of a fold spec."""
from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from symfold.cli.options import check_html, output_path
from symfold.errors import SpecError

NAME = "view"
ORDER = 95
HELP = "write the interactive HTML page of a saved JSON result or of a fold spec"
DESCRIPTION = """\
Write the self-contained interactive page (plotly's JavaScript inside; no network when it is opened;
docs/figures.md, "Interactive pages") of a result saved earlier, without solving anything again:

  symfold view PATH.json --out PAGE.html      `symfold path --json` or `symfold bistrip --path --json`:
                                              the load against the displacement, the crease at the
                                              point under the pointer
  symfold view BISTRIP.json --out PAGE.html   `symfold bistrip --json` (one solution): the crease and the
                                              two strips (rebuilt from the saved kappa, tau and the
                                              strips' angles) beside kappa(s) and tau(s)
  symfold view SPEC.toml --out PAGE.html      a fold spec: it is folded (as `symfold fold`, seconds) and
                                              every configuration is drawn above its flat pattern

A fold's report.json carries no vertices, so a fold is viewed from its spec. The kind of a JSON file
is read from its keys (a path has "points"; a bistrip solution "s", "curvature", "torsion" and
"alpha"); `symfold bistrip --path --contact --json` ({"path": ..., "contact": ...}) is drawn as its path
(the contact points carry no crease; the page's title says so); a file that is none of these is refused
naming RESULT. --json prints the page written and its
kind. Needs plotly (the [view] extra).

Example: symfold view examples/helical_crease.toml --out fold.html
"""


def add_arguments(parser):
    parser.add_argument("result", type=Path, metavar="RESULT",
                        help="a saved JSON result (symfold path/bistrip --json) or a fold spec (.toml)")
    parser.add_argument("--out", type=output_path, required=True, help="the page to write (.html)")
    parser.add_argument("--title", default=None, help="the page's title (default: symfold view RESULT)")


def path_of(data: dict):
    """A saved LoadPath or BistripPath as the attributes path_page reads (points keep crease as a dict)."""
    points = []
    for point in data["points"]:
        if "mode" in data and not isinstance(point.get("crease"), dict):
            raise SpecError("RESULT", "a path point without its crease (crease.crease_xyz) cannot be drawn")
        if "mode" not in data and not all(key in point for key in ("s", "curvature", "torsion")):
            raise SpecError("RESULT", "a bistrip path point without s, curvature and torsion cannot be drawn")
        points.append(SimpleNamespace(**point))
    fields = {"points": tuple(points)}
    if "mode" in data:
        fields["mode"] = data["mode"]
    return SimpleNamespace(**fields)


def bistrip_of(data: dict):
    """A saved BistripResult with its strips rebuilt from the saved fields (symfold.bistrip.strips)."""
    from symfold.bistrip.model import STATE_NAMES, BistripParameters
    from symfold.bistrip.strips import build_and_test_strips
    from symfold.geometry.frenet import integrate_frenet

    s = np.asarray(data["s"], dtype=float)
    columns = {"curvature": data["curvature"], "torsion": data["torsion"],
               "curvature_derivative": data.get("curvature_derivative")}
    if columns["curvature_derivative"] is None:
        raise SpecError("RESULT", "a bistrip result without curvature_derivative cannot rebuild its strips")
    # N(s): "internal_force" (earlier results: "force")
    saved = data.get("internal_force", data.get("force"))
    force = np.asarray(saved or np.zeros((s.size, 3)), dtype=float)
    rows = {**columns, "m12": data.get("m12") or np.zeros(s.size), "m22": data.get("m22") or np.zeros(s.size),
            "N1": force[:, 0], "N2": force[:, 1], "N3": force[:, 2]}
    states = np.vstack([np.asarray(rows[name], dtype=float) for name in STATE_NAMES])
    parameters = BistripParameters(**{key: tuple(value) if isinstance(value, list) else value
                                      for key, value in data["parameters"].items()})
    curve = integrate_frenet(s, states[STATE_NAMES.index("curvature")], states[STATE_NAMES.index("torsion")])
    _, strips, _ = build_and_test_strips(curve, states, np.asarray(data["alpha"], dtype=float).T, parameters)
    return SimpleNamespace(s=s, curvature=states[STATE_NAMES.index("curvature")],
                           torsion=states[STATE_NAMES.index("torsion")], crease_xyz=curve.position, strips=strips)


def kind_of(data) -> str:
    """"path" or "bistrip" from a saved result's keys; SpecError naming RESULT otherwise."""
    if isinstance(data, dict) and isinstance(data.get("points"), list):
        if not data["points"]:
            raise SpecError("RESULT", "the path has no points to show")
        return "path"
    if isinstance(data, dict) and all(key in data for key in ("s", "curvature", "torsion", "alpha", "parameters")):
        return "bistrip"
    raise SpecError("RESULT", "not a saved path (symfold path/bistrip --path --json) or bistrip solution "
                              "(symfold bistrip --json); a fold is viewed from its spec (.toml)")


def page_of(source: Path, title: str) -> tuple:
    """(kind, HTML) of a saved result or a fold spec."""
    from symfold import view

    if source.suffix.lower() == ".toml":
        from symfold.geometry.pipeline import fold_spec
        from symfold.geometry.spec import load_spec

        return "fold", view.fold_page(fold_spec(load_spec(source), show_progress=False), title)
    try:
        data = json.loads(source.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        raise SpecError("RESULT", f"cannot read {source}: {error}") from None
    except json.JSONDecodeError as error:
        raise SpecError("RESULT", f"{source} is not JSON ({error})") from None
    if isinstance(data, dict) and set(data) == {"path", "contact"}:
        # symfold bistrip --path --contact --json: the contact points carry loads and gaps, no crease to draw
        if not isinstance(data["path"], dict):
            raise SpecError("RESULT", "a --contact result whose \"path\" is not a saved path")
        data, title = data["path"], f"{title} (the path without contact: its --contact points are not drawn)"
    kind = kind_of(data)
    if kind == "path":
        return kind, view.path_page(path_of(data), title)
    return kind, view.bistrip_page(bistrip_of(data), title)


def run(args) -> int:
    from symfold import view

    check_html(args.out, "--out")  # before any work
    view.require("RESULT")
    if not args.result.is_file():
        raise SpecError("RESULT", f"no such file: {args.result}")
    kind, html = page_of(args.result, args.title or f"symfold view {args.result.name}")
    view.write_page(args.out, html, "--out")
    if args.json:
        print(json.dumps({"kind": kind, "page": str(args.out), "source": str(args.result)}))
    else:
        print(f"wrote {args.out} ({kind} page of {args.result.name})")
    return 0
