"""Reproduction section: Euler buckling loads of the degenerate origami (Section 3.2, eq:eP1, eq:eP2)."""
from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from symfold.atomic import write_atomically
from symfold.mechanics import buckling
from symfold.mechanics.buckling_reference import solve_reduced_symmetric, trial_shape_load
from symfold.mechanics.finite_width_study import plot_width_comparison, width_comparison
from symfold.mechanics.intrinsic_curve import EllipseArc
from symfold.mechanics.plots import plot_ellipse_family, plot_load_vs_arc_angle, plot_shapes
from symfold.mechanics.reference_curve import from_planar
from symfold.numerics.strategy import SolverOptions
from symfold.progress import progress
from symfold.reproduce import paper_values

NAME = "buckling"


ELLIPSE_RATIOS = (0.5, 0.75, 1.0, 1.5, 2.0)  # b/a of the half ellipses (a along the chord)


def _overlaid_upper_bound(result) -> float:
    """E/δy of the solved overlaid crease re-integrated independently (an upper bound of the load)."""
    amp = float(np.abs(result.normal_curvature).max())
    shape = CubicSpline(result.s, result.normal_curvature / amp)
    generator = CubicSpline(result.s, result.generator_cot_beta)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return trial_shape_load(shape, generator, result.arc_angle_deg).load_coefficient_upper_bound


def _ellipse_family(show_progress: bool) -> dict:
    """{mode: [(c, bound)]} for half ellipses of the aspect ratios ELLIPSE_RATIOS (default tolerance)."""
    out = {"overlaid": [], "symmetric": []}
    for ratio in progress(ELLIPSE_RATIOS, desc="buckling: ellipses", enabled=show_progress):
        curve = from_planar(EllipseArc(1.0, ratio), kind="ellipse", title=f"half ellipse b/a = {ratio:g}")
        for mode in out:
            r = buckling.critical_load(mode, curve=curve)
            out[mode].append((r.load_coefficient, r.load_coefficient_error))
    return out


def _width_comparison(show_progress: bool):
    """The finite-width model at the stored shell sweep's widths (docs/buckling.md, "Against the shell")."""
    with progress(total=10, desc="buckling: finite widths", enabled=show_progress) as bar:
        return width_comparison(progress=bar.update)


