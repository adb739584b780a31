"""Reproduction section: load–shortening paths beyond buckling (Section 3.2, Fig. 5a)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from symfold.atomic import write_atomically
from symfold.mechanics import path as path_module
from symfold.mechanics.buckling import critical_loads
from symfold.mechanics.plots import plot_paths
from symfold.reproduce import paper_values
from symfold.results import jsonable

NAME = "path"


def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """The load–shortening paths of both modes, loading and unloading (Fig. 5a analog)."""
    outdir = Path(outdir)
    folder = outdir / "path"
    folder.mkdir(parents=True, exist_ok=True)
    max_shortening, steps = 0.5, 50
    paths = {}
    for mode in path_module.PATH_MODES:
        paths[mode] = path_module.trace_path(mode, max_shortening, steps, unload=True, geometry=True,
                                             geometry_every=5, show_progress=show_progress)
    marks = critical_loads(path_module.PATH_MODES, 180.0)
    quoted = paper_values("buckling")
    paper = {mode: float(quoted[mode]) for mode in path_module.PATH_MODES if mode in quoted}
    plot_paths(list(paths.values()), folder / "load_shortening.png", marks, paper=paper)
    data = {mode: jsonable(p.to_dict()) for mode, p in paths.items()}
    write_atomically(folder / "path.json", lambda target: target.write_text(json.dumps(data) + "\n"))

    lines = [f"Load–shortening paths P = c π D ω κg² against δy (units 1/κg) of the semicircular two-arc origami, "
             f"traced by pseudo-arclength continuation of the finite-shortening NLP ({paths['overlaid'].nodes} "
             f"intervals of degree 3, chosen so that every load's error bound is below 1e-6: largest "
             f"{max(p.max_load_coefficient_error for p in paths.values()):.1e}), {steps} steps to δy = "
             f"{max_shortening}, loading and unloading. "
             "The paper's Fig. 5a shows finite-element curves only (no printed values), so the comparison is with "
             "the critical loads of the buckling section.", "",
             "| mode | c(δy→0) from the path | `symfold buckle` | c at δy = 0.25 | c at δy = 0.5 | stable | "
             "energy check | load/unload | first inadmissible δy (all / away from ends) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for mode, p in paths.items():
        d, c = p.shortening, p.load_coefficient
        buckle = marks.get(mode)
        first = "none" if p.first_inadmissible_shortening is None else f"{p.first_inadmissible_shortening:.3g}"
        away = p.first_inadmissible_step_away_from_ends
        first += " / " + ("none" if away is None else f"{p.points[away].shortening:.3g}")
        lines.append(f"| {mode} | {p.critical_load_coefficient:.6f} | "
                     f"{'n/a' if buckle is None else f'{buckle:.6f}'} | {np.interp(0.25, d, c):.5f} | {c[-1]:.5f} | "
                     f"{'all' if np.all(p.stable) else f'{int(np.sum(p.stable))}/{len(p.stable)}'} | "
                     f"{p.energy_check['max_rel_difference']:.1e} | "
                     f"{'n/a' if p.loading_unloading_difference is None else f'{p.loading_unloading_difference:.1e}'} "
                     f"| {first} |")
    specials = [f"{mode}: {s['kind']} at δy = {s['parameter']:.4g}" for mode, p in paths.items()
                for s in p.limit_points + p.bifurcations if s["kind"] != "bifurcation_from_trivial_branch"]
    lines += ["", "Energy check: largest relative difference between ΔE/Δδy along the path and the multiplier load "
              "(the O(Δδy²) truncation of the finite difference). Load/unload: largest |c_unload − c_load| on the "
              "stable loading path.",
              "Special points on the traced paths: " + ("; ".join(specials) if specials else "none (no limit point "
              "of δy or of the load, no change of stability within either mode)") + ".",
              "Stability is within each mode's own configuration space (the symmetric mode's NLP keeps τ ≡ 0).",
              "Admissible domain (ω κg = 1/3): the fold of the overlaid mode shows generators crossing inside the "
              "strips only in the first and last mesh interval, where κn → 0 at the pinned ends and the generator "
              "field cot β is 0/0; those crossings change with the mesh (not converged) and are reported separately. "
              "Where the check is made (every 5th step, refined before the first failure) the crease never has "
              "κ < |κg|.",
              "", "Figure: `path/load_shortening.png` (symfold's critical loads as red triangles, the paper's "
              "printed eq:eP1, eq:eP2 values as open diamonds); data `path/path.json`."]
    return {"title": "Load–shortening paths beyond buckling (Section 3.2, Fig. 5a)", "markdown": "\n".join(lines),
            "files": ["path/load_shortening.png", "path/path.json"],
            "critical_load_coefficients": {m: p.critical_load_coefficient for m, p in paths.items()},
            "buckle_load_coefficients": marks}

