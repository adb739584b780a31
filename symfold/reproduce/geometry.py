"""Reproduction section: the four configurations (Fig. 1b), the degenerate case (Fig. 3), isometry convergence."""
from __future__ import annotations

import math
from pathlib import Path

from symfold.geometry import export, figures
from symfold.geometry.fold import fold
from symfold.geometry.pipeline import degenerate_mode, fold_spec
from symfold.geometry.spec import parse_spec
from symfold.progress import progress
from symfold.reproduce import paper_values

NAME = "geometry"


def general_case_spec():
    """A general two-strip example (Fig. 1 analogue): a helical crease on strips of unequal geodesic curvature."""
    return parse_spec(GENERAL_CASE, source="symfold reproduce: general case")


def degenerate_case_spec():
    """The degenerate case (Fig. 3 analogue): symmetric reference arcs, planar circular crease."""
    return parse_spec(DEGENERATE_CASE, source="symfold reproduce: degenerate case")


# The reproduction cases (the paper prints no dimensions for Figs. 1 and 3; these are ours).
GENERAL_CASE = {
    "title": "four configurations of one crease on two strips of unequal geodesic curvature (Fig. 1b analogue)",
    "length_unit": "cm",
    "crease": {"type": "curvature_torsion", "length": 6.0, "curvature": "1 + 0.2*sin(s)",
               "torsion": "0.35 + 0.1*cos(s/2)"},
    "left": {"interface": {"type": "arc", "curvature": 0.5},
             "outer": {"type": "offset", "distance": 0.5}},
    "right": {"interface": {"type": "arc", "curvature": -0.3, "start": [0.0, -0.2]},
              "outer": {"type": "offset", "distance": 0.5}},
    "mesh": {"stations": 200, "points_per_generator": 20},
}


DEGENERATE_CASE = {
    "title": "degenerate case: symmetric arcs, planar crease (Fig. 3 analogue)",
    "length_unit": "cm",
    "crease": {"type": "curvature_torsion", "length": 3.0, "curvature": 0.8, "torsion": 0.0},
    "left": {"interface": {"type": "arc", "curvature": 0.5},
             "outer": {"type": "offset", "distance": 0.6}},
    "right": {"interface": {"type": "arc", "curvature": -0.5},
              "outer": {"type": "offset", "distance": 0.6}},
    "mesh": {"stations": 200, "points_per_generator": 20},
}


def isometry_study(spec, branch, levels=(25, 50, 100, 200)):
    """Isometry error of the triangulation as the mesh is refined (stations and generator points doubled)."""
    rows = []
    for n in levels:
        crease = spec.crease(n)
        m = max(3, int(round(n * spec.points_per_generator / spec.stations)))
        origami = fold(crease, spec.left_interface, spec.left_outer, spec.right_interface, spec.right_outer,
                       branch, points_per_generator=m)
        rows.append({"stations": n, "points_per_generator": m,
                     "max_edge_length_error": export.edge_length_error(export.sheet_mesh(origami))})
    for previous, row in zip(rows, rows[1:]):
        ratio = previous["max_edge_length_error"] / max(row["max_edge_length_error"], 1e-300)
        row["observed_order"] = math.log2(ratio) if ratio > 0 else None
    return rows