def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """Critical loads of the three modes for the semicircle and c against arc angle (eq:eP1, eq:eP2)."""
    outdir = Path(outdir)
    folder = outdir / "buckling"
    folder.mkdir(parents=True, exist_ok=True)
    semicircle = {}
    for mode in progress(buckling.MODES, desc="buckling: semicircle", enabled=show_progress):
        semicircle[mode] = buckling.critical_load(mode, 180.0, solver=SolverOptions(tol=1e-9))
    reference = solve_reduced_symmetric(180.0, tol=1e-9)
    bound = _overlaid_upper_bound(semicircle["overlaid"])
    plot_shapes([semicircle["overlaid"], semicircle["symmetric"]], folder / "crease_shapes.png")
    angles = [60, 90, 120, 150, 180, 210, 240, 270, 300]
    table = {mode: [] for mode in buckling.MODES}
    for angle in progress(angles, desc="buckling: arc angles", enabled=show_progress):
        for mode in buckling.MODES:
            r = buckling.critical_load(mode, float(angle))
            table[mode].append((r.load_coefficient, r.load_coefficient_error))
    ellipses = _ellipse_family(show_progress)
    widths = _width_comparison(show_progress)
    plot_width_comparison(widths, folder / "finite_width.png")

    quoted = paper_values("buckling")
    paper = {mode: float(quoted[mode]) for mode in buckling.MODES if mode in quoted}
    plot_load_vs_arc_angle(angles, {mode: [c for c, _ in table[mode]] for mode in buckling.MODES},
                           folder / "load_vs_arc_angle.png", paper=paper)
    plot_ellipse_family(ELLIPSE_RATIOS, ellipses, folder / "ellipse_family.png")
    data = {"semicircle": {m: json.loads(r.to_json()) for m, r in semicircle.items()},
            "overlaid_trial_shape_upper_bound": bound,

            "reduced_symmetric_bvp": {"load_coefficient": reference.load_coefficient,
                                      "energy_ratio_coefficient": reference.energy_ratio_coefficient},
            "arc_angles_deg": angles,
            "ellipse_aspect_ratios": list(ELLIPSE_RATIOS),
            "load_coefficient_vs_ellipse_ratio": {m: [c for c, _ in v] for m, v in ellipses.items()},
            "error_bound_vs_ellipse_ratio": {m: [e for _, e in v] for m, v in ellipses.items()},
            "load_coefficient_vs_arc_angle": {m: [c for c, _ in v] for m, v in table.items()},
            "error_bound_vs_arc_angle": {m: [e for _, e in v] for m, v in table.items()},
            "finite_width": widths.to_dict()}
    write_atomically(folder / "buckling.json", lambda p: p.write_text(json.dumps(data, indent=2) + "\n"))

    lines = ["Critical load P = c π D ω κg² of the semicircular two-arc origami (collocation + IPOPT, Gauss–Legendre "
             "degree 3, meshes doubled until the error bound is below 1e-9; shortenings δy, δy/2, δy/4 "
             "extrapolated to 0):", "",
             "| mode | c (symfold) | error bound | paper | difference |", "|---|---|---|---|---|"]
    for mode in buckling.MODES:
        r = semicircle[mode]
        bar = r.load_coefficient_error
        quoted = paper.get(mode)
        lines.append(f"| {mode} | {r.load_coefficient:.8f} | {bar:.1e} | {quoted if quoted is not None else 'n/a'} | "
                     + (f"{r.load_coefficient - quoted:+.4f} |" if quoted is not None else "n/a |"))
    lines += ["", f"Independent check of the symmetric mode: the derived reduced BVP (eq:em2_simple with the "
              f"moment arm of the end load) by scipy solve_bvp gives c = {reference.load_coefficient:.6f} "
              f"(E/δy route {reference.energy_ratio_coefficient:.6f}).",
              f"Independent check of the overlaid mode: its optimal crease, splined and re-integrated with the "
              f"adaptive Frenet–Serret integrator, has E/δy = {bound:.7f} π D ω κg² (an upper bound of the load, "
              f"extrapolated to zero amplitude); the second-variation eigenproblem "
              f"(symfold.mechanics.buckling_reference.linearised_overlaid) is a further independent check, "
              f"run in the slow tests "
              f"(docs/buckling.md).",
              "The overlaid value differs from the paper's eq:eP1 value by far more than the error bar, and an "
              "admissible crease with E/δy below it exists; see derivations/ERRATA.md (Mechanics 5). The symmetric "
              "value reproduces eq:eP2 only with the corrected eq:em2_simple (Mechanics 3).",
              "", f"Load coefficient against arc angle (default tolerance 1e-6; largest error bound "
              f"{max(e for v in table.values() for _, e in v):.1e}):", "",
              "| θ (°) | " + " | ".join(buckling.MODES) + " |", "|---|" + "---|" * len(buckling.MODES)]
    for i, angle in enumerate(angles):
        lines.append(f"| {angle} | " + " | ".join(f"{table[m][i][0]:.5f}" for m in buckling.MODES) + " |")
    lines += ["", "Beyond the paper: two strips cut along a half ellipse x = a cos φ, y = b sin φ (φ from 0 to π, "
              "compressed along the chord 2a), κg(s) exact; c normalised with the mean geodesic curvature π/L "
              f"(largest error bound {max(e for v in ellipses.values() for _, e in v):.1e}):", "",
              "| b/a | overlaid | symmetric |", "|---|---|---|"]
    for i, ratio in enumerate(ELLIPSE_RATIOS):
        lines.append(f"| {ratio:g} | {ellipses['overlaid'][i][0]:.6f} | {ellipses['symmetric'][i][0]:.6f} |")
    lines += ["", "Finite-width flanks (`symfold buckle --width W`) beside the stored shell width sweep (S8R, ν = 0; "
              "docs/buckling.md):", "",
              "| ω κg | overlaid shell | overlaid model | symmetric shell | symmetric model |", "|---|---|---|---|---|"]
    for i, width in enumerate(widths.widths):
        cells = [f"{widths.shell['load_coefficient'][m][i]:.6f} | {widths.load_coefficient[m][i]:.6f} "
                 f"({100 * widths.relative_difference[m][i]:+.2f} %)" for m in ("overlaid", "symmetric")]
        lines.append(f"| 1/{round(1 / width)} | " + " | ".join(cells) + " |")
    lines += ["", "Figures: `buckling/crease_shapes.png` (κn and τ at buckling, Fig. 5b analog), "
              "`buckling/load_vs_arc_angle.png` (c against θ, the paper's values at 180° marked), "
              "`buckling/ellipse_family.png`, `buckling/finite_width.png`; data `buckling/buckling.json`."]
    return {"title": "Euler buckling of the degenerate origami (Section 3.2)", "markdown": "\n".join(lines),
            "files": ["buckling/crease_shapes.png", "buckling/load_vs_arc_angle.png", "buckling/ellipse_family.png",
                      "buckling/finite_width.png",
                      "buckling/buckling.json"],
            "load_coefficients": {m: r.load_coefficient for m, r in semicircle.items()}}

