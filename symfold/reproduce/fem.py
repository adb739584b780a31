"""Reproduction section: shell finite elements (CalculiX) beside the reduced buckling and path models.

The paper validates its reduced models against shell FEM at ω κg = 1/3 (Sec. 3.2, Fig. 5). This
section runs the closed-form plate check, the modes at ω κg = 1/3 and the width study down to 1/48
with its ω → 0 extrapolation beside `symfold buckle`; the nonlinear paths beside `symfold path` take
minutes and run with `symfold fem path` (docs/fem.md). Without ``ccx`` it says so and computes nothing.
"""
from __future__ import annotations

import json
from pathlib import Path

from symfold.atomic import write_atomically
from symfold.fem import plots
from symfold.fem.buckling import buckle
from symfold.fem.plate import plate_buckling
from symfold.fem.report import agreement
from symfold.fem.run import INSTALL_HINT, find_ccx
from symfold.fem.study import width_sweep
from symfold.results import jsonable

NAME = "fem"
TITLE = "Shell finite elements beside the reduced models (CalculiX; Sec. 3.2, Fig. 5)"


def reproduce_section(outdir, show_progress: bool) -> dict:
    """The shell cross-validation; a plain 'skipped' section when ccx is not installed."""
    if find_ccx() is None:
        return {"title": TITLE, "skipped": True, "files": [],
                "markdown": f"CalculiX (`ccx`) is not installed, so the shell cross-validation was skipped: "
                            f"{INSTALL_HINT}."}
    folder = Path(outdir) / "fem"
    folder.mkdir(parents=True, exist_ok=True)
    plate = plate_buckling(mesh=(16, 16))
    modes = buckle(180.0)
    plots.plot_modes(modes, folder / "modes.png")
    sweep = width_sweep(show_progress=show_progress, computed=(modes,))  # its first width is the specimen
    plots.plot_width_sweep(sweep, folder / "width_sweep.png")
    data = {"plate": plate.to_dict(), "modes": modes.to_dict(), "width_sweep": sweep.to_dict()}
    write_atomically(folder / "fem.json", lambda target: target.write_text(json.dumps(jsonable(data)) + "\n"))

    lines = [(f"Closed-form check: simply supported square plate (h/b = {plate.thickness:g}, ν = {plate.poisson:g}, "
             f"S8R 16 × 16): k = {plate.buckling_coefficient:.6f} against 4, "
             f"relative error {plate.relative_error:+.1e}."),
             "", (f"Linear buckling at ω κg = 1/3 (the paper's specimen; {modes.elements} {modes.mesh[0]} × "
             f"{modes.mesh[1]} per strip, h = ω/30, ν = 0):"), "",
             "| mode | kind | c (shells) | c (`symfold buckle`, ω → 0) |", "|---|---|---|---|"]
    for m in modes.modes:
        red = "" if m.reduced_load_coefficient is None else f"{m.reduced_load_coefficient:.5f}"
        lines.append(f"| {m.index} | {m.kind} | {m.load_coefficient:.5f} | {red} |")
    lines += ["", f"Width study ({sweep.elements} {sweep.mesh[0]} × {sweep.mesh[1]}, "
              f"h/ω = {sweep.thickness_ratio:.3g}):",
              "", "| ω κg | " + " | ".join(sweep.load_coefficients) + " |", "|---|---|---|"]
    for i, w in enumerate(sweep.widths):
        lines.append(f"| 1/{round(1 / w)} | " + " | ".join(f"{v[i]:.5f}" for v in sweep.load_coefficients.values())
                     + " |")
    for kind, e in sweep.extrapolation.items():
        red = sweep.reduced.get(kind)
        lines.append(f"| ω → 0 ({kind}) | {e['value']:.5f} ± {e['error_estimate']:.1e} | "
                     + ("" if red is None else f"`symfold buckle` {red:.5f} (difference {sweep.difference[kind]:+.1e}, "
                        f"{agreement(sweep.difference[kind], e['error_estimate'])})")
                     + " |")
    lines += ["", ("The shell loads at ω κg = 1/3 exceed the reduced model's by the finite-width effect (the width "
              "study's c(ω) − c(0)); the extrapolation to ω → 0 is the like-for-like comparison (docs/fem.md)."),
              "The nonlinear load–shortening paths beside `symfold path` (Fig. 5a) take minutes: "
              "`symfold fem path --mode overlaid --plot path.png` (docs/fem.md).",
              "", "Figures: `fem/modes.png`, `fem/width_sweep.png`; data `fem/fem.json`."]
    return {"title": TITLE, "skipped": False, "markdown": "\n".join(lines),
            "files": ["fem/modes.png", "fem/width_sweep.png", "fem/fem.json"],
            "extrapolated_load_coefficients": {k: e["value"] for k, e in sweep.extrapolation.items()},
            "reduced_load_coefficients": sweep.reduced}
