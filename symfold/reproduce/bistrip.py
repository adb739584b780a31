"""Reproduction section: the bistrip modes 1–6 of Fig. 6 (Section 4)."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from symfold import bistrip
from symfold.bistrip.ends import reference
from symfold.bistrip.path import trace_bistrip_path
from symfold.bistrip.path_plots import plot_path_panels
from symfold.bistrip.plots import plot_results
from symfold.bistrip.problem import BistripProblem
from symfold.numerics.strategy import Collocation
from symfold.progress import progress

NAME = "bistrip"


def reproduce_section(outdir: Path, show_progress: bool) -> dict:
    """Modes 1-6 of Fig. 6 with the documented presets; one PNG; features vs the paper's description."""
    start = time.perf_counter()
    results, rows, data = [], [], {}
    for number in progress(sorted(bistrip.MODES), desc="bistrip modes", enabled=show_progress):
        preset = bistrip.MODES[number]
        result = bistrip.solve_bistrip(preset.applied_force, preset.torsion_ends, preset.parameters,
                                       initial_guess=preset.guess, collocation=Collocation(
                                           intervals=preset.nodes, degree=preset.degree, grading=preset.grading))
        features = bistrip.mode_features(result)
        met = bistrip.feature_check(number, features)
        results.append(result)
        rows.append(f"| {number} | {preset.applied_force} | {preset.torsion_ends} | {preset.paper_feature} | "
                    f"{features['torsion_min']:.3g} .. {features['torsion_max']:.3g} | "
                    f"{features['projected_inflections']} | {'yes' if result.surfaces_intersect else 'no'} | "
                    f"{'reproduced' if met else 'NOT reproduced'} | "
                    f"{result.solver.extra.get('method', '').split(' + ')[-1]}, {result.solver.iterations} it., "
                    f"{result.solver.wall_time_s:.2f} s |")
        data[f"mode{number}"] = {"features": features, "reproduced": met, "solver": result.solver.to_dict()}
    comparison = {}
    for number in (1, 2):
        preset = bistrip.MODES[number]
        reference = bistrip.solve_bistrip_scipy(preset.applied_force, preset.torsion_ends, preset.parameters,
                                                initial_guess=preset.guess, intervals=max(preset.nodes, 40),
                                                stations=results[number - 1].s, tol=1e-9)
        comparison[f"mode{number}"] = bistrip.compare(results[number - 1], reference)
    outdir = Path(outdir)
    paths, path_rows, pinned_shown = _paths(show_progress)
    data["paths"] = path_rows
    shown_fraction = path_rows[0]["shown_shortening_over_chord"]
    plot_results(results + [pinned_shown], [f"mode {n}" for n in sorted(bistrip.MODES)]
                 + [f"pinned ends at first contact, d = {shown_fraction:.3g} chord (degenerate pair)"],
                 outdir / "bistrip" / "bistrip_modes.png")
    plot_path_panels([([paths["pinned"]], ["pinned ends, kg = (0.3, -0.3), displacement control"]),
                      ([paths[n] for n in (1, 2, 5)], [f"mode {n} from zero load" for n in (1, 2, 5)])],
                     ["pinned compression of the degenerate pair: stable solid, unstable dashed",
                      "the paper's end conditions, λ N0 from zero (stability undefined: dotted)"],
                     outdir / "bistrip" / "bistrip_force_displacement.png")
    lines = [
        "Bistrip model (Section 4, Appendix B): the right-hand side is derived symbolically (derivations/bistrip.py; "
        "the printed eq:creasemomentprojection has the crease spring's sign reversed and needs equal strip "
        "stiffnesses, see derivations/ERRATA.md). Presets (crease length, geodesic curvatures, K, theta0, guesses "
        "are not given by the paper) are documented in docs/bistrip.md.",
        "",
        "| mode | N0 | tau ends | paper's feature | tau range | projected inflections | surfaces intersect | "
        "feature | solver, iterations, time |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "Cross-check with scipy solve_bvp on the same generated equations: " + ", ".join(
            f"mode {k[-1]}: max |dκ| = {v['max_curvature_difference']:.2g}, "
            f"max |dτ| = {v['max_torsion_difference']:.2g}"
            for k, v in comparison.items()) + ".",
        "",
        "Figure: `bistrip/bistrip_modes.png` (the six modes of Fig. 6: crease, strips, κ(s) and τ(s); and the "
        f"degenerate pair under pinned compression at its strips' first contact, d = {shown_fraction:.3g} of its "
        "chord). A mode whose surfaces intersect (the table) is not admissible: paper strips cannot pass through "
        "each other; mode 5's do, as the paper's Fig. 6 shows.",
        "",
        _contact_line(path_rows[0]),
        "",
        "Force-displacement (`bistrip/bistrip_force_displacement.png`): " + "; ".join(
            f"{row['label']}: {row['stop']} in {row['points']} points, end load {row['end_load']:.4g}"
            + (f", stable wherever admissible: {row['stable']}" if row["stable"] is not None else "")
            for row in path_rows) + ".",
        "",
        "Surfaces intersect: segment-triangle tests on strips sampled at 4× the mesh. Contacts on a strip's "
        "edge of regression, where it is cut at the generators' crossing threshold, are not counted as "
        "crossings (sampling study in docs/bistrip.md).",
    ]
    return {"title": "Bistrip model: large-deformation modes (Fig. 6)", "markdown": "\n".join(lines),
            "files": ["bistrip/bistrip_modes.png", "bistrip/bistrip_force_displacement.png"], "modes": data,
            "scipy_comparison": comparison,
            "compute_seconds": round(time.perf_counter() - start, 2)}