def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """Fig. 1b and Fig. 3 analogues, admissibility, isometry convergence and the degenerate-mode table."""
    folder = Path(outdir) / "geometry"
    folder.mkdir(parents=True, exist_ok=True)
    steps = progress(total=4, desc="geometry", enabled=show_progress)
    general = fold_spec(general_case_spec())
    steps.update()
    spec = general.spec
    strips = ((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer))
    figures.plot_configurations([r.origami for r in general.branches], folder / "four_configurations.png",
                                title="four configurations of one crease (Fig. 1 analogue)", unit=spec.length_unit,
                                strips=strips)
    steps.update()
    degenerate = fold_spec(degenerate_case_spec())
    modes = {r.name: degenerate_mode(r.origami) for r in degenerate.branches}
    symmetric = next((r.origami for r in degenerate.branches if modes[r.name]["mode"] == "symmetric"), None)
    overlaid = next((r.origami for r in degenerate.branches if modes[r.name]["mode"] == "overlaid"), None)
    files = ["geometry/four_configurations.png"]
    if symmetric is not None and overlaid is not None:
        spec = degenerate.spec
        figures.plot_degenerate(((spec.left_interface, spec.left_outer), (spec.right_interface, spec.right_outer)),
                                symmetric, overlaid, folder / "degenerate_case.png", unit=spec.length_unit)
        files.append("geometry/degenerate_case.png")
    steps.update()
    study = isometry_study(general.spec, general.branches[0].origami.branch)
    steps.update()
    steps.close()

    caption = paper_values("geometry").get("fig3_caption", {})
    paper_symmetric = {tuple(b) for b in caption.get("symmetric", ())}
    paper_overlaid = {tuple(b) for b in caption.get("overlaid", ())}

    def signs(name):
        s = degenerate[name].report["signs"]
        return (s["sigma_left"], s["delta_left"], s["sigma_right"], s["delta_right"])

    lines = ["The paper prints no dimensions for Figs. 1 and 3; the cases below are ours (lengths in cm, "
             "curvatures in 1/cm). Figures: `geometry/four_configurations.png` (Fig. 1b analogue), "
             "`geometry/degenerate_case.png` (Fig. 3 analogue).", "",
             f"**General case** — {GENERAL_CASE['title']}: crease κ = 1 + 0.2 sin s, τ = 0.35 + 0.1 cos(s/2), "
             "length 6; left interface an arc κg = 0.5, right interface an arc κg = −0.3, strips 0.5 wide. "
             "Admissibility per side: min(κ − |κg|) (must be > 0), generators cut where neighbours would "
             "cross inside the strip (ũ < ū, eq:threshold) and at the strip's straight ends.", "",
             "| branch (σL, δL, σR, δR) | min(κ − |κg|) L / R | cut by ũ L / R | cut at ends L / R "
             "| area kept L / R | max edge-length error | crease M/V edges |",
             "|---|---|---|---|---|---|---|"]
    for result in general.branches:
        r = result.report
        fold_report = r["fold"]

        def pair(key, fmt=_fmt, fold_report=fold_report):
            return f"{fmt(_find(fold_report, 'left', key))} / {fmt(_find(fold_report, 'right', key))}"

        lines.append(f"| {_tuple(r['signs'])} | {pair('min_curvature_margin')} | "
                     f"{pair('cut_by_crossing_threshold')} | {pair('cut_by_strip_ends')} | "
                     f"{pair('area_fraction_kept', lambda v: '—' if v is None else f'{v:.3f}')} | "
                     f"{r['isometry']['max_edge_length_error']:.2e} | "
                     f"{r['mesh']['crease_edges']['mountain']}/{r['mesh']['crease_edges']['valley']} |")
    lines += ["", "Isometry of the triangulated flanks (edge lengths folded vs flat) as stations and generator "
                  f"points are doubled together (branch {general.branches[0].name}); chords of a developable "
                  "surface differ from their flat lengths at O(h³):", "",
              "| stations | points per generator | max edge-length error | observed order |", "|---|---|---|---|"]
    for row in study:
        order = row.get("observed_order")
        lines.append(f"| {row['stations']} | {row['points_per_generator']} | {row['max_edge_length_error']:.3e} | "
                     f"{'' if order is None else f'{order:.2f}'} |")
    lines += ["", "**Degenerate case** — " + DEGENERATE_CASE["title"] + ": planar circular crease κ = 0.8, "
              "reference arcs κgL = −κgR = 0.5. Each branch is classified by computing the residuals of "
              "D_R − r = (I − 2b⊗b)(D_L − r) (symmetric) and D_R = D_L (overlaid) over every mesh vertex "
              "(relative to the mesh size):", "",
              "| branch (σL, δL, σR, δR) | symmetric residual | overlaid residual | computed mode "
              "| paper (Fig. 3 caption) |",
              "|---|---|---|---|---|"]
    agree = True
    for name, mode in modes.items():
        key = signs(name)
        paper = "symmetric" if key in paper_symmetric else ("overlaid" if key in paper_overlaid else "—")
        agree &= paper == mode["mode"]
        lines.append(f"| {_tuple(degenerate[name].report['signs'])} | {mode['symmetric_residual']:.1e} | "
                     f"{mode['overlaid_residual']:.1e} | {mode['mode']} | {paper} |")
    lines += ["", "The computed identification " + ("agrees with" if agree else "**differs from**") +
              " the caption of Fig. 3" + ("." if agree else
              ": the caption's two lists are swapped (derivations/ERRATA.md, Geometry 1: with κgR = −κgL, "
              "αR = π − αL, so the mirror image needs σR = σL).")]
    return {"title": "Geometry: the four configurations (Section 2, Figs. 1 and 3)",
            "markdown": "\n".join(lines), "files": files,
            "general_case": {name: r.report for name, r in zip([b.name for b in general.branches], general.branches)},
            "degenerate_modes": modes, "degenerate_modes_agree_with_paper": agree,
            "isometry_convergence": study}


def _tuple(signs):
    return "({:+d}, {:+d}, {:+d}, {:+d})".format(signs["sigma_left"], signs["delta_left"],
                                                 signs["sigma_right"], signs["delta_right"])


def _fmt(value):
    return "—" if value is None else f"{value:.4g}"


def _find(report, side, key):
    """A per-side number from the fold report, wherever fold.py puts it (report[side][key] or report[key])."""
    if isinstance(report, dict):
        sub = report.get(side)
        if isinstance(sub, dict) and key in sub:
            return sub[key]
        for value in report.values():
            if isinstance(value, dict):
                found = _find(value, side, key)
                if found is not None:
                    return found
    return None

