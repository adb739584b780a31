"""The text report of a load–shortening path (``symfold path``'s summary; Sec. 3.2, docs/path.md)."""
from __future__ import annotations

__all__ = ["summary", "admissibility_lines", "describe_admissibility"]


def summary(result, geometry: bool = True) -> list:
    """The text report of a LoadPath."""
    unit = result.curve["length_unit"]
    near = sum(p.kind == "near_buckling" for p in result.points)
    last = result.points[-1]
    where = f"arc angle {result.arc_angle_deg:g}°" if result.curve["is_arc"] else \
        f"curve {result.curve['title'] or result.curve['source']}"
    bound = result.max_load_coefficient_error
    strip = f", finite-width flanks W = {result.width:g}" if result.width else ""
    lines = [f"{result.mode} mode, {where}{strip}, {result.nodes} intervals: {result.steps} steps of Δδy = "
             f"{last.shortening / result.steps:.4g} to δy = {last.shortening:.4g} ({unit}), plus {near} points "
             f"near δy → 0 for the buckling limit",
             f"  c(δy → 0) = {result.critical_load_coefficient:.7f}"
             + (f" ± {result.critical_load_coefficient_error:.1e}" if result.critical_load_coefficient_error else "")
             + f"   (energy slope: {result.energy_slope_at_zero:.7f})",
             f"  c(δy = {last.shortening:.4g}) = {last.load_coefficient:.7f}, "
             f"{'stable' if last.stable else 'unstable'}"]
    if bound is not None:
        status = "within" if result.tolerance_met else "ABOVE"
        meshes = ", ".join(str(m["intervals"]) for m in result.mesh_study)
        lines.append(f"  largest error bound on c along the path {bound:.1e}, {status} the tolerance "
                     f"{result.tolerance:g} (meshes {meshes})")
    if result.active_set:
        active = result.active_set
        sets = active["active_sets"]
        guard = active.get("max_crossing_guard")
        lines.append(f"  inequality rows: {len(sets[0]['rows']) if sets else 0} of {active['inequality_rows']} active "
                     f"at the start, {len(active['switches'])} change(s) of the active set along the path"
                     + (f"; crossing guard part of the bound up to {guard:.1e}" if guard is not None else ""))
        if guard is not None and result.tolerance is not None and guard > result.tolerance:
            lines.append("  NOTE: the bound is above the tolerance by its crossing guard part: the load is an infimum "
                         "the end rulings approach, which a finer mesh does not change (docs/buckling.md, \"Finite "
                         "width\")")
    check = result.energy_check
    lines.append("  multiplier load vs energy finite difference: max rel. difference "
                 f"{check['max_rel_difference']:.1e}")
    if result.unloading:
        diff = result.loading_unloading_difference
        lines.append(f"  unloading: {len(result.unloading) - 1} steps, max |c_unload − c_load| on the stable path "
                     f"{diff:.1e}" if diff is not None else "  unloading: no overlap with the stable loading path")
    along = result.limit_points + tuple(b for b in result.bifurcations
                                        if b["kind"] != "bifurcation_from_trivial_branch")
    for special in along:
        lines.append(f"  {special['kind']} at δy = {special['parameter']:.5g}, c = {special['load']:.5g} "
                     f"(Morse index {special['morse_index_before']} → {special['morse_index_after']})")
    if not along:
        lines.append("  no limit point or bifurcation along the traced path (beyond the one from the flat state at "
                     "δy = 0)")
    if geometry:
        lines += admissibility_lines(result)
    lines.append(f"  {result.solver.iterations} solver iterations, {result.solver.wall_time_s:.2f} s")
    return lines


def admissibility_lines(result) -> list:
    """The fold check: first away from the pinned ends, then what happens in the end intervals (and why)."""
    away = result.first_inadmissible_step_away_from_ends
    first = result.first_inadmissible_step
    if result.width:  # the flank's own check at every station (the finite-width energy's rulings)
        return ["  admissible domain (the flank's rulings at every station, and κ ≥ |κg|): "
                + ("satisfied at every checked point" if first is None else
                   f"first fails at point {first} (δy = {result.points[first].shortening:.4g}): "
                   f"{describe_admissibility(result.points[first].admissibility)}")]
    lines = ["  admissible domain away from the pinned ends (all but the first and last mesh interval): "
             + ("satisfied at every checked point" if away is None else
                f"first fails at point {away} (δy = {result.points[away].shortening:.4g}): "
                f"{describe_admissibility(result.points[away].admissibility)}")]
    if first is not None and first != away:
        lines.append(f"  within the end intervals, where κn → 0 at the pinned ends and cot β is 0/0 (not mesh-"
                     f"converged, docs/path.md): generators cross from point {first} (δy = "
                     f"{result.first_inadmissible_shortening:.4g}): "
                     f"{describe_admissibility(result.points[first].admissibility)}")
    return lines


def describe_admissibility(report: dict) -> str:
    """One line for a point's fold-check report: what fails, where."""
    if "error" in report:
        return report["error"]
    parts = []
    strip = report.get("finite_width") or {}
    if strip.get("stations"):
        parts.append(f"the flank's rulings meet inside it or miss its far edge at {strip['stations']} station(s) from "
                     f"s = {strip['first_station']:.4g} (max crossing ratio {strip['max_crossing_ratio']:.4g}, min "
                     f"far-edge discriminant {strip['min_far_edge_discriminant']:.4g})")
    for side, info in (report.get("crossing") or {}).items():
        if info["stations"]:
            parts.append(f"{side} generators cross inside the strip at {info['stations']} station(s) from "
                         f"s = {info['first_station']:.4g}")
    if report.get("min_curvature_excess", 0.0) < 0:
        parts.append(f"κ − |κg| = {report['min_curvature_excess']:.2e} < 0")
    return "; ".join(parts) or "see the JSON report"