def _contact_line(row) -> str:
    """The pinned path's first contact in words (symfold.bistrip.contact)."""
    first = row["first_contact"]
    inadmissible = row["points"] - row["admissible_points"]
    if not first.get("found"):
        return "Pinned compression of the degenerate pair: every point admissible (the strips never touch)."
    return (f"Pinned compression of the degenerate pair: the strips first touch at shortening "
            f"{first['end_displacement']:.4g}, load {first['load']:.4g} ({first['gap_pair']}: the crease station "
            f"s = {first['station']:.3g} meets s = {first['other_station']:.3g}); beyond it {inadmissible} of the "
            f"{row['points']} points are not admissible (drawn grey dashed, no stability claimed).")


def _paths(show_progress: bool):
    """The pinned compression path of the degenerate pair and modes 1, 2, 5 traced from zero load."""
    parameters = bistrip.BistripParameters()
    chord = reference(parameters).chord_length
    pinned = BistripProblem.build(None, parameters=parameters, ends="pinned", shortening=0.9 * chord)
    cases = {"pinned": (pinned, Collocation(intervals=24, grading=0.5), "pinned, degenerate pair")}
    for number in (1, 2, 5):
        preset = bistrip.MODES[number]
        cases[number] = (BistripProblem.build(preset.applied_force, preset.torsion_ends, preset.parameters),
                         Collocation(intervals=preset.nodes, grading=preset.grading), f"mode {number}")
    paths, rows = {}, []
    for key in progress(list(cases), desc="bistrip paths", enabled=show_progress):
        problem, mesh, label = cases[key]
        path = trace_bistrip_path(problem, steps=40 if key == "pinned" else 20, compare_direct=False, collocation=mesh)
        paths[key] = path
        stable = None if problem.ends == "paper" else bool(all(p.stable for p in path.points if p.admissible))
        rows.append({"label": label, "stop": path.stop_reason, "points": len(path.points),
                     "end_load": float(path.points[-1].load), "stable": stable,
                     "admissible_points": int(sum(bool(p.admissible) for p in path.points)),
                     "first_contact": path.first_contact, "special_points": list(path.special_points)})
    last = paths["pinned"].points[-1]
    end = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned", shortening=0.9 * chord,
                                collocation=Collocation(intervals=24, grading=0.5))
    rows[0]["direct_solve_curvature_difference"] = float(np.max(np.abs(end.curvature - last.curvature)))
    # the showcase: the pinned state at the strips' first contact (admissible), not the end of the path (d = 0.9
    # of the chord), whose strips pass through each other
    first = paths["pinned"].first_contact
    shown = end
    if first.get("found") and first.get("last_admissible"):
        shown = bistrip.solve_bistrip(None, parameters=parameters, ends="pinned",
                                      collocation=Collocation(intervals=24, grading=0.5),
                                      shortening=first["last_admissible"]["end_displacement"])
    rows[0]["shown_shortening_over_chord"] = float(shown.shortening / chord)
    return paths, rows, shown
